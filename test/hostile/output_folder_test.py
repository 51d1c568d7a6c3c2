#!/usr/bin/python3
"""The output folder is shared with its user (issue 23, item 2): sbrm never deletes, moves or
overwrites a file it did not write; a rerun removes its own stale files; a write error is a located
error with an exit code and leaves nothing that looks like success; staging never stays.
Usage: output_folder_test.py SBRM SOURCE_DIR WORKDIR CASE
"""
import json
import os
import resource
import shutil
import subprocess
import sys

sbrm, src, work, case = sys.argv[1:5]
# A tmpfs an interrupted full_disk run left mounted goes first (rmtree cannot remove a mount point).
subprocess.run(["umount", os.path.join(work, "tmpfs")], capture_output=True)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work, exist_ok=True)
MANIFEST = ".sbrm-files.json"
small = os.path.join(src, "data/hostile/flat_layers.yaml")       # meshes in about a second
broken = os.path.join(src, "data/broken/second_document.yaml")   # an invalid model


def run(*args, **kw):
    return subprocess.run([sbrm, *args], capture_output=True, text=True, timeout=300, **kw)


def listing(d):
    return sorted(f for f in os.listdir(d) if f != MANIFEST)


def snapshot(d):
    """Every file below d (the manifest apart) with its bytes."""
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            if f != MANIFEST:
                out[os.path.relpath(p, d)] = open(p, "rb").read()
    return out


def report(d):
    return json.load(open(os.path.join(d, "report.json")))


if case == "users_previous_folder_survives":
    # The fault of the hidden corpus: the user's own OUT/previous/ was replaced by a failed rerun.
    out = os.path.join(work, "out")
    os.makedirs(os.path.join(out, "previous"))
    mine = {"previous/notes.txt": b"my notes\n", "previous/mesh.vtu": b"my own mesh, not sbrm's\n",
            "keep.txt": b"a file of mine beside the results\n"}
    for n, b in mine.items():
        open(os.path.join(out, n), "wb").write(b)
    assert run("mesh", small, "-o", out).returncode == 0
    good = {n: b for n, b in snapshot(out).items() if n not in mine}
    assert "mesh.vtu" in good and report(out)["ok"] is True
    r = run("mesh", broken, "-o", out)
    assert r.returncode == 1, (r.returncode, r.stderr)
    after = snapshot(out)
    for n, b in mine.items():
        assert after.get(n) == b, f"the user's {n} was changed or removed"
    rep = report(out)
    assert rep["ok"] is False and rep["previous_results"]["folder"] == "previous-2", rep.get("previous_results")
    moved = {n[len("previous-2/"):]: b for n, b in after.items() if n.startswith("previous-2/")}
    assert moved == good, sorted(set(moved) ^ set(good))
    assert "previous-2" in r.stderr, r.stderr
    # A second failure after a new success: sbrm's previous-2/ is replaced, the user's previous/ stays.
    assert run("mesh", small, "-o", out).returncode == 0
    assert run("mesh", broken, "-o", out).returncode == 1
    after = snapshot(out)
    for n, b in mine.items():
        assert after.get(n) == b, f"the user's {n} was changed or removed"
    assert report(out)["previous_results"]["folder"] == "previous-2"
    assert not os.path.exists(os.path.join(out, "previous-3"))
elif case == "users_file_is_never_replaced":
    out = os.path.join(work, "out")
    os.makedirs(out)
    open(os.path.join(out, "mesh.vtu"), "wb").write(b"the user's mesh.vtu\n")
    r = run("mesh", small, "-o", out)
    assert r.returncode != 0, "a run replaced a file sbrm did not write"
    assert open(os.path.join(out, "mesh.vtu"), "rb").read() == b"the user's mesh.vtu\n"
    assert "mesh.vtu' is in the way" in r.stderr and "not a file sbrm wrote" in r.stderr, r.stderr
    assert "another output folder" in r.stderr, r.stderr
    rep = report(out)
    assert rep["ok"] is False and "is in the way" in rep["error"]["message"], rep["error"]
    assert listing(out) == ["mesh.vtu", "report.json"], listing(out)
    # The user's own report.json: neither replaced by a result nor by a failure report.
    out2 = os.path.join(work, "out2")
    os.makedirs(out2)
    open(os.path.join(out2, "report.json"), "w").write('{"mine": true}\n')
    r = run("mesh", small, "-o", out2)
    assert r.returncode != 0 and open(os.path.join(out2, "report.json")).read() == '{"mine": true}\n', r.stderr
    assert "cannot write the failure report" in r.stderr, r.stderr
    assert listing(out2) == ["report.json"], listing(out2)
    # sbrm's own file changed by the user after the run is the user's now.
    out3 = os.path.join(work, "out3")
    assert run("mesh", small, "-o", out3).returncode == 0
    open(os.path.join(out3, "quality.csv"), "a").write("my edit\n")
    r = run("mesh", small, "-o", out3)
    assert r.returncode != 0 and "changed after sbrm wrote it" in r.stderr, r.stderr
    assert open(os.path.join(out3, "quality.csv")).read().endswith("my edit\n")
elif case == "rerun_removes_its_own_stale_files":
    out = os.path.join(work, "out")
    assert run("mesh", small, "-o", out, "--formats", "vtu,msh,tetgen").returncode == 0
    assert {"mesh.node", "mesh.ele", "mesh.face", "mesh.msh"} <= set(listing(out)), listing(out)
    open(os.path.join(out, "notes.txt"), "w").write("mine\n")
    assert run("mesh", small, "-o", out, "--formats", "vtu").returncode == 0
    names = set(listing(out))
    assert not names & {"mesh.node", "mesh.ele", "mesh.face", "mesh.msh"}, names
    listed = set(report(out)["files"]) | {"report.json"}
    assert names == listed | {"notes.txt"}, (names ^ (listed | {"notes.txt"}))
    assert open(os.path.join(out, "notes.txt")).read() == "mine\n"
    # A check into the folder: the mesh run's files are sbrm's and stale, the user's stays.
    assert run("check", small, "-o", out).returncode == 0
    assert listing(out) == ["notes.txt", "report.json"], listing(out)
elif case == "file_size_limit":
    # ulimit -f: a write fails (EFBIG) and is reported, the process is not killed by SIGXFSZ, and
    # the earlier run's report.json does not stay saying ok.
    out = os.path.join(work, "out")
    assert run("mesh", small, "-o", out).returncode == 0
    limit = 64 * 1024  # bytes: report.json fits, mesh.vtu does not

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    r = run("mesh", small, "-o", out, preexec_fn=small_files)
    assert r.returncode in (1, 2), f"exit {r.returncode} (killed by a signal?): {r.stderr[-2000:]}"
    assert "error" in r.stderr and ("File too large" in r.stderr or "failed" in r.stderr), r.stderr[-2000:]
    assert "/.sbrm-staging-" in r.stderr or "mesh" in r.stderr, r.stderr[-2000:]
    rep_path = os.path.join(out, "report.json")
    assert not os.path.exists(rep_path) or report(out)["ok"] is False, "an ok report.json stayed"
    assert not [f for f in os.listdir(out) if f.startswith(".sbrm-staging")], os.listdir(out)
elif case == "full_disk":
    # A real small tmpfs (root only): a full disk is an error naming the file, with an exit code,
    # never an abort (6a2909a ended in std::terminate at 4 MB: fmt's file flushed again while the
    # exception of its first failed write unwound), and nothing that looks like success stays.
    mnt = os.path.join(work, "tmpfs")
    os.makedirs(mnt, exist_ok=True)
    paper = os.path.join(src, "data/paper/model.yaml")
    for size in ("4m", "20m"):
        m = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", mnt], capture_output=True, text=True)
        if m.returncode != 0:
            print(f"SKIP full_disk: cannot mount a tmpfs here ({m.stderr.strip()}); needs root")
            sys.exit(0)
        try:
            out = os.path.join(mnt, "out")
            # An earlier successful check (a small report) in the folder, then a mesh run that fills the disk.
            assert run("check", paper, "-o", out).returncode == 0
            assert report(out)["ok"] is True
            r = run("mesh", paper, "-o", out, "--formats", "vtu,msh,tetgen")
            assert r.returncode == 2, f"{size}: exit {r.returncode}: {r.stderr[-2000:]}"
            assert "terminate called" not in r.stderr, r.stderr[-2000:]
            assert "cannot write" in r.stderr and "No space left on device" in r.stderr, r.stderr[-2000:]
            rep_path = os.path.join(out, "report.json")
            if os.path.exists(rep_path):
                rep = report(out)
                assert rep["ok"] is False and rep["error"]["kind"] == "output", rep
            assert not [f for f in os.listdir(out) if f.startswith(".sbrm-staging")], os.listdir(out)
            print(f"full_disk {size}: {r.stderr.splitlines()[0]}")
        finally:
            subprocess.run(["umount", mnt])
elif case == "stale_staging_is_removed":
    # A staging folder of a process that is gone (SIGKILL) goes with the next run; one without
    # sbrm's marker (the user's, whatever its name) stays.
    out = os.path.join(work, "out")
    assert run("check", small, "-o", out).returncode == 0
    p = subprocess.Popen(["sleep", "0"])
    p.wait()
    dead = os.path.join(out, f".sbrm-staging-{p.pid}")
    os.makedirs(dead)
    open(os.path.join(dead, ".sbrm-staging"), "w").write("x\n")
    open(os.path.join(dead, "mesh.vtu"), "w").write("half written\n")
    users = os.path.join(out, ".sbrm-staging-1")
    os.makedirs(users)
    open(os.path.join(users, "mine.txt"), "w").write("mine\n")
    assert run("check", small, "-o", out).returncode == 0
    assert not os.path.exists(dead), os.listdir(out)
    assert open(os.path.join(users, "mine.txt")).read() == "mine\n"
else:
    sys.exit(f"unknown case {case}")
print(f"output_folder {case}: ok")
