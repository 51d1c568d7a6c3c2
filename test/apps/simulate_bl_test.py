#!/usr/bin/python3
"""Buckley-Leverett validation of `sbrm simulate`, against an analytical solution computed here
(Welge's tangent construction, implemented independently of solver/buckley_leverett.cpp).
Usage: simulate_bl_test.py SBRM MODEL WORKDIR MAX_L1_M [COARSER_REPORT_JSON]
"""
import csv
import json
import os
import shutil
import subprocess
import sys

import meshio
import numpy as np
import yaml

sbrm, model_path, work, max_l1 = sys.argv[1:5]
coarser = sys.argv[5] if len(sys.argv) > 5 else None
out = os.path.join(work, "out")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
r = subprocess.run([sbrm, "simulate", model_path, "-o", out], capture_output=True, text=True, timeout=3000)
assert r.returncode == 0, f"sbrm simulate failed ({r.returncode}):\n{r.stderr}"
print(r.stdout)
model = yaml.safe_load(open(model_path))
sim = model["simulation"]
rep = json.load(open(os.path.join(out, "report.json")))
s = rep["simulation"]
for k in ("steps", "mass_balance_rel", "l1_error_m"):
    assert k in s, k
assert s["linear_solver"] in ("ldlt", "cg", "amg") and s["linear_solver_reason"], s
assert "wrong_sign_edges" in rep["dual"]
assert s["mass_balance_rel"] < 1e-10, s["mass_balance_rel"]
swi = sim.get("swi", 0.0)
assert s["sw_min"] >= swi - 1e-9 and s["sw_max"] <= 1 + 1e-9, (s["sw_min"], s["sw_max"])

# Independent analytical solution. Brooks-Corey (lambda = 2): krw = Se^4, kro = (1-Se)^2 (1-Se^2).
lam = sim.get("brooks_corey_lambda", 2.0)
mu_w, mu_o = sim["viscosity_water"], sim["viscosity_oil"]
def f(S):
    se = np.clip((S - swi) / (1 - swi), 0, 1)
    krw = se ** ((2 + 3 * lam) / lam)
    kro = (1 - se) ** 2 * (1 - se ** ((2 + lam) / lam))
    return (krw / mu_w) / (krw / mu_w + kro / mu_o)
def df(S, h=1e-7):
    return (f(np.minimum(S + h, 1)) - f(np.maximum(S - h, 0))) / (np.minimum(S + h, 1) - np.maximum(S - h, 0))
s0 = sim.get("initial_sw", swi)
grid = np.linspace(s0 + 1e-9, 1, 2000001)
chord = (f(grid) - f(s0)) / (grid - s0)
sf = grid[np.argmax(chord)]
phi = model["regions"][0]["porosity"]
u = sim["inflow"]["velocity"]
t = s["time_s"]
xf = u * t / phi * chord.max()
sb = np.linspace(sf, 1, 200001)  # behind the front, x(S) = u t f'(S) / phi, decreasing in S
xb = u * t / phi * df(sb)
def exact(x):
    if x > xf:
        return s0
    return float(np.interp(x, xb[::-1], sb[::-1]))
rows = list(csv.DictReader(open(os.path.join(out, "profile.csv"))))
x = np.array([float(r_["x_m"]) for r_ in rows])
v = np.array([float(r_["cv_volume_m3"]) for r_ in rows])
sw = np.array([float(r_["sw"]) for r_ in rows])
area = (model["box"]["y"][1] - model["box"]["y"][0]) * (model["box"]["z"][1] - model["box"]["z"][0])
assert abs(v.sum() - area * (model["box"]["x"][1] - model["box"]["x"][0])) < 1e-9 * v.sum()
l1 = float(np.sum(v * np.abs(sw - np.array([exact(xi - model["box"]["x"][0]) for xi in x]))) / area)
print(f"L1 error: ours {l1:.4f} m, sbrm's {s['l1_error_m']:.4f} m (front {xf:.3f} m, S_f {sf:.4f})")
assert abs(l1 - s["l1_error_m"]) < 2e-3 * max(l1, 1e-3) + 1e-6, (l1, s["l1_error_m"])
assert l1 <= float(max_l1), (l1, max_l1)
if coarser:
    other = json.load(open(coarser))["simulation"]["l1_error_m"]
    assert l1 < other, f"the finer mesh is not more accurate: {l1} vs {other}"

# The last snapshot, read by meshio, holds the same saturation.
pvd = open(os.path.join(out, "solution.pvd")).read()
last = pvd.split('file="')[-1].split('"')[0]
m = meshio.read(os.path.join(out, last))
assert np.allclose(m.point_data["sw"], sw, atol=1e-12)
assert m.cell_data_dict["velocity_m_per_s"]["tetra"].shape[1] == 3
# Total Darcy velocity ~ the injection velocity along x, everywhere (1D displacement).
ux = m.cell_data_dict["velocity_m_per_s"]["tetra"][:, 0]
assert abs(np.median(ux) / u - 1) < 0.05, np.median(ux) / u
