# Two crossing surfaces without the intersection curve drawn: data/examples/crossing_pair.yaml's
# horizon (z = 50) and fault (x = 50), each given as one whole patch. sbrm computes where they
# cross (exactly: x = 50, z = 50) and, by the rule below, splits both along that curve, as the
# hand-made model does: four regions of 50 x 100 x 50 = 250000 m^3 each. Schema: data/README.md
# (intersections).
name: crossing_pair_auto
box: {x: [0, 100], y: [0, 100], z: [0, 100]}
mesh: {target_edge_length: 12.5}
curves:
  - {name: bw_s, degree: 1, control_points: [[0, 0, 0], [50, 0, 0]]}
  - {name: bw_n, degree: 1, control_points: [[0, 100, 0], [50, 100, 0]]}
  - {name: be_s, degree: 1, control_points: [[50, 0, 0], [100, 0, 0]]}
  - {name: be_n, degree: 1, control_points: [[50, 100, 0], [100, 100, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 100, 0]]}
  - {name: b_e, degree: 1, control_points: [[100, 0, 0], [100, 100, 0]]}
  - {name: h_s, degree: 1, control_points: [[0, 0, 50], [100, 0, 50]]}
  - {name: h_n, degree: 1, control_points: [[0, 100, 50], [100, 100, 50]]}
  - {name: h_w, degree: 1, control_points: [[0, 0, 50], [0, 100, 50]]}
  - {name: h_e, degree: 1, control_points: [[100, 0, 50], [100, 100, 50]]}
  - {name: tw_s, degree: 1, control_points: [[0, 0, 100], [50, 0, 100]]}
  - {name: tw_n, degree: 1, control_points: [[0, 100, 100], [50, 100, 100]]}
  - {name: te_s, degree: 1, control_points: [[50, 0, 100], [100, 0, 100]]}
  - {name: te_n, degree: 1, control_points: [[50, 100, 100], [100, 100, 100]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 100], [0, 100, 100]]}
  - {name: t_e, degree: 1, control_points: [[100, 0, 100], [100, 100, 100]]}
  - {name: b_mid, degree: 1, control_points: [[50, 0, 0], [50, 100, 0]]}
  - {name: t_mid, degree: 1, control_points: [[50, 0, 100], [50, 100, 100]]}
  - {name: f_s, degree: 1, control_points: [[50, 0, 0], [50, 0, 100]]}
  - {name: f_n, degree: 1, control_points: [[50, 100, 0], [50, 100, 100]]}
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
  - {name: lower_west, seed: [25, 50, 25]}
  - {name: lower_east, seed: [75, 50, 25]}
  - {name: upper_west, seed: [25, 50, 75]}
  - {name: upper_east, seed: [75, 50, 75]}
