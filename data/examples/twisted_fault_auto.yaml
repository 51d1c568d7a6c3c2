# A twisted (bilinear, not planar) fault crossing a tilted planar horizon, with no curve drawn where
# they meet: sbrm computes the crossing on both surfaces and cuts both along it (meshing/
# intersections.hpp). The fault's corners (40,0,0), (60,0,100), (60,100,0), (40,100,100) make it
# the hyperbolic paraboloid x = 40 + 0.2 z + 0.2 y - 0.004 y z; the horizon is z = 40 + 0.2 y, so the
# crossing is the parabola x = 48 + 8 s (1 - s), y = 100 s, z = 40 + 20 s (s in [0, 1]): the
# analytic curve test/meshing/intersections_test.cpp measures the derived curve against.
name: twisted_fault_auto
box: {x: [0, 100], y: [0, 100], z: [0, 100]}
mesh: {target_edge_length: 12.5}
curves:
  - {name: bw_s, degree: 1, control_points: [[0, 0, 0], [40, 0, 0]]}
  - {name: bw_n, degree: 1, control_points: [[0, 100, 0], [60, 100, 0]]}
  - {name: be_s, degree: 1, control_points: [[40, 0, 0], [100, 0, 0]]}
  - {name: be_n, degree: 1, control_points: [[60, 100, 0], [100, 100, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 100, 0]]}
  - {name: b_e, degree: 1, control_points: [[100, 0, 0], [100, 100, 0]]}
  - {name: b_mid, degree: 1, control_points: [[40, 0, 0], [60, 100, 0]]}
  - {name: h_s, degree: 1, control_points: [[0, 0, 40], [100, 0, 40]]}
  - {name: h_n, degree: 1, control_points: [[0, 100, 60], [100, 100, 60]]}
  - {name: h_w, degree: 1, control_points: [[0, 0, 40], [0, 100, 60]]}
  - {name: h_e, degree: 1, control_points: [[100, 0, 40], [100, 100, 60]]}
  - {name: tw_s, degree: 1, control_points: [[0, 0, 100], [60, 0, 100]]}
  - {name: tw_n, degree: 1, control_points: [[0, 100, 100], [40, 100, 100]]}
  - {name: te_s, degree: 1, control_points: [[60, 0, 100], [100, 0, 100]]}
  - {name: te_n, degree: 1, control_points: [[40, 100, 100], [100, 100, 100]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 100], [0, 100, 100]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 100], [100, 100, 100]]}
  - {name: t_mid, degree: 1, control_points: [[60, 0, 100], [40, 100, 100]]}
  - {name: f_s, degree: 1, control_points: [[40, 0, 0], [60, 0, 100]]}
  - {name: f_n, degree: 1, control_points: [[60, 100, 0], [40, 100, 100]]}
patches:   # coons(v=0, v=1, u=0, u=1)
  - {name: bottom_west, role: bottom, curves: [bw_s, bw_n, b_w, b_mid]}
  - {name: bottom_east, role: bottom, curves: [be_s, be_n, b_mid, b_e]}
  - {name: horizon, role: horizon, curves: [h_s, h_n, h_w, h_e]}
  - {name: top_west, role: top, curves: [tw_s, tw_n, t_w, t_mid]}
  - {name: top_east, role: top, curves: [te_s, te_n, t_mid, t_e]}
  - {name: fault, role: fault, curves: [f_s, f_n, b_mid, t_mid]}
intersections:
  - {cross: [horizon, fault]}   # an X-junction: both surfaces continue through the other
regions:
  - {name: lower_west, seed: [10, 50, 10]}
  - {name: lower_east, seed: [90, 50, 10]}
  - {name: upper_west, seed: [10, 50, 90]}
  - {name: upper_east, seed: [90, 50, 90]}
