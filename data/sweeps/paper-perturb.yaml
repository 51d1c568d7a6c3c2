# Geometry robustness sweep of the paper's model (issue #7): 200 perturbed variants at growing
# amplitudes. Every variant v draws one set of seeded random offsets in [-1, 1] per moved
# coordinate and scales it by each amplitude, so the 20 rows of a variant show at which amplitude
# that variant starts to fail. Only interior control points move: a curve's two ends, where it
# meets other curves (patch corners, Y-junctions), stay fixed, so the patches still close.
#   c12 (x = 300) and c15 (x = 700) are the two interior curves, where the horizon branches meet
#   (Y-junctions): they move in x, y and z.
#   The horizon curves on the box sides move in z only, so they stay on their side planes.
# The box is 1000 x 500 x 600 m; the horizons lie at z 100..400, the bottom at 0..80 and the top at
# 450..600. Measured (README.md): nothing fails up to 5 m; from 10 m on, curves that leave the
# Y-junction ends together (c14 and c23, c16 and c19) cross on the sides (a side's constrained
# Delaunay triangulation cannot take them: invalid_model); from 50 m on, patches cross and regions
# merge (plc_check_failed); from 200 m on, every variant has curves leaving the box. A healthy
# pipeline turns every failure into invalid_model or plc_check_failed, caught before TetGen; the
# variant at 20 m that TetGen once meshed into the wrong regions (data/sweeps/regressions/) is now a
# plc_check_failed: thin_wedge. Measured 2026-12-24: 114 ok, 81 invalid_model, 5 plc_check_failed.
# Run: build/apps/sbrm batch data/sweeps/paper-perturb.yaml -o out/sweep -j 2
#   (2 min 21 s on a quiet 2-core machine, 5 min 30 s on a busy one)
# Format: data/README.md, "Batch manifests".
name: paper-perturb
stages: [check, mesh]     # no simulate: a paper-model waterflood takes minutes
mesher: tetgen
limits: {time: 300, memory: 4096}   # s per run; MiB address space per worker
keep: reports             # drop the mesh files (about 23 MB a run), keep every report.json
sweep:
  model: ../paper/model.yaml
  seed: 2026
  perturb:
    - curves: [c12, c15]
      components: [x, y, z]
    - curves: [c9, c10, c11, c13, c14, c16, c17, c18, c19, c20, c21, c22, c23, c24]
      components: [z]
  amplitudes: [0, 1, 2, 5, 10, 20, 50, 100, 200, 400]   # m
  variants: 20             # per amplitude: 10 x 20 = 200 rows (the 20 at amplitude 0 are one run)
