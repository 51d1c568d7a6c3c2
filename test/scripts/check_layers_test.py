"""scripts/check-layers.py: the repository follows the layer order, and a planted upward include
of each kind is caught (named with its file and line) in a copy of the layout."""
import pathlib
import subprocess
import sys
import tempfile

root = pathlib.Path(sys.argv[1])
script = root / "scripts" / "check-layers.py"


def run(tree):
    return subprocess.run([sys.executable, str(script), str(tree)], capture_output=True, text=True)


r = run(root)
assert r.returncode == 0, f"the repository breaks the layer order:\n{r.stdout}{r.stderr}"

planted = {
    "core/a.hpp": ('#include "meshing/plc.hpp"', "core includes meshing/plc.hpp"),
    "meshing/b.cpp": ('#include "solver/impes.hpp"', "meshing includes solver/impes.hpp"),
    "apps/stages/c.cpp": ('#include "apps/report/pictures.hpp"', "apps/stages includes apps/report/pictures.hpp"),
    "apps/report/d.cpp": ('#include "apps/cli/failure.hpp"', "apps/report includes apps/cli/failure.hpp"),
    "apps/batch/e.cpp": ('#include "apps/cli/commands.hpp"', "apps/batch includes apps/cli/commands.hpp"),
    "python/f.cpp": ('#include "apps/batch/driver.hpp"', "python includes apps/batch/driver.hpp"),
    "apps/cli/h.cpp": ('#include "apps/old_name.hpp"', "in no layer of apps/"),
}
allowed = {
    "apps/cli/ok.cpp": '#include "apps/batch/driver.hpp"',
    "python/ok.cpp": '#include "apps/report/json.hpp"',
    "solver/ok.cpp": '#include <meshing/not_ours_angle_brackets.hpp>',
}
with tempfile.TemporaryDirectory() as d:
    tree = pathlib.Path(d)
    for rel, (line, _) in planted.items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_text(f"// planted\n{line}\n")
    for rel, line in allowed.items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_text(line + "\n")
    r = run(tree)
    assert r.returncode == 1, f"planted violations not caught (exit {r.returncode}):\n{r.stdout}"
    lines = [l for l in r.stdout.splitlines() if not l.startswith("check-layers:")]
    (tree / "apps/g.cpp").write_text("// a file of the old flat layout\n")
    assert len(lines) == len(planted), f"expected {len(planted)} violations, got:\n{r.stdout}"
    r = run(tree)
    assert "apps/g.cpp:1: a source file in apps/ itself" in r.stdout, r.stdout
    for rel, (_, words) in planted.items():
        hit = [l for l in lines if l.startswith(f"{rel}:2:")]
        assert hit and words in hit[0], f"{rel}: expected '{words}' at line 2, got {hit}"
print(f"check-layers: the repository is clean; {len(planted)} planted violations caught, {len(allowed)} allowed includes passed")
