#!/usr/bin/python3
"""End-to-end test of `sbrm mesh`, judged by outside readers: meshio reads mesh.vtu and mesh.msh,
gmsh opens mesh.msh and writes it back with its physical groups, TetGen reads mesh.node/.ele/.face;
region volumes and dihedral angles are recomputed here from the points with numpy.
Usage: mesh_readback_test.py SBRM MODEL WORKDIR [FORMATS]
Without FORMATS, sbrm's default files (binary mesh.vtu with appended raw data, binary mesh.msh, no
TetGen files); with FORMATS (sbrm mesh --formats), those files.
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

sbrm, model_path, work = sys.argv[1:4]
formats = sys.argv[4].split(",") if len(sys.argv) > 4 else None
out = os.path.join(work, "out")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
r = subprocess.run([sbrm, "mesh", model_path, "-o", out] + (["--formats", sys.argv[4]] if formats else []),
                   capture_output=True, text=True, timeout=900)
assert r.returncode == 0, f"sbrm mesh failed ({r.returncode}):\n{r.stderr}"
print(r.stdout)
model = yaml.safe_load(open(model_path))
rep = json.load(open(os.path.join(out, "report.json")))
fmts = formats or ["vtu", "msh"]
vtu = next((f for f in fmts if f.startswith("vtu")), None)
msh = next((f for f in fmts if f.startswith("msh")), None)
tetgen_files = "tetgen" in fmts
expected = (["mesh.vtu"] if vtu else []) + (["mesh.msh"] if msh else []) + \
    (["mesh.node", "mesh.ele", "mesh.face"] if tetgen_files else [])
for f in expected + ["quality.csv", "quality.svg", "wells.csv"]:
    assert os.path.isfile(os.path.join(out, f)), f
for f in {"mesh.vtu", "mesh.msh", "mesh.node", "mesh.ele", "mesh.face"} - set(expected):
    assert not os.path.exists(os.path.join(out, f)), f"{f} written without being asked for"
assert [f for f in rep["files"] if f.startswith("mesh.")] == expected, rep["files"]
# The encodings: appended raw VTU and binary Gmsh by default, text on request.
head = open(os.path.join(out, "mesh.vtu"), "rb").read(4000) if vtu else b""
if vtu == "vtu":
    assert b'format="appended"' in head and b'<AppendedData encoding="raw">' in open(os.path.join(out, "mesh.vtu"), "rb").read()
elif vtu == "vtu-ascii":
    assert b'format="ascii"' in head and b"appended" not in head
if msh:
    assert open(os.path.join(out, "mesh.msh"), "rb").read(30).startswith(b"$MeshFormat\n4.1 1 8\n" if msh == "msh" else b"$MeshFormat\n4.1 0 8\n")

# report.json keys the issue names
mesh, q = rep["mesh"], rep["quality"]
for k in ("nodes", "tets", "regions"):
    assert k in mesh, k
for reg in mesh["regions"]:
    assert {"id", "name", "tets", "volume", "exact_volume"} <= set(reg), reg
assert all(k in q for k in ("aspect_ratio", "dihedral_deg", "radius_edge"))
assert "max" in q["aspect_ratio"] and "min" in q["dihedral_deg"] and "max" in q["dihedral_deg"] and "max" in q["radius_edge"]
assert sum(q["aspect_ratio"]["histogram"]["counts"]) + q["aspect_ratio"]["histogram"]["below"] == mesh["tets"]
assert "tetgen_s" in rep["timings"] and "total_s" in rep["timings"]

# meshio: mesh.vtu (every FORMATS this test is run with includes a VTU)
assert vtu, "this test reads mesh.vtu"
v = meshio.read(os.path.join(out, "mesh.vtu"))
tets = v.cells_dict["tetra"]
P = v.points
assert len(P) == mesh["nodes"] and len(tets) == mesh["tets"], (len(P), len(tets))
for f in ("region", "kh", "kv", "porosity"):
    assert f in v.cell_data_dict, f
assert "well_id" in v.point_data
region = v.cell_data_dict["region"]["tetra"]
a, b, c, d = (P[tets[:, k]] for k in range(4))
vol = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6
assert (vol > 0).all(), "inverted or flat tets"
names = [rr["name"] for rr in model["regions"]]
for k, rr in enumerate(mesh["regions"]):
    got = vol[region == k].sum()
    assert (region == k).any(), f"region {names[k]} has no tets"
    # 1e-12: TetGen keeps the PLC and the improvement stage keeps every region's volume
    assert abs(got - rr["exact_volume"]) <= 1e-12 * rr["exact_volume"], (names[k], got, rr["exact_volume"])
    kh = v.cell_data_dict["kh"]["tetra"][region == k]
    assert np.allclose(kh, model["regions"][k].get("kh", 100)), names[k]


def dihedrals(a, b, c, d):
    """All six dihedral angles (degrees) per tet, from the face normals."""
    faces = {0: (b, c, d), 1: (a, d, c), 2: (a, b, d), 3: (a, c, b)}
    n = {k: np.cross(f[1] - f[0], f[2] - f[0]) for k, f in faces.items()}
    out = []
    for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        k, l = [x for x in range(4) if x not in (i, j)]
        cosang = np.einsum("ij,ij->i", n[k], n[l]) / np.linalg.norm(n[k], axis=1) / np.linalg.norm(n[l], axis=1)
        out.append(180 - np.degrees(np.arccos(np.clip(cosang, -1, 1))))
    return np.array(out)


dh = dihedrals(a, b, c, d)
print(f"numpy: min dihedral {dh.min():.3f} deg (report {q['dihedral_deg']['min']:.3f})")
assert dh.min() > 0.5, dh.min()
assert abs(dh.min() - q["dihedral_deg"]["min"]) < 1e-6 and abs(dh.max() - q["dihedral_deg"]["max"]) < 1e-6

# The aspect ratio (longest edge / smallest height), recomputed here, against report.json; the
# improvement stage ran (on by default) and its before/after figures say it helped.
edges = [(a, b), (a, c), (a, d), (b, c), (b, d), (c, d)]
lmax = np.max([np.linalg.norm(x - y, axis=1) for x, y in edges], axis=0)
amax = np.max([np.linalg.norm(np.cross(y - x, z - x), axis=1) / 2 for x, y, z in ((b, c, d), (a, c, d), (a, b, d), (a, b, c))], axis=0)
aspect = lmax * amax / (3 * vol)
assert abs(aspect.max() - q["aspect_ratio"]["max"]) <= 1e-9 * aspect.max(), (aspect.max(), q["aspect_ratio"]["max"])
assert abs(np.mean(aspect > 6) - q["aspect_ratio"]["fraction_above_6"]) < 1e-12
imp = rep["improvement"]
if model.get("mesh", {}).get("improve", True) is not False:
    assert imp["enabled"] is True, imp
    before, after = imp["before"], imp["after"]
    assert after["quality"] == q, "the written mesh is the improved one"
    assert after["quality"]["aspect_ratio"]["fraction_above_6"] <= before["quality"]["aspect_ratio"]["fraction_above_6"]
    assert after["quality"]["dihedral_deg"]["min"] >= before["quality"]["dihedral_deg"]["min"] - 1e-12
    assert imp["tets_after"] == len(tets)
    print(f"improvement: aspect > 6 {100 * before['quality']['aspect_ratio']['fraction_above_6']:.2f}% -> "
          f"{100 * np.mean(aspect > 6):.2f}%, {imp['tets_before']} -> {imp['tets_after']} tets")

# meshio: mesh.msh (Gmsh 4.1), the same mesh and named physical groups
assert msh, "this test reads mesh.msh"
g = meshio.read(os.path.join(out, "mesh.msh"))
assert len(g.points) == len(P) and sum(len(cb.data) for cb in g.cells if cb.type == "tetra") == len(tets)
# A patch that a rule in `intersections` cuts is there as its parts NAME:1 and NAME:2 (one of them
# for a surface that ends at another: data/README.md).
cut = set()
for rule in model.get("intersections") or []:
    cut |= set(rule["cross"]) if "cross" in rule else {rule["surface"], rule["ends_at"]}
surfaces = [p["name"] for p in model["patches"] if p["name"] not in cut] + ["side_xmin", "side_xmax", "side_ymin",
                                                                            "side_ymax"]
for c in sorted(cut):
    parts = sorted(k for k in g.field_data if k.startswith(c + ":"))
    assert 1 <= len(parts) <= 2 and set(parts) <= {c + ":1", c + ":2"}, (c, parts)
    surfaces += parts
assert set(names) <= set(g.field_data), (names, g.field_data.keys())
assert set(s for s in surfaces) <= set(g.field_data), (surfaces, g.field_data.keys())
for n in names:
    assert g.field_data[n][1] == 3
for s in surfaces:
    assert g.field_data[s][1] == 2

# gmsh opens it and writes it back with the same physical groups
resaved = os.path.join(work, "resaved.msh")
r = subprocess.run(["gmsh", os.path.join(out, "mesh.msh"), "-0", "-format", "msh41", "-o", resaved],
                   capture_output=True, text=True, timeout=300)
assert r.returncode == 0 and os.path.isfile(resaved), r.stdout + r.stderr
assert "Error" not in r.stdout + r.stderr, r.stdout + r.stderr
gg = meshio.read(resaved)
assert set(names + surfaces) <= set(gg.field_data), gg.field_data.keys()
assert sum(len(cb.data) for cb in gg.cells if cb.type == "tetra") == len(tets)

# TetGen reads mesh.node/.ele/.face back
if tetgen_files:
    tg = os.path.join(work, "tetgen")
    os.makedirs(tg)
    for ext in ("node", "ele", "face"):
        shutil.copy(os.path.join(out, f"mesh.{ext}"), tg)
    r = subprocess.run(["tetgen", "-rNEFV", "mesh"], cwd=tg, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"Input tetrahedra: {len(tets)}" in r.stdout and f"Input points: {len(P)}" in r.stdout, r.stdout[-2000:]

# wells: nodes at most the spacing apart, marked in the mesh
spacing = rep["mesh"]["wells"][0]["spacing_m"] if rep["mesh"]["wells"] else None
rows = list(csv.DictReader(open(os.path.join(out, "wells.csv"))))
well_id = v.point_data["well_id"]
for w in rep["mesh"]["wells"]:
    pts = [r for r in rows if r["name"] == w["name"]]
    assert len(pts) == w["nodes"] >= 2, w
    xyz = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["z_m"])] for r in pts])
    gaps = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    assert gaps.max() <= spacing * (1 + 1e-9), (w["name"], gaps.max(), spacing)
    for r in pts:
        node = int(r["mesh_node"])
        assert np.allclose(P[node], [float(r["x_m"]), float(r["y_m"]), float(r["z_m"])], atol=1e-6)
        if r["surface"] == "":
            assert well_id[node] == w["id"] + 1, (w["name"], node, well_id[node])
print(f"ok: {len(P)} nodes, {len(tets)} tets; meshio, gmsh{' and tetgen' if tetgen_files else ''} read {', '.join(expected)} back")
