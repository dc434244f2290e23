"""What a study measures of a yielding scene: storey drifts, plastic hinge rotations and the collapse
intensity, against a reference whose convergence in the step is checked Richardson-style.

A yielding scene (`seisframe.study._scene.is_yielding`) records the drift ratios of its
``[output] drifts`` pairs and the plastic rotation of its hinges, and its runs stop where the
campaign's would, at ``[analysis] collapse``. With a collapse limit and records, each setting also
climbs the scene's *collapse ladder*: each record at a few intensities (the rungs), run to the end or
until the drift ratio passes LADDER_CAP times the limit. The collapse intensity of a record is where
its largest peak drift ratio first reaches the limit along the rungs, linear in the peak drift
between the last rung below the limit and the first at or above it (from zero drift at zero
intensity below the lowest rung), as `seisframe.analysis.capacities` interpolates an IDA curve; a run
that ran away or failed before reaching the limit ends the curve, its intensity is the capacity.
The rungs are those of the reference's hunt (`hunt_ladder`), the same for every setting: the
differences of the settings' collapse intensities are differences of one functional of their peaks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis import capacities
from ..campaign import damping_stiffness
from ..campaign._collapse import RUNAWAY
from ..solvers import make_outputs, run_many
from ..vocabulary import COLLAPSED, DIVERGED, OK
from ._peaks import peak_difference

__all__ = ["LADDER_CAP", "LADDER_RUNGS", "LADDER_START", "LADDER_SPLITS", "SCENE_SHARE", "NOMINAL_ORDER",
           "REFERENCE_TOLERANCE", "Ladder", "Climb", "Convergence", "output_nodes", "drift_histories",
           "settle", "collapse_capacity", "climb", "hunt_ladder", "scene_intensity", "richardson",
           "relative_change", "capacity_change", "runs_named"]

LADDER_CAP = 2.0
"""A ladder run stops once a drift ratio passes this multiple of the collapse limit (its peak is then
known to be past the limit; the runs past collapse need not run on to the end)."""

LADDER_RUNGS = 12
"""Most rungs the reference's hunt climbs before it gives up (the record's capacity is then censored)."""

LADDER_START = 0.25
"""Without ``[scale] ida``: the hunt starts at, and steps by, this fraction of the scene's intensity."""

LADDER_SPLITS = 2
"""Rungs added evenly inside the reference's bracket of the limit (between the last rung below and
the first at or above it), so that its interpolation spans a third of the hunt's step."""

SCENE_SHARE = 0.5
"""With ``[scale] ida``: the scene's timed runs are at the highest rung where the reference's peak
drift is at most this share of the collapse limit (yielding, and clear of the collapse)."""

NOMINAL_ORDER = 2.0
"""The reference integrator's order (Newmark's average acceleration): the Richardson estimate never
assumes a faster convergence than this."""

REFERENCE_TOLERANCE = 0.01
"""The reference counts as converged in its step when the Richardson estimate of its own relative
error in each checked quantity is at most this."""


@dataclass(frozen=True)
class Ladder:
    """The rungs of a scene's collapse ladder.

    Attributes
    ----------
    intensity : ndarray (n_records, n_rungs)
        Each record's rungs, ascending, in the units of `measure` (NaN pads a record with fewer).
    measure : str
        ``scale factor`` (1), ``PGA`` or ``Sa(T = ... s)`` (m/s^2).
    limit : float
        The collapse drift ratio (1).
    """

    intensity: np.ndarray
    measure: str
    limit: float

    @property
    def cap(self):
        """The drift ratio at which a ladder run stops (1)."""
        return LADDER_CAP * self.limit

    @property
    def runs(self):
        """How many runs one climb makes."""
        return int(np.isfinite(self.intensity).sum())


@dataclass(frozen=True)
class Climb:
    """One setting's runs up the ladder.

    Attributes
    ----------
    peak_drift : ndarray (n_records, n_rungs)
        The largest absolute drift ratio each run reached (1; NaN: not run).
    status : ndarray (n_records, n_rungs) of str
        ok, collapsed (the limit passed, or a runaway), failed or diverged; "" where not run.
    capacity : ndarray (n_records,)
        The collapse intensity of each record (units of the ladder's measure; NaN: the limit is
        not reached on the ladder).
    """

    peak_drift: np.ndarray
    status: np.ndarray
    capacity: np.ndarray

    @property
    def failed(self):
        """(n_records, n_rungs) of bool: the runs that failed or diverged without collapsing."""
        return np.isin(self.status, (OK, COLLAPSED, ""), invert=True)


@dataclass(frozen=True)
class Convergence:
    """The reference's own step error in one quantity, from its runs at dt, 2 dt and 4 dt.

    Attributes
    ----------
    quantity : str
    change : float
        Relative change from 2 dt to dt (1).
    coarser_change : float
        Relative change from 4 dt to 2 dt (1).
    order : float
        Observed order ``log2(coarser_change / change)`` (NaN when a change is 0).
    estimate : float
        Richardson's estimate of the error at dt, ``change / (2^p - 1)`` with p the observed order,
        at most NOMINAL_ORDER (0 when nothing changed; NaN when the changes do not shrink).
    """

    quantity: str
    change: float
    coarser_change: float
    order: float
    estimate: float

    @property
    def converged(self):
        """The estimate is at most REFERENCE_TOLERANCE."""
        return bool(np.isfinite(self.estimate) and self.estimate <= REFERENCE_TOLERANCE)

    def words(self):
        """E.g. ``peak drift 0.012 % (order 1.9)``."""
        if not np.isfinite(self.estimate):
            return (f"{self.quantity} changes {self.change:.3g} then {self.coarser_change:.3g}: not shrinking")
        order = f"order {self.order:.2g}" if np.isfinite(self.order) else "unchanged"
        return f"{self.quantity} {100 * self.estimate:.2g} % ({order})"


def richardson(quantity, change, coarser_change) -> Convergence:
    """The Richardson estimate of the finest run's error from its two changes (relative, 1)."""
    if change == 0.0:
        return Convergence(quantity, 0.0, coarser_change, math.nan, 0.0)
    if not (coarser_change > 0.0 and np.isfinite(change)):
        return Convergence(quantity, change, coarser_change, math.nan, math.nan)
    order = math.log2(coarser_change / change)
    if order <= 0.0:
        return Convergence(quantity, change, coarser_change, order, math.nan)
    return Convergence(quantity, change, coarser_change, order, change / (2.0 ** min(order, NOMINAL_ORDER) - 1.0))


# ----------------------------------------------------------------------------- drifts and collapse

def output_nodes(scene):
    """The nodes a scene's runs record: its output nodes, then the drift pairs' nodes not among them."""
    extra = [n for pair in scene.drifts for n in pair if n not in scene.nodes]
    return list(scene.nodes) + list(dict.fromkeys(extra))


def drift_histories(scene, displacement, nodes):
    """The drift ratios of the scene's pairs, (..., n_t, n_pairs), from displacements (..., n_t, 2
    len(nodes)) at `nodes`: the upper node's x less the lower's over their height (as the campaign's
    `drift_ratio`), 1."""
    position = scene.campaign.frame.nodes
    x = displacement[..., 0::2]
    columns = [(x[..., nodes.index(u)] - x[..., nodes.index(lo)]) / (position[u][1] - position[lo][1])
               for u, lo in scene.drifts]
    return np.stack(columns, axis=-1) if columns else np.zeros((*displacement.shape[:-1], 0))


def _reached(drift):
    """The largest |drift ratio| of each run over its recorded samples (..., n_t, n_pairs) -> (...)."""
    if drift.shape[-1] == 0:
        return np.zeros(drift.shape[:-2])
    with np.errstate(invalid="ignore"):
        return np.fmax.reduce(np.fmax.reduce(np.abs(drift), axis=-1), axis=-1)


def settle(status, stop_reason, drift, limit, histories=(), cut=True):
    """The statuses of a batch of runs with their collapses named, as a campaign names them.

    A run whose drift ratio passed `limit` is ``collapsed`` (the kernels that run one run at a time
    stop it there themselves; the batched linear kernels run on, and its records after the first
    sample past the limit are set to NaN here, in place); so is a run lost to a runaway displacement,
    and a run that failed after passing the limit (the campaign's run would have stopped first).

    Parameters
    ----------
    status, stop_reason : ndarray (n_runs,) of str
        The kernels'.
    drift : ndarray (n_runs, n_t, n_pairs)
        Drift ratios, 1 (cut in place).
    limit : float
        The collapse drift ratio (inf: none).
    histories : sequence of ndarray (n_runs, n_t, ...)
        Other records of the batch, cut with the drifts.
    cut : bool
        False: name the collapses, and keep the records past the limit (a ladder run's, which runs on
        to LADDER_CAP times it).

    Returns
    -------
    ndarray (n_runs,) of str
    """
    status = np.array([str(x) for x in status], dtype=object)
    runaway = (status == DIVERGED) & (np.asarray(stop_reason).astype(str) == RUNAWAY)
    status[runaway & np.isfinite(limit)] = COLLAPSED
    if not np.isfinite(limit) or drift.shape[-1] == 0:
        return status.astype(str)
    with np.errstate(invalid="ignore"):
        passed = (np.abs(drift) > limit).any(axis=-1)
    for r in np.flatnonzero(passed.any(axis=1)):
        k = int(passed[r].argmax())
        status[r] = COLLAPSED
        for h in (drift, *histories) if cut else ():
            if h is not None and h.shape[-1]:
                h[r, k + 1:] = np.nan
    return status.astype(str)


def collapse_capacity(intensity, peak_drift, status, limit):
    """Each record's collapse intensity along its rungs (`seisframe.analysis.capacities`).

    A run is on the curve while it ended ok or reached the limit (its peak drift is then known to be
    at or past it); the first run off it (a runaway or failure below the limit) gives its own
    intensity.

    Parameters
    ----------
    intensity, peak_drift : ndarray (n_records, n_rungs)
        Ascending rungs (NaN pads), the largest |drift ratio| reached.
    status : ndarray (n_records, n_rungs) of str
    limit : float

    Returns
    -------
    ndarray (n_records,)
        NaN where the limit is not reached.
    """
    n_records, _ = intensity.shape
    out = np.full(n_records, np.nan)
    for r in range(n_records):
        run = np.isfinite(intensity[r])
        im, peak, st = intensity[r, run], peak_drift[r, run], status[r, run]
        with np.errstate(invalid="ignore"):
            on = (st == OK) | (peak >= limit)
        on_curve = np.cumprod(on).astype(bool)
        capacity, _, _ = capacities(im[:, None], np.where(np.isfinite(peak), peak, 0.0)[:, None],
                                    on_curve[:, None], limit)
        out[r] = capacity[0]
    return out


def _ground(scene, dt, intensity):
    """(runs, n_steps + 1): record r at each of its rungs, in record then rung order."""
    unit = scene.unit(dt)
    rows = [(r, i) for r in range(intensity.shape[0]) for i in intensity[r] if np.isfinite(i)]
    return np.array([i * scene.unit_factors[r] * unit[r] for r, i in rows]), rows


def _run_rungs(scene, formulation, integrator, refinement, dt, intensity, limit, every=1, workers=2):
    """The peak drift and status of each (record, rung) of `intensity` (NaN pads skipped)."""
    state = scene.state(refinement, formulation)
    nodes = list(dict.fromkeys(n for pair in scene.drifts for n in pair))
    a = scene.campaign.analysis
    outputs = make_outputs(state.model, nodes, every, drifts=scene.drifts, collapse_drift=LADDER_CAP * limit)
    peak = np.full(intensity.shape, np.nan)
    states = np.full(intensity.shape, "", dtype=object)
    if not np.isfinite(intensity).any():
        return peak, states.astype(str)
    ground, rows = _ground(scene, dt, intensity)
    result = run_many(state.model, formulation, integrator, outputs, ground, dt, state.initial,
                      alpha=scene.alpha, beta=scene.beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                      max_iterations=a.max_iterations, step_cuts=a.step_cuts, quantities=("displacement",),
                      workers=workers, damping_stiffness=damping_stiffness(scene.campaign))
    drift = drift_histories(scene, result["displacement"], nodes)
    status = settle(result["status"], result["stop_reason"], drift, limit, cut=False)
    reached = _reached(drift)
    for (r, i), p, s in zip(rows, reached, status):
        j = int(np.flatnonzero(intensity[r] == i)[0])
        peak[r, j], states[r, j] = p, s
    return peak, states.astype(str)


def climb(scene, ladder, formulation, integrator, refinement, dt, every=1) -> Climb:
    """Run one setting up the ladder (every record at every rung, on two threads: not timed).

    Parameters
    ----------
    scene : Scene
    ladder : Ladder
    formulation, integrator : str
    refinement : int
    dt : float
        s.
    every : int
        Record every this many steps (the peaks are those of the records).
    """
    peak, status = _run_rungs(scene, formulation, integrator, refinement, dt, ladder.intensity, ladder.limit, every)
    return Climb(peak, status, collapse_capacity(ladder.intensity, peak, status, ladder.limit))


def _hunt_rungs(start, step, n):
    """The first n intensities of a hunt: start, then steps that grow (the k-th is step (1 + (k - 1) / 2)),
    as `seisframe.campaign._ida.next_intensity` climbs."""
    rungs = [float(start)]
    for k in range(1, n):
        rungs.append(rungs[-1] + step * (1.0 + (k - 1) / 2.0))
    return rungs


def _crossed(peak, status, limit):
    """Index of the first rung at or past the limit, or off the curve (None: none)."""
    for j, (p, s) in enumerate(zip(peak, status)):
        if s not in (OK, "") or (np.isfinite(p) and p >= limit):
            return j
    return None


def hunt_ladder(scene, refinement, dt):
    """The collapse ladder of a scene, hunted on the reference (ancf, Newmark, step dt).

    Each record climbs the hunt's rungs (``[scale] ida``'s start and step; without it LADDER_START
    times the scene's intensity for both), two at a time, until its peak drift reaches the collapse
    limit (or a run leaves the curve), at most LADDER_RUNGS; then LADDER_SPLITS rungs are added
    evenly inside the bracket of the limit. The rungs past the first one above the bracket are
    dropped.

    Returns
    -------
    ladder : Ladder
    climb : Climb
        The reference's runs up it.
    """
    limit = scene.collapse_drift
    ida = scene.campaign.scale.ida
    base = float(np.max(scene.intensity))
    start, step = (ida.start, ida.step) if ida is not None else (LADDER_START * base, LADDER_START * base)
    hunt = _hunt_rungs(start, step, LADDER_RUNGS)
    n_records = len(scene.records)
    tried = [[] for _ in range(n_records)]  # (intensity, peak, status) of each record
    crossing = [None] * n_records
    for first in range(0, LADDER_RUNGS, 2):
        todo = [r for r in range(n_records) if crossing[r] is None]
        if not todo:
            break
        rungs = np.full((n_records, 2), np.nan)
        rungs[todo] = hunt[first:first + 2] + [math.nan] * (2 - len(hunt[first:first + 2]))
        peak, status = _run_rungs(scene, "ancf", "newmark", refinement, dt, rungs, limit)
        for r in todo:
            tried[r] += [(i, p, s) for i, p, s in zip(rungs[r], peak[r], status[r]) if np.isfinite(i)]
            j = _crossed([p for _, p, _ in tried[r]], [s for _, _, s in tried[r]], limit)
            crossing[r] = j
    splits = np.full((n_records, LADDER_SPLITS + 1), np.nan)  # inside the bracket, and one rung above it
    for r in range(n_records):
        j = crossing[r]
        if j is not None:
            high, low = tried[r][j][0], tried[r][j - 1][0] if j > 0 else 0.0
            splits[r, :LADDER_SPLITS] = low + (high - low) * np.arange(1, LADDER_SPLITS + 1) / (LADDER_SPLITS + 1)
            tried[r] = tried[r][: j + 2]  # up to the first rung above the bracket
            if len(tried[r]) == j + 1 and j + 1 < LADDER_RUNGS:
                splits[r, LADDER_SPLITS] = hunt[j + 1]
    peak, status = _run_rungs(scene, "ancf", "newmark", refinement, dt, splits, limit)
    for r in range(n_records):
        tried[r] += [(i, p, s) for i, p, s in zip(splits[r], peak[r], status[r]) if np.isfinite(i)]
        tried[r].sort(key=lambda run: run[0])
    width = max(len(t) for t in tried)
    values = [np.full((n_records, width), fill, dtype=kind) for fill, kind in ((np.nan, float), (np.nan, float), ("", object))]
    for r, runs in enumerate(tried):
        for j, run in enumerate(runs):
            for array, value in zip(values, run):
                array[r, j] = value
    intensity, peak, status = values[0], values[1], values[2].astype(str)
    ladder = Ladder(intensity, scene.measure, limit)
    return ladder, Climb(peak, status, collapse_capacity(intensity, peak, status, limit))


def scene_intensity(ladder, reference_climb):
    """Each record's intensity for the timed runs of an ``[scale] ida`` scene: its highest rung where
    the reference's peak drift is at most SCENE_SHARE of the limit (its lowest rung where none is)."""
    out = np.empty(ladder.intensity.shape[0])
    for r, (rungs, peak, status) in enumerate(zip(ladder.intensity, reference_climb.peak_drift,
                                                  reference_climb.status)):
        with np.errstate(invalid="ignore"):
            clear = np.isfinite(rungs) & (status == OK) & (peak <= SCENE_SHARE * ladder.limit)
        out[r] = rungs[clear].max() if clear.any() else np.nanmin(rungs)
    return out


# ----------------------------------------------------------------------------- changes and errors

def relative_change(histories, references, floor=0.0):
    """The worst relative difference of peaks over the runs: `seisframe.study.peak_difference` of each
    run's history (n_t, n_components) against its reference's (NaN samples, after a run stopped, left
    out; values below `floor` in magnitude taken as 0). A run whose reference's peaks are all 0 counts
    only if its own are not (then inf); NaN when no run counts, or none is recorded."""

    if histories is None or references is None or histories.shape[-1] == 0:
        return math.nan
    values = []
    for u, r in zip(histories, references):
        u, r = (np.where(np.abs(h) >= floor, np.nan_to_num(h, nan=0.0), 0.0) for h in (u, r))
        if np.abs(r).max() == 0.0:
            values.append(math.inf if np.abs(u).max() > 0.0 else math.nan)
        else:
            values.append(peak_difference(u, r))
    values = np.asarray(values, dtype=float)
    return float(np.nanmax(values)) if np.isfinite(values).any() or np.isinf(values).any() else math.nan


def capacity_change(capacity, reference):
    """max over records of |capacity − reference| / reference (NaN where either is NaN)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        change = np.abs(np.asarray(capacity) - reference) / reference
    return float(np.max(change)) if change.size and np.all(np.isfinite(change)) else math.nan


def runs_named(scene, statuses, ladder, climb_, wanted):
    """The runs of a setting whose status is in `wanted`, in words: ``scene elcentro`` for a timed
    run, ``elcentro at 1.23`` for a ladder run (at that intensity, units of the ladder's measure);
    "" for none.

    Parameters
    ----------
    scene : Scene
    statuses : sequence of str
        The timed runs' (one a record).
    ladder : Ladder or None
    climb_ : Climb or None
    wanted : tuple of str
    """
    names = [r.name for r in scene.records] or ["free vibration"]
    words = [f"scene {names[r]}" for r, s in enumerate(statuses) if s in wanted]
    if ladder is not None and climb_ is not None:
        for r in range(climb_.status.shape[0]):
            for j in np.flatnonzero(np.isin(climb_.status[r], wanted)):
                words.append(f"{names[r]} at {ladder.intensity[r, j]:.4g}")
    return "; ".join(words)
