"""The ground motions of a campaign: records read once, processed, time-scaled, put on the analysis grid."""
from __future__ import annotations

import math
import warnings

import numpy as np

from .._errors import SeisframeError, SeisframeWarning
from ..records import (Record, arias_intensity_history, arias_time, bandpass, baseline_correct, factor_to_pga, factor_to_sa, intensity_measures, on_grid,
                       read_record, remove_mean, resample, response_spectrum, taper, time_scale)

__all__ = ["read_inputs", "is_vertical", "VERTICAL", "applied_measures", "InputFilteredWarning", "processing_note", "time_grid", "unit_ground", "scale_factors", "input_measures",
           "DEFAULT_SPECTRUM_PERIODS"]

DEFAULT_SPECTRUM_PERIODS = np.geomspace(0.01, 10.0, 100)
"""Periods of the stored response spectrum, s, unless [output] spectrum_periods says otherwise."""


def _process(record, processing):
    """Apply the [processing] steps, in their documented order."""
    if processing.remove_mean:
        record = remove_mean(record)
    if processing.baseline is not None:
        record = baseline_correct(record, processing.baseline)
    if processing.taper > 0:
        record = taper(record, processing.taper)
    if processing.bandpass is not None:
        record = bandpass(record, *processing.bandpass, order=processing.filter_order)
    return record


def processing_note(processing, time_factor):
    """One line that says what was done to every record (kept in the result's attributes)."""
    steps = []
    if processing.remove_mean:
        steps.append("mean removed")
    if processing.baseline is not None:
        steps.append(f"baseline of degree {processing.baseline} removed")
    if processing.taper > 0:
        steps.append(f"cosine taper of {processing.taper:g} at each end")
    if processing.bandpass is not None:
        low, high = processing.bandpass
        steps.append(f"band-pass {low:g}-{high:g} Hz (zero-phase Butterworth, order {processing.filter_order})")
    if time_factor != 1.0:
        steps.append(f"time axis x {time_factor:g}")
    steps.append("resampled to the analysis step (anti-aliased going down)" if processing.resample
                 else "linearly interpolated to the analysis step")
    return "; ".join(steps)


VERTICAL = ("UP", "DWN", "DOWN", "UD", "V", "VER", "VERT", "Z")
"""Components that a record's own metadata (the AT2 header line, K-NET's ``UD``) names vertical; a
three-letter SEED channel code (ObsPy) is vertical when it ends in Z (``HNZ``)."""


def is_vertical(record) -> bool:
    """Whether the record's metadata says it is a vertical component."""
    component = str(record.metadata.get("component", "")).strip().upper()
    return component in VERTICAL or (len(component) == 3 and component.isalpha() and component.endswith("Z"))


def read_inputs(campaign_file):
    """The campaign's records (m/s^2): read, processed as [processing] says, time-scaled by [scale] time.

    Raises
    ------
    SeisframeError
        For a record that its file calls vertical while the campaign does not set its direction.
    """
    c = campaign_file.campaign
    out = []
    for i, spec in enumerate(c.records):
        record = read_record(campaign_file.resolve(spec.file), name=spec.name, units=spec.units, channel=spec.channel)
        if spec.direction is None and is_vertical(record):
            raise SeisframeError(
                f"records[{i}].direction: {spec.file} is a vertical component by its own metadata (component "
                f"{record.metadata.get('component')!r}); set direction = \"y\" "
                "to shake the frame vertically, or \"x\" to apply it horizontally anyway")
        record = _process(record, c.processing)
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
        longest = max(records, key=lambda r: r.duration) if analysis.duration is None else None
        source = "" if longest is None else (
            f" (the longest record's, {longest.name!r}: {longest.npts} sample(s); give analysis.duration)")
        raise SeisframeError(f"analysis.duration: {duration:g} s{source} is shorter than one step of {dt:g} s")
    return dt, n_steps


def unit_ground(records, dt, n_steps, anti_alias=True):
    """Each record at t = k dt (k = 0..n_steps), unscaled; resampled with an anti-alias filter when dt
    is coarser than the record's step (and `anti_alias`), then interpolated linearly; 0 after its end."""
    out = np.zeros((len(records), n_steps + 1))
    for i, record in enumerate(records):
        source = resample(record, dt) if anti_alias and dt > record.dt * (1 + 1e-9) else record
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


FILTERED = 0.02
"""The part of a record's PGA or Arias intensity a coarse step may filter out without a warning."""


class InputFilteredWarning(SeisframeWarning):
    """The analysis step is coarser than a record's: the frame feels less than the file holds."""


class InputTruncatedWarning(SeisframeWarning):
    """The analysis ends before a record's strong motion does: the frame feels less than the file holds."""


def _arias_until(record, time):
    """The part of a record's Arias intensity felt until `time` (s), and the time (s) its 95 % is reached."""
    arias = arias_intensity_history(record)
    if arias[-1] == 0.0:
        return 1.0, 0.0
    felt = np.interp(time, np.arange(len(arias)) * record.dt, arias) / arias[-1]
    return float(felt), arias_time(record, 0.95)


def _warn_truncated(campaign_file, records, end):
    """One line when the analysis, ending at `end` (s), ends before the strong motion of some records does
    (95 % of their Arias intensity, the end of their significant duration D5-95)."""
    cut = []
    for record in records:
        if end < record.duration:
            felt, t95 = _arias_until(record, end)
            if end < t95:
                cut.append((record.name, felt, t95))
    if not cut:
        return
    names = ", ".join(repr(name) for name, _, _ in cut[:3]) + (f" and {len(cut) - 3} more" if len(cut) > 3 else "")
    least = min(felt for _, felt, _ in cut)
    longest = max(t95 for _, _, t95 in cut)
    warnings.warn_explicit(
        f"the analysis ends at {end:g} s, before the strong motion (95 % of the Arias intensity) of "
        f"{len(cut)} record(s), {names}: the frame feels as little as {least:.1%} of one's Arias intensity "
        f"while scale factors and intensity measures are of the whole records; analysis.duration = "
        f"{math.ceil(longest):g} s keeps every one (or leave it out: the longest record's)",
        InputTruncatedWarning, filename=str(campaign_file.path), lineno=0, module="seisframe")


def applied_measures(campaign_file, records, unit, dt):
    """Intensity measures of each record as the frame feels it (dict of name → (n_record,)): on the
    analysis grid after resampling, up to the record's end or the analysis' duration; a warning (one
    line) for each record the step filters by more than `FILTERED` of its PGA or Arias intensity, and for
    each the duration cuts by more than that of its Arias intensity."""
    found = []
    for record, row in zip(records, unit):
        n = min(len(row), int(math.floor(record.duration / dt + 1e-9)) + 1)
        applied = intensity_measures(Record(name=record.name, dt=dt, acceleration=row[:max(n, 2)]))
        found.append(applied)
        if dt > record.dt * (1 + 1e-9):
            whole, kept = intensity_measures(record), intensity_measures(resample(record, dt))
            if min(kept["pga"] / whole["pga"], kept["arias"] / whole["arias"]) >= 1.0 - FILTERED:
                continue
            warnings.warn_explicit(
                f"record {record.name!r}: the analysis step {dt:g} s is coarser than its {record.dt:g} s: the "
                f"step keeps {kept['pga'] / whole['pga']:.1%} of its PGA and {kept['arias'] / whole['arias']:.1%} "
                f"of its Arias intensity (the rest is filtered out; the result's applied_* are what the frame "
                f"felt); a step of {record.dt:g} s applies it whole",
                InputFilteredWarning, filename=str(campaign_file.path), lineno=0, module="seisframe")
    if records:
        _warn_truncated(campaign_file, records, (unit.shape[1] - 1) * dt)
    return {k: np.array([m[k] for m in found]) for k in found[0]} if found else {}


def input_measures(records, periods):
    """Intensity measures (dict of name → (n_record,)) and 5 % spectra (n_record, n_period, m/s^2) of
    the unscaled inputs: what each record is before the scale axis multiplies it."""
    measures = [intensity_measures(r) for r in records]
    table = {k: np.array([m[k] for m in measures]) for k in measures[0]} if measures else {}
    spectra = np.array([response_spectrum(r.acceleration, r.dt, periods)["sa"] for r in records])
    return table, spectra
