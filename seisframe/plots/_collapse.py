"""``seisframe plot RESULT collapse``: the collapse fragility of an IDA with the FEMA P695 margin marked.

Drawn against Sa(T, 5 %): each record's collapse intensity (points, and their empirical distribution as
steps: the fraction of all the records collapsed at or below, a censored record never counted), P695's
lognormal (median Ŝ_CT, dispersion β_TOT, bold), the same shifted by the SSF (median SSF · Ŝ_CT: the
fragility the ACMR is the margin of), the records' own lognormal fit where it can be made, S_MT (a
vertical line) with the probability of collapse there, and the margin between S_MT and Ŝ_CT (CMR, ACMR
and the acceptable ACMR10% and ACMR20%, pass or fail). The margin is `seisframe.analysis.collapse_margin`'s,
from the same options as ``seisframe margin``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import analysis
from .._errors import SeisframeError
from ._figure import BOLD, new_figure
from ._units import shown

__all__ = ["CollapseData", "collapse_data", "plot_collapse"]

CURVE_POINTS = 400
"""Points of each drawn lognormal."""


@dataclass(frozen=True)
class CollapseData:
    """What the collapse plot draws.

    Attributes
    ----------
    margin : seisframe.analysis.CollapseMargin
    intensities : ndarray (record,)
        The records' collapse intensities, in ``margin.units`` (NaN: censored).
    smt_source : str
        Where S_MT comes from, in words.
    ductility_source : str
        Where μ_T comes from, in words.
    run : str
        The variant and damping in words.
    """

    margin: object
    intensities: np.ndarray
    smt_source: str
    ductility_source: str
    run: str


def _period(ds, options):
    """T: ``--period``, else the result's single scaling period."""
    if options.period is not None:
        return float(options.period)
    if "scale_period" in ds and np.unique(ds["scale_period"].values).size == 1:
        return float(np.unique(ds["scale_period"].values)[0])
    raise SeisframeError("--period: give T, s (P695: the code period Cu Ta); the result has no single scaling period")


def _ductility(options):
    """μ_T and where it comes from: ``--ductility``, else the ``--pushover`` result's (of ``--variant``
    where it has several variants)."""
    if options.ductility is not None and options.pushover is not None:
        raise SeisframeError("--ductility and --pushover: give one (μ_T, or the pushover result it is read from)")
    if options.ductility is not None:
        return float(options.ductility), "given"
    if options.pushover is None:
        raise SeisframeError("--ductility: give μ_T (P695 eq. 6-6), or --pushover FILE (a pushover result)")
    from ..store import open_result

    with open_result(Path(options.pushover)) as pushover:
        variant = None if pushover.sizes.get("variant", 1) == 1 else options.choice.variant
        mu, censored = analysis.pushover_ductility(pushover, variant)
    bound = " (a lower bound: the curve never drops to 0.8 V_max)" if censored else ""
    return mu, f"from {Path(options.pushover).name}{bound}"


def _smt(ds, options, period):
    """S_MT and where it comes from: ``--smt``, else the result's target spectrum at T."""
    if options.smt is not None:
        return float(options.smt), "S_MT given"
    if "target_spectrum" not in ds:
        raise SeisframeError("--smt: give S_MT, m/s^2 (the result has no target spectrum to read it from)")
    multiple = options.target_multiple
    return analysis.mce_demand(ds, period, multiple=multiple), f"S_MT = {multiple:g} × the target at T"


def collapse_data(ds, options):
    """The margin and the intensities the plot draws (see the module's docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        An IDA result (the adaptive IDA's ``collapse_intensity``, or a grid of Sa levels).
    options : PlotOptions
        Uses ``period``, ``ductility`` (or ``pushover``), ``smt`` (or the
        result's target times ``target_multiple``), ``sdc``, ``quality``, ``drift_limit`` and ``choice``
        (variant, damping).

    Returns
    -------
    CollapseData
    """
    choice = options.choice
    found = analysis.collapse_intensities(ds, drift_limit=options.drift_limit, variant=choice.variant,
                                          damping=choice.damping).load()
    period = _period(ds, options)
    ductility, ductility_source = _ductility(options)
    smt, smt_source = _smt(ds, options, period)
    margin = analysis.collapse_margin(found, smt, period=period, ductility=ductility, sdc=options.sdc,
                                      quality=options.quality)
    run = [f"variant {choice.variant}"] if choice.variant is not None else []
    if "damping" in found.coords and found["damping"].size == 1:
        run.append(f"damping {float(found['damping'].values.ravel()[0]):g}")
    return CollapseData(margin, np.asarray(found.values, dtype=float).ravel(), smt_source, ductility_source,
                        ", ".join(run))


def _grid(data):
    """Intensities from 0 past the highest collapse, S_MT and P695's 98 % point (SSF-shifted)."""
    m = data.margin
    finite = data.intensities[np.isfinite(data.intensities)]
    top = max(finite.max() if finite.size else 0.0, m.smt, m.ssf * m.median * math.exp(2.05 * m.beta_total))
    return np.linspace(0.0, 1.05 * top, CURVE_POINTS)[1:]


def _draw_records(ax, data, x):
    """Each record's collapse intensity at its rank over all the records, and the empirical steps."""
    n = data.intensities.size
    collapsed = np.sort(data.intensities[np.isfinite(data.intensities)])
    share = np.arange(1, collapsed.size + 1) / n
    censored = n - collapsed.size
    words = f", {censored} never collapse" if censored else ""
    ax.plot(x(np.concatenate([[0.0], collapsed])), np.concatenate([[0.0], share]), drawstyle="steps-post",
            color="tab:blue", linewidth=1.0, gid="empirical")
    ax.plot(x(collapsed), share, "o", color="tab:blue", markersize=5, gid="collapse_intensities",
            label=f"collapse intensities of the {n} records (empirical{words})")


def _draw_lognormals(ax, data, x, im):
    """P695's lognormal, its SSF-shifted copy, the records' own fit."""
    from scipy.special import ndtr

    m = data.margin
    ax.plot(x(im), ndtr(np.log(im / m.median) / m.beta_total), gid="p695",
            label=f"P695 lognormal: median Ŝ_CT {x(m.median):.3g} {x.units}, β_TOT {m.beta_total:.3g}", **BOLD)
    ax.plot(x(im), ndtr(np.log(im / (m.ssf * m.median)) / m.beta_total), color="black", linewidth=1.0,
            linestyle="--", gid="p695_adjusted",
            label=f"shifted by SSF {m.ssf:.3g}: median SSF · Ŝ_CT {x(m.ssf * m.median):.3g} {x.units}")
    own = m.record_to_record
    if own is not None and own.identified:
        ax.plot(x(im), ndtr(np.log(im / own.median) / own.beta), color="tab:green", linewidth=1.2, linestyle=":",
                gid="records_fit", label=f"the records' lognormal fit: median {x(own.median):.3g} {x.units}, "
                f"β {own.beta:.3g}")


def _draw_margin(ax, data, x):
    """S_MT, the probability of collapse there, the CMR between S_MT and Ŝ_CT, the verdict."""
    m = data.margin
    ax.axvline(x(m.smt), color="tab:red", linewidth=1.2, gid="smt",
               label=f"S_MT {x(m.smt):.3g} {x.units} (MCE at T = {m.period:g} s; {data.smt_source})")
    ax.plot([x(m.smt)], [m.collapse_probability], "D", color="tab:red", markersize=6, gid="collapse_probability",
            label=f"P(collapse | S_MT) = Φ(−ln ACMR / β_TOT) = {m.collapse_probability:.3g}")
    ax.annotate("", xy=(x(m.median), 0.5), xytext=(x(m.smt), 0.5), gid="cmr",
                arrowprops=dict(arrowstyle="<->", color="tab:red", linewidth=1.0))
    ax.annotate(f"CMR {m.cmr:.3g}", ((x(m.smt) + x(m.median)) / 2, 0.5), textcoords="offset points",
                xytext=(0, 4), ha="center", fontsize=7, color="tab:red")
    verdict = [f"CMR = Ŝ_CT / S_MT = {m.cmr:.3g}", f"ACMR = SSF · CMR = {m.acmr:.3g}",
               f"ACMR10% {m.acmr10:.3g}: {'pass' if m.passes10 else 'fail'} (group mean)",
               f"ACMR20% {m.acmr20:.3g}: {'pass' if m.passes20 else 'fail'} (each archetype)"]
    if m.record_to_record is None:
        verdict.append("records' own fit: none (censored at an unknown level,\nor fewer than two collapse)")
    ax.text(0.98, 0.04, "\n".join(verdict), transform=ax.transAxes, ha="right", va="bottom", fontsize=7,
            gid="margin", bbox=dict(boxstyle="round", facecolor="white", edgecolor="0.7"))


def plot_collapse(ds, options, name):
    """Draw the collapse fragility with S_MT and the margin marked (see the module's docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        An IDA result.
    options : PlotOptions
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    data = collapse_data(ds, options)
    m = data.margin
    x = shown(m.units, options.units)
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw_lognormals(ax, data, x, _grid(data))
    _draw_records(ax, data, x)
    _draw_margin(ax, data, x)
    ax.set_xlabel(f"Sa(T = {m.period:g} s, 5 %) ({x.units})")
    ax.set_ylabel("probability of collapse")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlim(left=0.0)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    run = f", {data.run}" if data.run else ""
    ax.set_title(f"{name}: collapse fragility{run}\nFEMA P695: T = {m.period:g} s, μ_T = {m.ductility:.3g} "
                 f"({data.ductility_source}), SDC {m.sdc}, β_TOT {m.beta_total:.3g}", fontsize=9)
    return fig
