# Broken model: two patches share the curve 'mid', but their grids put 6 and 8 points on it.
# expect: patch 'east'
# expect: grid puts 8 points (nv) on curve 'mid', but patch 'west' puts 6 points (nv)
# expect: must carry the same number of points
box: {x: [0, 20], y: [0, 10], z: [0, 10]}
curves:
  - {name: s1, degree: 1, control_points: [[0, 0, 1], [10, 0, 1]]}
  - {name: n1, degree: 1, control_points: [[0, 10, 1], [10, 10, 1]]}
  - {name: w, degree: 1, control_points: [[0, 0, 1], [0, 10, 1]]}
  - {name: mid, degree: 1, control_points: [[10, 0, 1], [10, 10, 1]]}
  - {name: s2, degree: 1, control_points: [[10, 0, 1], [20, 0, 1]]}
  - {name: n2, degree: 1, control_points: [[10, 10, 1], [20, 10, 1]]}
  - {name: e, degree: 1, control_points: [[20, 0, 1], [20, 10, 1]]}
patches:
  - {name: west, curves: [s1, n1, w, mid], grid: [5, 6]}
  - {name: east, curves: [s2, n2, mid, e], grid: [5, 8]}
