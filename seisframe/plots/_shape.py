"""``seisframe plot RESULT shape``: the deformed frame of one run at one or more times (or of a static result).

With ``[output] shapes = true`` every element is drawn by its own cubic (`seisframe.plots.element_curves`);
otherwise straight lines join the kept nodes along each member, markers stand for the others. A large
motion is drawn at true scale, a small one magnified (`shape_magnification`), and the title says which.
Plastic hinges are circles near their joints: filled once they have yielded, open before.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ._figure import new_figure
from ._frame import Geometry, draw_curves, frame_geometry, frame_limits, name_nodes, shape_magnification
from ._geometry import element_curves, has_shapes, time_index
from ._hinges import draw_hinges, hinge_marks
from ._layout import Layout, draw_members, draw_reference, draw_supports, frame_layout, layout_note
from ._result import NO_HISTORIES, RUN_AXES, choose_run

__all__ = ["SHAPE_FRACTION", "PARTIAL", "STRAIGHT", "Shape", "shape_data", "draw_base", "check_magnify", "parse_times",
           "shape_times", "plot_shape"]

SHAPE_FRACTION = 0.1
"""A motion whose largest displacement is below this fraction of the frame size is magnified to it;
a larger one is drawn at true scale."""

PARTIAL = "only some nodes kept: straight lines between them"
"""The note of a mode-shape plot of a result that keeps only some nodes."""

STRAIGHT = "straight lines between kept nodes"
"""The note of a shape drawn without the element's cubic."""

CUBIC_HINT = "[output] shapes = true draws the element's cubic"


@dataclass(frozen=True)
class Shape:
    """The deformed frame a shape plot draws, at one or more times.

    Attributes
    ----------
    position : ndarray
        (node, 2) reference positions of the nodes drawn (every mesh node with shapes, else the kept ones), m.
    displacements : ndarray
        (time, node, 2) their displacements at `times`, m.
    times : tuple
        The stored times drawn, s (``(None,)`` for a static result).
    peak_time : bool
        The one time drawn is that of the largest displacement (no time was asked).
    magnify : float
        Drawing factor of the displacements (1: true scale).
    auto : bool
        `magnify` is automatic (`shape_magnification`).
    geometry : Geometry
    layout : Layout
        The whole frame from the stored mesh layout, placed by the nodes drawn.
    run : str
    curves : ndarray or None
        (time, element, point, 2): every element's cubic as drawn (magnified), m; None without shapes.
    trace : ndarray or None
        (time, 2): the drawn path of `trace_node` over the whole run, m.
    trace_node : str or None
    static : bool
        A static result (no time axis: the cubic cannot be stored).
    dynamic : bool
        `position` is the initial state (t = 0) and `displacements` the change from it (``--dynamic``).
    index : dict
        The run: axis name -> index, for ``Dataset.isel``.
    time_indices : tuple of int
        The indices along ``time`` of `times` (empty for a static result).
    """

    position: np.ndarray
    displacements: np.ndarray
    times: tuple
    peak_time: bool
    magnify: float
    auto: bool
    geometry: Geometry
    layout: Layout
    run: str
    curves: np.ndarray | None = None
    trace: np.ndarray | None = None
    trace_node: str | None = None
    static: bool = False
    index: dict | None = None
    dynamic: bool = False
    time_indices: tuple = ()

    @property
    def time(self):
        """The (last) time drawn, s; None for a static result."""
        return self.times[-1]

    @property
    def displacement(self):
        """(node, 2) displacements at `time`, m."""
        return self.displacements[-1]

    @property
    def drawn(self):
        """(time, node, 2) node positions as drawn: reference + magnify × displacement, m."""
        return self.position + self.magnify * self.displacements


def check_magnify(magnify):
    """Check a magnification given by the user (None: automatic).

    Returns
    -------
    float or None
    """
    if magnify is not None and not (np.isfinite(magnify) and magnify > 0):
        raise SeisframeError(f"--magnify {magnify:g}: give a positive factor")
    return magnify


def parse_times(text):
    """Read ``--times 0.1,0.2,...`` (s).

    Returns
    -------
    tuple of float or None
        None for no text.
    """
    if text is None:
        return None
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise SeisframeError(f"--times '{text}': give times in s separated by commas (e.g. 0.1,0.2,0.5)") from None
    if not values or not all(np.isfinite(values)):
        raise SeisframeError(f"--times '{text}': give finite times in s separated by commas")
    return values


def _largest_index(u):
    """The time index of the largest displacement, (time, node, 2)."""
    length = np.hypot(u[..., 0], u[..., 1])
    return int(np.argmax(np.where(np.isfinite(length), length, -1.0).max(axis=1)))


def shape_times(times, u, options):
    """The indices along ``time`` a shape plot draws: those nearest ``options.times``, ``options.frames``
    evenly spaced over the run, the one nearest ``options.time``, or that of the largest displacement.

    Parameters
    ----------
    times : ndarray
        The stored times, s.
    u : ndarray
        (time, node, 2) displacements, m.
    options : PlotOptions

    Returns
    -------
    list of int
        Increasing, each once.
    """
    if options.times is not None:
        return sorted({time_index(times, t) for t in options.times})
    if options.frames is not None:
        if options.frames < 1:
            raise SeisframeError(f"--frames {options.frames}: give a positive number of shapes")
        return sorted({int(i) for i in np.round(np.linspace(0, len(times) - 1, min(options.frames, len(times))))})
    if options.time is not None:
        return [time_index(times, options.time)]
    return [_largest_index(u)]


def _asked(options):
    """The time options given, by flag."""
    given = {"--time": options.time, "--times": options.times, "--frames": options.frames,
             "--trace": options.trace}
    return [flag for flag, value in given.items() if value is not None]


def _check_time_options(ds, options):
    """Refuse more than one of --time, --times, --frames, and any of them (or --trace) for a static result."""
    asked = [f for f in _asked(options) if f != "--trace"]
    if len(asked) > 1:
        raise SeisframeError(f"{', '.join(asked)}: give one of them")
    if "time" not in ds.dims and _asked(options):
        raise SeisframeError(f"{_asked(options)[0]}: a {ds.attrs.get('analysis_type', 'static')} result has "
                             "no time axis")


def _source(ds):
    """The displacement drawn, its node dimension, node names and reference positions (m): every mesh
    node with shapes, the kept nodes otherwise."""
    if has_shapes(ds):
        return (ds["mesh_displacement"], "mesh_node", [str(n) for n in ds["mesh_node"].values],
                ds["mesh_node_position"].transpose("mesh_node", "axis").values)
    if ds.attrs.get("analysis_type") == "dynamic" and "time" not in ds.dims:
        raise SeisframeError(NO_HISTORIES)
    if "displacement" not in ds or "node_position" not in ds.coords:
        raise SeisframeError("needs displacements and node positions (a dynamic result keeping "
                             "displacement, or a static result)")
    return (ds["displacement"], "node", [str(n) for n in ds["node"].values],
            ds["node_position"].transpose("node", "axis").values)


def _every(u, every, label):
    """Every `every`-th stored time with a finite displacement (a run that stopped ends there)."""
    indices = [i for i in range(0, len(u), every) if np.isfinite(u[i]).all()]
    if not indices:
        raise SeisframeError(f"the run has no finite displacement ({label})")
    return indices


def _trace(names, position, u, node, magnify):
    """The drawn path (time, 2) of `node` over the whole run, m: reference + magnify × displacement."""
    if node not in names:
        shown = ", ".join(n for n in names if ":" not in n)
        raise SeisframeError(f"--trace: node '{node}' is not in the result (nodes: {shown}, or a mesh node A-B:k)")
    path = position[names.index(node)] + magnify * u[:, names.index(node)]
    return path[np.isfinite(path).all(axis=1)]


def shape_data(ds, options, every=None):
    """The deformed frame of one run at the times the options ask.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result keeping displacements (or shapes), or a static result.
    options : PlotOptions
        Uses ``choice``, ``time``, ``times`` or ``frames`` (s), ``magnify`` and ``trace``.
    every : int, optional
        Instead of the times of `options`: every `every`-th stored time (an animation's frames).

    Returns
    -------
    Shape
    """
    _check_time_options(ds, options)
    variable, dim, names, position = _source(ds)
    run = choose_run(ds, [d for d in variable.dims if d in RUN_AXES], options.choice, what="the displacement")
    u = variable.isel(run.index).transpose(..., dim, "axis").values
    static = "time" not in variable.dims
    if static:
        indices = [None]
    else:
        indices = _every(u, every, run.label) if every else shape_times(ds["time"].values, u, options)
    shown = u[None] if static else u[indices]
    for k, i in enumerate(indices):
        if not np.isfinite(shown[k]).all():
            raise SeisframeError(f"the run has no finite displacement at t = {ds['time'].values[i]:g} s ({run.label})")
    dynamic = options.dynamic
    if dynamic:
        if static:
            raise SeisframeError("--dynamic: a static result has no motion about its initial state")
        position, u = position + u[0], u - u[0]  # the initial state at true scale, the change magnified
        shown = u[indices]
    magnify = check_magnify(options.magnify)
    factor = magnify or shape_magnification(position, shown, SHAPE_FRACTION)
    times = (None,) if static else tuple(float(t) for t in ds["time"].values[indices])
    return Shape(
        position=position, displacements=shown, times=times, dynamic=dynamic,
        peak_time=not static and not [f for f in _asked(options) if f != "--trace"], magnify=factor,
        auto=magnify is None, geometry=frame_geometry(ds, names), layout=frame_layout(ds, names), run=run.label,
        curves=element_curves(ds, run.index, indices, factor, base=0 if dynamic else None) if has_shapes(ds) else None,
        trace=None if options.trace is None else _trace(names, position, u, options.trace, factor),
        trace_node=options.trace, static=static, index=run.index, time_indices=() if static else tuple(indices))


def scale_words(s):
    """How the displacements are drawn: ``true scale`` or ``displacement × m`` (and why)."""
    what = "change from the initial state (t = 0, drawn dashed)" if s.dynamic else "displacement"
    if s.magnify == 1.0:
        return f"{what}, true scale" if s.dynamic else "true scale"
    auto = f" (auto: the largest is {SHAPE_FRACTION * 100:g} % of the frame size)" if s.auto else ""
    return f"{what} × {s.magnify:.4g}{auto}"


def _when(s):
    """The time(s) drawn, in words."""
    if s.time is None:
        return ""
    if len(s.times) == 1:
        return f" at t = {s.time:.4g} s" + (" (largest displacement)" if s.peak_time else "")
    return f"s at {len(s.times)} times, t = {s.times[0]:.4g} to {s.times[-1]:.4g} s"


def note_words(s):
    """What the figure does not draw by the element's cubic, or an empty string."""
    if s.curves is not None:
        return ""
    layout = layout_note(s.layout)
    return "; ".join([STRAIGHT, *([layout] if layout else []), *([] if s.static else [CUBIC_HINT])])


def _title(name, s):
    """File, time(s), run, scale, and how members are drawn."""
    note = note_words(s)
    return f"{name}: deformed shape{_when(s)}\n{s.run}\n{scale_words(s)}" + (f"\n{note}" if note else "")


def time_colours(times):
    """One colour a time: blue for one, the viridis colormap over the times for more."""
    from matplotlib import colormaps

    if len(times) == 1:
        return ["tab:blue"]
    t = np.asarray(times, dtype=float)
    return list(colormaps["viridis"]((t - t[0]) / (t[-1] - t[0])))


def draw_shape(ax, s, colours):
    """The deformed frame of `s`, one colour a time: cubics or straight chains, nodes, the trace.

    Returns
    -------
    list of matplotlib artists
        What changes from one time to the next (for an animation).
    """
    label = "deformed" if len(s.times) == 1 else "deformed (colour: t)"
    drawn = s.drawn
    if s.curves is not None:
        artists = [draw_curves(ax, s.curves, colours, label)]
        for k, colour in enumerate(colours):
            artists += ax.plot(drawn[k, :, 0], drawn[k, :, 1], "o", color=colour, markersize=2, linestyle="none")
    else:
        for k, colour in enumerate(colours):
            draw_members(ax, s.layout, s.layout.place(drawn[k]), colour, label if k == 0 else None)
            ax.plot(drawn[k, :, 0], drawn[k, :, 1], "o", color=colour, markersize=4, linestyle="none", gid="kept")
        artists = []
    if s.trace is not None:
        ax.plot(s.trace[:, 0], s.trace[:, 1], "-", color="black", linewidth=0.6, alpha=0.7,
                label=f"path of {s.trace_node}", gid="trace")
    return artists


def frame_axes(ax, s):
    """Equal axes holding the reference frame, every shape and the trace, m."""
    (x0, x1), (y0, y1) = frame_limits(s.layout.position, s.position, s.drawn,
                                      *(() if s.curves is None else (s.curves,)),
                                      *(() if s.trace is None else (s.trace,)))
    ax.update_datalim([(x0, y0), (x1, y1)])
    ax.autoscale_view(tight=True)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, linewidth=0.3, alpha=0.5)


def _colourbar(fig, ax, times):
    """A colorbar of t (s) for a sequence of shapes."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    mappable = ScalarMappable(Normalize(times[0], times[-1]), colormaps["viridis"])
    bar = fig.colorbar(mappable, ax=ax, shrink=0.8, label="t (s)")
    bar.set_ticks(times if len(times) <= 12 else bar.get_ticks())


def draw_base(ax, ds, s):
    """The configuration the displacements are drawn from, dashed, and the supports: the reference
    configuration (every member, from the stored mesh layout), or with ``--dynamic`` the initial state
    at true scale (by the element's cubic where the result keeps shapes)."""
    draw_supports(ax, s.layout)
    if not s.dynamic:
        draw_reference(ax, s.layout)
    elif s.curves is not None:
        initial = element_curves(ds, s.index, [0], 1.0)[0]
        for k, curve in enumerate(initial):
            ax.plot(curve[:, 0], curve[:, 1], "--", color="tab:gray", linewidth=0.9,
                    label="initial state (t = 0)" if k == 0 else None, gid="initial", zorder=3)
    else:
        draw_reference(ax, s.layout, s.layout.place(s.position), "initial state (t = 0)", gid="initial", zorder=3)


def plot_shape(ds, options, name):
    """Draw the deformed frame at one or more times: the element's cubic where the result keeps shapes,
    straight lines between kept nodes otherwise; its plastic hinges filled where they have yielded by
    the time drawn, open where not (`seisframe.plots._hinges`).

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
    draw_base(ax, ds, s)
    colours = time_colours(s.times)
    draw_shape(ax, s, colours)
    marks = hinge_marks(ds, s)
    if marks is not None:
        draw_hinges(ax, marks, colours)
    name_nodes(ax, s.drawn[-1] if len(s.times) == 1 else s.position, s.geometry.names)
    if len(s.times) > 1:
        _colourbar(fig, ax, list(s.times))
    frame_axes(ax, s)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(_title(name, s), fontsize=9, wrap=True)
    return fig
