"""The adaptive IDA of ``[scale] ida``: hunt, bracket, fill (Vamvatsikos & Cornell 2004).

Each (variant, damping, record) hunts on its own, ``max_runs`` runs in all, each intensity chosen from
the outcomes so far (`next_intensity`): the hunt climbs from ``start`` by steps that grow (the k-th is
``step x (1 + (k - 1) / 2)``) until a run collapses; the bracket bisects between the highest
intensity that did not collapse below the lowest that did (0 when the first run collapses) until
``(high - low) / low < precision``; the fill puts the runs left in the middle of the largest gaps
below the lowest collapse (a fill run that collapses lowers it, and the bracket resumes there). A run
that is not ``ok`` (collapsed, and also diverged or failed: non-convergence is taken as collapse,
as Vamvatsikos & Cornell do) counts as a collapse.

A hunt's runs go in sequence, the hunts side by side (`Hunts`): a hunt's next run is ready the moment
its last one is finished, and the batches are made of the runs ready whenever a core (or a Dask
worker) is free (`seisframe.campaign._schedule.execute_as_ready`), so no core waits for a round of
the other records. The intensities follow from the outcomes alone, so a hunt run again with the same
output follows its stored runs (`Hunts.replay`, by key) before it runs anything: what it reaches is
kept, and the refusal of an output whose runs it would discard comes before any run. The result is
then assembled by the ordinary dynamic path, every run found stored.
"""
from __future__ import annotations

import math

import numpy as np

from .._errors import CampaignInterrupted
from ..store import read_finished
from ..vocabulary import OK
from ._schedule import execute_as_ready, interrupts_at_safe_points

__all__ = ["next_intensity", "collapse_intensity", "Hunts", "run_hunts"]


def next_intensity(spec, tried) -> float:
    """The intensity of a record's next run, or NaN when it has had ``max_runs``.

    Parameters
    ----------
    spec : IdaSpec
    tried : sequence of (float, bool)
        The intensities run so far (m/s^2) and whether each collapsed, in the order run.
    """
    if len(tried) >= spec.max_runs:
        return math.nan
    collapsed = [i for i, c in tried if c]
    if not collapsed:
        if not tried:
            return float(spec.start)
        k = len(tried)  # the k-th step
        return float(tried[-1][0] + spec.step * (1.0 + (k - 1) / 2.0))
    high = min(collapsed)
    below = sorted({0.0, *(i for i, c in tried if not c and i < high)})
    low = below[-1]
    if low == 0.0 or (high - low) / low >= spec.precision:
        return 0.5 * (low + high)
    points = [*below, high]
    gaps = np.diff(points)
    at = int(np.argmax(gaps))
    return 0.5 * (points[at] + points[at + 1])


def collapse_intensity(intensity, status):
    """The lowest intensity whose run is not ok, NaN where none, along the scale axis.

    Parameters
    ----------
    intensity : ndarray (variant, damping, scale, record)
        m/s^2 (NaN: not run).
    status : ndarray of str, the same shape

    Returns
    -------
    ndarray (variant, damping, record)
    """
    failed = (np.asarray(status).astype(str) != OK) & np.isfinite(intensity)
    lowest = np.where(failed, intensity, np.inf).min(axis=2)
    return np.where(np.isfinite(lowest), lowest, np.nan)


class Hunts:
    """The hunts of an ``[scale] ida`` plan, one a (variant, damping, record), and the runs they wait for.

    Each hunt's runs fill its row along ``scale`` of `intensity` and `status` in the order run; the
    plan's factors and keys of a run are set (`DynamicPlan.set_run`) when its hunt chooses it.

    Parameters
    ----------
    plan : DynamicPlan
        With ``ida``.

    Attributes
    ----------
    intensity : ndarray (variant, damping, scale, record)
        Each run's intensity, m/s^2 (NaN: not chosen yet).
    status : ndarray of str, the same shape
        "" until the run's outcome is known.
    ready : list of str
        Keys of runs chosen and not yet given to a batch, in the order chosen.
    """

    def __init__(self, plan):
        self.plan = plan
        n_var, n_damp, _, n_rec = plan.shape
        self.intensity = np.full(plan.shape, np.nan)
        self.status = np.full(plan.shape, "", dtype=object)
        self.done = np.zeros((n_var, n_damp, n_rec), dtype=int)
        self.unit_factor = np.broadcast_to(plan.unit_factor, (n_var, n_rec))
        self.outcomes = {}  # key -> status: stored, or finished now
        self.waiting = {}  # key -> the hunts waiting for its outcome
        self.position = {}  # key -> the grid position of the first hunt waiting for it
        self.ready = []

    @property
    def hunts(self):
        """Every hunt, (variant, damping, record), in the grid's order."""
        return list(np.ndindex(self.done.shape))

    def replay(self, stored):
        """Follow every hunt through the `stored` outcomes ({key: status}) up to its first run not stored."""
        self.outcomes.update(stored)
        for h in self.hunts:
            self._advance(h)

    def reached(self) -> set:
        """The keys of the runs whose outcome is known."""
        return {str(k) for k in self.plan.keys[self.status != ""]}

    def _next(self, h):
        """The position and key of hunt `h`'s next run (None: it has had ``max_runs``)."""
        iv, idamp, ir = h
        k = int(self.done[h])
        tried = [(self.intensity[iv, idamp, j, ir], self.status[iv, idamp, j, ir] != OK) for j in range(k)]
        intensity = next_intensity(self.plan.ida, tried)
        if not np.isfinite(intensity):
            return None
        at = (iv, idamp, k, ir)
        self.intensity[at] = intensity
        return at, self.plan.set_run(at, intensity * self.unit_factor[iv, ir])

    def _advance(self, h):
        """Hunt `h` on through the outcomes known, up to the run it has to wait for."""
        while (step := self._next(h)) is not None:
            at, key = step
            if key in self.outcomes:
                self._record(h, self.outcomes[key])
                continue
            if key not in self.waiting:
                self.ready.append(key)
                self.position[key] = at
            self.waiting.setdefault(key, []).append(h)
            return

    def _record(self, h, status):
        iv, idamp, ir = h
        self.status[iv, idamp, self.done[h], ir] = str(status)
        self.done[h] += 1

    def finished(self, key, status) -> int:
        """A run's outcome: the hunts waiting for it go on (their next runs become ready). Returns how
        many grid positions it fills."""
        self.outcomes[key] = str(status)
        waiting = self.waiting.pop(key, [])
        for h in waiting:
            self._record(h, status)
            self._advance(h)
        return len(waiting)

    def take(self, size):
        """A batch of the runs ready, `size` (runs ready -> runs a batch) at most, of the group of the first
        ready (one variant, damping and direction); None when none is ready."""
        if not self.ready:
            return None
        group = self.plan.group(self.position[self.ready[0]])
        chosen = [k for k in self.ready if self.plan.group(self.position[k]) == group][:max(1, size(len(self.ready)))]
        taken = set(chosen)
        self.ready = [k for k in self.ready if k not in taken]
        return self.plan.batch([(k, *self.position[k]) for k in chosen])

    def outcome(self):
        """(intensity, status) of every run, (variant, damping, scale, record)."""
        return self.intensity, self.status.astype(str)


def stored_outcomes(stored, required) -> dict:
    """The status of every run `stored` (a `RunStore`) holds with the `required` variables, by key."""
    return {f.key: str(status) for f, status, *_ in read_finished(list(stored.usable(required).values()), (), ())}


def run_hunts(hunts, stored, how, progress) -> int:
    """Run the hunts' runs to their ends, each batch as soon as a worker is free, stored at once.

    Parameters
    ----------
    hunts : Hunts
        Replayed (`Hunts.replay`): the runs ready are those no stored run answers.
    stored : RunStore
        Open: each finished batch goes there.
    how : tuple
        (workers, scheduler, batch_size, cores) as `run_campaign` takes them; `cores`: how many run at once.
    progress : Progress
        Told of the runs of the grid as they finish.

    Returns
    -------
    int
        Runs computed.

    Raises
    ------
    CampaignInterrupted
        On Ctrl-C, with the finished runs kept in the checkpoint folder.
    """
    workers, scheduler, batch_size, cores = how
    plan, computed = hunts.plan, 0

    def size(n_ready):
        return batch_size or plan.batch_size(cores, n_ready)

    def keep(batch):
        nonlocal computed
        stored.save(batch.name, batch.keys, batch.status, batch.peaks, batch.histories, batch.diagnostics)
        computed += len(batch.keys)
        filled = sum(hunts.finished(key, status) for key, status in zip(batch.keys, batch.status))
        progress.advance(filled, batch.status)

    with interrupts_at_safe_points() as check:
        try:
            execute_as_ready(lambda: hunts.take(size), keep, workers=workers, scheduler=scheduler, check=check)
        except KeyboardInterrupt:
            done = int((hunts.status != "").sum())
            raise CampaignInterrupted(done, int(np.prod(plan.shape)), _kept_in(stored, done)) from None
    return computed


def _kept_in(stored, done):
    """Where an interrupted hunt's finished runs are: the checkpoint folder, else the previous result (None: none)."""
    if stored.pieces():
        return stored.folder
    return stored.result_path if done else None
