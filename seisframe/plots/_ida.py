"""``seisframe plot RESULT ida``: incremental dynamic analysis curves, intensity measure against peak
response (the curves and their fractiles come from `seisframe.analysis`)."""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .. import analysis
from .._errors import SeisframeError, SeisframeWarning
from ..analysis import FRACTILES as PERCENTILES
from ..analysis import stopped_percentile
from ..vocabulary import OK
from ._figure import BOLD, THIN, new_figure
from ._result import choose_axis, choose_location, choose_run, scale_label
from ._units import shown

__all__ = ["PERCENTILES", "ONE_LEVEL", "IdaCurves", "ida_curves", "stopped_percentile", "plot_ida", "curve_selection",
           "measure_label", "log_axes"]

LEGEND_LIMIT = 10

ONE_LEVEL = ("one scale level: each record is a single point, no curve\n"
             "(an IDA curve joins the peaks of two or more levels: give [scale] several values)")
"""What a one-level IDA says in its figure."""

SHORT_NAMES = {"pga": "PGA", "pgv": "PGV", "pgd": "PGD", "arias_intensity": "Arias intensity",
               "significant_duration": "significant duration D5-95", "cav": "CAV",
               "sa_t1": "Sa(T1, 5 %) from the stored spectrum"}
"""Axis labels of the intensity measures."""


@dataclass(frozen=True)
class IdaCurves:
    """The points of the IDA curves of one variant and damping.

    Attributes
    ----------
    scale : ndarray
        (scale,): the scale values, ascending, in the units of `scale_label`.
    im : ndarray
        (scale, record): the intensity measure of each run, in the units of `im_label`.
    level_im : ndarray
        The IMs the percentiles are at: (scale,) each level's (the records share it), or the common grid
        of IM the records' curves are interpolated on (`seisframe.analysis.ida_fractiles`).
    peak : ndarray
        (scale, record): peak response on each record's curve, in `units`; NaN from the record's first
        run that is not ``ok`` (the curve stops at the run before).
    last_ok : ndarray of int
        (record,): index into `scale` of each curve's last point; -1 when the lowest scale is not ok.
    stopped : ndarray of bool
        (record,): the curve stops before the highest scale.
    percentiles : dict
        Percent -> the percentile over the records of the peak response at each of `level_im`, a stopped
        record counting as an infinite response (so inf where more than that share of the records have
        stopped; NaN on the grid above a curve that ends without stopping).
    records : list of str
    quantity, units, axis, where, run, scale_label, im_label : str
    fractiles_at : str
        ``scale`` (percentiles per level) or ``im`` (on the common grid of IM).
    im_units : str
        The units of `im`.
    measure : str
        The intensity measure's name (`seisframe.analysis.MEASURE_NAMES`).
    """

    scale: np.ndarray
    im: np.ndarray
    level_im: np.ndarray
    peak: np.ndarray
    last_ok: np.ndarray
    stopped: np.ndarray
    percentiles: dict
    records: list
    quantity: str
    units: str
    axis: str
    where: str
    run: str
    scale_label: str
    im_label: str
    fractiles_at: str = "scale"
    im_units: str = ""
    measure: str = ""


def measure_label(ds, name, units):
    """An axis label of an intensity measure: its short name and units.

    Parameters
    ----------
    ds : xarray.Dataset
        The result (for the period a Sa-scaled one was scaled at).
    name, units : str
        The measure (`seisframe.analysis.MEASURE_NAMES`, not ``auto``) and its units.
    """
    own = analysis.ida_measure(ds)
    if own is not None and name in ("ida_intensity", own):
        return f"{_ida_words(ds, own)} of the run, adaptive IDA ({units})"
    if name == "sa":
        period = analysis.scaling_period(ds)
        return f"target Sa({f'{period:g} s' if period is not None else 'T1'}, 5 %) ({units})"
    return f"{SHORT_NAMES.get(name, name)} ({units})"


def _ida_words(ds, measure):
    """An adaptive IDA's measure in words: ``PGA``, ``Sa(1.7 s, 5 %)`` (``Sa(T1, 5 %)`` where the variants'
    scaling periods differ)."""
    if measure != "sa":
        return SHORT_NAMES.get(measure, measure)
    periods = np.unique(ds["scale_period"].values) if "scale_period" in ds else np.array([])
    return f"Sa({f'{periods[0]:.3g} s' if periods.size == 1 else 'T1'}, 5 %)"


def curve_selection(ds, options, what):
    """The arguments of `seisframe.analysis` for the curves a plot draws: one variant and damping (the
    first by default), the quantity, its axis and location (default: where the peak of the ok runs is
    largest), the measure.

    Returns
    -------
    arguments : dict
        For `seisframe.analysis.ida_curves` and `fragility`.
    run : Run
        The variant and damping, for the title.
    where : str
        The location in words.
    """
    if "record" not in ds.dims or "scale" not in ds.dims:
        raise SeisframeError("needs records and a scale axis; this result has none")
    if options.choice.scale is not None or options.choice.record is not None:
        raise SeisframeError(f"--scale, --record: {what} draws every scale and record")
    peaks = analysis.peak_variable(ds, options.quantity)
    run = choose_run(ds, [d for d in peaks.dims if d in ("variant", "damping")], options.choice, what=what)
    arguments = dict(quantity=str(peaks.name), measure=options.measure,
                     variant=int(run.index["variant"]), damping=float(ds["damping"].values[run.index["damping"]]))
    sub = peaks.isel(run.index)
    if "axis" in peaks.dims:
        arguments["axis"] = choose_axis(ds, options.axis)
        sub = sub.sel(axis=arguments["axis"])
    where = ""
    if "drift" in sub.dims and options.drift is not None:
        arguments["select"] = {"drift": choose_location(sub, drift=options.drift)[1]}
        where = f"drift {options.drift}"
    elif "node" in sub.dims or "support" in sub.dims:
        status = ds["status"].isel(run.index).astype(str)
        dim, name, chosen = choose_location(sub, options.node, options.support, peaks=sub.where(status == OK))
        arguments[dim] = name
        where = f"{dim} {name}" + ("" if chosen else f" (largest peak {options.axis})")
    return arguments, run, where


def ida_curves(ds, options):
    """The IDA curves of one variant and damping: every record over the ascending scales.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``quantity``, ``node`` or ``support``, ``axis``, ``measure`` and ``choice`` (variant, damping).

    Returns
    -------
    IdaCurves
    """
    arguments, run, where = curve_selection(ds, options, "ida")
    curves = analysis.ida_curves(ds, **arguments)
    fractiles = analysis.ida_fractiles(curves)
    c = curves.transpose("scale", "record")
    return IdaCurves(
        scale=c["scale"].values.astype(float), im=c["im"].values, level_im=fractiles["im"].values,
        peak=c["response"].values, last_ok=c["last_ok"].values, stopped=c["stopped"].values,
        percentiles={q: fractiles["response"].sel(fractile=q).values for q in PERCENTILES},
        records=[str(r) for r in c["record"].values], quantity=arguments["quantity"].removeprefix("peak_"),
        units=c["peak"].attrs.get("units", ""), axis=arguments.get("axis", ""), where=where or c.attrs["location"],
        run=run.label, scale_label=scale_label(ds), fractiles_at=fractiles.attrs["fractiles_at"],
        im_label=measure_label(ds, c.attrs["measure"], c["im"].attrs.get("units", "")),
        im_units=c["im"].attrs.get("units", ""), measure=c.attrs["measure"])


def _draw_records(ax, c, x, y):
    """One thin curve per record, and an x at the last ok point of each curve that stops (`x`, `y`:
    how the peak response and the IM are drawn, `Shown`)."""
    named = len(c.records) <= LEGEND_LIMIT
    for r, record in enumerate(c.records):
        ax.plot(x(c.peak[:, r]), y(c.im[:, r]), marker="o", markersize=2.5, label=record if named else None,
                gid="record", **THIN)
    ends = np.flatnonzero(c.stopped & (c.last_ok >= 0))
    if len(ends):
        ax.plot(x(c.peak[c.last_ok[ends], ends]), y(c.im[c.last_ok[ends], ends]), "x", color="tab:red",
                markersize=9, markeredgewidth=2, linestyle="none", label="last ok run (the next is not ok)", zorder=4)


def _draw_percentiles(ax, c, x, y):
    """The median (solid) and the outer percentiles (dashed), bold, where finite, at each level's IM or
    along the common grid of IM."""
    outer = [q for q in c.percentiles if q != 50]
    per_level = c.fractiles_at == "scale"
    at = "" if per_level else " (of the curves at a common IM)"
    for q, values in c.percentiles.items():
        shown = np.where(np.isfinite(values), values, np.nan)
        style = dict(BOLD, marker="o" if per_level else "", markersize=3)
        style.update({} if q == 50 else dict(linestyle="--", linewidth=1.4))
        label = "median" + at if q == 50 else (" / ".join(f"{p}" for p in outer) + " %" if q == outer[0] else None)
        ax.plot(x(shown), y(c.level_im), label=label, gid=f"fractile {q}", **style)


def _words(quantity):
    """A quantity's name as words: ``drift_ratio`` reads "drift ratio" (as the fragility's title has it)."""
    return quantity.replace("_", " ")


def _title(name, c):
    """File, quantity, location and run, and how many curves stop."""
    stopped = int(c.stopped.sum())
    never = int((c.last_ok < 0).sum())
    note = f"; {stopped} curve(s) stop at a run not ok" if stopped else ""
    note += f" ({never} at the lowest scale, not drawn)" if never else ""
    axis = f" ({c.axis})" if c.axis else ""
    records = f"{len(c.records)} record{'s' * (len(c.records) != 1)}"
    return f"{name}: IDA, {records}, peak {_words(c.quantity)}{axis} at {c.where}\n{c.run}{note}"


def plot_ida(ds, options, name):
    """Draw the IDA curves: intensity measure (y) against peak response (x), one thin line per record,
    percentiles bold.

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
    c = ida_curves(ds, options)
    x, y = shown(c.units, options.units, c.quantity), shown(c.im_units, options.units)
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw_records(ax, c, x, y)
    _draw_percentiles(ax, c, x, y)
    ax.set_xlabel(f"peak {_words(c.quantity)}" + (f", {c.axis}" if c.axis else "") + f" ({x.units})")
    ax.set_ylabel(measure_label(ds, c.measure, y.units) if c.measure else c.im_label)
    log_axes(ax, options.log, x=True, y=True)
    ax.grid(True, which="both" if options.log else "major", linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    if len(c.scale) == 1:
        warnings.warn_explicit(ONE_LEVEL.replace("\n", " "), SeisframeWarning, name, 0)  # one line on the CLI
        ax.text(0.5, 0.5, ONE_LEVEL, transform=ax.transAxes, ha="center", va="center", fontsize=9, wrap=True,
                color="tab:red", gid="one level")
    ax.set_title(_title(name, c), fontsize=9, wrap=True)
    return fig


def log_axes(ax, log, x=False, y=False):
    """Logarithmic axes (`x`, `y`) where `log`, else linear ones from 0."""
    for wanted, set_scale, set_lim in ((x, ax.set_xscale, ax.set_xlim), (y, ax.set_yscale, ax.set_ylim)):
        if wanted and log:
            set_scale("log", nonpositive="mask")
        elif wanted:
            set_lim(0.0, None)
