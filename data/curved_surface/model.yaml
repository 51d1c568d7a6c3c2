# A strongly stretched curved Coons patch, like the paper's figure A.14: 3000 m along x, 1000 m
# along y, heights varying by some 200 m, on a 61 x 21 structured grid. Used by
# `sbrm surface data/curved_surface/model.yaml --patch stretched -o OUT` (paper appendix A):
# constrained Delaunay in parametric (u, v) coordinates against distance coordinates (eq. A.1).
# Schema: data/README.md.
name: curved_surface
box: {x: [0, 3000], y: [0, 1000], z: [0, 600]}
curves:
  - {name: south, degree: 2, knots: [0, 0, 0, 1/3, 2/3, 1, 1, 1],
     control_points: [[0, 0, 300], [750, 0, 450], [1500, 0, 200], [2250, 0, 420], [3000, 0, 310]]}
  - {name: north, degree: 2, knots: [0, 0, 0, 1/3, 2/3, 1, 1, 1],
     control_points: [[0, 1000, 260], [750, 1000, 180], [1500, 1000, 400], [2250, 1000, 250], [3000, 1000, 330]]}
  - {name: west, degree: 2, control_points: [[0, 0, 300], [0, 500, 150], [0, 1000, 260]]}
  - {name: east, degree: 2, control_points: [[3000, 0, 310], [3000, 500, 480], [3000, 1000, 330]]}
patches:
  - {name: stretched, role: horizon, curves: [south, north, west, east], grid: [61, 21]}
