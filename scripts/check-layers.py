#!/usr/bin/env python3
"""Checks the include lines of sbrm's own code against the layer order (docs/design.md):

    core <- meshing, solver <- apps/stages <- apps/report <- apps/cli, apps/batch, python

A file may include project headers of its own layer and of the layers below it, never above; meshing
and solver never include each other; apps/batch never includes apps/cli (the command line dispatches
to the batch, not the other way round). Prints every violation as FILE:LINE: and exits 1 if any.

    scripts/check-layers.py [ROOT]      ROOT defaults to the repository this script is in
"""
import pathlib
import re
import sys

# layer -> the layers (folders) it may include from, besides its own
ALLOWED = {
    "core": set(),
    "meshing": {"core"},
    "solver": {"core"},
    "apps/stages": {"core", "meshing", "solver"},
    "apps/report": {"core", "meshing", "solver", "apps/stages"},
    "apps/batch": {"core", "meshing", "solver", "apps/stages", "apps/report"},
    "apps/cli": {"core", "meshing", "solver", "apps/stages", "apps/report", "apps/batch"},
    "python": {"core", "meshing", "solver", "apps/stages", "apps/report"},
}
# longest prefix first, so that apps/stages wins over a bare apps
LAYERS = sorted(ALLOWED, key=len, reverse=True)
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def layer_of(rel: str):
    for layer in LAYERS:
        if rel == layer or rel.startswith(layer + "/"):
            return layer
    return None


def check(root: pathlib.Path):
    problems = []
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".cpp", ".hpp", ".h") or not path.is_file():
            continue
        rel = path.relative_to(root).as_posix()
        if rel.startswith(("build", "test/", ".")):
            continue
        own = layer_of(rel)
        if own is None:
            if rel.startswith("apps/") and rel.count("/") == 1:
                problems.append(f"{rel}:1: a source file in apps/ itself, outside its layers "
                                f"(stages, report, cli, batch)")
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = layer_of(m.group(1))
            if target is None:
                if m.group(1).startswith("apps/"):
                    problems.append(f"{rel}:{n}: includes {m.group(1)}, which is in no layer of apps/ "
                                    f"(stages, report, cli, batch)")
                continue
            if target != own and target not in ALLOWED[own]:
                problems.append(f"{rel}:{n}: {own} includes {m.group(1)} from {target}, a layer it may not "
                                f"depend on (allowed: {', '.join(sorted(ALLOWED[own] | {own}))})")
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"check-layers: {len(problems)} upward or sideways include(s) in {root}")
        return 1
    print(f"check-layers: every include of {root} follows the layer order")
    return 0


if __name__ == "__main__":
    sys.exit(main())
