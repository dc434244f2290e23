"""``seisframe plot RESULT spectrum``: the stored 5 %-damped spectrum of every record, median bold."""
from __future__ import annotations

import numpy as np

from .._errors import SeisframeError
from ._figure import BOLD, THIN, new_figure
from ._result import choose_run

__all__ = ["first_period", "plot_spectrum"]

LEGEND_LIMIT = 10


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


def _spectrum(ds):
    """Periods (s, > 0), spectra (record, period) and their units."""
    if "spectrum" not in ds:
        raise SeisframeError("needs the records' spectrum; this result has none (no records)")
    spectrum = ds["spectrum"].transpose("record", "period")
    keep = ds["period"].values > 0  # a log axis: T = 0 (the PGA) cannot be drawn
    return ds["period"].values[keep], spectrum.values[:, keep], spectrum.attrs.get("units", "m/s^2")


def _draw(ax, ds, period, values):
    """One thin line per record and their median bold."""
    records = [str(r) for r in ds["record"].values]
    for record, line in zip(records, values):
        ax.plot(period, line, label=record if len(records) <= LEGEND_LIMIT else None, **THIN)
    ax.plot(period, np.nanmedian(values, axis=0), label=f"median of {len(records)} records", **BOLD)


def plot_spectrum(ds, options, name):
    """Draw the 5 %-damped pseudo-spectral acceleration of every (unscaled) record on a log period axis.

    The first-mode period of the chosen variant is marked.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    options : PlotOptions
        Uses ``choice.variant`` (for the period mark).
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    period, values, units = _spectrum(ds)
    run = choose_run(ds, ["variant"], options.choice, what="the spectrum")
    fig = new_figure(options.size)
    ax = fig.subplots()
    _draw(ax, ds, period, values)
    t1 = first_period(ds, run.index["variant"])
    if t1 is not None and period[0] <= t1 <= period[-1]:
        ax.axvline(t1, color="tab:red", linestyle=":", linewidth=1.2, label=f"T1 = {t1:.3g} s")
    ax.set_xscale("log")
    ax.set_xlabel("period T (s)")
    ax.set_ylabel(f"pseudo-spectral acceleration Sa(T, 5 %) ({units})")
    ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="upper right")
    mark = f"\ndotted: the first-mode period T1 of {run.label}" if t1 is not None else ""
    ax.set_title(f"{name}: 5 %-damped spectra of the {len(values)} unscaled records{mark}", fontsize=9, wrap=True)
    return fig
