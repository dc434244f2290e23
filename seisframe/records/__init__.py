"""Ground-motion records: reading, processing, scaling, intensity measures and response spectra.

All quantities are SI: acceleration m/s^2, velocity m/s, displacement m, time s, frequency Hz.
"""

from ._intensity import arias_intensity_history, arias_time, intensity_measures
from ._process import (
    bandpass,
    baseline_correct,
    factor_to_pga,
    factor_to_sa,
    on_grid,
    pga,
    remove_mean,
    resample,
    scale,
    taper,
    time_scale,
)
from ._read import STANDARD_GRAVITY, UNITS, Record, read_record
from ._spectrum import response_spectrum

__all__ = [
    "Record",
    "read_record",
    "STANDARD_GRAVITY",
    "UNITS",
    "remove_mean",
    "baseline_correct",
    "taper",
    "bandpass",
    "resample",
    "time_scale",
    "on_grid",
    "scale",
    "pga",
    "factor_to_pga",
    "factor_to_sa",
    "intensity_measures",
    "arias_intensity_history",
    "arias_time",
    "response_spectrum",
]
