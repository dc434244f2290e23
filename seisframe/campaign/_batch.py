"""A batch: runs of one variant × damping, the unit of work a core (or a Dask worker) does at once.

`run_batch` is a plain function of a picklable `BatchTask`, so that a thread, a process or a
Dask worker runs the same code on the same arrays: results are the same wherever it runs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..solvers import make_outputs, run_many
from ..vocabulary import OK

__all__ = ["BatchTask", "BatchResult", "run_batch"]


@dataclass(frozen=True)
class BatchTask:
    """Everything one batch needs.

    Attributes
    ----------
    name : str
        Unique among the campaign's batches (the checkpoint piece's name).
    keys : tuple of str
        The key of each run.
    variant, damping : int
        Where the batch sits on those axes.
    direction : {"x", "y"}
        The direction of the batch's ground motions.
    model : seisframe.model.Model
    initial : ndarray (n,)
        Initial displacement, m.
    nodes : list of str
        The kept nodes.
    analysis : AnalysisSpec
    every : int
    quantities : tuple of str
    histories : bool
        Return the histories (else peaks only).
    ground : ndarray (runs, n_steps + 1)
        a_g of each run, m/s^2.
    dt : float
        s.
    alpha, beta : float
        Rayleigh coefficients, 1/s and s.
    """

    name: str
    keys: tuple
    variant: int
    damping: int
    direction: str
    model: object
    initial: np.ndarray
    nodes: list
    analysis: object
    every: int
    quantities: tuple
    histories: bool
    ground: np.ndarray
    dt: float
    alpha: float
    beta: float


@dataclass(frozen=True)
class BatchResult:
    """What a batch returns: per run, its status, the peaks and (optionally) the histories.

    Attributes
    ----------
    name : str
        The task's name.
    keys : tuple of str
        The task's run keys.
    status : ndarray (runs,) of str
    peaks : dict of str to ndarray (runs, width, 2)
        NaN where the run is not ok.
    histories : dict of str to ndarray (runs, time, width, 2)
        Empty when the task asks for peaks only.
    diagnostics : dict of str to ndarray (runs,)
        ``newton_iterations``, ``newton_residual``, ``stop_reason`` (see `run_many`) and ``stopped_at``:
        the time of the first sample a run that is not ok did not reach, s (NaN for ok runs).
    """

    name: str
    keys: tuple
    status: np.ndarray
    peaks: dict
    histories: dict
    diagnostics: dict


def _by_support(model, rows):
    """(runs, time, reaction rows) → (runs, time, support, 2), zero where a support leaves an axis free."""
    index = model.reaction_index
    return np.where(index >= 0, rows[..., np.maximum(index, 0)], 0.0)


def run_batch(task: BatchTask, workers: int = 1) -> BatchResult:
    """Run every run of a batch.

    Parameters
    ----------
    task : BatchTask
    workers : int
        Threads inside the batch (1 when the schedule already spreads batches over the cores).
    """
    a = task.analysis
    outputs = make_outputs(task.model, task.nodes, task.every, task.direction)
    result = run_many(task.model, a.formulation, a.integrator, outputs, task.ground, task.dt, task.initial,
                      alpha=task.alpha, beta=task.beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                      max_iterations=a.max_iterations, modes=a.modes, quantities=task.quantities, workers=workers,
                      direction=task.direction)
    status = np.asarray(result["status"]).astype(str)
    n_runs = len(status)
    histories = {}
    for q in task.quantities:
        data = result[q]
        histories[q] = (_by_support(task.model, data) if q == "reaction"
                        else data.reshape(n_runs, data.shape[1], len(task.nodes), 2))
    bad = status != OK
    peaks = {}
    for q, h in histories.items():
        peak = np.fmax.reduce(np.abs(h), axis=1) if h.shape[1] else np.full((n_runs, *h.shape[2:]), np.nan)
        peak[bad] = np.nan
        peaks[q] = peak
    first = next(iter(histories.values()))
    lost = np.isnan(first).reshape(n_runs, first.shape[1], -1).any(axis=2)
    stopped = np.where(bad & lost.any(axis=1), lost.argmax(axis=1) * task.dt * task.every, np.nan)
    diagnostics = {"newton_iterations": result["newton_iterations"], "newton_residual": result["newton_residual"],
                   "stopped_at": stopped, "stop_reason": np.asarray(result["stop_reason"]).astype(str)}
    return BatchResult(name=task.name, keys=task.keys, status=status, peaks=peaks,
                       histories=histories if task.histories else {}, diagnostics=diagnostics)
