#!/usr/bin/python3
"""Gravity segregation in a closed vertical column: sbrm against OPM Flow (issue #15).

Usage: gravity_column.py SBRM WORKDIR [--opm-only] [--write-deck FILE] [--write-model FILE]

A column 0.5 m x 0.5 m x 10 m (z up), kh = kv = 1000 mD, porosity 0.2, swi = 0.1, mu_w = mu_o = 1 cP,
Brooks-Corey lambda = 2, densities 1000 (water) and 800 (oil) kg/m3, gravity on, no capillary
pressure, no wells, closed. Water (sw = 1) above a horizon at z = 5 m, oil (sw = swi) below: the
water sinks, the oil rises, counter-current. 60 days.

OPM: 1 x 1 x 50 cells of 0.2 m (sbrm's edge length: the comparison) and 1 x 1 x 400 cells of
0.025 m (the judge, against the analytic solution), reports every 0.5 days, time steps of at most
0.05 and 0.0125 days. sbrm:
target edge length 0.2 m, two regions split by the horizon, 120 reports (every 0.5 days). (At
1 m x 1 m, 3.4k nodes, the work-in-progress sbrm of 15 Dec took over 16 minutes: ~66k steps of
~80 s; 0.5 m x 0.5 m has a quarter of the nodes.)

Analytical solution (until a front meets the top or the bottom): the Riemann problem of
phi dS/dt + dF/dzeta = 0 (zeta down), F(S) = k g (rho_w - rho_o) lw lo / (lw + lo), l = kr / mu, with
S = 1 above and swi below: the concave hull of F gives a shock from swi up to S1 moving down at
F(S1) / (phi (S1 - swi)) (the water front), a rarefaction, and a shock from S2 up to 1 moving up at
F(S2) / (phi (1 - S2)) (the oil front); S1, S2 the tangent points from (swi, 0) and (1, 0).

Contacts from the 1D profiles (sbrm: its nodal saturations averaged over their control volumes in
0.2 m bins of z, each tet's median-dual sub-cells binned at their centroids; OPM: SWAT per cell): the water front is the lowest z where sw exceeds the
middle of its shock, (swi + S1) / 2; the oil front the highest z where sw is below the middle of its
shock, (S2 + 1) / 2 (so exceeds (1 - S2) / 2). Compared: the times the water front reaches
z = 4, 3, 2, 1 m and the oil front z = 6, 7, 8, 9 m (interpolated between reports).

Pass: each time within 5% of OPM's at sbrm's resolution (the issue's), for the heights 2 to 4 m
from the contact (z = 3, 2, 1 and 7, 8, 9); the 1 m heights (z = 4, 6) are printed only. Measured
(15 Dec): sbrm against OPM at 0.2 m within +0.4% to +3.4% at every height; against OPM at 0.025 m
sbrm is 7-15% early at the checked heights, as OPM itself is at 0.1-0.2 m. Why: both shocks are sonic (each
ends on the rarefaction at its tangent point), so a smeared front's mid-shock crossing runs ahead of
the true shock by about the smearing width, which grows with the cell size. OPM's times of the
water front at z = 4 m (analytically 10.65 d) on 100, 200, 400, 800 cells: 9.04, 9.67, 10.10,
10.36 d (-15%, -9%, -5%, -3%), the time step (0.05 to 0.005 d) changes nothing; 2 m and more from
the contact the same offset is 1.5-4% at 400 cells (water z = 3, 2, 1: -2.8%, -2.0%, -1.5%; oil
z = 7, 8, 9: -3.9%, -2.8%, -2.2%). So 400 cells (6 s), and the 1 m heights are not a fair test at
5%. sbrm's initial state puts the volume-weighted mean saturation on the nodes of the horizon
(mass-exact), so its t = 0 fronts sit at about z = 4.93 and 5.09 m (one control volume), a further
reason to measure 2 m and more from the contact. The judge is checked too: OPM's times at the checked heights reached before a front meets a
boundary within JUDGE_TOL (5%) of the analytical ones.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opm_deck as od  # noqa: E402

A, H, ZC = 0.5, 10.0, 5.0   # a 1D problem: the cross-section only sets sbrm's node count (and run time)
PHI, K, SWI, LAM, MU_W, MU_O = 0.2, 1000.0, 0.1, 2.0, 1.0, 1.0
RHO_W, RHO_O = 1000.0, 800.0
NZ = 400                # the judge: OPM against the analytic solution
EDGE = 0.2              # sbrm's target edge length
NZ_MATCHED = int(round(H / EDGE))   # the comparison: OPM at sbrm's resolution (50 cells of 0.2 m)
END_DAYS, REPORT_DAYS, SBRM_OUTPUTS = 60.0, 0.5, 120
OPM_MAX_STEP_DAYS = 0.0125
BIN = 0.2
WATER_HEIGHTS = (4.0, 3.0, 2.0, 1.0)
OIL_HEIGHTS = (6.0, 7.0, 8.0, 9.0)
CHECKED = {3.0, 2.0, 1.0, 7.0, 8.0, 9.0}   # 1 m from the contact (z = 4, 6) is printed only: see the docstring
TIME_TOL = 0.05
JUDGE_TOL = 0.05
P_INIT = 100.0
MD = 9.869233e-16  # m^2


def opm_case(nz=NZ, max_step_days=None):
    dz = [H / nz] * nz
    _, _, z = od.Case(name="x", dx=[A], dy=[A], dz=dz).centres()
    sw = np.where(z > ZC, 1.0, SWI)
    return od.Case(
        name="gravity_column", dx=[A], dy=[A], dz=dz, porosity=PHI, kh=K, kv=K, swi=SWI, lam=LAM,
        mu_w=MU_W, mu_o=MU_O, rho_w=RHO_W, rho_o=RHO_O, gravity=True, p_init=P_INIT, sw_init=sw, wells=[],
        report_days=list(np.arange(1, int(round(END_DAYS / REPORT_DAYS)) + 1) * REPORT_DAYS),
        max_step_days=OPM_MAX_STEP_DAYS if max_step_days is None else max_step_days)


def sbrm_model():
    sim = {"end_time": END_DAYS * od.SECONDS_PER_DAY, "viscosity_water": MU_W, "viscosity_oil": MU_O,
           "swi": SWI, "initial_sw": SWI, "brooks_corey_lambda": LAM, "pressure": "every_step",
           "outputs": SBRM_OUTPUTS, "gravity": True, "density_water": RHO_W, "density_oil": RHO_O}
    regions = [
        {"name": "lower", "seed": [A / 2, A / 2, 2.5], "porosity": PHI, "kh": K, "kv_kh": 1.0, "initial_sw": SWI},
        {"name": "upper", "seed": [A / 2, A / 2, 7.5], "porosity": PHI, "kh": K, "kv_kh": 1.0, "initial_sw": 1.0},
    ]
    return od.box_model_yaml("gravity_column", {"x": [0, A], "y": [0, A], "z": [0, H]}, EDGE, regions, [], sim,
                             horizons=[("contact", ZC)],
                             description="gravity segregation, water over oil, against OPM Flow (test/opm/gravity_column.py)")


def analytic():
    s = np.linspace(SWI, 1.0, 400001)
    krw, kro = od.brooks_corey(s, SWI, LAM)
    lw, lo = krw / (MU_W * 1e-3), kro / (MU_O * 1e-3)
    F = K * MD * od.G * (RHO_W - RHO_O) * lw * lo / np.maximum(lw + lo, 1e-300)
    i1 = 1 + int(np.argmax(F[1:] / (s[1:] - SWI)))
    i2 = int(np.argmax(F[:-1] / (1 - s[:-1])))
    v1 = F[i1] / (PHI * (s[i1] - SWI)) * od.SECONDS_PER_DAY   # m/day, down
    v2 = F[i2] / (PHI * (1 - s[i2])) * od.SECONDS_PER_DAY     # m/day, up
    return float(s[i1]), float(s[i2]), float(v1), float(v2)


def water_front(z, sw, level):
    """The lowest z where sw rises through level (z increasing); z[0] once the bottom is above it."""
    if sw[0] >= level:
        return float(z[0])
    for i in range(len(z) - 1):
        if sw[i] < level <= sw[i + 1]:
            return float(z[i] + (z[i + 1] - z[i]) * (level - sw[i]) / (sw[i + 1] - sw[i]))
    return float(z[-1])


def oil_front(z, sw, level):
    """The highest z where sw is below level (scanning down from the top); z[-1] once the top is."""
    if sw[-1] < level:
        return float(z[-1])
    for i in range(len(z) - 2, -1, -1):
        if sw[i] < level <= sw[i + 1]:
            return float(z[i] + (z[i + 1] - z[i]) * (level - sw[i]) / (sw[i + 1] - sw[i]))
    return float(z[0])


def fronts(z, sw, lw, lo):
    return water_front(z, sw, lw), oil_front(z, sw, lo)


def times_at(days, pos, heights, direction):
    """The time a front's position series first reaches each height (down: pos <= h; up: pos >= h)."""
    p = np.asarray(pos, float)
    y = ZC - p if direction == "down" else p - ZC
    return {h: od.time_of(days, y, abs(h - ZC)) for h in heights}


def main():
    a = od.parse_args(__doc__)
    case = opm_case()
    r = od.run_and_print(case, os.path.join(a.workdir, "opm"), a.write_deck)
    s1, s2, v1, v2 = analytic()
    lw, lo = 0.5 * (SWI + s1), 0.5 * (s2 + 1.0)
    t_bottom, t_top = ZC / v1, (H - ZC) / v2
    print(f"analytic: water shock swi -> S1 = {s1:.4f} down at {v1:.5f} m/d, oil shock S2 = {s2:.4f} -> 1 up at "
          f"{v2:.5f} m/d; the oil front meets the top at {t_top:.2f} d, the water front the bottom at {t_bottom:.2f} d")
    print(f"front levels: water front sw = {lw:.4f}, oil front sw = {lo:.4f}")
    _, _, zc = case.centres()
    order = np.argsort(zc)
    opm_pos = [fronts(zc[order], r.swat[k][order], lw, lo) for k in range(len(r.swat_days))]
    days = r.swat_days
    ow = times_at(days, [p[0] for p in opm_pos], WATER_HEIGHTS, "down")
    oo = times_at(days, [p[1] for p in opm_pos], OIL_HEIGHTS, "up")
    aw = {h: (ZC - h) / v1 for h in WATER_HEIGHTS}
    ao = {h: (h - ZC) / v2 for h in OIL_HEIGHTS}
    failures = []
    first_boundary = min(t_top, t_bottom)
    for lab, o, an in (("water", ow, aw), ("oil", oo, ao)):
        for h in o:
            if an[h] < first_boundary and h in CHECKED:
                if o[h] is None or abs(o[h] / an[h] - 1) > JUDGE_TOL:
                    failures.append(f"the judge: OPM's {lab} front reaches z = {h} m at {o[h]} d, analytically "
                                    f"{an[h]:.3f} d (tolerance {JUDGE_TOL * 100:.0f}%)")
    # mass: OPM's water volume is conserved (closed column)
    wv = [float(np.sum(sw) * (H / NZ) * A * A * PHI) for sw in r.swat]
    print(f"OPM water in place: {wv[0]:.6f} -> {wv[-1]:.6f} m3")
    fine_w, fine_o = ow, oo
    # The comparison: OPM on cells as tall as sbrm's edges. Both fronts are sonic shocks whose
    # smeared mid-shock crossing runs ahead of the true one by about the cell size (see above), so
    # sbrm is compared with OPM at its own resolution; the 400-cell run is the judge's.
    cm = opm_case(NZ_MATCHED, 4 * OPM_MAX_STEP_DAYS)
    rm = od.run(cm, os.path.join(a.workdir, "opm_matched"))
    print(f"OPM Flow at sbrm's resolution: {cm.ncells} cells of {H / NZ_MATCHED:g} m, wall time {rm.wall_s:.1f} s")
    _, _, zm = cm.centres()
    om = np.argsort(zm)
    opm_pos = [fronts(zm[om], rm.swat[k][om], lw, lo) for k in range(len(rm.swat_days))]
    days = rm.swat_days
    ow = times_at(days, [p[0] for p in opm_pos], WATER_HEIGHTS, "down")
    oo = times_at(days, [p[1] for p in opm_pos], OIL_HEIGHTS, "up")

    model = sbrm_model()
    mpath = os.path.join(a.workdir, "gravity_column.yaml")
    hdr = "Gravity segregation in a closed column against OPM Flow: written by test/opm/gravity_column.py"
    od.write_yaml(model, mpath, hdr)
    if a.write_model:
        od.write_yaml(model, a.write_model, hdr + "\n(a copy for reading; the test writes its own). Schema: data/README.md.")
    if a.opm_only:
        rows = [(f"water z={h:g}", "", ow[h], aw[h]) for h in WATER_HEIGHTS] + \
               [(f"oil z={h:g}", "", oo[h], ao[h]) for h in OIL_HEIGHTS]
        print(od.table(["front reaches", "sbrm d", "OPM d", "analytic d"], rows))
        print(od.table(["day", "OPM water front z", "OPM oil front z"],
                       [(float(days[k]), opm_pos[k][0], opm_pos[k][1]) for k in range(0, len(days), 10)]))
        od.finish(failures, "gravity_column (OPM only)")
        return

    out = os.path.join(a.workdir, "sbrm")
    wall = od.run_sbrm(a.sbrm, mpath, out)
    print(f"sbrm wall time: {wall:.1f} s")
    rep = od.read_report(out)
    print(f"sbrm mass balance (rel): {rep.get('simulation', {}).get('mass_balance_rel')}")
    snaps = od.read_snapshots(out)
    pts, wts = od.dual_volumes(out)
    sub_c, sub_node, sub_w = od.dual_subcells(out)
    edges = np.arange(0.0, H + 1e-9, BIN)
    zb = 0.5 * (edges[1:] + edges[:-1])
    sdays, spos = [], []
    for t, p, sw in snaps:
        if len(sw) != len(wts) or not np.allclose(p, pts):
            od.fail("the snapshot's points are not mesh.vtu's")
        prof = od.bin_average(sub_c[:, 2], sw[sub_node], sub_w, edges)
        sdays.append(t / od.SECONDS_PER_DAY)
        spos.append(fronts(zb, prof, lw, lo))
    # closed column: the water in place (sum of control volume x porosity x sw) stays what it was
    wip = [float(np.sum(wts * sw) * PHI) for _, _, sw in snaps]
    drift = max(abs(w / wip[0] - 1) for w in wip)
    print(f"sbrm water in place: {wip[0]:.6f} -> {wip[-1]:.6f} m3 (largest relative change {drift:.2e})")
    if not drift <= 1e-6:
        failures.append(f"sbrm's water in place changes by {drift:.2e} (relative) in a closed column")
    if abs(wip[0] / (A * A * PHI * (ZC * SWI + (H - ZC) * 1.0)) - 1) > 1e-9:
        failures.append(f"sbrm's initial water in place {wip[0]:.6f} m3 is not the two regions' "
                        f"{A * A * PHI * (ZC * SWI + (H - ZC)):.6f} m3")
    sw_ = times_at(sdays, [p[0] for p in spos], WATER_HEIGHTS, "down")
    so_ = times_at(sdays, [p[1] for p in spos], OIL_HEIGHTS, "up")
    rows = []
    for lab, sb, op, fine, an in (("water", sw_, ow, fine_w, aw), ("oil", so_, oo, fine_o, ao)):
        for h in sb:
            d = f"{(sb[h] / op[h] - 1) * 100:+.2f}%" if sb[h] is not None and op[h] else "n/a"
            rows.append((f"{lab} front z={h:g} m", sb[h], op[h], fine[h], an[h], d,
                         f"{TIME_TOL * 100:.0f}%" if h in CHECKED else "(printed)"))
            if h in CHECKED and (sb[h] is None or op[h] is None or abs(sb[h] / op[h] - 1) > TIME_TOL):
                failures.append(f"{lab} front reaches z = {h} m: sbrm at {sb[h]} d, OPM at {op[h]} d "
                                f"(tolerance {TIME_TOL * 100:.0f}%)")
    print(od.table(["front reaches", f"sbrm d ({EDGE:g} m)", f"OPM d ({H / NZ_MATCHED:g} m)",
                    f"OPM d ({H / NZ:g} m)", "analytic d", "sbrm vs OPM", "tolerance"], rows))
    print(od.table(["day", "sbrm water front z", "OPM water front z", "sbrm oil front z", "OPM oil front z"],
                   [(sdays[k], spos[k][0], float(np.interp(sdays[k], days, [p[0] for p in opm_pos])),
                     spos[k][1], float(np.interp(sdays[k], days, [p[1] for p in opm_pos])))
                    for k in range(0, len(sdays), 10)]))
    od.finish(failures, "gravity_column")


if __name__ == "__main__":
    main()
