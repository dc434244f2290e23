"""``seisframe plot RESULT pushover``: the pushover curve, base shear against roof drift, with the FEMA
P695 effective yield point (δ_y,eff, V_max) and the ultimate point (δ_u) marked."""
from __future__ import annotations

import numpy as np

from .. import analysis
from .._errors import SeisframeError
from ._figure import new_figure
from ._result import choose_run

__all__ = ["plot_pushover", "pushover_points"]


def pushover_points(ds):
    """The P695 properties the plot marks: those the result stores, else computed from it (a result
    written before they were stored).

    Parameters
    ----------
    ds : xarray.Dataset
        A pushover result.

    Returns
    -------
    xarray.Dataset
        `seisframe.analysis.PUSHOVER_PROPERTIES` on variant.
    """
    if all(name in ds for name in analysis.PUSHOVER_PROPERTIES):
        return ds[list(analysis.PUSHOVER_PROPERTIES)]
    return analysis.pushover_properties(ds)


def _height(drift, displacement):
    """The control node's height: roof displacement over roof drift at the last step that moved, m."""
    moved = np.nonzero(np.isfinite(drift) & (drift != 0))[0]
    return displacement[moved[-1]] / drift[moved[-1]] if moved.size else np.nan


def _mark(ax, points, v, height, color, several):
    """The effective yield point and the ultimate point of variant `v` (drift in %, shear in kN)."""
    p = points.isel(variant=v)
    tag = f"variant {int(points['variant'].values[v])}: " if several else ""
    yield_x, v_max = 100 * float(p["effective_yield_displacement"]) / height, float(p["max_base_shear"]) / 1e3
    ax.plot([yield_x], [v_max], "o", color=color, markerfacecolor="white", markersize=7, gid="yield_point",
            label=f"{tag}effective yield δ_y,eff {100 * float(p['effective_yield_displacement']):.3g} cm, "
                  f"V_max {v_max:.4g} kN (P695 eq. 6-7)")
    censored = bool(p["ultimate_censored"])
    words = "last point (never drops to 0.8 V_max): μ_T ≥" if censored else "at 0.8 V_max: μ_T ="
    ultimate_x = 100 * float(p["ultimate_displacement"]) / height
    ax.plot([ultimate_x], [float(p["ultimate_base_shear"]) / 1e3], "s" if not censored else ">", color=color,
            markersize=7, gid="ultimate_point",
            label=f"{tag}δ_u {100 * float(p['ultimate_displacement']):.3g} cm, {words} "
                  f"{float(p['period_based_ductility']):.3g}")


def plot_pushover(ds, options, name):
    """Base shear (kN) against the control node's roof drift (%) of one variant (``--variant``) or each,
    with the effective yield point (δ_y,eff, V_max; open circle) and the ultimate point δ_u (square at
    0.8 V_max; a triangle at the last point where the curve never drops that far).

    Parameters
    ----------
    ds : xarray.Dataset
        A pushover result (``roof_drift``, ``base_shear`` on variant, step).
    options : PlotOptions
        Uses ``choice.variant``.
    name : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    if "base_shear" not in ds or "roof_drift" not in ds or "step" not in ds.dims:
        raise SeisframeError("not a pushover result (no roof_drift, base_shear on step): run [analysis] type = "
                             "\"pushover\"")
    if options.choice.variant is not None:
        variants = [choose_run(ds, ["variant"], options.choice, what="the pushover curve").index["variant"]]
    else:
        variants = list(range(ds.sizes["variant"]))
    points = pushover_points(ds)
    fig = new_figure(options.size)
    ax = fig.subplots()
    for v in variants:
        drift = ds["roof_drift"].isel(variant=v).values
        shear = ds["base_shear"].isel(variant=v).values / 1e3
        kept = np.isfinite(drift) & np.isfinite(shear)
        line, = ax.plot(100 * drift[kept], shear[kept], label=f"variant {int(ds['variant'].values[v])}", gid="pushover")
        if np.isfinite(float(points["max_base_shear"].isel(variant=v))):
            _mark(ax, points, v, _height(drift, ds["roof_displacement"].isel(variant=v).values), line.get_color(),
                  len(variants) > 1)
    ax.set_xlabel(f"roof drift of node {ds.attrs.get('control', '?')} (%)")
    ax.set_ylabel("base shear (kN)")
    ax.set_title(f"{name}: pushover")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig
