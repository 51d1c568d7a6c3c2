#!/usr/bin/env python3
"""examples/mesh_size_study.py as a user runs it: under two minutes, its CSV and plot complete, and
one of its rows equal to what `sbrm mesh` reports for the same options.

usage: check_example_study.py SBRM WORKDIR   (PYTHONPATH: the build tree's python folder)
"""
import csv
import json
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

SBRM, WORK = sys.argv[1], Path(sys.argv[2])
ROOT = Path(__file__).resolve().parents[2]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


if WORK.exists():
    shutil.rmtree(WORK)
WORK.mkdir(parents=True)
t0 = time.time()
p = subprocess.run([sys.executable, str(ROOT / "examples/mesh_size_study.py"), "-o", str(WORK / "study")],
                   capture_output=True, text=True)
wall = time.time() - t0
print(p.stdout)
if p.returncode != 0:
    fail(f"the study failed ({p.returncode}):\n{p.stderr}")
ru = resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = ru.ru_utime + ru.ru_stime  # the study and its mesher processes
print(f"wall time {wall:.1f} s, CPU time {cpu:.1f} s")
# Two minutes of work: the CPU time decides, since the wall time on a shared machine (ctest -j, other
# users) says more about the machine than about the study (52 s wall alone, 150 s under a full ctest -j2).
if cpu > 120:
    fail(f"the study took {cpu:.0f} s of CPU, more than two minutes")

rows = list(csv.DictReader(open(WORK / "study/mesh_size_study.csv")))
series = {}
for r in rows:
    series.setdefault(r["series"], []).append(r)
import sbrm  # noqa: E402

expect = {"TetGen": 3, "TetGen + improvement": 3}
if sbrm.cgal_mesh3:
    expect["CGAL Mesh_3"] = 3
if {k: len(v) for k, v in series.items()} != expect:
    fail(f"series {[(k, len(v)) for k, v in series.items()]}, expected {expect}")
for name, rs in series.items():
    tets = [int(r["tets"]) for r in rs]  # sizes decrease along the run: counts must grow
    if tets != sorted(tets) or len(set(tets)) != len(tets):
        fail(f"{name}: tet counts {tets} do not grow as the size shrinks")
    for r in rs:
        if not (0 <= float(r["fraction_aspect_above_6"]) <= 1 and 0 < float(r["dihedral_min_deg"]) < 90):
            fail(f"{name}: implausible row {r}")
        if name != "CGAL Mesh_3" and float(r["volume_rel_error_max"]) > 1e-12:
            fail(f"{name}: TetGen's region volumes are not exact: {r}")

# One row against the command line: the same options in a model file, meshed and measured by sbrm mesh.
row = series["TetGen + improvement"][0]
h = float(row["h_m"])
model = sbrm.load_model(ROOT / "data/paper/model.yaml")
model.set_option("mesh.target_edge_length", h)
model.set_option("mesh.tetgen.max_volume", h**3 / 8.5)
(WORK / "model.yaml").write_text(model.text)
c = subprocess.run([SBRM, "mesh", str(WORK / "model.yaml"), "-o", str(WORK / "cli")], capture_output=True, text=True)
if c.returncode != 0:
    fail(f"sbrm mesh failed:\n{c.stderr}")
rep = json.loads((WORK / "cli/report.json").read_text())
checks = [("tets", int(row["tets"]), rep["mesh"]["tets"]),
          ("fraction_aspect_above_6", float(row["fraction_aspect_above_6"]), rep["quality"]["aspect_ratio"]["fraction_above_6"]),
          ("dihedral_min_deg", float(row["dihedral_min_deg"]), rep["quality"]["dihedral_deg"]["min"]),
          ("wrong_sign_edges", int(row["wrong_sign_edges"]), rep["mesh_dual"]["wrong_sign_edges"])]
for k, a, b in checks:
    if not np.isclose(a, b, rtol=1e-9, atol=0):
        fail(f"h={h}: the study's {k} {a} differs from sbrm mesh's {b}")
print(f"h={h}: the study's row equals sbrm mesh's report.json ({row['tets']} tets)")

try:
    from PIL import Image
    img = np.asarray(Image.open(WORK / "study/mesh_size_study.png").convert("RGB")).astype(int)
except ImportError:
    fail("PIL (python3-pil, with python3-matplotlib) is missing")
nonwhite = np.mean(np.any(img < 245, axis=2))
if nonwhite < 0.03:
    fail(f"the plot is blank ({100 * nonwhite:.1f}% not white)")
# matplotlib's first three colours (one line per series) are on the plot.
for col in ((31, 119, 180), (255, 127, 14)):
    if np.count_nonzero(np.all(np.abs(img - col) <= 10, axis=2)) < 50:
        fail(f"the series colour {col} is not on the plot")
print(f"plot {img.shape[1]}x{img.shape[0]}, {100 * nonwhite:.1f}% not white")
print("ok")
