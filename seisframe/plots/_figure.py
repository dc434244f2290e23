"""The figure of a plot (matplotlib's Agg canvas, imported only when drawing) and its atomic write."""
from __future__ import annotations

import re
from pathlib import Path

from .._atomic import write_atomically
from .._errors import SeisframeError

__all__ = ["DPI", "DEFAULT_SIZE", "THIN", "BOLD", "parse_size", "new_figure", "tidy", "save_figure"]

DPI = 120
"""Dots per inch of every plot: the pixel size is what the user asks, fonts in points scale with it."""

DEFAULT_SIZE = (960, 640)
"""Width and height of a plot, pixels."""

THIN = dict(linewidth=0.7, alpha=0.6)
"""Line style of one record among many."""

BOLD = dict(linewidth=2.2, color="black")
"""Line style of a median."""


def parse_size(text):
    """Read a size ``WIDTHxHEIGHT`` in pixels.

    Parameters
    ----------
    text : str
        Such as ``960x640``.

    Returns
    -------
    tuple of int
        Width and height, pixels, each from 100 to 10000.
    """
    match = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text or "")
    if not match or not all(100 <= int(v) <= 10_000 for v in match.groups()):
        raise SeisframeError(f"--size '{text}': give WIDTHxHEIGHT in pixels, each 100 to 10000 (e.g. 960x640)")
    return int(match.group(1)), int(match.group(2))


def new_figure(size=DEFAULT_SIZE):
    """A matplotlib figure of `size` pixels (no pyplot: no global backend or figure state is touched).

    Parameters
    ----------
    size : tuple of int
        Width and height, pixels.

    Returns
    -------
    matplotlib.figure.Figure
        With the constrained layout.
    """
    from matplotlib.figure import Figure

    return Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI, layout="constrained")


def tidy(fig, labels=9, ticks=8):
    """Set the font sizes of every axes' labels and ticks, points.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    labels, ticks : float
        Font sizes of the axis labels and of the tick labels, points.

    Returns
    -------
    matplotlib.figure.Figure
    """
    for ax in fig.axes:
        ax.xaxis.label.set_size(labels)
        ax.yaxis.label.set_size(labels)
        ax.tick_params(labelsize=ticks)
        ax.xaxis.get_offset_text().set_size(ticks)
        ax.yaxis.get_offset_text().set_size(ticks)
    return fig


FORMATS = ("png", "svg", "pdf")
"""What ``seisframe plot`` writes, by the output's extension."""


def save_figure(fig, path):
    """Write `fig` atomically in the format its name ends in (PNG, SVG, PDF): a temporary file beside
    the target, renamed over it when complete.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or Path
        Ending in ``.png``, ``.svg`` or ``.pdf``; its folder is made if missing.

    Returns
    -------
    Path
    """
    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in FORMATS:
        raise SeisframeError(f"{path}: seisframe plot writes PNG, SVG or PDF files (name it *.png, *.svg or *.pdf)")
    return write_atomically(path, lambda tmp: fig.savefig(tmp, format=kind, dpi=DPI), "plot")
