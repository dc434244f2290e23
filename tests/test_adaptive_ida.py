"""The adaptive IDA of `[scale] ida` over several dampings and records: each (variant, damping, record)
hunts on its own, the hunts are scheduled as their runs finish (local threads or Dask), an interrupted
hunt resumes to the uninterrupted result, the output guard refuses before any run, `summary` counts
what the hunts found, and the analyses and plots read the result.

The reference is closed-form: the unloaded portal at rest, linear, has a peak drift proportional to
the intensity, so a record collapses above I* = I_ref x D / drift(I_ref) (from reference runs scaled to
Sa = I_ref by `[scale] sa`, each damping its own); D is chosen so that one record (sylmar) collapses
only above every intensity its hunt reaches in `MAX_RUNS` runs (censored)."""
import math
import re
import threading
import time

import numpy as np
import pytest
import xarray as xr
from scipy import stats
from scipy.optimize import minimize

from campaigns import check_result, run_cli, run_dataset
from seisframe import SeisframeError
from seisframe._errors import CampaignInterrupted
from seisframe.analysis import collapse_fragility, collapse_intensities, fragility, ida_curves, ida_fractiles
from seisframe.campaign import Progress, plan_dynamic, run_campaign
from seisframe.config import load_campaign
from seisframe.plots import Choice, PlotOptions, draw
from test_collapse import ELASTIC, RECORDS, SA

ZETAS = (0.02, 0.05)
START, STEP, PRECISION, MAX_RUNS = 1.0, 2.0, 0.05, 10
REACHED = START + STEP * sum(1 + (k - 1) / 2 for k in range(1, MAX_RUNS))
"""The highest intensity a hunt that never collapses reaches, m/s^2 (55 with these numbers)."""
CENSORED_AT = 60.0 / REACHED
"""Sylmar's I* over `REACHED` at the first damping: above 1, its hunt never collapses."""

THREE = (ELASTIC.replace("zeta = [0.05]", f"zeta = [{', '.join(map(str, ZETAS))}]")
         + f'[[records]]\nname = "corralitos"\nfile = "{(RECORDS / "RSN753_LOMAP_CLS000-hor1.AT2").as_posix()}"\n')
"""The elastic portal of test_collapse under El Centro, Sylmar and Corralitos, two damping ratios."""


def ida_text(limit, max_runs=MAX_RUNS):
    return THREE.replace("SCALE_AND_COLLAPSE", f"collapse = {{ drift = {limit!r} }}\n[scale]\nida = {{ measure = \"sa\", "
                         f"start = {START}, step = {STEP}, precision = {PRECISION}, max_runs = {max_runs} }}")


@pytest.fixture(scope="module")
def closed(tmp_path_factory):
    """The drift limit D and the closed-form collapse intensity I* (damping, record), m/s^2."""
    folder = tmp_path_factory.mktemp("reference")
    (folder / "ref.toml").write_text(THREE.replace("SCALE_AND_COLLAPSE", f"[scale]\nsa = [{SA}]"))
    ref = run_dataset(load_campaign(folder / "ref.toml"))
    drift = ref.peak_drift_ratio.max("drift").isel(variant=0, scale=0).transpose("damping", "record")
    assert list(drift.record.values) == ["elcentro", "sylmar", "corralitos"]
    limit = float(drift.values[0, 1]) * CENSORED_AT * REACHED / SA
    return limit, SA * limit / drift.values


@pytest.fixture(scope="module")
def hunted(tmp_path_factory, closed):
    """The adaptive IDA run on one thread: (campaign file, its result path, the dataset)."""
    folder = tmp_path_factory.mktemp("ida")
    (folder / "ida.toml").write_text(ida_text(closed[0]))
    cf = load_campaign(folder / "ida.toml")
    report = run_campaign(cf, folder / "ida.nc", workers=1)
    assert report.computed == len(ZETAS) * 3 * MAX_RUNS
    return cf, report.path, xr.load_dataset(report.path)


def by_record(ds, name, damping):
    return ds[name].isel(variant=0).sel(damping=damping).transpose("record", ...).values


def test_each_damping_and_record_hunts_its_own_closed_form_collapse(hunted, closed):
    _, path, ds = hunted
    check_result(path)
    limit, star = closed
    assert ds.sizes["scale"] == MAX_RUNS and ds.scale_factor.dims == ("variant", "damping", "scale", "record")
    assert ds.pga.dims == ds.scale_factor.dims
    for d, zeta in enumerate(ZETAS):
        intensity, status = by_record(ds, "ida_intensity", zeta), by_record(ds, "status", zeta)
        lowest = by_record(ds, "collapse_intensity", zeta)
        for r, record in enumerate(ds.record.values):
            assert np.isfinite(intensity[r]).all() and len(set(intensity[r])) == MAX_RUNS
            np.testing.assert_array_equal(status[r] == "collapsed", intensity[r] > star[d, r], err_msg=f"{zeta} {record}")
            assert set(status[r]) <= {"ok", "collapsed"}
            if record == "sylmar":  # I* above every intensity its hunt reaches: censored
                assert star[d, r] > intensity[r].max() == pytest.approx(REACHED) and np.isnan(lowest[r])
                continue
            highest_ok = intensity[r][status[r] == "ok"].max()
            assert highest_ok <= star[d, r] < lowest[r] <= star[d, r] * (1 + PRECISION), (zeta, record)
    # the dampings' hunts part where their outcomes differ: each is its own
    assert not np.array_equal(by_record(ds, "ida_intensity", ZETAS[0]), by_record(ds, "ida_intensity", ZETAS[1]))
    # the factor of each run takes its record to the run's intensity: Sa(T1) of the scaled record
    own = (ds.ida_intensity / ds.scale_factor).values
    np.testing.assert_allclose(own, np.broadcast_to(own[:, :, :1], own.shape), rtol=1e-12)


def test_a_damping_hunts_as_it_would_alone(hunted, closed, tmp_path):
    (tmp_path / "one.toml").write_text(ida_text(closed[0]).replace(f"zeta = [{', '.join(map(str, ZETAS))}]",
                                                                   f"zeta = [{ZETAS[1]}]"))
    alone = run_dataset(load_campaign(tmp_path / "one.toml"))
    ds = hunted[2]
    for name in ("ida_intensity", "status", "run_key", "peak_drift_ratio", "collapse_intensity"):
        mine, theirs = ds[name].sel(damping=[ZETAS[1]]).values, alone[name].values
        assert (mine == theirs).all() if mine.dtype.kind in "OUS" else np.array_equal(mine, theirs, equal_nan=True), name


def same(a, b):
    """Every data variable of `a` equals `b`'s, bit for bit (NaN where NaN)."""
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y, err_msg=name)
        else:
            assert (x.astype(str) == y.astype(str)).all(), name


@pytest.mark.parametrize("workers, batch_size", [(2, None), (2, 1), (3, 2)])
def test_threads_and_batches_give_the_serial_result_bit_for_bit(hunted, tmp_path, workers, batch_size):
    cf, _, serial = hunted
    report = run_campaign(cf, tmp_path / "out.nc", workers=workers, batch_size=batch_size)
    assert report.computed == serial.status.size
    same(serial, xr.load_dataset(report.path))


def test_a_dask_cluster_gives_the_serial_result_bit_for_bit(hunted, tmp_path):
    import distributed  # the test extra installs it

    cf, _, serial = hunted
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        report = run_campaign(cf, tmp_path / "dask.nc", scheduler=client)
    assert report.computed == serial.status.size
    same(serial, xr.load_dataset(report.path))


def test_a_slow_hunt_does_not_hold_the_others_back(hunted, tmp_path, monkeypatch):
    """Each run of El Centro's hunt at the first damping takes 0.5 s longer: with two threads the other
    five hunts run to their ends on the other thread meanwhile. In rounds (every hunt's k-th run, then
    the (k+1)-th) only their first three runs would be done by the time El Centro's third is."""
    import seisframe.campaign._schedule as schedule

    cf, _, serial = hunted
    unit = plan_dynamic(cf).unit[0]
    finished, lock = [], threading.Lock()
    run = schedule.run_batch

    def slow_elcentro(task):
        ground = task.ground[0]
        slow = task.damping == 0 and np.allclose(ground / np.abs(ground).max(), unit / np.abs(unit).max())
        if slow:
            time.sleep(0.5)
        result = run(task)
        with lock:
            finished.extend(["slow" if slow else "other"] * len(task.keys))
        return result

    monkeypatch.setattr(schedule, "run_batch", slow_elcentro)
    report = run_campaign(cf, tmp_path / "out.nc", workers=2, batch_size=1)
    assert report.computed == serial.status.size
    same(serial, xr.load_dataset(report.path))
    assert finished.count("slow") == MAX_RUNS and finished.count("other") == 5 * MAX_RUNS
    third = [i for i, f in enumerate(finished) if f == "slow"][2]
    assert finished[:third].count("other") == 5 * MAX_RUNS  # rounds: 5 x 3 at most


class StopAfter(Progress):
    """Ctrl-C once `runs` runs have finished."""

    def __init__(self, runs):
        self.runs, self.done = runs, 0

    def advance(self, runs, status):
        self.done += runs
        if self.done >= self.runs:
            raise KeyboardInterrupt


class Count(Progress):
    def __init__(self):
        self.runs = 0

    def advance(self, runs, status):
        self.runs += runs


def test_an_interrupted_hunt_resumes_to_the_uninterrupted_result(hunted, tmp_path):
    from seisframe.store import checkpoint_folder

    cf, _, serial = hunted
    target = tmp_path / "out.nc"
    with pytest.raises(CampaignInterrupted) as stop:
        run_campaign(cf, target, workers=1, batch_size=1, progress=StopAfter(13))
    kept = stop.value.done
    assert kept == 13 and not target.exists() and len(list(checkpoint_folder(target).glob("*.npz"))) == 13
    count = Count()
    report = run_campaign(cf, target, workers=2, progress=count)
    assert (report.kept, report.computed, count.runs) == (13, serial.status.size - 13, serial.status.size - 13)
    same(serial, xr.load_dataset(target))
    again = run_campaign(cf, target)
    assert (again.kept, again.computed) == (serial.status.size, 0)


def test_an_interrupted_longer_hunt_resumes_from_a_shorter_result(hunted, closed, tmp_path):
    """A shorter hunt's result at the output, then a longer hunt interrupted and resumed: its first runs
    are the shorter one's (read, not run), the rest is the uninterrupted result."""
    cf, _, serial = hunted
    (tmp_path / "short.toml").write_text(ida_text(closed[0], max_runs=4))
    target = tmp_path / "out.nc"
    short = run_campaign(load_campaign(tmp_path / "short.toml"), target)
    assert short.computed == len(ZETAS) * 3 * 4
    with pytest.raises(CampaignInterrupted):
        run_campaign(cf, target, workers=1, batch_size=1, progress=StopAfter(5))
    report = run_campaign(cf, target)
    assert report.computed == serial.status.size - short.computed - 5
    same(serial, xr.load_dataset(target))


def count_runs(monkeypatch):
    """Count the batches run (the warm-up's too) from now on."""
    import seisframe.campaign._run as runner
    import seisframe.campaign._schedule as schedule

    calls = []
    for module in (runner, schedule):
        real = module.run_batch
        monkeypatch.setattr(module, "run_batch", lambda task, real=real: calls.append(task) or real(task))
    return calls


@pytest.mark.parametrize("occupant", ["another campaign's result", "not a result", "another campaign's checkpoint"])
def test_an_occupied_output_is_refused_before_any_run(hunted, closed, tmp_path, monkeypatch, occupant):
    cf = hunted[0]
    target = tmp_path / "out.nc"
    if occupant == "not a result":
        target.write_text("my notes\n")
    else:  # the same hunt with another drift limit: no run key in common
        (tmp_path / "other.toml").write_text(ida_text(closed[0] * 2, max_runs=3))
        other = load_campaign(tmp_path / "other.toml")
        if occupant == "another campaign's result":
            run_campaign(other, target)
        else:
            with pytest.raises(CampaignInterrupted):
                run_campaign(other, target, workers=1, batch_size=1, progress=StopAfter(4))
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    calls = count_runs(monkeypatch)
    started = time.monotonic()
    with pytest.raises(SeisframeError) as refused:
        run_campaign(cf, target)
    assert time.monotonic() - started < 2.0
    assert calls == [] and "nothing was written" in str(refused.value) and "--force" in str(refused.value)
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before
    done = run_cli("run", cf.path, "-o", target)
    assert done.exit_code == 1 and calls == []
    forced = run_campaign(cf, target, force=True)
    assert forced.computed == hunted[2].status.size and forced.replaced.startswith("replaced ")
    same(hunted[2], xr.load_dataset(target))


# ----------------------------------------------------------------------------- summary

def summary_rows(output):
    """The IDA block of `seisframe summary`: {damping: [records, collapsed, p16, median, p84, runs, a record]}."""
    lines = output.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("adaptive IDA:"))
    rows = {}
    for line in lines[at + 3:]:
        tokens = line.split()
        if len(tokens) == 9:
            tokens = tokens[1:]
        rows[float(tokens[0])] = tokens[1:]
    return rows


def test_summary_prints_the_hunts_and_counts_each_kind(hunted, closed):
    _, path, ds = hunted
    limit = closed[0]
    done = run_cli("summary", path)
    assert done.exit_code == 0, done.output
    out = done.stdout
    # each status kind, from the dataset
    status = ds.status.values.astype(str)
    counts = {s: int((status == s).sum()) for s in ("ok", "diverged", "failed", "collapsed")}
    assert f"runs: {counts['ok']} ok, 0 diverged, 0 failed, {counts['collapsed']} collapsed" in out
    assert counts["collapsed"] > 0 and counts["ok"] > 0
    # each stop reason: a collapse names the first pair (in [output] drifts order) past the limit at
    # its collapse sample, which is every pair whose peak (up to that sample) is above the limit
    peaks = ds.peak_drift_ratio.transpose("variant", "damping", "scale", "record", "drift").values[status == "collapsed"]
    first = [ds.drift.values[np.flatnonzero(p > limit)[0]] for p in peaks]
    for pair in ds.drift.values:
        n = first.count(pair)
        line = f"{n} collapsed: drift ratio of {pair} passed the collapse limit {limit:g}"
        assert (line in out) == (n > 0), (pair, n)
    assert "peaks: the scale axis is each hunt's run index" in out and "median over the records" not in out
    rows = summary_rows(out)
    assert sorted(rows) == list(ZETAS)
    for zeta, row in rows.items():
        capacity = ds.collapse_intensity.sel(variant=0, damping=zeta).values
        runs = np.isfinite(ds.ida_intensity.sel(variant=0, damping=zeta).values).sum(axis=0)
        assert int(row[0]) == capacity.size == 3 and int(row[1]) == np.isfinite(capacity).sum() == 2
        big = np.where(np.isfinite(capacity), capacity, 1e300)  # never collapsed: above every collapse
        for q, printed in zip((16, 50, 84), row[2:5]):
            expected = np.percentile(big, q)
            if expected > np.nanmax(capacity):
                assert printed == "censored", (zeta, q)
            else:
                assert float(printed) == pytest.approx(expected, rel=5e-4), (zeta, q)  # printed to 4 digits
        assert int(row[5]) == runs.sum() == 3 * MAX_RUNS and row[6] == str(MAX_RUNS)


def test_summary_of_an_ordinary_result_counts_each_kind_and_keeps_its_medians(tmp_path):
    """A grid whose strongest runs run away (a drift limit no run passes, test_collapse's runaway) and whose
    others are ok: every kind counted, the stop reasons of the runs not ok, the medians as before."""
    text = THREE.replace("SCALE_AND_COLLAPSE", "collapse = { drift = 1.0e30 }\n[scale]\nfactor = [1.0, 1.0e10]")
    (tmp_path / "c.toml").write_text(text)
    report = run_campaign(load_campaign(tmp_path / "c.toml"), tmp_path / "c.nc")
    ds = xr.load_dataset(report.path)
    done = run_cli("summary", report.path)
    assert done.exit_code == 0, done.output
    status, reason = ds.status.values.astype(str), ds.stop_reason.values.astype(str)
    n = int((status == "collapsed").sum())
    assert n == ds.status.sel(scale=1.0e10).size and (status == "ok").sum() == status.size - n
    assert f"runs: {status.size - n} ok, 0 diverged, 0 failed, {n} collapsed" in done.stdout
    assert set(reason[status == "collapsed"]) == {"runaway displacement (collapse)"}
    assert f"  {n} collapsed: runaway displacement (collapse)" in done.stdout
    assert "median over the records of peak_drift_ratio" in done.stdout and "adaptive IDA" not in done.stdout


# ----------------------------------------------------------------------------- analyses and plots

def test_ida_curves_are_each_record_s_runs_by_intensity_up_to_its_collapse(hunted):
    ds = hunted[2]
    for zeta in ZETAS:
        c = ida_curves(ds, "peak_drift_ratio", variant=0, damping=zeta).transpose("record", "scale")
        intensity = by_record(ds, "ida_intensity", zeta)
        peak = ds.peak_drift_ratio.max("drift").isel(variant=0).sel(damping=zeta).transpose("record", "scale").values
        order = np.argsort(intensity, axis=1)
        np.testing.assert_array_equal(c.im.values, np.take_along_axis(intensity, order, axis=1))
        lowest = by_record(ds, "collapse_intensity", zeta)
        below = c.im.values < np.where(np.isnan(lowest), np.inf, lowest)[:, None]
        np.testing.assert_array_equal(c.on_curve.values, below)
        np.testing.assert_array_equal(c.response.values, np.where(below, np.take_along_axis(peak, order, axis=1), np.nan))
        np.testing.assert_array_equal(c.stopped.values, np.isfinite(lowest))


def test_ida_fractiles_of_straight_curves_are_the_percentiles_of_their_slopes(hunted, closed):
    """Linear, each record's curve is drift = k_r IM up to its last ok run: below every curve's end the
    fractile at IM x is numpy's percentile of k_r x over the records."""
    ds = hunted[2]
    limit, star = closed
    fractiles = ida_fractiles(ds, "peak_drift_ratio", variant=0)
    assert fractiles.attrs["fractiles_at"] == "im" and "damping" in fractiles.response.dims
    for d, zeta in enumerate(ZETAS):
        slope = limit / star[d]  # drift per unit intensity, each record
        ends = ida_curves(ds, "peak_drift_ratio", variant=0, damping=zeta)
        end = float(ends.im.where(ends.on_curve).max("scale").min())
        x = fractiles.im.values
        under = (x > 0) & (x < end)
        assert under.sum() > 5
        for q in (16, 50, 84):
            got = fractiles.response.sel(fractile=q, damping=zeta).values[under]
            np.testing.assert_allclose(got, np.percentile(slope[:, None] * x[under], q, axis=0), rtol=1e-9)


def censored_fit(capacity, censored_at):
    """scipy's maximum-likelihood (ln θ, β) of lognormal capacities, some right-censored, refined."""
    uncensored, right = np.log(capacity), np.log(censored_at)

    def log_likelihood(mu, sigma):
        return stats.norm.logpdf(uncensored, mu, sigma).sum() + stats.norm.logsf(right, mu, sigma).sum()

    start = stats.norm.fit(stats.CensoredData(uncensored=uncensored, right=right))
    return minimize(lambda p: -log_likelihood(*p), start, method="BFGS", options={"gtol": 1e-10}).x


def test_the_collapse_fragility_fits_the_collapse_intensities_censored_where_none(hunted, closed):
    ds = hunted[2]
    for zeta in ZETAS:
        capacity = by_record(ds, "collapse_intensity", zeta)
        censored = np.isnan(capacity)
        assert list(ds.record.values[censored]) == ["sylmar"]
        highest = by_record(ds, "ida_intensity", zeta).max(axis=1)[censored]
        f = fragility(ds, None, variant=0, damping=zeta)
        assert (f.median, f.beta) == (collapse_fragility(ds, variant=0, damping=zeta).median,
                                      collapse_fragility(ds, variant=0, damping=zeta).beta)
        np.testing.assert_array_equal(f.capacities.values, capacity)
        assert (f.censored, f.treated_as_exceedance, f.quantity) == (1, 2, "collapse")
        mu, beta = censored_fit(capacity[~censored], highest)
        assert math.log(f.median) == pytest.approx(mu, abs=1e-6) and f.beta == pytest.approx(beta, rel=1e-6)
        # P695's collapse intensities read the same, censored at the highest intensity run
        found = collapse_intensities(ds, variant=0, damping=zeta)
        np.testing.assert_array_equal(found.values, capacity)
        np.testing.assert_array_equal(found.censored_at.values[censored], highest)
        assert np.isnan(found.censored_at.values[~censored]).all()
        # along the curves, with the collapse drift as the limit, each record's capacity is its collapse
        along = fragility(ds, closed[0], "peak_drift_ratio", method="ida", variant=0, damping=zeta)
        np.testing.assert_array_equal(along.capacities.values, capacity)
        assert along.median == f.median and along.beta == f.beta
        # the observed: every run at its intensity, the fraction not ok
        intensity, status = by_record(ds, "ida_intensity", zeta).ravel(), by_record(ds, "status", zeta).ravel()
        levels = np.unique(intensity)
        np.testing.assert_array_equal(f.counts["im"].values, levels)
        np.testing.assert_array_equal(f.counts["runs"].values, [(intensity == x).sum() for x in levels])
        np.testing.assert_array_equal(f.counts["exceeded"].values,
                                      [((intensity == x) & (status != "ok")).sum() for x in levels])


def test_the_fragility_plot_of_an_adaptive_ida_draws_its_collapse_fragility(hunted):
    ds = hunted[2]
    zeta = ZETAS[1]
    fig = draw(ds, "fragility", PlotOptions(choice=Choice(damping=zeta)), "ida.nc")
    f = collapse_fragility(ds, variant=0, damping=zeta)
    fitted, observed = fig.axes[0].lines[:2]
    x = fitted.get_xdata()
    with np.errstate(divide="ignore"):
        np.testing.assert_allclose(fitted.get_ydata(), stats.norm.cdf(np.log(x / f.median) / f.beta), atol=1e-15)
    np.testing.assert_array_equal(observed.get_xdata(), f.counts["im"].values)
    np.testing.assert_array_equal(observed.get_ydata(), f.counts["fraction"].values)
    title = fig.axes[0].get_title()
    assert "collapse fragility, 2 of 3 records collapse; 1 record(s) never collapse" in title and "0.05" in title
    assert "Sa(" in fig.axes[0].get_xlabel() and "adaptive IDA" in fig.axes[0].get_xlabel()


def test_the_ida_plot_of_an_adaptive_ida_draws_each_damping_s_runs(hunted):
    ds = hunted[2]
    zeta = ZETAS[0]
    ax = draw(ds, "ida", PlotOptions(quantity="peak_drift_ratio", choice=Choice(damping=zeta)), "ida.nc").axes[0]
    c = ida_curves(ds, "peak_drift_ratio", variant=0, damping=zeta).transpose("scale", "record")
    for r in range(3):  # drift ratios drawn in %
        np.testing.assert_array_equal(ax.lines[r].get_xdata(), 100 * c.response.values[:, r])
        np.testing.assert_array_equal(ax.lines[r].get_ydata(), c.im.values[:, r])
    assert "adaptive IDA" in ax.get_ylabel()


def test_plots_and_cli_read_an_adaptive_ida(hunted, tmp_path):
    path = hunted[1]
    for args in (["fragility", "--damping", "0.02"], ["ida", "--quantity", "peak_drift_ratio", "--damping", "0.05"],
                 ["spectrum", "--damping", "0.05", "--scale", "3"],
                 ["fragility", "--limit", "1e-3", "--quantity", "peak_drift_ratio", "--method", "ida"]):
        out = tmp_path / f"{args[0]}.png"
        done = run_cli("plot", path, *args, "-o", out)
        assert done.exit_code == 0, (args, done.output)
        assert out.read_bytes()[:4] == b"\x89PNG"
    done = run_cli("plot", path, "fragility", "--measure", "pgv", "-o", tmp_path / "x.png")
    assert done.exit_code == 1 and "measure 'pgv': the adaptive IDA's collapse intensities are in sa" in done.stderr


def test_an_ida_of_several_dampings_is_checked_not_refused(closed, tmp_path):
    (tmp_path / "c.toml").write_text(ida_text(closed[0]))
    done = run_cli("check", tmp_path / "c.toml")
    assert done.exit_code == 0, done.output
    assert re.search(r"1 variant\(s\) x 2 damping x 10 scale\(s\) x 3 record\(s\)", done.stdout)
