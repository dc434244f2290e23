"""Running, timing and comparing the settings of a study against one converged reference."""
from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._errors import SeisframeError
from ..solvers import make_outputs, run_many
from ..vocabulary import OK
from ._grid import expand_settings, study_steps
from ._plot import pareto_front
from ._scene import prepare_scene

__all__ = ["Response", "Reference", "Study", "COLUMNS", "REPEATS", "PEAK_FLOOR", "REFERENCE_DIVISOR",
           "simulate", "measure", "history_errors", "compare", "reference_solution", "run_study"]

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
]
"""The study table's columns, in order."""


@dataclass(frozen=True)
class Response:
    """Displacement histories of one setting.

    Attributes
    ----------
    dt : float
        Step between records, s (from t = 0).
    displacement : ndarray (n_records, n_steps + 1, 2 n_nodes)
        Relative to the ground, m, x then y of each output node.
    status : ndarray (n_records,) of str
        ok, diverged or failed.
    """

    dt: float
    displacement: np.ndarray
    status: np.ndarray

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
        (peak, RMS) relative change of the reference when its step is doubled, and when its mesh is
        halved: upper estimates of its own time and mesh errors.
    """

    response: Response
    refinement: int
    elements: int
    label: str
    step_change: tuple
    mesh_change: tuple

    @property
    def error(self):
        """(peak, RMS): the larger of the step and mesh changes, an upper estimate of the reference's error."""
        return tuple(max(a, b) for a, b in zip(self.step_change, self.mesh_change))


@dataclass
class Study:
    """The outcome of a study: its table (one row a setting), its reference and its scene."""

    table: pd.DataFrame
    reference: Reference
    scene: object


def _runner(scene, formulation, integrator, refinement, dt, modes=0, workers=1, every=1):
    state = scene.state(refinement, formulation)
    outputs = make_outputs(state.model, scene.nodes, every)
    a = scene.campaign.analysis

    def run(ground):
        return run_many(state.model, formulation, integrator, outputs, ground, dt, state.initial,
                        alpha=scene.alpha, beta=scene.beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                        max_iterations=a.max_iterations, modes=modes or a.modes, quantities=("displacement",),
                        workers=workers)
    return run


def simulate(scene, formulation, integrator, refinement, dt, modes=0, workers=1) -> Response:
    """Run the scene once (every record) with one setting, recording every step; dt in s."""
    result = _runner(scene, formulation, integrator, refinement, dt, modes, workers)(scene.ground(dt))
    return Response(dt, result["displacement"], result["status"].astype(str))


def _timed(call, argument):
    start = time.perf_counter()
    out = call(argument)
    return time.perf_counter() - start, out


def measure(scene, setting, dt, min_time, record_step=0.0):
    """Run a setting and time it on one thread.

    The kernels are compiled first (a run of two steps); the timed run gives the result. When it
    lasts less than `min_time` (s), REPEATS batches of enough copies of the records to last
    `min_time` / REPEATS each are timed too, and the best per-run time counts (setup such as assembly
    and modal operators is then shared by the copies, as by the runs of a campaign).

    Parameters
    ----------
    record_step : float
        s: a step dt finer than this is recorded only every ``floor(record_step / dt)`` steps
        (central difference against a coarser reference: saves memory, not accuracy).

    Returns
    -------
    Response, float
        The result and seconds per run (one record), NaN unless every run ended ok.
    """
    every = max(int(record_step / dt * (1 + 1e-9)), 1)
    run = _runner(scene, setting.formulation, setting.integrator, setting.refinement, dt, setting.modes,
                  every=every)
    ground = scene.ground(dt)
    run(ground[:, :3])
    seconds, result = _timed(run, ground)
    response = Response(dt * every, result["displacement"], result["status"].astype(str))
    if not response.ok:
        return response, math.nan
    n = ground.shape[0]
    per_run = seconds / n
    if seconds < min_time:
        copies = math.ceil(min_time / REPEATS / max(seconds, 1e-9))
        batch = np.tile(ground, (copies, 1))
        for _ in range(REPEATS):
            spent, _ = _timed(run, batch)
            per_run = min(per_run, spent / (copies * n))
    return response, per_run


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
    """Relative peak and RMS errors of one displacement history against a reference.

    Parameters
    ----------
    dt, dt_ref : float
        Steps of the two histories, s (both start at t = 0).
    u, u_ref : ndarray (n_t, n_components)
        Displacement, m.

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
    peak, peak_ref = np.abs(u).max(axis=0), np.abs(u_ref).max(axis=0)
    kept = peak_ref >= PEAK_FLOOR * peak_ref.max()
    a, b = _common_grid(dt, u, dt_ref, u_ref)
    motion = np.sqrt(np.mean((b - b[0]) ** 2))
    if peak_ref.max() == 0 or motion == 0:
        raise SeisframeError("study: the reference does not move (no ground motion, and the frame starts "
                             "at rest in equilibrium): there is nothing to measure")
    error_peak = float(np.max(np.abs(peak[kept] - peak_ref[kept]) / peak_ref[kept]))
    return error_peak, float(np.sqrt(np.mean((a - b) ** 2)) / motion)


def compare(response, reference):
    """(peak, RMS) relative errors of a response against a reference response: the worst over the
    records; NaN unless every run ended ok."""
    if not response.ok:
        return math.nan, math.nan
    pairs = [history_errors(response.dt, u, reference.dt, r)
             for u, r in zip(response.displacement, reference.displacement)]
    return max(p for p, _ in pairs), max(r for _, r in pairs)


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
    return Reference(runs[0], fine, elements, label, compare(runs[1], runs[0]), compare(runs[2], runs[0]))


def _row(scene, setting, reference, min_time):
    state = scene.state(setting.refinement, setting.formulation)
    limit = scene.critical_step(setting.refinement, setting.formulation)
    explicit = setting.integrator == "central-difference"
    dt = setting.critical_fraction * limit if explicit else setting.dt
    response, seconds = measure(scene, setting, dt, min_time, reference.response.dt)
    peak, rms = compare(response, reference.response)
    n = state.model.n_coordinates
    return {
        "formulation": setting.formulation, "integrator": setting.integrator, "dt": dt,
        "elements": state.model.n_elements, "refinement": setting.refinement,
        "modes": min(setting.modes, n) if setting.integrator == "modal" else 0, "steps": scene.n_steps(dt),
        "seconds_per_run": seconds, "stable": response.ok and not (explicit and dt > limit),
        "status": response.outcome, "error_peak_displacement": peak, "error_rms_displacement": rms,
        "reference": reference.label, "reference_error_peak_displacement": reference.error[0],
        "reference_error_rms_displacement": reference.error[1], "critical_step": limit,
    }


def run_study(campaign_file, progress=None) -> Study:
    """Measure every setting of a campaign's ``[study]`` grid on its scene.

    Parameters
    ----------
    campaign_file : seisframe.config.CampaignFile
    progress : callable, optional
        Called with (done, total) after the reference and after each setting.

    Returns
    -------
    Study
        Its table has one row a setting, with the columns COLUMNS.
    """
    scene = prepare_scene(campaign_file)
    spec = scene.spec
    settings = expand_settings(spec, scene.base_dt, scene.campaign.analysis.modes,
                               static=scene.campaign.analysis.initial == "static")
    total = len(settings) + 1
    reference = reference_solution(scene, study_steps(spec, scene.base_dt), spec.refinement)
    if progress:
        progress(1, total)
    rows = []
    for i, setting in enumerate(settings):
        rows.append(_row(scene, setting, reference, spec.min_time))
        if progress:
            progress(i + 2, total)
    table = pd.DataFrame(rows)
    table["pareto"] = pareto_front(table, reference.error[0])
    return Study(table[COLUMNS], reference, scene)
