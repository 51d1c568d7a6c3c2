#!/usr/bin/python3
"""1D Buckley-Leverett displacement at rate control: sbrm against OPM Flow and Welge (issue #15).

Usage: buckley_leverett_rate.py SBRM WORKDIR [--capillary] [--opm-only] [--write-deck FILE] [--write-model FILE]

A thin box 100 m x 2 m x 1 m, kh = kv = 1000 mD, porosity 0.2, swi = initial sw = 0.2, mu_w = 1 cP,
mu_o = 2 cP (mildly unfavourable), Brooks-Corey lambda = 2, no gravity, no capillary pressure. A
vertical injector at x = 0.5 m (y = 1) at 1 m3/day of water, a vertical producer at x = 99.5 m at BHP
100 bar, both of radius 0.01 m. Welge's breakthrough is at 24.5 days; the run goes to 45 days.

OPM: 198 x 1 x 1 cells, the first and the last 1 m wide (their centres are the wells' points), the
others 0.5 m; reports every 0.5 days, time steps of at most 0.05 days (CFL ~ 0.5). sbrm: target edge length 0.5 m, 90 reports (every 0.5 days).

Compared:
  * water-saturation profiles at 6, 12 and 18 days (before breakthrough): sbrm's nodal saturations
    averaged in 1 m bins along x over their control volumes (each tet's four median-dual sub-cells
    binned at their centroids: opm_deck.dual_subcells), OPM's cells averaged in the same bins (pairs
    of 0.5 m cells);
  * the front position: where the binned profile, scanned from the producer, first rises above the
    middle of the shock, (S_init + S_f)/2, S_f Welge's front saturation; against Welge's front
    x_f = q t f'(S_f) / (A phi) (from x = 0: the injector's cell or control volume spans the box from
    x = 0, so the water injected fills from there) and against OPM's;
  * breakthrough (producer water cut 0.01) against OPM's and Welge's.

Tolerances, and why:
  * front position within FRONT_TOL_M = 2 m of OPM's and of Welge's (2% of the length): the
    mid-shock crossing of a smeared front sits within about half its smearing width of the true
    shock by conservation; OPM's first-order implicit front is smeared over ~3-4 m (~7 cells) and
    its mid-shock crossing lies within 0.3 m of Welge's (measured); sbrm's bins are 1 m and its
    edges 0.5 m, so 2 m allows four of its edge lengths.
  * profile L1 distance to OPM's, sum |sbrm - OPM| * 1 m over the bins, within PROFILE_L1_TOL_M = 1.5 m
    (of saturation x length): OPM's own L1 distance to Welge is ~0.6-1.0 m (first-order smearing of
    the shock, growing with time); the sbrm test of the paper's case allows 1.0 m against the exact
    solution on a 1 m mesh (test/apps), so the two together stay within 1.5 m.
  * breakthrough within 5% of OPM's (the five-spot's criterion).

--capillary: the same with capillary pressure, pc = 1.0 Se^(-1/2) bar capped at 10 bar (PCOW in
SWOF), at a tenth of the rate (0.1 m3/day, 270 days, 90 reports, profiles at 60, 120, 180 days, OPM
steps of at most 0.5 days). Welge no longer holds: the fronts and profiles are compared with OPM's
only (same tolerances), Welge's front is printed for reference. The numbers make the capillary
spreading count against the tolerances: in OPM the fronts move 3.1, 4.0, 4.6 m ahead of the same
run without capillary pressure, and the profiles' L1 distance between the two is 3.1, 3.8, 4.2 m
(with the 0.05 bar entry pressure of data/README.md's example only 0.2-0.3 m: no test).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opm_deck as od  # noqa: E402

L, W, H = 100.0, 2.0, 1.0
PHI, KH, SWI, LAM, MU_W, MU_O = 0.2, 1000.0, 0.2, 2.0, 1.0, 2.0
RATE, BHP_INJ_MAX, BHP_PROD, P_INIT = 1.0, 400.0, 100.0, 100.0
END_DAYS = 45.0
REPORT_DAYS = 0.5
SBRM_OUTPUTS = 90
PROFILE_DAYS = (6.0, 12.0, 18.0)
OPM_MAX_STEP_DAYS = 0.05   # flow's default steps here reach 0.5 d (CFL ~ 5-8): a front 2 m ahead of Welge's
BIN = 1.0
FRONT_TOL_M = 2.0
OPM_WELGE_TOL_M = 1.0     # the judge's own front against Welge's (a check of the deck)
PROFILE_L1_TOL_M = 1.5
BT_TOL = 0.05
BT_WATER_CUT = 0.01
X_INJ, X_PROD = 0.5, 99.5
# Well radius: 0.01 m, not 0.1: sbrm's Peaceman radius r_o at a well node scales with the control
# volume there (edges ~0.25 m at the wells of this 0.5 m mesh: r_o of a few cm), and r_w must stay
# below it. Rate control: the radius only moves the BHPs.
R_W = 0.01


CAPILLARY = None        # (entry, max) bar with --capillary
NAME = "buckley_leverett_rate"


def capillary_variant():
    """--capillary: a tenth of the rate and ten times the time, capillary pressure on."""
    global RATE, END_DAYS, REPORT_DAYS, PROFILE_DAYS, OPM_MAX_STEP_DAYS, CAPILLARY, NAME
    RATE, END_DAYS, REPORT_DAYS, PROFILE_DAYS = 0.1, 270.0, 3.0, (60.0, 120.0, 180.0)
    OPM_MAX_STEP_DAYS, CAPILLARY, NAME = 0.5, (1.0, 10.0), "buckley_leverett_capillary"


def opm_case():
    dx = [1.0] + [0.5] * 196 + [1.0]
    n = len(dx)
    return od.Case(
        name=NAME, dx=dx, dy=[W], dz=[H], porosity=PHI, kh=KH, kv=KH, swi=SWI, lam=LAM,
        mu_w=MU_W, mu_o=MU_O, gravity=False, p_init=P_INIT, sw_init=SWI,
        wells=[od.Well("INJ", "injector", 1, 1, 1, 1, rate=RATE, bhp=BHP_INJ_MAX, radius=R_W),
               od.Well("PROD", "producer", n, 1, 1, 1, bhp=BHP_PROD, radius=R_W)],
        report_days=list(np.arange(1, int(round(END_DAYS / REPORT_DAYS)) + 1) * REPORT_DAYS),
        max_step_days=OPM_MAX_STEP_DAYS, capillary=CAPILLARY)


def sbrm_model():
    wells = [
        {"name": "INJ", "type": "injector", "model": "peaceman", "rate": RATE, "rate_basis": "surface",
         "pressure": BHP_INJ_MAX, "radius": R_W, "skin": 0.0,
         "trajectory": {"polyline": [[X_INJ, W / 2, H - 0.1], [X_INJ, W / 2, 0.1]]}},
        {"name": "PROD", "type": "producer", "model": "peaceman", "pressure": BHP_PROD, "radius": R_W, "skin": 0.0,
         "trajectory": {"polyline": [[X_PROD, W / 2, H - 0.1], [X_PROD, W / 2, 0.1]]}},
    ]
    sim = {"end_time": END_DAYS * od.SECONDS_PER_DAY, "viscosity_water": MU_W, "viscosity_oil": MU_O,
           "swi": SWI, "initial_sw": SWI, "brooks_corey_lambda": LAM, "pressure": "every_step",
           "outputs": SBRM_OUTPUTS, "gravity": False,
           # The radial flow near the wells: control volumes there pass their pore volume 3-10 times
           # faster than the median; implicit below 0.3 of it (default 0.1) takes 2.7x fewer steps
           # (five-spot, 120 days: 960 -> 360 steps, 22 -> 10 s).
           "implicit_below": 0.3}
    if CAPILLARY:
        sim["capillary"] = {"entry_pressure": CAPILLARY[0], "max_pressure": CAPILLARY[1]}
    return od.box_model_yaml(
        NAME, {"x": [0, L], "y": [0, W], "z": [0, H]}, 0.5,
        [{"name": "sand", "seed": [50, 1, 0.5], "porosity": PHI, "kh": KH, "kv_kh": 1.0, "initial_sw": SWI}],
        wells, sim, description="1D Buckley-Leverett at rate control against OPM Flow (test/opm/buckley_leverett_rate.py)")


EDGES = np.arange(0.0, L + 1e-9, BIN)
CENTRES = 0.5 * (EDGES[1:] + EDGES[:-1])


def opm_profile(r, case, day):
    k = int(np.argmin(np.abs(r.swat_days - day)))
    if abs(r.swat_days[k] - day) > 1e-6:
        od.fail(f"OPM has no restart at {day} days (nearest {r.swat_days[k]})")
    x, _, _ = case.centres()
    return od.bin_average(x, r.swat[k], np.asarray(case.dx, float), EDGES)


def front(profile, level):
    return od.crossing(CENTRES, profile, level, first="high")


def welge_front(day, sf_slope):
    return RATE * day / (W * H * PHI) * sf_slope


def main():
    a = od.parse_args(__doc__, [("--capillary", "with capillary pressure, at a tenth of the rate")])
    if a.capillary:
        capillary_variant()
    case = opm_case()
    r = od.run_and_print(case, os.path.join(a.workdir, "opm"), a.write_deck)
    sf, slope = od.welge(SWI, LAM, MU_W, MU_O)
    level = 0.5 * (SWI + sf)
    bt_welge = L * W * H * PHI / (RATE * slope)
    print(f"Welge: S_f = {sf:.4f}, f'(S_f) = {slope:.4f}, front level {level:.4f}, breakthrough {bt_welge:.3f} d")

    from opm.io.ecl import ESmry
    s = ESmry(r.base + ".SMSPEC")
    t_all, wc_all, lr = (np.array(s[k], float) for k in ("TIME", "WWCT:PROD", "WLPR:PROD"))
    bt_opm = od.last_upward_crossing(t_all, wc_all, BT_WATER_CUT, lr > 1e-3 * RATE)
    if bt_opm is None:
        od.fail("OPM: no breakthrough")

    failures = []
    opm_prof = {d: opm_profile(r, case, d) for d in PROFILE_DAYS}
    xw = {d: welge_front(d, slope) for d in PROFILE_DAYS}
    xo = {d: front(opm_prof[d], level) for d in PROFILE_DAYS}
    exact = {d: od.welge_profile(CENTRES / (RATE * d / (W * H * PHI)), SWI, LAM, MU_W, MU_O) for d in PROFILE_DAYS}
    l1_opm = {d: float(np.sum(np.abs(opm_prof[d] - exact[d])) * BIN) for d in PROFILE_DAYS}
    for d in PROFILE_DAYS if not CAPILLARY else ():
        if xo[d] is None or abs(xo[d] - xw[d]) > OPM_WELGE_TOL_M:
            failures.append(f"the judge: OPM's front at {d} d is {xo[d]} m, Welge's {xw[d]:.2f} m "
                            f"(tolerance {OPM_WELGE_TOL_M} m): the deck or flow is off")

    model = sbrm_model()
    mpath = os.path.join(a.workdir, NAME + ".yaml")
    hdr = ("1D Buckley-Leverett at rate control" + (" with capillary pressure" if CAPILLARY else "")
           + " against OPM Flow: written by test/opm/buckley_leverett_rate.py" + (" --capillary" if CAPILLARY else ""))
    od.write_yaml(model, mpath, hdr)
    if a.write_model:
        od.write_yaml(model, a.write_model, hdr + "\n(a copy for reading; the test writes its own). Schema: data/README.md.")
    if a.opm_only:
        print(od.table(["day", "Welge front m", "OPM front m", "OPM L1 to Welge m"],
                       [(d, xw[d], xo[d], l1_opm[d]) for d in PROFILE_DAYS]))
        print(f"breakthrough: OPM {bt_opm:.3f} d, Welge {bt_welge:.3f} d")
        print(od.table(["x m"] + [f"OPM {d:g} d" for d in PROFILE_DAYS] + [f"Welge {d:g} d" for d in PROFILE_DAYS],
                       [(float(CENTRES[k]),) + tuple(float(opm_prof[d][k]) for d in PROFILE_DAYS)
                        + tuple(float(exact[d][k]) for d in PROFILE_DAYS) for k in range(0, len(CENTRES), 4)]))
        od.finish(failures, NAME + " (OPM only)")
        return

    out = os.path.join(a.workdir, "sbrm")
    wall = od.run_sbrm(a.sbrm, mpath, out)
    print(f"sbrm wall time: {wall:.1f} s")
    rep = od.read_report(out)
    snaps = od.read_snapshots(out)
    pts, wts = od.dual_volumes(out)
    sub_c, sub_node, sub_w = od.dual_subcells(out)
    sb_prof, xs, l1 = {}, {}, {}
    for d in PROFILE_DAYS:
        k = int(np.argmin([abs(t - d * od.SECONDS_PER_DAY) for t, _, _ in snaps]))
        t, p, sw = snaps[k]
        if abs(t / od.SECONDS_PER_DAY - d) > 1e-6:
            od.fail(f"sbrm has no snapshot at {d} d (nearest {t / od.SECONDS_PER_DAY} d)")
        if len(sw) != len(wts) or not np.allclose(p, pts):
            od.fail("the snapshot's points are not mesh.vtu's")
        sb_prof[d] = od.bin_average(sub_c[:, 0], sw[sub_node], sub_w, EDGES)
        xs[d] = front(sb_prof[d], level)
        l1[d] = float(np.nansum(np.abs(sb_prof[d] - opm_prof[d])) * BIN)
    prod = od.read_production(out)
    bt_s = rep.get("simulation", {}).get("production", {}).get("water_breakthrough_time_s")
    bt = bt_s / od.SECONDS_PER_DAY if bt_s is not None else np.nan
    if bt_s is None:
        failures.append("report.json: simulation.production.water_breakthrough_time_s is missing")

    print(od.table(["x m"] + [f"{who} {d:g} d" for d in PROFILE_DAYS for who in ("sbrm", "OPM", "Welge")],
                   [(float(CENTRES[k]),) + tuple(float(v[d][k]) for d in PROFILE_DAYS for v in (sb_prof, opm_prof, exact))
                    for k in range(0, len(CENTRES), 4)]))
    rows = []
    for d in PROFILE_DAYS:
        rows.append((f"front at {d:g} d, m", xs[d], xo[d], xw[d], FRONT_TOL_M))
        rows.append((f"profile L1 at {d:g} d, m", l1[d], l1_opm[d], "(OPM: to Welge)", PROFILE_L1_TOL_M))
    rows.append(("breakthrough, d", bt, bt_opm, bt_welge, f"{BT_TOL * 100:.0f}% of OPM"))
    print(od.table(["figure", "sbrm", "OPM Flow", "Welge", "tolerance"], rows))
    if "PROD" in prod:
        p = prod["PROD"]
        td = p["time_s"] / od.SECONDS_PER_DAY
        print(od.table(["day", "sbrm wct", "OPM wct", "sbrm PROD bhp", "OPM PROD bhp", "sbrm INJ bhp", "OPM INJ bhp"],
                       [(float(td[k]), float(p["water_cut"][k]), float(np.interp(td[k], t_all, wc_all)),
                         float(p["bhp_bar"][k]), float(np.interp(td[k], r.time_days, r.s("WBHP:PROD"))),
                         float(prod["INJ"]["bhp_bar"][k]) if "INJ" in prod else np.nan,
                         float(np.interp(td[k], r.time_days, r.s("WBHP:INJ"))))
                        for k in range(9, len(td), 10)]))
    for d in PROFILE_DAYS:
        if xs[d] is None:
            failures.append(f"sbrm: no front found at {d} d (level {level:.3f})")
            continue
        if abs(xs[d] - xo[d]) > FRONT_TOL_M:
            failures.append(f"front at {d} d: sbrm {xs[d]:.2f} m, OPM {xo[d]:.2f} m (tolerance {FRONT_TOL_M} m)")
        if not CAPILLARY and abs(xs[d] - xw[d]) > FRONT_TOL_M:
            failures.append(f"front at {d} d: sbrm {xs[d]:.2f} m, Welge {xw[d]:.2f} m (tolerance {FRONT_TOL_M} m)")
        if not l1[d] <= PROFILE_L1_TOL_M:
            failures.append(f"profile at {d} d: L1 distance to OPM {l1[d]:.3f} m (tolerance {PROFILE_L1_TOL_M} m)")
    if not abs(bt / bt_opm - 1) <= BT_TOL:  # noqa: E501
        failures.append(f"breakthrough: sbrm {bt:.3f} d, OPM {bt_opm:.3f} d (tolerance {BT_TOL * 100:.0f}%)")
    od.finish(failures, NAME)


if __name__ == "__main__":
    main()
