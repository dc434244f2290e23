"""``seisframe plot RESULT ida``: incremental dynamic analysis curves, scale against peak response."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ..vocabulary import OK
from ._figure import BOLD, THIN, new_figure
from ._result import choose_axis, choose_location, choose_run, history_variable, scale_label

__all__ = ["PERCENTILES", "IdaCurves", "ida_curves", "stopped_percentile", "plot_ida"]

PERCENTILES = (16, 50, 84)
"""The percentiles over the records drawn in bold, %."""

LEGEND_LIMIT = 10


@dataclass(frozen=True)
class IdaCurves:
    """The points of the IDA curves of one variant and damping.

    Attributes
    ----------
    scale : ndarray
        (scale,): the scale values, ascending, in the units of `scale_label`.
    peak : ndarray
        (scale, record): peak response on each record's curve, in `units`; NaN from the record's first
        run that is not ``ok`` (the curve stops at the run before).
    last_ok : ndarray of int
        (record,): index into `scale` of each curve's last point; -1 when the lowest scale is not ok.
    stopped : ndarray of bool
        (record,): the curve stops before the highest scale.
    percentiles : dict
        Percent -> (scale,) percentile over the records of the peak response, a stopped record counting
        as an infinite response (so inf where more than that share of the records have stopped).
    records : list of str
    quantity, units, axis, where, run, scale_label : str
    """

    scale: np.ndarray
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


def stopped_percentile(values, q):
    """Percentile over the last axis (linear interpolation, as ``numpy.percentile``), with inf allowed.

    Parameters
    ----------
    values : ndarray
        (..., n); ``inf`` for a stopped record.
    q : float
        Percent.

    Returns
    -------
    ndarray
        (...,): inf where the percentile falls on or next to an infinite value.
    """
    s = np.sort(values, axis=-1)
    position = q / 100.0 * (s.shape[-1] - 1)
    lo, hi = int(np.floor(position)), int(np.ceil(position))
    a, b = s[..., lo], s[..., hi]
    with np.errstate(invalid="ignore"):
        between = np.where(np.isinf(b), np.inf, a + (position - lo) * (b - a))
    return np.where(lo == hi, a, between)


def _peaks(ds, options):
    """The history and the peak (scale, record, ...) of the quantity; refuses a result without records."""
    if "record" not in ds.dims or "scale" not in ds.dims:
        raise SeisframeError("needs records and a scale axis; this result has none")
    if options.choice.scale is not None or options.choice.record is not None:
        raise SeisframeError("--scale, --record: ida draws every scale and record")
    variable = history_variable(ds, options.quantity)
    name = f"peak_{options.quantity}"
    return variable, (ds[name] if name in ds else np.abs(variable).max("time"))


def ida_curves(ds, options):
    """The IDA curves of one variant and damping: every record over the ascending scales.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``quantity``, ``node`` or ``support``, ``axis`` and ``choice`` (variant, damping).

    Returns
    -------
    IdaCurves
    """
    variable, peaks = _peaks(ds, options)
    run = choose_run(ds, [d for d in peaks.dims if d in ("variant", "damping")], options.choice, what="ida")
    axis = choose_axis(ds, options.axis)
    status = ds["status"].isel(run.index).astype(str)
    sub = peaks.isel(run.index).sel(axis=axis)
    dim, where, chosen = choose_location(sub, options.node, options.support, peaks=sub.where(status == OK))
    scale = ds["scale"].values.astype(float)
    order = np.argsort(scale, kind="stable")
    values = sub.sel({dim: where}).transpose("scale", "record").values[order]
    on_curve = np.cumprod(status.transpose("scale", "record").values[order] == OK, axis=0).astype(bool)
    infinite = np.where(on_curve, values, np.inf)
    return IdaCurves(
        scale=scale[order], peak=np.where(on_curve, values, np.nan), last_ok=on_curve.sum(axis=0) - 1,
        stopped=~on_curve[-1], percentiles={q: stopped_percentile(infinite, q) for q in PERCENTILES},
        records=[str(r) for r in ds["record"].values], quantity=options.quantity,
        units=variable.attrs.get("units", ""), axis=axis,
        where=f"{dim} {where}" + ("" if chosen else f" (largest peak {axis})"), run=run.label,
        scale_label=scale_label(ds))


def _draw_records(ax, c):
    """One thin curve per record, and an x at the last ok point of each curve that stops."""
    named = len(c.records) <= LEGEND_LIMIT
    for r, record in enumerate(c.records):
        ax.plot(c.peak[:, r], c.scale, marker="o", markersize=2.5, label=record if named else None, **THIN)
    ends = np.flatnonzero(c.stopped & (c.last_ok >= 0))
    if len(ends):
        ax.plot(c.peak[c.last_ok[ends], ends], c.scale[c.last_ok[ends]], "x", color="tab:red", markersize=9,
                markeredgewidth=2, linestyle="none", label="last ok run (the next is not ok)", zorder=4)


def _draw_percentiles(ax, c):
    """The median (solid) and the outer percentiles (dashed), bold, where finite."""
    outer = [q for q in c.percentiles if q != 50]
    for q, values in c.percentiles.items():
        shown = np.where(np.isfinite(values), values, np.nan)
        style = dict(BOLD, marker="o", markersize=3)
        style.update({} if q == 50 else dict(linestyle="--", linewidth=1.4))
        label = "median" if q == 50 else (" / ".join(f"{p}" for p in outer) + " %" if q == outer[0] else None)
        ax.plot(shown, c.scale, label=label, **style)


def _title(name, c):
    """File, quantity, location and run, and how many curves stop."""
    stopped = int(c.stopped.sum())
    never = int((c.last_ok < 0).sum())
    note = f"; {stopped} curve(s) stop at a run not ok" if stopped else ""
    note += f" ({never} at the lowest scale, not drawn)" if never else ""
    return f"{name}: IDA, {len(c.records)} records, peak {c.quantity} ({c.axis}) at {c.where}\n{c.run}{note}"


def plot_ida(ds, options, name):
    """Draw the IDA curves: scale (y) against peak response (x), one thin line per record, percentiles bold.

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
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw_records(ax, c)
    _draw_percentiles(ax, c)
    ax.set_xlabel(f"peak {c.quantity}, {c.axis} ({c.units})")
    ax.set_ylabel(c.scale_label)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(_title(name, c), fontsize=9, wrap=True)
    return fig
