"""The deformed frame between nodes: each element's own cubic (paper eq. 3) on its stored end positions
and slopes.

A result written with ``[output] shapes = true`` keeps every mesh node's displacement
(``mesh_displacement``, m) and each element end's slope dr/dx in global axes (``end_slope``, 1; the
unit tangent in the reference configuration). With the element's reference length l (the distance
between its end nodes' reference positions), its position at ξ ∈ [0, 1] is the cubic Hermite

    r(ξ) = h1(ξ) r_A + h2(ξ) r'_A + h3(ξ) r_B + h4(ξ) r'_B

with the weights of `seisframe.model.shape_functions` (h2 and h4 carry the factor l). The
interpolation is linear in the coordinates and exact for the straight reference configuration, so a
magnification m draws the cubic of ``q_ref + m (q - q_ref)``: the reference line plus m times the
interpolated displacement.
"""
from __future__ import annotations

import numpy as np

from .._errors import SeisframeError
from ..model import shape_functions
from ._result import RUN_AXES, Choice, choose_run

__all__ = ["POINTS", "has_shapes", "element_length", "reference_tangent", "hermite_curve", "time_index",
           "element_curves", "deformed_shape"]

POINTS = 16
"""Points drawn along each element, its two ends included."""

NO_SHAPES = "the result keeps no mesh_displacement and end_slope: run its campaign with [output] shapes = true"


def has_shapes(ds):
    """Whether the result keeps what the element's cubic needs (``mesh_displacement``, ``end_slope``)."""
    return "mesh_displacement" in ds and "end_slope" in ds


def _end_nodes(ds):
    """(element, end) mesh-node index of each element end."""
    return ds["element_node"].transpose("element", "element_end").values.astype(int)


def _reference_ends(ds):
    """(element, end, axis) reference positions of each element's end nodes, m."""
    position = ds["mesh_node_position"].transpose("mesh_node", "axis").values
    return position[_end_nodes(ds)]


def element_length(ds):
    """The reference length of every element: the distance between its end nodes' reference positions.

    Parameters
    ----------
    ds : xarray.Dataset
        A result with the mesh layout (``mesh_node_position``, ``element_node``).

    Returns
    -------
    ndarray
        (element,), m.
    """
    ends = _reference_ends(ds)
    return np.hypot(*(ends[:, 1] - ends[:, 0]).T)


def reference_tangent(ds):
    """The slope dr/dx of every element in the reference configuration: its unit chord, (element, axis)."""
    ends = _reference_ends(ds)
    return (ends[:, 1] - ends[:, 0]) / element_length(ds)[:, None]


def hermite_curve(ends, slopes, length, points=POINTS):
    """Positions along each element by its cubic Hermite shape functions.

    Parameters
    ----------
    ends : ndarray
        (..., element, 2, 2): positions of ends A and B, m.
    slopes : ndarray
        (..., element, 2, 2): slopes dr/dx at ends A and B, global axes, 1.
    length : ndarray
        (element,): reference lengths l, m.
    points : int
        Points along each element, ξ evenly spaced from 0 to 1.

    Returns
    -------
    ndarray
        (..., element, point, 2), m.
    """
    length = np.asarray(length, dtype=float)[:, None]
    xi = np.broadcast_to(np.linspace(0.0, 1.0, points), (len(length), points))
    weights = shape_functions(xi, length)  # (4, element, point)
    coefficients = np.stack([ends[..., 0, :], slopes[..., 0, :], ends[..., 1, :], slopes[..., 1, :]], axis=-2)
    return np.einsum("kep,...ekd->...epd", weights, coefficients)


def time_index(times, time):
    """The index of the stored time nearest `time` (s), which must be within the result's span.

    Parameters
    ----------
    times : ndarray
        The stored times, s, increasing.
    time : float
        s.

    Returns
    -------
    int
    """
    half = (times[1] - times[0]) / 2 if len(times) > 1 else 0.0
    if not times[0] - half <= time <= times[-1] + half:
        raise SeisframeError(f"time {time:g} s is not in the result ({times[0]:g} to {times[-1]:g} s)")
    return int(np.argmin(np.abs(times - time)))


def element_curves(ds, run_index, time_indices, magnify=1.0, points=POINTS, base=None):
    """Every element's cubic at some stored times of one run, drawn at a magnification.

    Parameters
    ----------
    ds : xarray.Dataset
        A result with shapes (`has_shapes`).
    run_index : dict
        Run axis -> index, for ``Dataset.isel``.
    time_indices : sequence of int
        Indices along ``time``.
    magnify : float
        Factor on the displacement from the reference configuration (1: true scale).
    points : int
        Points along each element.
    base : int, optional
        An index along ``time``: magnify the change from that state instead (drawn at true scale).

    Returns
    -------
    ndarray
        (time, element, point, 2): positions, m.
    """
    if not has_shapes(ds):
        raise SeisframeError(NO_SHAPES)
    at = {**run_index, "time": list(time_indices)}
    u = ds["mesh_displacement"].isel(at).transpose("time", "mesh_node", "axis").values
    slope = ds["end_slope"].isel(at).transpose("time", "element", "element_end", "axis").values
    reference, tangent = _reference_ends(ds), reference_tangent(ds)[:, None, :]
    moved = np.zeros_like(u[0])
    if base is not None:  # the base state at true scale, the change from it magnified
        at = {**run_index, "time": base}
        moved = ds["mesh_displacement"].isel(at).transpose("mesh_node", "axis").values
        tangent = ds["end_slope"].isel(at).transpose("element", "element_end", "axis").values
    ends = reference + moved[_end_nodes(ds)] + magnify * (u[:, _end_nodes(ds)] - moved[_end_nodes(ds)])
    slopes = tangent + magnify * (slope - tangent)
    return hermite_curve(ends, slopes, element_length(ds), points)


def deformed_shape(ds, time=None, *, variant=None, damping=None, scale=None, record=None, points=POINTS,
                   magnify=1.0):
    """The frame's positions along every element, by the element's cubic, at one or more times of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result written with ``[output] shapes = true``.
    time : float or sequence of float, optional
        s; each the nearest stored time. Default: every stored time.
    variant, damping, scale, record : optional
        The run, as `Choice` takes them (default: the first of each).
    points : int
        Points along each element, ξ evenly spaced from 0 to 1, its ends included.
    magnify : float
        Factor on the displacement (1: the true positions).

    Returns
    -------
    xarray.DataArray
        ``position`` (element, point, axis) for one time, (time, element, point, axis) otherwise, m;
        coordinate ``xi`` along ``point``.

    Raises
    ------
    SeisframeError
        A result without shapes, a run or time that is not there.
    """
    import xarray as xr

    if not has_shapes(ds):
        raise SeisframeError(NO_SHAPES)
    dims = [d for d in ds["mesh_displacement"].dims if d in RUN_AXES]
    run = choose_run(ds, dims, Choice(variant, damping, scale, record), what="the shape")
    times = ds["time"].values
    asked = times if time is None else np.atleast_1d(np.asarray(time, dtype=float))
    indices = [time_index(times, t) for t in asked]
    curves = element_curves(ds, run.index, indices, magnify, points)
    out = xr.DataArray(
        curves, dims=("time", "element", "point", "axis"),
        coords={"time": times[indices], "xi": ("point", np.linspace(0.0, 1.0, points)), "axis": ["x", "y"]},
        name="position", attrs={"units": "m", "long_name": "position along the element (its cubic)",
                                "magnify": float(magnify), "run": run.label})
    return out.isel(time=0) if time is not None and np.ndim(time) == 0 else out
