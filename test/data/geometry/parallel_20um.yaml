# Two surfaces 20 micrometres apart without meeting (written by make_models.py): the flat
# horizon 'lower' at z = 300 and the surface 'upper', z = f(u) + f(v) - 400 with f = 400 at the box
# corners and 350.00001 over the middle fifth of each side: upper is flat at z = 300.00002 over the
# square x in [400, 600], y in [200, 300], parallel to lower there, and rises to 400 elsewhere.
# lower's grid has no point under that square, so no two points are within the tolerance.
# sbrm check must report near_contact between lower and upper: gap 2e-5 m, over the square.
name: parallel_20um
box: {x: [0, 1000], y: [0, 500], z: [0, 600]}
mesh: {target_edge_length: 50, curve_sampling: parameter}
curves:
  - {name: b_s, degree: 1, control_points: [[0, 0, 0], [1000, 0, 0]]}
  - {name: b_n, degree: 1, control_points: [[0, 500, 0], [1000, 500, 0]]}
  - {name: b_w, degree: 1, control_points: [[0, 0, 0], [0, 500, 0]]}
  - {name: b_e, degree: 1, control_points: [[1000, 0, 0], [1000, 500, 0]]}
  - {name: t_s, degree: 1, control_points: [[0, 0, 600], [1000, 0, 600]]}
  - {name: t_n, degree: 1, control_points: [[0, 500, 600], [1000, 500, 600]]}
  - {name: t_w, degree: 1, control_points: [[0, 0, 600], [0, 500, 600]]}
  - {name: t_e, degree: 1, control_points: [[1000, 0, 600], [1000, 500, 600]]}
  - {name: l_s, degree: 1, control_points: [[0, 0, 300], [1000, 0, 300]]}
  - {name: l_n, degree: 1, control_points: [[0, 500, 300], [1000, 500, 300]]}
  - {name: l_w, degree: 1, control_points: [[0, 0, 300], [0, 500, 300]]}
  - {name: l_e, degree: 1, control_points: [[1000, 0, 300], [1000, 500, 300]]}
  - {name: u_s, degree: 1, knots: [0, 0, 0.4, 0.6, 1, 1], control_points: [[0, 0, 400], [400, 0, 350.00001], [600, 0, 350.00001], [1000, 0, 400]]}
  - {name: u_n, degree: 1, knots: [0, 0, 0.4, 0.6, 1, 1], control_points: [[0, 500, 400], [400, 500, 350.00001], [600, 500, 350.00001], [1000, 500, 400]]}
  - {name: u_w, degree: 1, knots: [0, 0, 0.4, 0.6, 1, 1], control_points: [[0, 0, 400], [0, 200, 350.00001], [0, 300, 350.00001], [0, 500, 400]]}
  - {name: u_e, degree: 1, knots: [0, 0, 0.4, 0.6, 1, 1], control_points: [[1000, 0, 400], [1000, 200, 350.00001], [1000, 300, 350.00001], [1000, 500, 400]]}
patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e], grid: [4, 4]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e], grid: [4, 4]}
  - {name: lower, role: horizon, curves: [l_s, l_n, l_w, l_e], grid: [4, 4]}
  - {name: upper, role: horizon, curves: [u_s, u_n, u_w, u_e], grid: [11, 11]}
regions:
  - {name: below, seed: [100, 100, 150]}
  - {name: between, seed: [100, 100, 320]}
  - {name: above, seed: [500, 250, 500]}
