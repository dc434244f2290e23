"""The command line: ``seisframe run | check | summary | study | plot | margin | init``, ``seisframe --version``."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ._errors import SeisframeError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False, help="Seismic parametric studies of planar frames.")


def _print_version(value: bool):
    """``--version``: print ``seisframe X.Y.Z`` and leave."""
    if value:
        from . import __version__

        typer.echo(f"seisframe {__version__}")
        raise typer.Exit()


@app.callback()
def _options(version: bool = typer.Option(False, "--version", callback=_print_version, is_eager=True,
                                          help="Print seisframe's version and exit.")):
    """Seismic parametric studies of planar frames."""


def _fail(error: SeisframeError):
    typer.echo(f"seisframe: error: {error}", err=True)
    raise typer.Exit(code=1)


class _RunProgress:
    """`seisframe run`'s words while a campaign runs: a tqdm bar of runs on a terminal, a log line
    at most every few seconds elsewhere, nothing with --quiet."""

    LOG_EVERY = 5.0  # s between log lines when not on a terminal

    def __init__(self, quiet: bool, unit: str = "run"):
        import time

        self.quiet, self.tty, self.unit = quiet, sys.stderr.isatty(), unit
        self.bar, self.done, self.total = None, 0, 0
        self.clock, self.started, self.logged = time.monotonic, time.monotonic(), -np.inf

    def _say(self, text):
        if not self.quiet:
            (self.bar.write if self.bar is not None else typer.echo)(text, **({} if self.bar else {"err": True}))

    def planned(self, total, kept, discarded):
        self.done, self.total = kept, total
        words = f"{total} {self.unit}s"
        if kept:
            words += f": {kept} kept from an earlier run, {total - kept} to run"
        if discarded:
            words += f"; {discarded} stored runs discarded (the campaign no longer has them)"
        self._say(words)

    def compiling(self):
        self._say("compiling the kernels (once; cached on disk for the next runs)...")

    def advance(self, runs, status):
        self.done += runs
        if self.quiet:
            return
        if self.tty:
            if self.bar is None:
                from tqdm import tqdm

                self.bar = tqdm(total=self.total, initial=self.done - runs, unit=self.unit, file=sys.stderr,
                                dynamic_ncols=True)
            self.bar.update(runs)
        elif self.clock() - self.logged >= self.LOG_EVERY or self.done == self.total:
            self.logged = self.clock()
            elapsed = self.clock() - self.started
            typer.echo(f"{self.done}/{self.total} {self.unit}s ({elapsed:.0f} s)", err=True)

    def writing(self, path):
        self.close()
        self._say(f"writing {path}")

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _interrupted(message, progress=None):
    """Ctrl-C: say what is kept and leave at once (running batches are not waited for)."""
    import os

    if progress is not None:
        progress.close()
    typer.echo(f"seisframe: {message}", err=True)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(130)


@app.command()
def run(
    campaign: Path = typer.Argument(..., help="The campaign file (TOML)."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Result file (default: the \\[output] path of the campaign, else results/<CAMPAIGN stem>.nc beside it)."),
    force: bool = typer.Option(False, "--force", help="Replace a result (or checkpoint) at the output whose runs this campaign would discard: another campaign's, a changed axis', another analysis type's; says what it replaced."),
    force_step: bool = typer.Option(False, "--force-step", help="Run central difference above its critical step (as analysis.force = true)."),
    quiet: bool = typer.Option(False, "-q", "--quiet", help="No progress bar or log lines."),
    threads: Optional[int] = typer.Option(None, "--threads", min=1, help="Local threads (default: every core)."),
    workers: Optional[int] = typer.Option(None, "--workers", min=1, help="Start a local Dask cluster of N worker processes and run there."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Send the batches to the Dask scheduler at ADDRESS (e.g. tcp://host:8786)."),
    batch_size: Optional[int] = typer.Option(None, "--batch-size", min=1, help="Runs a batch (default: enough batches for every core)."),
):
    """Run a campaign and write its result dataset (netCDF4); run again with the same output to resume."""
    from ._errors import CampaignInterrupted
    from .campaign import dask_client, run_campaign
    from .config import load_campaign

    progress = _RunProgress(quiet)
    client = None
    try:
        cf = load_campaign(campaign)
        if scheduler is not None or workers is not None:
            client = dask_client(scheduler, workers)
        report = run_campaign(cf, output, force=force, force_step=force_step, workers=threads, scheduler=client, batch_size=batch_size,
                              progress=progress)
    except SeisframeError as error:
        progress.close()
        _fail(error)
    except CampaignInterrupted as stop:
        _interrupted(str(stop), progress)
    except KeyboardInterrupt:
        _interrupted("interrupted before any run finished; nothing was written", progress)
    finally:
        if client is not None:
            cluster = client.cluster if workers is not None else None
            client.close()
            if cluster is not None:
                cluster.close()
    progress.close()
    summary = ", ".join(f"{n} {status}" for status, n in report.statuses.items())
    if report.kind == "dynamic":
        summary += f"; {report.computed} run now, {report.kept} kept" if report.kept else ""
    typer.echo(f"wrote {report.path}" + (f" ({summary})" if summary else ""))
    if report.replaced:
        typer.echo(f"seisframe: {report.replaced} (--force)", err=True)


@app.command()
def check(campaign: Path = typer.Argument(..., help="The campaign file (TOML).")):
    """Validate a campaign file and its records; print the model: nodes, elements, coordinates, frequencies,
    the damping each mode gets, and the target spectrum at each variant's scaling period.

    A dynamic campaign is planned as `seisframe run` plans it: what `run` refuses, `check` refuses in
    the same words, and both warn alike (a step too coarse for a mode, a mode the damping misses)."""
    from .campaign import plan_dynamic, prepare_variant, read_inputs, warn_axial_stiffening
    from .campaign._plan import target_heading, target_line
    from .config import load_campaign
    from .records import pga

    try:
        cf = load_campaign(campaign)
        a = cf.campaign.analysis
        typer.echo(f"{cf.path.name}: {cf.campaign.title or '(untitled)'}")
        typer.echo(f"{len(cf.variants)} variant(s), {len(cf.campaign.records)} record(s), "
                   f"analysis {a.type} / {a.formulation} / {a.integrator}")
        dynamic = a.type == "dynamic"
        if dynamic:
            plan = plan_dynamic(cf)
            records, variants, ratios = plan.records, plan.variants, plan.damping_ratio
        else:  # static and modal runs have no damping: nothing to fit, nothing to refuse
            records, variants, ratios = read_inputs(cf), [prepare_variant(cv) for cv in cf.variants], None
            warn_axial_stiffening(cf, variants)
        for record in records:
            typer.echo(f"record {record.name}: {record.npts} points of {record.dt:g} s, PGA {pga(record):.4g} m/s^2"
                       f" ({record.metadata.get('event', '')})")
        if dynamic:
            typer.echo(_run_plan(plan))
        targeted = dynamic and records and cf.target is not None
        if targeted:
            typer.echo(target_heading(cf))
        for i, (cv, v) in enumerate(zip(cf.variants, variants)):
            m = v.model
            label = ", ".join(f"{k} = {val}" for k, val in zip(cf.variant_keys, cf.variant_values[i]))
            typer.echo(f"variant {i}{': ' + label if label else ''}")
            typer.echo(f"  nodes {len(m.node_names)} ({m.n_frame_nodes} named), elements {m.n_elements}, "
                       f"coordinates {m.n_coordinates} free of {len(m.reference)}")
            hz = v.omega[: cv.analysis.modes] / (2 * np.pi)
            typer.echo("  frequencies (Hz): " + " ".join(f"{f:.4g}" for f in hz)
                       + (f"  [{v.rigid} rigid-body mode(s)]" if v.rigid else ""))
            damped = ratios is not None and cv.damping is not None
            typer.echo(_modal_table(v, cv.analysis.modes, ratios[i] if damped else None))
            if damped:
                typer.echo(_damping_note(cv.damping))
            typer.echo(f"  critical central-difference step (undamped): {v.critical_step:.3g} s")
            if targeted:
                typer.echo(target_line(cf, v, i))
    except SeisframeError as error:
        _fail(error)


def _modal_table(variant, n_modes, ratios=None) -> str:
    """The modes as `check` prints them: period, frequency, Γ and effective mass (% of the frame's) along x
    and y, and the ζ achieved (%) by each entry of the damping axis, `ratios` (damping, mode)."""
    from .campaign import participation

    factor, mass, participating = participation(variant, n_modes)
    total = variant.model.total_mass
    damped = "" if ratios is None else "   zeta achieved (%)"
    lines = ["  mode  period (s)  freq (Hz)   Γx        Γy        Mx* (%)  cum.   My* (%)  cum." + damped]
    cumulative = np.nancumsum(mass, axis=0) / total * 100
    for m in range(min(n_modes, len(variant.omega))):
        w = variant.omega[m]
        period = f"{2 * np.pi / w:10.4g}" if w > 0 else "     rigid"
        zeta = "" if ratios is None else "  " + " ".join(
            f"{100 * z:7.3g}" if np.isfinite(z) else "      -" for z in ratios[:, m])
        lines.append(f"  {m + 1:4d}  {period}  {w / (2 * np.pi):9.4g}  {factor[m, 0]:8.3g}  {factor[m, 1]:8.3g}  "
                     f"{mass[m, 0] / total * 100:7.2f} {cumulative[m, 0]:6.1f}  {mass[m, 1] / total * 100:7.2f} "
                     f"{cumulative[m, 1]:6.1f}{zeta}")
    lines.append(f"  frame mass {total:.5g} kg; every mode together moves {participating[0] / total * 100:.1f} % (x), "
                 f"{participating[1] / total * 100:.1f} % (y) of it (the rest sits on the supports)")
    return "\n".join(lines)


def _damping_note(damping) -> str:
    """What the ζ columns of `_modal_table` are: one a damping entry, from the damped eigenvalues."""
    asked = (", ".join(f"{100 * z:g} %" for z in damping.zeta) + f" at modes {damping.modes}"
             if damping.zeta is not None else f"{len(damping.alpha)} explicit (alpha, beta) pair(s)")
    return (f"  zeta achieved: one column a damping entry ({asked}), -Re(lambda)/|lambda| of the damped "
            f"eigenvalues of C = alpha M + beta K ({damping.stiffness} stiffness)")


_LIMITS = {
    "newmark": "implicit, unconditionally stable (average acceleration: no numerical damping)",
    "hht": "implicit, unconditionally stable, damps the highest modes",
    "central-difference": "explicit: stable below each variant's critical step (below)",
    "modal": "exact for piecewise-linear input on the modes kept",
}


def _run_plan(plan):
    """One line: the step, duration and steps of every run, how many runs, the integrator's limits."""
    a = plan.campaign.analysis
    n_variants, n_damping, n_scale, n_record = plan.shape
    extra = f" of {a.modes} modes" if a.integrator == "modal" else ""
    return (f"run plan: dt {plan.dt:g} s, {plan.n_steps * plan.dt:g} s ({plan.n_steps} steps) a run, "
            f"{int(np.prod(plan.shape))} run(s) = {n_variants} variant(s) x {n_damping} damping x {n_scale} scale(s) x "
            f"{n_record} record(s); {a.formulation} {a.integrator}{extra}: {_LIMITS[a.integrator]}")


@app.command()
def summary(
    result: Path = typer.Argument(..., help="A result file written by seisframe run."),
    csv: Optional[Path] = typer.Option(None, "--csv", help="Also write the run table to FILE (CSV): one row a run, its axes, intensity, every peak_* (a column a node/support/drift and axis, its units in the header), status and stop reason; dynamic results only."),
):
    """Print what a result holds: axes, run statuses and the median peak response over the ok runs of the records."""
    from .store import open_result, summarize

    try:
        ds = open_result(result)
        with ds:
            lines = summarize(ds).lines() + _ida_lines(ds)
            if csv is not None:
                lines.append(f"wrote {_write_run_table(ds, csv)}")
    except SeisframeError as error:
        _fail(error)
    typer.echo(f"{result}: " + "\n".join(lines))


def _ida_lines(ds):
    """`summary` of an adaptive IDA: its hunts by variant and damping (`seisframe.analysis.ida_summary`)."""
    from .analysis import ida_summary_lines

    return ida_summary_lines(ds)


def _write_run_table(ds, path):
    """`summary --csv`: the run table (`seisframe.analysis.run_table`) to a CSV file, whole or not at all."""
    from ._atomic import write_atomically
    from .analysis import run_table

    table = run_table(ds)
    if path.is_dir():
        raise SeisframeError(f"{path}: is a folder; --csv takes a file name")
    try:
        return write_atomically(path, lambda tmp: table.to_csv(tmp, index=False), "run table")
    except OSError as error:
        raise SeisframeError(f"{path}: cannot write the run table ({error.strerror})") from None


@app.command()
def plot(
    result: Path = typer.Argument(..., help="A result file written by seisframe run."),
    kind: str = typer.Argument(..., help="history | ida | fragility | spectrum | shape | modes | pushover | collapse | animate."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="The figure, .png, .svg or .pdf by its name; animate: .gif or .mp4 (default: <result stem>-<kind>.png, .gif, beside it)."),
    quantity: str = typer.Option("displacement", "--quantity", help="history, ida, fragility: displacement | velocity | acceleration | reaction (ida, fragility: any peak_* of the result)."),
    node: Optional[str] = typer.Option(None, "--node", help="history, ida, fragility: the node (default: the largest peak)."),
    support: Optional[str] = typer.Option(None, "--support", help="history, ida of reaction: the support (default: the largest peak)."),
    drift: Optional[str] = typer.Option(None, "--drift", help="history, ida, fragility of drift_ratio: the pair, upper-lower (default: history the largest peak, ida and fragility the largest over the pairs)."),
    axis: str = typer.Option("x", "--axis", help="history, ida: the component, x | y."),
    variant: Optional[int] = typer.Option(None, "--variant", help="The variant index (default 0)."),
    damping: Optional[float] = typer.Option(None, "--damping", help="The damping ratio, as in the result (default the first)."),
    scale: Optional[float] = typer.Option(None, "--scale", help="history, shape, spectrum: the scale's value, e.g. the target PGA (default the first)."),
    record: Optional[str] = typer.Option(None, "--record", help="history, shape: the record, a name or an index (default the first)."),
    all_records: bool = typer.Option(False, "--all-records", help="history: every record (thin) and their median."),
    time: Optional[float] = typer.Option(None, "--time", help="shape: the time, s (the nearest stored; default: of the largest displacement)."),
    times: Optional[str] = typer.Option(None, "--times", help="shape: several times in one figure, s, e.g. 0.1,0.2,0.5 (each the nearest stored)."),
    frames: Optional[int] = typer.Option(None, "--frames", help="shape: N shapes evenly spaced over the run, in one figure."),
    dynamic: bool = typer.Option(False, "--dynamic", help="shape, animate: the initial state at true scale (dashed) and the change from it magnified: the sway without the static sag."),
    trace: Optional[str] = typer.Option(None, "--trace", help="shape, animate: draw this node's path over the whole run."),
    every: int = typer.Option(1, "--every", min=1, help="animate: one frame every N stored steps."),
    fps: float = typer.Option(20.0, "--fps", min=0.1, help="animate: frames a second."),
    magnify: Optional[float] = typer.Option(None, "--magnify", help="shape, modes, animate: the drawing factor, 1 = true scale (default shape: true scale, or the largest displacement at 10 % of the frame when smaller; modes 15 %)."),
    count: int = typer.Option(4, "--count", help="modes: how many modes."),
    measure: str = typer.Option("auto", "--measure", help="ida, fragility: the intensity measure, auto (the scale's kind) | pga | pgv | pgd | arias_intensity | significant_duration | cav | sa | sa_t1."),
    limit: Optional[float] = typer.Option(None, "--limit", help="fragility: the limit of the peak response, in the result's units (a drift ratio as a ratio: 0.02 for 2 %)."),
    method: str = typer.Option("stripes", "--method", help="fragility: stripes (binomial counts per level) | ida (each record's capacity)."),
    size: str = typer.Option("960x640", "--size", help="The PNG's WIDTHxHEIGHT, pixels."),
    units: str = typer.Option("si", "--units", help="si (the result's units) | g: accelerations in g (history, spectrum, ida, fragility). Drift ratios are drawn in %."),
    log: bool = typer.Option(False, "--log", help="ida: logarithmic axes; fragility: a logarithmic intensity-measure axis."),
    period: Optional[float] = typer.Option(None, "--period", help="collapse: T, s, of S_MT and the SSF (default: the result's scaling period), as margin's --period."),
    ductility: Optional[float] = typer.Option(None, "--ductility", help="collapse: the period-based ductility mu_T (or --pushover)."),
    pushover: Optional[Path] = typer.Option(None, "--pushover", help="collapse: a pushover result whose stored mu_T is used without --ductility."),
    smt: Optional[float] = typer.Option(None, "--smt", help="collapse: S_MT, m/s^2 (default: the result's target spectrum at T times --target-multiple)."),
    target_multiple: float = typer.Option(1.5, "--target-multiple", help="collapse: S_MT over the target's Sa (1.5: a design spectrum, 1: an MCE one)."),
    sdc: str = typer.Option("Dmax", "--sdc", help="collapse: the seismic design category (Dmax: SSF Table 7-1b; B, C, Dmin: 7-1a)."),
    quality: str = typer.Option("B,B,B", "--quality", help="collapse: the ratings A-D of the design requirements, test data and model."),
    drift_limit: Optional[float] = typer.Option(None, "--drift-limit", help="collapse: collapse where the largest peak drift ratio reaches this (default: the runs' status, or the adaptive IDA's collapse_intensity)."),
    quiet: bool = typer.Option(False, "-q", "--quiet", help="No progress bar or log lines (animate: the frames drawn)."),
):
    """Plot a result: a response history, IDA curves, a fragility curve, the records' spectra, the deformed shape, the mode shapes, the pushover curve, the collapse fragility with the FEMA P695 margin, or an animation of a run."""
    from .plots import Choice, PlotOptions, parse_size, parse_times, plot_result

    progress = _RunProgress(quiet, unit="frame")
    try:
        options = PlotOptions(
            quantity=quantity, node=node, support=support, drift=drift, axis=axis, all_records=all_records, time=time,
            times=parse_times(times), frames=frames, dynamic=dynamic, trace=trace, every=every, fps=fps,
            choice=Choice(variant=variant, damping=damping, scale=scale, record=record), magnify=magnify,
            count=count, size=parse_size(size), measure=measure, limit=limit, method=method, units=units, log=log,
            period=period, ductility=ductility, pushover=pushover, smt=smt, target_multiple=target_multiple, sdc=sdc,
            quality=quality, drift_limit=drift_limit)
        written = plot_result(result, kind, output, options, progress=progress)
    except SeisframeError as error:
        progress.close()
        _fail(error)
    progress.close()
    typer.echo(f"wrote {written}")


@app.command()
def study(
    campaign: Path = typer.Argument(..., help="The campaign file (TOML); its optional \\[study] table sets the grid."),
    output: Optional[Path] = typer.Option(
        None, "-o", "--output",
        help="Folder for study.csv, study.nc and pareto.png (default: a folder <name>-study beside the "
             "campaign's \\[output] path, e.g. results/portal-study for results/portal.nc)."),
    quiet: bool = typer.Option(False, "-q", "--quiet", help="No progress bar."),
    budget: Optional[float] = typer.Option(None, "--budget", min=0, help="Seconds a setting may take in all, instead of \\[study] budget (0: no budget); a setting predicted above it is skipped."),
    departure: Optional[float] = typer.Option(None, "--departure", min=0, max=1, help="Also find the scale at which linear and pdelta depart from ancf by this fraction in peak drift (or displacement), e.g. 0.05; instead of \\[study] departure."),
):
    """Measure the speed/accuracy trade of the campaign's scene over formulations, integrators, steps and meshes.

    The scene: variant 0, first damping entry, first scale, first n records (\\[study] records = n, default 1).

    Errors are relative to a converged ancf Newmark reference (finest step / 8, twice the finest mesh).
    A frame with plastic hinges, [analysis] collapse or [scale] ida: steps and formulations on the
    campaign's mesh, also peak drift, hinge rotation and collapse intensity (a ladder of scales), the
    reference on the finest mesh and checked Richardson-style (dt, 2 dt, 4 dt).
    """
    from .config import load_campaign
    from .study import default_folder, run_study, write_study

    try:
        cf = load_campaign(campaign)
        folder = output if output is not None else default_folder(cf)
        bar = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            bar = tqdm(unit="setting", file=sys.stderr)

        def progress(done, total):
            if bar is not None:
                bar.total = total
                bar.update(done - bar.n)

        result = run_study(cf, progress=progress, budget=budget, departure=departure)
        if bar is not None:
            bar.close()
        written = write_study(result, folder)
    except SeisframeError as error:
        _fail(error)
    typer.echo(_study_lines(result, folder, written))


def _study_lines(result, folder, written):
    """What `seisframe study` prints: the files, the skipped settings, the Pareto front, the departures."""
    table = result.table
    skipped = table[table["status"].str.startswith("skipped")]
    lines = [f"wrote {folder}/{', '.join(p.name for p in written)}: {len(table)} settings, "
             f"{int(table['stable'].sum())} stable, {len(skipped)} skipped; errors against {result.reference.label}"]
    for _, row in skipped.iterrows():
        lines.append(f"  skipped: {row['formulation']} {row['integrator']} dt={row['dt']:.3g} s "
                     f"elements={row['elements']}: {row['status'].removeprefix('skipped ')}")
    yielding = "error_peak_drift" in table
    for _, row in table[table["pareto"]].sort_values("seconds_per_run").iterrows():
        lines.append(f"  pareto: {row['formulation']} {row['integrator']} dt={row['dt']:.3g} s "
                     f"elements={row['elements']}: {row['seconds_per_run'] * 1e3:.3g} ms a run, peak error "
                     f"{row['error_peak_displacement']:.2g} (acceleration {row['error_peak_acceleration']:.2g}, "
                     f"reaction {row['error_peak_reaction']:.2g})"
                     + (f"; drift {row['error_peak_drift']:.2g}, hinge rotation {row['error_peak_hinge_rotation']:.2g}, "
                        f"collapse intensity {row['error_collapse_intensity']:.2g}" if yielding else ""))
    if yielding:
        unstable = table[~table["stable"].astype(bool) & ~table["status"].str.startswith("skipped")]
        for _, row in unstable.iterrows():
            lines.append(f"  not stable: {row['formulation']} {row['integrator']} dt={row['dt']:.3g} s: "
                         f"{row['failed_runs'] or row['status']}")
    for d in result.departures:
        lines.append(_departure_line(d))
    return "\n".join(lines)


def _departure_line(d):
    """One departure in words."""
    head = f"  departure: {d.formulation}'s {d.measure} departs from ancf's by {d.threshold:.3g}"
    if not np.isfinite(d.multiplier):
        return f"{head}: not up to {d.below:.4g} x the scene's scale ({d.difference_below:.2g} there)"
    if not np.isfinite(d.below):
        return f"{head} already at {d.multiplier:.4g} x the scene's scale ({d.difference:.2g})"
    return (f"{head} at {d.multiplier:.4g} x the scene's scale (PGA {d.pga:.4g} m/s^2; {d.difference:.3g} there, "
            f"{d.difference_below:.3g} at {d.below:.4g} x)")


@app.command()
def margin(
    result: Path = typer.Argument(..., help="An IDA result file written by seisframe run (scaled to Sa)."),
    period: float = typer.Option(..., "--period", help="T, s, of S_MT and the SSF: FEMA P695 takes the code period Cu Ta, not the analytical T1."),
    ductility: Optional[float] = typer.Option(None, "--ductility", help="The period-based ductility mu_T of the pushover (P695 eq. 6-6), 1 or more (or --pushover)."),
    pushover: Optional[Path] = typer.Option(None, "--pushover", help="A pushover result: its stored mu_T (period_based_ductility) where --ductility is not given (of --variant where it has several)."),
    smt: Optional[float] = typer.Option(None, "--smt", help="S_MT, the MCE Sa at T, m/s^2 (or --target)."),
    target: bool = typer.Option(False, "--target", help="S_MT from the result's target spectrum at T, times --target-multiple."),
    target_multiple: float = typer.Option(1.5, "--target-multiple", help="--target: S_MT over the target's Sa; 1.5 for a design (DE) spectrum as data/spectra/asce7-dmax.csv, 1 for an MCE one."),
    quality: str = typer.Option("B,B,B", "--quality", help="The ratings A-D of the design requirements, test data and model (beta 0.10, 0.20, 0.35, 0.50)."),
    sdc: str = typer.Option("Dmax", "--sdc", help="The seismic design category: Dmax reads SSF Table 7-1b; B, C, Dmin (and Bmin ... Cmax) Table 7-1a."),
    drift_limit: Optional[float] = typer.Option(None, "--drift-limit", help="Collapse when the largest peak drift ratio reaches this (a ratio: 0.1 for 10 %), interpolated between levels; default: the runs' status collapsed (or the adaptive IDA's collapse_intensity)."),
    variant: Optional[int] = typer.Option(None, "--variant", help="The variant index (needed with several)."),
    damping: Optional[float] = typer.Option(None, "--damping", help="The damping ratio, as in the result (needed with several)."),
):
    """Print the FEMA P695 collapse margin of an IDA: the median collapse intensity, CMR, SSF, ACMR, beta_TOT, the acceptable ACMR10% and ACMR20%, pass or fail."""
    from .analysis import collapse_intensities, collapse_margin, mce_demand
    from .store import open_result

    try:
        if (smt is None) == (not target):
            raise SeisframeError("give S_MT: --smt VALUE (m/s^2) or --target (the result's target spectrum at T)")
        ductility, note = _margin_ductility(ductility, pushover, variant)
        with open_result(result) as ds:
            found = collapse_intensities(ds, drift_limit=drift_limit, variant=variant, damping=damping).load()
            demand = mce_demand(ds, period, multiple=target_multiple) if target else smt
            scaled = np.unique(ds["scale_period"].values) if "scale_period" in ds else np.array([])
        where = f"S_MT = {target_multiple:g} x the target at T = {period:g} s" if target else "S_MT given"
        lines = collapse_margin(found, demand, period=period, ductility=ductility, sdc=sdc, quality=quality).lines()
        _warn_other_period(scaled, period, result)
    except SeisframeError as error:
        _fail(error)
    typer.echo(f"{result}: FEMA P695 collapse margin ({where}, quality {quality.upper()}{note})\n" + "\n".join(lines))


def _margin_ductility(ductility, pushover, variant):
    """`margin`: μ_T given, or a pushover result's stored one; and the words the header says of it."""
    from .analysis import pushover_ductility
    from .store import open_result

    if ductility is not None and pushover is not None:
        raise SeisframeError("--ductility and --pushover: give one (mu_T, or the pushover result it is read from)")
    if ductility is not None:
        return ductility, ""
    if pushover is None:
        raise SeisframeError("give the period-based ductility: --ductility MU or --pushover FILE (a pushover result)")
    with open_result(pushover) as ds:
        mu, censored = pushover_ductility(ds, None if ds.sizes.get("variant", 1) == 1 else variant)
    bound = ", a lower bound: its curve never drops to 0.8 V_max" if censored else ""
    return mu, f", μ_T {mu:.4g} from {pushover.name}{bound}"


def _warn_other_period(scaled, period, path):
    """`margin`: warn (one line) where the records were scaled to Sa at other periods, `scaled` (s), than T."""
    import warnings

    from ._errors import SeisframeWarning

    if scaled.size and not np.allclose(scaled, period, rtol=1e-6):
        warnings.warn_explicit(f"the collapse intensities are Sa at the scaling period {', '.join(f'{t:.4g}' for t in scaled)} s, "
                      f"S_MT and the SSF at T = {period:g} s: the CMR is P695's only where both are Cu Ta",
                      SeisframeWarning, filename=str(path), lineno=0, module="seisframe")


@app.command()
def init(
    file: Path = typer.Argument(Path("campaign.toml"), help="The campaign file to write."),
    force: bool = typer.Option(False, "--force", help="Overwrite FILE if it exists."),
):
    """Write a commented starting campaign: the portal frame under two records shipped in data/records."""
    from ._init_template import write_starting_campaign

    try:
        written = write_starting_campaign(file, force=force)
    except SeisframeError as error:
        _fail(error)
    typer.echo(f"wrote {written}; next: seisframe check {written} && seisframe run {written}")


def _one_line_warnings(show):
    """`warnings.showwarning` that prints seisframe's warnings (an implausible value, a filtered input)
    as one line, ``seisframe: warning: FILE: ...``, and hands every other warning to `show`."""
    def shown(message, category, filename, lineno, file=None, line=None):
        from ._errors import SeisframeWarning

        if issubclass(category, SeisframeWarning):
            where = f"{filename}: " if filename else ""  # a warning of the model, not of a file: no file
            print(f"seisframe: warning: {where}{message}", file=file or sys.stderr)
        else:
            show(message, category, filename, lineno, file, line)
    return shown


def main():
    """Entry point of the console script."""
    import warnings

    warnings.showwarning = _one_line_warnings(warnings.showwarning)
    try:
        app()
    except SystemExit as done:
        code = done.code
    else:
        code = 0
    _leave(code)


def _leave(code):
    """End the process without the interpreter's teardown (numba's and LLVM's, ~0.5 s after a run):
    every file seisframe writes is complete and closed by now; only the standard streams are flushed."""
    import os

    if isinstance(code, str):
        print(code, file=sys.stderr)
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, ValueError):  # a reader that left (`| head`), or a closed stream
            pass
    os._exit(code or 0)


if __name__ == "__main__":
    main()
