"""Processing and scaling of records: pure functions, each returning a new `Record`.

Acceleration is in m/s^2, times and time steps in s, frequencies in Hz throughout.  The filters are
zero-phase Butterworth filters (`scipy.signal.sosfiltfilt`, forward and backward: the effective order
is twice ``order`` and the gain at a corner frequency is 1/2, -6 dB). scipy.signal is imported by the
functions that filter or taper, not with the module: it costs ~0.5 s and most campaigns use neither.
"""

import dataclasses
import math

import numpy as np

from seisframe._errors import SeisframeError

from ._spectrum import response_spectrum

__all__ = [
    "remove_mean",
    "baseline_correct",
    "taper",
    "bandpass",
    "resample",
    "time_scale",
    "on_grid",
    "pga",
    "factor_to_pga",
    "factor_to_sa",
    "scale",
]

_ANTI_ALIAS = 0.8  # low-pass corner, fraction of the new Nyquist frequency, when resampling down


def _with(record, acceleration, dt=None):
    """A copy of ``record`` with new samples (and step)."""
    return dataclasses.replace(record, acceleration=acceleration, dt=record.dt if dt is None else dt)


def _positive(record, what, value, unit):
    """``float(value)``, or an error unless finite and > 0."""
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise SeisframeError(f"record {record.name!r}: {what} {value!r} {unit} is not positive")
    return value


def remove_mean(record):
    """Subtract the mean acceleration (m/s^2)."""
    return _with(record, record.acceleration - record.acceleration.mean())


def baseline_correct(record, order=1):
    """Subtract the least-squares polynomial of degree ``order`` in time from the acceleration.

    Parameters
    ----------
    record : Record
    order : int, optional
        Polynomial degree, 0 <= order < npts (0 is `remove_mean`; default 1, a linear trend).
    """
    if int(order) != order or not 0 <= order < record.npts:
        raise SeisframeError(
            f"record {record.name!r}: baseline order {order!r} is not in 0..{record.npts - 1}"
        )
    t = record.time
    trend = np.polynomial.Polynomial.fit(t, record.acceleration, int(order))(t)
    return _with(record, record.acceleration - trend)


def taper(record, fraction=0.05):
    """Cosine (Tukey) taper over ``fraction`` of the duration at each end.

    Parameters
    ----------
    record : Record
    fraction : float, optional
        Tapered fraction of the record at each end, 0 <= fraction <= 0.5 (default 0.05); the first
        and last samples become 0.
    """
    if not 0.0 <= fraction <= 0.5:
        raise SeisframeError(f"record {record.name!r}: taper fraction {fraction!r} is not in [0, 0.5]")
    from scipy.signal.windows import tukey

    window = tukey(record.npts, alpha=2.0 * fraction)
    return _with(record, record.acceleration * window)


def _filter(record, sos):
    """Zero-phase filtering by second-order sections ``sos``."""
    padlen = 3 * (2 * len(sos) + 1)
    if record.npts <= padlen:
        raise SeisframeError(
            f"record {record.name!r}: {record.npts} samples are too few to filter (need > {padlen})"
        )
    from scipy.signal import sosfiltfilt

    return sosfiltfilt(sos, record.acceleration, padlen=padlen)


def bandpass(record, low, high, order=4):
    """Zero-phase Butterworth band-pass filter.

    Parameters
    ----------
    record : Record
    low, high : float
        Corner frequencies, Hz, ``0 < low < high < 1 / (2 dt)``.
    order : int, optional
        Butterworth order of each pass (default 4).
    """
    nyquist = 0.5 / record.dt
    if not 0.0 < low < high < nyquist:
        raise SeisframeError(
            f"record {record.name!r}: band {low!r}..{high!r} Hz is not inside 0..{nyquist:g} Hz (Nyquist)"
        )
    from scipy.signal import butter

    sos = butter(order, [low, high], btype="bandpass", fs=1.0 / record.dt, output="sos")
    return _with(record, _filter(record, sos))


def resample(record, dt):
    """Resample to the time step ``dt`` (s) by linear interpolation.

    Going down (``dt`` larger than the record's) the record is first low-passed (zero-phase
    Butterworth, order 4) at 0.8 times the new Nyquist frequency ``1 / (2 dt)``.  The new record has
    the samples ``t = k dt`` that lie within the old duration.
    """
    dt = _positive(record, "time step", dt, "s")
    acc = record.acceleration
    if dt > record.dt:
        corner = _ANTI_ALIAS * 0.5 / dt
        from scipy.signal import butter

        sos = butter(4, corner, btype="lowpass", fs=1.0 / record.dt, output="sos")
        acc = _filter(record, sos)
    n = int(math.floor(record.duration / dt * (1.0 + 1e-12))) + 1
    if n < 2:
        raise SeisframeError(f"record {record.name!r}: a step of {dt:g} s cannot resample it: its "
                             f"{record.duration:g} s would leave {n} sample")
    return _with(record, np.interp(np.arange(n) * dt, record.time, acc), dt=dt)


def time_scale(record, factor):
    """Scale the time axis (similitude): ``dt *= factor``, acceleration unchanged.

    ``factor`` > 0 is the campaign's ``[scale] time`` (e.g. 0.125 for the paper's 1/8 model); the
    duration scales by ``factor``, the PGA stays.
    """
    factor = _positive(record, "time factor", factor, "")
    return _with(record, record.acceleration, dt=record.dt * factor)


def on_grid(record, dt, n_steps):
    """Acceleration (m/s^2) at ``t = k dt``, ``k = 0..n_steps``: linear interpolation, 0 after the end.

    Parameters
    ----------
    record : Record
    dt : float
        Step of the grid, s (> 0).
    n_steps : int
        Number of steps; the result has ``n_steps + 1`` samples.

    Returns
    -------
    numpy.ndarray
        float64, shape ``(n_steps + 1,)``; exactly 0.0 where ``t`` exceeds the record's duration.
    """
    dt = _positive(record, "grid step", dt, "s")
    if int(n_steps) != n_steps or n_steps < 0:
        raise SeisframeError(
            f"record {record.name!r}: number of steps {n_steps!r} is not a whole number >= 0"
        )
    t = np.arange(int(n_steps) + 1) * dt
    return np.interp(t, record.time, record.acceleration, right=0.0)


def pga(record):
    """Peak ground acceleration max|a|, m/s^2."""
    return float(np.max(np.abs(record.acceleration)))


def scale(record, factor):
    """The record with its acceleration multiplied by ``factor``."""
    return _with(record, record.acceleration * float(factor))


def _factor(record, target, achieved, what):
    """``target / achieved`` with the checks shared by the scaling helpers."""
    target = float(target)
    if not (math.isfinite(target) and target >= 0.0):
        raise SeisframeError(f"record {record.name!r}: target {what} {target!r} m/s^2 is not >= 0")
    if achieved == 0.0:
        raise SeisframeError(f"record {record.name!r}: {what} is 0, it cannot be scaled to a target")
    return target / achieved


def factor_to_pga(record, target):
    """Factor that scales the record to the peak ground acceleration ``target`` (m/s^2)."""
    return _factor(record, target, pga(record), "PGA")


def factor_to_sa(record, target, period, damping=0.05):
    """Factor that scales the record to the spectral acceleration ``Sa(period, damping) = target``.

    Parameters
    ----------
    record : Record
    target : float
        Target pseudo-spectral acceleration, m/s^2.
    period : float
        Period, s (>= 0).
    damping : float, optional
        Damping ratio (default 0.05).

    Returns
    -------
    float
        ``target / Sa``: Sa is linear in the factor, so the scaled record hits the target to round-off.
    """
    sa = response_spectrum(record.acceleration, record.dt, [period], damping)["sa"][0]
    return _factor(record, target, sa, f"Sa({period:g} s)")
