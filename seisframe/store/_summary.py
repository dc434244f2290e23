"""What a result holds, as a library function: axes, run statuses, median peaks over the ok runs."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..vocabulary import HISTORIES, LAYOUT_DIMS, OK, RUN_DIMS, STATUSES, STRAIN_LIMIT, attributes, peak_names

__all__ = ["Summary", "summarize", "status_lines", "stop_reason_kind", "pushover_lines"]


@dataclass(frozen=True)
class Summary:
    """A result in a few lines and tables.

    Attributes
    ----------
    header : str
        Version, analysis type, formulation and integrator.
    sizes : dict of str to int
        The dataset's axes.
    statuses : dict of str to int
        Runs per status (dynamic results).
    frequencies : ndarray
        Variant 0's first natural frequencies, Hz.
    peaks : dict of str to pandas.DataFrame
        For each ``peak_*`` and the residual drift ratio: rows variant × damping (× scale; × member × end
        for the member forces), columns node (or support, drift pair, force component) × axis, the
        median over the records of the ok runs (NaN peaks of the others are left out).
    left_out : int
        Runs not ok, left out of the medians.
    marginal : int
        Ok runs whose Newton accepted a residual above the tolerance (where it stalled at its rounding
        floor): their ``newton_residual`` says how far.
    tolerance : float
        The Newton tolerance of the campaign (relative to the force level).
    strain : tuple of (float, str, str) or None
        The largest absolute chord strain of the ok runs, where (the run, or the element's member) and
        from what (``runs``: their ``peak_chord_strain``; ``stored shapes``); None without either.
    stop_reasons : dict of (str, str) to int
        Runs not ok by (status, the kind of their ``stop_reason``: `stop_reason_kind`).
    hunted : bool
        An adaptive IDA (its scale axis each hunt's run index): no medians along it (`peaks` is empty).
    pushover : tuple of str
        A pushover result's FEMA P695 properties, one line a variant (`pushover_lines`); empty otherwise.
    """

    header: str
    sizes: dict
    statuses: dict = field(default_factory=dict)
    frequencies: np.ndarray = field(default_factory=lambda: np.empty(0))
    peaks: dict = field(default_factory=dict)
    left_out: int = 0
    marginal: int = 0
    tolerance: float = float("nan")
    strain: tuple | None = None
    stop_reasons: dict = field(default_factory=dict)
    hunted: bool = False
    pushover: tuple = ()

    def lines(self):
        """The summary as text lines (what ``seisframe summary`` prints)."""
        out = [self.header, "axes: " + ", ".join(f"{k} {v}" for k, v in self.sizes.items())]
        out += status_lines(self.statuses, self.stop_reasons)
        if self.marginal:
            out.append(f"marginal: {self.marginal} ok runs accepted a Newton residual above the tolerance "
                       f"{self.tolerance:g} of the force level, where Newton stalled (newton_residual says how far)")
        if self.strain is not None:
            value, where, source = self.strain
            note = (f": above {STRAIN_LIMIT:.1%} the paper's element departs from an exact-strain beam "
                    "(docs/validation.md)") if value > STRAIN_LIMIT else ""
            out.append(f"largest chord strain over the {source}: {value:.3%} ({where}){note}")
        if self.frequencies.size:
            out.append("first frequencies (Hz), variant 0: " + " ".join(f"{f:.4g}" for f in self.frequencies))
        if self.hunted:
            out.append("peaks: the scale axis is each hunt's run index, so no medians along it (the IDA block "
                       "below; ida_curves, summary --csv for every run)")
        for name, table in self.peaks.items():
            units = attributes(name)["units"]
            label = "median over the records of " if "record" in self.sizes else ""
            note = f", {self.left_out} runs not ok left out" if self.left_out else ""
            out += ["", f"{label}{name} ({units}{note}):", table.to_string(float_format=lambda x: f"{x:.4g}")]
        if self.pushover:
            out += ["", *self.pushover]
        return out


def status_lines(statuses, stop_reasons):
    """The runs of each status kind (every kind of `STATUSES`, 0 where none, when the result has runs),
    then those not ok by status and kind of stop reason, most first."""
    if not statuses:
        return []
    out = ["runs: " + ", ".join(f"{statuses.get(s, 0)} {s}" for s in STATUSES)]
    if stop_reasons:
        out.append("runs not ok, by stop reason:")
        width = len(str(max(stop_reasons.values())))
        for (status, reason), n in sorted(stop_reasons.items(), key=lambda item: (-item[1], item[0])):
            out.append(f"  {n:>{width}} {status}: {reason or '(no reason stored)'}")
    return out


DRIFT_REASON = re.compile(r"^drift ratio \S+ of ")
"""The start of a collapse's stop reason, with the drift ratio reached (`seisframe.campaign._collapse`):
the kind of the reason is the same text without it."""


def stop_reason_kind(reason) -> str:
    """What a run's ``stop_reason`` says without its own numbers: ``drift ratio 0.1032 of B-A passed the
    collapse limit 0.1`` is of the kind ``drift ratio of B-A passed the collapse limit 0.1`` (the pair and
    the limit kept); every other reason is its own kind."""
    return DRIFT_REASON.sub("drift ratio of ", str(reason))


def _stop_reasons(ds):
    """Runs not ok by (status, kind of stop reason)."""
    if "status" not in ds:
        return {}
    status = ds["status"].values.astype(str).ravel()
    reason = ds["stop_reason"].values.astype(str).ravel() if "stop_reason" in ds else np.full(status.shape, "")
    out = {}
    for s, r in zip(status[status != OK], reason[status != OK]):
        key = (str(s), stop_reason_kind(r))
        out[key] = out.get(key, 0) + 1
    return out


def pushover_lines(ds) -> tuple:
    """A pushover result's stored FEMA P695 properties (`seisframe.analysis.pushover_properties`), a
    line a variant: V_max, δ_y,eff, δ_u (censored or not), μ_T, Ω; empty for another result."""
    if "max_base_shear" not in ds or "step" not in ds.dims:
        return ()
    out = ["pushover (FEMA P695 §6.3; δ: roof displacement of node "
           f"{ds.attrs.get('control', '?')}):"]
    for v in range(ds.sizes["variant"]):
        p = ds.isel(variant=v)
        ultimate = "last point, never 0.8 V_max: μ_T ≥" if bool(p["ultimate_censored"]) else "at 0.8 V_max: μ_T ="
        omega = float(p["overstrength"])
        out.append(f"  variant {int(ds['variant'].values[v])}: V_max {float(p['max_base_shear']):.4g} N, "
                   f"C0 {float(p['c0']):.4g}, max(T, T1) {float(p['effective_yield_period']):.4g} s, "
                   f"δ_y,eff {float(p['effective_yield_displacement']):.4g} m, "
                   f"δ_u {float(p['ultimate_displacement']):.4g} m ({ultimate} "
                   f"{float(p['period_based_ductility']):.4g}), "
                   + (f"Ω {omega:.4g}" if np.isfinite(omega) else "Ω: no design_base_shear"))
    return tuple(out)


def _statuses(ds):
    if "status" not in ds:
        return {}
    values, counts = np.unique(ds.status.values.astype(str), return_counts=True)
    found = dict(zip(values, counts))
    return {s: int(found[s]) for s in STATUSES if s in found}


def _peak_table(peak: xr.DataArray):
    if "record" in peak.dims:
        peak = peak.median("record", skipna=True)
    columns = [d for d in peak.dims if d in ("node", "support", "axis", "drift", "component")]
    rows = [d for d in peak.dims if d not in columns]
    if not columns:  # a scalar (base shear): one column, named by the quantity
        peak = peak.expand_dims(quantity=[str(peak.name)])
        columns = ["quantity"]
    table = peak.stack(run=rows, at=columns) if rows else peak.stack(at=columns).expand_dims(run=[0])
    return table.transpose("run", "at").to_pandas()


def largest_chord_strain(ds: xr.Dataset):
    """The largest absolute chord strain of an element over the ok runs, and where: from the runs'
    ``peak_chord_strain`` (every step of `ancf` Newmark and HHT), else from the stored shapes (and the
    element's member, ``from-to``); None when the result has neither."""
    if "peak_chord_strain" in ds and np.isfinite(ds["peak_chord_strain"].values).any():
        strain = ds["peak_chord_strain"]
        at = {d: int(i) for d, i in zip(strain.dims, np.unravel_index(int(np.nanargmax(strain.values)), strain.shape))}
        run = ", ".join(f"{d} {ds[d].values[i]}" for d, i in at.items())
        return float(np.nanmax(strain.values)), run, "runs"
    if "mesh_displacement" not in ds:
        return None
    u = ds["mesh_displacement"]
    if "status" in ds:
        u = u.where(ds["status"].astype(str) == OK)
    ends = ds["element_node"].values  # (element, 2) into mesh_node
    position = ds["mesh_node_position"].values
    reference = position[ends[:, 1]] - position[ends[:, 0]]
    length = np.hypot(reference[:, 0], reference[:, 1])
    values = u.transpose(..., "mesh_node", "axis").values
    chord = reference + values[..., ends[:, 1], :] - values[..., ends[:, 0], :]
    strain = np.abs(np.hypot(chord[..., 0], chord[..., 1]) / length - 1.0)
    worst = np.nanmax(strain.reshape(-1, len(length)), axis=0) if strain.size else np.zeros(len(length))
    if not np.isfinite(worst).any():
        return None
    element = int(np.nanargmax(worst))
    return float(worst[element]), f"member {ds['member'].values[int(ds['element_member'].values[element])]}", "stored shapes"


def summarize(ds: xr.Dataset) -> Summary:
    """Summarise a result dataset (see `Summary`)."""
    header = (f"seisframe {ds.attrs.get('seisframe_version', '?')}, {ds.attrs.get('analysis_type', '?')}, "
              f"{ds.attrs.get('formulation', '')} / {ds.attrs.get('integrator', '')}")
    statuses = _statuses(ds)
    hunted = "scale" in ds.coords and ds["scale"].attrs.get("kind") == "ida"
    peaks = {}
    for name in (*(n for q in HISTORIES for n in peak_names(q)), "residual_drift_ratio"):
        if name in ds and not hunted:
            peak = ds[name].where(ds.status.astype(str) == OK) if "status" in ds else ds[name]
            peaks[name] = _peak_table(peak)
    frequencies = ds.frequency.values[0] if "frequency" in ds else np.empty(0)
    tolerance = float(ds.attrs.get("newton_tolerance", np.nan))
    marginal = 0
    if "newton_residual" in ds and "status" in ds:
        accepted = ds.newton_residual.where(ds.status.astype(str) == OK)
        marginal = int((accepted > tolerance).sum())
    first = [*RUN_DIMS, "time", "node", "support", "axis", "mode", "period"]
    names = sorted((d for d in ds.sizes if d not in LAYOUT_DIMS),
                   key=lambda d: first.index(d) if d in first else len(first))
    sizes = {d: ds.sizes[d] for d in names}
    return Summary(header=header, sizes=sizes, statuses=statuses, frequencies=frequencies, peaks=peaks,
                   left_out=sum(n for s, n in statuses.items() if s != OK), marginal=marginal, tolerance=tolerance,
                   strain=largest_chord_strain(ds), stop_reasons=_stop_reasons(ds), hunted=hunted,
                   pushover=pushover_lines(ds))
