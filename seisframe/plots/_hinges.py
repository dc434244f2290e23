"""The plastic hinges on a drawn shape: a filled circle where the hinge has yielded by the time drawn
(its plastic rotation ``hinge_rotation`` has passed `YIELD_ROTATION` in absolute value at that time or
before), an open one where it has not.

A hinge sits at a member end, between the member and its joint: it is drawn a little inside the
member from the joint (`HINGE_OFFSET` of the frame's size, at most a third of the way to the member's
next mesh node, along the drawn member), so that the hinges of the members meeting at a joint stay
apart. A dynamic result gives the hinges' rotations at every stored time; a pushover result at each
step (its shape is the last step's).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._frame import frame_members, frame_size, member_chain

__all__ = ["YIELD_ROTATION", "HINGE_OFFSET", "HingeMarks", "hinge_marks", "draw_hinges", "move_hinges"]

YIELD_ROTATION = 1e-6
"""rad: a hinge whose |plastic rotation| has passed this has yielded (an elastic hinge's is zero to
rounding)."""

HINGE_OFFSET = 0.025
"""A hinge's marker lies this fraction of the frame's size inside its member from the joint."""

YIELDED_LABEL = f"plastic hinge, yielded (|θ_p| > {YIELD_ROTATION:g} rad by t)"
ELASTIC_LABEL = "plastic hinge, not yielded"


@dataclass(frozen=True)
class HingeMarks:
    """The plastic hinges of a drawn shape.

    Attributes
    ----------
    names : list of str
        The hinges, ``<member>:<start or end>`` (the result's ``plastic_hinge``).
    position : ndarray
        (time, hinge, 2) where each is drawn at each time of the shape, m (NaN: its joint is not drawn).
    peak : ndarray
        (time, hinge) the largest |plastic rotation| up to each time drawn, rad.
    """

    names: list
    position: np.ndarray
    peak: np.ndarray

    @property
    def yielded(self):
        """(time, hinge) bool: the hinge has yielded by the time drawn."""
        return self.peak > YIELD_ROTATION


def _ends(ds, names, layout):
    """Mesh-node indices of each hinge's joint and of the member's next mesh node from it."""
    members = {f"{a}-{b}": (a, b, n) for a, b, n in frame_members(ds)}
    where = {n: i for i, n in enumerate(layout.names)}
    joints, neighbours = [], []
    for name in names:
        member, end = name.rsplit(":", 1)
        chain = member_chain(*members[member])
        joint, neighbour = (chain[0], chain[1]) if end == "start" else (chain[-1], chain[-2])
        joints.append(where[joint])
        neighbours.append(where[neighbour])
    return np.array(joints), np.array(neighbours)


def _positions(ds, s, names):
    """(time, hinge, 2): a little inside each hinge's member from its joint, along the drawn member."""
    layout = s.layout
    placed = layout.place(s.drawn)  # (time, mesh_node, 2)
    joints, neighbours = _ends(ds, names, layout)
    reference = layout.position[neighbours] - layout.position[joints]
    along = placed[:, neighbours] - placed[:, joints]
    length = np.hypot(along[..., 0], along[..., 1])[..., None]
    unit_ref = reference / np.hypot(reference[:, 0], reference[:, 1])[:, None]
    unit = np.where(np.isfinite(length) & (length > 0), along / np.where(length > 0, length, 1.0), unit_ref)
    offset = np.minimum(HINGE_OFFSET * frame_size(layout.position), np.hypot(*reference.T) / 3.0)
    return placed[:, joints] + offset[None, :, None] * unit


def _running_peak(rotation):
    """(step, hinge) → the largest |rotation| up to each step (NaN counted as 0: a run that stopped)."""
    return np.maximum.accumulate(np.nan_to_num(np.abs(rotation), nan=0.0), axis=0)


def _peaks(ds, s):
    """(time drawn, hinge): the largest |plastic rotation| up to each time the shape draws."""
    rotation = ds["hinge_rotation"]
    index = {d: i for d, i in s.index.items() if d in rotation.dims}
    if "step" in rotation.dims:  # a pushover: its shape is the last converged step's
        history = rotation.isel(index).transpose("step", "plastic_hinge").values
        last = int(ds["reached_steps"].isel(index).item()) if "reached_steps" in ds else history.shape[0] - 1
        return _running_peak(history)[[last]]
    history = rotation.isel(index).transpose("time", "plastic_hinge").values
    return _running_peak(history)[list(s.time_indices)]


def hinge_marks(ds, s):
    """The plastic hinges of shape `s` of result `ds`, or None where the result has no hinge rotations.

    Parameters
    ----------
    ds : xarray.Dataset
    s : Shape

    Returns
    -------
    HingeMarks or None
    """
    if "hinge_rotation" not in ds or "plastic_hinge" not in ds.dims:
        return None
    if "time" in ds["hinge_rotation"].dims and s.static:
        return None
    names = [str(n) for n in ds["plastic_hinge"].values]
    return HingeMarks(names, _positions(ds, s, names), _peaks(ds, s))


def _split(marks, k):
    """(yielded xy, not yielded xy) at time k, hinges whose joint is drawn."""
    xy, yielded = marks.position[k], marks.yielded[k]
    shown = np.isfinite(xy).all(axis=1)
    return xy[shown & yielded], xy[shown & ~yielded]


def draw_hinges(ax, marks, colours):
    """Draw the hinges at every time of the shape, one colour a time: filled where yielded (gid
    ``hinge_yielded``), open where not (``hinge_elastic``); one legend entry each.

    Returns
    -------
    list of (Line2D, Line2D)
        The yielded and elastic markers of each time.
    """
    drawn = []
    for k, colour in enumerate(colours):
        yielded, elastic = _split(marks, k)
        first = k == 0
        full = ax.plot(yielded[:, 0], yielded[:, 1], "o", markersize=6, markerfacecolor=colour,
                       markeredgecolor="black", markeredgewidth=0.8, linestyle="none", zorder=5, gid="hinge_yielded",
                       label=YIELDED_LABEL if first else None)[0]
        empty = ax.plot(elastic[:, 0], elastic[:, 1], "o", markersize=6, markerfacecolor="white",
                        markeredgecolor=colour, markeredgewidth=1.0, linestyle="none", zorder=5, gid="hinge_elastic",
                        label=ELASTIC_LABEL if first else None)[0]
        drawn.append((full, empty))
    return drawn


def move_hinges(markers, marks, k):
    """Move one pair of markers (`draw_hinges`) to time k of `marks` (an animation's frame)."""
    full, empty = markers
    yielded, elastic = _split(marks, k)
    full.set_data(yielded[:, 0], yielded[:, 1])
    empty.set_data(elastic[:, 0], elastic[:, 1])
