"""Plots of a result dataset: `seisframe plot RESULT KIND`.

Kinds: ``history`` (a response history with the input beneath), ``ida`` (incremental dynamic analysis
curves, against the intensity measure), ``fragility`` (a fitted lognormal fragility), ``spectrum`` (the
spectra of the scaled inputs against the target), ``shape`` (the deformed frame at one time), ``modes``
(the mode shapes of a modal result). matplotlib is imported only when drawing, and only its
``Figure`` with the Agg canvas (no pyplot); every PNG is written atomically.
"""
from ._api import KINDS, PlotOptions, default_output, draw, plot_result
from ._figure import DEFAULT_SIZE, DPI, new_figure, parse_size, save_figure
from ._frame import Geometry, auto_magnification, frame_geometry, frame_members, frame_size, member_chain
from ._history import History, history_data, plot_history
from ._fragility import fragility_data, plot_fragility
from ._ida import PERCENTILES, IdaCurves, ida_curves, plot_ida, stopped_percentile
from ._modes import MODE_FRACTION, modes_shown, plot_modes
from ._result import QUANTITIES, Choice, open_result, run_label
from ._shape import SHAPE_FRACTION, Shape, shape_data, plot_shape
from ._spectrum import SpectrumData, first_period, plot_spectrum, spectrum_data

__all__ = [
    "KINDS", "PlotOptions", "default_output", "draw", "plot_result",
    "DEFAULT_SIZE", "DPI", "new_figure", "parse_size", "save_figure",
    "Geometry", "auto_magnification", "frame_geometry", "frame_members", "frame_size", "member_chain",
    "History", "history_data", "plot_history",
    "fragility_data", "plot_fragility",
    "PERCENTILES", "IdaCurves", "ida_curves", "plot_ida", "stopped_percentile",
    "MODE_FRACTION", "modes_shown", "plot_modes",
    "QUANTITIES", "Choice", "open_result", "run_label",
    "SHAPE_FRACTION", "Shape", "shape_data", "plot_shape",
    "SpectrumData", "first_period", "plot_spectrum", "spectrum_data",
]
