#!/usr/bin/python3
"""A valid model of the hostile-input corpus (data/hostile/) meshes, and its region volumes, summed
here from mesh.vtu's tets with numpy, equal the volumes its header states ("# volume: REGION V",
known by construction) to 1e-9; its "# warning: TEXT" lines must appear on stderr.
Usage: valid_model_test.py SBRM MODEL WORKDIR
"""
import os
import shutil
import subprocess
import sys

import meshio
import numpy as np

sbrm, model, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
out = os.path.join(work, "out")
raw = open(model, "rb").read()
text = raw.decode("utf-16") if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else raw.decode("utf-8-sig")
volumes = {}
warnings = []
for line in text.splitlines():
    if line.startswith("# volume: "):
        name, v = line[len("# volume: "):].split()
        volumes[name] = float(v)
    if line.startswith("# warning: "):
        warnings.append(line[len("# warning: "):])
assert volumes, f"{model} states no '# volume:' line"
r = subprocess.run([sbrm, "mesh", model, "-o", out], capture_output=True, text=True, timeout=600)
print(r.stdout, r.stderr)
assert r.returncode == 0, (r.returncode, r.stderr)
for w in warnings:
    assert w in r.stderr, f"expected the warning '{w}' on stderr"
if not warnings:
    assert "warning" not in r.stderr, r.stderr
m = meshio.read(os.path.join(out, "mesh.vtu"))
tets = m.cells_dict["tetra"]
p = m.points[tets]
vol = np.abs(np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])) / 6
region = m.cell_data_dict["region"]["tetra"]
import json
names = [x["name"] for x in json.load(open(os.path.join(out, "report.json")))["plc"]["regions"]]
assert sorted(names) == sorted(volumes), (names, volumes)
for k, name in enumerate(names):
    got = vol[region == k].sum()
    print(name, got, volumes[name])
    assert abs(got - volumes[name]) <= 1e-9 * volumes[name], (name, got, volumes[name])
