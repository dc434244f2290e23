"""Plots of a result dataset: `seisframe plot RESULT KIND`.

Kinds: ``history`` (a response history with the input beneath), ``ida`` (incremental dynamic analysis
curves, against the intensity measure), ``fragility`` (a fitted lognormal fragility), ``spectrum`` (the
spectra of the scaled inputs against the target), ``shape`` (the deformed frame at one or more times,
by the element's cubic where the result keeps shapes), ``modes`` (the mode shapes of a modal result),
``pushover`` (the pushover curve, its P695 yield and ultimate points marked), ``collapse`` (the collapse
fragility of an IDA with the FEMA P695 margin marked), ``animate`` (a GIF or MP4 of one run). A result
that keeps only some nodes is drawn whole from its stored mesh layout (`frame_layout`: supports, members, the nodes it does not keep interpolated along
straight lines); accelerations in g where asked and drift ratios in % (`shown`); legends where they
cover nothing drawn (`place_legend`). `deformed_shape` gives the element's cubic at a time as
positions, for notebooks. matplotlib is imported only when drawing, and only its
``Figure`` with the Agg canvas (no pyplot); every PNG is written atomically.
"""
from ._animate import Animation, animation_data, write_animation
from ._collapse import CollapseData, collapse_data, plot_collapse
from ._api import KINDS, MOVIE_KINDS, PlotOptions, default_output, draw, plot_result
from ._figure import DEFAULT_SIZE, DPI, new_figure, parse_size, place_legend, save_figure, separate_labels
from ._frame import (Geometry, auto_magnification, frame_geometry, frame_members, frame_size, member_chain,
                     shape_magnification)
from ._geometry import deformed_shape, element_curves, element_length, has_shapes, hermite_curve
from ._history import History, history_data, plot_history
from ._layout import Layout, frame_layout
from ._fragility import fragility_data, plot_fragility
from ._ida import PERCENTILES, IdaCurves, ida_curves, plot_ida, stopped_percentile
from ._modes import MODE_FRACTION, modes_shown, plot_modes
from ._pushover import plot_pushover, pushover_points
from ._result import QUANTITIES, Choice, open_result, run_label
from ._shape import SHAPE_FRACTION, STRAIGHT, Shape, parse_times, plot_shape, shape_data
from ._spectrum import SpectrumData, first_period, plot_spectrum, spectrum_data
from ._units import UNIT_SYSTEMS, Shown, shown

__all__ = [
    "Animation", "animation_data", "write_animation",
    "CollapseData", "collapse_data", "plot_collapse",
    "KINDS", "MOVIE_KINDS", "PlotOptions", "default_output", "draw", "plot_result",
    "DEFAULT_SIZE", "DPI", "new_figure", "parse_size", "place_legend", "save_figure", "separate_labels",
    "Geometry", "auto_magnification", "frame_geometry", "frame_members", "frame_size", "member_chain",
    "shape_magnification",
    "deformed_shape", "element_curves", "element_length", "has_shapes", "hermite_curve",
    "History", "history_data", "plot_history",
    "Layout", "frame_layout",
    "fragility_data", "plot_fragility",
    "PERCENTILES", "IdaCurves", "ida_curves", "plot_ida", "stopped_percentile",
    "MODE_FRACTION", "modes_shown", "plot_modes",
    "plot_pushover", "pushover_points",
    "QUANTITIES", "Choice", "open_result", "run_label",
    "SHAPE_FRACTION", "STRAIGHT", "Shape", "parse_times", "plot_shape", "shape_data",
    "SpectrumData", "first_period", "plot_spectrum", "spectrum_data",
    "UNIT_SYSTEMS", "Shown", "shown",
]
