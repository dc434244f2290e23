"""``seisframe plot RESULT spectrum``: the 5 %-damped spectra of the scaled inputs of one variant and
scale, their median bold, against the target spectrum where the result has one, the scaling period marked."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ._figure import BOLD, THIN, new_figure
from ._result import choose_run
from ._units import shown

__all__ = ["first_period", "SpectrumData", "spectrum_data", "plot_spectrum", "GID_MEDIAN", "GID_TARGET", "GID_PERIOD",
           "GID_LEVEL", "record_gid"]

LEGEND_LIMIT = 10

GID_MEDIAN, GID_TARGET, GID_PERIOD, GID_LEVEL = "median", "target", "scaling period", "scale level"
"""The ``gid`` of the drawn median, target, period mark and scale-level point (for scripts and tests)."""


def record_gid(record) -> str:
    """The ``gid`` of one record's drawn spectrum."""
    return f"record {record}"


def first_period(ds, variant):
    """The first flexible-mode period of a variant, s (None without a finite nonzero frequency).

    Parameters
    ----------
    ds : xarray.Dataset
    variant : int

    Returns
    -------
    float or None
    """
    if "frequency" not in ds:
        return None
    f = ds["frequency"].isel(variant=variant).values
    f = f[np.isfinite(f) & (f > 0)]
    return float(1.0 / f[0]) if len(f) else None


@dataclass(frozen=True)
class SpectrumData:
    """What the spectrum plot draws.

    Attributes
    ----------
    period : ndarray (period,)
        s, > 0 (T = 0 cannot be drawn on the log axis).
    records : list of str
    scaled : ndarray (record, period)
        Spectra of the scaled inputs: the stored spectrum times |scale_factor| of the run, m/s^2.
    median : ndarray (period,)
        Their median over the records, m/s^2.
    target_period, target : ndarray or None
        The stored target spectrum, s and m/s^2 (None without one).
    target_file : str
    mark : float or None
        The marked period, s: the Sa scaling period, or the first-mode period for other scale kinds.
    mark_label : str
    level : float or None
        The scale's Sa(T) target, m/s^2, at `mark` (``[scale] sa`` only).
    multiple : float or None
        `level` as a multiple of the target spectrum at `mark` (None without both).
    units : str
    run : str
        The variant and scale in words.
    """

    period: np.ndarray
    records: list
    scaled: np.ndarray
    median: np.ndarray
    target_period: np.ndarray | None
    target: np.ndarray | None
    target_file: str
    mark: float | None
    mark_label: str
    level: float | None
    multiple: float | None
    units: str
    run: str


def _spectrum(ds):
    """Periods (s, > 0), the unscaled spectra (record, period) and their units."""
    if "spectrum" not in ds:
        raise SeisframeError("needs the records' spectrum; this result has none (no records)")
    spectrum = ds["spectrum"].transpose("record", "period")
    keep = ds["period"].values > 0  # a log axis: T = 0 (the PGA) cannot be drawn
    return ds["period"].values[keep], spectrum.values[:, keep], spectrum.attrs.get("units", "m/s^2")


def _mark(ds, index):
    """The marked period (s), its label, and the Sa level of the scale at it (``sa`` only)."""
    iv, iscale = index["variant"], index["scale"]
    if "scale_period" in ds and ds["scale"].attrs.get("kind") == "sa":
        t = float(ds["scale_period"].values[iv])
        return t, f"T = {t:.3g} s, Sa scaling period", float(ds["scale"].values[iscale])
    t1 = first_period(ds, iv)
    return t1, (f"T1 = {t1:.3g} s, first mode" if t1 is not None else ""), None


def spectrum_data(ds, options):
    """The spectra of the scaled inputs of the chosen variant and scale, their median, the target.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``choice.variant`` and ``choice.scale`` (the first of each by default).

    Returns
    -------
    SpectrumData
    """
    period, values, units = _spectrum(ds)
    run = choose_run(ds, [d for d in ds["scale_factor"].dims if d != "record"], options.choice, what="the spectrum")
    factor = np.abs(ds["scale_factor"].isel(run.index).transpose("record").values)  # an adaptive IDA's: by damping too
    scaled = values * factor[:, None]
    mark, mark_label, level = _mark(ds, run.index)
    target = "target_spectrum" in ds
    at = float(ds["target_at_scale_period"].values[run.index["variant"]]) if "target_at_scale_period" in ds else np.nan
    multiple = level / at if level is not None and np.isfinite(at) else None
    return SpectrumData(
        period=period, records=[str(r) for r in ds["record"].values], scaled=scaled,
        median=np.nanmedian(scaled, axis=0), target_period=ds["target_period"].values if target else None,
        target=ds["target_spectrum"].values if target else None,
        target_file=ds["target_spectrum"].attrs.get("file", "") if target else "", mark=mark, mark_label=mark_label,
        level=level, multiple=multiple, units=units, run=run.label)


def _draw(ax, data, show):
    """One thin line per record, their median bold, the target dashed."""
    many = len(data.records) > LEGEND_LIMIT
    for record, line in zip(data.records, data.scaled):
        ax.plot(data.period, show(line), label=None if many else record, gid=record_gid(record), **THIN)
    ax.plot(data.period, show(data.median), label=f"median of {len(data.records)} records", gid=GID_MEDIAN, **BOLD)
    if data.target is not None:
        ax.plot(data.target_period, show(data.target), color="tab:red", linestyle="--", linewidth=2.0, gid=GID_TARGET,
                label=f"target ({data.target_file})" if data.target_file else "target")


def _draw_mark(ax, data, show):
    """The scaling (or first-mode) period, a labelled vertical line, and the scale's Sa level on it."""
    if data.mark is None:
        return
    ax.axvline(data.mark, color="tab:blue", linestyle=":", linewidth=1.2, label=data.mark_label, gid=GID_PERIOD)
    ax.annotate(data.mark_label, xy=(data.mark, 0.0), xycoords=("data", "axes fraction"), xytext=(3, 4),
                textcoords="offset points", rotation=90, va="bottom", fontsize=7, color="tab:blue")
    if data.level is not None:
        ax.plot([data.mark], [show(data.level)], marker="o", color="tab:blue", linestyle="none", gid=GID_LEVEL,
                label=f"scale level Sa(T) = {show(data.level):.4g} {show.units}"
                      + (f", {data.multiple:.3g} x the target" if data.multiple is not None else ""))


def plot_spectrum(ds, options, name):
    """Draw the 5 %-damped spectra of the scaled inputs of one variant and scale, log-log.

    Each record thin, their median bold, the target spectrum dashed where the result has one
    (``[scale] target``), the scaling period (``scale_period``; the first-mode period for ``pga`` and
    ``factor`` scales) a labelled vertical line, with the scale's Sa level on it.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``choice.variant`` and ``choice.scale``.
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    data = spectrum_data(ds, options)
    show = shown(data.units, options.units)
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw(ax, data, show)
    _draw_mark(ax, data, show)
    ax.set_xscale("log")
    ax.set_yscale("log")  # log-log: the ordinates near the target and at long periods stay readable
    ax.set_xlabel("period T (s)")
    ax.set_ylabel(f"pseudo-spectral acceleration Sa(T, 5 %) ({show.units})")
    ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    against = " against the target" if data.target is not None else ""
    ax.set_title(f"{name}: 5 %-damped spectra of the {len(data.records)} scaled inputs, {data.run}{against}",
                 fontsize=9, wrap=True)
    return fig
