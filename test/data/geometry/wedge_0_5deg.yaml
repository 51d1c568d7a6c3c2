# A planar wedge of 0.5 degrees (written by make_models.py): the horizon z = 300 in two
# patches, west and east of the curve J (x = 500, z = 300), and the patch W rising from J to
# z = 300 + 500 tan(theta) = 304.3634338953794 at x = 1000. The region 'wedge' between h_east and W has
# the angle theta along J, the smallest wedge of the model: the bound of the smallest dihedral.
name: wedge_0_5deg
box: {x: [0, 1000], y: [0, 500], z: [0, 600]}
mesh: {target_edge_length: 50}
curves:
  - {name: b_s, degree: 1, control_points: [[0, 0, 0], [1000, 0, 0]]}
  - {name: b_n, degree: 1, control_points: [[0, 500, 0], [1000, 500, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 500, 0]]}
  - {name: b_e, degree: 1, control_points: [[1000, 0, 0], [1000, 500, 0]]}
  - {name: t_s, degree: 1, control_points: [[0, 0, 600], [1000, 0, 600]]}
  - {name: t_n, degree: 1, control_points: [[0, 500, 600], [1000, 500, 600]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 600], [0, 500, 600]]}
  - {name: t_e, degree: 1, control_points: [[1000, 0, 600], [1000, 500, 600]]}
  - {name: hw_s, degree: 1, control_points: [[0, 0, 300], [500, 0, 300]]}
  - {name: hw_n, degree: 1, control_points: [[0, 500, 300], [500, 500, 300]]}
  - {name: hw_w, degree: 1, control_points: [[0, 0, 300], [0, 500, 300]]}
  - {name: J, degree: 1, control_points: [[500, 0, 300], [500, 500, 300]]}
  - {name: he_s, degree: 1, control_points: [[500, 0, 300], [1000, 0, 300]]}
  - {name: he_n, degree: 1, control_points: [[500, 500, 300], [1000, 500, 300]]}
  - {name: he_e, degree: 1, control_points: [[1000, 0, 300], [1000, 500, 300]]}
  - {name: w_s, degree: 1, control_points: [[500, 0, 300], [1000, 0, 304.3634338953794]]}
  - {name: w_n, degree: 1, control_points: [[500, 500, 300], [1000, 500, 304.3634338953794]]}
  - {name: w_e, degree: 1, control_points: [[1000, 0, 304.3634338953794], [1000, 500, 304.3634338953794]]}
patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e]}
  - {name: h_west, role: horizon, curves: [hw_s, hw_n, hw_w, J]}
  - {name: h_east, role: horizon, curves: [he_s, he_n, J, he_e]}
  - {name: W, role: horizon, curves: [w_s, w_n, J, w_e]}
regions:
  - {name: below, seed: [250, 250, 150]}
  - {name: above, seed: [250, 250, 450]}
  - {name: wedge, seed: [950, 250, 301.9635452529207]}
