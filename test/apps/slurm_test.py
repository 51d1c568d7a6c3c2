#!/usr/bin/python3
"""sbrm batch as a Slurm job array, for real: starts the one-node cluster of scripts/slurm-local.sh
(installing slurm-wlm and munge if missing), emits the sbatch scripts of a small manifest whose
statuses are known by construction, submits the array and the dependent gather job with sbatch,
waits, and checks that every run ran as an array task and that the gathered summary equals a
local batch's (wall times aside).
Usage: slurm_test.py SBRM SOURCE_DIR WORKDIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys

sbrm, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
TIMING = {"check_s", "mesh_s", "tetgen_s", "total_s"}


def data(p):
    return os.path.join(src, "data", p)


def run(*args, **kw):
    r = subprocess.run(list(args), capture_output=True, text=True, timeout=kw.get("timeout", 600))
    assert r.returncode == 0, (args, r.returncode, r.stdout, r.stderr)
    return r


def rows(out):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in csv.DictReader(open(os.path.join(out, "summary.csv")))]


run("bash", os.path.join(src, "scripts", "slurm-local.sh"), "start", timeout=900)
man = os.path.join(work, "slurm.yaml")
open(man, "w").write(f"""
name: slurm
limits: {{time: 120, memory: 2048}}
models:
  - {{model: {data('examples/layered_box.yaml')}, name: good}}
  - {{model: {data('broken/unknown_key.yaml')}, name: typo}}
  - {{model: {data('broken/plc_patches_cross.yaml')}, name: crossing}}
  - {{model: {data('paper/model.yaml')}, name: tetgen_too_slow, set: {{mesh.tetgen.time_limit: 0.001}}}}
""")
out = os.path.join(work, "out")
run(sbrm, "batch", man, "-o", out, "--emit-slurm")
job = run("sbatch", "--parsable", os.path.join(out, "slurm", "batch.sbatch")).stdout.strip().split(";")[0]
assert job.isdigit(), job
# The gather job waits for the array (afterany), and sbatch --wait for the gather job.
run("sbatch", "--wait", f"--dependency=afterany:{job}", os.path.join(out, "slurm", "gather.sbatch"), timeout=900)
assert os.path.exists(os.path.join(out, "summary.csv")), os.listdir(out)
got = {r["label"]: r for r in rows(out)}
expect = {"good": "ok", "typo": "invalid_model", "crossing": "plc_check_failed", "tetgen_too_slow": "mesher_error"}
assert {k: v["status"] for k, v in got.items()} == expect, got
# Every run was one task of that array.
tasks = set()
for r in got.values():
    res = json.load(open(os.path.join(out, "runs", r["run_id"], "result.json")))
    assert res["slurm"]["array_job_id"] == job, res.get("slurm")
    tasks.add(res["slurm"]["array_task_id"])
assert tasks == {"0", "1", "2", "3"}, tasks
# The same manifest run locally gives the same summary.
local = os.path.join(work, "local")
run(sbrm, "batch", man, "-o", local, "-j", "2")
assert rows(local) == rows(out)
print("ok: slurm array", job)
