#!/usr/bin/python3
"""Appendix A: on a strongly stretched patch, constrained Delaunay in distance coordinates gives
at least 95% of triangles with aspect ratio below 2, clearly more than parametric coordinates.
meshio reads both meshes back; the aspect ratios are recomputed here from the 3D points.
Usage: curved_surface_test.py SBRM MODEL PATCH WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import meshio
import numpy as np

sbrm, model, patch, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
r = subprocess.run([sbrm, "surface", model, "--patch", patch, "-o", work], capture_output=True, text=True, timeout=300)
assert r.returncode == 0, r.stderr
for f in ("surface_parametric.vtu", "surface_distance.vtu", "aspect_ratio.csv", "aspect_ratio.json", "aspect_ratio.svg", "report.json"):
    assert os.path.isfile(os.path.join(work, f)), f
summary = json.load(open(os.path.join(work, "aspect_ratio.json")))


def aspect(points, tris):
    a = np.linalg.norm(points[tris[:, 1]] - points[tris[:, 2]], axis=1)
    b = np.linalg.norm(points[tris[:, 0]] - points[tris[:, 2]], axis=1)
    c = np.linalg.norm(points[tris[:, 0]] - points[tris[:, 1]], axis=1)
    s = 0.5 * (a + b + c)
    return a * b * c / (8 * (s - a) * (s - b) * (s - c))


frac = {}
for kind in ("parametric", "distance"):
    m = meshio.read(os.path.join(work, f"surface_{kind}.vtu"))
    tris = m.cells_dict["triangle"]
    assert len(tris) == summary[kind]["triangles"]
    ar = aspect(m.points, tris)
    assert np.all(ar >= 1 - 1e-9), ar.min()
    assert np.allclose(ar, m.cell_data_dict["aspect_ratio"]["triangle"], rtol=1e-9)
    frac[kind] = float(np.mean(ar < 2))
    assert abs(frac[kind] - summary[kind]["fraction_below_2"]) < 1e-12
    assert sum(summary[kind]["histogram"]["counts"]) == len(tris)

print(f"fraction of triangles with aspect ratio below 2: parametric {frac['parametric']:.3f}, distance {frac['distance']:.3f}")
assert frac["distance"] >= 0.95, frac
assert frac["parametric"] <= frac["distance"] - 0.2, frac
