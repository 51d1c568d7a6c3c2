#!/usr/bin/python3
"""Signals and children (issue 23, item 3): after SIGTERM, SIGINT or SIGKILL of `sbrm mesh` or of
the batch driver, no process it started (the forked TetGen child, the batch's workers and their
children) outlives it by more than a second, looked for by process id; a caught signal leaves no
staging folder. Usage: signals_test.py SBRM SOURCE_DIR WORKDIR CASE
CASE: mesh_TERM | mesh_INT | mesh_KILL | batch_TERM | batch_KILL
"""
import os
import shutil
import signal
import subprocess
import sys
import time

sbrm, src, work, case = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
what, signame = case.split("_")
sig = getattr(signal, "SIG" + signame)

# The paper's model with small tets: TetGen meshes it for several seconds (its child is then
# surely alive when the signal comes).
slow = os.path.join(work, "slow.yaml")
text = open(os.path.join(src, "data/paper/model.yaml")).read()
text = text.replace("tetgen: {radius_edge: 1.8, min_dihedral: 14}",
                    "tetgen: {radius_edge: 1.8, min_dihedral: 14, max_volume: 300}")
assert "max_volume: 300" in text
open(slow, "w").write(text)


def state(pid):
    try:
        return open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0]
    except OSError:
        return None  # gone


def children_of(pid):
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                fields = open(f"/proc/{d}/stat").read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(d))
    return out


def descendants(pid):
    todo, seen = [pid], []
    while todo:
        for c in children_of(todo.pop()):
            seen.append(c)
            todo.append(c)
    return seen


def alive(pid):
    s = state(pid)
    return s is not None and s != "Z"


out = os.path.join(work, "out")
if what == "mesh":
    args = [sbrm, "mesh", slow, "-o", out]
    depth = 1  # sbrm -> the TetGen child
else:
    manifest = os.path.join(work, "batch.yaml")
    open(manifest, "w").write(f"stages: [mesh]\nmodels:\n  - model: {slow}\n    name: slow\n")
    args = [sbrm, "batch", manifest, "-o", out, "-j", "1"]
    depth = 2  # driver -> worker sbrm -> its TetGen child
p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
t0 = time.time()
tree = []
while time.time() - t0 < 120:
    tree = descendants(p.pid)
    if what == "mesh" and tree:
        break
    if what == "batch" and any(children_of(c) for c in tree):
        break
    if p.poll() is not None:
        sys.exit(f"sbrm ended (exit {p.returncode}) before its mesher started: {p.stderr.read()[-2000:]}")
    time.sleep(0.05)
assert tree, "no child process appeared within 120 s"
time.sleep(0.5)  # the child at work
tree = descendants(p.pid)
print(f"{case}: sbrm {p.pid}, its processes {tree}")
p.send_signal(sig)
try:
    p.wait(timeout=30)
except subprocess.TimeoutExpired:
    p.kill()
    sys.exit(f"sbrm did not end within 30 s of SIG{signame}")
t_end = time.time()
left = [c for c in tree if alive(c)]
while left and time.time() - t_end < 1.0:
    time.sleep(0.02)
    left = [c for c in left if alive(c)]
assert not left, f"processes {left} outlived sbrm by more than a second after SIG{signame}"
err = p.stderr.read()
if sig != signal.SIGKILL:
    if what == "mesh":
        assert p.returncode == -sig, f"exit {p.returncode}, expected to end by SIG{signame}: {err[-2000:]}"
        assert f"stopped by SIG{signame}" in err, err[-2000:]
        assert not os.path.exists(out) or not [f for f in os.listdir(out) if f.startswith(".sbrm-staging")], \
            os.listdir(out)
    else:
        assert p.returncode == 130, f"batch exit {p.returncode}: {err[-2000:]}"
        assert "interrupted" in err, err[-2000:]
print(f"{case}: sbrm ended {t_end - t0:.1f} s after its start; none of {tree} outlived it")
