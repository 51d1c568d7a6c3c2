#!/usr/bin/python3
"""Mesh quality before and after the improvement stage, side by side in one run (issue 13's targets).

usage: mesh_improve_bench.py BUILD_DIR [--models paper,bl,bl_fine] [--million] [--simulate]

For every model, each configuration is one `sbrm mesh` run on a copy of the model with its mesh
options overridden; the figures come from the run's report.json (measured by sbrm's own code; the
quality figures are also recomputed here from mesh.vtu with meshio + numpy as a cross-check):
  tetgen            the mesher's mesh, improvement off (mesh.improve: false)
  tetgen -O9/7 -o/120   TetGen's own optimisation at its strongest, improvement off
  tetgen+improve    the shipped default (mesh.improve on)
  -O9/7 + improve   both
--million: the paper model at ~1.2M tets (max_volume 580 m^3), TetGen's time against the stage's.
--simulate: also the 347-day waterflood of the paper model (sbrm run), explicit steps before and after.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import meshio
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MODELS = {
    "paper": "data/paper/model.yaml",
    "bl": "data/buckley_leverett/model.yaml",
    "bl_fine": "data/buckley_leverett/model_fine.yaml",
}
CONFIGS = [
    ("tetgen", {"improve": False}, {}),
    ("tetgen -O9/7 -o/120", {"improve": False}, {"optimize_level": 9, "optimize_scheme": 7, "max_dihedral": 120}),
    ("tetgen+improve", {"improve": True}, {}),
    ("-O9/7 -o/120 + improve", {"improve": True}, {"optimize_level": 9, "optimize_scheme": 7, "max_dihedral": 120}),
]


class Loader(yaml.SafeLoader):
    """YAML 1.2 floats: PyYAML's 1.1 resolver reads 2.99808e7 (no exponent sign) as a string, which
    it would then write quoted, and sbrm refuses quoted numbers."""


Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?(\d+(\.\d*)?|\.\d+)[eE][-+]?\d+$"),
                             list("-+0123456789."))


def variant(src, dst, mesh_over, tetgen_over, extra=None):
    m = yaml.load(open(src), Loader=Loader)
    mesh = m.setdefault("mesh", {})
    mesh.update(mesh_over)
    mesh.setdefault("tetgen", {}).update(tetgen_over)
    if extra:
        extra(m)
    yaml.safe_dump(m, open(dst, "w"), sort_keys=False)


def recomputed_fraction_above_6(vtu):
    """Aspect ratio (longest edge / smallest height) from the written mesh, independently of sbrm."""
    mesh = meshio.read(vtu)
    p = mesh.points
    t = mesh.cells_dict["tetra"]
    a, b, c, d = (p[t[:, i]] for i in range(4))
    vol = np.abs(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6
    pairs = [(a, b), (a, c), (a, d), (b, c), (b, d), (c, d)]
    lmax = np.max([np.linalg.norm(x - y, axis=1) for x, y in pairs], axis=0)
    faces = [(b, c, d), (a, c, d), (a, b, d), (a, b, c)]
    amax = np.max([np.linalg.norm(np.cross(y - x, z - x), axis=1) / 2 for x, y, z in faces], axis=0)
    return float(np.mean(lmax * amax / (3 * vol) > 6)), len(t)


def run(sbrm, model, out, command="mesh"):
    t0 = time.time()
    p = subprocess.run([sbrm, command, model, "-o", out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{command} {model} failed ({p.returncode}):\n{p.stderr}")
    r = json.load(open(os.path.join(out, "report.json")))
    r["_wall_s"] = time.time() - t0
    return r


def row(label, r, out):
    q, t = r["quality"], r["timings"]
    d = r["mesh_dual"]
    frac, n = recomputed_fraction_above_6(os.path.join(out, "mesh.vtu"))
    assert n == r["mesh"]["tets"], (n, r["mesh"]["tets"])
    assert abs(frac - q["aspect_ratio"]["fraction_above_6"]) < 1e-12, (frac, q["aspect_ratio"]["fraction_above_6"])
    return (f"| {label} | {r['mesh']['tets']} | {100 * q['aspect_ratio']['fraction_above_6']:.2f}% | "
            f"{q['aspect_ratio']['max']:.3g} | {q['dihedral_deg']['min']:.2f} | {r['mesh']['slivers_below_5deg']} | "
            f"{100 * d['wrong_sign_fraction']:.1f}% | 1/{1 / max(d['control_volume_min_over_median'], 1e-300):.0f} | "
            f"{d['control_volumes_below_median_over_100']} | {t['tetgen_s']:.2f} | {t.get('improve_s', 0):.2f} |")


HEADER = ("| configuration | tets | aspect > 6 | aspect max | min dihedral [deg] | tets < 5 deg | wrong-sign edges "
          "(isotropic) | smallest CV / median | CVs < median/100 | TetGen [s] | improve [s] |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--models", default="paper,bl,bl_fine")
    ap.add_argument("--million", action="store_true")
    ap.add_argument("--simulate", action="store_true")
    args = ap.parse_args()
    sbrm = os.path.join(os.path.abspath(args.build), "apps", "sbrm")
    work = tempfile.mkdtemp(prefix="sbrm_improve_bench_")
    for key in args.models.split(","):
        src = os.path.join(ROOT, MODELS[key])
        print(f"\n### {MODELS[key]}\n\n{HEADER}")
        for i, (label, mesh_over, tetgen_over) in enumerate(CONFIGS):
            model, out = os.path.join(work, f"{key}_{i}.yaml"), os.path.join(work, f"{key}_{i}")
            variant(src, model, mesh_over, tetgen_over)
            print(row(label, run(sbrm, model, out), out), flush=True)
    if args.million:
        print(f"\n### data/paper/model.yaml at max_volume 580 m^3 (test/bench/mesh_million.sh's)\n\n{HEADER}")
        for label, on in (("tetgen", False), ("tetgen+improve", True)):
            model, out = os.path.join(work, f"million_{on}.yaml"), os.path.join(work, f"million_{on}")
            variant(os.path.join(ROOT, MODELS["paper"]), model, {"improve": on}, {"max_volume": 580.0})
            r = run(sbrm, model, out)
            print(row(label, r, out), flush=True)
        print(f"\nimprovement stage / TetGen = {r['timings']['improve_s'] / r['timings']['tetgen_s']:.2f} (same run)")
    if args.simulate:
        print("\n### the paper model's 347-day waterflood (sbrm run)\n")
        for label, on in (("tetgen", False), ("tetgen+improve", True)):
            model, out = os.path.join(work, f"sim_{on}.yaml"), os.path.join(work, f"sim_{on}")
            variant(os.path.join(ROOT, MODELS["paper"]), model, {"improve": on}, {})
            r = run(sbrm, model, out, "run")
            s = r["simulation"]
            print(f"- {label}: {r['mesh']['tets']} tets, {s['steps']} explicit steps, {s['pressure_solves']} pressure "
                  f"solves, mass balance {s['mass_balance_rel']:.1e}, {r['_wall_s']:.0f} s wall")
    print(f"\n(outputs in {work})")


if __name__ == "__main__":
    main()
