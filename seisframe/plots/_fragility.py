"""``seisframe plot RESULT fragility --limit VALUE``: the lognormal fragility of exceeding a limit of
peak response, fitted by `seisframe.analysis.fragility`, over the observed fraction at each level."""
from __future__ import annotations

import textwrap
from functools import partial

import numpy as np

from .. import analysis
from .._errors import SeisframeError
from ._figure import BOLD, LABEL_GID, new_figure
from ._ida import curve_selection, log_axes, measure_label
from ._result import choose_run
from ._units import shown

__all__ = ["CURVE_POINTS", "fragility_data", "plot_fragility"]

CURVE_POINTS = 400
"""Points of the drawn fitted curve."""


def fragility_data(ds, options):
    """The fragility a plot draws, with the run and location in words.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``limit`` (required), ``method``, ``quantity``, ``node`` or ``support``, ``axis``,
        ``measure``, ``choice`` (variant, damping) and ``units`` (of the IMs the messages say).

    Returns
    -------
    fragility : seisframe.analysis.Fragility
    run : Run
    where : str
    """
    said = partial(shown, system=options.units)  # the refusals and the note in the units the IM is drawn in
    if options.limit is None:
        return _collapse_data(ds, options, said)
    arguments, run, where = curve_selection(ds, options, "fragility")
    return analysis.fragility(ds, options.limit, method=options.method, said=said, **arguments), run, where


def _collapse_data(ds, options, said):
    """Without ``--limit``: the collapse fragility (`seisframe.analysis.collapse_fragility`) of a result
    whose runs collapse (an adaptive IDA's ``collapse_intensity``, or a grid's runs ``collapsed``)."""
    collapses = "collapse_intensity" in ds or ("status" in ds and bool((ds["status"].astype(str) == "collapsed").any()))
    if not collapses:
        raise SeisframeError("--limit: fragility needs the limit of the peak response, in its units "
                             "(e.g. --limit 0.05 for a displacement of 5 cm), or a result whose runs collapse")
    if "record" not in ds.dims or "scale" not in ds.dims:
        raise SeisframeError("needs records and a scale axis; this result has none")
    if options.choice.scale is not None or options.choice.record is not None:
        raise SeisframeError("--scale, --record: fragility draws every scale and record")
    run = choose_run(ds, ["variant", "damping"], options.choice, what="fragility")
    damping = float(ds["damping"].values[run.index["damping"]])
    f = analysis.collapse_fragility(ds, variant=int(run.index["variant"]), damping=damping, measure=options.measure,
                                    said=said)
    return f, run, ""


def _im_grid(f):
    """IMs from 0 past the highest level and the fit's 98 % point (up to 3 times the highest level)."""
    highest = float(f.counts["im"].max())
    if not f.identified:
        return np.linspace(0.0, 1.05 * highest, CURVE_POINTS)
    top = max(highest, min(f.median * float(np.exp(2.05 * f.beta)), 3.0 * highest))
    return np.linspace(0.0, 1.05 * top, CURVE_POINTS)


def _draw_observed(ax, f, im):
    """The fraction of runs exceeding at each level, with n/N beside each point; for the ida method
    also the records' capacities as an empirical distribution (`im`: how the IM is drawn, `Shown`).

    Returns
    -------
    list of matplotlib.text.Annotation
        The n/N labels, highest level first (`seisframe.plots.draw` moves them apart, the first kept
        where they crowd).
    """
    counts = f.counts
    ax.plot(im(counts["im"].values), counts["fraction"].values, "o", color="tab:blue", markersize=5,
            linestyle="none", label=_observed_label(f), gid="observed")
    rows = list(zip(counts["im"].values, counts["fraction"].values, counts["exceeded"].values, counts["runs"].values))
    labels = [ax.annotate(f"{n}/{total}", (im(float(level)), float(fraction)), textcoords="offset points",
                          xytext=(4, -10), fontsize=6, gid=LABEL_GID)
              for level, fraction, n, total in rows[::-1]]  # the highest level first: kept where they crowd
    if f.capacities is not None:
        capacity = np.sort(f.capacities.dropna().values)
        share = np.arange(1, capacity.size + 1) / f.capacities.size
        ax.plot(im(capacity), share, drawstyle="steps-post", color="tab:green", linewidth=1.0,
                label=f"capacities of the {f.capacities.size} records (empirical)", gid="capacities")
    return labels


def _observed_label(f):
    """What the observed points are: per scale level, or per intensity run (an adaptive IDA's counts)."""
    where = "at each intensity run" if f.counts.index.name == "level" else "of the level"
    what = "collapsing (not ok)" if f.quantity == "collapse" else "exceeding"
    return f"observed: fraction of the runs {where} {what}"


def _draw_fit(ax, f, im, x):
    """The fitted curve, bold; for a fit whose β is not identified no curve, but the IMs the median lies
    between (a band, or a line where it is known) labelled with the reason (`x`: how the IM is drawn,
    `Shown`)."""
    if f.identified:
        ax.plot(x(im), f.probability(im), label=f"lognormal ({f.method}): median {x(f.median):.4g} {x.units}, "
                f"β = {f.beta:.3g}", gid="fit", **BOLD)
        return
    low, high = f.median_between
    label = textwrap.fill(f"lognormal ({f.method}), no curve: {f.note}", 70)
    if low == high:
        ax.axvline(x(low), color="black", linewidth=1.4, label=label)
    else:
        ax.axvspan(x(low), x(min(high, im[-1])), color="tab:orange", alpha=0.15, label=label)


def plot_fragility(ds, options, name):
    """Draw the fitted fragility curve (bold; where β is not identified, the bracket of the median and
    why) and the observed fraction per level (points).

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f, run, where = fragility_data(ds, options)
    x = shown(f.im_units, options.units)
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw_fit(ax, f, _im_grid(f), x)
    _draw_observed(ax, f, x)
    ax.set_xlabel(measure_label(ds, f.measure, x.units))
    ax.set_ylabel("probability of collapse" if f.quantity == "collapse" else "probability of exceeding the limit")
    log_axes(ax, options.log, x=True)
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, which="both" if options.log else "major", linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    ax.set_title(_collapse_title(name, f, run) if f.quantity == "collapse" else _title(ds, name, f, run, where, options),
                 fontsize=9, wrap=True)
    return fig


def _title(ds, name, f, run, where, options):
    """The title of the fragility of a limit: the response, the limit, where; the run; what is counted."""
    response = shown(f.units, options.units, f.quantity)
    note = f"; {f.treated_as_exceedance} run(s) not ok counted as exceeding"
    note += f"; {f.censored} record(s) never exceed (censored)" if f.censored else ""
    axis = f" ({options.axis})" if "axis" in ds[f.quantity].dims else ""
    return (f"{name}: fragility, {f.quantity.replace('_', ' ')}{axis} ≥ {response(f.limit):g}"
            f"{'' if response.units == '1' else ' ' + response.units} at {where or f.location}\n{run.label}{note}")


def _collapse_title(name, f, run):
    """The title of the collapse fragility: the records that collapse, those censored; the run."""
    records = f.capacities.size
    note = f"; {f.censored} record(s) never collapse (censored at their highest run)" if f.censored else ""
    return f"{name}: collapse fragility, {f.treated_as_exceedance} of {records} records collapse{note}\n{run.label}"
