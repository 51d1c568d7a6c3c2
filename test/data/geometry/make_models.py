#!/usr/bin/env python3
"""Writes the models of the geometric-bound tests (test/apps/geometry_test.py), whose truth is
analytic: wedge_*.yaml, a planar wedge of angle theta between two horizon patches along the curve J,
and parallel_20um.yaml, two surfaces parallel 20 micrometres apart over a square, far apart elsewhere.
Run from this folder: python3 make_models.py (the files are committed)."""
import math

BOX = "box: {x: [0, 1000], y: [0, 500], z: [0, 600]}\n"


def line(name, a, b):
    return f"  - {{name: {name}, degree: 1, control_points: [{list(a)}, {list(b)}]}}\n"


def flat(prefix, z, x0=0, x1=1000):
    """The four curves of a flat patch at height z over x in [x0, x1], y in [0, 500]."""
    return (line(f"{prefix}_s", (x0, 0, z), (x1, 0, z)) + line(f"{prefix}_n", (x0, 500, z), (x1, 500, z)) +
            line(f"{prefix}_w", (x0, 0, z), (x0, 500, z)) + line(f"{prefix}_e", (x1, 0, z), (x1, 500, z)))


def wedge(theta_deg, stem):
    zt = 300 + 500 * math.tan(math.radians(theta_deg))
    text = (f"# A planar wedge of {theta_deg} degrees (written by make_models.py): the horizon z = 300 in two\n"
            f"# patches, west and east of the curve J (x = 500, z = 300), and the patch W rising from J to\n"
            f"# z = 300 + 500 tan(theta) = {zt!r} at x = 1000. The region 'wedge' between h_east and W has\n"
            f"# the angle theta along J, the smallest wedge of the model: the bound of the smallest dihedral.\n")
    text += f"name: {stem}\n" + BOX + "mesh: {target_edge_length: 50}\ncurves:\n"
    text += flat("b", 0) + flat("t", 600)
    text += line("hw_s", (0, 0, 300), (500, 0, 300)) + line("hw_n", (0, 500, 300), (500, 500, 300))
    text += line("hw_w", (0, 0, 300), (0, 500, 300)) + line("J", (500, 0, 300), (500, 500, 300))
    text += line("he_s", (500, 0, 300), (1000, 0, 300)) + line("he_n", (500, 500, 300), (1000, 500, 300))
    text += line("he_e", (1000, 0, 300), (1000, 500, 300))
    text += line("w_s", (500, 0, 300), (1000, 0, zt)) + line("w_n", (500, 500, 300), (1000, 500, zt))
    text += line("w_e", (1000, 0, zt), (1000, 500, zt))
    text += """patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e]}
  - {name: h_west, role: horizon, curves: [hw_s, hw_n, hw_w, J]}
  - {name: h_east, role: horizon, curves: [he_s, he_n, J, he_e]}
  - {name: W, role: horizon, curves: [w_s, w_n, J, w_e]}
regions:
  - {name: below, seed: [250, 250, 150]}
  - {name: above, seed: [250, 250, 450]}
"""
    text += f"  - {{name: wedge, seed: [950, 250, {300 + 0.5 * (zt - 300) * 450 / 500!r}]}}\n"
    with open(f"{stem}.yaml", "w") as f:
        f.write(text)


def parallel():
    # The upper surface's boundary curves: z = 400 at the box corners, 350.00001 over the middle fifth
    # (polylines, degree 1). Its Coons patch is z = f(u) + f(v) - 400: 300.00002 over the square
    # x in [400, 600], y in [200, 300], planar pieces elsewhere, rising to 400 at the corners.
    lo, hi = 350.00001, 400
    def poly(name, pts):
        cps = ", ".join(str(list(p)) for p in pts)
        return f"  - {{name: {name}, degree: 1, knots: [0, 0, 0.4, 0.6, 1, 1], control_points: [{cps}]}}\n"
    text = ("# Two surfaces 20 micrometres apart without meeting (written by make_models.py): the flat\n"
            "# horizon 'lower' at z = 300 and the surface 'upper', z = f(u) + f(v) - 400 with f = 400 at the box\n"
            "# corners and 350.00001 over the middle fifth of each side: upper is flat at z = 300.00002 over the\n"
            "# square x in [400, 600], y in [200, 300], parallel to lower there, and rises to 400 elsewhere.\n"
            "# lower's grid has no point under that square, so no two points are within the tolerance.\n"
            "# sbrm check must report near_contact between lower and upper: gap 2e-5 m, over the square.\n")
    text += "name: parallel_20um\n" + BOX + "mesh: {target_edge_length: 50, curve_sampling: parameter}\ncurves:\n"
    text += flat("b", 0) + flat("t", 600) + flat("l", 300)
    text += poly("u_s", [(0, 0, hi), (400, 0, lo), (600, 0, lo), (1000, 0, hi)])
    text += poly("u_n", [(0, 500, hi), (400, 500, lo), (600, 500, lo), (1000, 500, hi)])
    text += poly("u_w", [(0, 0, hi), (0, 200, lo), (0, 300, lo), (0, 500, hi)])
    text += poly("u_e", [(1000, 0, hi), (1000, 200, lo), (1000, 300, lo), (1000, 500, hi)])
    text += """patches:
  - {name: bottom, role: bottom, curves: [b_s, b_n, b_w, b_e], grid: [4, 4]}
  - {name: top, role: top, curves: [t_s, t_n, t_w, t_e], grid: [4, 4]}
  - {name: lower, role: horizon, curves: [l_s, l_n, l_w, l_e], grid: [4, 4]}
  - {name: upper, role: horizon, curves: [u_s, u_n, u_w, u_e], grid: [11, 11]}
regions:
  - {name: below, seed: [100, 100, 150]}
  - {name: between, seed: [100, 100, 320]}
  - {name: above, seed: [500, 250, 500]}
"""
    with open("parallel_20um.yaml", "w") as f:
        f.write(text)


for theta, stem in ((5, "wedge_5deg"), (2, "wedge_2deg"), (0.5, "wedge_0_5deg")):
    wedge(theta, stem)
parallel()
