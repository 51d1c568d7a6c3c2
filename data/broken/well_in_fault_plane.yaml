# Broken model: a well lying in the vertical fault x = 50 of the crossing pair (before: passed
# check, then TetGen crashed with no well or surface named).
# expect: well 'W1'
# expect: runs along surface 'fault_
name: crossing_pair
box: {x: [0, 100], y: [0, 100], z: [0, 100]}
mesh: {target_edge_length: 12.5}
curves:
  - {name: bw_s, degree: 1, control_points: [[0, 0, 0], [50, 0, 0]]}
  - {name: bw_n, degree: 1, control_points: [[0, 100, 0], [50, 100, 0]]}
  - {name: be_s, degree: 1, control_points: [[50, 0, 0], [100, 0, 0]]}
  - {name: be_n, degree: 1, control_points: [[50, 100, 0], [100, 100, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 100, 0]]}
  - {name: b_e, degree: 1, control_points: [[100, 0, 0], [100, 100, 0]]}
  - {name: hw_s, degree: 1, control_points: [[0, 0, 50], [50, 0, 50]]}
  - {name: hw_n, degree: 1, control_points: [[0, 100, 50], [50, 100, 50]]}
  - {name: he_s, degree: 1, control_points: [[50, 0, 50], [100, 0, 50]]}
  - {name: he_n, degree: 1, control_points: [[50, 100, 50], [100, 100, 50]]}
  - {name: h_w, degree: 1, control_points: [[0, 0, 50], [0, 100, 50]]}
  - {name: h_e, degree: 1, control_points: [[100, 0, 50], [100, 100, 50]]}
  - {name: tw_s, degree: 1, control_points: [[0, 0, 100], [50, 0, 100]]}
  - {name: tw_n, degree: 1, control_points: [[0, 100, 100], [50, 100, 100]]}
  - {name: te_s, degree: 1, control_points: [[50, 0, 100], [100, 0, 100]]}
  - {name: te_n, degree: 1, control_points: [[50, 100, 100], [100, 100, 100]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 100], [0, 100, 100]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 100], [100, 100, 100]]}
  - {name: b_mid, degree: 1, control_points: [[50, 0, 0], [50, 100, 0]]}
  - {name: x_line, degree: 1, control_points: [[50, 0, 50], [50, 100, 50]]}
  - {name: t_mid, degree: 1, control_points: [[50, 0, 100], [50, 100, 100]]}
  - {name: f_s_lo, degree: 1, control_points: [[50, 0, 0], [50, 0, 50]]}
  - {name: f_n_lo, degree: 1, control_points: [[50, 100, 0], [50, 100, 50]]}
  - {name: f_s_hi, degree: 1, control_points: [[50, 0, 50], [50, 0, 100]]}
  - {name: f_n_hi, degree: 1, control_points: [[50, 100, 50], [50, 100, 100]]}
patches:   # coons(v=0, v=1, u=0, u=1)
  - {name: bottom_west, role: bottom, curves: [bw_s, bw_n, b_w, b_mid]}
  - {name: bottom_east, role: bottom, curves: [be_s, be_n, b_mid, b_e]}
  - {name: horizon_west, role: horizon, curves: [hw_s, hw_n, h_w, x_line]}
  - {name: horizon_east, role: horizon, curves: [he_s, he_n, x_line, h_e]}
  - {name: top_west, role: top, curves: [tw_s, tw_n, t_w, t_mid]}
  - {name: top_east, role: top, curves: [te_s, te_n, t_mid, t_e]}
  - {name: fault_lower, role: fault, curves: [f_s_lo, f_n_lo, b_mid, x_line]}
  - {name: fault_upper, role: fault, curves: [f_s_hi, f_n_hi, x_line, t_mid]}
regions:
  - {name: lower_west, seed: [25, 50, 25]}
  - {name: lower_east, seed: [75, 50, 25]}
  - {name: upper_west, seed: [25, 50, 75]}
  - {name: upper_east, seed: [75, 50, 75]}
wells:
  - name: W1
    type: producer
    trajectory: {polyline: [[50, 20, 90], [50, 80, 10]]}
    pressure: 1
