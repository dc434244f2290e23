"""``seisframe plot RESULT history``: a response history at one node (or support), with the input beneath."""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ._figure import BOLD, THIN, new_figure
from ._result import RUN_AXES, choose_axis, choose_location, choose_run, history_variable
from ._units import shown

__all__ = ["History", "history_data", "plot_history"]

LEGEND_LIMIT = 10
"""Records are named in the legend up to this many."""


@dataclass(frozen=True)
class History:
    """The lines of a history plot.

    Attributes
    ----------
    time : ndarray
        (time,), s.
    values : ndarray
        (line, time): one run, or every record of one (variant, damping, scale), in the quantity's units.
    names : list of str
        The records of the lines (empty for one run).
    median : ndarray or None
        (time,): the envelope of many records, the median over the records of |value| (of those with a
        value at that time), or None for one run; the median of signed histories is near zero.
    band : ndarray or None
        (2, time): the 16 % and 84 % fractiles of |value| over the records, or None for one run.
    spread : ndarray or None
        (2, time): the least and largest |value| over the records, or None for one run.
    ground : ndarray or None
        (line, time): the scaled ground acceleration of each line, m/s^2; None without records.
    quantity, long_name, units, axis, where, run : str
        What (and in words), in which units, which component, at which node or support (and why), of which
        run(s).
    """

    time: np.ndarray
    values: np.ndarray
    names: list
    median: np.ndarray | None
    band: np.ndarray | None
    spread: np.ndarray | None
    ground: np.ndarray | None
    quantity: str
    long_name: str
    units: str
    axis: str
    where: str
    run: str


def _run_dims(variable, options):
    """The run axes to choose along: all of them, or all but ``record`` for ``--all-records``."""
    dims = [d for d in variable.dims if d in RUN_AXES]
    if not options.all_records:
        return dims
    if "record" not in dims:
        raise SeisframeError("--all-records: the result has no records (free vibration)")
    if options.choice.record is not None:
        raise SeisframeError("--record and --all-records: give one of them")
    return [d for d in dims if d != "record"]


def _ground(ds, index, all_records):
    """The scaled input of the run(s), m/s^2, with the chosen variant's factor (the dataset keeps variant 0's,
    of an adaptive IDA variant 0's and damping 0's)."""
    if "ground_acceleration" not in ds:
        return None
    records = slice(None) if all_records else [index["record"]]
    ground = ds["ground_acceleration"].isel(scale=index["scale"], record=records).values
    factor = ds["scale_factor"].isel(scale=index["scale"], record=records)
    by_damping = "damping" in factor.dims  # an adaptive IDA's factors differ by damping too: the dataset keeps damping 0's
    chosen = factor.isel(variant=index["variant"], **({"damping": index["damping"]} if by_damping else {})).values
    first = factor.isel(variant=0, **({"damping": 0} if by_damping else {})).values  # (record,)
    ratio = np.divide(chosen, first, out=np.ones(first.shape), where=first != 0)
    return ground * ratio[:, None]


def _envelope(values):
    """0 %, 16 %, 50 %, 84 % and 100 % fractiles over the lines (axis 0) of |values|, of those that are
    not NaN."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all records NaN at a time: NaN there
        return np.nanpercentile(np.abs(values), [0, 16, 50, 84, 100], axis=0)


def history_data(ds, options):
    """The histories a history plot draws.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result.
    options : PlotOptions
        Uses ``quantity``, ``node`` or ``support``, ``axis``, ``choice`` and ``all_records``.

    Returns
    -------
    History
    """
    variable = history_variable(ds, options.quantity)
    run = choose_run(ds, _run_dims(variable, options), options.choice, what=f"the {options.quantity}")
    sub = variable.isel(run.index)
    axis = choose_axis(ds, options.axis) if "axis" in sub.dims else ""
    if axis:
        sub = sub.sel(axis=axis)
    if {"node", "support", "drift"} & set(sub.dims):
        dim, name, chosen = choose_location(sub, options.node, options.support, peaks=np.abs(sub).max("time"),
                                            drift=options.drift)
        sub, where = sub.sel({dim: name}), f"{dim} {name}" + ("" if chosen else f" (largest peak{' ' + axis if axis else ''})")
    else:
        where = "the supports"  # base shear
    values = np.atleast_2d(sub.transpose(..., "time").values)
    names = [str(r) for r in ds["record"].values] if options.all_records else []
    envelope = _envelope(values) if options.all_records else None
    return History(
        time=ds["time"].values, values=values, names=names,
        median=envelope[2] if envelope is not None else None,
        band=envelope[[1, 3]] if envelope is not None else None,
        spread=envelope[[0, 4]] if envelope is not None else None,
        ground=_ground(ds, run.index, options.all_records),
        quantity=options.quantity, long_name=variable.attrs.get("long_name", options.quantity),
        units=variable.attrs.get("units", ""), axis=axis,
        where=where,
        run=run.label + (", every record" if options.all_records else ""))


def _peak_label(time, values, units):
    """Index and legend text of the largest absolute value (None if every value is NaN)."""
    if not np.isfinite(values).any():
        return None, "no finite value"
    i = int(np.nanargmax(np.abs(values)))
    return i, f"largest |value|: {values[i]:.4g} {units} at t = {time[i]:.4g} s"


def _draw_spread(ax, h, show):
    """The least to largest |value| over the records at each time, a light band."""
    ax.fill_between(h.time, show(h.spread[0]), show(h.spread[1]), color="tab:blue", alpha=0.15, linewidth=0,
                    label=f"least to largest of {len(h.names)} records", gid="spread")


def _draw_envelope(ax, h, show):
    """|value| of many records. Up to `LEGEND_LIMIT` records: each record's line, thin and named, over
    the light band from the least to the largest; no 16-84 % band nor median over so few (over 2 or 3
    records the 16-84 % fractiles are the records' own lines, or between them, and read as nothing).
    More: the band from the least to the largest (light), the 16-84 % band (darker) and the median, bold."""
    if len(h.names) <= LEGEND_LIMIT:
        _draw_spread(ax, h, show)
        for line, record in zip(h.values, h.names):
            ax.plot(h.time, show(np.abs(line)), label=record, **THIN)
        return
    _draw_spread(ax, h, show)
    ax.fill_between(h.time, show(h.band[0]), show(h.band[1]), color="tab:blue", alpha=0.35, linewidth=0,
                    label="16-84 %", gid="band")
    ax.plot(h.time, show(h.median), label=f"median of |value|, {len(h.names)} records", gid="median", **BOLD)


def _draw_response(ax, h, show):
    """The response: one line and its peak, or the envelope of |value| over the records."""
    if h.median is None:
        values = show(h.values[0])
        ax.plot(h.time, values, color="tab:blue", linewidth=1.0, label=h.quantity, gid="response")
        i, label = _peak_label(h.time, values, show.units)
        if i is not None:
            ax.plot(h.time[i], values[i], "o", color="tab:red", markersize=5, label=label, gid="peak")
    else:
        _draw_envelope(ax, h, show)
    magnitude = "|" if h.median is not None else ""
    name = h.long_name if len(h.long_name) <= 40 else h.quantity.replace("_", " ")
    ax.set_ylabel(f"{magnitude}{name}{', ' + h.axis if h.axis else ''}{magnitude} ({show.units})")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7)


def _draw_ground(ax, h, show):
    """The scaled ground acceleration of each line (of many records: their least to largest)."""
    if h.median is not None and len(h.ground) > LEGEND_LIMIT:
        ax.fill_between(h.time, show(np.nanmin(h.ground, axis=0)), show(np.nanmax(h.ground, axis=0)),
                        color="tab:gray", alpha=0.5, linewidth=0, gid="ground")
    else:
        style = THIN if h.median is not None else dict(linewidth=0.8, color="tab:gray")
        for line in h.ground:
            ax.plot(h.time, show(line), gid="ground", **style)
    ax.set_ylabel(f"ground acc. ({show.units})")
    ax.grid(True, linewidth=0.3, alpha=0.5)


def plot_history(ds, options, name):
    """Draw a response history (and the scaled ground acceleration beneath, on the same time axis).

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result.
    options : PlotOptions
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    h = history_data(ds, options)
    fig = new_figure(options.size)
    if h.ground is None:
        ax = bottom = fig.subplots()
    else:
        ax, bottom = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1])
        _draw_ground(bottom, h, shown("m/s^2", options.units))
    _draw_response(ax, h, shown(h.units, options.units, h.quantity))
    bottom.set_xlabel("time (s)")
    ax.set_title(f"{name}: {h.quantity}{f' ({h.axis})' if h.axis else ''} at {h.where}\n{h.run}", fontsize=9, wrap=True)
    return fig
