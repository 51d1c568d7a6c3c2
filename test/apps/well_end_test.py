#!/usr/bin/python3
"""A well ending exactly on a flat top (test/data/wells/well_ends_on_top.yaml): both ends of each well
are crossings of the top and the bottom (wells.csv names the surface), and no tet of mesh.vtu is
flat (volumes recomputed with numpy from the file meshio reads).

Usage: well_end_test.py SBRM MODEL OUTDIR"""
import csv
import subprocess
import sys

import meshio
import numpy as np

sbrm, model, out = sys.argv[1:4]
p = subprocess.run([sbrm, "mesh", model, "-o", out, "--formats", "vtu"], capture_output=True, text=True)
if p.returncode != 0:
    sys.exit(f"sbrm mesh failed:\n{p.stdout}\n{p.stderr}")
rows = list(csv.DictReader(open(f"{out}/wells.csv")))
for well in ("INJ", "PROD"):
    nodes = [r for r in rows if r["name"] == well]
    ends = [nodes[0], nodes[-1]]
    surfaces = sorted(r["surface"] for r in ends)
    if surfaces != ["bottom", "top"]:
        sys.exit(f"well {well}: its end nodes lie on {surfaces}, expected ['bottom', 'top']: {ends}")
m = meshio.read(f"{out}/mesh.vtu")
tets = m.cells_dict["tetra"]
x = m.points[tets]
vol = np.abs(np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0])) / 6
edges = np.stack([x[:, a] - x[:, b] for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))], 1)
lmax = np.linalg.norm(edges, axis=2).max(axis=1)
flat = vol / lmax**3  # a regular tet has 0.118
print(f"{len(tets)} tets; smallest volume / longest edge^3 {flat.min():.3g}")
if flat.min() < 1e-6:
    sys.exit(f"a flat tet: volume / longest edge^3 = {flat.min():.3g} at {x[np.argmin(flat)].tolist()}")
print("ok")
