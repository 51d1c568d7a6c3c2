#!/usr/bin/python3
"""The transport issue's targets, measured (issue 14): Buckley-Leverett on the coarse and the fine
mesh, and the paper's model against a small-step reference.

Usage: transport_targets.py SBRM OUTDIR [--bl] [--paper] [--schemes first_order,second_order]

--bl     data/buckley_leverett/model.yaml and model_fine.yaml with each scheme (default time
         stepping): L1 error at 5e5 s (report.json), observed order between the meshes, mass
         balance, the S_w bounds, and the profile averaged over 1 m bins in x (non-increasing to
         1e-6: no overshoot). The fine mesh takes tens of minutes.
--paper  data/paper/model.yaml as `make demo` runs it (second order, adaptive), and the reference:
         the same scheme with explicit steps (every control volume at its CFL step, 40x more
         steps); cumulative water injected and produced of both, and the simulation wall time.
Each run's figures are printed as one JSON line and collected in OUTDIR/transport_targets.json.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("sbrm")
ap.add_argument("out")
ap.add_argument("--bl", action="store_true")
ap.add_argument("--paper", action="store_true")
ap.add_argument("--schemes", default="first_order,second_order")
args = ap.parse_args()
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
os.makedirs(args.out, exist_ok=True)
results = {}


def variant(model, name, extra):
    """A copy of `model` with lines added to its simulation block."""
    text = open(model).read()
    assert "\nsimulation:\n" in text
    text = text.replace("\nsimulation:\n", "\nsimulation:\n" + "".join(f"  {k}: {v}\n" for k, v in extra.items()))
    path = os.path.join(args.out, name + ".yaml")
    open(path, "w").write(text)
    return path


def run(model, name):
    out = os.path.join(args.out, name)
    t0 = time.time()
    r = subprocess.run([args.sbrm, "simulate", model, "-o", out, "--quiet"], capture_output=True, text=True)
    wall = time.time() - t0
    if r.returncode != 0:
        sys.exit(f"{name}: sbrm simulate failed ({r.returncode}):\n{r.stderr}")
    rep = json.load(open(os.path.join(out, "report.json")))
    s, t = rep["simulation"], rep["timings"]
    fig = {k: s[k] for k in ("steps", "mass_balance_rel", "sw_min", "sw_max", "water_injected_m3",
                             "water_produced_m3", "transport", "time_stepping", "implicit_nodes")}
    fig.update(simulation_s=t["simulation_s"], transport_s=t["transport_s"], wall_s=wall,
               tets=rep["mesh"]["tets"])
    if "l1_error_m" in s:
        fig["l1_error_m"] = s["l1_error_m"]
        # The profile averaged over 1 m bins in x, weighted by control volume.
        p = np.genfromtxt(os.path.join(out, "profile.csv"), delimiter=",", names=True)
        bins = np.floor(p["x_m"]).astype(int)
        bins = np.minimum(bins, bins.max())  # x = 100 joins the last bin
        w = np.bincount(bins, weights=p["cv_volume_m3"])
        m = np.bincount(bins, weights=p["cv_volume_m3"] * p["sw"]) / np.where(w > 0, w, 1)
        fig["largest_bin_increase"] = float(np.max(np.diff(m[w > 0]))) if len(m) > 1 else 0.0
    results[name] = fig
    print(json.dumps({name: fig}), flush=True)
    return fig


if args.bl:
    for scheme in args.schemes.split(","):
        coarse = run(variant(f"{root}/data/buckley_leverett/model.yaml", f"bl_{scheme}", {"transport": scheme}),
                     f"bl_{scheme}")
        fine = run(variant(f"{root}/data/buckley_leverett/model_fine.yaml", f"bl_fine_{scheme}",
                           {"transport": scheme}), f"bl_fine_{scheme}")
        order = float(np.log2(coarse["l1_error_m"] / fine["l1_error_m"]))
        results[f"bl_order_{scheme}"] = order
        print(json.dumps({f"bl_order_{scheme}": order}), flush=True)

if args.paper:
    demo = run(f"{root}/data/paper/model.yaml", "paper")
    ref = run(variant(f"{root}/data/paper/model.yaml", "paper_reference", {"time_stepping": "explicit"}),
              "paper_reference")
    for k in ("water_injected_m3", "water_produced_m3"):
        results[f"paper_{k}_rel_diff"] = abs(demo[k] - ref[k]) / ref[k]
    results["paper_steps_ratio"] = ref["steps"] / demo["steps"]
    results["paper_transport_time_ratio"] = ref["transport_s"] / demo["transport_s"]
    print(json.dumps({k: v for k, v in results.items() if k.startswith("paper_")}), flush=True)

json.dump(results, open(os.path.join(args.out, "transport_targets.json"), "w"), indent=2)
