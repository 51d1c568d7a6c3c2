# Broken model: a producer's rate of 1e300 m3/day (no well holds it; it ran until killed, with a NaN BHP).
# expect: well 'PROD1'
# expect: rate 1e+300 m3/day is outside [0, 1e+08] m3/day
name: layered_box
box: {x: [0, 100], y: [0, 50], z: [0, 30]}

mesh:
  target_edge_length: 10   # m

curves:
  # bottom (z about 0-4)
  - {name: b_s, degree: 2, control_points: [[0, 0, 2], [50, 0, 0], [100, 0, 3]]}
  - {name: b_n, degree: 2, control_points: [[0, 50, 1], [50, 50, 3], [100, 50, 2]]}
  - {name: b_w, degree: 2, control_points: [[0, 0, 2], [0, 25, 1], [0, 50, 1]]}
  - {name: b_e, degree: 2, control_points: [[100, 0, 3], [100, 25, 4], [100, 50, 2]]}
  # horizon (z about 15)
  - name: h_s
    degree: 2
    knots: [0, 0, 0, 0.5, 1, 1, 1]
    control_points: [[0, 0, 15], [30, 0, 18], [70, 0, 12], [100, 0, 15]]
  - {name: h_n, degree: 2, control_points: [[0, 50, 14], [50, 50, 17], [100, 50, 14]]}
  - {name: h_w, degree: 2, control_points: [[0, 0, 15], [0, 25, 13], [0, 50, 14]]}
  - {name: h_e, degree: 2, control_points: [[100, 0, 15], [100, 25, 16], [100, 50, 14]]}
  # top (z about 28), a rational quadratic in the south
  - {name: t_s, degree: 2, control_points: [[0, 0, 28], [50, 0, 29], [100, 0, 27]], weights: [1, 2, 1]}
  - {name: t_n, degree: 2, control_points: [[0, 50, 27], [50, 50, 29], [100, 50, 28]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 28], [0, 50, 27]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 27], [100, 50, 28]]}

patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e]}
  - {name: horizon, role: horizon, curves: [h_s, h_n, h_w, h_e]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e]}

regions:
  - {name: lower, seed: [50, 25, 8], porosity: 0.2, kh: 100, kv_kh: 0.1}
  - {name: upper, seed: [50, 25, 22], porosity: 0.25, kh: 300, kv_kh: 0.1}

wells:
  - name: PROD1
    type: producer
    trajectory:
      nurbs: {degree: 2, control_points: [[90, 40, 26], [80, 35, 10], [60, 30, 8]]}
    rate: 1.0e300   # m3/day

simulation:
  end_time: 1.0e6
