#!/usr/bin/python3
"""The geometric bound before meshing (issue #13, item 1), against analytic truth.
Usage: geometry_test.py SBRM SOURCE_DIR WORKDIR CASE

wedge_THETA: a planar wedge of THETA degrees along the curve J (test/data/geometry/make_models.py):
  `sbrm check` and `sbrm build` report the bound (the smallest junction wedge) equal to THETA within
  1e-9 degrees, between the patches W and h_east, along J, at a point of J.
parallel: two surfaces 20 micrometres apart over the square x in [400, 600], y in [200, 300]:
  `sbrm check` fails with near_contact, gap 2e-5 m, surfaces lower and upper, a point over the square;
  `sbrm build` writes no results; `sbrm batch` counts the run as plc_check_failed.
"""
import json
import os
import shutil
import subprocess
import sys

sbrm, src, work, case = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
models = os.path.join(src, "test/data/geometry")


def run(*args):
    return subprocess.run([sbrm, *args], capture_output=True, text=True, timeout=300)


def report(folder):
    return json.load(open(os.path.join(folder, "report.json")))


if case.startswith("wedge_"):
    theta = {"wedge_5": 5.0, "wedge_2": 2.0, "wedge_0_5": 0.5}[case]
    model = os.path.join(models, {"wedge_5": "wedge_5deg", "wedge_2": "wedge_2deg", "wedge_0_5": "wedge_0_5deg"}[case] + ".yaml")
    for command in ("check", "build"):
        out = os.path.join(work, command)
        r = run(command, model, "-o", out)
        assert r.returncode == 0, (command, r.stdout, r.stderr)
        assert "geometry  smallest wedge" in r.stdout and "along J" in r.stdout, r.stdout
        g = report(out)["geometry"]
        bound = g["dihedral_bound_deg"]
        print(command, "bound", repr(bound), "truth", theta, "error", bound - theta)
        assert abs(bound - theta) <= 1e-9, (bound, theta)
        w = g["smallest_wedge"]
        assert w["curve"] == "J" and sorted(w["surfaces"]) == ["W", "h_east"] and w["region"] == "wedge", w
        x, y, z = w["where"]
        assert x == 500 and z == 300 and 0 <= y <= 500, w["where"]  # on J: x = 500, z = 300
        assert g["junctions"][0] == w and all(j["smallest_wedge_deg"] >= bound for j in g["junctions"]), g
        # The other wedges of the model: 90 - theta between W and the side x = 1000, right angles elsewhere.
        w_e = [j for j in g["junctions"] if j["curve"] == "w_e"][0]
        assert abs(w_e["smallest_wedge_deg"] - (90 - theta)) <= 1e-9, w_e
        # Nothing comes within the tolerance; the closest approach is between facets near J.
        c = g["closest_approach"]
        assert c["gap_m"] > 1e-3 and sorted(c["surfaces"]) == ["W", "h_east"], c
elif case == "parallel":
    model = os.path.join(models, "parallel_20um.yaml")
    out = os.path.join(work, "check")
    r = run("check", model, "-o", out)
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "PLC check (near_contact)" in r.stderr and "'lower' and 'upper'" in r.stderr, r.stderr
    rep = report(out)
    assert rep["ok"] is False and rep["error"]["kind"] == "plc_check" and rep["error"]["code"] == "near_contact", rep["error"]
    probs = rep["plc"]["check"]["problems"]
    assert probs and {p["kind"] for p in probs} == {"near_contact"}, probs
    names = [s["name"] for s in rep["plc"]["surfaces"]]
    truth = 300.00002 - 300  # the two planes' distance, of the doubles the model writes
    for p in probs:
        assert sorted(names[s] for s in p["surfaces"]) == ["lower", "upper"], p
        x, y, z = p["where"]
        assert abs(p["gap_m"] - truth) <= 1e-10, p
        assert 400 <= x <= 600 and 200 <= y <= 300 and abs(z - 300.00001) <= 1e-10, p
    c = rep["geometry"]["closest_approach"]
    assert abs(c["gap_m"] - truth) <= 1e-10 and sorted(c["surfaces"]) == ["lower", "upper"], c
    # sbrm build stops before writing anything but its failure report.
    out = os.path.join(work, "build")
    r = run("build", model, "-o", out)
    assert r.returncode == 1 and [f for f in os.listdir(out) if f != ".sbrm-files.json"] == ["report.json"], (r.returncode, os.listdir(out))
    assert report(out)["error"]["code"] == "near_contact"
    # sbrm batch: caught before meshing.
    man = os.path.join(work, "batch.yaml")
    open(man, "w").write(f"models:\n  - {{model: {model}, name: parallel}}\n")
    r = run("batch", man, "-o", os.path.join(work, "batch"))
    assert r.returncode == 0, r.stderr
    rows = json.load(open(os.path.join(work, "batch", "summary.json")))["table"]
    assert rows[0]["status"] == "plc_check_failed" and rows[0]["code"] == "near_contact", rows[0]
elif case == "mesh_below_bound":
    # The bound holds: TetGen's mesh of the 2-degree wedge has a dihedral angle of at most 2 degrees
    # (recomputed from mesh.vtu by numpy), and `sbrm quality --model` prints it beside the bound.
    import meshio
    import numpy as np
    model = os.path.join(models, "wedge_2deg.yaml")
    out = os.path.join(work, "mesh")
    r = run("mesh", model, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "(bound 2.000)" in r.stdout, r.stdout
    m = meshio.read(os.path.join(out, "mesh.vtu"))
    P = np.asarray(m.points, dtype=float)
    T = np.concatenate([b.data for b in m.cells if b.type == "tetra"])
    smallest = 180.0
    for i, j, k, l in ((0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1)):
        e = P[T[:, j]] - P[T[:, i]]
        e /= np.linalg.norm(e, axis=1)[:, None]
        u = P[T[:, k]] - P[T[:, i]]
        w = P[T[:, l]] - P[T[:, i]]
        u -= np.sum(u * e, axis=1)[:, None] * e
        w -= np.sum(w * e, axis=1)[:, None] * e
        ang = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.sum(u * w, axis=1)))
        smallest = min(smallest, ang.min())
    print("smallest dihedral", smallest, "bound 2")
    assert smallest <= 2.0 + 1e-9, smallest
    q = os.path.join(work, "quality")
    r = run("quality", os.path.join(out, "mesh.vtu"), "--model", model, "-o", q)
    assert r.returncode == 0, r.stderr
    assert "against the bound 2.000 deg" in r.stdout and "along J" in r.stdout, r.stdout
    rep = report(q)
    assert abs(rep["geometry"]["dihedral_bound_deg"] - 2.0) <= 1e-9, rep["geometry"]
    assert abs(rep["quality"]["dihedral_deg"]["min"] - smallest) <= 1e-6, (rep["quality"]["dihedral_deg"], smallest)
elif case.startswith("bound:"):
    # An independent computation of the bound from `sbrm build`'s surface.vtu (meshio + numpy):
    # every quad split along its shorter diagonal as the PLC does, every junction edge (3+ facets, or
    # facets of two surfaces), the facets' half-planes sorted by angle about the edge, and the wedges
    # between consecutive ones that hold a region (region_front is on the side the normal points to).
    import meshio
    import numpy as np
    model = os.path.join(src, case.split(":", 1)[1])
    out = os.path.join(work, "build")
    r = run("build", model, "-o", out)
    assert r.returncode == 0, r.stderr
    g = report(out)["geometry"]
    m = meshio.read(os.path.join(out, "surface.vtu"))
    P = np.asarray(m.points, dtype=float)
    tris, surf, front, back = [], [], [], []
    sid = np.concatenate(m.cell_data["surface_id"])
    rf = np.concatenate(m.cell_data["region_front"])
    rb = np.concatenate(m.cell_data["region_back"])
    cells = [c for block in m.cells for c in block.data]
    for c, s_, f_, b_ in zip(cells, sid, rf, rb):
        if len(c) == 4:
            d02 = np.linalg.norm(P[c[0]] - P[c[2]]) <= np.linalg.norm(P[c[1]] - P[c[3]])
            parts = [(c[0], c[1], c[2]), (c[0], c[2], c[3])] if d02 else [(c[0], c[1], c[3]), (c[1], c[2], c[3])]
        else:
            parts = [tuple(c)]
        for t in parts:
            tris.append(t)
            surf.append(s_)
            front.append(f_)
            back.append(b_)
    edges = {}
    for t, (a, b, c) in enumerate(tris):
        for u, w, o in ((a, b, c), (b, c, a), (c, a, b)):
            edges.setdefault((min(u, w), max(u, w)), []).append((t, o))
    best = 180.0
    for (a, b), uses in edges.items():
        if len(uses) < 2 or (len(uses) == 2 and surf[uses[0][0]] == surf[uses[1][0]]):
            continue
        e = (P[b] - P[a]) / np.linalg.norm(P[b] - P[a])
        ref = None
        items = []
        for t, o in uses:
            u = P[o] - P[a]
            u = u - np.dot(u, e) * e
            if ref is None:
                ref = u / np.linalg.norm(u)
                ref2 = np.cross(e, ref)
            phi = np.arctan2(np.dot(u, ref2), np.dot(u, ref)) % (2 * np.pi)
            v = tris[t]
            n = np.cross(P[v[1]] - P[v[0]], P[v[2]] - P[v[0]])
            # The region on this facet's side that faces the +rotation (counter-clockwise about e).
            region = front[t] if np.dot(n, np.cross(e, u)) > 0 else back[t]
            items.append((phi, region))
        items.sort()
        for i, (phi, region) in enumerate(items):
            nxt = items[(i + 1) % len(items)][0]
            wedge = (nxt - phi) % (2 * np.pi)
            if region >= 0:
                best = min(best, np.degrees(wedge))
    print("bound", repr(g["dihedral_bound_deg"]), "numpy", repr(best), g["smallest_wedge"], g["closest_approach"])
    assert abs(g["dihedral_bound_deg"] - best) <= 1e-7, (g["dihedral_bound_deg"], best)
else:
    sys.exit(f"unknown case {case}")
print("ok")
