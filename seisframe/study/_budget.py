"""What a setting of a study will cost, from a short timed probe, before it is run."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

__all__ = ["Cost", "PROBE_STEPS", "PROBE_TIME", "probe", "predicted_seconds"]

PROBE_STEPS = 200
"""Steps of the first probe run (fewer if the scene has fewer)."""

PROBE_TIME = 0.02
"""s: a probe shorter than this is run again on four times the steps (up to the scene's)."""


@dataclass(frozen=True)
class Cost:
    """The wall time of one call of a setting's runner, fitted from two probe runs.

    Attributes
    ----------
    setup : float
        s a call, whatever its steps: assembly, factorisation, modal operators, Python.
    per_step : float
        s a step of one record.
    """

    setup: float
    per_step: float

    def seconds(self, n_steps, n_records=1):
        """Predicted wall time of one call on `n_records` records of `n_steps` steps, s."""
        return self.setup + self.per_step * n_steps * n_records


def _timed(call, argument):
    start = time.perf_counter()
    call(argument)
    return time.perf_counter() - start


def _fit(t_short, short, t_long, steps):
    if steps <= short:
        return Cost(0.0, t_long / max(steps, 1))
    per_step = max(t_long - t_short, 0.0) / (steps - short)
    return Cost(max(t_short - short * per_step, 0.0), per_step)


def probe(run, ground, enough=None):
    """Time a setting's runner on the first record's first steps, its kernels compiled.

    Two timed calls, of 2 steps and of `PROBE_STEPS`, give the time a call spends whatever its
    steps and the time of a step. While the steps' part of the longer call is shorter than
    `PROBE_TIME`, or shorter than the 2-step call (the setup's noise would swamp it) and the fit is
    not `enough`, the longer call is made again on 8 times the steps (up to the scene's).

    Parameters
    ----------
    run : callable
        Takes ground accelerations (n_records, n_steps + 1), m/s^2, and runs them.
    ground : ndarray (n_records, n_steps + 1)
    enough : callable, optional
        Cost -> bool: the fit decides what it is for (e.g. it is well within a budget).

    Returns
    -------
    Cost
    """
    n_steps = ground.shape[1] - 1
    first = ground[:1]
    short = min(2, n_steps)
    run(first[:, : short + 1])  # compiles the kernels (once a process; cached on disk)
    t_short = _timed(run, first[:, : short + 1])
    steps = min(max(PROBE_STEPS, short + 1), n_steps)
    t_long = _timed(run, first[:, : steps + 1])
    cost = _fit(t_short, short, t_long, steps)
    while steps < n_steps and (t_long - t_short < PROBE_TIME
                               or (t_long - t_short < t_short and not (enough is not None and enough(cost)))):
        steps = min(8 * steps, n_steps)
        t_long = _timed(run, first[:, : steps + 1])
        cost = _fit(t_short, short, t_long, steps)
    return cost


def predicted_seconds(cost, n_steps, n_records, min_time, repeats):
    """Predicted wall time of measuring a setting, s: its result run of every record, and, when that
    lasts less than `min_time`, the `repeats` timed batches of copies of the records that
    `seisframe.study.measure` adds (the same count of copies as it takes).

    Parameters
    ----------
    cost : Cost
    n_steps, n_records : int
    min_time : float
        s.
    repeats : int
    """
    run = cost.seconds(n_steps, n_records)
    if run >= min_time:
        return run
    copies = math.ceil(min_time / repeats / max(run, 1e-9))
    return run + repeats * cost.seconds(n_steps, copies * n_records)
