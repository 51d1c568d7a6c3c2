# 1D Buckley-Leverett displacement at rate control: sbrm against OPM Flow and Welge (issue #15).
# Written by test/opm/buckley_leverett_rate.py (a copy for reading: the test writes its own at run time). Schema: data/README.md.
name: buckley_leverett_rate
description: 1D Buckley-Leverett at rate control against OPM Flow (test/opm/buckley_leverett_rate.py)
box: {x: [0, 100.0], y: [0, 2.0], z: [0, 1.0]}
mesh: {target_edge_length: 0.5}
curves:
- name: bottom_s
  degree: 1
  control_points: [[0, 0, 0], [100.0, 0, 0]]
- name: bottom_n
  degree: 1
  control_points: [[0, 2.0, 0], [100.0, 2.0, 0]]
- name: bottom_w
  degree: 1
  control_points: [[0, 0, 0], [0, 2.0, 0]]
- name: bottom_e
  degree: 1
  control_points: [[100.0, 0, 0], [100.0, 2.0, 0]]
- name: top_s
  degree: 1
  control_points: [[0, 0, 1.0], [100.0, 0, 1.0]]
- name: top_n
  degree: 1
  control_points: [[0, 2.0, 1.0], [100.0, 2.0, 1.0]]
- name: top_w
  degree: 1
  control_points: [[0, 0, 1.0], [0, 2.0, 1.0]]
- name: top_e
  degree: 1
  control_points: [[100.0, 0, 1.0], [100.0, 2.0, 1.0]]
patches:
- {name: bottom, role: bottom, curves: [bottom_s, bottom_n, bottom_w, bottom_e]}
- {name: top, role: top, curves: [top_s, top_n, top_w, top_e]}
regions:
- {name: sand, seed: [50, 1, 0.5], porosity: 0.2, kh: 1000.0, kv_kh: 1.0, initial_sw: 0.2}
wells:
- name: INJ
  type: injector
  model: peaceman
  rate: 1.0
  rate_basis: surface
  pressure: 400.0
  radius: 0.01
  skin: 0.0
  trajectory:
    polyline: [[0.5, 1.0, 0.9], [0.5, 1.0, 0.1]]
- name: PROD
  type: producer
  model: peaceman
  pressure: 100.0
  radius: 0.01
  skin: 0.0
  trajectory:
    polyline: [[99.5, 1.0, 0.9], [99.5, 1.0, 0.1]]
simulation:
  end_time: 3888000.0
  viscosity_water: 1.0
  viscosity_oil: 2.0
  swi: 0.2
  initial_sw: 0.2
  brooks_corey_lambda: 2.0
  pressure: every_step
  outputs: 90
  gravity: false
