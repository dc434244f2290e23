"""``seisframe plot``: one entry point from a result file and a plot kind to a PNG."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .._errors import SeisframeError
from ._animate import write_animation
from ._collapse import plot_collapse
from ._figure import DEFAULT_SIZE, LABEL_GID, place_legends, save_figure, separate_labels, tidy
from ._fragility import plot_fragility
from ._history import plot_history
from ._ida import plot_ida
from ._modes import plot_modes
from ._pushover import plot_pushover
from ._result import Choice, open_result
from ._shape import plot_shape
from ._spectrum import plot_spectrum
from ._units import check_units

__all__ = ["KINDS", "MOVIE_KINDS", "PlotOptions", "default_output", "draw", "plot_result"]

KINDS = {
    "history": plot_history,
    "ida": plot_ida,
    "fragility": plot_fragility,
    "spectrum": plot_spectrum,
    "shape": plot_shape,
    "modes": plot_modes,
    "pushover": plot_pushover,
    "collapse": plot_collapse,
}
"""Plot kind -> the function that draws it from a dataset, options and the file name."""

MOVIE_KINDS = ("animate",)
"""Kinds written as a movie (GIF or MP4) rather than a figure."""


@dataclass(frozen=True)
class PlotOptions:
    """What to plot, beside the kind.

    Attributes
    ----------
    quantity : str
        ``displacement`` (m), ``velocity`` (m/s), ``acceleration`` (m/s^2), ``reaction`` (N),
        ``base_shear`` (N), ``drift_ratio`` (1); ida, fragility: any ``peak_*``.
    node, support, drift : str or None
        Where (a support for a reaction, an upper-lower pair for a drift ratio); None: where the peak is
        largest (ida, fragility of a drift ratio: the largest over the pairs).
    axis : str
        ``x`` or ``y``.
    choice : Choice
        The run: variant, damping, scale indices and record (name or index); None: the first.
    all_records : bool
        history: every record of the (variant, damping, scale), with their median.
    time : float or None
        shape: the time, s (the nearest stored one); None: that of the largest displacement.
    times : tuple of float or None
        shape: several times in one figure, s (each the nearest stored one).
    frames : int or None
        shape: this many shapes evenly spaced over the run.
    trace : str or None
        shape, animate: draw this node's path over the whole run.
    dynamic : bool
        shape, animate: draw the initial state at true scale and magnify the change from it.
    every, fps : int, float
        animate: one frame every `every` stored steps, `fps` frames a second.
    magnify : float or None
        shape, modes, animate: drawing factor of the displacements; None: automatic (shape: true scale
        for a large motion).
    count : int
        modes: how many modes.
    size : tuple of int
        Width and height of the PNG, pixels.
    measure : str
        ida, fragility: the intensity measure (`seisframe.analysis.intensity_measure`), default ``auto``.
    limit : float or None
        fragility: the limit of the peak response, in its units.
    method : str
        fragility: ``stripes`` (binomial counts per level) or ``ida`` (each record's capacity).
    units : str
        ``si`` (the result's units) or ``g``: accelerations (history, spectrum, ida, fragility) in g.
        Drift ratios are drawn in % either way.
    log : bool
        ida: logarithmic axes; fragility: a logarithmic intensity-measure axis.
    period : float or None
        collapse: T of S_MT and the SSF, s (default: the result's scaling period).
    ductility : float or None
        collapse: μ_T (or from `pushover`).
    pushover : str or Path or None
        collapse: a pushover result whose stored μ_T is used where `ductility` is not given.
    smt : float or None
        collapse: S_MT, m/s^2 (default: the result's target spectrum at T times `target_multiple`).
    target_multiple : float
        collapse: S_MT over the target's Sa (1.5: a design spectrum).
    sdc, quality : str
        collapse: the seismic design category and the three quality ratings (``"B,B,B"``).
    drift_limit : float or None
        collapse: collapse where the largest peak drift ratio reaches it (default: the runs' status or
        the adaptive IDA's collapse_intensity).
    """

    quantity: str = "displacement"
    node: str | None = None
    support: str | None = None
    drift: str | None = None
    dynamic: bool = False
    axis: str = "x"
    choice: Choice = field(default_factory=Choice)
    all_records: bool = False
    time: float | None = None
    times: tuple | None = None
    frames: int | None = None
    trace: str | None = None
    every: int = 1
    fps: float = 20.0
    magnify: float | None = None
    count: int = 4
    size: tuple = DEFAULT_SIZE
    measure: str = "auto"
    limit: float | None = None
    method: str = "stripes"
    units: str = "si"
    log: bool = False
    period: float | None = None
    ductility: float | None = None
    pushover: str | Path | None = None
    smt: float | None = None
    target_multiple: float = 1.5
    sdc: str = "Dmax"
    quality: str = "B,B,B"
    drift_limit: float | None = None


def _check_kind(kind):
    """Refuse a kind that is not one of `KINDS` or `MOVIE_KINDS`."""
    if kind not in KINDS and kind not in MOVIE_KINDS:
        raise SeisframeError(f"unknown plot kind '{kind}' (one of {', '.join([*KINDS, *MOVIE_KINDS])})")


def default_output(result, kind):
    """``<result stem>-<kind>.png`` beside the result (``.gif`` for an animation)."""
    result = Path(result)
    return result.with_name(f"{result.stem}-{kind}.{'gif' if kind in MOVIE_KINDS else 'png'}")


def draw(ds, kind, options, name):
    """The figure of one plot kind.

    Parameters
    ----------
    ds : xarray.Dataset
    kind : str
        One of `KINDS`.
    options : PlotOptions
    name : str
        The result's file name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _check_kind(kind)
    fig = tidy(KINDS[kind](ds, options, name))
    for ax in fig.axes:  # after the fonts are set: labels apart, then each legend where it covers nothing drawn
        separate_labels([t for t in ax.texts if t.get_gid() == LABEL_GID])
    place_legends(fig)
    return fig


def plot_result(result, kind, output=None, options=None, progress=None):
    """Draw one plot of a result file and write it as a PNG, atomically.

    Parameters
    ----------
    result : str or Path
        A result written by ``seisframe run``.
    kind : str
        One of `KINDS`, or ``animate`` (a GIF or MP4 of one run).
    output : str or Path, optional
        The PNG, SVG or PDF; for ``animate`` the GIF or MP4 (default: `default_output`).
    options : PlotOptions, optional
    progress : object, optional
        ``animate``: told ``planned(frames, 0, 0)``, ``advance(1, None)`` after each frame drawn and
        ``writing(path)`` before the movie is written (as `seisframe.campaign.run_campaign` tells its
        progress of runs).

    Returns
    -------
    Path
        The PNG written.

    Raises
    ------
    SeisframeError
        One line naming the file and what is wrong: not a result, a kind it cannot give, a node, record,
        run or time that is not there.
    """
    result, options = Path(result), options or PlotOptions()
    _check_kind(kind)
    check_units(options.units)
    output = output if output is not None else default_output(result, kind)
    ds = open_result(result)
    with ds:
        try:
            if kind in MOVIE_KINDS:
                return write_animation(ds, options, result.name, output, options.every, options.fps, progress)
            fig = draw(ds, kind, options, result.name)
        except SeisframeError as error:
            raise SeisframeError(f"{result}: {kind}: {error}") from None
    return save_figure(fig, output)
