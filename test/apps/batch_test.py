#!/usr/bin/python3
"""End-to-end tests of `sbrm batch`. Every expected status follows from how the run was built (a
good model, a broken one from data/broken/, a TetGen time limit far too short, a waterflood that
cannot end within the run's time limit), never from a recorded output.
Usage: batch_test.py SBRM SOURCE_DIR WORKDIR CASE
"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import meshio

sbrm, src, work, case = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
TIMING = {"check_s", "mesh_s", "tetgen_s", "total_s"}


def data(p):
    return os.path.join(src, "data", p)


def batch(*args, timeout=300):
    return subprocess.run([sbrm, "batch", *args], capture_output=True, text=True, timeout=timeout)


def write(name, text):
    path = os.path.join(work, name)
    open(path, "w").write(text)
    return path


def rows(out):
    return list(csv.DictReader(open(os.path.join(out, "summary.csv"))))


def without_timing(rs):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rs]


def result_files(out):
    runs = os.path.join(out, "runs")
    found = {}
    for d in os.listdir(runs):
        p = os.path.join(runs, d, "result.json")
        if not d.startswith(".") and os.path.exists(p):
            st = os.stat(p)
            found[d] = (st.st_ino, st.st_mtime_ns)
    return found


def processes_in(folder):
    """Processes whose working directory lies inside folder (a worker the batch failed to kill)."""
    folder = os.path.realpath(folder)
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cwd = os.readlink(f"/proc/{pid}/cwd")
        except OSError:
            continue
        if cwd.startswith(folder):
            found.append((pid, cwd))
    return found


def paper_regions_by_rays(folder):
    """Region of every tet of a paper-model mesh from the first PLC surface straight above its
    centroid (s4, s7: R2; s6, s3: R0; s5: R3; s2: R1), by the model's topology alone (not by sbrm's
    region labels). Returns (labels from the mesh, labels by rays, tet volumes)."""
    import numpy as np
    lines = open(os.path.join(folder, "model.poly")).read().split("\n")
    names = {int(l.split()[4].rstrip(":")): l.split()[5] for l in lines if l.startswith("# surface ")}
    i = next(k for k, l in enumerate(lines) if l.startswith("# Part 1")) + 1
    pts = np.array([[float(v) for v in lines[i + 1 + k].split()[1:4]] for k in range(int(lines[i].split()[0]))])
    i = next(k for k, l in enumerate(lines) if l.startswith("# Part 2")) + 1
    tri, surf = [], []
    for f in range(int(lines[i].split()[0])):
        surf.append(names[int(lines[i + 1 + 2 * f].split()[2])])
        tri.append([int(x) for x in lines[i + 2 + 2 * f].split()[1:4]])
    region_below = {"s4": 2, "s7": 2, "s6": 0, "s3": 0, "s5": 3, "s2": 1}
    keep = np.isin(surf, list(region_below))
    tri, surf = np.array(tri)[keep], np.array(surf)[keep]
    a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    m = meshio.read(os.path.join(folder, "mesh.vtu"))
    tets, mesh_label = m.cells_dict["tetra"], m.cell_data_dict["region"]["tetra"]
    cen = m.points[tets].mean(axis=1)
    rays = np.full(len(cen), -1)
    lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    cell = 25.0  # the centroids by xy cells of 25 m, each against the triangles over its cell
    key = np.floor(cen[:, 0] / cell).astype(int) * 100000 + np.floor(cen[:, 1] / cell).astype(int)
    for k in np.unique(key):
        idx = np.where(key == k)[0]
        x0, y0 = (k // 100000) * cell, (k % 100000) * cell
        cand = np.where((lo[:, 0] <= x0 + cell) & (hi[:, 0] >= x0) & (lo[:, 1] <= y0 + cell) & (hi[:, 1] >= y0))[0]
        A, B, C, D = a[cand], b[cand], c[cand], det[cand]
        p = cen[idx]
        px, py = p[:, 0:1], p[:, 1:2]
        l1 = ((B[:, 0] - px) * (C[:, 1] - py) - (C[:, 0] - px) * (B[:, 1] - py)) / D
        l2 = ((C[:, 0] - px) * (A[:, 1] - py) - (A[:, 0] - px) * (C[:, 1] - py)) / D
        l3 = 1 - l1 - l2
        z = l1 * A[:, 2] + l2 * B[:, 2] + l3 * C[:, 2]
        hit = (l1 >= -1e-12) & (l2 >= -1e-12) & (l3 >= -1e-12) & (z > p[:, 2:3])
        rays[idx] = [region_below[surf[cand[j]]] for j in np.where(hit, z, np.inf).argmin(axis=1)]
    assert (rays >= 0).all()
    e = [m.points[tets[:, k]] - m.points[tets[:, 0]] for k in (1, 2, 3)]
    vol = np.abs(np.einsum("ij,ij->i", e[0], np.cross(e[1], e[2]))) / 6
    return mesh_label, rays, vol


if case == "mixed":
    # One run of each kind; the expected status is known by construction.
    man = write("mixed.yaml", f"""
name: mixed
limits: {{time: 120}}
models:
  - {{model: {data('examples/layered_box.yaml')}, name: good}}
  - {{model: {data('broken/unknown_key.yaml')}, name: typo}}
  - {{model: {data('broken/not_yaml.yaml')}, name: not_yaml}}
  - {{model: {data('broken/plc_patches_cross.yaml')}, name: crossing}}
  - {{model: {data('paper/model.yaml')}, name: tetgen_too_slow, set: {{mesh.tetgen.time_limit: 0.001}}}}
  - model: {data('buckley_leverett/model.yaml')}
    name: flood_too_slow           # the waterflood takes minutes; the run may take 4 s
    stages: [check, mesh, simulate]
    limits: {{time: 4}}
""")
    expect = {"good": ("ok", ""), "typo": ("invalid_model", ""), "not_yaml": ("invalid_model", ""),
              "crossing": ("plc_check_failed", "intersection"), "tetgen_too_slow": ("mesher_error", "time_limit"),
              "flood_too_slow": ("timeout", "time_limit")}
    out = os.path.join(work, "out")
    t0 = time.time()
    r = batch(man, "-o", out, "-j", "2")
    first_s = time.time() - t0
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert "6 distinct runs" in r.stderr and "6 to run" in r.stderr, r.stderr
    got = {row["label"]: row for row in rows(out)}
    assert list(got) == list(expect), list(got)
    for label, (st, code) in expect.items():
        assert got[label]["status"] == st, (label, got[label])
        assert got[label]["code"] == code, (label, got[label])
    # The messages say what is wrong, in the model's words.
    assert "contorl_points" in got["typo"]["message"], got["typo"]["message"]
    assert "'bottom' and 'horizon' intersect" in got["crossing"]["message"], got["crossing"]["message"]
    assert "time limit" in got["tetgen_too_slow"]["message"], got["tetgen_too_slow"]["message"]
    # (killed in simulate, or already in mesh on a slow machine or under a sanitizer)
    assert "still running at the run's time limit of 4 s" in got["flood_too_slow"]["message"], got["flood_too_slow"]
    # The killed run's processes are gone, and it took about its limit, not the waterflood's minutes.
    assert processes_in(out) == [], processes_in(out)
    assert 4 <= float(got["flood_too_slow"]["total_s"]) < 20, got["flood_too_slow"]["total_s"]
    # The good run's figures are those of its mesh file, read by meshio.
    run = os.path.join(out, "runs", got["good"]["run_id"])
    mesh = meshio.read(os.path.join(run, "mesh.tetgen", "mesh.vtu"))
    assert int(got["good"]["tets"]) == len(mesh.cells_dict["tetra"]), got["good"]["tets"]
    assert int(got["good"]["nodes"]) == len(mesh.points), got["good"]["nodes"]
    assert float(got["good"]["dihedral_min_deg"]) > 0 and float(got["good"]["aspect_ratio_max"]) >= 1.2247
    # Each run folder is complete (result.json) and holds the model it ran: a failure reproduces
    # with plain `sbrm check`.
    assert not [d for d in os.listdir(os.path.join(out, "runs")) if d.startswith(".")]
    rc = subprocess.run([sbrm, "check", "model.yaml"], cwd=os.path.join(out, "runs", got["typo"]["run_id"]),
                        capture_output=True, text=True).returncode
    assert rc == 1, rc
    # summary.json agrees with the table and counts every status once.
    s = json.load(open(os.path.join(out, "summary.json")))
    assert s["counts"] == {"ok": 1, "invalid_model": 2, "plc_check_failed": 1, "mesher_error": 1, "timeout": 1}, s["counts"]
    assert [t["status"] for t in s["table"]] == [got[k]["status"] for k in expect]
    # A second invocation runs nothing new: the same result files (inode and time), the same summary.
    before, summary = result_files(out), open(os.path.join(out, "summary.csv")).read()
    t0 = time.time()
    r = batch(man, "-o", out, "-j", "2")
    assert r.returncode == 0, r.stderr
    assert "6 with a result already, 0 to run" in r.stderr, r.stderr
    assert result_files(out) == before
    assert open(os.path.join(out, "summary.csv")).read() == summary
    assert time.time() - t0 < first_s, (time.time() - t0, first_s)
elif case == "resume":
    # kill -9 of the driver halfway, then a rerun: the summary equals an uninterrupted batch's.
    man = write("sweep.yaml", f"""
name: resume
sweep:
  model: {data('paper/model.yaml')}
  seed: 7
  perturb:
    - {{curves: [c12, c15]}}
    - {{curves: [c13, c22], components: [z]}}
  amplitudes: [1, 30]
  variants: 3
""")
    full = os.path.join(work, "full")
    r = batch(man, "-o", full, "-j", "1")
    assert r.returncode == 0, r.stderr
    ref = rows(full)
    assert len(ref) == 6 and len({x["run_id"] for x in ref}) == 6, ref
    out = os.path.join(work, "killed")
    p = subprocess.Popen([sbrm, "batch", man, "-o", out, "-j", "1"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and len(result_files(out) if os.path.isdir(os.path.join(out, "runs")) else {}) < 2:
        time.sleep(0.02)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    done = result_files(out)
    assert 2 <= len(done) < 6, len(done)
    assert not os.path.exists(os.path.join(out, "summary.csv"))
    # Complete or absent: every run folder has its result.json; a half-done run is only a staging folder.
    for d in os.listdir(os.path.join(out, "runs")):
        assert d.startswith(".staging-") or d in done, d
    time.sleep(0.5)  # the killed driver's worker dies with it (PR_SET_PDEATHSIG)
    assert processes_in(out) == [], processes_in(out)
    r = batch(man, "-o", out, "-j", "1")
    assert r.returncode == 0, r.stderr
    assert f"{len(done)} with a result already, {6 - len(done)} to run" in r.stderr, r.stderr
    assert {k: v for k, v in result_files(out).items() if k in done} == done  # kept, not redone
    assert not [d for d in os.listdir(os.path.join(out, "runs")) if d.startswith(".")]
    assert without_timing(rows(out)) == without_timing(ref)
    # The statuses are real: the unperturbed-looking 1 m variants mesh.
    assert all(x["status"] == "ok" for x in ref if x["amplitude_m"] == "1"), ref
elif case == "cgal_stages":
    # Both meshers and the compare stage as batch stages, on the X-junction model whose planar
    # surfaces both meshers keep exactly: every run ok, with CGAL's figures and compare.json.
    man = write("both.yaml", f"""
name: both
mesher: both
stages: [check, mesh, quality, compare]
models:
  - {{model: {data('examples/crossing_pair.yaml')}, name: x}}
""")
    out = os.path.join(work, "out")
    r = batch(man, "-o", out)
    assert r.returncode == 0, r.stderr
    rs = rows(out)
    assert len(rs) == 1 and rs[0]["status"] == "ok", rs
    run = os.path.join(out, "runs", rs[0]["run_id"])
    for folder in ("mesh.tetgen", "mesh.cgal", "quality.tetgen", "quality.cgal", "compare"):
        assert os.path.isdir(os.path.join(run, folder)), folder
    c = json.load(open(os.path.join(run, "compare", "compare.json")))
    for m in ("tetgen", "cgal"):
        for reg in c[m]["mesh"]["regions"]:
            assert abs(reg["volume"] - 250000) <= 1e-9 * 250000, (m, reg)
    cg = json.load(open(os.path.join(run, "mesh.cgal", "report.json")))
    assert cg["mesh"]["mesher"] == "cgal"
elif case == "manifest_errors":
    # Bad manifests: exit 1, every problem with the file, line and column and the key.
    def expect_error(name, text, key, needle):
        path = write(name, text)
        r = batch(path, "-o", os.path.join(work, "o_" + name))
        assert r.returncode == 1, (name, r.returncode, r.stderr)
        lines = text.split("\n")
        line = next(i + 1 for i, l in enumerate(lines) if key in l)
        assert re.search(rf"{re.escape(path)}:{line}:\d+: key '[^']*'", r.stderr), (name, line, r.stderr)
        assert needle in r.stderr, (name, r.stderr)
        assert not os.path.exists(os.path.join(work, "o_" + name, "summary.csv"))
    good = data('examples/layered_box.yaml')
    expect_error("typo.yaml", f"models:\n  - model: {good}\nstagse: [check]\n", "stagse",
                 "did you mean 'stages'?")
    expect_error("mesher.yaml", f"mesher: cgl\nmodels: [{good}]\n", "mesher", "did you mean 'cgal'?")
    expect_error("curve.yaml", f"sweep:\n  model: {good}\n  perturb:\n    - curves: [h_s, h_sx]\n  amplitudes: [1]\n",
                 "curves", "curve 'h_sx' is not in the model")
    expect_error("missing.yaml", "models:\n  - model: no/such/model.yaml\n", "model:", "cannot open the model file")
    expect_error("limit.yaml", f"limits: {{time: -1}}\nmodels: [{good}]\n", "limits", "expected a number > 0")
    expect_error("needs.yaml", f"stages: [quality]\nmodels: [{good}]\n", "stages", "needs stage 'mesh'")
    expect_error("line.yaml", f"sweep:\n  model: {good}\n  perturb:\n    - curves: [t_w]\n  amplitudes: [1]\n",
                 "curves", "no interior control points")
    # Issue 23, item 5: bounds on the work and nonsense limits refused by the reader, with the remedy
    # (1e9 variants hung the driver; 1e10 overflowed and ran nothing; a memory limit of a byte or a
    # MiB made the worker crash with SIGSEGV).
    for n in ("1000000000", "1e10"):
        expect_error(f"variants_{n}.yaml",
                     f"sweep:\n  model: {good}\n  perturb:\n    - curves: [h_s]\n  amplitudes: [1]\n  variants: {n}\n",
                     "variants", "more than the 100000 runs a batch takes")
    expect_error("rows.yaml",
                 f"sweep:\n  model: {good}\n  perturb:\n    - curves: [h_s]\n  amplitudes: [{', '.join(['1'] * 400)}]\n"
                 f"  variants: 300\n", "  model: ", "the manifest makes 120000 runs")
    for mb in ("0.000001", "1"):
        expect_error(f"memory_{mb}.yaml", f"limits: {{memory: {mb}}}\nmodels: [{good}]\n", "limits",
                     "less than the 64 MiB an sbrm worker needs to start")
    r = batch(write("jobs.yaml", f"models: [{good}]\n"), "-o", os.path.join(work, "o_jobs"), "-j", "10000")
    assert r.returncode != 0 and "10000" in r.stderr and "256" in r.stderr, (r.returncode, r.stderr)
    assert not os.path.exists(os.path.join(work, "o_jobs", "summary.csv"))
elif case == "memory_limit":
    # A run under a memory limit it cannot mesh in ends as out_of_memory, never as a crash (before
    # the fix of sbrm mesh, a bad_alloc while the writers ran was a use-after-free, SIGSEGV, and a
    # thread that could not start was std::terminate, SIGABRT); a generous limit meshes.
    entries = "".join(f"  - {{model: {data('buckley_leverett/model.yaml')}, name: m{mb}, stages: [mesh], "
                      f"limits: {{memory: {mb}}}}}\n" for mb in (70, 80, 85, 90, 95, 100, 105, 110, 4096))
    man = write("memory.yaml", "models:\n" + entries)
    out = os.path.join(work, "out")
    r = batch(man, "-o", out, "-j", "2")
    assert r.returncode == 0, r.stderr
    got = {x["label"]: x for x in rows(out)}
    assert got["m70"]["status"] == "out_of_memory", got["m70"]
    assert got["m4096"]["status"] == "ok", got["m4096"]
    for label, x in got.items():
        assert x["status"] in ("ok", "out_of_memory"), (label, x["status"], x["code"], x["message"])
elif case == "corpus_verdicts":
    # Issue #12: every broken model of the corpus (data/broken/) is a failure found before meshing,
    # invalid_model or plc_check_failed, never a mesher error, a timeout or a crash; the stage run
    # is mesh alone, so sbrm mesh itself must refuse it before TetGen starts. Its message is located
    # in the model's file (the run's copy, model.yaml: FILE:LINE:COLUMN).
    broken = sorted(f for f in os.listdir(data("broken")) if not f.startswith("."))
    assert len(broken) >= 60, len(broken)
    entries = "".join(f"  - {{model: {data('broken/' + f)}, name: {os.path.splitext(f)[0]}}}\n" for f in broken)
    man = write("corpus.yaml", "stages: [mesh]\nlimits: {time: 120, memory: 8192}\nmodels:\n" + entries)
    out = os.path.join(work, "out")
    r = batch(man, "-o", out, "-j", "2", timeout=900)
    assert r.returncode == 0, (r.returncode, r.stderr)
    got = {x["label"]: x for x in rows(out)}
    assert sorted(got) == sorted(os.path.splitext(f)[0] for f in broken), sorted(got)
    bad = {k: (x["status"], x["code"], x["message"][:200]) for k, x in got.items()
           if x["status"] not in ("invalid_model", "plc_check_failed")}
    assert not bad, bad
    for f in broken:
        x = got[os.path.splitext(f)[0]]
        assert re.match(r"\S+\.(yaml|json):[1-9][0-9]*:[1-9][0-9]*: ", x["message"]), (f, x["message"][:300])
    counts = {}
    for x in got.values():
        counts[x["status"]] = counts.get(x["status"], 0) + 1
    print(counts)
elif case == "wrong_regions":
    # A variant of the paper sweep that passes the PLC check and that TetGen meshes, but with tets
    # in the wrong region (data/sweeps/regressions/): the batch must not call it ok. The truth is
    # independent: region labels by vertical rays against the PLC; the unperturbed model is the
    # control (ok, and every label agrees with the rays).
    man = write("regions.yaml", f"""
models:
  - {{model: {data('paper/model.yaml')}, name: paper}}
  - {{model: {data('sweeps/regressions/paper_a20_v8_wrong_regions.yaml')}, name: a20_v8,
     set: {{mesh.min_wedge_angle: 0}}}}
  - {{model: {data('sweeps/regressions/paper_a20_v8_wrong_regions.yaml')}, name: a20_v8_checked}}
""")
    out = os.path.join(work, "out")
    r = batch(man, "-o", out, "-j", "2")
    assert r.returncode == 0, r.stderr
    got = {x["label"]: x for x in rows(out)}
    # With the wedge limit (mesh.min_wedge_angle, 0.1 degrees by default) the variant fails before
    # meshing; without it TetGen meshes it and the batch sees the wrong regions.
    checked = got.pop("a20_v8_checked")
    assert checked["status"] == "plc_check_failed" and checked["code"] == "thin_wedge", checked
    for label in got:
        mesh_label, rays, vol = paper_regions_by_rays(os.path.join(out, "runs", got[label]["run_id"], "mesh.tetgen"))
        wrong = mesh_label != rays
        print(label, got[label]["status"], got[label]["code"], "tets in the wrong region:", wrong.sum(), vol[wrong].sum())
        if wrong.sum() == 0:
            assert got[label]["status"] == "ok", got[label]
        else:
            assert got[label]["status"] == "mesher_error" and got[label]["code"] == "region_volumes", got[label]
            assert "region volume error" in got[label]["message"], got[label]["message"]
    assert got["paper"]["status"] == "ok", got["paper"]
elif case == "sweep_expansion":
    # The rows a sweep expands into and the models it writes, read back by PyYAML and compared with
    # the source model: only the named curves' interior points move, only along the named axes, by
    # at most the amplitude; a variant's offsets scale with the amplitude; the mesh sizes land in
    # mesh.target_edge_length; identical content is one run.
    import yaml
    box = data("examples/layered_box.yaml")
    man = write("sweep.yaml", f"""
stages: [check]
models:
  - {{model: {box}, name: kept, stages: [check, mesh], keep: reports}}
sweep:
  model: {box}
  name: box
  seed: 11
  perturb:
    - {{curves: [h_s], components: [z]}}
    - {{curves: [h_n, b_w]}}
  amplitudes: [0, 1, 2]
  variants: 2
  mesh_sizes: [10, 5]
""")
    out = os.path.join(work, "out")
    r = batch(man, "-o", out, "--gather")  # nothing has run yet: every row is missing, exit 2
    assert r.returncode == 2 and {x["status"] for x in rows(out)} == {"missing"}, (r.returncode, r.stderr)
    r = batch(man, "-o", out)
    assert r.returncode == 0, r.stderr
    rs = rows(out)
    assert len(rs) == 1 + 3 * 2 * 2, len(rs)
    assert [(x["amplitude_m"], x["variant"], x["mesh_size_m"]) for x in rs[1:]] == \
        [(a, v, h) for a in ("0", "1", "2") for v in ("0", "1") for h in ("10", "5")]
    assert len({x["run_id"] for x in rs}) == 1 + 2 + 2 * 2 * 2  # amplitude 0: one run per mesh size
    kept = os.path.join(out, "runs", rs[0]["run_id"], "mesh.tetgen")
    assert os.listdir(kept) == ["report.json"] and int(rs[0]["tets"]) > 0, (os.listdir(kept), rs[0])
    src_model = yaml.safe_load(open(box))
    curves0 = {c["name"]: c for c in src_model["curves"]}

    def model_of(row):
        return yaml.safe_load(open(os.path.join(out, "runs", row["run_id"], "model.yaml")))

    def offsets(m):
        d = {}
        for c in m["curves"]:
            p0 = curves0[c["name"]]["control_points"]
            d[c["name"]] = [[float(q[k]) - float(p[k]) for k in range(3)] for p, q in zip(p0, c["control_points"])]
        return d

    by = {(x["amplitude_m"], x["variant"], x["mesh_size_m"]): x for x in rs[1:]}
    for (a, v, h), x in by.items():
        m = model_of(x)
        assert m["mesh"]["target_edge_length"] == float(h), m["mesh"]
        off = offsets(m)
        for name, o in off.items():
            moved = {"h_s": [2], "h_n": [0, 1, 2], "b_w": [0, 1, 2]}.get(name, [])
            for i, p in enumerate(o):
                for k in range(3):
                    if k in moved and 0 < i < len(o) - 1:
                        assert abs(p[k]) <= float(a), (name, i, k, p, a)
                    else:
                        assert p[k] == 0, (name, i, k, p)
        if a != "0":
            assert any(p[2] != 0 for p in off["h_s"][1:-1]), off["h_s"]
    # A variant's offsets at 2 m are twice its offsets at 1 m; the two variants differ.
    for v in ("0", "1"):
        o1, o2 = offsets(model_of(by[("1", v, "10")])), offsets(model_of(by[("2", v, "10")]))
        for name in ("h_s", "h_n", "b_w"):
            for p, q in zip(o1[name], o2[name]):
                for k in range(3):
                    assert abs(q[k] - 2 * p[k]) < 1e-9, (name, p, q)
    assert offsets(model_of(by[("1", "0", "10")]))["h_n"] != offsets(model_of(by[("1", "1", "10")]))["h_n"]
    # The same manifest elsewhere: the same ids (seeded, content-hashed).
    r = batch(man, "-o", os.path.join(work, "again"))
    assert [x["run_id"] for x in rows(os.path.join(work, "again"))] == [x["run_id"] for x in rs]
else:
    sys.exit(f"unknown case {case}")
print("ok:", case)
