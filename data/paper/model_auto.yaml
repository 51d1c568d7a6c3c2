# The paper's model (data/paper/model.yaml) with its pinch-outs computed instead of drawn. The lower
# branch s6 and the middle branch s7 no longer end on the hand-made curves c12 (x = 300) and c15
# (x = 700): their west edges are c12 and c15 raised by 4 m (c25, c26), and the first control
# point of each of their curves on the box sides (c19, c20, c22, c23) by the same 4 m. Each then
# lies above the upper horizon next to its west edge and crosses it a few metres to a few tens of
# metres east (s6 crosses s4, s7 crosses s5); the rules below make each branch end there and keep
# its part below. sbrm computes both crossings on the smooth surfaces and cuts s4, s5, s6 and s7
# along them (meshing/intersections.hpp); the upper horizon s3-s4-s5 keeps its given joins c12
# and c15. The regions are the paper's four with the same neighbours; the other curves, patches,
# regions and wells are the paper's.
name: paper_auto
description: The paper's model with the lower and middle branches ending where they cross the upper horizon (computed, not drawn)

box:            # the vertical sides are the planes x = 0, 1000 and y = 0, 500
  x: [0, 1000]
  y: [0, 500]
  z: [0, 600]   # vertical extent; the top (s2) and bottom (s1) are patches inside it

mesh:
  target_edge_length: 50   # m; the patch grids below fix the counts on their curves
  tolerance: 1.0e-3        # m; curve ends closer than this meet
  curve_sampling: parameter  # uniform in the curve parameter, as the paper's script (linspace)
  # TetGen -q1.8/14 instead of the paper's -q1.5/10: measured on this model with its wells,
  # 94,379 tets with 5.1% of aspect ratio above 6 (the paper's switches: 99,977 tets, 5.6%).
  tetgen: {radius_edge: 1.8, min_dihedral: 14}

curves:
  - name: c1
    degree: 2
    knots: [0, 0, 0, 1/3, 1/2, 2/3, 1, 1, 1]
    control_points: [[0, 0, 10], [200, 0, 20], [400, 0, 50], [600, 0, 40], [800, 0, 70], [1000, 0, 0]]
  - name: c2
    degree: 2
    knots: [0, 0, 0, 1/3, 2/3, 1, 1, 1]
    control_points: [[0, 500, 0], [250, 500, 50], [500, 500, 80], [750, 500, 60], [1000, 500, 0]]
  - name: c3
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 0, 10], [0, 200, 0], [0, 400, 50], [0, 500, 0]]
  - name: c4
    degree: 2
    knots: [0, 0, 0, 1/4, 3/4, 1, 1, 1]
    control_points: [[1000, 0, 0], [1000, 150, 30], [1000, 250, 30], [1000, 400, 50], [1000, 500, 0]]
  - name: c5
    degree: 2
    knots: [0, 0, 0, 1/3, 1/2, 2/3, 1, 1, 1]
    control_points: [[0, 0, 500], [200, 0, 500], [400, 0, 500], [600, 0, 450], [800, 0, 550], [1000, 0, 500]]
  - name: c6
    degree: 2
    knots: [0, 0, 0, 1/3, 2/3, 1, 1, 1]
    control_points: [[0, 500, 500], [250, 500, 500], [500, 500, 600], [750, 500, 600], [1000, 500, 500]]
  - name: c7
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 0, 500], [0, 200, 550], [0, 400, 500], [0, 500, 500]]
  - name: c8
    degree: 2
    knots: [0, 0, 0, 1/4, 3/4, 1, 1, 1]
    control_points: [[1000, 0, 500], [1000, 150, 450], [1000, 250, 550], [1000, 400, 450], [1000, 500, 500]]
  - name: c9
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 0, 300], [100, 0, 350], [200, 0, 330], [300, 0, 300]]
  - name: c10
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 500, 350], [100, 500, 330], [200, 500, 350], [300, 500, 300]]
  - name: c11
    degree: 2
    knots: [0, 0, 0, 1/4, 3/4, 1, 1, 1]
    control_points: [[0, 0, 300], [0, 150, 350], [0, 250, 400], [0, 400, 350], [0, 500, 350]]
  - name: c12
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [300, 200, 350], [300, 400, 300], [300, 500, 300]]
  - name: c13
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [450, 0, 250], [600, 0, 250], [700, 0, 300]]
  - name: c14
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 300], [450, 500, 300], [600, 500, 320], [700, 500, 300]]
  - name: c15
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [700, 250, 320], [700, 350, 320], [700, 500, 300]]
  - name: c16
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [800, 0, 290], [900, 0, 310], [1000, 0, 300]]
  - name: c17
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 300], [800, 500, 290], [900, 500, 280], [1000, 500, 300]]
  - name: c18
    degree: 2
    knots: [0, 0, 0, 1/3, 1/2, 2/3, 1, 1, 1]
    control_points: [[1000, 0, 300], [1000, 100, 350], [1000, 200, 250], [1000, 300, 350], [1000, 400, 250], [1000, 500, 300]]
  - name: c19
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 304], [800, 0, 280], [900, 0, 210], [1000, 0, 200]]
  - name: c20
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 304], [800, 500, 230], [900, 500, 220], [1000, 500, 200]]
  - name: c21
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 200], [1000, 200, 220], [1000, 350, 180], [1000, 500, 200]]
  - name: c22
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 304], [500, 0, 150], [800, 0, 125], [1000, 0, 100]]
  - name: c23
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 304], [500, 500, 290], [800, 500, 230], [1000, 500, 100]]
  - name: c24
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 100], [1000, 200, 90], [1000, 400, 120], [1000, 500, 100]]
  - name: c25      # the lower branch's west edge: c12 raised by 4 m, so s6 no longer ends on c12
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 304], [300, 200, 354], [300, 400, 304], [300, 500, 304]]
  - name: c26      # the middle branch's west edge: c15 raised by 4 m, so s7 no longer ends on c15
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 304], [700, 250, 324], [700, 350, 324], [700, 500, 304]]

# coons(v=0, v=1, u=0, u=1), the NURBS Toolbox order; grid = points along u and along v,
# as sampled by the paper's script.
patches:
  - name: s1
    description: bottom
    role: bottom
    curves: [c1, c2, c3, c4]
    grid: [20, 20]
  - name: s2
    description: top
    role: top
    curves: [c5, c6, c7, c8]
    grid: [20, 20]
  - name: s3
    description: horizon west (x 0..300)
    role: horizon
    curves: [c9, c10, c11, c12]
    grid: [10, 20]
  - name: s4
    description: upper branch (x 300..700)
    role: horizon
    curves: [c13, c14, c12, c15]
    grid: [10, 20]
  - name: s5
    description: upper branch east (x 700..1000)
    role: horizon
    curves: [c16, c17, c15, c18]
    grid: [10, 20]
  - name: s6
    description: lower branch (x 300..1000)
    role: horizon
    curves: [c22, c23, c25, c24]
    grid: [20, 20]
  - name: s7
    description: middle branch (x 700..1000)
    role: horizon
    curves: [c19, c20, c26, c21]
    grid: [10, 20]

# Region seeds of the script. Properties: kh differs between regions, kv/kh = 0.1, porosity 0.2.
intersections:   # the lower and middle branches end where they cross the upper horizon
  - {surface: s6, ends_at: s4, keep: [500, 100, 100]}   # s6 keeps its part below s4
  - {surface: s7, ends_at: s5, keep: [950, 100, 150]}   # s7 keeps its part below s5

regions:
  - name: R0
    description: below s3 and s6
    seed: [100, 100, 100]
    porosity: 0.2
    kh: 50        # mD
    kv_kh: 0.1
  - name: R1
    description: above s3, s4, s5
    seed: [100, 100, 400]
    porosity: 0.2
    kh: 200        # mD
    kv_kh: 0.1
  - name: R2
    description: wedge between s6 and s4 + s7
    seed: [950, 100, 150]
    porosity: 0.2
    kh: 500        # mD
    kv_kh: 0.1
  - name: R3
    description: wedge between s7 and s5
    seed: [950, 100, 250]
    porosity: 0.2
    kh: 1000        # mD
    kv_kh: 0.1

# Wells (paper section 5.1): four injectors near the corners penetrating the entire formation,
# and one curved producer inside (a quadratic NURBS trajectory). Pressures as in the paper.
wells:
  - name: INJ_SW
    type: injector
    model: dirichlet   # the paper's wells: nodes held at the pressure
    pressure: 100   # bar
    trajectory: {polyline: [[50, 50, 599], [50, 50, 1]]}
  - name: INJ_SE
    type: injector
    model: dirichlet   # the paper's wells: nodes held at the pressure
    pressure: 100
    trajectory: {polyline: [[950, 50, 599], [950, 50, 1]]}
  - name: INJ_NE
    type: injector
    model: dirichlet   # the paper's wells: nodes held at the pressure
    pressure: 100
    trajectory: {polyline: [[950, 450, 599], [950, 450, 1]]}
  - name: INJ_NW
    type: injector
    model: dirichlet   # the paper's wells: nodes held at the pressure
    pressure: 100
    trajectory: {polyline: [[50, 450, 599], [50, 450, 1]]}
  - name: PROD
    type: producer
    model: dirichlet   # the paper's wells: nodes held at the pressure
    pressure: 1     # bar
    trajectory:
      nurbs: {degree: 2, control_points: [[400, 250, 470], [520, 230, 380], [620, 300, 180]]}

# The paper's model run (section 5.2): viscosity 1 cP, S_iw = 0.2, initial S_w = S_iw, pressure
# solved once and kept fixed, saturation shown after 347 days.
simulation:
  end_time: 2.99808e7     # s (347 days)
  viscosity_water: 1.0    # cP
  viscosity_oil: 1.0      # cP
  swi: 0.2
  initial_sw: 0.2
  brooks_corey_lambda: 2.0
  pressure: fixed
