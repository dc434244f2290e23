"""The intensity measure of every scaled input of a result: (variant, scale, record), and of an adaptive
IDA (variant, damping, scale, record): each damping hunts on its own."""
from __future__ import annotations

import tomllib

import numpy as np
import xarray as xr

from .._errors import SeisframeError
from ..vocabulary import MEASURES, RUN_DIMS, SCALE_KINDS, attributes
from ._select import names, require_records

__all__ = ["MEASURE_NAMES", "AUTO_MEASURE", "intensity_measure", "ida_measure", "first_flexible_period", "scaling_period"]

AUTO_MEASURE = {"pga": "pga", "sa": "sa", "factor": "pga", "ida": "ida"}
"""The measure ``auto`` reads, by the kind of the scale axis (``ds.scale.attrs["kind"]``)."""

MEASURE_NAMES = ("auto", *MEASURES, "sa", "sa_t1")
"""What `intensity_measure` gives: ``auto``, a stored measure (``pga``, ``pgv``, ...), ``sa`` (the target
of a result scaled to Sa, at its scaling period) or ``sa_t1`` (Sa(T1, 5 %) from the stored spectrum)."""


def scaling_period(ds):
    """The period the campaign scaled Sa at, s, or None where it is each variant's first-mode period.

    Read from the scale axis's attribute ``period`` where the result stores one, else from the
    ``[scale] period`` of the campaign text (global attribute ``campaign``).

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    float or None
    """
    if "period" in ds["scale"].attrs:
        return float(ds["scale"].attrs["period"])
    try:
        period = tomllib.loads(ds.attrs.get("campaign", "")).get("scale", {}).get("period")
    except tomllib.TOMLDecodeError:
        period = None
    return None if period is None else float(period)


def first_flexible_period(ds):
    """The period of each variant's first flexible mode, s: 1 / ``frequency``, rigid-body modes skipped.

    Parameters
    ----------
    ds : xarray.Dataset
        A result with ``frequency`` (variant, mode), Hz; rigid modes are those counted by
        ``rigid_modes`` (variant) where stored, and those at 0 Hz.

    Returns
    -------
    xarray.DataArray
        (variant,), s.
    """
    if "frequency" not in ds:
        raise SeisframeError("sa_t1: the result stores no natural frequencies")
    frequency = ds["frequency"].transpose("variant", "mode").values
    rigid = ds["rigid_modes"].values.astype(int) if "rigid_modes" in ds else np.zeros(len(frequency), int)
    periods = []
    for i, (f, n) in enumerate(zip(frequency, rigid)):
        f = f[n:][np.isfinite(f[n:]) & (f[n:] > 0.0)]
        if not f.size:
            raise SeisframeError(f"sa_t1: variant {i} has no flexible mode")
        periods.append(1.0 / f[0])
    return xr.DataArray(np.array(periods), dims="variant", coords={"variant": ds["variant"].values},
                        attrs={"units": "s", "long_name": "period of the first flexible mode"})


def _spectrum_at(ds, period):
    """The stored 5 % spectrum of each unscaled record at `period` (variant,), interpolated linearly in
    the period: (variant, record), m/s^2."""
    if "spectrum" not in ds:
        raise SeisframeError("sa_t1: the result stores no spectrum")
    spectrum = ds["spectrum"].transpose("record", "period").values
    stored = ds["period"].values.astype(float)
    order = np.argsort(stored)
    stored, spectrum = stored[order], spectrum[:, order]
    for i, t in enumerate(period.values):
        if not stored[0] <= t <= stored[-1]:
            raise SeisframeError(f"sa_t1: T1 = {t:.4g} s of variant {i} is outside the stored spectrum's periods "
                                 f"({stored[0]:g} to {stored[-1]:g} s; see [output] spectrum_periods)")
    values = np.array([[np.interp(t, stored, row) for row in spectrum] for t in period.values])
    return xr.DataArray(values, dims=("variant", "record"))


def _in_run_order(data):
    """`data` with its run axes in `RUN_DIMS` order (variant, [damping,] scale, record)."""
    return data.transpose(*[d for d in RUN_DIMS if d in data.dims])


def _sa_first_mode(ds):
    """Sa(T1, 5 %) of every scaled input: |scale_factor| times the unscaled record's stored spectrum."""
    period = first_flexible_period(ds)
    sa = np.abs(ds["scale_factor"]) * _spectrum_at(ds, period)
    sa = _in_run_order(sa).assign_coords(first_period=period)
    sa.attrs = {"units": "m/s^2", "long_name": "Sa(T1, 5 %) of the scaled input, T1 the variant's first "
                "flexible-mode period (stored spectrum, linear in T)"}
    return sa.rename("sa_t1")


def _sa_target(ds):
    """The target Sa(T, 5 %) of a result scaled to Sa: the scale's value for every record."""
    kind = ds["scale"].attrs.get("kind", "factor")
    if kind != "sa":
        raise SeisframeError(f"measure 'sa': the scale of this result is {kind}, not sa; use sa_t1 (Sa at "
                             "the first-mode period from the stored spectrum)")
    period = scaling_period(ds)
    at = f"T = {period:g} s" if period is not None else "T1 of the variant"
    sa = (xr.ones_like(ds["scale_factor"]) * ds["scale"].astype(float)).transpose("variant", "scale", "record")
    sa.attrs = {"units": SCALE_KINDS["sa"][0], "long_name": f"Sa({at}, 5 %) of the scaled input (the scale's target)"}
    return sa.rename("sa")


def _ida_intensity(ds):
    """The intensity of each run of an adaptive IDA (``[scale] ida``), m/s^2, (variant, damping, scale, record)."""
    if "ida_intensity" not in ds:
        raise SeisframeError("measure 'auto': the scale of this result says ida, but it stores no ida_intensity")
    im = _in_run_order(ds["ida_intensity"]).copy()
    im.attrs = attributes("ida_intensity")
    return im.rename("ida_intensity")


def ida_measure(ds):
    """The measure an adaptive IDA hunts in, ``sa`` or ``pga`` (its campaign's ``[scale] ida`` measure);
    None for a result of another scale."""
    if ds["scale"].attrs.get("kind") != "ida":
        return None
    try:
        spec = tomllib.loads(ds.attrs.get("campaign", "")).get("scale", {}).get("ida", {})
    except tomllib.TOMLDecodeError:
        spec = {}
    return str(spec.get("measure", "sa"))


def intensity_measure(ds, measure="auto"):
    """The intensity measure of each scaled input of a result.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records (as ``xarray.open_dataset`` gives it).
    measure : str
        One of `MEASURE_NAMES`:

        - a stored measure of the scaled input (``pga`` m/s^2, ``pgv`` m/s, ``pgd`` m,
          ``arias_intensity`` m/s, ``significant_duration`` s, ``cav`` m/s), read as stored;
        - ``sa``: the target Sa(T, 5 %) of a result scaled to Sa, m/s^2, at the period it was scaled at
          (exact: the campaign scaled each record to it); of an adaptive IDA of Sa, its ``ida_intensity``;
        - ``sa_t1``: Sa(T1, 5 %), m/s^2, T1 = 1 / ``frequency`` of the variant's first flexible mode
          (rigid modes skipped): the stored spectrum of the unscaled record, interpolated linearly in
          the period (exact at a stored period), times ``|scale_factor|``; coordinate
          ``first_period`` (variant), s;
        - ``auto``: what the scale axis is (``ds.scale.attrs["kind"]``): ``pga`` for pga and factor,
          ``sa`` for sa, and for an adaptive IDA (``[scale] ida``) its ``ida_intensity``.

    Returns
    -------
    xarray.DataArray
        (variant, scale, record), named after the measure, with ``units`` and ``long_name``; of an
        adaptive IDA (variant, damping, scale, record), each damping's hunt at its own intensities.

    Raises
    ------
    SeisframeError
        A result without records, an unknown measure or one the result cannot give.
    """
    require_records(ds)
    kind = ds["scale"].attrs.get("kind", "factor")
    name = AUTO_MEASURE.get(kind, "pga") if measure == "auto" else measure
    if name == "sa" and ida_measure(ds) == "sa":  # an adaptive IDA of Sa: each run's Sa is its intensity
        return _ida_intensity(ds).rename("sa")
    if name == "sa":
        return _sa_target(ds)
    if name == "ida":
        return _ida_intensity(ds)
    if name == "sa_t1":
        return _sa_first_mode(ds)
    if name not in MEASURES:
        raise SeisframeError(f"measure '{measure}': unknown (one of {names(MEASURE_NAMES, limit=20)})")
    if name not in ds:
        raise SeisframeError(f"measure '{name}': the result does not store it")
    im = _in_run_order(ds[name]).copy()
    im.attrs = attributes(name)
    return im.rename(name)
