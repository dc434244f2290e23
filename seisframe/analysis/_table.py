"""The peak response of every run of a result as one tidy table, for a report."""
from __future__ import annotations

import xarray as xr

from ..vocabulary import RUN_DIMS
from ._ida import ida_curves

__all__ = ["peak_table"]


def peak_table(ds, quantity="peak_displacement", *, node=None, support=None, axis="x", variant=None, damping=None,
               measure="auto", select=None):
    """The peak response of every run: one row a run, with its intensity measure and status.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    quantity, node, support, axis, select, variant, damping, measure
        As `ida_curves`.

    Returns
    -------
    pandas.DataFrame
        Columns ``variant``, ``damping``, ``scale``, ``record`` (those not chosen), the measure (named
        after it: ``pga``, ``sa``...), the peak (named after its variable: NaN for a run not ok),
        ``status`` and, where the result stores it, ``stop_reason``; rows by variant, damping, scale
        (ascending) and record. ``attrs["units"]``: column -> units; ``attrs["location"]``.
    """
    curves = ida_curves(ds, quantity, node=node, support=support, axis=axis, variant=variant, damping=damping,
                        measure=measure, select=select)
    im, peak = curves["im"].rename(curves.attrs["measure"]), curves["peak"].rename(curves.attrs["quantity"])
    columns = {im.name: im, peak.name: peak, "status": curves["status"]}
    if "stop_reason" in ds:
        reason = ds["stop_reason"].astype(str)
        columns["stop_reason"] = reason.sel({d: curves[d] for d in ("variant", "damping") if d in curves.coords})
    table = xr.Dataset(columns).reset_coords(drop=True)
    table = table.drop_vars([c for c in table.coords if c not in table.dims])
    dims = [d for d in RUN_DIMS if d in peak.dims]
    frame = table.to_dataframe(dim_order=dims).reset_index()[[*dims, *columns]]
    frame.attrs = {"units": {im.name: im.attrs.get("units", ""), peak.name: peak.attrs.get("units", "")},
                   "location": curves.attrs["location"]}
    return frame
