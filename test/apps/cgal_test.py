#!/usr/bin/python3
"""End-to-end tests of the CGAL Mesh_3 path, judged by outside readers and exact volumes.
  cgal_test.py SBRM MODEL WORK mesh VOLTOL     sbrm mesh --mesher cgal: meshio reads mesh.vtu and mesh.msh, gmsh
                                               re-saves mesh.msh; region volumes recomputed with numpy are within
                                               VOLTOL (relative) of the exact PLC volumes
  cgal_test.py SBRM MODEL WORK compare VOLTOL  sbrm compare: compare.json has both meshers under the keys of
                                               report.json's mesh and quality; counts within 20%; TetGen's volumes
                                               and surfaces exact; CGAL's volumes within VOLTOL
"""
import json
import os
import shutil
import subprocess
import sys

import meshio
import numpy as np

sbrm, model, work, mode, voltol = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
# Optional SCALE: every mesh size of the model times SCALE (volumes times SCALE^3), for the
# sanitizer builds, whose CGAL runs must stay short; the checks are the same.
scale = float(sys.argv[6]) if len(sys.argv) > 6 else 1.0
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
if scale != 1.0:
    import yaml
    m = yaml.safe_load(open(model))
    mesh = m.setdefault("mesh", {})
    mesh["target_edge_length"] = scale * mesh["target_edge_length"]
    if mesh.get("tetgen", {}).get("max_volume"):
        mesh["tetgen"]["max_volume"] *= scale ** 3
    for r in m.get("regions", []):
        if r.get("max_volume"):
            r["max_volume"] *= scale ** 3
    model = os.path.join(work, "model_scaled.yaml")
    yaml.safe_dump(m, open(model, "w"))


def run(*args):
    r = subprocess.run([sbrm, *args], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, f"sbrm {' '.join(args)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}"
    print(r.stdout)
    return r


def volumes(points, tets, region, nregions):
    a, b, c, d = (points[tets[:, k]] for k in range(4))
    vol = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6
    assert (vol > 0).all(), "inverted or flat tets"
    return [vol[region == k].sum() for k in range(nregions)]


if mode == "mesh":
    out = os.path.join(work, "cgal")
    run("mesh", model, "--mesher", "cgal", "-o", out, "--formats", "vtu,msh,tetgen")
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["mesh"]["mesher"] == "cgal" and "cgal_s" in rep["timings"], rep["mesh"]
    v = meshio.read(os.path.join(out, "mesh.vtu"))
    tets, P = v.cells_dict["tetra"], v.points
    assert len(P) == rep["mesh"]["nodes"] and len(tets) == rep["mesh"]["tets"]
    region = v.cell_data_dict["region"]["tetra"]
    regs = rep["mesh"]["regions"]
    for k, got in enumerate(volumes(P, tets, region, len(regs))):
        exact = regs[k]["exact_volume"]
        assert abs(got - exact) <= voltol * exact, (regs[k]["name"], got, exact)
    g = meshio.read(os.path.join(out, "mesh.msh"))
    assert len(g.points) == len(P) and sum(len(cb.data) for cb in g.cells if cb.type == "tetra") == len(tets)
    assert {r["name"] for r in regs} <= set(g.field_data), g.field_data.keys()
    resaved = os.path.join(work, "resaved.msh")
    r = subprocess.run(["gmsh", os.path.join(out, "mesh.msh"), "-0", "-format", "msh41", "-o", resaved],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and os.path.isfile(resaved) and "Error" not in r.stdout + r.stderr, r.stdout + r.stderr
    if voltol <= 1e-9:  # a planar model: the faces must cover the surfaces exactly
        assert rep["conformity"]["ok"], rep["conformity"]
    # TetGen reads the CGAL mesh's .node/.ele/.face back; sbrm quality reads mesh.vtu back unchanged
    tg = os.path.join(work, "tetgen")
    os.makedirs(tg)
    for ext in ("node", "ele", "face"):
        shutil.copy(os.path.join(out, f"mesh.{ext}"), tg)
    r = subprocess.run(["tetgen", "-rNEFV", "mesh"], cwd=tg, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and f"Input tetrahedra: {len(tets)}" in r.stdout, r.stdout[-2000:]
    qo = os.path.join(work, "quality")
    run("quality", os.path.join(out, "mesh.vtu"), "-o", qo)
    qr = json.load(open(os.path.join(qo, "report.json")))
    assert qr["quality"]["dihedral_deg"]["min"] == rep["quality"]["dihedral_deg"]["min"]
    assert qr["mesh"]["tets"] == rep["mesh"]["tets"]
    # Every surface carries faces, at most its measured Hausdorff distance away.
    for s in rep["surface_fidelity"]["surfaces"]:
        assert s["mesh_faces"] > 0 and np.isfinite(s["hausdorff_m"]), s
    print(f"ok: CGAL mesh of {len(tets)} tets read back by meshio and gmsh, volumes within {voltol:g}")
elif mode == "compare":
    def aspect_ratios(p, t):
        """Longest edge / smallest height (TetGen's aspect ratio), from the points and tets alone."""
        a, b, cc, d = (p[t[:, i]] for i in range(4))
        vol = np.abs(np.einsum("ij,ij->i", np.cross(b - a, cc - a), d - a)) / 6
        lmax = np.max([np.linalg.norm(x - y, axis=1) for x, y in ((a, b), (a, cc), (a, d), (b, cc), (b, d), (cc, d))], axis=0)
        amax = np.max([np.linalg.norm(np.cross(y - x, z - x), axis=1) / 2
                       for x, y, z in ((b, cc, d), (a, cc, d), (a, b, d), (a, b, cc))], axis=0)
        return lmax * amax / (3 * vol)

    tet = os.path.join(work, "tetgen")
    run("mesh", model, "-o", tet)
    report = json.load(open(os.path.join(tet, "report.json")))
    out = os.path.join(work, "compare")
    run("compare", model, "-o", out)
    for f in ("compare.md", "compare.json", "compare.svg", "tetgen.vtu", "tetgen_improved.vtu", "cgal.vtu"):
        assert os.path.isfile(os.path.join(out, f)), f
    c = json.load(open(os.path.join(out, "compare.json")))
    for m in ("tetgen", "tetgen_improved", "cgal"):
        assert set(c[m]["mesh"]) == set(report["mesh"]), (m, set(c[m]["mesh"]) ^ set(report["mesh"]))
        assert set(c[m]["quality"]) == set(report["quality"]), m
        assert c[m]["mesh"]["mesher"] == m.split("_")[0]
    nt, nc = c["tetgen"]["mesh"]["tets"], c["cgal"]["mesh"]["tets"]
    assert 0.8 <= nc / nt <= 1.2, (nt, nc)
    # The VTUs, read by meshio: volumes recomputed here
    for m, tol in (("tetgen", 1e-9), ("tetgen_improved", 1e-12), ("cgal", voltol)):
        v = meshio.read(os.path.join(out, f"{m}.vtu"))
        assert len(v.cells_dict["tetra"]) == c[m]["mesh"]["tets"]
        regs = c[m]["mesh"]["regions"]
        got = volumes(v.points, v.cells_dict["tetra"], v.cell_data_dict["region"]["tetra"], len(regs))
        for k, g in enumerate(got):
            assert abs(g - regs[k]["exact_volume"]) <= tol * regs[k]["exact_volume"], (m, regs[k]["name"], g)
    extent = np.linalg.norm(np.ptp(meshio.read(os.path.join(out, "tetgen.vtu")).points, axis=0))
    for s in c["tetgen"]["surface_fidelity"]["surfaces"]:
        assert s["hausdorff_m"] <= 1e-9 * extent, ("TetGen keeps the surfaces exactly", s)
    # The improvement column: its aspect-ratio figure recomputed from its VTU, and no worse than TetGen's.
    v = meshio.read(os.path.join(out, "tetgen_improved.vtu"))
    frac = float(np.mean(aspect_ratios(v.points, v.cells_dict["tetra"]) > 6))
    assert abs(frac - c["tetgen_improved"]["quality"]["aspect_ratio"]["fraction_above_6"]) < 1e-12, frac
    assert frac <= c["tetgen"]["quality"]["aspect_ratio"]["fraction_above_6"], frac
    assert c["tetgen_improved"]["quality"]["dihedral_deg"]["min"] >= c["tetgen"]["quality"]["dihedral_deg"]["min"] - 1e-9
    slivers = c["cgal"]["mesh"]["slivers_below_5deg"]
    assert slivers >= 0 and c["cgal"]["dual"]["edges"] > 0
    print(f"ok: TetGen {nt} tets, CGAL {nc} tets; same keys as report.json; volumes checked")
else:
    sys.exit(f"unknown mode {mode}")
