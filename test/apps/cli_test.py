#!/usr/bin/python3
"""End-to-end checks of the command line: JSON input, and failed runs leave nothing behind.
Usage: cli_test.py SBRM SOURCE_DIR WORKDIR CASE
"""
import json
import os
import re
import shutil
import subprocess
import sys

import yaml

sbrm, src, work, case = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

# PyYAML resolves YAML 1.1, where 2.99808e7 (no '.' before the exponent's digits, no sign) is a
# string; sbrm reads YAML 1.2, where it is a number, and refuses quoted numbers. A YAML 1.2 float
# resolver makes the JSON hold the numbers the YAML file holds.
class Loader12(yaml.SafeLoader):
    pass


Loader12.add_implicit_resolver("tag:yaml.org,2002:float",
                               re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$"),
                               list("-+0123456789."))


def listing(d):
    """The folder's names without sbrm's record of what it wrote there (.sbrm-files.json)."""
    return sorted(f for f in os.listdir(d) if f != ".sbrm-files.json")


def run(*args):
    return subprocess.run([sbrm, *args], capture_output=True, text=True, timeout=120)


if case == "json":
    # The paper's model converted to JSON by PyYAML + json: the same model, read from JSON.
    model = yaml.load(open(os.path.join(src, "data/paper/model.yaml")), Loader=Loader12)
    path = os.path.join(work, "paper.json")
    json.dump(model, open(path, "w"), indent=1)
    r = run("check", path)
    assert r.returncode == 0, r.stderr
    assert "24 curves, 7 patches, 4 regions" in r.stdout, r.stdout
    ry = run("check", os.path.join(src, "data/paper/model.yaml"))
    assert ry.stdout.split("\n")[1:] == r.stdout.split("\n")[1:], (ry.stdout, r.stdout)
elif case == "failed_build_leaves_nothing":
    out = os.path.join(work, "out")
    r = run("build", os.path.join(src, "data/broken/corners_do_not_meet.yaml"), "-o", out)
    assert r.returncode == 1, (r.returncode, r.stderr)
    # The folder holds the failure report and nothing else: it never looks like a successful build.
    assert "corner (u=1,v=0)" in r.stderr and "no results were written" in r.stderr, r.stderr
    assert listing(out) == ["report.json"], listing(out)
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["ok"] is False and rep["error"]["kind"] == "invalid_input", rep
    assert rep["model_problems"] and rep["model_problems"][0]["line"] > 0, rep["model_problems"]
    assert rep["error"]["message"].startswith(rep["model_problems"][0]["file"]), rep["error"]
    # A failed rerun into the folder of a successful build replaces its report.json: the folder
    # then says the current model failed, not that the earlier one succeeded.
    good = os.path.join(work, "good")
    assert run("build", os.path.join(src, "data/paper/model.yaml"), "-o", good).returncode == 0
    assert json.load(open(os.path.join(good, "report.json")))["ok"] is True
    r = run("build", os.path.join(src, "data/broken/corners_do_not_meet.yaml"), "-o", good)
    assert r.returncode == 1, (r.returncode, r.stderr)
    rep = json.load(open(os.path.join(good, "report.json")))
    assert rep["ok"] is False and rep["error"]["kind"] == "invalid_input", rep
    # ... and its results go to good/previous/ (issue #12: they stayed, byte for byte, beside the
    # failure report): nothing in the folder looks like a result of the current model.
    assert listing(good) == ["previous", "report.json"], listing(good)
    assert "moved to" in r.stderr and "previous" in r.stderr, r.stderr
    assert json.load(open(os.path.join(good, "previous", "report.json")))["ok"] is True
    assert rep["previous_results"]["files"][-1] == "report.json", rep["previous_results"]
    # An output folder that cannot be created is an error with a message, not a crash.
    blocker = os.path.join(work, "file")
    open(blocker, "w").write("x")
    r = run("build", os.path.join(src, "data/paper/model.yaml"), "-o", os.path.join(blocker, "sub"))
    assert r.returncode == 2 and "cannot create the output folder" in r.stderr, (r.returncode, r.stderr)
elif case == "failed_rerun_moves_results_aside":
    # Issue #12 item 6: a mesh run, then failed reruns into its folder (an invalid model, a mesher
    # failure, a failing check -o). After each, the folder holds the failure report and previous/
    # with the last successful run's files byte for byte; no result file remains beside the report.
    out = os.path.join(work, "out")
    model = os.path.join(src, "data/hostile/flat_layers.yaml")
    assert run("mesh", model, "-o", out).returncode == 0
    before = {f: open(os.path.join(out, f), "rb").read() for f in listing(out)}
    assert "mesh.vtu" in before and json.loads(before["report.json"])["ok"] is True
    broken = os.path.join(src, "data/broken/second_document.yaml")
    r = run("mesh", broken, "-o", out)
    assert r.returncode == 1, r.stderr
    assert listing(out) == ["previous", "report.json"], listing(out)
    assert json.load(open(os.path.join(out, "report.json")))["ok"] is False
    moved = {f: open(os.path.join(out, "previous", f), "rb").read() for f in os.listdir(os.path.join(out, "previous"))}
    assert moved == before, sorted(set(moved) ^ set(before))
    # A second failure keeps the last successful run in previous/ (a failure report is not a result).
    r = run("check", broken, "-o", out)
    assert r.returncode == 1 and listing(out) == ["previous", "report.json"], listing(out)
    assert {f: open(os.path.join(out, "previous", f), "rb").read() for f in os.listdir(os.path.join(out, "previous"))} == before
    # A mesher failure after a new success: that success moves aside, the older previous/ goes.
    assert run("mesh", model, "-o", out).returncode == 0
    slow = os.path.join(work, "slow.yaml")
    open(slow, "w").write(open(model).read().replace("target_edge_length: 10", "target_edge_length: 10\n  tetgen: {time_limit: 1e-6}"))
    r = run("mesh", slow, "-o", out)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert listing(out) == ["previous", "report.json"], listing(out)
    assert json.load(open(os.path.join(out, "report.json")))["error"]["kind"] == "mesher_time_limit"
    assert json.load(open(os.path.join(out, "previous", "report.json")))["ok"] is True
    assert os.path.isfile(os.path.join(out, "previous", "mesh.vtu"))
elif case == "rebuild_replaces_outputs":
    out = os.path.join(work, "out")
    for model in ("data/examples/layered_box.yaml", "data/paper/model.yaml"):
        r = run("build", os.path.join(src, model), "-o", out)
        assert r.returncode == 0, r.stderr
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["counts"]["curves"] == 24, rep["counts"]
    assert not [f for f in os.listdir(out) if f.startswith(".sbrm-staging")], os.listdir(out)
elif case == "write_model":
    # Issue 24: sbrm build --write-model F writes the model with its crossings resolved; today's
    # hand-made path reads F and meshes it to the same regions and volumes (to 1e-9).
    auto = os.path.join(src, "data/examples/crossing_pair_auto.yaml")
    written = os.path.join(work, "resolved.yaml")
    r = run("build", auto, "-o", os.path.join(work, "b"), "--write-model", written)
    assert r.returncode == 0, r.stderr
    text = open(written).read()
    assert "\nintersections:" not in text and "horizon|fault" in text and "horizon:1" in text, text
    rep = json.load(open(os.path.join(work, "b", "report.json")))
    x = rep["intersections"]
    assert len(x) == 1 and x[0]["surfaces"] == ["horizon", "fault"] and x[0]["rule"] == "cross", x
    assert x[0]["from"]["point"] == [50, 0, 50] and x[0]["to"]["point"] == [50, 100, 50] and x[0]["exact"], x
    # curves.vtu marks the derived curve (1) and the cut parts of model curves (2); meshio reads it.
    import meshio
    cm = meshio.read(os.path.join(work, "b", "curves.vtu"))
    kind = cm.cell_data_dict["derived"]["line"]
    lines = cm.cells_dict["line"]
    on = lines[kind == 1]
    assert len(on) >= 2 and (cm.points[on.ravel(), 0] == 50).all() and (cm.points[on.ravel(), 2] == 50).all()
    assert (kind == 2).sum() > 0 and (kind == 0).sum() > 0
    vols = {}
    for name, model in (("auto", auto), ("written", written), ("hand", os.path.join(src, "data/examples/crossing_pair.yaml"))):
        o = os.path.join(work, name)
        r = run("mesh", model, "-o", o)
        assert r.returncode == 0, (name, r.stderr)
        rr = json.load(open(os.path.join(o, "report.json")))
        vols[name] = {g["name"]: g["volume"] for g in rr["mesh"]["regions"]}
    assert vols["auto"].keys() == vols["written"].keys() == vols["hand"].keys(), vols
    for k, v in vols["auto"].items():
        assert abs(v - 250000) <= 1e-9 * 250000, (k, v)
        assert abs(vols["written"][k] - v) <= 1e-9 * v and abs(vols["hand"][k] - v) <= 1e-9 * v, (k, vols)
    # The model file itself is never the target.
    r = run("build", auto, "-o", os.path.join(work, "b2"), "--write-model", auto)
    assert r.returncode == 1 and "is the model file itself" in r.stderr, r.stderr
    # A part of a curved patch lies on its parent's surface: written with `on_surface` (the parent's
    # four curves), it reads back to the same surface, so the written model meshes to the same
    # regions and volumes (to 1e-9).
    twisted = os.path.join(src, "data/examples/twisted_fault_auto.yaml")
    target = os.path.join(work, "twisted_written.yaml")
    r = run("build", twisted, "-o", os.path.join(work, "b3"), "--write-model", target)
    assert r.returncode == 0, r.stderr
    assert "on_surface" in open(target).read()
    vols = {}
    for name, model in (("twisted", twisted), ("twisted_written", target)):
        o = os.path.join(work, name)
        r = run("mesh", model, "-o", o)
        assert r.returncode == 0, (name, r.stderr)
        vols[name] = {g["name"]: g["volume"] for g in json.load(open(os.path.join(o, "report.json")))["mesh"]["regions"]}
    assert vols["twisted"].keys() == vols["twisted_written"].keys(), vols
    for k, v in vols["twisted"].items():
        assert abs(vols["twisted_written"][k] - v) <= 1e-9 * v, (k, vols)
elif case == "paper_auto":
    # Issue 24: data/paper/model_auto.yaml, the paper's pinch-outs computed instead of drawn, meshed
    # as the hand-made model is: the same regions, volumes within 2%, and mesh quality within 10%
    # (tets above aspect ratio 6, wrong-sign edges: at most 10% more; the smallest dihedral angle at
    # least 90% of the hand-made mesh's).
    # Then written out (sbrm build --write-model) and meshed again: the same regions and volumes
    # to 1e-9.
    written = os.path.join(work, "model_auto_written.yaml")
    r = run("build", os.path.join(src, "data/paper/model_auto.yaml"), "-o", os.path.join(work, "b"), "--write-model", written)
    assert r.returncode == 0, r.stderr
    reports = {}
    for name, path in (("model", os.path.join(src, "data/paper/model.yaml")),
                       ("model_auto", os.path.join(src, "data/paper/model_auto.yaml")), ("written", written)):
        o = os.path.join(work, name)
        r = run("mesh", path, "-o", o)
        assert r.returncode == 0, (name, r.stderr)
        reports[name] = json.load(open(os.path.join(o, "report.json")))
    vw = {g["name"]: g["volume"] for g in reports["written"]["mesh"]["regions"]}
    for g in reports["model_auto"]["mesh"]["regions"]:
        assert abs(vw[g["name"]] - g["volume"]) <= 1e-9 * g["volume"], (g, vw)
    hand, auto = reports["model"], reports["model_auto"]
    assert not hand.get("intersections") and len(auto["intersections"]) == 2, auto.get("intersections")
    assert [x["curve"] for x in auto["intersections"]] == ["s4|s6", "s5|s7"], auto["intersections"]
    for x, ends in zip(auto["intersections"], ("s6", "s7")):
        assert x["rule"] == "ends_at" and x["ends"] == ends and sorted([x["from"]["point"][1], x["to"]["point"][1]]) == [0, 500], x
        assert x["max_distance_to_surfaces_m"] <= 1e-5 and not x["exact"], x
    vh = {g["name"]: g["volume"] for g in hand["mesh"]["regions"]}
    va = {g["name"]: g["volume"] for g in auto["mesh"]["regions"]}
    assert vh.keys() == va.keys(), (vh, va)
    for k in vh:
        assert abs(va[k] - vh[k]) <= 0.02 * vh[k], (k, va[k], vh[k])
    qh, qa = hand["quality"], auto["quality"]
    assert qa["aspect_ratio"]["fraction_above_6"] <= 1.1 * qh["aspect_ratio"]["fraction_above_6"], (qa, qh)
    assert qa["dihedral_deg"]["min"] >= 0.9 * qh["dihedral_deg"]["min"], (qa, qh)
    wh, wa = hand["mesh_dual"]["wrong_sign_fraction"], auto["mesh_dual"]["wrong_sign_fraction"]
    assert wa <= 1.1 * wh, (wa, wh)
    print("paper_auto: volumes", {k: round(va[k] / vh[k] - 1, 5) for k in vh},
          "above 6", qa["aspect_ratio"]["fraction_above_6"], "vs", qh["aspect_ratio"]["fraction_above_6"],
          "min dihedral", qa["dihedral_deg"]["min"], "vs", qh["dihedral_deg"]["min"], "wrong-sign", wa, "vs", wh,
          "intersections_s", auto["timings"]["intersections_s"], "tetgen_s", auto["timings"]["tetgen_s"])
elif case == "memory":
    # Issue 28: report.json timings carry the peak resident memory of sbrm and of the mesher's child.
    # The truth from outside: a fresh interpreter runs sbrm once and reads the largest ru_maxrss of its
    # children (Linux counts the waited-for descendants, the mesher's child included).
    out = os.path.join(work, "out")
    probe = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, capture_output=True); "
             "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    r = subprocess.run([sys.executable, "-c", probe, sbrm, "mesh", os.path.join(src, "data/paper/model.yaml"), "-o", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    outside_mb = int(r.stdout.strip()) / 1024
    t = json.load(open(os.path.join(out, "report.json")))["timings"]
    assert t["peak_rss_mb"] > 0 and t["mesher_peak_rss_mb"] > 0, t
    ours = max(t["peak_rss_mb"], t["mesher_peak_rss_mb"])
    # The report is written after the figure is taken: a few MiB may come after it.
    assert ours <= outside_mb + 0.5 and ours >= 0.9 * outside_mb - 4, (ours, outside_mb, t)
    print("memory: sbrm", t["peak_rss_mb"], "MiB, the mesher", t["mesher_peak_rss_mb"], "MiB; from outside", outside_mb, "MiB")
elif case == "check_report":
    # A failing PLC check still writes a complete report with the problems.
    out = os.path.join(work, "bad")
    r = run("check", os.path.join(src, "data/broken/plc_gap_patch_side.yaml"), "-o", out)
    assert r.returncode == 1, r.stderr
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["valid_model"] is True and rep["plc"]["check"]["ok"] is False, rep["plc"]["check"]
    kinds = {p["kind"] for p in rep["plc"]["check"]["problems"]}
    assert {"open_edge", "two_seeds"} <= kinds, kinds
    # An invalid model: the diagnostics, with lines.
    out = os.path.join(work, "invalid")
    r = run("check", os.path.join(src, "data/broken/unknown_key.yaml"), "-o", out)
    assert r.returncode == 1
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["valid_model"] is False and rep["model_problems"][0]["line"] > 0, rep
    # A valid one.
    out = os.path.join(work, "good")
    r = run("check", os.path.join(src, "data/paper/model.yaml"), "-o", out)
    assert r.returncode == 0, r.stderr
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["plc"]["check"]["ok"] is True and rep["plc"]["check"]["problems"] == []
elif case == "quality_roundtrip":
    # `sbrm quality` on each file `sbrm mesh` writes measures the same mesh as `sbrm mesh` did.
    # The binary defaults with TetGen's files, and the ASCII files (sbrm mesh --formats).
    out = os.path.join(work, "mesh")
    r = run("mesh", os.path.join(src, "data/examples/layered_box.yaml"), "-o", out, "--formats", "vtu,msh,tetgen")
    assert r.returncode == 0, r.stderr
    ascii_out = os.path.join(work, "mesh_ascii")
    r = run("mesh", os.path.join(src, "data/examples/layered_box.yaml"), "-o", ascii_out, "--formats",
            "vtu-ascii,msh-ascii")
    assert r.returncode == 0, r.stderr
    ref = json.load(open(os.path.join(out, "report.json")))
    for f in ("mesh.vtu", "mesh.msh", "mesh.node", "mesh", os.path.join(ascii_out, "mesh.vtu"),
              os.path.join(ascii_out, "mesh.msh")):
        qo = os.path.join(work, "q_" + f.replace(".", "_").replace("/", "_"))
        r = run("quality", os.path.join(out, f), "-o", qo)
        assert r.returncode == 0, (f, r.stderr)
        rep = json.load(open(os.path.join(qo, "report.json")))
        assert rep["mesh"]["tets"] == ref["mesh"]["tets"] and rep["mesh"]["nodes"] == ref["mesh"]["nodes"], f
        for k, sub in (("aspect_ratio", "max"), ("dihedral_deg", "min"), ("dihedral_deg", "max"), ("radius_edge", "max")):
            a, b = rep["quality"][k][sub], ref["quality"][k][sub]
            assert abs(a - b) <= 1e-12 * abs(b), (f, k, sub, a, b)
        for ra, rb in zip(rep["mesh"]["regions"], ref["mesh"]["regions"]):
            assert abs(ra["volume"] - rb["volume"]) <= 1e-12 * rb["volume"], (f, ra, rb)
        assert os.path.isfile(os.path.join(qo, "quality.csv")) and os.path.isfile(os.path.join(qo, "quality.svg"))
    # An unknown or repeated format: refused before any work, naming the choices.
    for bad_formats in ("vtk", "vtu,vtu-ascii", ""):
        r = run("mesh", os.path.join(src, "data/examples/layered_box.yaml"), "-o", os.path.join(work, "bad_formats"),
                "--formats", bad_formats)
        assert r.returncode == 2 and "vtu, vtu-ascii, msh, msh-ascii, tetgen" in r.stderr, (bad_formats, r.stderr)
        assert not os.path.exists(os.path.join(work, "bad_formats")), bad_formats
    # A file that is not a mesh: a clear error naming it.
    bad = os.path.join(work, "bad.ele")
    open(os.path.join(work, "bad.node"), "w").write("3 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n")
    open(bad, "w").write("1 4 0\n0 0 1 2 7\n")
    r = run("quality", bad)
    assert r.returncode == 1 and "bad.ele" in r.stderr and "point 7 is not in bad.node" in r.stderr, r.stderr
elif case == "mesher_failure_is_reported":
    # A TetGen time limit far too short for the model: a clear error, exit 3, nothing written.
    model = yaml.load(open(os.path.join(src, "data/paper/model.yaml")), Loader=Loader12)
    model["mesh"]["tetgen"] = {"time_limit": 0.001}
    path = os.path.join(work, "short.yaml")
    yaml.safe_dump(model, open(path, "w"))
    out = os.path.join(work, "out")
    r = run("mesh", path, "-o", out)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "did not finish within the time limit" in r.stderr and "no results were written" in r.stderr, r.stderr
    # Only the failure report, with the failure as values (what sbrm batch classifies by).
    assert [f for f in os.listdir(out) if not f.startswith(".")] == ["report.json"], os.listdir(out)
    rep = json.load(open(os.path.join(out, "report.json")))
    assert rep["ok"] is False, rep
    assert rep["error"]["kind"] == "mesher_time_limit" and rep["error"]["signal"] == 0, rep["error"]
    assert "did not finish within the time limit" in rep["error"]["message"], rep["error"]
else:
    sys.exit(f"unknown case {case}")
print("ok:", case)
