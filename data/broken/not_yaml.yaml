# Broken model: unbalanced brackets, so not YAML at all.
# expect: not valid YAML or JSON
box: {x: [0, 100], y: [0, 50]
curves: [[[
  - name: x
