"""``seisframe plot RESULT animate -o run.gif``: the deformed frame of one run, one frame a stored step.

Each frame is the shape at time t as `seisframe plot RESULT shape` draws it (the element's cubic with
``[output] shapes = true``, true scale for a large motion, one magnification for the whole run), under
a small axes of the ground acceleration (or, without records, the displacement of the node that
moves most) with a marker at t; the plastic hinges filled from the frame they yield on. GIF by
matplotlib's PillowWriter, MP4 by its FFMpegWriter (ffmpeg on PATH); the file is written atomically.
"""
from __future__ import annotations

import os
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._atomic import write_atomically
from .._errors import SeisframeError
from ._figure import DPI, new_figure, place_legend, tidy
from ._frame import draw_curves, name_nodes
from ._hinges import draw_hinges, hinge_marks, move_hinges
from ._layout import draw_members, member_segments
from ._result import NO_HISTORIES
from ._history import _ground
from ._units import shown
from ._shape import Shape, draw_base, frame_axes, note_words, scale_words, shape_data

__all__ = ["GIF_MEMORY", "Animation", "animation_data", "check_movie", "write_animation"]

GIF_MEMORY = 600e6
"""Bytes a GIF's frames may take in memory (PillowWriter keeps every RGB frame until it writes)."""

MOVIES = (".gif", ".mp4")


@dataclass(frozen=True)
class Animation:
    """The frames of an animation and the history beneath them.

    Attributes
    ----------
    shape : Shape
        The shape at every frame's time (`Shape.times`).
    time : ndarray
        (time,) every stored time, s.
    history : ndarray
        (line, time): the ground acceleration (m/s^2), or the x and y displacement of one node (m).
    history_label : str
        The small axes' y label.
    history_names : list of str
        One legend entry a line (empty for the ground acceleration).
    """

    shape: Shape
    time: np.ndarray
    history: np.ndarray
    history_label: str
    history_names: list


def check_movie(path):
    """The kind of movie a name asks for: ``.gif``, or ``.mp4`` where ffmpeg is on PATH.

    Returns
    -------
    str
        The suffix, lower case.
    """
    from matplotlib import animation

    kind = Path(path).suffix.lower()
    if kind not in MOVIES:
        raise SeisframeError(f"{path}: seisframe plot animate writes GIF or MP4 files (name it *.gif or *.mp4)")
    if kind == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise SeisframeError(f"{path}: writing MP4 needs ffmpeg on PATH (install ffmpeg, or name the output *.gif)")
    return kind


def _history(ds, s, index, units="si"):
    """The small axes' lines: the run's ground acceleration, else the x and y displacement of the traced
    node (or of the node that moves most)."""
    if "ground_acceleration" in ds and "record" in index:
        show = shown("m/s^2", units)
        return show(_ground(ds, index, False)), f"a_g ({show.units})", []
    names = s.geometry.names
    node = s.trace_node or names[int(np.argmax(np.nanmax(np.hypot(*s.displacements.transpose(2, 0, 1)), axis=0)))]
    variable = ds["mesh_displacement"] if "mesh_displacement" in ds else ds["displacement"]
    dim = "mesh_node" if "mesh_displacement" in ds else "node"
    u = variable.isel(index).sel({dim: node}).transpose("axis", "time").values
    return u, f"u of {node} (m)", ["x", "y"]


def animation_data(ds, options, every=1):
    """The frames of an animation of one run.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result keeping displacements (or shapes).
    options : PlotOptions
        Uses ``choice``, ``magnify``, ``trace`` and ``units`` (of the ground acceleration beneath).
    every : int
        One frame every `every` stored steps.

    Returns
    -------
    Animation
    """
    if "time" not in ds.dims and ds.attrs.get("analysis_type") == "dynamic":
        raise SeisframeError(NO_HISTORIES)
    if "time" not in ds.dims:
        raise SeisframeError(f"needs a dynamic result with histories (this is a "
                             f"{ds.attrs.get('analysis_type', 'static')} result)")
    if every < 1:
        raise SeisframeError(f"--every {every}: give a positive number of stored steps")
    for flag, value in (("--time", options.time), ("--times", options.times), ("--frames", options.frames)):
        if value is not None:
            raise SeisframeError(f"{flag}: an animation draws every stored step (thin them with --every)")
    s = shape_data(ds, options, every=every)
    history, label, names = _history(ds, s, s.index, options.units)
    return Animation(s, ds["time"].values, np.atleast_2d(history), label, names)


def _check_memory(n_frames, size, kind, every):
    """Refuse a GIF whose frames would not fit in `GIF_MEMORY`: say which --every would."""
    need = n_frames * size[0] * size[1] * 3
    if kind == ".gif" and need > GIF_MEMORY:
        most = int(GIF_MEMORY // (size[0] * size[1] * 3))
        thin = int(np.ceil(n_frames * every / max(most, 1)))
        raise SeisframeError(f"{n_frames} frames of {size[0]}x{size[1]} take {need / 1e6:.0f} MB in a GIF "
                             f"(at most {GIF_MEMORY / 1e6:.0f} MB): thin them with --every {thin}, or a smaller --size")


class _Frames:
    """The artists of an animation and how each frame moves them."""

    def __init__(self, fig, ds, a, name):
        s = a.shape
        grid = fig.add_gridspec(2, 1, height_ratios=[4, 1])
        self.ax, self.side = fig.add_subplot(grid[0]), fig.add_subplot(grid[1])
        self.s, self.name = s, name
        draw_base(self.ax, ds, s)
        drawn = s.drawn
        if s.curves is not None:
            self.curves = draw_curves(self.ax, s.curves[:1], ["tab:blue"], "deformed")
        self.members = None if s.curves is not None else draw_members(
            self.ax, s.layout, s.layout.place(drawn[0]), "tab:blue", "deformed")
        self.nodes = self.ax.plot(*drawn[0].T, "o", color="tab:blue", markersize=2 if s.curves is not None else 4,
                                  linestyle="none")[0]
        self.hinges = hinge_marks(ds, s)
        self.hinge_markers = None if self.hinges is None else draw_hinges(self.ax, self.hinges, ["tab:blue"])[0]
        if s.trace is not None:
            self.ax.plot(*s.trace.T, "-", color="black", linewidth=0.6, alpha=0.7, label=f"path of {s.trace_node}")
        self.labels = [(i, ann) for i, ann in zip(
            [i for i, n in enumerate(s.geometry.names) if ":" not in n], name_nodes(self.ax, drawn[0], s.geometry.names))]
        frame_axes(self.ax, s)
        self.ax.legend(fontsize=7)
        self.title = self.ax.set_title("", fontsize=9)
        self.marker = self._draw_history(a)

    def _draw_history(self, a):
        """The history beneath, with the time marker (a vertical line)."""
        for k, line in enumerate(a.history):
            self.side.plot(a.time, line, linewidth=0.8, label=a.history_names[k] if a.history_names else None)
        if a.history_names:
            self.side.legend(fontsize=7)
        self.side.set_xlabel("t (s)")
        self.side.set_ylabel(a.history_label)
        self.side.grid(True, linewidth=0.3, alpha=0.5)
        self.side.set_xlim(a.time[0], a.time[-1])
        return self.side.axvline(a.time[0], color="tab:red", linewidth=1.0)

    def show(self, k):
        """Move every artist to frame k."""
        s, drawn = self.s, self.s.drawn[k]
        if s.curves is not None:
            self.curves.set_segments(list(s.curves[k]))
        if self.members is not None:
            for lines, segments in zip(self.members, member_segments(s.layout, s.layout.place(drawn))):
                lines.set_segments(list(segments))
        self.nodes.set_data(*drawn.T)
        if self.hinge_markers is not None:
            move_hinges(self.hinge_markers, self.hinges, k)
        for i, ann in self.labels:
            ann.xy = tuple(drawn[i])
        self.marker.set_xdata([s.times[k]] * 2)
        # wrapped here, once: a title wrapped at each draw would change the frozen layout's height
        note = "\n".join(textwrap.wrap(note_words(s), int(self.ax.figure.bbox.width / 8.5)))
        self.title.set_text(f"{self.name}: t = {s.times[k]:.3f} s\n{s.run}\n{scale_words(s)}"
                            + (f"\n{note}" if note else ""))


def _frames(ds, a, options, name):
    """The figure of an animation, laid out once (its layout frozen so the frames do not jitter)."""
    fig = new_figure(options.size)
    frames = _Frames(fig, ds, a, name)
    frames.show(0)
    tidy(fig)
    s = a.shape  # every frame's nodes (and cubics) kept clear of the legend, not only the first's
    place_legend(frames.ax, also=np.concatenate([s.drawn.reshape(-1, 2)]
                                                + ([] if s.curves is None else [s.curves.reshape(-1, 2)])))
    place_legend(frames.side)
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    return fig, frames


def _record(fig, frames, n, writer, tmp, kind, progress, path):
    """Grab every frame into `tmp` (through a sibling named with the movie's suffix, which the writers need)."""
    movie = f"{tmp}{kind}"
    try:
        with writer.saving(fig, movie, DPI):
            for k in range(n):
                frames.show(k)
                writer.grab_frame()
                if progress is not None:
                    progress.advance(1, None)
            if progress is not None:
                progress.writing(path)  # a GIF is encoded as the writer closes
        os.replace(movie, tmp)
    finally:
        if os.path.exists(movie):
            os.unlink(movie)


def write_animation(ds, options, name, path, every=1, fps=20.0, progress=None):
    """Write the animation of one run: one frame every `every` stored steps, `fps` frames a second.

    Parameters
    ----------
    ds : xarray.Dataset
    options : PlotOptions
    name : str
        The result's file name, for the title.
    path : str or Path
        ``*.gif`` or ``*.mp4``.
    every : int
    fps : float
        Frames a second, > 0.
    progress : object, optional
        Told ``planned(frames, 0, 0)``, ``advance(1, None)`` after each frame and ``writing(path)``.

    Returns
    -------
    Path
    """
    from matplotlib import animation

    kind = check_movie(path)
    if not (np.isfinite(fps) and fps > 0):
        raise SeisframeError(f"--fps {fps:g}: give a positive number of frames a second")
    a = animation_data(ds, options, every)
    n = len(a.shape.times)
    _check_memory(n, options.size, kind, every)
    fig, frames = _frames(ds, a, options, name)
    writer = animation.PillowWriter(fps=fps) if kind == ".gif" else animation.FFMpegWriter(fps=fps)
    if progress is not None:
        progress.planned(n, 0, 0)
    return write_atomically(path, lambda tmp: _record(fig, frames, n, writer, tmp, kind, progress, path), "animation")
