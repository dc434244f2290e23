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
