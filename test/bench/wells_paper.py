#!/usr/bin/python3
"""The wells issue's timing target (issue 15): the paper's model for its 347 days with its wells
as published (Dirichlet nodes at 100 and 1 bar) and with rate-controlled Peaceman wells, the
simulation wall time of both (report.json timings.simulation_s) and their ratio.

Usage: wells_paper.py SBRM OUTDIR

The Peaceman run's injectors are at the water rates the Dirichlet run's injectors averaged over
the run (its production.csv: cumulative injected over the time), at surface conditions (B = 1),
with a maximum of 1000 bar (with 100 bar, the paper's, every injector reaches it at once and runs
at pressure: the well index's resistance is what the Dirichlet nodes leave out); the producer at a
BHP of 1 bar. So both runs move the same water, the Peaceman injectors at rate control.
Prints one JSON line per run and the ratio; writes OUTDIR/wells_paper.json.
"""
import csv
import json
import os
import re
import subprocess
import sys

sbrm, out = sys.argv[1], sys.argv[2]
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
os.makedirs(out, exist_ok=True)
paper = os.path.join(root, "data", "paper", "model.yaml")


def run(model, name):
    d = os.path.join(out, name)
    p = subprocess.run([sbrm, "simulate", model, "-o", d, "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{name}: sbrm simulate failed:\n{p.stdout}\n{p.stderr}")
    rep = json.load(open(os.path.join(d, "report.json")))
    sim = rep["simulation"]
    fig = {
        "run": name,
        "simulation_s": rep["timings"]["simulation_s"],
        "steps": sim["steps"],
        "mass_balance_rel": sim["mass_balance_rel"],
        "water_injected_m3": sim["water_injected_m3"],
        "water_produced_m3": sim["water_produced_m3"],
        "field_cum_oil_sm3": sim["production"].get("field_cum_oil_sm3"),
        "well_events": len(sim["well_events"]),
        "wells": [{k: w.get(k) for k in ("name", "model", "control", "bhp_bar", "cum_water_injected_sm3")}
                  for w in sim["wells"]],
    }
    print(json.dumps(fig), flush=True)
    return d, fig


d_dir, f_dir = run(paper, "dirichlet")
rows = list(csv.DictReader(open(os.path.join(d_dir, "production.csv"))))
end = max(float(r["time_s"]) for r in rows)
rate = {r["well"]: float(r["cum_water_injected_sm3"]) / (end / 86400)
        for r in rows if float(r["time_s"]) == end and r["kind"] == "injector"}

text = open(paper).read()
for name, q in rate.items():
    text, n = re.subn(rf"(  - name: {name}\n    type: injector\n)    model: dirichlet[^\n]*\n    pressure: 100[^\n]*\n",
                      rf"\g<1>    rate: {q:.6g}   # m3/day, the Dirichlet run's mean\n    pressure: 1000   # bar, the maximum\n",
                      text)
    assert n == 1, name
text, n = re.subn(r"(  - name: PROD\n    type: producer\n)    model: dirichlet[^\n]*\n", r"\g<1>", text)
assert n == 1
peaceman = os.path.join(out, "paper_peaceman.yaml")
open(peaceman, "w").write(text.replace("name: paper", "name: paper_peaceman", 1))
p_dir, f_pc = run(peaceman, "peaceman")
ratio = f_pc["simulation_s"] / f_dir["simulation_s"]
print(json.dumps({"peaceman_over_dirichlet_wall": ratio, "target": "<= 2"}))
json.dump({"dirichlet": f_dir, "peaceman": f_pc, "ratio": ratio}, open(os.path.join(out, "wells_paper.json"), "w"),
          indent=1)
