# Gravity segregation in a closed vertical column: sbrm against OPM Flow (issue #15).
# Written by test/opm/gravity_column.py (a copy for reading: the test writes its own at run time). Schema: data/README.md.
name: gravity_column
description: gravity segregation, water over oil, against OPM Flow (test/opm/gravity_column.py)
box: {x: [0, 0.5], y: [0, 0.5], z: [0, 10.0]}
mesh: {target_edge_length: 0.2}
curves:
- name: bottom_s
  degree: 1
  control_points: [[0, 0, 0], [0.5, 0, 0]]
- name: bottom_n
  degree: 1
  control_points: [[0, 0.5, 0], [0.5, 0.5, 0]]
- name: bottom_w
  degree: 1
  control_points: [[0, 0, 0], [0, 0.5, 0]]
- name: bottom_e
  degree: 1
  control_points: [[0.5, 0, 0], [0.5, 0.5, 0]]
- name: contact_s
  degree: 1
  control_points: [[0, 0, 5.0], [0.5, 0, 5.0]]
- name: contact_n
  degree: 1
  control_points: [[0, 0.5, 5.0], [0.5, 0.5, 5.0]]
- name: contact_w
  degree: 1
  control_points: [[0, 0, 5.0], [0, 0.5, 5.0]]
- name: contact_e
  degree: 1
  control_points: [[0.5, 0, 5.0], [0.5, 0.5, 5.0]]
- name: top_s
  degree: 1
  control_points: [[0, 0, 10.0], [0.5, 0, 10.0]]
- name: top_n
  degree: 1
  control_points: [[0, 0.5, 10.0], [0.5, 0.5, 10.0]]
- name: top_w
  degree: 1
  control_points: [[0, 0, 10.0], [0, 0.5, 10.0]]
- name: top_e
  degree: 1
  control_points: [[0.5, 0, 10.0], [0.5, 0.5, 10.0]]
patches:
- {name: bottom, role: bottom, curves: [bottom_s, bottom_n, bottom_w, bottom_e]}
- {name: contact, role: horizon, curves: [contact_s, contact_n, contact_w, contact_e]}
- {name: top, role: top, curves: [top_s, top_n, top_w, top_e]}
regions:
- {name: lower, seed: [0.25, 0.25, 2.5], porosity: 0.2, kh: 1000.0, kv_kh: 1.0, initial_sw: 0.1}
- {name: upper, seed: [0.25, 0.25, 7.5], porosity: 0.2, kh: 1000.0, kv_kh: 1.0, initial_sw: 1.0}
simulation:
  end_time: 5184000.0
  viscosity_water: 1.0
  viscosity_oil: 1.0
  swi: 0.1
  initial_sw: 0.1
  brooks_corey_lambda: 2.0
  pressure: every_step
  outputs: 120
  gravity: true
  density_water: 1000.0
  density_oil: 800.0
