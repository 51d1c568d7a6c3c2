#!/usr/bin/env python3
"""The length of every function body in sbrm's own C++ (core, meshing, solver, apps, python), by
brace matching on the text with comments, strings and character literals blanked out.

A function is a top-level brace block (at namespace or class scope) whose opening brace follows a
closing parenthesis, possibly with qualifiers (const, noexcept, override, -> T, a constructor's
initialiser list) between. Its length is the number of lines from the line of its name to its closing
brace. Lambdas count towards the function that holds them.

    scripts/function-lengths.py [--top N] [--max L] [--except NAME ...] [ROOT]

prints the N longest (default 20) as `lines  file:line  name`; with --max, exits 1 when a function
not excepted is longer than L lines. .ci/run does not call it yet: the longest functions are being
split (issue 29, item 3); the figure is in the closing notes.
"""
import argparse
import pathlib
import re
import sys

FOLDERS = ("core", "meshing", "solver", "apps", "python")


def blank(text: str) -> str:
    """Comments, strings and char literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()):  # a digit separator: 1'000
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


HEAD = re.compile(r"([~\w:<>]+(?:\s*<[^;{}()]*>)?)\s*\(", re.S)


def functions(path: pathlib.Path):
    text = blank(path.read_text(errors="replace"))
    line_of = [0] * (len(text) + 1)
    ln = 1
    for k, ch in enumerate(text):
        line_of[k] = ln
        if ch == "\n":
            ln += 1
    depth_stack = []  # kinds of open braces: 'scope' (namespace/class/struct/extern) or 'body'
    i, n = 0, len(text)
    stmt_start = 0
    while i < n:
        ch = text[i]
        if ch == "{":
            head = text[stmt_start:i]
            inside_body = "body" in depth_stack
            kind = "other"
            if not inside_body:
                h = head.strip()
                if re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", h) or h.startswith("extern"):
                    kind = "scope"
                elif ")" in h and not re.search(r"=\s*$", h):
                    kind = "body"
                    name_m = HEAD.search(h)
                    name = name_m.group(1) if name_m else h[:40]
                    start_line = line_of[stmt_start + (len(head) - len(head.lstrip()))]
                    depth_stack.append(kind)
                    j = i + 1
                    depth = 1
                    while j < n and depth:
                        if text[j] == "{":
                            depth += 1
                        elif text[j] == "}":
                            depth -= 1
                        j += 1
                    yield name.strip(), start_line, line_of[j - 1] - start_line + 1
                    depth_stack.pop()
                    i = j
                    stmt_start = i
                    continue
            depth_stack.append(kind)
            stmt_start = i + 1
        elif ch == "}":
            if depth_stack:
                depth_stack.pop()
            stmt_start = i + 1
        elif ch == ";":
            stmt_start = i + 1
        elif ch == "#" and (i == 0 or text[i - 1] == "\n"):
            j = text.find("\n", i)
            while j > 0 and text[j - 1] == "\\":
                j = text.find("\n", j + 1)
            i = n if j < 0 else j
            stmt_start = i
            continue
        i += 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root", nargs="?", default=str(pathlib.Path(__file__).resolve().parent.parent))
    ap.add_argument("--top", type=int, default=20)
    ap.add_argument("--max", type=int)
    ap.add_argument("--except", dest="excepted", nargs="*", default=["PYBIND11_MODULE", "Cli::Cli"])
    a = ap.parse_args()
    root = pathlib.Path(a.root)
    rows = []
    for folder in FOLDERS:
        for p in sorted((root / folder).rglob("*")):
            if p.suffix in (".cpp", ".hpp", ".h") and p.is_file():
                for name, line, length in functions(p):
                    rows.append((length, f"{p.relative_to(root).as_posix()}:{line}", name))
    rows.sort(key=lambda r: (-r[0], r[1]))
    over80 = sum(1 for r in rows if r[0] > 80)
    for r in rows[: a.top]:
        print(f"{r[0]:5d}  {r[1]}  {r[2]}")
    print(f"function-lengths: {len(rows)} functions, {over80} over 80 lines, the longest {rows[0][0] if rows else 0}")
    if a.max is not None:
        bad = [r for r in rows if r[0] > a.max and not any(e in r[2] for e in a.excepted)]
        for r in bad:
            print(f"{r[1]}: {r[2]} is {r[0]} lines, more than {a.max}")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
