# Broken model: an empty curves list (and so no patches): said first, not as a box edge problem.
# expect: no curves
# expect: at least
name: layered_box
box: {x: [0, 100], y: [0, 50], z: [0, 30]}

mesh:
  target_edge_length: 10   # m

curves: []
patches: []
