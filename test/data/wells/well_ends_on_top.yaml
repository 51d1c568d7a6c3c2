# A box whose flat top evaluates a few ulps above z = 10, and wells that end exactly at z = 10 and
# z = 0: each end must be a crossing of its surface (a node of the facet), not a free node 1e-15
# below it (which made TetGen leave a flat tet). test/apps/well_end_test.py.
name: well_ends_on_top
box: {x: [0, 200], y: [0, 200], z: [0, 10]}
mesh:
  target_edge_length: 8
curves:
  - {name: bs, degree: 1, control_points: [[0, 0, 0], [200, 0, 0]]}
  - {name: bn, degree: 1, control_points: [[0, 200, 0], [200, 200, 0]]}
  - {name: bw, degree: 1, control_points: [[0, 0, 0], [0, 200, 0]]}
  - {name: be, degree: 1, control_points: [[200, 0, 0], [200, 200, 0]]}
  - {name: ts, degree: 1, control_points: [[0, 0, 10], [200, 0, 10]]}
  - {name: tn, degree: 1, control_points: [[0, 200, 10], [200, 200, 10]]}
  - {name: tw, degree: 1, control_points: [[0, 0, 10], [0, 200, 10]]}
  - {name: te, degree: 1, control_points: [[200, 0, 10], [200, 200, 10]]}
patches:
  - {name: bottom, role: bottom, curves: [bs, bn, bw, be]}
  - {name: top, role: top, curves: [ts, tn, tw, te]}
regions:
  - {name: sand, seed: [100, 100, 5], porosity: 0.2, kh: 100, kv_kh: 1.0}
wells:
  - {name: INJ, type: injector, rate: 100, pressure: 400, trajectory: {polyline: [[1, 1, 10], [1, 1, 0]]}}
  - {name: PROD, type: producer, pressure: 100, trajectory: {polyline: [[199, 199, 10], [199, 199, 0]]}}
