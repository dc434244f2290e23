"""The frame drawn from a result: members, the mesh polyline of each, magnification, the drawing itself."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError

__all__ = ["Geometry", "frame_members", "member_chain", "frame_geometry", "frame_size", "auto_magnification",
           "draw_frame"]

@dataclass(frozen=True)
class Geometry:
    """How to draw the nodes of a result.

    Attributes
    ----------
    names : list of str
        The result's nodes, in its order.
    lines : list of list of int
        Node indices of each member whose every mesh node the result keeps, from one end to the other.
    reference : list of tuple of int
        End-node indices of each member whose two ends the result keeps (its straight reference line).
    loose : list of int
        Nodes on no member of `lines`: drawn as markers.
    complete : bool
        Every member is in `lines` (the result keeps ``nodes = "all"``).
    """

    names: list
    lines: list
    reference: list
    loose: list
    complete: bool


def frame_members(ds):
    """The members of the frame as ``(start, end, elements)``, from the mesh layout the result stores.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    list of tuple

    Raises
    ------
    SeisframeError
        For a result that stores no mesh layout.
    """
    if "member_start" not in ds.coords:
        raise SeisframeError("the result stores no mesh layout (member_start, member_end, member_elements): "
                             "run its campaign again with this seisframe")
    return [(str(a), str(b), int(n)) for a, b, n in
            zip(ds.member_start.values, ds.member_end.values, ds.member_elements.values)]


def member_chain(start, end, elements):
    """The mesh nodes of a member in order: ``[A, A-B:1, ..., A-B:n-1, B]``."""
    return [start] + [f"{start}-{end}:{k}" for k in range(1, elements)] + [end]


def frame_geometry(ds):
    """Which members of a result can be drawn as mesh polylines, which nodes only as markers.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    Geometry
    """
    names = [str(n) for n in ds["node"].values]
    where = {n: i for i, n in enumerate(names)}
    members = frame_members(ds)
    chains = [member_chain(*m) for m in members]
    lines = [[where[n] for n in c] for c in chains if all(n in where for n in c)]
    reference = [(where[a], where[b]) for a, b, _ in members if a in where and b in where]
    on_line = {i for line in lines for i in line}
    loose = [i for i in range(len(names)) if i not in on_line]
    return Geometry(names, lines, reference, loose, complete=len(lines) == len(members) and not loose)


def frame_size(position):
    """The larger side of the frame's bounding box, m.

    Parameters
    ----------
    position : ndarray
        (node, 2) reference positions, m.

    Returns
    -------
    float
    """
    return float(np.ptp(position, axis=0).max()) if len(position) else 0.0


def auto_magnification(position, displacement, fraction=0.1):
    """The factor that draws the largest nodal displacement at `fraction` of the frame size.

    Parameters
    ----------
    position : ndarray
        (node, 2) reference positions, m.
    displacement : ndarray
        (node, 2) displacements, m (or a dimensionless mode shape).
    fraction : float
        Of `frame_size`.

    Returns
    -------
    float
        1 when nothing moves (or the frame has no size).
    """
    length = np.hypot(displacement[:, 0], displacement[:, 1]) if len(displacement) else np.zeros(1)
    largest, size = float(np.nanmax(length)), frame_size(position)
    if not np.isfinite(largest) or largest == 0.0 or size == 0.0:
        return 1.0
    return fraction * size / largest


def _draw_reference(ax, position, geometry):
    """The straight reference members, dashed, and the reference position of loose nodes (m)."""
    for k, (i, j) in enumerate(geometry.reference):
        ax.plot(position[[i, j], 0], position[[i, j], 1], "--", color="tab:gray", linewidth=0.9,
                label="reference" if k == 0 else None)
    ax.plot(position[geometry.loose, 0], position[geometry.loose, 1], ".", color="tab:gray", markersize=4)


def _draw_deformed(ax, deformed, geometry, colour):
    """The mesh polyline of every member kept whole, and markers at the loose nodes (m)."""
    for k, line in enumerate(geometry.lines):
        ax.plot(deformed[line, 0], deformed[line, 1], "-", color=colour, linewidth=1.8, marker="o",
                markersize=2.5, label="deformed" if k == 0 else None)
    if geometry.loose:
        ax.plot(deformed[geometry.loose, 0], deformed[geometry.loose, 1], "o", color=colour, markersize=5,
                linestyle="none", label=None if geometry.lines else "deformed (nodes)")


def _name_nodes(ax, deformed, geometry):
    """Label the campaign's named nodes at their drawn positions."""
    for i, name in enumerate(geometry.names):
        if ":" not in name:  # the campaign's named nodes, not the interior mesh nodes
            ax.annotate(name, deformed[i], textcoords="offset points", xytext=(4, 4), fontsize=7)


def draw_frame(ax, position, displacement, magnify, geometry, colour="tab:blue"):
    """Draw the reference frame dashed and the frame displaced by ``magnify × displacement``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    position : ndarray
        (node, 2) reference positions, m.
    displacement : ndarray
        (node, 2) displacements, m (or a mode shape, 1).
    magnify : float
        Drawing factor (m per unit of a mode shape).
    geometry : Geometry
    colour : str
    """
    deformed = position + magnify * displacement
    _draw_reference(ax, position, geometry)
    _draw_deformed(ax, deformed, geometry, colour)
    _name_nodes(ax, deformed, geometry)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, linewidth=0.3, alpha=0.5)
