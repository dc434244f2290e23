"""Running a campaign file to its result file: one call, resuming from what is already finished.

A dynamic campaign is planned whole (`plan_dynamic`: every check before any file is touched), its
finished runs found by key (`seisframe.store.RunStore`), the others grouped into batches and spread
over the cores or a Dask cluster; each finished batch goes to disk at once, and the result file is
assembled from there, streamed, and written atomically.
"""
from __future__ import annotations

import threading
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .._errors import CampaignInterrupted
from .. import store
from ..store import Discard, ModalResult, RunStore, StaticResult, held_result, read_finished
from ..vocabulary import SCALE_KINDS, STATUSES, STRAIN_LIMIT
from ._batch import run_batch
from ._ida import Hunts, run_hunts, stored_outcomes
from ._pushover import run_pushover
from ._plan import DynamicPlan, frame_info, plan_dynamic, same_nodes
from ._schedule import execute, interrupts_at_safe_points, local_workers
from ._variants import StrainWarning, at_nodes, prepare_variant, static_member_forces, static_reaction

__all__ = ["run_campaign", "CampaignReport", "Progress", "output_path"]


class Progress:
    """What a campaign tells while it runs; every method does nothing here (subclass to show it)."""

    def planned(self, total: int, kept: int, discarded: int):
        """`total` distinct runs, `kept` of them already finished, `discarded` stored runs no longer wanted."""

    def compiling(self):
        """The kernels are being compiled (the warm-up has taken over half a second)."""

    def advance(self, runs: int, status):
        """`runs` more runs finished; `status` their statuses."""

    def writing(self, path):
        """The result file is being assembled."""


@dataclass(frozen=True)
class CampaignReport:
    """What `run_campaign` did.

    Attributes
    ----------
    path : Path
        The result file.
    kind : {"dynamic", "static", "modal", "pushover"}
    runs : int
        Runs in the grid (variant × damping × scale × record).
    computed : int
        Distinct runs computed now.
    kept : int
        Distinct runs found finished (checkpoint or previous result) and not run again.
    discarded : int
        Stored runs the campaign no longer has (only with ``force``).
    statuses : dict of str to int
        How many runs of the grid ended with each status.
    replaced : str
        What ``force`` replaced, in one line ("" when nothing was).
    """

    path: Path
    kind: str
    runs: int = 0
    computed: int = 0
    kept: int = 0
    discarded: int = 0
    statuses: dict = field(default_factory=dict)
    replaced: str = ""


def output_path(campaign_file, output=None) -> Path:
    """The result file: `output`, or the campaign's ``[output] path`` relative to its folder (default
    ``results/<campaign file's stem>.nc`` there)."""
    return Path(output) if output is not None else campaign_file.output_file


def run_campaign(campaign_file, output=None, *, force=False, force_step=False, workers=None, scheduler=None,
                 batch_size=None, progress=None) -> CampaignReport:
    """Run a campaign file to its result file, resuming what an earlier run of it left finished.

    Parameters
    ----------
    campaign_file : CampaignFile
    output : path, optional
        The result file (default: the campaign's ``[output] path``).
    force : bool
        Replace what the output holds even where runs would be discarded: a result (or checkpoint) of
        another campaign, of a changed axis or of another analysis type. Without it such a campaign
        is refused and the output left as it was; an extended campaign or a resume needs no `force`.
    force_step : bool
        Run central difference above its critical step anyway (as ``analysis.force = true``).
    workers : int, optional
        Local threads (default: every core); with no `scheduler`.
    scheduler : distributed.Client, optional
        Run the batches on this Dask cluster; this process alone writes.
    batch_size : int, optional
        Runs a batch (default: enough batches for every core, bounded in memory).
    progress : Progress, optional

    Returns
    -------
    CampaignReport

    Raises
    ------
    SeisframeError
        For a mistake in the campaign, its records, when another process writes the same output, or
        when the output holds runs the campaign would discard and not `force`.
    CampaignInterrupted
        On Ctrl-C: the finished runs stay in the checkpoint folder.
    """
    target = output_path(campaign_file, output)
    kind = campaign_file.campaign.analysis.type
    if kind in ("static", "modal", "pushover"):
        return _run_whole(campaign_file, target, force)
    plan = plan_dynamic(campaign_file, force_step)
    if plan.ida is None:
        return _run_dynamic(plan, target, progress or Progress(), workers, scheduler, batch_size, force)
    return _run_ida(plan, target, progress or Progress(), workers, scheduler, batch_size, force)


def _run_ida(plan: DynamicPlan, target, progress, workers, scheduler, batch_size, force) -> CampaignReport:
    """An adaptive IDA: the hunts followed through the runs stored at the output (`Hunts.replay`), the
    output refused there if it holds runs the campaign would discard (before any run), the hunts run to
    their ends (`run_hunts`), then the result assembled from the checkpoint as any dynamic campaign's
    (every run found stored)."""
    required = _required(plan)
    with RunStore(target) as stored:
        hunts = Hunts(plan)
        hunts.replay(stored_outcomes(stored, required))
        reached = hunts.reached()
        discard = stored.finished(reached, required)[1]
        discard.check(force)  # before anything runs, or is written
        progress.planned(int(np.prod(plan.shape)), int((hunts.status != "").sum()), discard.runs)
        computed = 0
        if hunts.ready:
            _compile(plan, progress)
            computed = run_hunts(hunts, stored, (workers, scheduler, batch_size, _workers(workers, scheduler)), progress)
    plan.ida_outcome = hunts.outcome()
    report = _run_dynamic(plan, target, _Writing(progress), workers, scheduler, batch_size, force)
    return replace(report, computed=computed, kept=report.kept - computed)


def _required(plan: DynamicPlan):
    """The variables a stored run must have for the plan to use it: its peaks, and its histories if kept."""
    kept = plan.recording.histories if plan.histories else ()
    return [*plan.recording.peaks, *(f"history_{h}" for h in kept)]


def _run_whole(campaign_file, target, force) -> CampaignReport:
    """A static, modal or pushover campaign: computed whole, written over a result of the same campaign quietly;
    anything else at the output (a dynamic result, another campaign's, a checkpoint) only with `force`."""
    kind = campaign_file.campaign.analysis.type
    with RunStore(target) as stored:
        held = held_result(target)
        same = held is not None and held.kind == kind and held.same_campaign(campaign_file.text)
        discard = Discard(held, 0 if held is None or same else (held.runs if held.kind else 1), stored.held_runs(),
                          stored.folder)
        replaced = discard.check(force)
        result = {"static": _static, "modal": _modal, "pushover": run_pushover}[kind](campaign_file)
        store.write_dataset(store.build_dataset(result), target)
        stored.finish()
    return CampaignReport(target, kind, discarded=discard.runs, replaced=replaced)


def _static(campaign_file) -> StaticResult:
    variants = [prepare_variant(cv, "static") for cv in campaign_file.variants]
    nodes = same_nodes(campaign_file, variants)
    forces = None
    if "member_force" in campaign_file.campaign.output.quantities:
        forces = np.array([static_member_forces(v, cv.analysis.formulation)
                           for cv, v in zip(campaign_file.variants, variants)])
    return StaticResult(
        frame=frame_info(campaign_file, variants, nodes),
        displacement=np.array([at_nodes(v.model, nodes, v.initial) for v in variants]),
        reaction=np.array([static_reaction(v, cv.analysis.formulation)
                           for cv, v in zip(campaign_file.variants, variants)]),
        supports=list(variants[0].model.support_names), member_force=forces)


def _modal(campaign_file) -> ModalResult:
    n_modes = campaign_file.campaign.analysis.modes
    variants = [prepare_variant(cv) for cv in campaign_file.variants]
    nodes = same_nodes(campaign_file, variants)
    return ModalResult(frame=frame_info(campaign_file, variants, nodes), rigid_modes=np.array([v.rigid for v in variants]))


class _Outcome:
    """Status and peaks of the grid, filled as runs are found or finish."""

    def __init__(self, plan: DynamicPlan):
        self.plan = plan
        self.status, self.peaks, self.diagnostics = plan.empty_outcome()

    def place(self, key, status, peaks, diagnostics):
        for at in self.plan.positions[key]:
            self.status[at] = status
            for q, value in peaks.items():
                self.peaks[q][at] = value
            for name, value in diagnostics.items():
                self.diagnostics[name][at] = value

    def counts(self):
        values, counts = np.unique(self.status.astype(str), return_counts=True)
        return {str(v): int(c) for v, c in zip(values, counts) if v in STATUSES}


class _Writing(Progress):
    """Of a `Progress`, only `writing` (the runs of an IDA are told by its hunt)."""

    def __init__(self, progress):
        self.progress = progress

    def writing(self, path):
        self.progress.writing(path)


COMPILING_AFTER = 0.5
"""s: a warm-up longer than this is compiling (loading from the disk cache takes ~0.1 s): say so."""


def _compile(plan: DynamicPlan, progress):
    """Compile (or load) the kernels on a two-step run, before the batches start."""
    task = next(plan.tasks(list(plan.positions)[:1], 1))
    tell = threading.Timer(COMPILING_AFTER, progress.compiling)
    tell.start()
    try:
        run_batch(type(task)(**{**task.__dict__, "ground": task.ground[:, :3]}))
    finally:
        tell.cancel()


def _run_dynamic(plan: DynamicPlan, target, progress, workers, scheduler, batch_size, force):
    outcome = _Outcome(plan)
    wanted = set(plan.positions)
    with RunStore(target) as finished_runs:
        kept = plan.recording.histories if plan.histories else ()
        required = _required(plan)
        found, discard = finished_runs.finished(wanted, required)
        replaced = discard.check(force)  # before anything is written
        todo = [k for k in plan.positions if k not in found]
        progress.planned(len(wanted), len(found), discard.runs)
        result = plan.result(outcome.status, outcome.peaks, outcome.diagnostics)  # filled in place
        out = store.ResultFile(result, target, finished_runs.folder / "result.nc.tmp")

        def place(key, status, peaks, histories, diagnostics):
            outcome.place(key, status, peaks, diagnostics)
            if histories:
                for at in plan.positions[key]:
                    out.write(at, histories)

        def keep(batch):
            finished_runs.save(batch.name, batch.keys, batch.status, batch.peaks, batch.histories, batch.diagnostics)
            for row, key in enumerate(batch.keys):
                place(key, batch.status[row], {q: v[row] for q, v in batch.peaks.items()},
                      {q: v[row] for q, v in batch.histories.items()},
                      {k: v[row] for k, v in batch.diagnostics.items()})
            progress.advance(len(batch.keys), batch.status)

        try:
            if todo:
                _compile(plan, progress)  # Ctrl-C as usual: no file is written meanwhile
            with interrupts_at_safe_points() as check:
                for run, status, peaks, histories, diagnostics in read_finished(
                        list(found.values()), plan.recording.peaks, kept):
                    check()
                    place(run.key, status, peaks, histories, diagnostics)
                if todo:
                    size = batch_size or plan.batch_size(_workers(workers, scheduler), len(todo))
                    execute(plan.tasks(todo, size), keep, workers=workers, scheduler=scheduler, check=check)
                check()
                progress.writing(target)
                out.commit()
        except KeyboardInterrupt:  # what is finished stays in the folder; the result is untouched
            raise _interrupted(finished_runs, wanted, required, target) from None
        finally:
            out.close()
        finished_runs.finish()
    warn_strained_runs(plan, outcome.diagnostics["peak_chord_strain"])
    return CampaignReport(target, "dynamic", runs=int(np.prod(plan.shape)), computed=len(todo), kept=len(found),
                          discarded=discard.runs, statuses=outcome.counts(), replaced=replaced)


def _interrupted(finished_runs, wanted, required, target) -> CampaignInterrupted:
    """What an interrupt keeps: the runs finished, and where (the checkpoint folder, or the untouched
    previous result when the folder has none: then it goes, and is not named)."""
    found = finished_runs.finished(wanted, required)[0].values()
    in_folder = any(not f.in_result for f in found)
    return CampaignInterrupted(len(found), len(wanted), finished_runs.folder if in_folder else (target if found else None))


def warn_strained_runs(plan: DynamicPlan, strain):
    """One line when ok runs stretch an element beyond `STRAIN_LIMIT` (`peak_chord_strain`, run grid),
    naming the worst run by its values (variant keys, ζ, scale, record), not its indices."""
    strain = np.asarray(strain, dtype=float)
    over = np.isfinite(strain) & (strain > STRAIN_LIMIT)
    if not over.any():
        return
    at = np.unravel_index(int(np.nanargmax(np.where(over, strain, -1.0))), strain.shape)
    warnings.warn_explicit(
        f"{int(over.sum())} of {over.size} runs stretch an element beyond {STRAIN_LIMIT:.1%} chord strain (the "
        f"largest {np.nanmax(strain):.2%}, {run_words(plan, at)}: peak_chord_strain): there the paper's element "
        "departs from an exact-strain beam (docs/validation.md)", StrainWarning,
        filename=str(plan.campaign_file.path), lineno=0, module="seisframe")


def run_words(plan: DynamicPlan, at) -> str:
    """A run of the grid in words by its values: ``sections.beam.I = 0.0001, ζ = 0.02, target PGA 1.69
    m/s^2, record 'elcentro'`` (``variant 0`` only where [variants] varies nothing)."""
    cf, c = plan.campaign_file, plan.campaign_file.campaign
    words = [f"{key} = {value}" for key, value in zip(cf.variant_keys, cf.variant_values[at[0]])]
    if len(cf.variants) > 1 and not words:
        words.append(f"variant {at[0]}")
    if c.damping is None:
        words.append("undamped")
    elif c.damping.zeta is not None:
        words.append(f"ζ = {c.damping.zeta[at[1]]:g}")
    else:
        words.append(f"α = {c.damping.alpha[at[1]]:g} 1/s, β = {c.damping.beta[at[1]]:g} s")
    if plan.records:
        units, name = SCALE_KINDS[c.scale.kind]
        words.append(f"{name} {c.scale.values[at[2]]:g}" + ("" if units == "1" else f" {units}"))
        words.append(f"record {plan.records[at[3]].name!r}")
    return ", ".join(words)


def _workers(workers, scheduler):
    if scheduler is not None:
        return max(1, len(scheduler.scheduler_info().get("workers", {})))
    return local_workers(workers)
