"""Incremental dynamic analysis: each record's curve of peak response against intensity measure, and
the fractiles of the response over the records at a common intensity: at each scale level where every
record has the level's IM (the measure the result was scaled to), else on a grid of IM along which each
record's curve is interpolated (the IM-based fractiles of Vamvatsikos & Cornell 2002, "Incremental
dynamic analysis", Earthquake Engng Struct. Dyn. 31(3))."""
from __future__ import annotations

import numpy as np
import xarray as xr

from .._errors import SeisframeError
from ..vocabulary import OK, RUN_DIMS
from ._measure import intensity_measure
from ._select import at_location, peak_variable, select_runs

__all__ = ["FRACTILES", "GRID_POINTS", "ida_curves", "ida_fractiles", "stopped_percentile", "curve_at"]

FRACTILES = (16, 50, 84)
"""The fractiles over the records of the response at a common intensity, %."""

GRID_POINTS = 101
"""Points of the grid of IM, from 0 to the highest IM on a curve, at which `ida_fractiles` takes the
fractiles when the records' IMs differ at a level."""

SAME_IM = 1e-9
"""Relative difference under which the records of a level share its IM (fractiles per level)."""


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


def _by_intensity(data, im):
    """`data` in run order (`_in_order`), each record's runs along ``scale`` sorted by their intensity `im`
    (an adaptive IDA's, the scale axis its runs' index); ``scale`` is then the rank along the curve."""
    im = _in_order(im)
    order = xr.DataArray(np.argsort(im.values, axis=im.get_axis_num("scale"), kind="stable"), dims=im.dims)
    return _in_order(data).isel(scale=order).assign_coords(scale=im["scale"].values)


def ida_curves(ds, quantity="peak_displacement", *, node=None, support=None, axis="x", variant=None, damping=None,
               measure="auto", select=None):
    """The IDA curves of a result: every record's peak response against the intensity measure, over the
    ascending scale levels, each curve ending at the run before its first run that is not ``ok`` (a
    collapsed run ends it: the flatline). Of an adaptive IDA (``[scale] ida``) each record's runs are
    put in the order of their intensities (the ``scale`` axis is then the rank along the curve).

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

        - ``im`` (variant, scale, record): the intensity measure, in its units (of an adaptive IDA
          (variant, damping, scale, record): each damping hunts at its own intensities);
        - ``peak``: each run's stored peak (NaN for a run diverged or failed; a collapsed run's is what it
          reached), in the quantity's units;
        - ``response``: ``peak`` on the curve, NaN from the record's first run not ok on (a collapsed
          run ends its record's curve: the flatline);
        - ``status``; ``on_curve`` (bool): the run is on its record's curve;
        - ``last_ok`` (variant, damping, record): index along scale of the curve's last point (-1:
          the lowest scale is not ok); ``stopped``: the curve stops before the highest scale.

        Attributes ``quantity``, ``location``, ``measure``, ``scale_kind`` (the scale's kind: ``ida`` for
        an adaptive IDA).
    """
    peaks = at_location(peak_variable(ds, quantity), node, support, axis, select)
    status = select_runs(ds["status"].astype(str), ds, variant, damping)
    peaks = select_runs(peaks, ds, variant, damping)
    im = select_runs(intensity_measure(ds, measure), ds, variant, damping)
    if ds["scale"].attrs.get("kind") == "ida":  # an adaptive IDA: each record's runs by its intensity
        peaks, status, im = _by_intensity(peaks, im), _by_intensity(status, im), _by_intensity(im, im)
    else:
        peaks, status, im = _in_order(peaks), _in_order(status), _in_order(im)
    on_curve = (status == OK).astype(int).cumprod("scale").astype(bool)
    response = peaks.where(on_curve)
    response.attrs = dict(peaks.attrs)
    curves = xr.Dataset({
        "im": im, "peak": peaks, "response": response, "status": status, "on_curve": on_curve,
        "last_ok": on_curve.sum("scale") - 1, "stopped": ~on_curve.isel(scale=-1, drop=True)})
    curves.attrs = {"quantity": str(peaks.name), "location": peaks.attrs.get("location", ""), "measure": str(im.name),
                    "scale_kind": str(ds["scale"].attrs.get("kind", "factor"))}
    return curves


def curve_at(grid, im, response, on_curve, record="", measure="IM"):
    """One record's IDA curve at given intensities: linear in IM between its points, from (0, 0);
    infinite beyond the last point of a curve that stops (its next run is not ok), NaN beyond the last
    point of one that does not (not run that high).

    Parameters
    ----------
    grid : ndarray
        IMs, ascending, in the units of `im`.
    im, response : ndarray
        (scale,): the record's IM and response at each level, the scale ascending.
    on_curve : ndarray of bool
        (scale,): the run is on the curve (True up to the curve's last point).
    record, measure : str
        For the message.

    Returns
    -------
    ndarray
        (grid,): the response, in its units.

    Raises
    ------
    SeisframeError
        The IM does not grow along the curve (a measure that does not scale, as the duration).
    """
    points = np.asarray(on_curve, dtype=bool)
    xp = np.concatenate([[0.0], im[points]])
    if (np.diff(xp) <= 0.0).any():
        j = int(np.argmax(np.diff(xp) <= 0.0))
        raise SeisframeError(f"{measure} of record {record} does not grow with the scale ({xp[j]:.4g} then "
                             f"{xp[j + 1]:.4g}): no IDA fractiles at a common intensity (use a measure that scales)")
    values = np.interp(grid, xp, np.concatenate([[0.0], response[points]]))
    values[grid > xp[-1]] = np.nan if points[-1] else np.inf
    return values


def _fractiles_on_grid(im, response, on_curve, grid, fractiles, records, measure):
    """(scale, record) curves -> the fractiles (fractile, grid), NaN where a record's curve is not known,
    and the records stopped at or below each IM (grid,)."""
    values = np.stack([curve_at(grid, im[:, r], response[:, r], on_curve[:, r], records[r], measure)
                       for r in range(im.shape[1])], axis=-1)
    band = np.stack([stopped_percentile(values, q) for q in fractiles])
    band[:, np.isnan(values).any(axis=-1)] = np.nan
    return band, np.isinf(values).sum(axis=-1)


def _same_im_at_levels(im):
    """Every record has its level's IM (to `SAME_IM`), the fractiles per level are at one IM."""
    level = im.median("record")
    return bool((np.abs(im - level) <= SAME_IM * np.abs(level)).all())


def _per_level(curves, levels):
    """The fractiles over the records at each scale level, the records sharing the level's IM."""
    infinite = curves["response"].where(curves["on_curve"], np.inf)
    response = xr.concat([xr.apply_ufunc(stopped_percentile, infinite, kwargs={"q": q}, input_core_dims=[["record"]])
                          for q in levels.values], dim=levels)
    out = xr.Dataset({"response": response, "im": curves["im"].median("record", keep_attrs=True),
                      "stopped": (~curves["on_curve"]).sum("record")})
    out.attrs["fractiles_at"] = "scale"
    return out


def _on_grid(curves, levels):
    """The fractiles over the records at a grid of IM, each record's curve interpolated on it."""
    on_ok = curves["im"].where(curves["on_curve"])
    top = float(on_ok.max()) if bool(on_ok.notnull().any()) else float(curves["im"].max())
    grid = np.linspace(0.0, top, GRID_POINTS)
    kwargs = dict(grid=grid, fractiles=levels.values, records=[str(r) for r in curves["record"].values],
                  measure=curves.attrs["measure"])
    response, stopped = xr.apply_ufunc(
        _fractiles_on_grid, curves["im"], curves["response"], curves["on_curve"], kwargs=kwargs, vectorize=True,
        input_core_dims=[["scale", "record"]] * 3, output_core_dims=[["fractile", "im"], ["im"]])
    attrs = dict(curves["im"].attrs, long_name=f"{curves['im'].attrs.get('long_name', curves.attrs['measure'])}: "
                 "the common intensity at which the records' curves are interpolated")
    out = xr.Dataset({"response": response.transpose("fractile", ...), "stopped": stopped},
                     coords={"im": ("im", grid, attrs)})
    out.attrs["fractiles_at"] = "im"
    return out


def _levels(fractiles):
    """The fractiles as a ``fractile`` coordinate, %; a string (a quantity given as the fractiles) refused."""
    if isinstance(fractiles, str):
        raise SeisframeError(f"fractiles: {fractiles!r} is not a sequence of percents (the quantity is the "
                             "second argument, or quantity=)")
    return xr.DataArray(np.asarray(fractiles, dtype=float), dims="fractile",
                        attrs={"units": "%", "long_name": "fractile over the records"})


def ida_fractiles(source, quantity="peak_displacement", *, fractiles=FRACTILES, **selection):
    """The fractiles over the records of the response at a common intensity, a stopped curve counting as
    an infinite response.

    Where every record has the same IM at each scale level (the measure the result was scaled to: ``sa``
    of an Sa scale, ``pga`` of a PGA scale), the fractiles are taken over the records' runs at each level
    (exact). Where the IM differs from record to record at a level (``sa_t1``, ``pgv``, any measure but
    the scaling one), the runs of a level are at different intensities: each record's curve is then
    interpolated (`curve_at`: linear in IM between its points, from (0, 0); infinite beyond the last
    point of a curve that stops) on `GRID_POINTS` IMs from 0 to the highest IM on a curve, and the
    fractiles are taken at each of them (the IM-based fractiles of Vamvatsikos & Cornell 2002).

    Parameters
    ----------
    source : xarray.Dataset
        A result (then `quantity` and `selection` go to `ida_curves`) or the curves `ida_curves` gave
        (then they are not used).
    quantity : str
        A peak variable (``peak_displacement``) or its quantity, as `ida_curves` takes it (second).
    fractiles : sequence of float
        Percent (keyword only).
    **selection
        ``node``, ``support``, ``axis``, ``variant``, ``damping``, ``measure``, ``select``.

    Returns
    -------
    xarray.Dataset
        Attribute ``fractiles_at``: ``scale`` (per level) or ``im`` (on the grid of IM). Per level:

        - ``response`` (fractile, variant, damping, scale): the fractile, in the quantity's units
          (``numpy.percentile``'s linear interpolation; inf where it falls on or next to a stopped record);
        - ``im`` (variant, scale): the level's IM (the median over its records, which share it);
        - ``stopped`` (variant, damping, scale): records whose curve has stopped at or below the level.

        On the grid of IM:

        - ``response`` (fractile, variant, damping, im): the fractile as above, NaN at an IM above the
          last point of a curve that does not stop (that record was not run so high);
        - ``im`` (im): the coordinate, the common intensity, in the measure's units;
        - ``stopped`` (variant, damping, im): records whose curve has stopped below the IM.

    Raises
    ------
    SeisframeError
        The IM varies from record to record and does not grow along a record's curve; `fractiles` is a
        string.
    """
    levels = _levels(fractiles)
    curves = source if "on_curve" in source else ida_curves(source, quantity, **selection)
    out = _per_level(curves, levels) if _same_im_at_levels(curves["im"]) else _on_grid(curves, levels)
    out["response"].attrs = dict(curves["response"].attrs)
    out.attrs.update(curves.attrs)
    return out.assign_coords(fractile=levels)
