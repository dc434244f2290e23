"""Collapse of a dynamic run (``[analysis] collapse``), read from its recorded drift ratios.

A run collapses at the first stored sample where the absolute drift ratio of any ``[output] drifts``
pair passes the limit; so does, at its first lost sample, a run the kernels lost to a runaway
displacement (beyond ``system.divergence_limit``: a motion that runs away, not a non-finite state or
a Newton failure, which stay ``diverged`` and ``failed``). The kernels that run one run at a time (a
frame with plastic hinges, `ancf`) stop a run at that record themselves (`seisframe.solvers.run_many`
with the outputs' collapse drift), so a collapsed run costs only its time to collapse; the batched
linear kernels run to the end. Either way the check is made here, after the run, on the samples the
kernels stored (every ``[output] every`` steps), and the records after the collapse sample are NaN,
as they are after a diverged run's stop, so that the histories, the peaks (what the run reached up to
its collapse) and the member forces all end there.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vocabulary import COLLAPSED, DIVERGED
from ._outputs import drift_ratios

__all__ = ["Collapse", "find_collapse", "cut_at_collapse", "apply_collapse", "RUNAWAY", "HINGE_HISTORIES"]

RUNAWAY = "runaway displacement"
"""The kernels' stop reason of a run lost to a runaway displacement (`seisframe.solvers.run_many`)."""


@dataclass(frozen=True)
class Collapse:
    """Which runs of a batch collapsed, when and why.

    Attributes
    ----------
    collapsed : ndarray (runs,) of bool
    sample : ndarray (runs,) of int
        The stored sample of the collapse (the last one a drift-collapsed run keeps; for a runaway the
        first one it lost); -1 where the run did not collapse.
    reason : ndarray (runs,) of str
        "" where the run did not collapse.
    """

    collapsed: np.ndarray
    sample: np.ndarray
    reason: np.ndarray


def find_collapse(rec, model, raw: dict, status, stop_reason, limit: float) -> Collapse:
    """The runs of a batch that reached the collapse drift ratio `limit`, or ran away.

    Parameters
    ----------
    rec : seisframe.store.Recording
        With drift pairs.
    model : seisframe.model.Model
    raw : dict
        What `run_many` returned (its records are read, not changed).
    status, stop_reason : ndarray (runs,) of str
        The kernels' statuses and stop reasons.
    limit : float
        The drift ratio (1) beyond which a run has collapsed.
    """
    drift = np.abs(drift_ratios(rec, model, raw))  # (runs, time, drift); NaN once the run is lost
    with np.errstate(invalid="ignore"):
        passed = drift > limit
    over = passed.any(axis=2)
    by_drift = over.any(axis=1)
    sample = np.where(by_drift, over.argmax(axis=1), -1)
    reason = np.full(len(status), "", dtype=object)
    for r in np.flatnonzero(by_drift):
        pair = int(passed[r, sample[r]].argmax())
        upper, lower = rec.drifts[pair]
        reason[r] = (f"drift ratio {drift[r, sample[r], pair]:.4g} of {upper}-{lower} passed the collapse limit "
                     f"{limit:g}")
    runaway = ~by_drift & (np.asarray(status) == DIVERGED) & (np.asarray(stop_reason) == RUNAWAY)
    lost = np.isnan(drift).any(axis=2)
    for r in np.flatnonzero(runaway):
        sample[r] = int(lost[r].argmax()) if lost[r].any() else drift.shape[1] - 1
        reason[r] = f"{RUNAWAY} (collapse)"
    return Collapse(collapsed=by_drift | runaway, sample=sample, reason=reason.astype(str))


HINGE_HISTORIES = ("hinge_rotation", "hinge_moment")
"""The plastic hinges' records of `run_many` (runs, samples, hinges), cut with the others."""


def cut_at_collapse(raw: dict, collapse: Collapse, names):
    """Set the records `names` of `raw`, and its hinges' (`HINGE_HISTORIES`, where it has them), to NaN
    after each drift-collapsed run's collapse sample (in place): the hinges' histories and peaks end at
    the collapse too, not at the end of a motion that ran on past it."""
    names = [*names, *(name for name in HINGE_HISTORIES if name in raw)]
    for r in np.flatnonzero(collapse.collapsed):
        for name in names:
            raw[name][r, collapse.sample[r] + 1:] = np.nan


def apply_collapse(status, stop_reason, collapse: Collapse):
    """Statuses and stop reasons with the collapsed runs marked ``collapsed``, as new arrays."""
    status = np.where(collapse.collapsed, COLLAPSED, status).astype(str)
    stop_reason = np.where(collapse.collapsed, collapse.reason, stop_reason).astype(str)
    return status, stop_reason
