"""Running, timing and comparing the settings of a study against one converged reference."""
from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .._errors import SeisframeError
from ..campaign import damping_stiffness
from ..solvers import make_outputs, run_many
from ..plots._hinges import YIELD_ROTATION
from ..vocabulary import COLLAPSED, DIVERGED, FAILED, KEEPS_PEAKS, OK
from ._budget import predicted_seconds, probe
from ._departure import find_departures
from ._peaks import PEAK_FLOOR, peak_difference
from ._grid import expand_settings, study_refinements, study_steps
from ._plot import pareto_front
from ._scene import prepare_scene
from ._yielding import (REFERENCE_TOLERANCE, capacity_change, climb, drift_histories, hunt_ladder, output_nodes,
                        relative_change, richardson, runs_named, scene_intensity, settle)

__all__ = ["Response", "Reference", "Study", "COLUMNS", "YIELDING_COLUMNS", "CONVERGENCE_COLUMNS", "QUANTITIES",
           "REPEATS", "PEAK_FLOOR", "REFERENCE_DIVISOR", "SKIPPED", "Measurement", "simulate", "measure", "peak_difference",
           "history_errors", "compare", "reference_solution", "yielding_reference", "run_study"]

QUANTITIES = ("displacement", "acceleration", "reaction")
"""What the scene records, and what the errors are measured on: displacement relative to the ground
and absolute acceleration at the output nodes, m and m/s^2, and the support reactions, N."""

SKIPPED = "skipped (predicted {seconds:.3g} s > budget {budget:g} s)"
"""The status of a setting not run: its predicted time is above ``[study] budget``."""

REPEATS = 3
"""Timed batches per setting (after the run that gives its result); the best one counts."""

REFERENCE_DIVISOR = 8
"""The reference's step: the finest step of the grid divided by this."""

COLUMNS = [
    "formulation", "integrator", "dt", "elements", "refinement", "modes", "steps", "seconds_per_run", "stable",
    "status", "error_peak_displacement", "error_rms_displacement", "reference", "reference_error_peak_displacement",
    "reference_error_rms_displacement", "critical_step", "pareto",
    "error_peak_acceleration", "error_rms_acceleration", "error_peak_reaction", "error_rms_reaction",
    "reference_error_peak_acceleration", "reference_error_rms_acceleration", "reference_error_peak_reaction",
    "reference_error_rms_reaction", "predicted_seconds", "measured_seconds", "error_frequency",
]
"""The study table's columns, in order."""


@dataclass(frozen=True)
class Response:
    """The histories of one setting.

    Attributes
    ----------
    dt : float
        Step between records, s (from t = 0).
    displacement : ndarray (n_records, n_steps + 1, 2 n_nodes)
        Relative to the ground, m, x then y of each output node.
    status : ndarray (n_records,) of str
        ok, diverged or failed.
    acceleration : ndarray (n_records, n_steps + 1, 2 n_nodes), optional
        Absolute, m/s^2, as displacement.
    reaction : ndarray (n_records, n_steps + 1, n_reaction_rows), optional
        Support reactions, N.
    drift : ndarray (n_records, n_steps + 1, n_drifts), optional
        A yielding scene's drift ratios of its ``[output] drifts`` pairs, 1.
    hinge_rotation : ndarray (n_records, n_steps + 1, n_hinges), optional
        A frame with plastic hinges: their plastic rotations, rad.
    """

    dt: float
    displacement: np.ndarray
    status: np.ndarray
    acceleration: np.ndarray | None = None
    reaction: np.ndarray | None = None
    drift: np.ndarray | None = None
    hinge_rotation: np.ndarray | None = None

    @property
    def ok(self):
        """Every record's run ended ``ok``."""
        return bool(np.all(self.status == OK))

    @property
    def outcome(self):
        """``ok``, or the status of the first run that did not end ok."""
        bad = [s for s in self.status if s != OK]
        return str(bad[0]) if bad else OK

    @property
    def kept(self):
        """Every record's run ended ``ok`` or ``collapsed`` (its peaks are what it reached)."""
        return bool(np.all(np.isin(self.status, KEEPS_PEAKS)))


@dataclass(frozen=True)
class Reference:
    """What the errors are measured against, and how well it is converged.

    Attributes
    ----------
    response : Response
    refinement, elements : int
        Mesh factor and total elements of the frame.
    label : str
        E.g. ``"ancf newmark dt=0.00015625 s elements=48 (refinement 4)"``.
    step_change, mesh_change : tuple of float
        (peak, RMS) relative change of the reference's displacement when its step is doubled, and
        when its mesh is halved: upper estimates of its own time and mesh errors.
    changes : dict
        quantity: (step_change, mesh_change), the same for each of QUANTITIES.
    convergence : dict
        A yielding scene's: quantity (``peak drift``, ``peak hinge rotation``, ``collapse
        intensity``): `seisframe.study._yielding.Convergence`, from its runs at dt, 2 dt and 4 dt.
    ladder : Ladder or None
        A yielding scene with a collapse limit and records: the collapse ladder.
    climb : Climb or None
        The reference's runs up it.
    """

    response: Response
    refinement: int
    elements: int
    label: str
    step_change: tuple
    mesh_change: tuple
    changes: dict = field(default_factory=dict)
    convergence: dict = field(default_factory=dict)
    ladder: object = None
    climb: object = None

    @property
    def converged(self):
        """Every checked quantity's Richardson estimate is within REFERENCE_TOLERANCE (True with none)."""
        return all(c.converged for c in self.convergence.values())

    @property
    def error(self):
        """(peak, RMS): the larger of the step and mesh changes, an upper estimate of the reference's error."""
        return tuple(max(a, b) for a, b in zip(self.step_change, self.mesh_change))

    def error_of(self, quantity):
        """(peak, RMS) upper estimate of the reference's own error in one of QUANTITIES (NaN if unknown)."""
        if quantity not in self.changes:
            return (math.nan, math.nan)
        step, mesh = self.changes[quantity]
        return tuple(max(a, b) for a, b in zip(step, mesh))


@dataclass
class Study:
    """The outcome of a study: its table (one row a setting), its reference, its scene, and where
    asked (``[study] departure``) the departures of the small-displacement models from ancf; of a
    yielding scene with a collapse ladder, each setting's climb (None: not run), row by row."""

    table: pd.DataFrame
    reference: Reference
    scene: object
    departures: list = field(default_factory=list)
    climbs: list = field(default_factory=list)


def _runner(scene, formulation, integrator, refinement, dt, modes=0, workers=1, every=1):
    state = scene.state(refinement, formulation)
    if scene.yielding:  # the drift pairs' nodes too, and a run stops at the collapse, as the campaign's
        outputs = make_outputs(state.model, output_nodes(scene), every, drifts=scene.drifts,
                               collapse_drift=scene.collapse_drift)
    else:
        outputs = make_outputs(state.model, scene.nodes, every)
    a = scene.campaign.analysis

    def run(ground):
        return run_many(state.model, formulation, integrator, outputs, ground, dt, state.initial,
                        alpha=scene.alpha, beta=scene.beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                        max_iterations=a.max_iterations, step_cuts=a.step_cuts, modes=modes or a.modes,
                        quantities=QUANTITIES,
                        workers=workers, damping_stiffness=damping_stiffness(scene.campaign))
    return run


def _response(dt, result, scene=None):
    """The Response of a run's result; of a yielding scene, with its drifts and hinge rotations, the
    records beyond the scene's output nodes dropped, and its collapses named (`settle`)."""
    if scene is None or not scene.yielding:
        return Response(dt, result["displacement"], result["status"].astype(str), result["acceleration"],
                        result["reaction"])
    nodes = output_nodes(scene)
    width = 2 * len(scene.nodes)
    drift = drift_histories(scene, result["displacement"], nodes)
    hinges = result.get("hinge_rotation")
    displacement, acceleration = result["displacement"], result["acceleration"]
    status = settle(result["status"], result["stop_reason"], drift, scene.collapse_drift,
                    (displacement, acceleration, result["reaction"], hinges))
    return Response(dt, displacement[..., :width], status, acceleration[..., :width], result["reaction"], drift,
                    hinges)


def simulate(scene, formulation, integrator, refinement, dt, modes=0, workers=1) -> Response:
    """Run the scene once (every record) with one setting, recording every step; dt in s."""
    result = _runner(scene, formulation, integrator, refinement, dt, modes, workers)(scene.ground(dt))
    return _response(dt, result, scene)


def _timed(call, argument):
    start = time.perf_counter()
    out = call(argument)
    return time.perf_counter() - start, out


@dataclass(frozen=True)
class Measurement:
    """What measuring a setting gave.

    Attributes
    ----------
    response : Response or None
        None when the setting was skipped (predicted above the budget).
    seconds_per_run : float
        s a run (one record) on one thread; NaN unless every run ended ok.
    predicted : float
        Predicted wall time of the measurement (result run and timed batches), s.
    measured : float
        Its measured wall time, s (NaN: skipped).
    """

    response: Response | None
    seconds_per_run: float
    predicted: float
    measured: float


def _batches(run, ground, seconds, min_time):
    """The best per-run time of REPEATS timed batches of copies of the records, s."""
    n = ground.shape[0]
    copies = math.ceil(min_time / REPEATS / max(seconds, 1e-9))
    batch = np.tile(ground, (copies, 1))
    best = seconds / n
    for _ in range(REPEATS):
        spent, _ = _timed(run, batch)
        best = min(best, spent / (copies * n))
    return best


def measure(scene, setting, dt, min_time, record_step=0.0, budget=None, extra_runs=0) -> Measurement:
    """Predict a setting's cost, then (within the budget) run it and time it on one thread.

    A probe (`seisframe.study._budget.probe`: the kernels compiled, then two short timed runs)
    predicts the measurement's wall time; above `budget` the setting is not run. Else the timed run
    gives the result. When it lasts less than `min_time` (s), REPEATS batches of enough copies of
    the records to last `min_time` / REPEATS each are timed too, and the best per-run time counts
    (setup such as assembly and modal operators is then shared by the copies, as by the runs of a
    campaign).

    Parameters
    ----------
    record_step : float
        s: a step dt finer than this is recorded only every ``floor(record_step / dt)`` steps
        (central difference against a coarser reference: saves memory, not accuracy).
    budget : float, optional
        s; None: no budget.
    extra_runs : int
        Runs of the scene's length the setting makes besides (a yielding scene's collapse ladder):
        their predicted time is part of the prediction compared with the budget.

    Returns
    -------
    Measurement
        Of a yielding scene, timed when every run ended ok or collapsed (a collapsed run's time is
        its time to collapse, as in a campaign).
    """
    every = max(int(record_step / dt * (1 + 1e-9)), 1)
    run = _runner(scene, setting.formulation, setting.integrator, setting.refinement, dt, setting.modes,
                  every=every)
    ground = scene.ground(dt)
    n_steps, n_records = ground.shape[1] - 1, ground.shape[0]

    def within(cost):  # well within the budget: no need to resolve the cost of a step further
        return budget is not None and predicted_total(cost) <= budget / 3

    def predicted_total(cost):
        extra = cost.seconds(n_steps, extra_runs) if extra_runs else 0.0
        return predicted_seconds(cost, n_steps, n_records, min_time, REPEATS) + extra
    predicted = predicted_total(probe(run, ground, within))
    if budget is not None and predicted > budget:
        return Measurement(None, math.nan, predicted, math.nan)
    start = time.perf_counter()
    seconds, result = _timed(run, ground)
    response = _response(dt * every, result, scene)
    if not (response.kept if scene.yielding else response.ok):
        return Measurement(response, math.nan, predicted, time.perf_counter() - start)
    per_run = seconds / ground.shape[0]
    if seconds < min_time:
        per_run = _batches(run, ground, seconds, min_time)
    return Measurement(response, per_run, predicted, time.perf_counter() - start)


def _resample(grid, dt, u):
    t = np.arange(u.shape[0]) * dt
    return np.column_stack([np.interp(grid, t, u[:, j]) for j in range(u.shape[1])])


def _common_grid(dt, u, dt_ref, u_ref):
    """Both histories on the coarser of the two grids over their common span, the finer interpolated."""
    end = min((u.shape[0] - 1) * dt, (u_ref.shape[0] - 1) * dt_ref) * (1 + 1e-12)
    if dt >= dt_ref:
        n = int(np.sum(np.arange(u.shape[0]) * dt <= end))
        return u[:n], _resample(np.arange(n) * dt, dt_ref, u_ref)
    n = int(np.sum(np.arange(u_ref.shape[0]) * dt_ref <= end))
    return _resample(np.arange(n) * dt_ref, dt, u), u_ref[:n]


def history_errors(dt, u, dt_ref, u_ref):
    """Relative peak and RMS errors of one history against a reference.

    Parameters
    ----------
    dt, dt_ref : float
        Steps of the two histories, s (both start at t = 0).
    u, u_ref : ndarray (n_t, n_components)
        Displacement, m (or acceleration, m/s^2, or reaction, N: the same definitions).

    Returns
    -------
    peak : float
        max over components of ``|peak − peak_ref| / peak_ref``, peaks being max |u| over each one's
        own steps (as a result's ``peak_displacement``); components whose reference peak is below
        PEAK_FLOOR of the largest are left out (their relative error says nothing).
    rms : float
        RMS over time and components of ``u − u_ref``, on the coarser grid, divided by the RMS of the
        reference's motion about its initial state ``u_ref − u_ref(0)``.
    """
    a, b = _common_grid(dt, u, dt_ref, u_ref)
    motion = np.sqrt(np.mean((b - b[0]) ** 2))
    if np.abs(u_ref).max() == 0 or motion == 0:
        raise SeisframeError("study: the reference does not move (no ground motion, and the frame starts "
                             "at rest in equilibrium): there is nothing to measure")
    return peak_difference(u, u_ref), float(np.sqrt(np.mean((a - b) ** 2)) / motion)


def compare(response, reference, quantity="displacement"):
    """(peak, RMS) relative errors of a response against a reference response in one of QUANTITIES:
    the worst over the records; NaN unless every run ended ok (or when either did not record it)."""
    if response is None or not response.ok:
        return math.nan, math.nan
    histories, references = getattr(response, quantity), getattr(reference, quantity)
    if histories is None or references is None or histories.shape[-1] == 0:
        return math.nan, math.nan
    pairs = [history_errors(response.dt, u, reference.dt, r) for u, r in zip(histories, references)]
    return max(p for p, _ in pairs), max(r for _, r in pairs)


def _changes(runs):
    return {q: (compare(runs[1], runs[0], q), compare(runs[2], runs[0], q)) for q in QUANTITIES}


def reference_solution(scene, steps, refinements) -> Reference:
    """The reference: ancf, Newmark, the finest step / REFERENCE_DIVISOR, twice the finest mesh.

    Two more runs estimate its error: the same at twice its step, and at half its mesh (the grid's
    finest). The three run on two threads.

    Raises
    ------
    SeisframeError
        When one of the three does not end ok.
    """
    dt = min(steps) / REFERENCE_DIVISOR
    fine = 2 * max(refinements)
    jobs = [(fine, dt), (fine, 2 * dt), (max(refinements), dt)]
    for refinement, _ in jobs:
        scene.state(refinement, "ancf")
    with ThreadPoolExecutor(max_workers=2) as pool:
        runs = list(pool.map(lambda job: simulate(scene, "ancf", "newmark", *job), jobs))
    elements = scene.state(fine, "ancf").model.n_elements
    label = f"ancf newmark dt={dt:.6g} s elements={elements} (refinement {fine})"
    for (refinement, step), run in zip(jobs, runs):
        if not run.ok:
            raise SeisframeError(f"study: the reference run (ancf newmark dt={step:.6g} s, refinement "
                                 f"{refinement}) ended {run.outcome}: give smaller [study] dt")
    changes = _changes(runs)
    step, mesh = changes["displacement"]
    return Reference(runs[0], fine, elements, label, step, mesh, changes)


def _errors(response, reference):
    out = {}
    for quantity in QUANTITIES:
        peak, rms = compare(response, reference.response, quantity)
        ref_peak, ref_rms = reference.error_of(quantity)
        out.update({f"error_peak_{quantity}": peak, f"error_rms_{quantity}": rms,
                    f"reference_error_peak_{quantity}": ref_peak, f"reference_error_rms_{quantity}": ref_rms})
    return out


def _row(scene, setting, reference, min_time, budget=None):
    """The row of one setting, and (a yielding scene with a collapse ladder) its climb, or None."""
    state = scene.state(setting.refinement, setting.formulation)
    limit = scene.critical_step(setting.refinement, setting.formulation)
    explicit = setting.integrator == "central-difference"
    dt = setting.critical_fraction * limit if explicit else setting.dt
    ladder = reference.ladder
    m = measure(scene, setting, dt, min_time, reference.response.dt, budget,
                extra_runs=ladder.runs if ladder is not None else 0)
    n = state.model.n_coordinates
    ran = m.response is not None
    status = m.response.outcome if ran else SKIPPED.format(seconds=m.predicted, budget=budget)
    row = {
        "formulation": setting.formulation, "integrator": setting.integrator, "dt": dt,
        "elements": state.model.n_elements, "refinement": setting.refinement,
        "modes": min(setting.modes, n) if setting.integrator == "modal" else 0, "steps": scene.n_steps(dt),
        "seconds_per_run": m.seconds_per_run, "stable": ran and m.response.ok and not (explicit and dt > limit),
        "status": status, "reference": reference.label, "critical_step": limit,
        **_errors(m.response, reference), "predicted_seconds": m.predicted, "measured_seconds": m.measured,
        "error_frequency": scene.frequency_error(setting.refinement),
    }
    if not scene.yielding:
        return row, None
    climbed = None
    if ran and ladder is not None:
        start = time.perf_counter()
        every = max(int(reference.response.dt / dt * (1 + 1e-9)), 1)
        climbed = climb(scene, ladder, setting.formulation, setting.integrator, setting.refinement, dt, every)
        row["measured_seconds"] += time.perf_counter() - start
    row.update(_yielding_columns(scene, m.response, reference, climbed))
    row["stable"] = (ran and m.response.kept and not (explicit and dt > limit)
                     and not (climbed is not None and climbed.failed.any()))
    return row, climbed


YIELDING_COLUMNS = [
    "error_peak_drift", "error_peak_hinge_rotation", "error_collapse_intensity", "collapse_intensity",
    "reference_error_peak_drift", "reference_error_peak_hinge_rotation", "reference_error_collapse_intensity",
    "peak_drift", "peak_hinge_rotation", "collapsed_runs", "failed_runs",
]
"""The columns a yielding scene's table has after COLUMNS, in order."""

CONVERGENCE_COLUMNS = {"peak drift": "reference_error_peak_drift",
                       "peak hinge rotation": "reference_error_peak_hinge_rotation",
                       "collapse intensity": "reference_error_collapse_intensity"}
"""The reference's Richardson estimate of each checked quantity, and its column."""


def _largest(history):
    """The largest |value| of a history over its runs and samples (NaN: none recorded)."""
    if history is None or history.size == 0 or not np.isfinite(history).any():
        return math.nan
    return float(np.nanmax(np.abs(history)))


def _yielding_columns(scene, response, reference, climbed):
    """The yielding scene's columns of a setting (YIELDING_COLUMNS): errors on ok runs only."""
    ref = reference.response
    both = response is not None and response.ok and ref.ok
    out = {"error_peak_drift": relative_change(response.drift, ref.drift) if both else math.nan,
           "error_peak_hinge_rotation": relative_change(response.hinge_rotation, ref.hinge_rotation, YIELD_ROTATION)
           if both else math.nan,
           "error_collapse_intensity": math.nan, "collapse_intensity": math.nan}
    if climbed is not None:
        out["error_collapse_intensity"] = capacity_change(climbed.capacity, reference.climb.capacity)
        out["collapse_intensity"] = float(np.median(climbed.capacity))
    for quantity, column in CONVERGENCE_COLUMNS.items():
        found = reference.convergence.get(quantity)
        out[column] = found.estimate if found is not None else math.nan
    ran = response is not None
    kept = ran and response.kept  # a failed run's peaks are not kept, as in a campaign
    out["peak_drift"] = _largest(response.drift) if kept else math.nan
    out["peak_hinge_rotation"] = _largest(response.hinge_rotation) if kept else math.nan  # < YIELD_ROTATION: elastic
    statuses = response.status if ran else []
    out["collapsed_runs"] = runs_named(scene, statuses, reference.ladder, climbed, (COLLAPSED,))
    out["failed_runs"] = runs_named(scene, statuses, reference.ladder, climbed, (FAILED, DIVERGED))
    return out


def _convergence(runs, climbs):
    """The reference's Convergence of each quantity it can be checked in: runs and climbs at dt, 2 dt
    and 4 dt (climbs None without a ladder)."""
    found = {}
    checked = (("peak drift", "drift", 0.0), ("peak hinge rotation", "hinge_rotation", YIELD_ROTATION))
    for quantity, name, floor in checked:
        fine, middle, coarse = (getattr(r, name) for r in runs)
        change = relative_change(middle, fine, floor)
        if np.isfinite(change):
            found[quantity] = richardson(quantity, change, relative_change(coarse, middle, floor))
    if climbs is not None:
        fine, middle, coarse = (c.capacity for c in climbs)
        change = capacity_change(middle, fine)
        if np.isfinite(change):
            found["collapse intensity"] = richardson("collapse intensity", change, capacity_change(coarse, middle))
    return found


def _yielding_label(dt, elements, refinement, convergence, mesh_drift):
    label = f"ancf newmark dt={dt:.6g} s elements={elements} (refinement {refinement})"
    if convergence:
        verdict = ("converged" if all(c.converged for c in convergence.values())
                   else "NOT converged")
        label += (f"; Richardson on dt, 2 dt, 4 dt: " + ", ".join(c.words() for c in convergence.values())
                  + f": {verdict} (each within {100 * REFERENCE_TOLERANCE:g} %)")
    if np.isfinite(mesh_drift):
        label += f"; twice the elements change its peak drift by {100 * mesh_drift:.2g} %"
    return label


def yielding_reference(scene, steps, refinements) -> Reference:
    """The reference of a yielding scene: ancf, Newmark, the finest step / REFERENCE_DIVISOR, on the
    grid's finest mesh (its study is of the step and the formulation), with its collapse ladder.

    With a collapse limit and records, the ladder is hunted on it first (`hunt_ladder`; of an
    ``[scale] ida`` scene, the scene's intensity is then chosen on it, `scene_intensity`). Runs at
    2 dt and 4 dt (the scene and the ladder) check its convergence in the step Richardson-style
    (`richardson`: peak drift, peak hinge rotation, collapse intensity), and one on twice the mesh
    gives the mesh changes; the ``reference_error_*`` of displacement, acceleration and reactions
    are the larger of the 2 dt and mesh changes, as for an elastic scene.

    Raises
    ------
    SeisframeError
        When one of its timed scene runs fails or diverges (without collapsing).
    """
    dt = min(steps) / REFERENCE_DIVISOR
    fine = max(refinements)
    ladder = climbed = None
    if scene.records and np.isfinite(scene.collapse_drift) and scene.drifts:
        ladder, climbed = hunt_ladder(scene, fine, dt)
        if scene.campaign.scale.ida is not None:
            scene.set_intensity(scene_intensity(ladder, climbed))
    jobs = [(fine, dt), (fine, 2 * dt), (fine, 4 * dt), (2 * fine, dt)]
    for refinement, _ in jobs:
        scene.state(refinement, "ancf")
    with ThreadPoolExecutor(max_workers=2) as pool:
        runs = list(pool.map(lambda job: simulate(scene, "ancf", "newmark", *job), jobs))
    for (refinement, step), run in zip(jobs, runs):
        if not run.kept:
            raise SeisframeError(f"study: the reference run (ancf newmark dt={step:.6g} s, refinement "
                                 f"{refinement}) ended {run.outcome}: give smaller [study] dt")
    climbs = None
    if ladder is not None:
        climbs = [climbed] + [climb(scene, ladder, "ancf", "newmark", fine, step) for step in (2 * dt, 4 * dt)]
    convergence = _convergence(runs[:3], climbs)
    elements = scene.state(fine, "ancf").model.n_elements
    label = _yielding_label(dt, elements, fine, convergence, relative_change(runs[3].drift, runs[0].drift))
    changes = _changes([runs[0], runs[1], runs[3]])
    step, mesh = changes["displacement"]
    return Reference(runs[0], fine, elements, label, step, mesh, changes, convergence, ladder, climbed)


def run_study(campaign_file, progress=None, budget=None, departure=None) -> Study:
    """Measure every setting of a campaign's ``[study]`` grid on its scene.

    Parameters
    ----------
    campaign_file : seisframe.config.CampaignFile
    progress : callable, optional
        Called with (done, total) after the reference and after each setting.
    budget : float, optional
        s, instead of ``[study] budget`` (0: no budget).
    departure : float, optional
        Instead of ``[study] departure``: the relative difference of `linear`'s and `pdelta`'s peaks
        from `ancf`'s whose scale is searched for (`seisframe.study.find_departures`).

    Returns
    -------
    Study
        Its table has one row a setting, with the columns COLUMNS; of a yielding scene
        (`seisframe.study._scene.is_yielding`: plastic hinges, a collapse limit or an adaptive IDA)
        also YIELDING_COLUMNS, against `yielding_reference`.
    """
    scene = prepare_scene(campaign_file)
    spec = scene.spec
    yielding = scene.yielding
    settings = expand_settings(spec, scene.base_dt, scene.campaign.analysis.modes,
                               static=scene.campaign.analysis.initial == "static",
                               hinged=any(m.plastic_hinges for m in scene.campaign.frame.members), yielding=yielding)
    total = len(settings) + 1
    steps, refinements = study_steps(spec, scene.base_dt, yielding), study_refinements(spec, yielding)
    if yielding:
        reference = yielding_reference(scene, steps, refinements)
    else:
        reference = reference_solution(scene, steps, spec.refinement)
    if progress:
        progress(1, total)
    budget = spec.budget_seconds if budget is None else (budget or None)
    rows, climbs = [], []
    for i, setting in enumerate(settings):
        row, climbed = _row(scene, setting, reference, spec.min_time, budget)
        rows.append(row)
        climbs.append(climbed)
        if progress:
            progress(i + 2, total)
    table = pd.DataFrame(rows)
    # errors closer than the reference's own are not resolved; a yielding scene's settings share its mesh
    table["pareto"] = pareto_front(table, reference.step_change[0] if yielding else reference.error[0])
    threshold = spec.departure if departure is None else departure
    departures = []
    if threshold:
        formulations = [f for f in ("linear", "pdelta") if f in spec.formulations] or ["linear", "pdelta"]
        departures = find_departures(scene, threshold, min(steps), max(refinements), formulations)
    columns = COLUMNS + YIELDING_COLUMNS if yielding else COLUMNS
    return Study(table[columns], reference, scene, departures, climbs if reference.ladder is not None else [])
