#!/usr/bin/env python3
"""Mesh-size study of the paper's model with TetGen and CGAL Mesh_3, through `import sbrm`.

For each mesher and size h it meshes data/paper/model.yaml and measures, per tet, the aspect ratio
and the dihedral angles and, per edge, the CVFEM coefficient's sign (isotropic unit K); it plots the
fraction of tets above aspect ratio 6, the smallest dihedral angle and the fraction of wrong-sign
edges against the tet count (matplotlib), and writes the figures as CSV.

    PYTHONPATH=build/python python3 examples/mesh_size_study.py -o out/study
    # out/study/mesh_size_study.png, .svg, .csv

Sizes: TetGen gets mesh.target_edge_length = h and a maximum tet volume h^3/8.5 (a regular tet of
edge h has h^3/8.49), with and without sbrm's improvement stage; CGAL gets target_edge_length = h,
from which its facet and cell sizes follow (data/README.md). The paper model's patch grids are fixed
by the file, so TetGen's counts start high: CGAL's sizes are smaller to overlap them.
"""
import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default="out/mesh_size_study", help="output folder")
    ap.add_argument("--model", default=str(ROOT / "data/paper/model.yaml"))
    ap.add_argument("--tetgen-sizes", type=float, nargs="+", default=[100, 60, 45])
    ap.add_argument("--cgal-sizes", type=float, nargs="+", default=[60, 40, 30])
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import sbrm

    t_start = time.time()
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    model = sbrm.load_model(args.model)
    runs = [("TetGen", "tetgen", {"improve": False}, args.tetgen_sizes),
            ("TetGen + improvement", "tetgen", {}, args.tetgen_sizes)]
    if sbrm.cgal_mesh3:
        runs.append(("CGAL Mesh_3", "cgal", {}, args.cgal_sizes))
    else:
        print("this sbrm was built without CGAL Mesh_3: TetGen only", file=sys.stderr)
    rows = []
    for label, mesher, extra, sizes in runs:
        for h in sizes:
            options = dict(extra, target_edge_length=h)
            if mesher == "tetgen":
                options["max_volume"] = h**3 / 8.5
            t0 = time.time()
            mesh = sbrm.mesh(model, mesher, **options)
            dual = mesh.dual()
            row = {
                "series": label, "mesher": mesher, "h_m": h, "nodes": len(mesh.points), "tets": len(mesh.tets),
                "fraction_aspect_above_6": float(np.mean(mesh.aspect_ratio > 6)),
                "aspect_ratio_max": float(mesh.aspect_ratio.max()),
                "dihedral_min_deg": float(mesh.dihedral_deg.min()),
                "wrong_sign_edges": int(dual.wrong_sign_edges), "edges": len(dual.edges),
                "wrong_sign_fraction": float(dual.wrong_sign_edges / len(dual.edges)),
                "volume_rel_error_max": max(r["volume_rel_error"] for r in mesh.region_volumes()),
                "seconds": time.time() - t0,
            }
            rows.append(row)
            print(f"{label:<22} h={h:<5g} {row['tets']:>7} tets  >6: {100 * row['fraction_aspect_above_6']:5.2f}%  "
                  f"min dihedral {row['dihedral_min_deg']:6.2f} deg  wrong-sign {100 * row['wrong_sign_fraction']:5.1f}%"
                  f"  ({row['seconds']:.1f} s)", flush=True)
            del mesh, dual

    with open(out / "mesh_size_study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    panels = [("fraction_aspect_above_6", 100, "tets with aspect ratio > 6 [%]"),
              ("dihedral_min_deg", 1, "smallest dihedral angle [deg]"),
              ("wrong_sign_fraction", 100, "wrong-sign CVFEM edges [%] (isotropic K)")]
    for ax, (key, scale, ylabel) in zip(axes, panels):
        for label, *_ in runs:
            pts = sorted((r["tets"], r[key] * scale) for r in rows if r["series"] == label)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
        ax.set_xscale("log")
        ax.set_xlabel("tets")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
    axes[1].axhline(sbrm.surfaces(model).dihedral_bound_deg, color="grey", ls="--", label="PLC bound")
    axes[0].legend()
    axes[1].legend()
    fig.suptitle(f"{model.name}: mesh-size study (sbrm {sbrm.__version__})")
    fig.tight_layout()
    fig.savefig(out / "mesh_size_study.png", dpi=100)
    fig.savefig(out / "mesh_size_study.svg")
    print(f"wrote {out}/mesh_size_study.csv, .png, .svg in {time.time() - t_start:.1f} s")


if __name__ == "__main__":
    main()
