# Two crossing surfaces (an X-junction, paper figure 2): a horizontal horizon at z = 50 and a
# vertical fault at x = 50 cross along the curve x_line (x = 50, z = 50). As the paper prescribes,
# the model names the intersection curve and splits each surface in two patches bounded by it,
# so four patches share x_line. The bottom and the top are split at x = 50 too (the fault meets
# them along b_mid and t_mid). Every surface is planar, so each of the four regions has the exact
# volume 50 x 100 x 50 = 250000 m^3. Schema: data/README.md.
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
