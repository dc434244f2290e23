"""Analyses of a result dataset for notebooks and reports: intensity measures, IDA curves and their
fractiles, lognormal fragility functions, tables of peaks, the FEMA P695 collapse margin and the
pushover's properties. Each takes the dataset as ``xarray.open_dataset`` gives it and returns xarray or
pandas objects (the plots only draw them).

scipy is imported only when a fragility is fitted or evaluated, or a P695 margin computed.
"""
from ._fragility import (BETA_SPAN, FLAT, METHODS, Fragility, NotIdentifiedWarning, capacities, collapse_fragility,
                         fit_capacities, fit_stripes, fragility)
from ._ida import FRACTILES, GRID_POINTS, curve_at, ida_curves, ida_fractiles, stopped_percentile
from ._ida_summary import COLLAPSE_FRACTILES, ida_summary, ida_summary_lines
from ._measure import AUTO_MEASURE, MEASURE_NAMES, first_flexible_period, ida_measure, intensity_measure, scaling_period
from ._p695 import (BETA_RTR_MAX, BETA_STEP, MCE_OVER_DESIGN, QUALITY, SDCS, SSF_DUCTILITIES, SSF_PERIODS,
                    SSF_TABLE_7_1A, SSF_TABLE_7_1B, CollapseMargin, acceptable_acmr, collapse_intensities,
                    collapse_margin, mce_demand, median_collapse_intensity, record_to_record_dispersion,
                    spectral_shape_factor, total_dispersion)
from ._pushover import (PUSHOVER_PROPERTIES, ULTIMATE_FRACTION, PushoverProperties, fundamental_lateral_mode,
                        missing_properties, properties_dataset, pushover_ductility, pushover_point,
                        pushover_properties, ultimate_point)
from ._select import at_location, peak_variable, select_runs
from ._table import peak_table, run_table

__all__ = [
    "BETA_SPAN", "FLAT", "METHODS", "Fragility", "NotIdentifiedWarning", "capacities", "fit_capacities", "fit_stripes",
    "fragility", "collapse_fragility",
    "FRACTILES", "GRID_POINTS", "curve_at", "ida_curves", "ida_fractiles", "stopped_percentile",
    "COLLAPSE_FRACTILES", "ida_summary", "ida_summary_lines",
    "AUTO_MEASURE", "MEASURE_NAMES", "first_flexible_period", "ida_measure", "intensity_measure", "scaling_period",
    "BETA_RTR_MAX", "BETA_STEP", "MCE_OVER_DESIGN", "QUALITY", "SDCS", "SSF_DUCTILITIES", "SSF_PERIODS",
    "SSF_TABLE_7_1A", "SSF_TABLE_7_1B", "CollapseMargin", "acceptable_acmr", "collapse_intensities", "collapse_margin",
    "mce_demand", "median_collapse_intensity", "record_to_record_dispersion", "spectral_shape_factor",
    "total_dispersion",
    "PUSHOVER_PROPERTIES", "ULTIMATE_FRACTION", "PushoverProperties", "fundamental_lateral_mode", "missing_properties",
    "properties_dataset",
    "pushover_ductility", "pushover_point", "pushover_properties", "ultimate_point",
    "at_location", "peak_variable", "select_runs",
    "peak_table", "run_table",
]
