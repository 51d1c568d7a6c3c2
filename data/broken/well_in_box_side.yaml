# Broken model: a well in the box side x = 0 (before: passed check, then TetGen crashed).
# expect: well 'W1'
# expect: runs along box side 'side_xmin'
# expect: move it into the box
name: flat_layers
box: {x: [0, 100], y: [0, 50], z: [0, 30]}

mesh:
  target_edge_length: 10

curves:
  - {name: b_s, degree: 1, control_points: [[0, 0, 0], [100, 0, 0]]}
  - {name: b_n, degree: 1, control_points: [[0, 50, 0], [100, 50, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 50, 0]]}
  - {name: b_e, degree: 1, control_points: [[100, 0, 0], [100, 50, 0]]}
  - {name: h_s, degree: 1, control_points: [[0, 0, 10], [100, 0, 10]]}
  - {name: h_n, degree: 1, control_points: [[0, 50, 10], [100, 50, 10]]}
  - {name: h_w, degree: 1, control_points: [[0, 0, 10], [0, 50, 10]]}
  - {name: h_e, degree: 1, control_points: [[100, 0, 10], [100, 50, 10]]}
  - {name: t_s, degree: 1, control_points: [[0, 0, 30], [100, 0, 30]]}
  - {name: t_n, degree: 1, control_points: [[0, 50, 30], [100, 50, 30]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 30], [0, 50, 30]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 30], [100, 50, 30]]}

patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e]}
  - {name: horizon, role: horizon, curves: [h_s, h_n, h_w, h_e]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e]}

regions:
  - {name: lower, seed: [50, 25, 5], porosity: 0.2, kh: 100, kv_kh: 0.1}
  - {name: upper, seed: [50, 25, 20], porosity: 0.25, kh: 300, kv_kh: 0.1}

wells:
  - name: W1
    type: producer
    trajectory: {polyline: [[0, 10, 25], [0, 40, 5]]}
    pressure: 1
