#!/usr/bin/python3
"""End-to-end test of `sbrm build`, judged by outside readers and an independent implementation.

meshio (Debian's python3-meshio) reads curves.vtu and patches.vtu back; the counts must match the
patch grids of the model file (read with PyYAML), and every point must match an independent
Cox-de Boor evaluation of the model's NURBS curves and of the Coons patch formula (paper eq. 3).
Usage: build_readback_test.py SBRM MODEL WORKDIR
"""
import itertools
import json
import os
import shutil
import subprocess
import sys
from fractions import Fraction

import meshio
import numpy as np
import yaml

sbrm, model_path, work = sys.argv[1:4]
out = os.path.join(work, "out")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

r = subprocess.run([sbrm, "build", model_path, "-o", out], capture_output=True, text=True, timeout=120)
assert r.returncode == 0, f"sbrm build failed ({r.returncode}):\n{r.stderr}"
assert r.stderr == "", r.stderr
assert sorted(f for f in os.listdir(out) if f != ".sbrm-files.json") == ["curves.vtu", "index.html", "model.poly", "patches.vtu", "report.json", "surface.vtu",
                                   "surfaces.svg"], os.listdir(out)

model = yaml.safe_load(open(model_path))
report = json.load(open(os.path.join(out, "report.json")))
assert model.get("mesh", {}).get("curve_sampling") == "parameter", "this test needs uniform parameter sampling"


def num(v):
    return float(Fraction(v)) if isinstance(v, str) else float(v)


class Curve:
    def __init__(self, d):
        self.p = d["degree"]
        self.P = np.array(d["control_points"], dtype=float)
        n = len(self.P)
        self.w = np.array(d.get("weights", [1.0] * n), dtype=float)
        if "knots" in d:
            self.U = [num(k) for k in d["knots"]]
        else:
            inner = n - self.p - 1
            self.U = [0.0] * (self.p + 1) + [j / (inner + 1) for j in range(1, inner + 1)] + [1.0] * (self.p + 1)

    def basis(self, i, p, u):
        """Cox-de Boor recursion (independent of the C++ de Boor / A2.2 code)."""
        U = self.U
        if p == 0:
            last = u == U[-1] and U[i] < U[i + 1] and U[i + 1] == U[-1]
            return 1.0 if (U[i] <= u < U[i + 1]) or last else 0.0
        a = 0.0 if U[i + p] == U[i] else (u - U[i]) / (U[i + p] - U[i]) * self.basis(i, p - 1, u)
        b = 0.0 if U[i + p + 1] == U[i + 1] else (U[i + p + 1] - u) / (U[i + p + 1] - U[i + 1]) * self.basis(i + 1, p - 1, u)
        return a + b

    def __call__(self, t):
        u = self.U[self.p] + t * (self.U[-self.p - 1] - self.U[self.p])
        N = np.array([self.basis(i, self.p, u) for i in range(len(self.P))]) * self.w
        return (N[:, None] * self.P).sum(0) / N.sum()


curves = {c["name"]: Curve(c) for c in model["curves"]}
names = [c["name"] for c in model["curves"]]

# Expected sample counts: v-edges carry nu points, u-edges nv (each model patch fixes its grid).
count = {}
for p in model["patches"]:
    nu, nv = p["grid"]
    for k, c in enumerate(p["curves"]):
        n = nu if k < 2 else nv
        assert count.setdefault(c, n) == n, f"model itself inconsistent at {c}"

cm = meshio.read(os.path.join(out, "curves.vtu"))
lines = cm.cells_dict["line"]
cid = cm.cell_data_dict["curve_id"]["line"]
assert len(lines) == sum(count[c] - 1 for c in names if c in count), len(lines)
assert len(cm.points) == report["counts"]["curve_points"]
for k, name in enumerate(names):
    segs = lines[cid == k]
    assert len(segs) == count[name] - 1, (name, len(segs))
    pts = cm.points[np.concatenate([segs[:, 0], segs[-1:, 1]])]
    for i, x in enumerate(pts):
        exact = curves[name](i / (count[name] - 1))
        assert np.abs(x - exact).max() < 1e-9, (name, i, x, exact)

pm = meshio.read(os.path.join(out, "patches.vtu"))
quads = pm.cells_dict["quad"]
pid = pm.cell_data_dict["patch_id"]["quad"]
assert len(quads) == sum((p["grid"][0] - 1) * (p["grid"][1] - 1) for p in model["patches"])
assert len(quads) == report["counts"]["patch_quads"]
for k, p in enumerate(model["patches"]):
    nu, nv = p["grid"]
    cq = quads[pid == k]
    assert len(cq) == (nu - 1) * (nv - 1), (p["name"], len(cq))
    c = [curves[n] for n in p["curves"]]
    # Orientation found here independently: the v=0 curve fixes u; reverse others to meet it.
    best = None
    for rev in itertools.product([False, True], repeat=3):
        f = [c[0]] + [(lambda cc, r: (lambda t: cc(1 - t) if r else cc(t)))(cc, r) for cc, r in zip(c[1:], rev)]
        gap = max(np.linalg.norm(f[0](0) - f[2](0)), np.linalg.norm(f[0](1) - f[3](0)),
                  np.linalg.norm(f[1](0) - f[2](1)), np.linalg.norm(f[1](1) - f[3](1)))
        if best is None or gap < best[0]:
            best = (gap, f)
    B, T, L, R = best[1]
    P00, P10, P01, P11 = B(0), B(1), T(0), T(1)
    pts = pm.points
    # quad (i,j) has corners (i,j), (i+1,j), (i+1,j+1), (i,j+1), numbered row by row
    for j in range(nv - 1):
        for i in range(nu - 1):
            q = cq[i + (nu - 1) * j]
            for (di, dj), node in zip([(0, 0), (1, 0), (1, 1), (0, 1)], q):
                u, v = (i + di) / (nu - 1), (j + dj) / (nv - 1)
                exact = ((1 - u) * L(v) + u * R(v) + (1 - v) * B(u) + v * T(u)
                         - ((1 - u) * (1 - v) * P00 + u * (1 - v) * P10 + (1 - u) * v * P01 + u * v * P11))
                assert np.abs(pts[node] - exact).max() < 1e-8, (p["name"], i, j, pts[node], exact)

# surface.vtu: the hybrid mesh, quads on the patches (the same grids) and triangles on the sides.
sm = meshio.read(os.path.join(out, "surface.vtu"))
sq, st = sm.cells_dict["quad"], sm.cells_dict["triangle"]
plc = report["plc"]
assert len(sq) == len(quads) == plc["surface_quads"], (len(sq), len(quads))
assert len(st) == plc["surface_triangles"], len(st)
sid = sm.cell_data_dict["surface_id"]
n_patches = len(model["patches"])
assert set(np.unique(sid["quad"])) == set(range(n_patches))
assert set(np.unique(sid["triangle"])) == set(range(n_patches, n_patches + 4))
for f in ("region_front", "region_back"):
    for kind in ("quad", "triangle"):
        vals = sm.cell_data_dict[f][kind]
        assert vals.min() >= -1 and vals.max() < len(model["regions"]), (f, kind)
# every side triangle has the outside (-1) on its front (outward normal) side
assert (sm.cell_data_dict["region_front"]["triangle"] == -1).all()
assert (sm.cell_data_dict["region_back"]["triangle"] >= 0).all()
assert 2 * len(sq) + len(st) == plc["triangles"]

print(f"ok: {len(lines)} curve segments and {len(quads)} quads read back by meshio {meshio.__version__}, "
      f"every point within 1e-8 m of an independent evaluation")
