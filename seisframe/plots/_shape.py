"""``seisframe plot RESULT shape``: the deformed frame of one run at one time (or of a static result)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ._figure import new_figure
from ._frame import Geometry, auto_magnification, draw_frame, frame_geometry
from ._result import RUN_AXES, choose_run

__all__ = ["SHAPE_FRACTION", "Shape", "shape_data", "check_magnify", "plot_shape"]

SHAPE_FRACTION = 0.1
"""The automatic magnification draws the largest displacement at this fraction of the frame size."""

PARTIAL = "only some nodes kept: member lines between them are not known, deformed nodes drawn as markers"


@dataclass(frozen=True)
class Shape:
    """The deformed frame a shape plot draws.

    Attributes
    ----------
    position : ndarray
        (node, 2) reference positions, m.
    displacement : ndarray
        (node, 2) displacements at `time`, m.
    time : float or None
        The stored time nearest the one asked, s (None for a static result).
    peak_time : bool
        `time` is that of the largest displacement (no time was asked).
    magnify : float
        Drawing factor of the displacements.
    auto : bool
        `magnify` is automatic (the largest displacement at `SHAPE_FRACTION` of the frame size).
    geometry : Geometry
    run : str
    """

    position: np.ndarray
    displacement: np.ndarray
    time: float | None
    peak_time: bool
    magnify: float
    auto: bool
    geometry: Geometry
    run: str


def check_magnify(magnify):
    """Check a magnification given by the user (None: automatic).

    Returns
    -------
    float or None
    """
    if magnify is not None and not (np.isfinite(magnify) and magnify > 0):
        raise SeisframeError(f"--magnify {magnify:g}: give a positive factor")
    return magnify


def _time_index(times, time):
    """The index of the stored time nearest `time` (s), which must be within the result's span."""
    half = (times[1] - times[0]) / 2 if len(times) > 1 else 0.0
    if not times[0] - half <= time <= times[-1] + half:
        raise SeisframeError(f"time {time:g} s is not in the result ({times[0]:g} to {times[-1]:g} s)")
    return int(np.argmin(np.abs(times - time)))


def _at_time(ds, sub, time):
    """The displacement (node, axis) at the stored time nearest `time` (default: of the largest displacement)."""
    if "time" not in sub.dims:
        if time is not None:
            raise SeisframeError(f"--time: a {ds.attrs.get('analysis_type', 'static')} result has no time axis")
        return None, sub
    times = ds["time"].values
    if time is None:
        length = np.hypot(sub.sel(axis="x").values, sub.sel(axis="y").values)  # (time, node)
        index = int(np.argmax(np.where(np.isfinite(length), length, -1.0).max(axis=1)))
    else:
        index = _time_index(times, time)
    return float(times[index]), sub.isel(time=index)


def _displacement(ds):
    """The displacement variable; refuses a result without displacements or node positions."""
    if "displacement" not in ds or "node_position" not in ds.coords:
        raise SeisframeError("needs displacements and node positions (a dynamic result keeping "
                             "displacement, or a static result)")
    return ds["displacement"]


def shape_data(ds, options):
    """The deformed frame of one run at one time.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result keeping displacements, or a static result.
    options : PlotOptions
        Uses ``choice``, ``time`` (s) and ``magnify``.

    Returns
    -------
    Shape
    """
    variable = _displacement(ds)
    run = choose_run(ds, [d for d in variable.dims if d in RUN_AXES], options.choice, what="the displacement")
    time, sub = _at_time(ds, variable.isel(run.index).transpose(..., "node", "axis"), options.time)
    u = sub.transpose("node", "axis").values
    if not np.isfinite(u).all():
        raise SeisframeError(f"the run has no finite displacement at t = {time:g} s ({run.label})")
    position = ds["node_position"].transpose("node", "axis").values
    magnify = check_magnify(options.magnify)
    return Shape(position, u, time, options.time is None and time is not None,
                 magnify or auto_magnification(position, u, SHAPE_FRACTION), magnify is None,
                 frame_geometry(ds), run.label)


def _title(name, s):
    """File, time, run, magnification, and a note when only some nodes are kept."""
    when = "" if s.time is None else f" at t = {s.time:.4g} s" + (" (largest displacement)" if s.peak_time else "")
    scale = f"displacement × {s.magnify:.4g}"
    scale += f" (auto: the largest is {SHAPE_FRACTION * 100:g} % of the frame size)" if s.auto else ""
    note = "" if s.geometry.complete else f"\n{PARTIAL}"
    return f"{name}: deformed shape{when}\n{s.run}\n{scale}{note}"


def plot_shape(ds, options, name):
    """Draw the deformed frame (mesh polylines, or markers where the result keeps only some nodes).

    Parameters
    ----------
    ds : xarray.Dataset
    options : PlotOptions
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = shape_data(ds, options)
    fig = new_figure(options.size)
    ax = fig.subplots()
    draw_frame(ax, s.position, s.displacement, s.magnify, s.geometry)
    ax.legend(fontsize=7, loc="center")
    ax.set_title(_title(name, s), fontsize=9, wrap=True)
    return fig
