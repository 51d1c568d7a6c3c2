#!/usr/bin/env python3
"""OUT/index.html and the pictures, opened as a person would: headless Chromium renders each page to a
PNG, which must not be blank, show the pictures' colours, and the browser must log no error; the page
must be self-contained (no network address, every link a file of the folder) and the pictures must
say what an independent computation says (the tets a section cuts, from mesh.vtu with numpy).

usage: page_test.py SBRM CHROMIUM WORKDIR MODE [MODEL]
  MODE: build | mesh | run | compare | batch | selfcheck
"""
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np

SBRM, CHROMIUM, WORK, MODE = sys.argv[1], sys.argv[2], Path(sys.argv[3]), sys.argv[4]
MODEL = Path(sys.argv[5]).resolve() if len(sys.argv) > 5 else None
SOURCE = Path(__file__).resolve().parents[2]
TAB10 = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def sbrm(*args, expect=0):
    p = subprocess.run([SBRM, *map(str, args)], capture_output=True, text=True)
    if p.returncode != expect:
        fail(f"sbrm {' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


# --- PNG decoding (pure Python: zlib and the five PNG filters), RGB(A) 8-bit only ------------------
def read_png(path):
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big")
            depth, ctype = body[8], body[9]
            if depth != 8 or ctype not in (2, 6):
                fail(f"{path}: PNG colour type {ctype} depth {depth} not handled")
            ch = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), dtype=np.int32)
    prev = np.zeros(w * ch, dtype=np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:  # sub, average, paeth: sequential along the row
            cur = np.zeros_like(line)
            for x in range(w * ch):
                a = cur[x - ch] if x >= ch else 0
                b = prev[x]
                c = prev[x - ch] if x >= ch else 0
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + pred) & 255
        out[y] = cur
        prev = cur
    return out.reshape(h, w, ch)[:, :, :3]


def load_png(path):
    try:  # PIL (python3-pil, with matplotlib) is much faster where it is installed
        from PIL import Image
        return np.asarray(Image.open(path).convert("RGB")).astype(np.int32)
    except ImportError:
        return read_png(path)


# --- the browser ----------------------------------------------------------------------------------
def chromium(*args, timeout=120):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
           "--enable-logging=stderr", "--v=0", f"--user-data-dir={WORK / 'chromium-profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def console_errors(stderr):
    """The page's console errors and failed loads as Chromium logs them (--enable-logging=stderr)."""
    bad = []
    for line in stderr.splitlines():
        if "CONSOLE" in line and (":ERROR:" in line or "Uncaught" in line or "error" in line.lower()):
            bad.append(line)
        elif "net::ERR_" in line or "Failed to load resource" in line or "Not allowed to load" in line:
            bad.append(line)
    return bad


def render(page, png, height=4200):
    if png.exists():
        png.unlink()
    p = chromium(f"--screenshot={png}", f"--window-size=1280,{height}", "--hide-scrollbars", page.resolve().as_uri())
    if p.returncode != 0 or not png.exists():
        fail(f"chromium could not render {page}: exit {p.returncode}\n{p.stderr[-3000:]}")
    errors = console_errors(p.stderr)
    if errors:
        fail(f"the browser logged errors for {page}:\n" + "\n".join(errors))
    dom = chromium("--dump-dom", page.resolve().as_uri())
    errors = console_errors(dom.stderr)
    if dom.returncode != 0 or errors:
        fail(f"--dump-dom {page}: exit {dom.returncode}; errors:\n" + "\n".join(errors))
    return load_png(png), dom.stdout


def colour_pixels(img, hexcol, tol=12):
    rgb = np.array([int(hexcol[i:i + 2], 16) for i in (1, 3, 5)])
    return int(np.count_nonzero(np.all(np.abs(img - rgb) <= tol, axis=2)))


def check_not_blank(img, name, min_colours=12):
    nonwhite = np.count_nonzero(np.any(img < 245, axis=2)) / (img.shape[0] * img.shape[1])
    colours = len(np.unique((img // 16).reshape(-1, 3), axis=0))
    print(f"  {name}: {img.shape[1]}x{img.shape[0]} px, {100 * nonwhite:.1f}% not white, {colours} colour bins")
    if nonwhite < 0.02:
        fail(f"{name}: the rendered page is blank ({100 * nonwhite:.2f}% of the pixels not white)")
    if colours < min_colours:
        fail(f"{name}: only {colours} colours: the pictures did not render")


# --- the page's HTML ------------------------------------------------------------------------------
class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs, self.svgs, self.scripts, self.text = [], 0, 0, []

    def handle_starttag(self, tag, attrs):
        if tag == "svg":
            self.svgs += 1
        if tag == "script":
            self.scripts += 1
        for k, v in attrs:
            if k in ("href", "src") and v is not None:
                self.refs.append(v)

    def handle_data(self, data):
        self.text.append(data)


def check_page(folder, n_svg, expect_text=()):
    page = folder / "index.html"
    if not page.exists():
        fail(f"{page} is missing")
    text = page.read_text()
    parser = Links()
    parser.feed(text)
    if parser.scripts:
        fail(f"{page}: has a script")
    if parser.svgs != n_svg:
        fail(f"{page}: {parser.svgs} inline pictures, expected {n_svg}")
    for ref in parser.refs:
        if re.match(r"^[a-z]+:", ref) or ref.startswith("//"):
            fail(f"{page}: a link leaves the folder: {ref}")
        if not (folder / ref).exists():
            fail(f"{page}: links to {ref}, which is not there")
    # No network address anywhere except the SVG namespace name (an identifier, never fetched).
    for url in re.findall(r"https?://[^\s\"'<>]+", text):
        if url != "http://www.w3.org/2000/svg":
            fail(f"{page}: refers to {url}")
    body = " ".join(parser.text)
    for t in expect_text:
        if t not in body:
            fail(f"{page}: does not show '{t}'")
    return parser


def check_files_linked(folder, parser, report):
    linked = set(parser.refs)
    for f in report["files"]:
        if f != "index.html" and f not in linked:
            fail(f"{folder}/index.html does not link {f}")


# --- independent truth of the section: which tets the plane cuts, from mesh.vtu --------------------
def section_line(svg_text):
    m = re.search(r'data-section="([^"]+)"', svg_text)
    if not m:
        fail("section.svg does not say where the section is")
    return [float(v) for v in m.group(1).split()]


def tets_cut(vtu, x0, y0, x1, y1):
    """Tets the plane cuts, as bounds: those with nodes strictly on both sides (beyond eps) at least,
    those with nodes within eps of both sides at most (a section through a well runs along its nodes,
    whose side is a matter of rounding)."""
    import meshio
    mesh = meshio.read(vtu)
    tets = mesh.cells_dict["tetra"]
    p = mesh.points
    length = np.hypot(x1 - x0, y1 - y0)
    d = np.array([x1 - x0, y1 - y0]) / length
    across = (-(p[:, 0] - x0) * d[1] + (p[:, 1] - y0) * d[0])[tets]
    eps = 1e-9 * length
    strict = int(np.count_nonzero((across.max(axis=1) > eps) & (across.min(axis=1) < -eps)))
    loose = int(np.count_nonzero((across.max(axis=1) >= -eps) & (across.min(axis=1) <= eps)))
    # sbrm's rule, in the same floating-point operations: a node on the plane counts as on its
    # positive side, so a tet is cut when it has nodes on both sides.
    side = across >= 0
    cut = side.any(axis=1) & ~side.all(axis=1)
    # TetGen's aspect ratio, longest edge over smallest height (height = 3 V / face area).
    x = p[tets]
    e = [x[:, j] - x[:, i] for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))]
    longest = np.max([np.linalg.norm(v, axis=1) for v in e], axis=0)
    vol = np.abs(np.einsum("ij,ij->i", e[0], np.cross(e[1], e[2]))) / 6
    areas = [0.5 * np.linalg.norm(np.cross(x[:, b] - x[:, a], x[:, c] - x[:, a]), axis=1)
             for a, b, c in ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))]
    aspect = longest / (3 * vol / np.max(areas, axis=0))
    return strict, loose, int(np.count_nonzero(cut)), int(np.count_nonzero(cut & (aspect > 6)))


def check_section(folder, vtu_name="mesh.vtu", svg_name="section.svg"):
    svg = (folder / svg_name).read_text()
    x0, y0, x1, y1 = section_line(svg)
    m = re.search(r"vertical section, (\d+) tets cut, (\d+) above aspect ratio 6", svg)
    if not m:
        fail(f"{svg_name} does not give its counts")
    n_cut, n_bad = int(m.group(1)), int(m.group(2))
    strict, loose, same_rule, bad = tets_cut(folder / vtu_name, x0, y0, x1, y1)
    print(f"  {svg_name}: {n_cut} tets cut (numpy from {vtu_name}: {same_rule} by sbrm's rule, {strict} to {loose}"
          f" whatever the rounding), {n_bad} above aspect 6 (numpy: {bad})")
    if n_bad != bad:
        fail(f"{svg_name}: {n_bad} cut tets marked above aspect ratio 6, numpy finds {bad}")
    if not strict <= n_cut <= loose or n_cut != same_rule or n_cut == 0:
        fail(f"{svg_name}: {n_cut} tets cut, but the plane cuts {strict} to {loose} tets of {vtu_name}")
    if svg.count("<path") < 2:
        fail(f"{svg_name}: no cut polygons drawn")
    return x0, y0, x1, y1


def run_mesh_like(command, model, extra_svgs, simulate=False):
    out = WORK / "out"
    sbrm(command, model, "-o", out)
    report = json.loads((out / "report.json").read_text())
    # surfaces; section; with a simulation its saturation and production pictures
    n_svg = 1 + (0 if command == "build" else 1 + (2 if simulate else 0)) + extra_svgs
    expect = [report["model"]["name"]]
    if command != "build":
        expect += [r["name"] for r in report["mesh"]["regions"]] + [str(report["mesh"]["tets"])]
    parser = check_page(out, n_svg, expect)
    check_files_linked(out, parser, report)
    for f in (["surfaces.svg"] + ([] if command == "build" else ["section.svg"]) +
              (["saturation.svg", "production.svg", "production.csv"] if simulate else [])):
        if f not in report["files"] or not (out / f).exists():
            fail(f"{f} is not written or not listed in report.json files")
    if command != "build":
        check_section(out)
    if simulate:
        sat = (out / "saturation.svg").read_text()
        t = report["simulation"]["time_s"]
        if f"t = {t:g} s" not in sat:
            fail(f"saturation.svg is not at the last report time {t:g} s")
    img, dom = render(out / "index.html", WORK / f"{command}.png")
    if dom.count("<svg") != n_svg:
        fail(f"the browser's DOM has {dom.count('<svg')} svg elements, expected {n_svg}")
    check_not_blank(img, f"{command} page")
    # The surfaces picture's colours (one per surface: s1, s3 opaque) and, meshed, the first two
    # regions' (flat in the section) are on screen.
    seen = {c: colour_pixels(img, c) for c in ([TAB10[0], TAB10[2]] if command == "build" else TAB10[:2])}
    print(f"  palette pixels: {seen}")
    if min(seen.values()) < 200:
        fail(f"the pictures' colours are not on the rendered page: {seen}")
    return out, report


def main():
    if WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True)
    if MODE == "selfcheck":
        # The error capture itself: a page that logs an error and loads a missing picture must be caught.
        bad = WORK / "bad.html"
        bad.write_text("<!DOCTYPE html><html><body><p>x</p><img src=\"missing.png\">"
                       "<script>console.error('deliberate error')</script></body></html>")
        p = chromium(f"--screenshot={WORK / 'bad.png'}", "--window-size=400,300", bad.as_uri())
        errors = console_errors(p.stderr)
        if not errors:
            fail("a page with console.error and a missing image logged no error: the capture does not work\n"
                 + p.stderr[-2000:])
        print(f"  caught {len(errors)} errors of a bad page, e.g. {errors[0][:160]}")
        blank = WORK / "blank.html"
        blank.write_text("<!DOCTYPE html><html><body></body></html>")
        p = chromium(f"--screenshot={WORK / 'blank.png'}", "--window-size=400,300", blank.as_uri())
        img = load_png(WORK / "blank.png")
        if np.count_nonzero(np.any(img < 245, axis=2)) != 0:
            fail("a blank page rendered with non-white pixels")
        print("  a blank page renders blank")
    elif MODE == "build":
        run_mesh_like("build", MODEL, 0)
    elif MODE == "mesh":
        run_mesh_like("mesh", MODEL, 1)  # + quality.svg
    elif MODE == "run":
        # The model with a short waterflood (layered_box has wells but no simulation block).
        text = MODEL.read_text()
        if "simulation:" not in text:
            text += "\nsimulation: {end_time: 3.0e6, pressure: fixed, outputs: 2}\n"
        model = WORK / "model.yaml"
        model.write_text(text)
        out, report = run_mesh_like("run", model, 1, simulate=True)
        if "water_injected_m3" not in report["simulation"]:
            fail("no production figures in report.json")
        page = (out / "index.html").read_text()
        for key in ("water_injected_m3", "water_produced_m3", "mass_balance_rel"):
            if key not in page:
                fail(f"the page has no {key}")
        # The section option: a plane of constant x goes where it is told; a malformed one is an
        # input error (exit 1) that names the option.
        other = WORK / "out_x"
        sbrm("mesh", model, "-o", other, "--section", "x=50")
        x0, y0, x1, y1 = check_section(other)
        if (x0, x1) != (50, 50) or (y0, y1) != tuple(report_box(other)["y"]):
            fail(f"--section x=50 gave the line ({x0}, {y0}) to ({x1}, {y1})")
        p = sbrm("mesh", model, "-o", WORK / "out_bad", "--section", "1,2,3", expect=1)
        if "--section" not in p.stderr:
            fail(f"a malformed --section is not named: {p.stderr}")
    elif MODE == "compare":
        out = WORK / "out"
        sbrm("compare", MODEL, "-o", out)
        c = json.loads((out / "compare.json").read_text())
        parser = check_page(out, 4, [str(c["tetgen"]["mesh"]["tets"]), str(c["cgal"]["mesh"]["tets"])])
        for k, vtu in (("tetgen", "tetgen.vtu"), ("tetgen_improved", "tetgen_improved.vtu"), ("cgal", "cgal.vtu")):
            check_section(out, vtu, f"section_{k}.svg")
            if f"section_{k}.svg" not in parser.refs:
                fail(f"the compare page does not link section_{k}.svg")
        img, dom = render(out / "index.html", WORK / "compare.png")
        check_not_blank(img, "compare page")
    elif MODE == "batch":
        manifest = WORK / "manifest.yaml"
        manifest.write_text(f"""name: page_test
stages: [check, mesh]
models:
  - model: {SOURCE / 'data/examples/layered_box.yaml'}
    name: good
  - model: {SOURCE / 'data/broken/unknown_key.yaml'}
sweep:
  model: {SOURCE / 'data/examples/layered_box.yaml'}
  name: box
  perturb:
    - curves: [h_s, h_n]
      components: [z]
  amplitudes: [0, 40]
  variants: 2
""")
        out = WORK / "out"
        sbrm("batch", manifest, "-o", out, "-j", "2")
        s = json.loads((out / "summary.json").read_text())
        parser = check_page(out, 0, ["Status counts", "Failures per amplitude", "good", "invalid_model"])
        pages = [r for r in parser.refs if r.endswith("index.html")]
        ok_runs = {r["run_id"] for r in s["table"] if r["status"] == "ok"}
        print(f"  {len(pages)} run pages linked, {len(ok_runs)} ok runs; counts {s['counts']}")
        if len({p.split('/')[1] for p in pages if '/mesh' in p}) < len(ok_runs) or not ok_runs:
            fail("the batch page does not link the page of every meshed run")
        for r in s["table"]:
            if r["run_id"] not in text_of(parser):
                fail(f"run {r['run_id']} has no row")
        img, dom = render(out / "index.html", WORK / "batch.png", height=1400)
        check_not_blank(img, "batch page", min_colours=3)
        # A run's own page renders too.
        img, dom = render(out / pages[0], WORK / "batch_run.png")
        check_not_blank(img, "a run's page")
    else:
        fail(f"unknown mode {MODE}")
    print("ok")


def report_box(folder):
    model = json.loads((folder / "report.json").read_text())["model"]["file"]
    import yaml
    return yaml.safe_load(open(model))["box"]


def text_of(parser):
    return " ".join(parser.refs) + " " + " ".join(parser.text)


if __name__ == "__main__":
    main()
