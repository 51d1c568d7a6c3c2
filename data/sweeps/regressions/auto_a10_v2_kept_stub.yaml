# A variant of data/paper/model_auto.yaml at 10 m amplitude (a sweep of model_auto like
# data/sweeps/paper-perturb.yaml, variant 2), written by sbrm batch. Its crossing s4|s6 runs 10-40 m
# east of c12; the part of s6 west of it lies partly west of x = 300, beyond s4's edge. sbrm kept
# that part (a hole along c25: PLC check open_edge) while it judged which half of s6 lies below s4
# from a point whose closest point on s4 was on s4's edge; the half is now probed straight across
# the crossing (meshing/intersections.cpp, probe). test/meshing/intersections_test.cpp pins it.
name: paper_auto
description: The paper's model with the lower and middle branches ending where they cross the upper horizon (computed, not drawn)
box:
  x: [0, 1000]
  y: [0, 500]
  z: [0, 600]
mesh:
  target_edge_length: 50
  tolerance: 1.0e-3
  curve_sampling: parameter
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
    control_points: [[0, 0, 300], [100, 0, 341.86753533698084], [200, 0, 339.36999653509935], [300, 0, 300]]
  - name: c10
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 500, 350], [100, 500, 323.8229677622376], [200, 500, 345.22231167551973], [300, 500, 300]]
  - name: c11
    degree: 2
    knots: [0, 0, 0, 1/4, 3/4, 1, 1, 1]
    control_points: [[0, 0, 300], [0, 150, 350.5274508270057], [0, 250, 397.47946940033694], [0, 400, 352.7560236757878], [0, 500, 350]]
  - name: c12
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [298.3561715539235, 209.6242753697022, 346.37642616255255], [302.00354712419096, 399.501975160291, 291.54125373260183], [300, 500, 300]]
  - name: c13
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [450, 0, 247.41795575098166], [600, 0, 244.37970876268986], [700, 0, 300]]
  - name: c14
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 300], [450, 500, 307.37995368611143], [600, 500, 310.5033835500874], [700, 500, 300]]
  - name: c15
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [709.9920359508495, 244.0638557128159, 315.48610225111423], [707.0252692855785, 344.8612850930353, 329.57213529656735], [700, 500, 300]]
  - name: c16
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [800, 0, 290.34575517164967], [900, 0, 304.6185148563731], [1000, 0, 300]]
  - name: c17
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 300], [800, 500, 289.6418312036888], [900, 500, 284.9375713406663], [1000, 500, 300]]
  - name: c18
    degree: 2
    knots: [0, 0, 0, 1/3, 1/2, 2/3, 1, 1, 1]
    control_points: [[1000, 0, 300], [1000, 100, 353.0569125152882], [1000, 200, 247.9984041152704], [1000, 300, 342.9530820872172], [1000, 400, 248.58546669686788], [1000, 500, 300]]
  - name: c19
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 304], [800, 0, 276.7833820388042], [900, 0, 217.61219337430978], [1000, 0, 200]]
  - name: c20
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 304], [800, 500, 232.6717201157423], [900, 500, 222.99852557795933], [1000, 500, 200]]
  - name: c21
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 200], [1000, 200, 211.27329186717304], [1000, 350, 171.92867074270146], [1000, 500, 200]]
  - name: c22
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 304], [500, 0, 157.81658903467053], [800, 0, 125.52225820971879], [1000, 0, 100]]
  - name: c23
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 304], [500, 500, 292.6622811768032], [800, 500, 237.8318054554134], [1000, 500, 100]]
  - name: c24
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 100], [1000, 200, 91.32256793578637], [1000, 400, 117.50425591639748], [1000, 500, 100]]
  - name: c25
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 304], [309.2492185705608, 197.9089844916242, 346.282131944232], [299.8201949377837, 402.1990867363279, 312.61940639667995], [300, 500, 304]]
  - name: c26
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 304], [697.4058386519673, 259.0885030894508, 326.79355933988285], [706.4836584257342, 342.98379692991256, 331.32310904236397], [700, 500, 304]]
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
intersections:
  - {surface: s6, ends_at: s4, keep: [500, 100, 100]}
  - {surface: s7, ends_at: s5, keep: [950, 100, 150]}
regions:
  - name: R0
    description: below s3 and s6
    seed: [100, 100, 100]
    porosity: 0.2
    kh: 50
    kv_kh: 0.1
  - name: R1
    description: above s3, s4, s5
    seed: [100, 100, 400]
    porosity: 0.2
    kh: 200
    kv_kh: 0.1
  - name: R2
    description: wedge between s6 and s4 + s7
    seed: [950, 100, 150]
    porosity: 0.2
    kh: 500
    kv_kh: 0.1
  - name: R3
    description: wedge between s7 and s5
    seed: [950, 100, 250]
    porosity: 0.2
    kh: 1000
    kv_kh: 0.1
wells:
  - name: INJ_SW
    type: injector
    model: dirichlet
    pressure: 100
    trajectory: {polyline: [[50, 50, 599], [50, 50, 1]]}
  - name: INJ_SE
    type: injector
    model: dirichlet
    pressure: 100
    trajectory: {polyline: [[950, 50, 599], [950, 50, 1]]}
  - name: INJ_NE
    type: injector
    model: dirichlet
    pressure: 100
    trajectory: {polyline: [[950, 450, 599], [950, 450, 1]]}
  - name: INJ_NW
    type: injector
    model: dirichlet
    pressure: 100
    trajectory: {polyline: [[50, 450, 599], [50, 450, 1]]}
  - name: PROD
    type: producer
    model: dirichlet
    pressure: 1
    trajectory:
      nurbs: {degree: 2, control_points: [[400, 250, 470], [520, 230, 380], [620, 300, 180]]}
simulation:
  end_time: 2.99808e7
  viscosity_water: 1.0
  viscosity_oil: 1.0
  swi: 0.2
  initial_sw: 0.2
  brooks_corey_lambda: 2.0
  pressure: fixed
