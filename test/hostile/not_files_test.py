#!/usr/bin/python3
"""Inputs that are not files (issue 23, item 4): a FIFO, a character device (/dev/zero,
/dev/urandom) or a directory given as a model, a manifest or a mesh is refused at once, named and
with what was expected: nothing waits on a pipe, nothing reads without end.
Usage: not_files_test.py SBRM SOURCE_DIR WORKDIR
"""
import os
import shutil
import subprocess
import sys
import time

sbrm, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
fifo = os.path.join(work, "model.yaml")
os.mkfifo(fifo)
fifo_vtu = os.path.join(work, "mesh.vtu")
os.mkfifo(fifo_vtu)

cases = [
    (["check", fifo], "is a FIFO (a named pipe), not a model file"),
    (["mesh", fifo, "-o", os.path.join(work, "o1")], "is a FIFO (a named pipe), not a model file"),
    (["check", "/dev/zero"], "is a character device, not a model file"),
    (["build", "/dev/urandom", "-o", os.path.join(work, "o2")], "is a character device, not a model file"),
    (["batch", "/dev/urandom", "-o", os.path.join(work, "o3")], "is a character device, not a manifest"),
    (["batch", fifo, "-o", os.path.join(work, "o4")], "is a FIFO (a named pipe), not a manifest"),
    (["quality", fifo_vtu], "is a FIFO (a named pipe), not a mesh file"),
]
for args, expected in cases:
    t0 = time.time()
    r = subprocess.run([sbrm, *args], capture_output=True, text=True, timeout=30)
    dt = time.time() - t0
    assert r.returncode == 1, f"{args}: exit {r.returncode}: {r.stderr[-1500:]}"
    assert expected in r.stderr and "expected a regular file" in r.stderr, f"{args}: {r.stderr[-1500:]}"
    assert dt < 10, f"{args}: {dt:.1f} s"
    print(f"{' '.join(args[:2])}: refused in {dt:.2f} s: {r.stderr.splitlines()[0]}")

# The Python module: a ModelError, not a hang or a read without end.
env = dict(os.environ)
code = f"""
import sbrm
for p in ({fifo!r}, "/dev/zero"):
    try:
        sbrm.load_model(p)
        raise SystemExit("accepted " + p)
    except sbrm.ModelError as e:
        assert "expected a regular file" in str(e), str(e)
print("python: refused")
"""
if os.environ.get("PYTHONPATH"):
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    print(r.stdout.strip())
else:
    print("SKIP python: PYTHONPATH does not name the build's module")
print("not_files: ok")
