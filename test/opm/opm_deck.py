#!/usr/bin/python3
"""Eclipse decks for OPM Flow from a model's numbers, running `flow`, and reading its results; plus
the sbrm side of the comparisons (the model YAML of a box, running `sbrm simulate`, reading
production.csv, report.json and the solution snapshots). Used by the scripts beside this file
(five_spot.py, buckley_leverett_rate.py, gravity_column.py); written for OPM Flow 2022.10 (Debian 12:
libopm-simulators-bin, python3-opm-common).

Conventions. sbrm: SI metres, z up (elevation), time in seconds, bar, mD, cP. The deck: METRIC
(m, bar, mD, cP, sm3/day, days), depth positive down: depth = DEPTH_OF_TOP + (z_top - z), so the top
of the box (z = z_top) lies at depth DEPTH_OF_TOP. Cells are numbered i fastest, then j, then k, and
k = 1 is the top layer.

Fluids: sbrm is incompressible; the deck is nearly so (water, oil and rock compressibility
COMPRESSIBILITY per bar, B = 1 at the initial pressure, constant viscosities). Relative permeability
and capillary pressure are sbrm's Brooks-Corey curves, tabulated in SWOF (linear interpolation
between SWOF_ROWS rows, so at most ~1e-4 off the analytic curves; no residual oil).
"""
import dataclasses
import os
import shutil
import subprocess
import sys
import time
from typing import List, Optional, Sequence

import numpy as np

FLOW_PACKAGE = "libopm-simulators-bin"
READER_PACKAGE = "python3-opm-common"
DEPTH_OF_TOP = 1000.0       # m: depth of the box top in the decks (any value: incompressible fluids)
COMPRESSIBILITY = 1.0e-6    # 1/bar, water, oil and rock: B changes by < 1e-4 over the runs' pressures
SWOF_ROWS = 401             # Brooks-Corey rows; krw = Se^4 interpolated at h = 1/400: error < 1e-5
SECONDS_PER_DAY = 86400.0
G = 9.80665                 # m/s^2, OPM's gravity


def fail(msg):
    """Exit with a failure naming the problem (ctest shows stderr)."""
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def find_flow():
    """The `flow` program, or a clear failure naming the package (it is required: scripts/install-deps.sh)."""
    flow = os.environ.get("SBRM_OPM_FLOW")  # ctest passes CMake's find_program result
    if flow and not os.access(flow, os.X_OK):
        flow = None
    elif not flow:
        flow = shutil.which("flow") or ("/usr/bin/flow" if os.access("/usr/bin/flow", os.X_OK) else None)
    if not flow:
        fail(f"OPM Flow (program `flow`) is not installed: apt-get install {FLOW_PACKAGE} {READER_PACKAGE} "
             "(scripts/install-deps.sh installs it)")
    try:
        import opm.io.ecl  # noqa: F401
    except ImportError as e:
        fail(f"cannot import opm.io.ecl ({e}): apt-get install {READER_PACKAGE}")
    return flow


# ---------------------------------------------------------------------------------------------------
# Brooks-Corey, the same formulas as sbrm (data/README.md, solver/fractional_flow)
def brooks_corey(sw, swi, lam):
    """krw, kro of sbrm: Se = (Sw - swi)/(1 - swi), krw = Se^((2+3l)/l), kro = (1-Se)^2 (1 - Se^((2+l)/l))."""
    se = np.clip((np.asarray(sw, float) - swi) / (1 - swi), 0.0, 1.0)
    krw = se ** ((2 + 3 * lam) / lam)
    kro = (1 - se) ** 2 * (1 - se ** ((2 + lam) / lam))
    return krw, kro


def capillary_pressure(sw, swi, lam, entry, pmax):
    """pc = entry * Se^(-1/lambda), capped at pmax (bar)."""
    se = np.clip((np.asarray(sw, float) - swi) / (1 - swi), 0.0, 1.0)
    with np.errstate(divide="ignore"):
        pc = entry * np.where(se > 0, se, 1e-300) ** (-1.0 / lam)
    return np.minimum(pc, pmax)


def fractional_flow(sw, swi, lam, mu_w, mu_o):
    krw, kro = brooks_corey(sw, swi, lam)
    return (krw / mu_w) / (krw / mu_w + kro / mu_o)


def welge(swi, lam, mu_w, mu_o, s0=None):
    """Welge's tangent from the initial saturation s0 (default swi): (front saturation S_f, f'(S_f) =
    (f(S_f) - f(s0)) / (S_f - s0), functions S(x/x_f-scale)). Computed here, not by sbrm."""
    s0 = swi if s0 is None else s0
    grid = np.linspace(s0 + 1e-9, 1.0, 400001)
    f = lambda s: fractional_flow(s, swi, lam, mu_w, mu_o)  # noqa: E731
    chord = (f(grid) - f(s0)) / (grid - s0)
    k = int(np.argmax(chord))
    return float(grid[k]), float(chord[k])


def welge_profile(x_over_vt, swi, lam, mu_w, mu_o, s0=None):
    """S_w at x / (u t / phi) (u: Darcy velocity of the injection): the rarefaction S(f'(S)) behind the
    front, s0 ahead."""
    s0 = swi if s0 is None else s0
    sf, dfs = welge(swi, lam, mu_w, mu_o, s0)
    sb = np.linspace(sf, 1.0, 200001)
    h = 1e-7
    f = lambda s: fractional_flow(s, swi, lam, mu_w, mu_o)  # noqa: E731
    df = (f(np.minimum(sb + h, 1)) - f(sb - h)) / (np.minimum(sb + h, 1) - (sb - h))
    x = np.asarray(x_over_vt, float)
    out = np.interp(x, df[::-1], sb[::-1])
    return np.where(x > dfs, s0, out)


# ---------------------------------------------------------------------------------------------------
@dataclasses.dataclass
class Well:
    """A vertical well in cell column (i, j) (1-based), perforated in layers k1..k2 (1 = top)."""
    name: str
    kind: str                      # injector | producer
    i: int
    j: int
    k1: int
    k2: int
    rate: Optional[float] = None   # sm3/day: injector water, producer liquid
    bhp: Optional[float] = None    # bar: the limit when rate is given (max injector, min producer), else the target
    radius: float = 0.1            # m (COMPDAT takes the diameter)
    skin: float = 0.0
    ref_depth: Optional[float] = None  # m, BHP reference depth; default: the top of the first perforated cell's centre


@dataclasses.dataclass
class Case:
    """A Cartesian box for OPM Flow. Arrays per cell in deck order (i fastest, k = 1 on top) or scalars."""
    name: str
    dx: Sequence[float]            # m, nx widths
    dy: Sequence[float]            # m, ny
    dz: Sequence[float]            # m, nz, top layer first
    porosity: object = 0.2
    kh: object = 100.0             # mD (PERMX = PERMY)
    kv: object = 100.0             # mD (PERMZ)
    swi: float = 0.2
    lam: float = 2.0
    mu_w: float = 1.0              # cP
    mu_o: float = 1.0
    rho_w: float = 1000.0          # kg/m3
    rho_o: float = 800.0
    gravity: bool = False
    capillary: Optional[tuple] = None  # (entry_pressure, max_pressure), bar
    p_init: float = 100.0          # bar, oil pressure at the top of the box
    sw_init: object = None         # per cell or scalar; default swi
    wells: List[Well] = dataclasses.field(default_factory=list)
    report_days: Sequence[float] = ()  # report times, days from the start (increasing)
    max_step_days: Optional[float] = None  # --solver-max-time-step-in-days (accuracy of the implicit steps)

    @property
    def dims(self):
        return len(self.dx), len(self.dy), len(self.dz)

    @property
    def ncells(self):
        nx, ny, nz = self.dims
        return nx * ny * nz

    def cell_field(self, v):
        a = np.asarray(v, float)
        return np.full(self.ncells, float(a)) if a.ndim == 0 else a.reshape(self.ncells)

    def centres(self):
        """Cell centres (x, y, z) in sbrm's frame (z up, the box's corner at the origin, its top at z = sum dz)."""
        xe = np.concatenate([[0], np.cumsum(self.dx)])
        ye = np.concatenate([[0], np.cumsum(self.dy)])
        ze = np.concatenate([[0], np.cumsum(self.dz)])
        H = ze[-1]
        xc, yc = 0.5 * (xe[1:] + xe[:-1]), 0.5 * (ye[1:] + ye[:-1])
        zc = H - 0.5 * (ze[1:] + ze[:-1])  # layer k from the top
        Z, Y, X = np.meshgrid(zc, yc, xc, indexing="ij")
        return X.ravel(), Y.ravel(), Z.ravel()

    def depths(self):
        ze = np.concatenate([[0], np.cumsum(self.dz)])
        dc = DEPTH_OF_TOP + 0.5 * (ze[1:] + ze[:-1])
        nx, ny, nz = self.dims
        return np.repeat(dc, nx * ny)


def _array(name, values, per_line=8):
    """An Eclipse array keyword, runs of equal values written as N*v."""
    vals = list(np.asarray(values, float).ravel())
    items, k = [], 0
    while k < len(vals):
        m = k
        while m + 1 < len(vals) and vals[m + 1] == vals[k]:
            m += 1
        n = m - k + 1
        items.append(f"{n}*{vals[k]:.10g}" if n > 1 else f"{vals[k]:.10g}")
        k = m + 1
    lines = [" ".join(items[a:a + per_line]) for a in range(0, len(items), per_line)]
    return f"{name}\n" + "\n".join("  " + ln for ln in lines) + " /\n"


def initial_pressure(case, sw):
    """Oil pressure per cell: hydrostatic from p_init at the top with each cell's mean fluid density
    (saturation-weighted) when gravity is on, else uniform. Not an equilibrium where water lies over oil."""
    p = np.full(case.ncells, case.p_init)
    if not case.gravity:
        return p
    nx, ny, nz = case.dims
    rho = (sw * case.rho_w + (1 - sw) * case.rho_o).reshape(nz, ny * nx)
    dz = np.asarray(case.dz, float)
    pk = np.zeros((nz, ny * nx))
    acc = np.full(ny * nx, case.p_init)
    for k in range(nz):
        acc = acc + rho[k] * G * 0.5 * dz[k] * 1e-5   # top half of the cell
        pk[k] = acc
        acc = acc + rho[k] * G * 0.5 * dz[k] * 1e-5   # bottom half
    return pk.ravel()


def swof_table(case):
    sw = case.swi + (1 - case.swi) * np.linspace(0, 1, SWOF_ROWS)
    if case.capillary:
        # nodes at the cap's saturation too, so the capped plateau ends where sbrm's does
        entry, pmax = case.capillary
        se_cap = (entry / pmax) ** case.lam
        sw = np.unique(np.concatenate([sw, [case.swi + (1 - case.swi) * se_cap]]))
    krw, kro = brooks_corey(sw, case.swi, case.lam)
    krw[0], kro[-1] = 0.0, 0.0
    pc = capillary_pressure(sw, case.swi, case.lam, *case.capillary) if case.capillary else np.zeros_like(sw)
    pc[-1] = case.capillary[0] if case.capillary else 0.0  # Se = 1: the entry pressure
    return sw, krw, kro, pc


def write_deck(case, path):
    """Writes CASE.DATA; returns its text."""
    nx, ny, nz = case.dims
    sw0 = case.cell_field(case.swi if case.sw_init is None else case.sw_init)
    p0 = initial_pressure(case, sw0)
    sw, krw, kro, pc = swof_table(case)
    c = COMPRESSIBILITY
    pref = case.p_init
    out = []
    w = out.append
    w(f"-- {case.name}: generated by test/opm/opm_deck.py from the sbrm model's numbers. Do not edit:\n"
      "-- the test scripts regenerate their decks at run time.\n")
    w("RUNSPEC\n")
    w(f"TITLE\n  {case.name}\n\n")
    w(f"DIMENS\n  {nx} {ny} {nz} /\n\n")
    w("OIL\nWATER\n\nMETRIC\n\n")
    if not case.gravity:
        w("-- flow 2022.10 ignores NOGRAV: test/opm/opm_deck.py runs it with --enable-gravity=false\nNOGRAV\n\n")
    w(f"TABDIMS\n  1 1 {len(sw) + 2} 20 /\n\n")
    w(f"WELLDIMS\n  {max(len(case.wells), 1)} {max(nz, 1)} 1 {max(len(case.wells), 1)} /\n\n")
    w("START\n  1 'JAN' 2000 /\n\n")
    w("UNIFOUT\n\n")
    w("GRID\n")
    w("INIT\n\n")
    w(_array("DX", np.tile(np.asarray(case.dx, float), ny * nz)))
    w(_array("DY", np.tile(np.repeat(np.asarray(case.dy, float), nx), nz)))
    w(_array("DZ", np.repeat(np.asarray(case.dz, float), nx * ny)))
    w(_array("TOPS", np.full(nx * ny, DEPTH_OF_TOP)))
    w(_array("PORO", case.cell_field(case.porosity)))
    w(_array("PERMX", case.cell_field(case.kh)))
    w(_array("PERMY", case.cell_field(case.kh)))
    w(_array("PERMZ", case.cell_field(case.kv)))
    w("\nPROPS\n")
    w(f"-- Brooks-Corey, swi = {case.swi}, lambda = {case.lam}"
      + (f", pc = {case.capillary[0]} Se^(-1/lambda) bar capped at {case.capillary[1]}" if case.capillary else ", no capillary pressure")
      + "\nSWOF\n")
    for row in zip(sw, krw, kro, pc):
        w("  %.10f %.10e %.10e %.10e\n" % row)
    w("/\n\n")
    w(f"PVTW\n  {pref:.6g} 1.0 {c:.3e} {case.mu_w:.6g} 0.0 /\n\n")
    ps = np.array([1.0, 50.0, 100.0, 200.0, 300.0, 400.0, 600.0, 1000.0])
    ps = np.unique(np.concatenate([ps, [pref]]))
    w("PVDO\n")
    for p in ps:
        w(f"  {p:.6g} {np.exp(-c * (p - pref)):.10f} {case.mu_o:.6g}\n")
    w("/\n\n")
    w(f"DENSITY\n  {case.rho_o:.6g} {case.rho_w:.6g} 1.0 /\n\n")
    w(f"ROCK\n  {pref:.6g} {c:.3e} /\n\n")
    w("SOLUTION\n")
    w(_array("PRESSURE", p0))
    w(_array("SWAT", sw0))
    w("\nSUMMARY\n")
    for kw in ("FOPR", "FWPR", "FWIR", "FOPT", "FWPT", "FWIT", "FWCT", "FPR", "FOIP", "FWIP"):
        w(kw + "\n")
    if case.wells:
        for kw in ("WBHP", "WWCT", "WOPR", "WWPR", "WWIR", "WLPR", "WOPT", "WWPT", "WWIT"):
            w(f"{kw}\n /\n")
    w("\nSCHEDULE\n")
    w("RPTRST\n  'BASIC=2' /\n\n")
    if case.wells:
        w("WELSPECS\n")
        depths = case.depths()
        for wl in case.wells:
            ref = wl.ref_depth
            if ref is None:
                ref = depths[(wl.k1 - 1) * nx * ny + (wl.j - 1) * nx + (wl.i - 1)]
            phase = "WATER" if wl.kind == "injector" else "OIL"
            w(f"  '{wl.name}' 'G1' {wl.i} {wl.j} {ref:.6g} '{phase}' /\n")
        w("/\n\nCOMPDAT\n")
        for wl in case.wells:
            # item 8 (connection factor) defaulted: OPM computes Peaceman's from the cell, the
            # diameter (item 9) and the skin (item 11); direction Z.
            w(f"  '{wl.name}' {wl.i} {wl.j} {wl.k1} {wl.k2} 'OPEN' 1* 1* {2 * wl.radius:.6g} 1* {wl.skin:.6g} 1* 'Z' /\n")
        w("/\n\n")
        inj = [x for x in case.wells if x.kind == "injector"]
        prod = [x for x in case.wells if x.kind == "producer"]
        if inj:
            w("WCONINJE\n")
            for wl in inj:
                if wl.rate is not None:
                    bhp = wl.bhp if wl.bhp is not None else 10000.0
                    w(f"  '{wl.name}' 'WATER' 'OPEN' 'RATE' {wl.rate:.10g} 1* {bhp:.10g} /\n")
                else:
                    w(f"  '{wl.name}' 'WATER' 'OPEN' 'BHP' 1.0e8 1* {wl.bhp:.10g} /\n")
            w("/\n\n")
        if prod:
            w("WCONPROD\n")
            for wl in prod:
                if wl.rate is not None:
                    bhp = wl.bhp if wl.bhp is not None else 1.01325
                    w(f"  '{wl.name}' 'OPEN' 'LRAT' 1* 1* 1* {wl.rate:.10g} 1* {bhp:.10g} /\n")
                else:
                    w(f"  '{wl.name}' 'OPEN' 'BHP' 1* 1* 1* 1* 1* {wl.bhp:.10g} /\n")
            w("/\n\n")
    steps = np.diff(np.concatenate([[0.0], np.asarray(case.report_days, float)]))
    if len(steps) == 0 or np.any(steps <= 0):
        raise ValueError("report_days must be positive and increasing")
    w("TSTEP\n")
    for a in range(0, len(steps), 6):
        w("  " + " ".join(f"{s:.10g}" for s in steps[a:a + 6]) + "\n")
    w("/\n\nEND\n")
    text = "".join(out)
    with open(path, "w") as fh:
        fh.write(text)
    return text


@dataclasses.dataclass
class Result:
    """OPM's results at the report times (index 0: the initial state for the restart arrays)."""
    case: Case
    deck_text: str
    command: List[str]
    wall_s: float
    summary: dict        # key -> values at the report steps (first: the first report, not t = 0)
    time_days: np.ndarray
    swat: np.ndarray     # (reports + 1, cells): SWAT at t = 0 and at each report
    swat_days: np.ndarray
    base: str            # the output files' path without extension (BASE.SMSPEC, BASE.UNRST, BASE.PRT)
    time_steps: int      # flow's time steps (summary entries)

    def s(self, key):
        return self.summary[key]


def run_and_print(case, workdir, write_deck=None):
    """run(), the deck copied to WRITE_DECK when given, and the command and wall time printed."""
    r = run(case, workdir)
    if write_deck:
        open(write_deck, "w").write(r.deck_text)
    print(f"OPM Flow: {' '.join(r.command)}")
    print(f"OPM Flow wall time: {r.wall_s:.1f} s ({case.ncells} cells, {len(case.report_days)} reports, "
          f"{r.time_steps} time steps)")
    return r


def run(case, workdir, timeout=600):
    """Writes the deck into WORKDIR, runs flow there, reads the summary and the restart. Fails clearly."""
    flow = find_flow()
    from opm.io.ecl import ERst, ESmry
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    deck = os.path.join(workdir, case.name.upper() + ".DATA")
    text = write_deck(case, deck)
    outdir = os.path.join(workdir, "out")
    cmd = ["nice", flow, f"--output-dir={outdir}", "--threads-per-process=1", "--enable-terminal-output=false",
           "--enable-async-ecl-output=false"]
    if not case.gravity:
        # flow 2022.10 reads NOGRAV but ignores it (a closed column still segregates); its hidden
        # parameter (--help-all) turns gravity off
        cmd.append("--enable-gravity=false")
    if case.max_step_days:
        cmd.append(f"--solver-max-time-step-in-days={case.max_step_days:g}")
    cmd.append(deck)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.monotonic()
    try:
        r = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        fail(f"flow did not finish in {timeout} s: {' '.join(cmd)}")
    wall = time.monotonic() - t0
    with open(os.path.join(workdir, "flow.log"), "w") as fh:
        fh.write(r.stdout + "\n" + r.stderr)
    base = os.path.join(outdir, case.name.upper())
    if r.returncode != 0 or not os.path.exists(base + ".SMSPEC"):
        prt = base + ".PRT"
        tail = open(prt).read()[-3000:] if os.path.exists(prt) else ""
        fail(f"flow failed (exit {r.returncode}) on {deck}: {' '.join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}\n{tail}")
    smry = ESmry(base + ".SMSPEC")
    summary = {k: np.array(smry[k, True], float) for k in smry.keys()}
    rst = ERst(base + ".UNRST")
    steps = list(rst.report_steps)
    # flow 2022.10 writes the restart at report steps 1..N (not 0): the initial state is the deck's
    if steps != list(range(1, len(summary["TIME"]) + 1)):
        fail(f"restart steps {steps[:3]}...{steps[-3:]} for {len(summary['TIME'])} report times in {base}.UNRST")
    if not np.allclose(summary["TIME"], case.report_days, rtol=1e-6, atol=1e-6):
        fail(f"{base}: report times {summary['TIME'][:3]}... are not the deck's {list(case.report_days[:3])}...")
    sw0 = case.cell_field(case.swi if case.sw_init is None else case.sw_init)
    swat = np.array([sw0] + [np.array(rst["SWAT", s], float) for s in steps])
    days = np.concatenate([[0.0], summary["TIME"]])
    steps_taken = len(smry["TIME"])
    return Result(case, text, cmd, wall, summary, summary["TIME"], swat, days, base, steps_taken)


# ---------------------------------------------------------------------------------------------------
# The sbrm side
def box_model_yaml(name, box, target_edge_length, regions, wells, simulation, horizons=(), description="",
                   mesh_extra=None):
    """An sbrm model (data/README.md) of an axis-aligned box: planar bottom, top and horizontal
    horizons at the given elevations (degree-1 curves), regions by seeds, wells with vertical or
    polyline trajectories. Returns a dict ready for yaml.safe_dump."""
    (x0, x1), (y0, y1), (z0, z1) = box["x"], box["y"], box["z"]
    curves, patches = [], []

    def plane(pname, role, z):
        c = [f"{pname}_s", f"{pname}_n", f"{pname}_w", f"{pname}_e"]
        curves.extend([
            {"name": c[0], "degree": 1, "control_points": [[x0, y0, z], [x1, y0, z]]},
            {"name": c[1], "degree": 1, "control_points": [[x0, y1, z], [x1, y1, z]]},
            {"name": c[2], "degree": 1, "control_points": [[x0, y0, z], [x0, y1, z]]},
            {"name": c[3], "degree": 1, "control_points": [[x1, y0, z], [x1, y1, z]]},
        ])
        patches.append({"name": pname, "role": role, "curves": c})

    plane("bottom", "bottom", z0)
    for hname, hz in horizons:
        plane(hname, "horizon", hz)
    plane("top", "top", z1)
    mesh = {"target_edge_length": target_edge_length}
    if mesh_extra:
        mesh.update(mesh_extra)
    m = {"name": name}
    if description:
        m["description"] = description
    m.update({"box": {"x": [x0, x1], "y": [y0, y1], "z": [z0, z1]}, "mesh": mesh, "curves": curves,
              "patches": patches, "regions": regions})
    if wells:
        m["wells"] = wells
    m["simulation"] = simulation
    return m


NEW_KEYS = {
    "regions": ["initial_sw"],
    "wells": ["model", "rate", "rate_basis", "radius", "skin"],
    "simulation": ["gravity", "density_water", "density_oil", "capillary"],
}


def without_new_keys(model):
    """A copy without the keys of issue #15 (for `sbrm check` of the geometry by a binary without them)."""
    import copy
    m = copy.deepcopy(model)
    for r in m.get("regions", []):
        for k in NEW_KEYS["regions"]:
            r.pop(k, None)
    for wl in m.get("wells", []):
        for k in NEW_KEYS["wells"]:
            wl.pop(k, None)
        wl.setdefault("pressure", 100.0)
    for k in NEW_KEYS["simulation"]:
        m["simulation"].pop(k, None)
    return m


def write_yaml(model, path, header=""):
    """The model as YAML: maps in block style, lists of numbers (points, lists of points) and small
    maps of scalars in flow style, as data/*.yaml are written."""
    import yaml

    class Dumper(yaml.SafeDumper):
        pass

    def scalar(v):
        return isinstance(v, (int, float, str, bool)) or v is None

    def rep_list(d, v):
        flow = all(scalar(x) or (isinstance(x, list) and all(scalar(y) for y in x)) for x in v)
        return d.represent_sequence("tag:yaml.org,2002:seq", v, flow_style=flow)

    def rep_dict(d, v):
        flow = len(v) <= 8 and all(scalar(x) or (isinstance(x, list) and all(scalar(y) for y in x)) for x in v.values())
        return d.represent_mapping("tag:yaml.org,2002:map", v.items(), flow_style=flow)

    Dumper.add_representer(list, rep_list)
    Dumper.add_representer(dict, rep_dict)
    with open(path, "w") as fh:
        if header:
            fh.write("".join(f"# {ln}\n" if ln else "#\n" for ln in header.splitlines()))
        yaml.dump(model, fh, Dumper=Dumper, sort_keys=False, width=120)


def run_sbrm(sbrm, model_path, out, timeout=3000):
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.monotonic()
    r = subprocess.run(["nice", sbrm, "simulate", model_path, "-o", out, "--quiet"], capture_output=True,
                       text=True, timeout=timeout, env=dict(os.environ, OMP_NUM_THREADS="1"))
    wall = time.monotonic() - t0
    if r.returncode != 0:
        fail(f"sbrm simulate {model_path} failed (exit {r.returncode}):\n{r.stdout[-2000:]}\n{r.stderr[-4000:]}")
    return wall


def read_report(out):
    import json
    with open(os.path.join(out, "report.json")) as fh:
        return json.load(fh)


def read_production(out):
    """OUT/production.csv -> {well: {column: np.array}} (numbers as floats; well, kind, control as text)."""
    import csv
    path = os.path.join(out, "production.csv")
    if not os.path.exists(path):
        fail(f"{path} is missing (sbrm simulate writes it when the model has wells)")
    rows = list(csv.DictReader(open(path)))
    need = ["time_s", "time_days", "well", "kind", "control", "bhp_bar", "water_rate_sm3_per_day",
            "oil_rate_sm3_per_day", "water_injection_rate_sm3_per_day", "water_cut", "cum_water_sm3",
            "cum_oil_sm3", "cum_water_injected_sm3"]
    if not rows or any(k not in rows[0] for k in need):
        fail(f"{path}: expected the columns {need}, got {list(rows[0]) if rows else 'no rows'}")
    wells = {}
    for r in rows:
        d = wells.setdefault(r["well"], {k: [] for k in need if k != "well"})
        for k in d:
            v = r[k]
            d[k].append(v if k in ("kind", "control") else (float(v) if v not in ("", "nan") else np.nan))
    return {w: {k: (np.array(v) if k in ("kind", "control") else np.array(v, float)) for k, v in d.items()}
            for w, d in wells.items()}


def read_snapshots(out):
    """[(time_s, points (n, 3), sw (n,))] of OUT/solution.pvd, in time order (meshio)."""
    import re
    import meshio
    pvd = open(os.path.join(out, "solution.pvd")).read()
    items = re.findall(r'<DataSet[^>]*timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)
    if not items:
        fail(f"{out}/solution.pvd lists no data sets")
    snaps = []
    for t, f in items:
        m = meshio.read(os.path.join(out, f))
        if "sw" not in m.point_data:
            fail(f"{f}: no point field sw (has {list(m.point_data)})")
        snaps.append((float(t), np.asarray(m.points, float), np.asarray(m.point_data["sw"], float).ravel()))
    snaps.sort(key=lambda s: s[0])
    return snaps


def dual_volumes(out):
    """Per-node control-volume weights for averages: a quarter of each tet's volume to each of its
    vertices (the vertex-centred control volume's volume on a P1 mesh: exact for the median dual)."""
    import meshio
    m = meshio.read(os.path.join(out, "mesh.vtu"))
    tets = m.cells_dict["tetra"]
    p = np.asarray(m.points, float)
    a, b, c, d = (p[tets[:, k]] for k in range(4))
    vol = np.abs(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6.0
    w = np.zeros(len(p))
    for k in range(4):
        np.add.at(w, tets[:, k], vol / 4)
    return p, w


def dual_subcells(out):
    """The median-dual sub-cells of OUT/mesh.vtu: a tet's share of each of its vertices' control
    volumes (a quarter of its volume, the points whose barycentric coordinate of that vertex is the
    largest), as (centroids (4 ntets, 3), vertex index (4 ntets), volumes (4 ntets)). The centroid of
    vertex a's sub-cell is 25/48 a + 23/144 (b + c + d) (the mean largest coordinate of a uniform
    point, 25/48). Binning these instead of whole control volumes at their nodes spreads a node's
    control volume over the bins it overlaps: a step in saturation at a horizon stays within a bin."""
    import meshio
    m = meshio.read(os.path.join(out, "mesh.vtu"))
    tets = np.asarray(m.cells_dict["tetra"])
    p = np.asarray(m.points, float)
    v = p[tets]                                   # (n, 4, 3)
    vol = np.abs(np.einsum("ij,ij->i", np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), v[:, 3] - v[:, 0])) / 6.0
    tot = v.sum(axis=1, keepdims=True)            # (n, 1, 3)
    cen = 25.0 / 48.0 * v + 23.0 / 144.0 * (tot - v)
    return cen.reshape(-1, 3), tets.reshape(-1), np.repeat(vol / 4.0, 4)


def bin_average(coord, values, weights, edges):
    """Weighted mean of values in each bin [edges[i], edges[i+1])."""
    idx = np.clip(np.searchsorted(edges, coord, side="right") - 1, 0, len(edges) - 2)
    num = np.bincount(idx, weights * values, minlength=len(edges) - 1)
    den = np.bincount(idx, weights, minlength=len(edges) - 1)
    with np.errstate(invalid="ignore"):
        return num / den


def crossing(x, y, level, first="low"):
    """Where the piecewise-linear y(x) first crosses level, scanning x upward (first='low') or
    downward ('high'); None if it does not."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    order = range(len(x) - 1) if first == "low" else range(len(x) - 2, -1, -1)
    for i in order:
        a, b = y[i] - level, y[i + 1] - level
        if a == 0:
            return float(x[i])
        if a * b < 0 or b == 0:
            return float(x[i] + (x[i + 1] - x[i]) * a / (a - b))
    return None


def time_of(t, y, level):
    """First time the series y(t) reaches level (linear interpolation), None if never."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    above = np.nonzero(y >= level)[0]
    if len(above) == 0:
        return None
    k = above[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (t[k] - t[k - 1]) * (level - y[k - 1]) / (y[k] - y[k - 1]))


def table(headers, rows):
    """A plain aligned text table."""
    cells = [[str(h) for h in headers]] + [[(f"{v:.6g}" if isinstance(v, float) else str(v)) for v in r] for r in rows]
    wid = [max(len(r[k]) for r in cells) for k in range(len(headers))]
    lines = ["  ".join(c.rjust(wid[k]) for k, c in enumerate(r)) for r in cells]
    lines.insert(1, "  ".join("-" * x for x in wid))
    return "\n".join(lines)


def sbrm_check(sbrm, model, workdir, stem):
    """`sbrm check` on the model; if the binary rejects the new keys, on a copy without them (the
    geometry). Returns (ok, message)."""
    p = os.path.join(workdir, stem + ".yaml")
    write_yaml(model, p)
    r = subprocess.run([sbrm, "check", p], capture_output=True, text=True, timeout=600)
    if r.returncode == 0:
        return True, "sbrm check: valid"
    q = os.path.join(workdir, stem + "_geometry.yaml")
    write_yaml(without_new_keys(model), q)
    r2 = subprocess.run([sbrm, "check", q], capture_output=True, text=True, timeout=600)
    return r2.returncode == 0, f"full model: {r.stderr.strip()[:600]}\ngeometry only: exit {r2.returncode} {r2.stderr.strip()[:600]}"


def last_upward_crossing(t, y, level, valid=None):
    """The time y(t) reaches level for good: after the last sample below it (linear interpolation
    between that sample and the next). flow 2022.10 reports WWCT = 0.1 at zero rates in its first
    tiny steps (0/0 of a producer at its BHP), so 'the first time' would be that noise. None if the
    last sample is below level."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if valid is not None:
        t, y = t[valid], y[valid]
    below = np.nonzero(y < level)[0]
    if len(below) == 0:
        return float(t[0])
    k = below[-1]
    if k == len(y) - 1:
        return None
    return float(t[k] + (t[k + 1] - t[k]) * (level - y[k]) / (y[k + 1] - y[k]))


def parse_args(doc, flags=()):
    """script.py SBRM WORKDIR [--opm-only] [--write-deck FILE] [--write-model FILE] [flags: (name, help)]."""
    import argparse
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    for name, hlp in flags:
        ap.add_argument(name, action="store_true", help=hlp)
    ap.add_argument("sbrm", help="the sbrm program")
    ap.add_argument("workdir", help="a scratch folder (emptied)")
    ap.add_argument("--opm-only", action="store_true", help="run OPM Flow and print its figures, no sbrm run")
    ap.add_argument("--write-deck", metavar="FILE", help="also copy the generated deck here")
    ap.add_argument("--write-model", metavar="FILE", help="also copy the generated sbrm model here")
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    return a


def finish(failures, name):
    if failures:
        for f in failures:
            print(f"FAIL: {f}", file=sys.stderr)
        print(f"{name}: {len(failures)} check(s) failed", file=sys.stderr)
        sys.exit(1)
    print(f"{name}: all checks passed")
