"""What an adaptive IDA found, one row a variant and damping: the records, how many collapsed within
``max_runs``, the fractiles of their collapse intensities (a record that never collapses counting as
above every one), and the runs the hunts used."""
from __future__ import annotations

import numpy as np
import pandas as pd

from .._errors import SeisframeError
from ._ida import stopped_percentile

__all__ = ["COLLAPSE_FRACTILES", "ida_summary", "ida_summary_lines"]

COLLAPSE_FRACTILES = (16, 50, 84)
"""The fractiles over the records of the collapse intensity, %."""


def ida_summary(ds):
    """The hunts of an adaptive IDA (``[scale] ida``), one row a variant and damping.

    Parameters
    ----------
    ds : xarray.Dataset
        A result with ``collapse_intensity`` (variant, damping, record) and ``ida_intensity`` (variant,
        damping, scale, record).

    Returns
    -------
    pandas.DataFrame
        Index (variant, damping); columns ``records``; ``collapsed``, the records whose hunt found a
        collapse within ``max_runs`` (a finite ``collapse_intensity``); ``p16``, ``median``, ``p84``,
        the fractiles over the records of the collapse intensity (``numpy.percentile``'s linear
        interpolation, a record that never collapses counting as infinite: inf where a fractile falls
        on or next to one), in the units of ``attrs["units"]``; ``runs``, the runs of the hunts in all,
        and ``fewest``, ``most``, those of one record's hunt.

    Raises
    ------
    SeisframeError
        The result is not of an adaptive IDA.
    """
    if "collapse_intensity" not in ds or "ida_intensity" not in ds:
        raise SeisframeError("not an adaptive IDA's result ([scale] ida): it stores no collapse_intensity")
    capacity = ds["collapse_intensity"].transpose("variant", "damping", "record")
    runs = np.isfinite(ds["ida_intensity"].transpose("variant", "damping", "record", "scale").values).sum(axis=-1)
    values = capacity.values
    rows = []
    for v, d in np.ndindex(values.shape[:2]):
        censored = np.where(np.isfinite(values[v, d]), values[v, d], np.inf)
        fractiles = [float(stopped_percentile(censored, q)) for q in COLLAPSE_FRACTILES]
        rows.append({"records": values.shape[2], "collapsed": int(np.isfinite(values[v, d]).sum()),
                     **dict(zip(("p16", "median", "p84"), fractiles)),
                     "runs": int(runs[v, d].sum()), "fewest": int(runs[v, d].min()), "most": int(runs[v, d].max())})
    index = pd.MultiIndex.from_product([capacity["variant"].values, capacity["damping"].values],
                                       names=["variant", "damping"])
    table = pd.DataFrame(rows, index=index)
    table.attrs["units"] = capacity.attrs.get("units", "")
    return table


def ida_summary_lines(ds):
    """`ida_summary` as the lines ``seisframe summary`` prints (none for a result of another scale)."""
    if "collapse_intensity" not in ds:
        return []
    table = ida_summary(ds)
    units = table.attrs["units"]

    def said(x):
        return "censored" if np.isinf(x) else f"{x:.4g}"

    shown = pd.DataFrame({
        "records": table["records"], "collapsed": table["collapsed"],
        **{f"{name} ({units})": table[column].map(said)
           for name, column in (("16 %", "p16"), ("median", "median"), ("84 %", "p84"))},
        "runs": table["runs"],
        "a record": [f"{a}" if a == b else f"{a}-{b}" for a, b in zip(table["fewest"], table["most"])]})
    return ["", "adaptive IDA: records, those that collapse within max_runs, the collapse intensity over the records "
            "(16 %, median, 84 %; censored: a fractile among the records that never collapse), runs used:",
            shown.to_string()]
