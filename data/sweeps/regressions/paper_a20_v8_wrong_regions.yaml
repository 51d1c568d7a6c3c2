# Variant a=20 v=8 of data/sweeps/paper-perturb.yaml (seed 2026), written by sbrm batch. It passes the
# exact PLC check, and TetGen (-pq1.8/14AmQ) meshes it, but 379 tets (141 m^3) near the north end of
# the Y-junction c12 (x 303..335, y 480..498, z 296..299), where s4 and s6 meet at a very small angle,
# carry region R2 while they lie in R0 or R1: the region volumes differ from the exact PLC volumes by
# 5.7e-6 relative (1e-14 on every other variant). sbrm batch reports it as mesher_error: region_volumes.
# TetGen's program on the written model.poly does the same without -Y (-pAQ: 7 m^3 off, -pq1.8/14AQ:
# 163 m^3; also with -T1e-16), and nothing with -pYAQ: it is TetGen's facet recovery with Steiner
# points on these nearly tangent facets. With mesh.tetgen.keep_surface: true (-Y) sbrm meshes it with
# exact region volumes (2e-15). The wedge R2 is nearly closed there: 1 m east of c12 at y = 489, s4
# lies 17 micrometres above s6 (a wedge angle of about 0.001 degrees), closer than the tolerance of
# sbrm's conformity check (1e-6 of the box diagonal, 1.2 mm), which therefore cannot see it.
name: paper
description: Surface-based reservoir model of the paper, four regions, Y-junctions along c12 and c15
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
    control_points: [[0, 0, 300], [100, 0, 358.91813806664743], [200, 0, 348.93800053883393], [300, 0, 300]]
  - name: c10
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[0, 500, 350], [100, 500, 310.202525845166], [200, 500, 330.8354082669942], [300, 500, 300]]
  - name: c11
    degree: 2
    knots: [0, 0, 0, 1/4, 3/4, 1, 1, 1]
    control_points: [[0, 0, 300], [0, 150, 358.86356611033415], [0, 250, 407.3803707858604], [0, 400, 356.14291732799614], [0, 500, 350]]
  - name: c12
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [315.0007398220845, 201.66564706024644, 361.6387096233293], [309.97761141383677, 394.01246437795226, 295.6257942847777], [300, 500, 300]]
  - name: c13
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [450, 0, 251.1364054027574], [600, 0, 257.78269137571687], [700, 0, 300]]
  - name: c14
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 300], [450, 500, 282.1622580113151], [600, 500, 326.14836512140704], [700, 500, 300]]
  - name: c15
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [707.2469373830218, 230.32913709979246, 321.6793817852457], [694.611147278831, 359.2149058262648, 307.9147410874331], [700, 500, 300]]
  - name: c16
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [800, 0, 304.8633658230891], [900, 0, 291.73628621960194], [1000, 0, 300]]
  - name: c17
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 300], [800, 500, 280.51126870019084], [900, 500, 271.470399240064], [1000, 500, 300]]
  - name: c18
    degree: 2
    knots: [0, 0, 0, 1/3, 1/2, 2/3, 1, 1, 1]
    control_points: [[1000, 0, 300], [1000, 100, 364.2065045258852], [1000, 200, 239.4350888756001], [1000, 300, 339.3429058508966], [1000, 400, 242.09753513721415], [1000, 500, 300]]
  - name: c19
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 0, 300], [800, 0, 265.3303354798778], [900, 0, 190.35325558949756], [1000, 0, 200]]
  - name: c20
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[700, 500, 300], [800, 500, 212.04939874425656], [900, 500, 215.0890419411404], [1000, 500, 200]]
  - name: c21
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 200], [1000, 200, 206.16479343970022], [1000, 350, 189.54710166271843], [1000, 500, 200]]
  - name: c22
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 0, 300], [500, 0, 150.00126269567096], [800, 0, 115.08273478334007], [1000, 0, 100]]
  - name: c23
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[300, 500, 300], [500, 500, 281.78898658351903], [800, 500, 223.18459413912302], [1000, 500, 100]]
  - name: c24
    degree: 2
    knots: [0, 0, 0, 1/2, 1, 1, 1]
    control_points: [[1000, 0, 100], [1000, 200, 94.03587520407287], [1000, 400, 113.63034211299237], [1000, 500, 100]]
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
    curves: [c22, c23, c12, c24]
    grid: [20, 20]
  - name: s7
    description: middle branch (x 700..1000)
    role: horizon
    curves: [c19, c20, c15, c21]
    grid: [10, 20]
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
    pressure: 100
    trajectory: {polyline: [[50, 50, 599], [50, 50, 1]]}
  - name: INJ_SE
    type: injector
    pressure: 100
    trajectory: {polyline: [[950, 50, 599], [950, 50, 1]]}
  - name: INJ_NE
    type: injector
    pressure: 100
    trajectory: {polyline: [[950, 450, 599], [950, 450, 1]]}
  - name: INJ_NW
    type: injector
    pressure: 100
    trajectory: {polyline: [[50, 450, 599], [50, 450, 1]]}
  - name: PROD
    type: producer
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
