# The robustness sweep of data/sweeps/paper-perturb.yaml on data/paper/model_auto.yaml, the paper's
# model whose pinch-outs sbrm computes (s6 ends at s4, s7 at s5, by rules): 200 perturbed variants
# at the same amplitudes and seed. The interior curves c12, c15 (the upper horizon's joins) and
# c25, c26 (the branches' west edges) move in x, y and z; the curves on the box sides in z only.
# Where paper-perturb's variants fail because two drawn curves cross on a side, here the crossing
# moves with the surfaces. What still fails is located: a crossing that leaves a patch through a
# curve it shares with a neighbour (s6 across c12 into s3, say), or cuts a corner off a patch,
# which sbrm does not cut yet (invalid_model, with the pair and the place).
# Run: build/apps/sbrm batch data/sweeps/paper-auto-perturb.yaml -o out/sweep-auto -j 2
name: paper-auto-perturb
stages: [check, mesh]     # no simulate: a paper-model waterflood takes minutes
mesher: tetgen
limits: {time: 300, memory: 4096}   # s per run; MiB address space per worker
keep: reports             # drop the mesh files (about 23 MB a run), keep every report.json
sweep:
  model: ../paper/model_auto.yaml
  seed: 2026
  perturb:
    - curves: [c12, c15, c25, c26]
      components: [x, y, z]
    - curves: [c9, c10, c11, c13, c14, c16, c17, c18, c19, c20, c21, c22, c23, c24]
      components: [z]
  amplitudes: [0, 1, 2, 5, 10, 20, 50, 100, 200, 400]   # m
  variants: 20             # per amplitude: 10 x 20 = 200 rows (the 20 at amplitude 0 are one run)
