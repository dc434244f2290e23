"""The IMK plastic hinges of configs/moment-frame-collapse.toml, from the published regressions.

Run ``python configs/moment_frame_hinges.py``: it prints the ``[sections.column]`` and
``[hinge_laws.*]`` blocks of the campaign file, each number's source in a comment;
tests/test_moment_frame_hinges.py checks them against a hand evaluation of the equations and checks
that the campaign file holds what this prints.

The frame: one 6 m bay, three storeys of 3.5 m, W10x33 columns and W21x44 beams of A992 steel, 60 t
a floor on its two joints; the floor's leaning (gravity) columns carry 1200 kN a floor outside it.

Sources
-------
- Section geometry: AISC Shapes Database v15.0 (the values of the AISC Steel Construction Manual,
  Table 1-1), inches; ``h/tw`` and ``bf/2tf`` are the database's tabulated ratios
  (``h = d - 2 k_des``), which the regressions were fitted with.
- Expected yield strength: AISC 341-16 Table A3.1, A992: ``Ry Fy = 1.1 x 345 MPa = 379.5 MPa``.
- Beams (W21x44): Lignos, D. G. and Krawinkler, H. (2011). "Deterioration modeling of steel
  components in support of collapse prediction of steel moment frames under earthquake loading",
  J. Struct. Eng. 137(11): 1291-1302, the "other-than-RBS" equations; W21x44 has d = 20.7 in < 21 in
  (533 mm), so the shallow-beam set applies (theta_p 0.0865..., theta_pc 5.63..., Lambda 495...; the
  d >= 21 in set is 0.318..., 7.50..., 536...). Their conventions: M_y = 1.17 M_p,exp (the effective
  yield moment of other-than-RBS beams), M_c/M_y = 1.11, M_r/M_y = 0.4, theta_u = 0.2 rad, c = 1,
  D = 1 (as implemented by Elkady's FM-2D ``Spring_IMK.tcl``, a coauthor of the column paper).
- Columns (W10x33): Lignos, D. G., Hartloper, A. R., Elkady, A., Deierlein, G. G. and Hamburger, R.
  (2019). "Proposed updates to the ASCE 41 nonlinear modeling parameters for wide-flange steel
  columns in support of performance-based seismic engineering", J. Struct. Eng. 145(9): 04019083,
  the monotonic backbone with the gravity axial load ratio P_g/P_y. Why not the beam equations: they
  were fitted to beams (P = 0) and have no axial load term, while these columns carry 0.13-0.38 P_y
  (the base storey's theta_p is (1 - P_g/P_y)^1.6 = 0.47 of the P = 0 value, its Lambda 0.3 of it, its
  strength 9/8 (1 - P_g/P_y) = 0.70 of 1.15 M_p).
- Hinge stiffness: Ibarra, L. F. and Krawinkler, H. (2005). "Global collapse of frame structures
  under seismic excitations", PEER 2005/06 (Appendix B): a member with springs at both ends, the
  springs n = 10 times stiffer than the member, ``K_s = n 6 E I_mod / L``, the member's I raised to
  ``I_mod = (n + 1)/n I`` so that member and springs in series keep the member's own 6EI/L in double
  curvature (the frame keeps its elastic periods). The published theta_p, theta_pc are rotations of
  the member (spring + elastic member); the spring's own are (IMKBilin's Up, Upc, the same
  correction as FM-2D's): ``theta_p,s = theta_p - (M_c - M_y)/k_m`` (the member's elastic share of
  the hardening), ``theta_pc,s = theta_pc + M_c/k_m`` (the member unloads elastically while the
  spring softens), with ``k_m = 6 E I_mod / L``; theta_u is left as published (its elastic share
  M/k_m < 0.003 rad of 0.15-0.2 rad). The consequence of n: the spring carries 1/(n + 1) = 9 % of a
  member end's elastic rotation, and a hinge's elastic rotation theta_y,s = M_y/K_s is small
  (7e-4-9e-4 rad), so seisframe's ``hinge_rotation`` (theta - M/K) is essentially the plastic rotation.
- Deterioration: the published Lambda is E_t/M_y (rad; OpenSees IMKBilin's LamdaS); seisframe's
  ``deterioration`` is in units of M_y theta_y with theta_y = M_y/K_s: Lambda / theta_y,s.

Where the hinges are: the frame is weak-column strong-beam. A W21x44 beam yields at 1.17 x 593 =
694 kN m; the columns at a joint cap at 195 + 245 = 440 kN m (floor 1), 245 + 289 = 534 kN m (floor
2), 289 kN m (roof), so by the joint's equilibrium (the beam's end moment is the sum of the columns')
the beams never yield: every column end gets a hinge (a law per storey: each storey's columns carry
their own axial load ratio), the beams none (seisframe needs one member at a joint without a hinge:
the beams are that member). The beam law is printed too, for a frame with stronger columns.
"""
from __future__ import annotations

__all__ = ["INCH", "SHAPES", "E", "FY", "RY", "FY_EXPECTED", "N", "STOREY", "BAY", "FLOOR_MASS", "GRAVITY",
           "RHO", "axial_load_ratios", "lignos_krawinkler_2011", "lignos_2019_column", "spring", "hinge_laws",
           "modified_inertia", "toml_blocks"]

INCH = 0.0254
"""m."""

SHAPES = {
    # AISC Shapes Database v15.0, inches (in^2, in^3, in^4): d, tw, bf, tf, k_des, h/tw, bf/2tf, A, Ix, Zx, ry
    "W10X33": dict(d=9.73, tw=0.290, bf=7.96, tf=0.435, k_des=0.935, h_tw=27.1, bf_2tf=9.15, A=9.71, Ix=171.0,
                   Zx=38.8, ry=1.94),
    "W21X44": dict(d=20.7, tw=0.350, bf=6.50, tf=0.450, k_des=0.950, h_tw=53.6, bf_2tf=7.22, A=13.0, Ix=843.0,
                   Zx=95.4, ry=1.26),
}
"""The frame's W sections as tabulated, inches."""

E = 2.0e11
"""Young's modulus of the campaign file's sections, Pa."""
FY = 345e6
"""A992 nominal yield strength, Pa."""
RY = 1.1
"""A992's ratio of expected to nominal yield strength (AISC 341-16 Table A3.1)."""
FY_EXPECTED = RY * FY
N = 10.0
"""Ibarra & Krawinkler's stiffness factor: springs n times the modified member's 6EI/L."""
STOREY, BAY = 3.5, 6.0
"""m."""
FLOOR_MASS = 60_000.0
"""kg a floor, on the frame's two joints."""
GRAVITY = 9.81
RHO = 7850.0
"""kg/m^3 of the members."""

def _si(shape):
    """A shape's values in m, m^2, m^3, m^4 (ratios unchanged)."""
    s = SHAPES[shape]
    return dict(d=s["d"] * INCH, A=s["A"] * INCH ** 2, I=s["Ix"] * INCH ** 4, Z=s["Zx"] * INCH ** 3,
                ry=s["ry"] * INCH, h_tw=s["h_tw"], bf_2tf=s["bf_2tf"])


def axial_load_ratios():
    """P_g / P_y of each storey's columns under gravity (bottom of the storey), by statics.

    Each column carries half its floors' masses' weight, the half beams' and its own column line's
    weight above that level (the leaning columns carry their 1200 kN a floor themselves).

    Returns
    -------
    list of float
        Storeys 1 to 3, with ``P_y = A Ry Fy``.
    """
    column, beam = _si("W10X33"), _si("W21X44")
    floor = FLOOR_MASS / 2 * GRAVITY + RHO * beam["A"] * GRAVITY * BAY / 2  # N a joint
    squash = column["A"] * FY_EXPECTED
    out = []
    for storey in (1, 2, 3):
        floors = 4 - storey  # floors above the storey's bottom
        own = RHO * column["A"] * GRAVITY * STOREY * floors
        out.append((floors * floor + own) / squash)
    return out


def lignos_krawinkler_2011(shape, shear_span, unbraced, fy=FY_EXPECTED):
    """Lignos & Krawinkler (2011), other-than-RBS beams: theta_p, theta_pc (rad), Lambda (E_t/M_y, rad).

    Parameters
    ----------
    shape : str
        A key of `SHAPES`.
    shear_span : float
        L, the distance from the hinge to the point of inflection, m.
    unbraced : float
        L_b, the unbraced length, m (only the d >= 21 in equations read it).
    fy : float
        Yield strength, Pa (their Fy/355 in MPa).
    """
    s = _si(shape)
    h_tw, bf_2tf, d_mm, fy_ratio = s["h_tw"], s["bf_2tf"], s["d"] * 1000.0, fy / 355e6
    depth = d_mm / 533.0
    if SHAPES[shape]["d"] < 21.0:  # LK (2011) eq. for d < 21 in
        theta_p = 0.0865 * h_tw ** -0.365 * bf_2tf ** -0.140 * (shear_span / s["d"]) ** 0.340 \
            * depth ** -0.721 * fy_ratio ** -0.230
        theta_pc = 5.63 * h_tw ** -0.565 * bf_2tf ** -0.800 * depth ** -0.280 * fy_ratio ** -0.430
        lam = 495.0 * h_tw ** -1.34 * bf_2tf ** -0.595 * fy_ratio ** -0.360
    else:  # d >= 21 in
        lb_ry = unbraced / s["ry"]
        theta_p = 0.318 * h_tw ** -0.550 * bf_2tf ** -0.345 * lb_ry ** -0.0230 * (shear_span / s["d"]) ** 0.090 \
            * depth ** -0.330 * fy_ratio ** -0.130
        theta_pc = 7.50 * h_tw ** -0.610 * bf_2tf ** -0.710 * lb_ry ** -0.110 * depth ** -0.161 * fy_ratio ** -0.320
        lam = 536.0 * h_tw ** -1.26 * bf_2tf ** -0.525 * lb_ry ** -0.130 * fy_ratio ** -0.291
    plastic = s["Z"] * fy
    return dict(yield_moment=1.17 * plastic, capping=1.11, theta_p=theta_p, theta_pc=theta_pc, theta_u=0.2,
                residual=0.4, deterioration=lam)


def lignos_2019_column(shape, unbraced, axial_ratio, fy=FY_EXPECTED):
    """Lignos et al. (2019), wide-flange columns, monotonic backbone at the gravity axial load ratio.

    Parameters
    ----------
    shape : str
        A key of `SHAPES`.
    unbraced : float
        L_b, m (the storey height).
    axial_ratio : float
        P_g / P_y.
    fy : float
        Expected yield strength, Pa.

    Returns
    -------
    dict
        yield_moment (M_y*, N m), capping (M_max/M_y*), theta_p, theta_pc, theta_u (rad), residual
        (M_r/M_y*), deterioration (Lambda, E_t/M_y, rad).
    """
    s = _si(shape)
    h_tw, lb_ry, kept = s["h_tw"], unbraced / s["ry"], 1.0 - axial_ratio
    plastic = s["Z"] * fy
    if axial_ratio <= 0.2:
        yield_moment = 1.15 * plastic * (1.0 - axial_ratio / 2.0)
    else:
        yield_moment = 1.15 * plastic * 9.0 / 8.0 * kept
    capping = min(max(12.5 * h_tw ** -0.2 * lb_ry ** -0.4 * kept ** 0.4, 1.0), 1.3)
    theta_p = min(294.0 * h_tw ** -1.7 * lb_ry ** -0.7 * kept ** 1.6, 0.20)
    theta_pc = min(90.0 * h_tw ** -0.8 * lb_ry ** -0.8 * kept ** 2.5, 0.30)
    if axial_ratio <= 0.35:
        lam = 25500.0 * h_tw ** -2.14 * lb_ry ** -0.53 * kept ** 4.92
    else:
        lam = 268000.0 * h_tw ** -2.30 * lb_ry ** -1.30 * kept ** 1.19
    return dict(yield_moment=yield_moment, capping=capping, theta_p=theta_p, theta_pc=theta_pc, theta_u=0.15,
                residual=0.5 - 0.4 * axial_ratio, deterioration=min(lam, 3.0))


def modified_inertia(shape, n=N):
    """I_mod = (n + 1)/n I of a member with springs at both ends, m^4."""
    return (n + 1.0) / n * _si(shape)["I"]


def spring(backbone, shape, length, n=N):
    """The keys of seisframe's ``imk`` law for a member backbone: the spring of Ibarra & Krawinkler.

    Parameters
    ----------
    backbone : dict
        From `lignos_krawinkler_2011` or `lignos_2019_column`: the member's.
    shape : str
        Its section.
    length : float
        The member's length, m.
    n : float
        The stiffness factor.

    Returns
    -------
    dict
        ``[hinge_laws.NAME]`` keys, SI.
    """
    member = 6.0 * E * modified_inertia(shape, n) / length  # k_m, N m/rad
    stiffness = n * member
    my, mc = backbone["yield_moment"], backbone["capping"] * backbone["yield_moment"]
    theta_y = my / stiffness
    return dict(law="imk", yield_moment=my, stiffness=stiffness, capping=backbone["capping"],
                theta_p=backbone["theta_p"] - (mc - my) / member, theta_pc=backbone["theta_pc"] + mc / member,
                theta_u=backbone["theta_u"], residual=backbone["residual"],
                deterioration=backbone["deterioration"] / theta_y)


def hinge_laws():
    """The campaign file's hinge laws, name -> (keys, the member backbone they come from, its source)."""
    out = {}
    for storey, ratio in enumerate(axial_load_ratios(), start=1):
        backbone = lignos_2019_column("W10X33", STOREY, ratio)
        out[f"column-{storey}"] = (spring(backbone, "W10X33", STOREY), backbone,
                                   f"W10x33 columns of storey {storey}, P_g/P_y = {ratio:.4f}: Lignos et al. (2019)")
    backbone = lignos_krawinkler_2011("W21X44", BAY / 2, BAY / 2)
    out["beam"] = (spring(backbone, "W21X44", BAY), backbone,
                   "W21x44 beams, d < 21 in: Lignos & Krawinkler (2011), other-than-RBS; unused: they cannot yield")
    return out


def _number(x):
    return f"{x:.6g}"


def toml_blocks() -> str:
    """The TOML text: ``[sections.column]`` (I modified) and the ``[hinge_laws.*]`` blocks."""
    column = _si("W10X33")
    lines = [
        "[sections.column]            # W10x33 (AISC: A = 9.71 in^2, Ix = 171 in^4), I x (n + 1)/n = 1.1: the",
        "E = 2.0e11                   # springs (n = 10) at both ends keep the member's 6EI/L (Ibarra & Krawinkler 2005)",
        f"A = {_number(column['A'])}",
        f"I = {_number(modified_inertia('W10X33'))}",
        "rho = 7850.0",
        "",
    ]
    for name, (keys, backbone, source) in hinge_laws().items():
        lines.append(f"[hinge_laws.{name}]   # {source}")
        lines.append('law = "imk"')
        comment = {
            "yield_moment": "N m: M_y = " + ("1.17 Zx Ry Fy" if name == "beam" else
                                             "1.15 Zx Ry Fy (1 - P/2P_y) or 9/8 (1 - P/P_y)"),
            "stiffness": "N m/rad: n 6 E I_mod / L, n = 10",
            "capping": "M_c / M_y" + (" (LK 2011: 1.11)" if name == "beam" else " = 12.5 (h/tw)^-0.2 (Lb/ry)^-0.4 "
                                                                               "(1-P/P_y)^0.4, in [1, 1.3]"),
            "theta_p": f"rad: the member's {backbone['theta_p']:.5g} less (M_c - M_y)/k_m",
            "theta_pc": f"rad: the member's {backbone['theta_pc']:.5g} plus M_c/k_m",
            "theta_u": "rad, as published",
            "residual": "M_r / M_y" + (" (LK 2011: 0.4)" if name == "beam" else " = 0.5 - 0.4 P/P_y"),
            "deterioration": f"Lambda = {backbone['deterioration']:.5g} rad (E_t/M_y) / theta_y,s: in M_y theta_y",
        }
        for key in ("yield_moment", "stiffness", "capping", "theta_p", "theta_pc", "theta_u", "residual",
                    "deterioration"):
            lines.append(f"{key} = {_number(keys[key])}".ljust(30) + f"# {comment[key]}")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    ratios = axial_load_ratios()
    print("# configs/moment_frame_hinges.py: P_g/P_y of storeys 1-3 = " + ", ".join(f"{r:.4f}" for r in ratios)
          + f"; P_y = A Ry Fy = {_si('W10X33')['A'] * FY_EXPECTED / 1e3:.1f} kN; M_p,exp(W10x33) = "
          f"{_si('W10X33')['Z'] * FY_EXPECTED / 1e3:.1f} kN m, M_p,exp(W21x44) = "
          f"{_si('W21X44')['Z'] * FY_EXPECTED / 1e3:.1f} kN m")
    print(toml_blocks())
