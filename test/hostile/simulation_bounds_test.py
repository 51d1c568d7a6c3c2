#!/usr/bin/python3
"""Simulations with a bound on their work (issue 23, item 1): a run that needs more time steps than
simulation.max_steps is stopped early, from the estimate, with the option's file:line and the remedy,
and leaves a failure report. Usage: simulation_bounds_test.py SBRM SOURCE_DIR WORKDIR
"""
import json
import os
import re
import shutil
import subprocess
import sys
import time

sbrm, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
text = open(os.path.join(src, "data/examples/layered_box.yaml")).read()
assert "\nsimulation:" not in text
model = os.path.join(work, "bounded.yaml")
open(model, "w").write(text + "\nsimulation:\n  end_time: 3.0e9\n  max_steps: 60\n")
line = sum(1 for _ in open(model)) # max_steps is the last line
out = os.path.join(work, "out")
t0 = time.time()
r = subprocess.run([sbrm, "run", model, "-o", out, "--quiet"], capture_output=True, text=True, timeout=600)
dt = time.time() - t0
assert r.returncode == 1, f"exit {r.returncode}: {r.stderr[-2000:]}"
assert re.search(rf"{re.escape(model)}:{line}:\d+: simulation options: the run needs about \d+ steps", r.stderr), \
    r.stderr[-2000:]
assert "more than max_steps = 60" in r.stderr and "raise simulation.max_steps" in r.stderr, r.stderr[-2000:]
steps = int(re.search(r"\((\d+) so far\)", r.stderr).group(1))
assert 50 <= steps <= 61, steps  # stopped on the estimate, from the 50th step on
rep = json.load(open(os.path.join(out, "report.json")))
assert rep["ok"] is False and rep["error"]["kind"] == "invalid_input", rep["error"]
print(f"simulation_bounds: stopped after {steps} steps in {dt:.1f} s: {r.stderr.splitlines()[0][:200]}")
