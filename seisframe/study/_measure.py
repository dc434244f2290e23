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
from ..vocabulary import OK
from ._budget import predicted_seconds, probe
from ._departure import find_departures
from ._grid import expand_settings, study_steps
from ._plot import pareto_front
from ._scene import prepare_scene

__all__ = ["Response", "Reference", "Study", "COLUMNS", "QUANTITIES", "REPEATS", "PEAK_FLOOR", "REFERENCE_DIVISOR",
           "SKIPPED", "Measurement", "simulate", "measure", "peak_difference", "history_errors", "compare", "reference_solution",
           "run_study"]

QUANTITIES = ("displacement", "acceleration", "reaction")
"""What the scene records, and what the errors are measured on: displacement relative to the ground
and absolute acceleration at the output nodes, m and m/s^2, and the support reactions, N."""

SKIPPED = "skipped (predicted {seconds:.3g} s > budget {budget:g} s)"
"""The status of a setting not run: its predicted time is above ``[study] budget``."""

REPEATS = 3
"""Timed batches per setting (after the run that gives its result); the best one counts."""

PEAK_FLOOR = 0.01
"""Components whose reference peak is below this fraction of the largest are left out of the peak error."""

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
    """

    dt: float
    displacement: np.ndarray
    status: np.ndarray
    acceleration: np.ndarray | None = None
    reaction: np.ndarray | None = None

    @property
    def ok(self):
        """Every record's run ended ``ok``."""
        return bool(np.all(self.status == OK))

    @property
    def outcome(self):
        """``ok``, or the status of the first run that did not end ok."""
        bad = [s for s in self.status if s != OK]
        return str(bad[0]) if bad else OK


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
    """

    response: Response
    refinement: int
    elements: int
    label: str
    step_change: tuple
    mesh_change: tuple
    changes: dict = field(default_factory=dict)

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
    asked (``[study] departure``) the departures of the small-displacement models from ancf."""

    table: pd.DataFrame
    reference: Reference
    scene: object
    departures: list = field(default_factory=list)


def _runner(scene, formulation, integrator, refinement, dt, modes=0, workers=1, every=1):
    state = scene.state(refinement, formulation)
    outputs = make_outputs(state.model, scene.nodes, every)
    a = scene.campaign.analysis

    def run(ground):
        return run_many(state.model, formulation, integrator, outputs, ground, dt, state.initial,
                        alpha=scene.alpha, beta=scene.beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                        max_iterations=a.max_iterations, step_cuts=a.step_cuts, modes=modes or a.modes,
                        quantities=QUANTITIES,
                        workers=workers, damping_stiffness=damping_stiffness(scene.campaign))
    return run


def _response(dt, result):
    return Response(dt, result["displacement"], result["status"].astype(str), result["acceleration"],
                    result["reaction"])


def simulate(scene, formulation, integrator, refinement, dt, modes=0, workers=1) -> Response:
    """Run the scene once (every record) with one setting, recording every step; dt in s."""
    result = _runner(scene, formulation, integrator, refinement, dt, modes, workers)(scene.ground(dt))
    return _response(dt, result)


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


def measure(scene, setting, dt, min_time, record_step=0.0, budget=None) -> Measurement:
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

    Returns
    -------
    Measurement
    """
    every = max(int(record_step / dt * (1 + 1e-9)), 1)
    run = _runner(scene, setting.formulation, setting.integrator, setting.refinement, dt, setting.modes,
                  every=every)
    ground = scene.ground(dt)
    n_steps, n_records = ground.shape[1] - 1, ground.shape[0]

    def within(cost):  # well within the budget: no need to resolve the cost of a step further
        return budget is not None and predicted_seconds(cost, n_steps, n_records, min_time, REPEATS) <= budget / 3
    predicted = predicted_seconds(probe(run, ground, within), n_steps, n_records, min_time, REPEATS)
    if budget is not None and predicted > budget:
        return Measurement(None, math.nan, predicted, math.nan)
    start = time.perf_counter()
    seconds, result = _timed(run, ground)
    response = _response(dt * every, result)
    if not response.ok:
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


def peak_difference(u, u_ref):
    """max over components of ``|peak − peak_ref| / peak_ref``, peaks being max |u| over each one's
    own steps; components whose reference peak is below PEAK_FLOOR of the largest are left out.

    Parameters
    ----------
    u, u_ref : ndarray (n_t, n_components) and (n_t_ref, n_components)
        Histories of one quantity (any units, the same for both).

    Returns
    -------
    float
        1; NaN when the reference's largest peak is 0.
    """
    peak, peak_ref = np.abs(u).max(axis=0), np.abs(u_ref).max(axis=0)
    if peak_ref.max() == 0:
        return math.nan
    kept = peak_ref >= PEAK_FLOOR * peak_ref.max()
    return float(np.max(np.abs(peak[kept] - peak_ref[kept]) / peak_ref[kept]))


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
    state = scene.state(setting.refinement, setting.formulation)
    limit = scene.critical_step(setting.refinement, setting.formulation)
    explicit = setting.integrator == "central-difference"
    dt = setting.critical_fraction * limit if explicit else setting.dt
    m = measure(scene, setting, dt, min_time, reference.response.dt, budget)
    n = state.model.n_coordinates
    ran = m.response is not None
    status = m.response.outcome if ran else SKIPPED.format(seconds=m.predicted, budget=budget)
    return {
        "formulation": setting.formulation, "integrator": setting.integrator, "dt": dt,
        "elements": state.model.n_elements, "refinement": setting.refinement,
        "modes": min(setting.modes, n) if setting.integrator == "modal" else 0, "steps": scene.n_steps(dt),
        "seconds_per_run": m.seconds_per_run, "stable": ran and m.response.ok and not (explicit and dt > limit),
        "status": status, "reference": reference.label, "critical_step": limit,
        **_errors(m.response, reference), "predicted_seconds": m.predicted, "measured_seconds": m.measured,
        "error_frequency": scene.frequency_error(setting.refinement),
    }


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
        Its table has one row a setting, with the columns COLUMNS.
    """
    scene = prepare_scene(campaign_file)
    spec = scene.spec
    settings = expand_settings(spec, scene.base_dt, scene.campaign.analysis.modes,
                               static=scene.campaign.analysis.initial == "static",
                               hinged=any(m.plastic_hinges for m in scene.campaign.frame.members))
    total = len(settings) + 1
    reference = reference_solution(scene, study_steps(spec, scene.base_dt), spec.refinement)
    if progress:
        progress(1, total)
    budget = spec.budget_seconds if budget is None else (budget or None)
    rows = []
    for i, setting in enumerate(settings):
        rows.append(_row(scene, setting, reference, spec.min_time, budget))
        if progress:
            progress(i + 2, total)
    table = pd.DataFrame(rows)
    table["pareto"] = pareto_front(table, reference.error[0])
    threshold = spec.departure if departure is None else departure
    departures = []
    if threshold:
        formulations = [f for f in ("linear", "pdelta") if f in spec.formulations] or ["linear", "pdelta"]
        departures = find_departures(scene, threshold, min(study_steps(spec, scene.base_dt)),
                                     max(spec.refinement), formulations)
    return Study(table[COLUMNS], reference, scene, departures)
