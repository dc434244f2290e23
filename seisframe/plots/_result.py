"""Reading a result for a plot: opening it, choosing one run, a node or support and an axis, naming them."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ..store import open_result
from ..vocabulary import HISTORY_QUANTITIES as QUANTITIES
from ..vocabulary import OK, RUN_DIMS as RUN_AXES
from ..vocabulary import SCALE_KINDS

__all__ = ["RUN_AXES", "SCALE_UNITS", "QUANTITIES", "Choice", "Run", "open_result", "choose_run", "run_label",
           "scale_label", "choose_axis", "choose_location", "history_variable", "names_list", "NO_HISTORIES"]

SCALE_UNITS = {kind: units for kind, (units, _) in SCALE_KINDS.items()}
SCALE_NAMES = {kind: name for kind, (_, name) in SCALE_KINDS.items()}


@dataclass(frozen=True)
class Choice:
    """What the user asked for along the run axes; None is the first entry.

    Attributes
    ----------
    variant : int or None
        The variant's index (its coordinate).
    damping, scale : float or None
        Values of those coordinates, as ``ds.sel`` takes them: a damping ratio (or the pair's index for
        explicit Rayleigh pairs), a scale's target.
    record : str or None
        A record's name, or its index as a decimal string.
    """

    variant: int | None = None
    damping: float | None = None
    scale: float | None = None
    record: str | None = None


@dataclass(frozen=True)
class Run:
    """One run of a result.

    Attributes
    ----------
    index : dict
        Axis name -> integer index, for ``Dataset.isel``.
    label : str
        The run in words, for a title.
    """

    index: dict
    label: str


def names_list(values, limit=8):
    """Up to `limit` names joined by commas, then how many more."""
    values = [str(v) for v in values]
    more = f", ... ({len(values)} in all)" if len(values) > limit else ""
    return ", ".join(values[:limit]) + more


def _record_index(ds, record):
    """The index of a record given by name, or by index as a decimal string."""
    names = [str(r) for r in ds["record"].values]
    if record in names:
        return names.index(record)
    if record.strip().isdigit() and int(record) < len(names):
        return int(record)
    raise SeisframeError(f"record '{record}' is not in the result (records: {names_list(names)})")


def _axis_index(ds, axis, value):
    """The index along a run axis (0 when not given), checked: by name along record, by value along
    damping and scale, by index along variant."""
    if axis == "record":
        return 0 if value is None else _record_index(ds, str(value))
    n = ds.sizes[axis]
    if value is None:
        return 0
    if axis in ("damping", "scale"):
        values = ds[axis].values.astype(float)
        found = np.flatnonzero(np.isclose(values, float(value), rtol=1e-9, atol=0.0))
        if not found.size:
            raise SeisframeError(f"--{axis}: {value:g} is not in the result ({axis}: "
                                 f"{', '.join(f'{v:g}' for v in values)})")
        return int(found[0])
    if not 0 <= value < n:
        raise SeisframeError(f"{axis} {value} is not in the result ({axis} 0 to {n - 1})")
    return int(value)


def choose_run(ds, dims, choice, what="this plot"):
    """The run of `choice` along the run axes among `dims`.

    Parameters
    ----------
    ds : xarray.Dataset
    dims : sequence of str
        The dimensions of the variable to plot; its run axes are those in `RUN_AXES`.
    choice : Choice
    what : str
        What is plotted, for the message when an axis is given that the variable does not have.

    Returns
    -------
    Run

    Raises
    ------
    SeisframeError
        An index or record that is not there, or one given for an axis the variable does not have.
    """
    axes = [a for a in RUN_AXES if a in dims]
    for axis in RUN_AXES:
        if getattr(choice, axis) is not None and axis not in axes:
            raise SeisframeError(f"--{axis}: no {axis} axis to choose for {what} in this result")
    index = {a: _axis_index(ds, a, getattr(choice, a)) for a in axes}
    return Run(index, run_label(ds, index))


def _format(value):
    """A coordinate value for a label: floats in ``g`` format."""
    return f"{value:g}" if isinstance(value, (float, np.floating)) else str(value)


def _variant_label(ds, i):
    """``variant i (key = value, ...)`` with the varied keys of the campaign."""
    keys = [k for k, c in ds.coords.items() if c.dims == ("variant",) and k != "variant"]
    values = ", ".join(f"{k} = {_format(ds[k].values[i])}" for k in keys)
    return f"variant {i}" + (f" ({values})" if values else "")


def _damping_label(ds, i):
    """``ζ = value`` for damping ratios, ``damping pair i`` for explicit Rayleigh pairs."""
    value = float(ds["damping"].values[i])
    if "pair" in ds["damping"].attrs.get("long_name", ""):
        return f"damping pair {int(value)}"
    return f"ζ = {value:g}"


def scale_label(ds, value=None):
    """The scale's kind and units, or a scale value in words.

    Parameters
    ----------
    ds : xarray.Dataset
    value : float, optional
        A scale value; without it, an axis label such as ``target PGA (m/s^2)``.

    Returns
    -------
    str
    """
    kind = ds["scale"].attrs.get("kind", "factor")
    units = SCALE_UNITS.get(kind, "1")
    if value is None:
        return f"{SCALE_NAMES.get(kind, kind)} ({units})"
    return f"{kind} = {value:g}" + (f" {units}" if units != "1" else "")


def run_label(ds, index):
    """A run in words: variant (and its varied keys), damping, scale, record.

    Parameters
    ----------
    ds : xarray.Dataset
    index : dict
        Axis name -> integer index.

    Returns
    -------
    str
    """
    parts = []
    if "variant" in index:
        parts.append(_variant_label(ds, index["variant"]))
    if "damping" in index:
        parts.append(_damping_label(ds, index["damping"]))
    if "scale" in index:
        parts.append(scale_label(ds, float(ds["scale"].values[index["scale"]])))
    if "record" in index:
        parts.append(f"record {ds['record'].values[index['record']]}")
    if "status" in ds and set(ds["status"].dims) <= set(index):
        status = str(ds["status"].isel({d: index[d] for d in ds["status"].dims}).values)
        parts += [] if status == OK else [f"status {status}"]
    return ", ".join(parts)


def choose_axis(ds, axis):
    """Check a component name (``x`` or ``y``).

    Returns
    -------
    str
    """
    axes = [str(a) for a in ds["axis"].values]
    if axis not in axes:
        raise SeisframeError(f"axis '{axis}' is not in the result (axes: {', '.join(axes)})")
    return axis


NO_HISTORIES = ("the result keeps no histories ([output] histories = false: peaks only); run the runs to "
                "look at again with histories = true")


def history_variable(ds, quantity):
    """The response history `quantity` of a dynamic result.

    Parameters
    ----------
    ds : xarray.Dataset
    quantity : str
        One of `QUANTITIES`.

    Returns
    -------
    xarray.DataArray
        With a ``time`` dimension.

    Raises
    ------
    SeisframeError
        Not a dynamic result, an unknown quantity or one the result does not keep.
    """
    if quantity not in QUANTITIES:
        raise SeisframeError(f"unknown quantity '{quantity}' (one of {', '.join(QUANTITIES)})")
    if "time" not in ds.dims:
        if ds.attrs.get("analysis_type") == "dynamic":
            raise SeisframeError(NO_HISTORIES)
        raise SeisframeError(f"a {ds.attrs.get('analysis_type', 'non-dynamic')} result has no response histories")
    if quantity not in ds:
        kept = [q for q in QUANTITIES if q in ds]
        raise SeisframeError(f"the result keeps no {quantity} (output.quantities kept {', '.join(kept) or 'none'})")
    return ds[quantity]


def _largest(peaks, dim):
    """The entry of `dim` with the largest finite value of `peaks` (any other dims reduced by max)."""
    other = [d for d in peaks.dims if d != dim]
    values = np.abs(peaks.values).transpose([peaks.dims.index(dim)] + [peaks.dims.index(d) for d in other])
    values = np.where(np.isfinite(values), values, -1.0).reshape(values.shape[0], -1).max(axis=1)
    return str(peaks[dim].values[int(np.argmax(values))])


def choose_location(variable, node=None, support=None, peaks=None, drift=None):
    """The node (or support, for a reaction; or drift pair, for a drift ratio) to plot.

    Parameters
    ----------
    variable : xarray.DataArray
        The quantity, with a ``node``, ``support`` or ``drift`` dimension.
    node, support, drift : str, optional
        The user's choice; without one, the entry where `peaks` is largest.
    peaks : xarray.DataArray, optional
        Absolute values over the location dimension (and others, reduced by max); default `variable`.

    Returns
    -------
    dim : str
        ``node``, ``support`` or ``drift``.
    name : str
    chosen : bool
        Whether the user named it (False: the largest peak).
    """
    dim = next((d for d in ("support", "drift") if d in variable.dims), "node")
    given = {"node": node, "support": support, "drift": drift}
    for other, value in given.items():
        if other != dim and value is not None:
            where = "drift pair" if dim == "drift" else dim
            raise SeisframeError(f"--{other}: {variable.name} is at a {where}; use --{dim}")
    given = given[dim]
    names = [str(n) for n in variable[dim].values]
    if given is None:
        return dim, _largest(variable if peaks is None else peaks, dim), False
    if given not in names:
        raise SeisframeError(f"{dim} '{given}' is not in the result ({dim}s: {names_list(names)})")
    return dim, given, True
