"""The ground motions of a campaign: records read once, time-scaled, put on the analysis grid."""
from __future__ import annotations

import math

import numpy as np

from .._errors import SeisframeError
from ..records import factor_to_pga, factor_to_sa, on_grid, read_record, resample, time_scale

__all__ = ["read_inputs", "time_grid", "unit_ground", "scale_factors"]


def read_inputs(campaign_file):
    """The campaign's records (m/s^2), with the time-axis factor of [scale] applied."""
    c = campaign_file.campaign
    out = []
    for i, spec in enumerate(c.records):
        record = read_record(campaign_file.resolve(spec.file), name=spec.name, units=spec.units, channel=spec.channel)
        out.append(time_scale(record, c.scale.time) if c.scale.time != 1.0 else record)
    return out


def time_grid(analysis, records):
    """The step (s) and number of steps of a dynamic run."""
    dt = analysis.dt if analysis.dt is not None else (min(r.dt for r in records) if records else None)
    if dt is None:
        raise SeisframeError("analysis.dt: needed when the campaign has no [[records]]")
    duration = analysis.duration if analysis.duration is not None else (
        max(r.duration for r in records) if records else None)
    if duration is None:
        raise SeisframeError("analysis.duration: needed when the campaign has no [[records]]")
    n_steps = int(math.floor(duration / dt + 1e-9))
    if n_steps < 1:
        raise SeisframeError(f"analysis.duration: {duration} s is shorter than one step of {dt} s")
    return dt, n_steps


def unit_ground(records, dt, n_steps):
    """Each record at t = k dt (k = 0..n_steps), anti-alias resampled when dt is coarser, unscaled."""
    out = np.zeros((len(records), n_steps + 1))
    for i, record in enumerate(records):
        source = resample(record, dt) if dt > record.dt * (1 + 1e-9) else record
        out[i] = on_grid(source, dt, n_steps)
    return out


def scale_factors(scale, records, first_period):
    """Factor applied to each record at each scale target: (n_scale, n_record).

    Parameters
    ----------
    scale : ScaleSpec
    records : list of Record
    first_period : float
        The variant's first-mode period, s: the default T of Sa scaling.
    """
    values = scale.values
    out = np.empty((len(values), len(records)))
    for j, record in enumerate(records):
        for i, target in enumerate(values):
            if scale.kind == "factor":
                out[i, j] = target
            elif scale.kind == "pga":
                out[i, j] = factor_to_pga(record, target)
            else:
                period = scale.period if scale.period is not None else first_period
                if not np.isfinite(period):
                    raise SeisframeError("scale.period: the frame has no flexible mode; give period")
                out[i, j] = factor_to_sa(record, target, period)
    return out
