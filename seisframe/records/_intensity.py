"""Intensity measures of a ground-acceleration record.

The record is taken as it is (no mean removal or baseline correction inside): these measures
describe the input the frame receives.  Process the record first (`remove_mean`,
`baseline_correct`, `bandpass`) if its integrals drift.  Integrals are trapezoidal on the samples.
"""

import math

import numpy as np

from ._process import pga
from ._read import STANDARD_GRAVITY

__all__ = ["intensity_measures", "arias_intensity_history", "arias_time"]


def _cumulative_trapezoid(y, dx):
    """``scipy.integrate.cumulative_trapezoid(y, dx=dx, initial=0.0)``, the same arithmetic (so the same
    bits) without importing scipy.integrate, which pulls in scipy.special and scipy.optimize (~0.3 s)."""
    out = np.empty(len(y))
    out[0] = 0.0
    np.cumsum(dx * (y[1:] + y[:-1]) / 2.0, out=out[1:])
    return out


def arias_intensity_history(record):
    """The Arias intensity accumulated up to each sample, ``pi / (2 g) * integral_0^t a^2 dt``, m/s."""
    return math.pi / (2.0 * STANDARD_GRAVITY) * _cumulative_trapezoid(record.acceleration ** 2, record.dt)


def arias_time(record, fraction):
    """The first time (s) at which the record has `fraction` of its Arias intensity (0 for no motion)."""
    arias = arias_intensity_history(record)
    return 0.0 if arias[-1] == 0.0 else float(_crossing(arias, record.dt, fraction * arias[-1]))


def intensity_measures(record):
    """Peak values, Arias intensity, significant duration and CAV of a record.

    Parameters
    ----------
    record : Record

    Returns
    -------
    dict of float
        ``pga`` max|a| (m/s^2); ``pgv`` max|v| (m/s) and ``pgd`` max|d| (m), ``v`` and ``d`` the
        trapezoidal integrals of ``a`` from rest at ``t = 0``; ``arias`` the Arias intensity
        ``pi / (2 g) * integral a^2 dt`` (m/s, ``g = 9.80665 m/s^2``); ``d5_95`` the significant
        duration (s) between 5 % and 95 % of the Arias intensity (0 for a record of no motion);
        ``cav`` the cumulative absolute velocity ``integral |a| dt`` (m/s).
    """
    a, dt = record.acceleration, record.dt
    velocity = _cumulative_trapezoid(a, dt)
    displacement = _cumulative_trapezoid(velocity, dt)
    arias = arias_intensity_history(record)
    return {
        "pga": pga(record),
        "pgv": float(np.max(np.abs(velocity))),
        "pgd": float(np.max(np.abs(displacement))),
        "arias": float(arias[-1]),
        "d5_95": float(_significant_duration(arias, dt, 0.05, 0.95)),
        "cav": float(np.sum(np.abs(a[1:]) + np.abs(a[:-1])) * 0.5 * dt),
    }


def _significant_duration(cumulative, dt, start, end):
    """Time (s) between the fractions ``start`` and ``end`` of the non-decreasing ``cumulative``."""
    total = cumulative[-1]
    if total == 0.0:
        return 0.0
    return _crossing(cumulative, dt, end * total) - _crossing(cumulative, dt, start * total)


def _crossing(cumulative, dt, level):
    """First time (s) at which the piecewise-linear ``cumulative`` reaches ``level``."""
    k = int(np.searchsorted(cumulative, level, side="left"))
    if k == 0:
        return 0.0
    below, above = cumulative[k - 1], cumulative[k]
    return (k - 1 + (level - below) / (above - below)) * dt
