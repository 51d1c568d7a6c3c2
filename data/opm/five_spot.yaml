# Quarter five-spot waterflood, sbrm against OPM Flow (issue #15).
# Written by test/opm/five_spot.py (a copy for reading: the test writes its own at run time). Schema: data/README.md.
name: five_spot
description: quarter five-spot against OPM Flow (test/opm/five_spot.py)
box: {x: [0, 200.0], y: [0, 200.0], z: [0, 10.0]}
mesh: {target_edge_length: 5.0}
curves:
- name: bottom_s
  degree: 1
  control_points: [[0, 0, 0], [200.0, 0, 0]]
- name: bottom_n
  degree: 1
  control_points: [[0, 200.0, 0], [200.0, 200.0, 0]]
- name: bottom_w
  degree: 1
  control_points: [[0, 0, 0], [0, 200.0, 0]]
- name: bottom_e
  degree: 1
  control_points: [[200.0, 0, 0], [200.0, 200.0, 0]]
- name: top_s
  degree: 1
  control_points: [[0, 0, 10.0], [200.0, 0, 10.0]]
- name: top_n
  degree: 1
  control_points: [[0, 200.0, 10.0], [200.0, 200.0, 10.0]]
- name: top_w
  degree: 1
  control_points: [[0, 0, 10.0], [0, 200.0, 10.0]]
- name: top_e
  degree: 1
  control_points: [[200.0, 0, 10.0], [200.0, 200.0, 10.0]]
patches:
- {name: bottom, role: bottom, curves: [bottom_s, bottom_n, bottom_w, bottom_e]}
- {name: top, role: top, curves: [top_s, top_n, top_w, top_e]}
regions:
- {name: sand, seed: [100, 100, 5], porosity: 0.2, kh: 100.0, kv_kh: 1.0, initial_sw: 0.2}
wells:
- name: INJ
  type: injector
  model: peaceman
  rate: 100.0
  rate_basis: surface
  pressure: 400.0
  radius: 0.1
  skin: 0.0
  trajectory:
    polyline: [[1.0, 1.0, 9.9], [1.0, 1.0, 0.1]]
- name: PROD
  type: producer
  model: peaceman
  pressure: 100.0
  radius: 0.1
  skin: 0.0
  trajectory:
    polyline: [[199.0, 199.0, 9.9], [199.0, 199.0, 0.1]]
simulation:
  end_time: 103680000.0
  viscosity_water: 1.0
  viscosity_oil: 1.0
  swi: 0.2
  initial_sw: 0.2
  brooks_corey_lambda: 2.0
  pressure: every_step
  outputs: 120
  gravity: false
