"""Values of the right type that no real frame or record has: a warning naming the value and the slip.

A campaign file can be valid and still wrong by a unit: E in MPa, coordinates in mm, a damping ratio
in percent, a record in cm/s^2 read as g. Such a file runs, and its results look like results. These
checks flag what is outside the range of real structures and ground motions, with the likely slip; they
warn (`ImplausibleValueWarning`), they never refuse: a deliberate choice (a rigid link, mass smeared
into the density) stays possible. The bounds, SI:

=========================  =====================  ==================================================
value                      warned outside         why
=========================  =====================  ==================================================
``sections.*.E``           1e7 .. 1e13 Pa         timber ~1e10, concrete ~3e10, steel 2.1e11, diamond
                                                  ~1.1e12 Pa; any of them in MPa or GPa is < 1e7
``sections.*.rho``         1 .. 1e5 kg/m^3        structural foams >= 30, osmium 2.26e4 kg/m^3; t/mm^3
                                                  (N-mm-s units) or kg/cm^3 give < 1
section √(I/A) = r         r <= L, L/r <= 2000    a member's length L against its radius of gyration:
                                                  frame members have L/r ~ 10-300 (design limits 200
                                                  in compression, 300 in tension); A or I in mm or cm
                                                  units moves r by 10-1000x
frame extent               <= 1000 m              the tallest building is 828 m: coordinates in mm?
``frame.gravity``          0, or 9.7 .. 9.9 m/s^2 Earth's 9.78-9.83 m/s^2; cm/s^2, ft/s^2 or g are not
``damping.zeta``           <= 0.3                 structures 0.5-10 %, added dampers up to ~30 %: a
                                                  percentage (0.5 for 0.5 %)?
``scale.pga``              <= 30 m/s^2 (3 g)      see the record PGA below: a target in gal?
``scale.sa``               <= 100 m/s^2 (10 g)    IDA targets reach a few g: a target in gal?
record PGA (file units)    0.01 .. 30 m/s^2       no horizontal record has exceeded ~2.7 g (K-NET
                                                  MYG004, Tohoku 2011; 3.9 g vertical at IWTH25,
                                                  Iwate-Miyagi 2008); below 1 gal (0.001 g) a motion
                                                  is of no structural interest: gal read as g gives
                                                  x981, m/s^2 read as g x9.8, g read as gal /981
record step                <= 0.1 s               accelerographs sample at 50-200 Hz: a time column
                                                  in ms?
``scale.target`` Sa        <= 100 m/s^2 (10 g)    as ``scale.sa``: a target in gal read as m/s^2?
``scale.target`` periods   cover the scaling      a target that stops short of the period the scale
                           period and T1          levels are read at says nothing there: periods
                                                  in ms, or a prototype's target given at model
                                                  time (its periods are multiplied by [scale] time)?
hinge ``stiffness``        >= 6EI/L of each       a hinge is a spring in series with its member:
                           member using it        below the member's 6EI/L the hinge, not the
                                                  member, sets the elastic flexibility (practice:
                                                  n 6EI/L, n >= 10): N m/rad given in kN m/rad?
hinge ``yield_moment``     M_y L/(6EI) in         the member's yield rotation: steel members have
                           5e-4 .. 0.1 rad        (F_y/E) x 0.37 L/d ~ 0.002-0.05 rad (Lignos &
                                                  Krawinkler 2011's theta_y); kN m or N mm give
                                                  x1e-3 or x1e3
hinge ``theta_p``,         <= 0.5 rad             steel members: theta_p 0.01-0.2, theta_pc
``theta_pc``                                      0.05-0.3 rad (Lignos & Krawinkler 2011, Lignos
                                                  et al. 2019): in percent or degrees?
hinge ``theta_u``          <= 1 rad, and above    theta_u is the total rotation (IMKBilin's Uu):
                           theta_y + theta_p      below the capping point's, the hinge fails
                                                  before it caps: the rotation past capping given?
hinge ``capping``          <= 2 (also from        M_c / M_y is 1.0-1.3 for steel members: the
                           ``hardening``)         capping moment in N m, or a hardening ratio of
                                                  the member (its 6EI/L) given for the n-times-
                                                  stiffer spring?
hinge ``deterioration``    >= 10                  in units of M_y theta_y (theta_y = M_y / K):
                                                  Lignos & Krawinkler's Lambda (IMKBilin's
                                                  LamdaS) is E_t / M_y in rad, 0.1-5: copied
                                                  without dividing by theta_y?
=========================  =====================  ==================================================

The record checks are made where the record is read (`seisframe.records.read_record`, bounds
`PLAUSIBLE_PGA` and `PLAUSIBLE_MAX_STEP` there), the target's periods where the variants' periods
are known (`target_coverage`, called by ``seisframe run`` and ``check``), the others (the target's Sa
too, `implausible_target`) when a campaign file is loaded (`load_campaign`), once per value over the
variants.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from .._errors import SeisframeWarning

__all__ = ["ImplausibleValueWarning", "warn_implausible", "implausible_values", "target_coverage", "implausible_target",
           "BOUNDS"]


class ImplausibleValueWarning(SeisframeWarning):
    """A value of the right type outside the range of real frames or records: likely a unit slip."""


BOUNDS = {
    "E": (1e7, 1e13),  # Pa
    "rho": (1.0, 1e5),  # kg/m^3
    "slenderness": 2000.0,  # largest L/r
    "extent": 1000.0,  # m
    "gravity": (9.7, 9.9),  # m/s^2
    "zeta": 0.3,
    "pga_target": 30.0,  # m/s^2
    "sa_target": 100.0,  # m/s^2
    "hinge_stiffness": 1.0,  # least K / (6EI/L) of a member a hinge law is used by
    "yield_rotation": (5e-4, 0.1),  # rad: M_y L / (6EI) of those members
    "rotation": 0.5,  # rad: theta_p, theta_pc
    "ultimate_rotation": 1.0,  # rad: theta_u
    "capping": 2.0,  # M_c / M_y
    "deterioration": 10.0,  # Lambda, in units of M_y theta_y
}
"""The bounds of the module's table checked on the campaign file, SI (the records' are in `seisframe.records`)."""


def warn_implausible(message: str, source) -> None:
    """Issue one `ImplausibleValueWarning`, printed on one line: ``SOURCE:0: ImplausibleValueWarning: ...``.

    Parameters
    ----------
    message : str
        One line naming the value (its key or record) and the likely slip.
    source : str or os.PathLike
        The file the value comes from (the campaign or the record file).
    """
    # line 0: there is no source line to print under the message, so it stays one line
    warnings.warn_explicit(message, ImplausibleValueWarning, filename=str(source), lineno=0, module="seisframe")


def _section_messages(name, section, lengths):
    out = []
    low, high = BOUNDS["E"]
    if section.E < low:
        out.append(f"sections.{name}.E = {section.E:.4g} Pa is below {low:.0e} Pa, softer than any structural "
                   "material (timber ~1e10, concrete ~3e10, steel 2.1e11 Pa): given in MPa (N/mm^2) or GPa?")
    elif section.E > high:
        out.append(f"sections.{name}.E = {section.E:.4g} Pa is above {high:.0e} Pa, stiffer than any material "
                   "(diamond ~1.1e12 Pa): a slip in the exponent, or a rigid member on purpose?")
    low, high = BOUNDS["rho"]
    if section.rho < low:
        out.append(f"sections.{name}.rho = {section.rho:.4g} kg/m^3 is below {low:g} kg/m^3, lighter than any "
                   "structural material (foams >= 30 kg/m^3): given in t/mm^3 or kg/cm^3?")
    elif section.rho > high:
        out.append(f"sections.{name}.rho = {section.rho:.4g} kg/m^3 is above {high:.0e} kg/m^3, 4x the densest "
                   "metal (osmium 2.26e4 kg/m^3): a unit slip (g/m^3?), or mass smeared into rho on purpose?")
    if lengths:
        r = math.sqrt(section.I / section.A)
        shortest, longest = min(lengths), max(lengths)
        if r > shortest[0]:
            out.append(f"sections.{name}: its radius of gyration sqrt(I/A) = {r:.4g} m exceeds the {shortest[0]:.4g} m "
                       f"of member {shortest[1]} (frame members have L/r ~ 10-300): A and I in mm^2 and mm^4, "
                       "or I in cm^4?")
        elif longest[0] / r > BOUNDS["slenderness"]:
            out.append(f"sections.{name}: member {longest[1]} of {longest[0]:.4g} m has L/r = {longest[0] / r:.4g} "
                       f"(r = sqrt(I/A) = {r:.4g} m), above {BOUNDS['slenderness']:g}, more slender than a wire: "
                       "A in mm^2 or cm^2, or I in m^4 where A is in mm^2?")
    return out


def _hinge_users(campaign):
    """hinge law name -> [(member label, 6EI/L in N m/rad, L/(6EI) in 1/(N m))] of the members using it."""
    frame, users = campaign.frame, {name: [] for name in campaign.hinge_laws}
    for m in frame.members:
        hinges = m.plastic_hinges
        laws = {getattr(hinges, end) for end in ("start", "end") if hinges and getattr(hinges, end)}
        (xa, ya), (xb, yb) = frame.nodes[m.start], frame.nodes[m.end]
        length, section = math.hypot(xb - xa, yb - ya), campaign.sections[m.section]
        if length > 0:
            stiffness = 6.0 * section.E * section.I / length
            for law in laws:
                users[law].append((f"{m.start}-{m.end}", stiffness))
    return users


def _shown(values):
    """A (positive, negative) pair as one number when both agree."""
    return f"{values[0]:.4g}" if values[0] == values[1] else f"[{values[0]:.4g}, {values[1]:.4g}]"


_STEEL = "Lignos & Krawinkler 2011, Lignos et al. 2019"


def _member_messages(key, law, users):
    """A hinge law against the members using it: its stiffness and yield moment, (label, 6EI/L) each."""
    out = []
    label, member = max(users, key=lambda u: u[1])
    if law.stiffness < BOUNDS["hinge_stiffness"] * member:
        out.append(f"{key}.stiffness = {law.stiffness:.4g} N m/rad is below 6EI/L = {member:.4g} N m/rad of member "
                   f"{label} ({law.stiffness / member:.2g} x): in series with it the hinge, not the member, sets the "
                   "elastic flexibility (practice: n 6EI/L with n >= 10): given in kN m/rad, or a soft hinge on "
                   "purpose?")
    low, high = BOUNDS["yield_rotation"]
    rotations = [(m / k, label, m) for label, k in users for m in law.yield_moment]
    least, most = min(rotations), max(rotations)
    if least[0] < low:
        out.append(_yield_message(key, *least, f"below {low:g}", "kN m"))
    elif most[0] > high:
        out.append(_yield_message(key, *most, f"above {high:g}", "N mm"))
    return out


def _yield_message(key, rotation, label, moment, beyond, slip):
    return (f"{key}.yield_moment = {moment:.4g} N m gives member {label} a yield rotation M_y L/(6EI) = {rotation:.3g} "
            f"rad, {beyond} rad (steel members: (F_y/E) 0.37 L/d, 0.002-0.05 rad): given in {slip}?")


def _rotation_messages(key, law):
    """An imk law's rotations: in degrees or percent, or an ultimate rotation short of the capping point."""
    out = []
    for rotation in ("theta_p", "theta_pc", "theta_u"):
        values = getattr(law, rotation)
        bound = BOUNDS["ultimate_rotation" if rotation == "theta_u" else "rotation"]
        if values is not None and max(values) > bound:
            out.append(f"{key}.{rotation} = {_shown(values)} rad is above {bound:g} rad ({math.degrees(bound):.3g} "
                       "degrees; steel members: theta_p 0.01-0.2, theta_pc 0.05-0.3, theta_u 0.15-0.4 rad): in percent "
                       "or degrees?")
    if law.theta_u is not None:
        capped = tuple(ty + tp for ty, tp in zip(law.yield_rotation, law.theta_p))
        if any(tu < c for tu, c in zip(law.theta_u, capped)):
            out.append(f"{key}.theta_u = {_shown(law.theta_u)} rad is below the capping rotation theta_y + theta_p = "
                       f"{_shown(capped)} rad: the hinge loses its moment before it caps; theta_u is the total "
                       "rotation (IMKBilin's Uu): the rotation past the capping point given?")
    return out


def _capping_messages(key, law):
    """An imk law whose M_c / M_y (given, or from its hardening) no steel member has."""
    capping = law.capping_ratio
    if max(capping) <= BOUNDS["capping"]:
        return []
    if law.capping is not None:
        given, slip = f"capping = {_shown(capping)}", "the capping moment in N m?"
    else:
        given = (f"hardening = {law.hardening:g} gives M_c / M_y = 1 + hardening K theta_p / M_y = {_shown(capping)}, "
                 "which")
        slip = "a hardening ratio of the member (its 6EI/L) given for the stiffer spring?"
    return [f"{key}.{given} is above {BOUNDS['capping']:g} (M_c / M_y of steel members: 1.0-1.3, {_STEEL}): {slip}"]


def _deterioration_messages(key, law):
    """An imk law whose reference energy is a few yield cycles': Lignos & Krawinkler's Lambda in rad?"""
    if law.deterioration is None or min(law.deterioration) >= BOUNDS["deterioration"]:
        return []
    theta_y, least = law.yield_rotation[0], min(law.deterioration)
    return [f"{key}.deterioration = {least:.4g} is in units of M_y theta_y (theta_y = M_y / K = {theta_y:.3g} rad), "
            f"below {BOUNDS['deterioration']:g}: the hinge fails within a few yield cycles; Lignos & Krawinkler's "
            f"Lambda (IMKBilin's LamdaS) is E_t / M_y in rad: copied without dividing by theta_y ({least:.4g} rad is "
            f"{least / theta_y:.4g} here)?"]


def _hinge_law_messages(name, law, users):
    """The implausible values of one hinge law (a `seisframe.hinges.HingeLaw`), with its members'."""
    key = f"hinge_laws.{name}"
    out = _member_messages(key, law, users) if users else []
    if law.law == "imk":
        out += _rotation_messages(key, law) + _capping_messages(key, law) + _deterioration_messages(key, law)
    return out


def _hinge_messages(campaign):
    """The implausible values of every hinge law of one campaign (one variant)."""
    users = _hinge_users(campaign)
    out = []
    for name, spec in campaign.hinge_laws.items():
        out += _hinge_law_messages(name, spec.hinge_law(), users[name])
    return out


def implausible_values(campaign) -> list:
    """The implausible values of one validated campaign (one variant), one message each.

    Parameters
    ----------
    campaign : Campaign
        A validated campaign (or one of its variants).

    Returns
    -------
    list of str
        One line per value outside `BOUNDS`, naming its key, its value and the likely slip; empty when
        everything is in range. The record checks are not here (see `seisframe.records.read_record`).
    """
    frame = campaign.frame
    out = []
    lengths = {name: [] for name in campaign.sections}
    for m in frame.members:
        (xa, ya), (xb, yb) = frame.nodes[m.start], frame.nodes[m.end]
        length = math.hypot(xb - xa, yb - ya)
        if length > 0:  # a zero-length member is refused when the frame is meshed
            lengths[m.section].append((length, f"{m.start}-{m.end}"))
    for name, section in campaign.sections.items():
        out += _section_messages(name, section, lengths[name])
    xy = np.array(list(frame.nodes.values()), dtype=float).reshape(-1, 2)
    extent = float(np.ptp(xy, axis=0).max()) if len(xy) else 0.0
    if extent > BOUNDS["extent"]:
        out.append(f"frame.nodes: the frame spans {extent:.4g} m, above {BOUNDS['extent']:g} m (the tallest building "
                   "is 828 m): coordinates in mm?")
    low, high = BOUNDS["gravity"]
    if frame.gravity != 0 and not low <= frame.gravity <= high:
        out.append(f"frame.gravity = {frame.gravity:g} m/s^2 is not Earth's (9.78-9.83 m/s^2, or 0 to switch it off): "
                   "given in cm/s^2, ft/s^2 or g?")
    damping = campaign.damping
    if damping is not None and damping.zeta is not None:
        for i, z in enumerate(damping.zeta):
            if z > BOUNDS["zeta"]:
                out.append(f"damping.zeta[{i}] = {z:g} is above {BOUNDS['zeta']:g}: structures have 0.005-0.1, added "
                           f"dampers up to ~0.3: a percentage ({z:g} % is {z / 100:g})?")
    out += _hinge_messages(campaign)
    scale = campaign.scale
    for kind, bound in (("pga", BOUNDS["pga_target"]), ("sa", BOUNDS["sa_target"])):
        for i, v in enumerate(getattr(scale, kind) or []):
            if v > bound:
                out.append(f"scale.{kind}[{i}] = {v:g} m/s^2 is above {bound:g} m/s^2 ({bound / 9.80665:.2g} g): "
                           f"given in gal (cm/s^2)? ({v:g} gal is {v / 100:g} m/s^2)")
    return out


def implausible_target(target) -> list:
    """A target spectrum whose Sa exceeds what a design spectrum has: a message, or none.

    Parameters
    ----------
    target : TargetSpectrum

    Returns
    -------
    list of str
    """
    peak, bound = float(target.sa.max()), BOUNDS["sa_target"]
    if peak <= bound:
        return []
    return [f"scale.target: {target.file.name} reaches Sa = {peak:.4g} m/s^2, above {bound:g} m/s^2 "
            f"({bound / 9.80665:.2g} g): its Sa column in gal (cm/s^2)? (set target_units = \"gal\")"]


def target_coverage(target, periods) -> list:
    """The periods a target spectrum does not cover: one message for each kind of period.

    Parameters
    ----------
    target : TargetSpectrum
        The campaign's target (periods already times ``[scale] time``).
    periods : dict of str to sequence of float
        What the periods are (``"the scaling period"``) and their values, s, one a variant; NaN and
        infinity are skipped.

    Returns
    -------
    list of str
        One line per kind with a period outside the target's, naming ``scale.target``, its file and
        range, the variants and their periods, and the likely slip.
    """
    out = []
    low, high = target.period[0], target.period[-1]
    timed = f" (the file's times [scale] time = {target.time_factor:g})" if target.time_factor != 1.0 else ""
    for what, values in periods.items():
        missed = [(i, t) for i, t in enumerate(values) if math.isfinite(t) and not target.covers(t)]
        if not missed:
            continue
        shown = ", ".join(f"{i}" for i, _ in missed[:6]) + (f" and {len(missed) - 6} more" if len(missed) > 6 else "")
        span = f"{missed[0][1]:.4g} s" if len(missed) == 1 else \
            f"{min(t for _, t in missed):.4g} to {max(t for _, t in missed):.4g} s"
        out.append(f"scale.target: {target.file.name} covers {low:.4g} to {high:.4g} s{timed}, not {what} of "
                   f"variant{'s' if len(missed) > 1 else ''} {shown} ({span}): it says nothing there; periods in ms, "
                   "or a target for another time scale?")
    return out
