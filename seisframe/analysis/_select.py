"""Choosing what an analysis reads from a result: a peak variable, one location on it, a subset of runs."""
from __future__ import annotations

import numpy as np

from .._errors import SeisframeError
from ..vocabulary import RUN_DIMS

__all__ = ["require_records", "peak_variable", "at_location", "select_runs", "names"]

LOCATION_ARGUMENTS = {"node": "node", "support": "support", "axis": "axis"}
"""Keyword argument -> the dimension of a peak variable it chooses along."""


def names(values, limit=8):
    """Up to `limit` values joined by commas, then how many more."""
    values = [f"{v:g}" if isinstance(v, (float, np.floating)) else str(v) for v in values]
    more = f", ... ({len(values)} in all)" if len(values) > limit else ""
    return ", ".join(values[:limit]) + more


def require_records(ds):
    """Refuse a result without the scale and record axes (a modal or static one, free vibration)."""
    if "record" not in ds.dims or "scale" not in ds.dims:
        raise SeisframeError("needs records and a scale axis; this result has none")


def peak_variable(ds, quantity):
    """The peak variable of a result by its name or its quantity's.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    quantity : str
        ``peak_displacement`` or ``displacement`` (any ``peak_*`` the result holds: drifts, base shear...).

    Returns
    -------
    xarray.DataArray
        Along the run axes (variant, damping, scale, record) and the variable's own (node, axis...).
    """
    require_records(ds)
    for name in (quantity, f"peak_{quantity}"):
        if name in ds and "time" not in ds[name].dims and set(RUN_DIMS) <= set(ds[name].dims):
            return ds[name]
    kept = [str(k) for k in ds.data_vars if str(k).startswith("peak_")]
    raise SeisframeError(f"quantity '{quantity}': no such peak in the result (peaks: {names(kept) or 'none'})")


def _pick(peaks, dim, value, argument):
    """`peaks` at `value` along `dim`, checked."""
    values = [str(v) for v in peaks[dim].values]
    if str(value) not in values:
        raise SeisframeError(f"{argument} '{value}' is not in the result ({dim}: {names(values)})")
    return peaks.isel({dim: values.index(str(value))})


def at_location(peaks, node=None, support=None, axis="x", select=None):
    """One location of a peak variable: every dimension but the run axes chosen.

    Parameters
    ----------
    peaks : xarray.DataArray
        A peak variable (`peak_variable`).
    node, support : str, optional
        Along ``node`` or ``support``; needed where that dimension has more than one entry.
    axis : str
        ``x`` or ``y`` along ``axis`` (ignored by a variable without one).
    select : dict, optional
        Dimension -> value for any other dimension of the variable (e.g. a drift's pair).

    Returns
    -------
    xarray.DataArray
        Along the run axes only; its attribute ``location`` names what was chosen.

    Raises
    ------
    SeisframeError
        A location that is not there, one given for a dimension the variable does not have, or a
        dimension of several entries left unchosen.
    """
    chosen = dict(select or {})
    for argument, value in (("node", node), ("support", support)):
        if value is not None:
            if argument not in peaks.dims:
                where = [d for d in peaks.dims if d not in RUN_DIMS]
                raise SeisframeError(f"{argument}: {peaks.name} has no {argument} (it is along {names(where)})")
            chosen[argument] = value
    if axis is not None and "axis" in peaks.dims:
        chosen.setdefault("axis", axis)
    label = []
    for dim, value in chosen.items():
        if dim not in peaks.dims:
            raise SeisframeError(f"{dim}: {peaks.name} has no {dim} dimension")
        peaks = _pick(peaks, dim, value, dim)
        label.append(f"{dim} {value}")
    for dim in [d for d in peaks.dims if d not in RUN_DIMS]:
        if peaks.sizes[dim] != 1:
            raise SeisframeError(f"{peaks.name}: give {dim}= (one of {names(peaks[dim].values)})")
        label.append(f"{dim} {peaks[dim].values[0]}")
        peaks = peaks.isel({dim: 0})
    peaks = peaks.drop_vars([c for c in peaks.coords if not set(peaks[c].dims) & set(peaks.dims)])
    peaks.attrs["location"] = ", ".join(label)
    return peaks


def _damping_index(ds, value):
    """The index along damping of a value as the result stores it (a ratio, or a pair's index)."""
    values = ds["damping"].values.astype(float)
    found = np.flatnonzero(np.isclose(values, float(value), rtol=1e-9, atol=0.0))
    if not found.size:
        raise SeisframeError(f"damping {float(value):g} is not in the result (damping: {names(values)})")
    return int(found[0])


def select_runs(data, ds, variant=None, damping=None):
    """`data` at one variant (by index) and one damping (by value), each kept whole when None.

    Parameters
    ----------
    data : xarray.DataArray or xarray.Dataset
    ds : xarray.Dataset
        The result, for the axes.
    variant : int, optional
    damping : float, optional

    Returns
    -------
    Same type as `data`, without the chosen axes.
    """
    if variant is not None and "variant" in data.dims:
        n = ds.sizes["variant"]
        if not (isinstance(variant, (int, np.integer)) and 0 <= variant < n):
            raise SeisframeError(f"variant {variant} is not in the result (variant 0 to {n - 1})")
        data = data.isel(variant=int(variant))
    if damping is not None and "damping" in data.dims:
        data = data.isel(damping=_damping_index(ds, damping))
    return data
