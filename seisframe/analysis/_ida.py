"""Incremental dynamic analysis: each record's curve of peak response against intensity measure, and
the fractiles of the response over the records at each scale level."""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..vocabulary import OK, RUN_DIMS
from ._measure import intensity_measure
from ._select import at_location, peak_variable, select_runs

__all__ = ["FRACTILES", "ida_curves", "ida_fractiles", "stopped_percentile"]

FRACTILES = (16, 50, 84)
"""The fractiles over the records of the response at each scale level, %."""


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


def _in_order(data):
    """`data` with its run axes first, in `RUN_DIMS` order, and the scale ascending."""
    data = data.transpose(*[d for d in RUN_DIMS if d in data.dims], ...)
    return data.isel(scale=np.argsort(data["scale"].values.astype(float), kind="stable"))


def ida_curves(ds, quantity="peak_displacement", *, node=None, support=None, axis="x", variant=None, damping=None,
               measure="auto", select=None):
    """The IDA curves of a result: every record's peak response against the intensity measure, over the
    ascending scale levels, each curve ending at the run before its first run that is not ``ok``.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    quantity : str
        A peak variable (``peak_displacement``) or its quantity (``displacement``).
    node, support, axis, select
        The location on the variable (see `at_location`): a node (or support), the component ``x`` or
        ``y``, and any other dimension it has as ``{dim: value}``.
    variant : int, optional
        The variant's index; None keeps every variant.
    damping : float, optional
        A damping value as the result stores it (a ratio); None keeps every one.
    measure : str
        The intensity measure (`intensity_measure`), default ``auto``: the scale axis's kind.

    Returns
    -------
    xarray.Dataset
        Along (variant, damping, scale, record), the scale ascending, those chosen dropped:

        - ``im`` (variant, scale, record): the intensity measure, in its units;
        - ``peak``: each run's stored peak (NaN for a run not ok), in the quantity's units;
        - ``response``: ``peak`` on the curve, NaN from the record's first run not ok on;
        - ``status``; ``on_curve`` (bool): the run is on its record's curve;
        - ``last_ok`` (variant, damping, record): index along scale of the curve's last point (-1:
          the lowest scale is not ok); ``stopped``: the curve stops before the highest scale.

        Attributes ``quantity``, ``location``, ``measure``.
    """
    peaks = at_location(peak_variable(ds, quantity), node, support, axis, select)
    status = select_runs(ds["status"].astype(str), ds, variant, damping)
    peaks = select_runs(peaks, ds, variant, damping)
    im = select_runs(intensity_measure(ds, measure), ds, variant)
    peaks, status, im = _in_order(peaks), _in_order(status), _in_order(im)
    on_curve = (status == OK).astype(int).cumprod("scale").astype(bool)
    response = peaks.where(on_curve)
    response.attrs = dict(peaks.attrs)
    curves = xr.Dataset({
        "im": im, "peak": peaks, "response": response, "status": status, "on_curve": on_curve,
        "last_ok": on_curve.sum("scale") - 1, "stopped": ~on_curve.isel(scale=-1, drop=True)})
    curves.attrs = {"quantity": str(peaks.name), "location": peaks.attrs.get("location", ""), "measure": str(im.name)}
    return curves


def ida_fractiles(source, fractiles=FRACTILES, **selection):
    """The fractiles over the records of the response at each scale level, a stopped curve counting as
    an infinite response.

    Parameters
    ----------
    source : xarray.Dataset
        A result (then `selection` goes to `ida_curves`) or the curves `ida_curves` gave.
    fractiles : sequence of float
        Percent.
    **selection
        ``quantity``, ``node``, ``support``, ``axis``, ``variant``, ``damping``, ``measure``, ``select``.

    Returns
    -------
    xarray.Dataset
        - ``response`` (fractile, variant, damping, scale): the fractile, in the quantity's units
          (``numpy.percentile``'s linear interpolation; inf where it falls on or next to a stopped record);
        - ``im`` (variant, scale): the median over the records of the intensity measure at the level
          (the level's own value for a result scaled to PGA or Sa);
        - ``stopped`` (variant, damping, scale): records whose curve has stopped at or below the level.
    """
    curves = source if "on_curve" in source else ida_curves(source, **selection)
    infinite = curves["response"].where(curves["on_curve"], np.inf)
    levels = xr.DataArray(np.asarray(fractiles, dtype=float), dims="fractile",
                          attrs={"units": "%", "long_name": "fractile over the records"})
    response = xr.concat([xr.apply_ufunc(stopped_percentile, infinite, kwargs={"q": q}, input_core_dims=[["record"]])
                          for q in levels.values], dim=levels)
    response.attrs = dict(curves["response"].attrs)
    out = xr.Dataset({"response": response, "im": curves["im"].median("record", keep_attrs=True),
                      "stopped": (~curves["on_curve"]).sum("record")})
    out.attrs = dict(curves.attrs)
    return out.assign_coords(fractile=levels)
