#!/usr/bin/python3
"""Quarter five-spot waterflood, sbrm against OPM Flow (issue #15).

Usage: five_spot.py SBRM WORKDIR [--opm-only] [--write-deck FILE] [--write-model FILE]

A homogeneous box 200 m x 200 m x 10 m, kh = kv = 100 mD, porosity 0.2, swi = initial sw = 0.2,
mu_w = mu_o = 1 cP, Brooks-Corey lambda = 2, no gravity, no capillary pressure. A vertical injector at
(1, 1) at 100 m3/day of water (BHP limit 400 bar), a vertical producer at (199, 199) at BHP 100 bar
(initial pressure 100 bar), both Peaceman wells of radius 0.1 m, skin 0. 1200 days: 1.5 pore volumes
injected (breakthrough near 0.6 pore volume, 478 days in OPM).

OPM: 100 x 100 x 1 cells of 2 m, so the corner cells' centres are the wells' points; reports every 20
days, and every 2 days from 440 to 540 days (around the breakthrough). sbrm: target edge length 5 m,
120 reports (every 10 days).

Pass (the issue's): water breakthrough time (producer water cut reaches 0.01) within 5% of OPM's;
the producer's water cut within 0.05 RMS of OPM's over sbrm's report times (OPM's, from its own time
steps, interpolated to them), over the whole run. A water cut that jumps from 0 to ~0.6 at
breakthrough makes the RMS the stricter test: a breakthrough shifted by d days alone adds about
0.6 sqrt(d / 1200) (0.05 at d ~ 8 days, 1.7%). BHPs are printed, not checked (the Peaceman radii of a
hexahedral cell and of a vertex-centred control volume differ; rate-controlled flow does not depend on
them, the BHPs do).

OPM's own accuracy (measured, see data/opm/README.md): at --solver-max-time-step-in-days=2 the
breakthrough is the same (478 d) and the water cut differs by <= 0.02; on 50 x 50 cells of 4 m the
breakthrough is 474 d.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opm_deck as od  # noqa: E402

L, H = 200.0, 10.0
N = 100
PHI, KH, SWI, LAM, MU_W, MU_O = 0.2, 100.0, 0.2, 2.0, 1.0, 1.0
RATE, BHP_INJ_MAX, BHP_PROD, P_INIT = 100.0, 400.0, 100.0, 100.0
END_DAYS = 1200.0
OPM_REPORT_DAYS = 20.0
SBRM_OUTPUTS = 120
BT_WATER_CUT = 0.01
BT_TOL = 0.05
WCT_RMS_TOL = 0.05
BT_WINDOW = (440.0, 540.0)   # days: OPM's breakthrough is at 478 d (checked below)
WELL_XY = {"INJ": (1.0, 1.0), "PROD": (199.0, 199.0)}


def opm_case():
    d = L / N
    return od.Case(
        name="five_spot", dx=[d] * N, dy=[d] * N, dz=[H], porosity=PHI, kh=KH, kv=KH, swi=SWI, lam=LAM,
        mu_w=MU_W, mu_o=MU_O, gravity=False, p_init=P_INIT, sw_init=SWI,
        wells=[od.Well("INJ", "injector", 1, 1, 1, 1, rate=RATE, bhp=BHP_INJ_MAX, radius=0.1, skin=0.0),
               od.Well("PROD", "producer", N, N, 1, 1, bhp=BHP_PROD, radius=0.1, skin=0.0)],
        report_days=report_days())


def report_days():
    """Every OPM_REPORT_DAYS, and every 2 days in BT_WINDOW: a report ends a time step, so flow's steps
    there are at most 2 days and the breakthrough (interpolated between steps) is resolved to ~0.1%."""
    t = set(np.arange(1, int(END_DAYS / OPM_REPORT_DAYS) + 1) * OPM_REPORT_DAYS)
    t |= set(np.arange(BT_WINDOW[0], BT_WINDOW[1] + 1e-9, 2.0))
    return sorted(float(x) for x in t)


def sbrm_model():
    # Wells from 0.1 m below the top to 0.1 m above the bottom: inside the box, not on its sides.
    wells = []
    for name, kind in (("INJ", "injector"), ("PROD", "producer")):
        x, y = WELL_XY[name]
        w = {"name": name, "type": kind, "model": "peaceman"}
        if kind == "injector":
            w.update({"rate": RATE, "rate_basis": "surface", "pressure": BHP_INJ_MAX})
        else:
            w.update({"pressure": BHP_PROD})
        w.update({"radius": 0.1, "skin": 0.0, "trajectory": {"polyline": [[x, y, H - 0.1], [x, y, 0.1]]}})
        wells.append(w)
    sim = {"end_time": END_DAYS * od.SECONDS_PER_DAY, "viscosity_water": MU_W, "viscosity_oil": MU_O,
           "swi": SWI, "initial_sw": SWI, "brooks_corey_lambda": LAM, "pressure": "every_step",
           "outputs": SBRM_OUTPUTS, "gravity": False,
           # The radial flow near the wells: control volumes there pass their pore volume 3-10 times
           # faster than the median; implicit below 0.3 of it (default 0.1) takes 2.7x fewer steps
           # (five-spot, 120 days: 960 -> 360 steps, 22 -> 10 s).
           "implicit_below": 0.3}
    return od.box_model_yaml(
        "five_spot", {"x": [0, L], "y": [0, L], "z": [0, H]}, 5.0,
        [{"name": "sand", "seed": [100, 100, 5], "porosity": PHI, "kh": KH, "kv_kh": 1.0, "initial_sw": SWI}],
        wells, sim, description="quarter five-spot against OPM Flow (test/opm/five_spot.py)")


def opm_figures(r):
    from opm.io.ecl import ESmry
    s = ESmry(r.base + ".SMSPEC")
    t = np.array(s["TIME"], float)          # every time step of flow, days
    wc = np.array(s["WWCT:PROD"], float)
    lrate = np.array(s["WLPR:PROD"], float)
    valid = lrate > 1e-3 * RATE
    bt = od.last_upward_crossing(t, wc, BT_WATER_CUT, valid)
    return {"t": t[valid], "wct": wc[valid], "bt_days": bt,
            "t_rep": r.time_days, "bhp_inj": r.s("WBHP:INJ"), "bhp_prod": r.s("WBHP:PROD"),
            "wct_rep": r.s("WWCT:PROD"), "fwit": r.s("FWIT"), "fopt": r.s("FOPT"), "fwpt": r.s("FWPT")}


def main():
    a = od.parse_args(__doc__)
    case = opm_case()
    r = od.run(case, os.path.join(a.workdir, "opm"))
    if a.write_deck:
        open(a.write_deck, "w").write(r.deck_text)
    o = opm_figures(r)
    pv = L * L * H * PHI
    print(f"OPM Flow: {' '.join(r.command)}")
    print(f"OPM Flow wall time: {r.wall_s:.1f} s ({case.ncells} cells, {len(case.report_days)} reports, "
          f"{len(o['t'])} time steps)")
    if o["bt_days"] is None:
        od.fail("OPM: no water breakthrough at the producer")
    print(f"OPM breakthrough: {o['bt_days']:.2f} days ({o['bt_days'] * RATE / pv:.3f} PV injected)")
    if not BT_WINDOW[0] + 10 <= o["bt_days"] <= BT_WINDOW[1] - 10:
        od.fail(f"OPM's breakthrough {o['bt_days']:.2f} d is not well inside the window of dense reports {BT_WINDOW}: "
                "the deck changed? move BT_WINDOW")

    model = sbrm_model()
    mpath = os.path.join(a.workdir, "five_spot.yaml")
    od.write_yaml(model, mpath, "Quarter five-spot against OPM Flow: written by test/opm/five_spot.py")
    if a.write_model:
        od.write_yaml(model, a.write_model, "Quarter five-spot against OPM Flow: written by test/opm/five_spot.py\n"
                      "(a copy for reading; the test writes its own). Schema: data/README.md.")
    if a.opm_only:
        rows = [(f"{t:.0f}", float(w), float(bi), float(bp), float(wi)) for t, w, bi, bp, wi in
                zip(o["t_rep"], o["wct_rep"], o["bhp_inj"], o["bhp_prod"], o["fwit"])][9::10]
        print(od.table(["day", "OPM wct", "OPM INJ bhp", "OPM PROD bhp", "OPM FWIT"], rows))
        return

    out = os.path.join(a.workdir, "sbrm")
    wall = od.run_sbrm(a.sbrm, mpath, out)
    print(f"sbrm wall time: {wall:.1f} s")
    rep = od.read_report(out)
    prod = od.read_production(out)
    for w in ("INJ", "PROD", "FIELD"):
        if w not in prod:
            od.fail(f"production.csv has no rows for {w} (wells: {sorted(prod)})")
    p, i = prod["PROD"], prod["INJ"]
    ts = p["time_s"] / od.SECONDS_PER_DAY
    failures = []
    if len(ts) != SBRM_OUTPUTS:
        failures.append(f"production.csv: {len(ts)} report rows for PROD, expected {SBRM_OUTPUTS}")
    if not np.allclose(ts, END_DAYS * np.arange(1, len(ts) + 1) / SBRM_OUTPUTS, rtol=1e-9):
        failures.append(f"production.csv: report times {ts[:3]}... are not end_time*k/outputs")
    bt_s = rep.get("simulation", {}).get("production", {}).get("water_breakthrough_time_s")
    if bt_s is None:
        failures.append("report.json: simulation.production.water_breakthrough_time_s is missing")
        bt_s = np.nan
    bt = bt_s / od.SECONDS_PER_DAY
    # report.json's breakthrough lies within the report interval where the reported water cut crosses 0.01
    k = np.nonzero(p["water_cut"] >= BT_WATER_CUT)[0]
    if len(k) and not (ts[k[0]] - (ts[1] - ts[0]) - 1e-6 <= bt <= ts[k[0]] + 1e-6):
        failures.append(f"report.json breakthrough {bt:.2f} d is not in the report interval where production.csv's "
                        f"water cut reaches {BT_WATER_CUT} (by {ts[k[0]]:.2f} d)")
    mb = rep.get("simulation", {}).get("mass_balance_rel")
    print(f"sbrm mass balance (rel): {mb}")

    wc_opm = np.interp(ts, o["t"], o["wct"])
    rms = float(np.sqrt(np.mean((p["water_cut"] - wc_opm) ** 2)))
    rows = []
    for k in range(len(ts)):
        if (k + 1) % 6 == 0 or abs(ts[k] - o["bt_days"]) < 15:
            rows.append((f"{ts[k]:.0f}", float(p["water_cut"][k]), float(wc_opm[k]),
                         float(i["bhp_bar"][k]), float(np.interp(ts[k], o["t_rep"], o["bhp_inj"])),
                         float(p["bhp_bar"][k]), float(np.interp(ts[k], o["t_rep"], o["bhp_prod"])),
                         float(i["water_injection_rate_sm3_per_day"][k]),
                         float(p["water_rate_sm3_per_day"][k] + p["oil_rate_sm3_per_day"][k])))
    print(od.table(["day", "sbrm wct", "OPM wct", "sbrm INJ bhp", "OPM INJ bhp", "sbrm PROD bhp", "OPM PROD bhp",
                    "sbrm inj rate", "sbrm liquid rate"], rows))
    print(od.table(["figure", "sbrm", "OPM Flow", "difference", "tolerance"], [
        ("breakthrough, days", bt, o["bt_days"], f"{(bt / o['bt_days'] - 1) * 100:+.2f}%", f"{BT_TOL * 100:.0f}%"),
        ("water cut RMS over the run", "", "", rms, WCT_RMS_TOL),
        ("cum. oil at the end, sm3", float(p["cum_oil_sm3"][-1]), float(o["fopt"][-1]),
         f"{(p['cum_oil_sm3'][-1] / o['fopt'][-1] - 1) * 100:+.2f}%", ""),
        ("cum. water injected, sm3", float(i["cum_water_injected_sm3"][-1]), float(o["fwit"][-1]),
         f"{(i['cum_water_injected_sm3'][-1] / o['fwit'][-1] - 1) * 100:+.2f}%", ""),
    ]))
    if not abs(bt / o["bt_days"] - 1) <= BT_TOL:
        failures.append(f"breakthrough: sbrm {bt:.2f} d, OPM {o['bt_days']:.2f} d: "
                        f"{(bt / o['bt_days'] - 1) * 100:+.2f}% (tolerance {BT_TOL * 100:.0f}%)")
    if not rms <= WCT_RMS_TOL:
        failures.append(f"producer water cut: RMS difference to OPM {rms:.4f} (tolerance {WCT_RMS_TOL})")
    # the injector runs at its rate (its BHP limit is not reached), as in OPM
    if not np.all(np.abs(i["water_injection_rate_sm3_per_day"] - RATE) <= 1e-6 * RATE):
        failures.append(f"injector rate not {RATE} at every report: {i['water_injection_rate_sm3_per_day'][:5]}...")
    od.finish(failures, "five_spot")


if __name__ == "__main__":
    main()
