"""The campaign engine at scale: batches, resume by run key, SIGKILL, the lock, peaks only, Dask."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from seisframe import SeisframeError
from seisframe._errors import CampaignInterrupted
from seisframe.campaign import Progress, run_campaign
from seisframe.config import load_campaign
from seisframe.store import RunStore, checkpoint_folder, summarize

from campaigns import PORTAL_FRAME, run_cli, stderr_lines

ROOT = Path(__file__).resolve().parents[1]
CHECK = ROOT.parent / "shared" / "checks" / "check_result.py"
CLASSIC = ROOT / "data" / "records" / "peer-classic"
RECORDS = {"elcentro": "RSN6_IMPVALL.I_I-ELC180-hor1.AT2", "corralitos": "RSN753_LOMAP_CLS000-hor1.AT2",
           "sylmar": "RSN1690_NORTH151_SYL090-hor1.AT2"}


def portal(tmp_path, *, records=("elcentro", "corralitos"), scale="factor = [0.5, 1.0]", zeta="[0.02, 0.05]",
           analysis='formulation = "linear"', output="", name="portal.toml", duration=2.0, dt=0.01):
    blocks = "".join(f'[[records]]\nname = "{r}"\nfile = "{(CLASSIC / RECORDS[r]).as_posix()}"\n' for r in records)
    text = PORTAL_FRAME + f"""
[damping]
zeta = {zeta}
{blocks}
[scale]
{scale}
[analysis]
dt = {dt}
duration = {duration}
{analysis}
[output]
path = "out.nc"
nodes = ["B", "C"]
quantities = ["displacement", "acceleration", "reaction"]
{output}
"""
    path = tmp_path / name
    path.write_text(text)
    return load_campaign(path)


def check_result(path):
    done = subprocess.run([sys.executable, str(CHECK), str(path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def same(a, b, names=None):
    """Every variable of a equals b's, value for value (NaN where NaN)."""
    names = names or [v for v in b.data_vars]
    for name in names:
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y, err_msg=name)
        else:
            assert (x.astype(str) == y.astype(str)).all(), name


class Count(Progress):
    def __init__(self):
        self.runs = 0

    def advance(self, runs, status):
        self.runs += runs


def test_batches_of_every_size_give_the_same_result(tmp_path):
    cf = portal(tmp_path)
    one = run_campaign(cf, tmp_path / "one.nc", batch_size=1, workers=1)
    many = run_campaign(cf, tmp_path / "many.nc", batch_size=3, workers=2)
    assert one.computed == many.computed == 16 and one.statuses == {"ok": 16}
    check_result(many.path)
    with xr.open_dataset(one.path) as a, xr.open_dataset(many.path) as b:
        same(a, b, ["displacement", "acceleration", "reaction", "peak_displacement", "status", "run_key"])
        # every run of the grid has its own key, and the histories are those of its own input
        assert len(set(b.run_key.values.ravel())) == 16
        dynamic = b.displacement - b.initial_displacement  # linear: the response about the static state scales
        peak = float(np.abs(dynamic).max())
        assert float(np.abs(dynamic.sel(scale=1.0) - 2 * dynamic.sel(scale=0.5)).max()) < 1e-12 * peak


def test_peaks_only_equal_the_peaks_of_the_histories(tmp_path):
    full = run_campaign(portal(tmp_path), tmp_path / "full.nc")
    cf = portal(tmp_path, output="histories = false", name="peaks.toml")
    peaks = run_campaign(cf, tmp_path / "peaks.nc")
    check_result(peaks.path)
    with xr.open_dataset(full.path) as a, xr.open_dataset(peaks.path) as b:
        assert "time" not in b.dims and "displacement" not in b and "ground_acceleration" not in b
        same(b, a, ["peak_displacement", "peak_acceleration", "peak_reaction", "status", "pga", "frequency"])
        assert b.attrs["histories"] == 0 and a.attrs["histories"] == 1


def test_a_run_that_diverges_in_a_batch_leaves_its_neighbours_intact(tmp_path):
    cf = portal(tmp_path, scale="factor = [1.0, 1e12]", records=("elcentro",))
    report = run_campaign(cf, tmp_path / "out.nc", batch_size=4)
    assert report.statuses == {"diverged": 4, "ok": 4}
    alone = run_campaign(portal(tmp_path, scale="factor = [1.0]", records=("elcentro",), name="alone.toml"),
                         tmp_path / "alone.nc")
    with xr.open_dataset(report.path) as ds, xr.open_dataset(alone.path) as ok:
        assert (ds.status.sel(scale=1e12) == "diverged").all() and (ds.status.sel(scale=1.0) == "ok").all()
        assert np.isnan(ds.peak_displacement.sel(scale=1e12)).all()  # FORMATS.md: NaN peaks of runs not ok
        assert np.isnan(ds.displacement.sel(scale=1e12).isel(time=-1)).all()
        assert set(ds.stop_reason.sel(scale=1e12).values.ravel()) == {"runaway displacement"}
        assert (ds.stopped_at.sel(scale=1e12) > 0).all() and np.isnan(ds.stopped_at.sel(scale=1.0)).all()
        same(ds.sel(scale=[1.0]), ok, ["displacement", "peak_displacement", "reaction"])
        # statistics are over the ok runs, and say how many were left out
        summary = summarize(ds)
        assert summary.statuses == {"ok": 4, "diverged": 4} and summary.left_out == 4
        table = summary.peaks["peak_displacement"]
        assert table.loc[(0, 0.02, 1.0), ("C", "x")] == float(ok.peak_displacement.sel(node="C", axis="x")[0, 0, 0, 0])
        assert np.isnan(table.loc[(0, 0.02, 1e12)]).all()
        assert any("4 runs not ok left out" in line for line in summary.lines())


def test_an_extended_campaign_runs_only_its_new_runs(tmp_path):
    first = run_campaign(portal(tmp_path), tmp_path / "out.nc")
    assert first.computed == 16
    # a record and a scale added: of 2 x 2 x 3 x 3 = 36 runs, the 16 of before are kept
    bigger = portal(tmp_path, records=("elcentro", "corralitos", "sylmar"), scale="factor = [0.5, 1.0, 2.0]",
                    duration=2.0)
    report = run_campaign(bigger, tmp_path / "out.nc")
    assert (report.kept, report.computed, report.discarded) == (16, 20, 0)
    fresh = run_campaign(bigger, tmp_path / "fresh.nc")
    assert fresh.kept == 0
    with xr.open_dataset(report.path) as a, xr.open_dataset(fresh.path) as b:
        same(a, b, ["displacement", "acceleration", "reaction", "peak_reaction", "status", "run_key"])
    # one damping ratio changed: 28 stored runs would go, refused unasked; forced, only its runs are
    # redone, the others' are kept
    z = portal(tmp_path, zeta="[0.02, 0.07]", name="z.toml")
    with pytest.raises(SeisframeError, match="28 of which this campaign would discard"):
        run_campaign(z, tmp_path / "out.nc")
    changed = run_campaign(z, tmp_path / "out.nc", force=True)
    assert (changed.kept, changed.computed, changed.discarded) == (8, 8, 28)
    assert changed.replaced.startswith(f"replaced {tmp_path / 'out.nc'}: ")


def test_ctrl_c_keeps_the_finished_batches_and_the_rerun_equals_an_uninterrupted_one(tmp_path):
    cf = portal(tmp_path)
    whole = run_campaign(cf, tmp_path / "whole.nc")

    class StopAfterTwo(Count):
        def advance(self, runs, status):
            super().advance(runs, status)
            if self.runs >= 2:
                raise KeyboardInterrupt

    target = tmp_path / "out.nc"
    with pytest.raises(CampaignInterrupted) as stop:
        run_campaign(cf, target, batch_size=1, workers=1, progress=StopAfterTwo())
    assert stop.value.done == 2 and not target.exists()
    assert len(list(checkpoint_folder(target).glob("*.npz"))) == 2
    count = Count()
    report = run_campaign(cf, target, progress=count)
    assert (report.kept, report.computed, count.runs) == (2, 14, 14)
    assert not checkpoint_folder(target).exists()
    with xr.open_dataset(whole.path) as a, xr.open_dataset(target) as b:
        same(a, b, ["displacement", "acceleration", "reaction", "peak_displacement", "status"])


def test_sigkill_at_any_moment_then_resume_equals_an_uninterrupted_run(tmp_path):
    cf = portal(tmp_path, analysis='formulation = "ancf"', duration=20.0, dt=0.002)  # ~0.1 s a run
    whole = run_campaign(cf, tmp_path / "whole.nc")
    target = tmp_path / "out.nc"
    folder = checkpoint_folder(target)
    job = subprocess.Popen([sys.executable, "-m", "seisframe", "run", str(cf.path), "-o", str(target),
                            "--threads", "1", "--batch-size", "1", "-q"], stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(folder.glob("*.npz"))) < 3 and job.poll() is None:
        time.sleep(0.005)
    job.send_signal(signal.SIGKILL)
    job.wait()
    kept = len(list(folder.glob("*.npz")))
    assert 3 <= kept < 16 and not target.exists()
    result = run_cli("run", cf.path, "-o", target)
    assert result.exit_code == 0, result.output
    assert f"{16 - kept} run now, {kept} kept" in result.stdout
    with xr.open_dataset(whole.path) as a, xr.open_dataset(target) as b:
        same(a, b, ["displacement", "acceleration", "reaction", "peak_displacement", "status"])


def test_a_second_writer_is_refused_and_names_the_first(tmp_path):
    cf = portal(tmp_path)
    target = tmp_path / "out.nc"
    with RunStore(target):
        result = run_cli("run", cf.path, "-o", target)
        assert result.exit_code == 1
        assert f"another seisframe run is writing it (pid {os.getpid()}" in result.stderr
        assert len(stderr_lines(result.stderr)) == 1
    assert run_cli("run", cf.path, "-o", target).exit_code == 0


def test_a_refused_campaign_leaves_nothing_behind(tmp_path):
    cf = portal(tmp_path)
    bad = cf.path.read_text().replace(RECORDS["corralitos"], "absent.AT2")
    cf.path.write_text(bad)
    result = run_cli("run", cf.path)
    assert result.exit_code == 1 and "absent.AT2" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["portal.toml"]


def test_the_result_says_what_made_it_and_how_the_frame_is_meshed(tmp_path):
    report = run_campaign(portal(tmp_path, output="histories = false"), tmp_path / "out.nc")
    with xr.open_dataset(report.path) as ds:
        for name in ("seisframe_version", "numba_version", "numpy_version", "xarray_version", "netcdf4_version",
                     "python_version", "platform", "fastmath"):
            assert name in ds.attrs
        assert list(ds.member.values) == ["A-B", "B-C", "C-D"]
        assert list(ds.member_elements.values) == [2, 2, 2]
        assert dict(zip(ds.support.values, ds.support_kind.values)) == {"A": "fixed", "D": "pinned"}
        # each element joins two mesh nodes one element length apart along its member
        ends = ds.mesh_node_position.values[ds.element_node.values]  # (element, end, axis)
        lengths = np.hypot(*(ends[:, 1] - ends[:, 0]).T)
        np.testing.assert_allclose(lengths, [1.5, 1.5, 2.0, 2.0, 1.5, 1.5])
        start = ds.mesh_node.values[ds.element_node.values[:, 0]]
        assert list(start[[0, 2, 4]]) == ["A", "B", "C"]


def test_dask_cluster_equals_local(tmp_path):
    import distributed  # the test extra installs it

    cf = portal(tmp_path)
    local = run_campaign(cf, tmp_path / "local.nc")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        remote = run_campaign(cf, tmp_path / "dask.nc", scheduler=client, batch_size=3)
    assert remote.computed == 16
    with xr.open_dataset(local.path) as a, xr.open_dataset(remote.path) as b:
        same(a, b, ["displacement", "acceleration", "reaction", "peak_displacement", "status", "run_key"])


def test_run_on_a_local_dask_cluster_from_the_command_line(tmp_path):
    cf = portal(tmp_path, records=("elcentro",), zeta="[0.05]")
    result = run_cli("run", cf.path, "--workers", "2")
    assert result.exit_code == 0, result.output
    check_result(tmp_path / "out.nc")
    bad = run_cli("run", cf.path, "-o", tmp_path / "x.nc", "--scheduler", "tcp://127.0.0.1:9")
    assert bad.exit_code == 1 and "--scheduler" in bad.stderr
    assert not (tmp_path / "x.nc").exists() and not (tmp_path / "x.nc.partial").exists()


def test_errors_before_running_are_one_line(tmp_path):
    cf = portal(tmp_path, analysis='integrator = "central-difference"\nformulation = "linear"')
    with pytest.raises(SeisframeError, match="critical central-difference step"):
        run_campaign(cf)
    assert not (tmp_path / "out.nc.partial").exists()


def test_progress_is_told_in_runs_and_quiet_is_silent(tmp_path, monkeypatch):
    import seisframe.campaign._run as runner

    cf = portal(tmp_path)
    monkeypatch.setattr(runner, "COMPILING_AFTER", 0.0)  # as if the kernels had to compile
    compiling = run_cli("run", cf.path, "-o", tmp_path / "c.nc")
    assert stderr_lines(compiling.stderr)[1].startswith("compiling the kernels")
    monkeypatch.undo()
    result = run_cli("run", cf.path, "-o", tmp_path / "a.nc")
    assert result.exit_code == 0
    said = stderr_lines(result.stderr)
    assert said[0] == "16 runs"  # then "compiling the kernels..." if that takes over half a second
    assert said[-2].startswith("16/16 runs (")  # not a terminal: a log line every few seconds and the last
    assert said[-1] == f"writing {tmp_path / 'a.nc'}"
    quiet = run_cli("run", cf.path, "-o", tmp_path / "b.nc", "--quiet")
    assert quiet.exit_code == 0 and stderr_lines(quiet.stderr) == []
    again = run_cli("run", cf.path, "-o", tmp_path / "a.nc")
    assert stderr_lines(again.stderr)[0] == "16 runs: 16 kept from an earlier run, 0 to run"


def test_ctrl_c_stops_the_process_at_once_and_says_what_is_kept(tmp_path):
    cf = portal(tmp_path, analysis='formulation = "ancf"', duration=20.0, dt=0.002)  # ~0.1 s a run
    target = tmp_path / "out.nc"
    folder = checkpoint_folder(target)
    job = subprocess.Popen([sys.executable, "-m", "seisframe", "run", str(cf.path), "-o", str(target),
                            "--threads", "1", "--batch-size", "1"], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list(folder.glob("*.npz")) and job.poll() is None:
        time.sleep(0.005)
    job.send_signal(signal.SIGINT)
    stopped = time.monotonic()
    _, err = job.communicate(timeout=60)
    assert time.monotonic() - stopped < 2.0  # at once: the run in flight is not waited for
    assert job.returncode == 130
    last = err.strip().splitlines()[-1]
    kept = len(list(folder.glob("*.npz")))
    assert last == f"seisframe: interrupted: {kept} of 16 runs are kept in {folder}; run the same command again to resume"
    assert kept >= 1 and not target.exists()


VERTICAL = CLASSIC / "RSN6_IMPVALL.I_I-ELC-UP.AT2"


def test_a_vertical_record_is_refused_unless_its_direction_is_set(tmp_path):
    cf = portal(tmp_path, records=("elcentro",))
    text = cf.path.read_text().replace(RECORDS["elcentro"], VERTICAL.name)
    cf.path.write_text(text)
    result = run_cli("run", cf.path)
    assert result.exit_code == 1 and len(stderr_lines(result.stderr)) == 1
    assert "records[0].direction" in result.stderr and "vertical component" in result.stderr and "'UP'" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["portal.toml"]


def test_a_vertical_record_shakes_the_frame_vertically(tmp_path):
    """With direction = "y" the ground moves the frame up and down: a column's top moves with the ground
    (the columns are stiff axially), so its absolute vertical acceleration is a_g; the frame barely
    sways (only through the asymmetry of its supports and mass), while the same record along x sways it."""
    text = portal(tmp_path, records=("elcentro",), zeta="[0.05]", scale="factor = [1.0]").path.read_text()
    path = tmp_path / "portal.toml"
    path.write_text(text.replace(f'file = "{(CLASSIC / RECORDS["elcentro"]).as_posix()}"',
                                 f'file = "{VERTICAL.as_posix()}"\ndirection = "y"'))
    up = run_campaign(load_campaign(path), tmp_path / "up.nc")
    path.write_text(path.read_text().replace('direction = "y"', 'direction = "x"'))
    across = run_campaign(load_campaign(path), tmp_path / "across.nc")
    with xr.open_dataset(up.path) as ds, xr.open_dataset(across.path) as other:
        assert list(ds.record_direction.values) == ["y"] and list(other.record_direction.values) == ["x"]
        dynamic = ds.displacement - ds.initial_displacement
        ground = ds.ground_acceleration.isel(scale=0, record=0)
        b_y = dynamic.sel(node="B", axis="y").isel(variant=0, damping=0, scale=0, record=0)
        b_x = dynamic.sel(node="B", axis="x").isel(variant=0, damping=0, scale=0, record=0)
        sway = float(np.abs(other.displacement - other.initial_displacement).sel(node="B", axis="x").max())
        assert float(np.abs(b_x).max()) < 0.02 * sway
        # a column top follows the ground (relative displacement tiny), so its absolute acceleration is a_g
        a_y = ds.acceleration.sel(node="B", axis="y").isel(variant=0, damping=0, scale=0, record=0)
        np.testing.assert_allclose(a_y.values, ground.values, atol=0.05 * float(np.abs(ground).max()))
        assert float(np.abs(b_y).max()) > 0
        assert ds.run_key.values[0, 0, 0, 0] != other.run_key.values[0, 0, 0, 0]


def test_a_step_coarser_than_the_record_says_so_and_the_result_keeps_what_the_frame_felt(tmp_path):
    from seisframe.campaign import InputFilteredWarning

    cf = portal(tmp_path, records=("elcentro",), scale="factor = [1.0, 2.0]", dt=0.05, duration=20.0)
    with pytest.warns(InputFilteredWarning, match=r"record 'elcentro': the analysis step 0.05 s is coarser than "
                                                   r"its 0.01 s: the step keeps \d+\.\d% of its PGA"):
        report = run_campaign(cf, tmp_path / "out.nc")
    with xr.open_dataset(report.path) as ds:
        felt = np.abs(ds.ground_acceleration).max("time").values  # (scale, record): the input stepped through
        np.testing.assert_allclose(ds.applied_pga.values[0], felt, rtol=1e-12)
        assert (ds.applied_pga < ds.pga).all()  # the file's PGA is not what the frame felt
        assert ds.applied_arias_intensity.attrs["units"] == "m/s"
    done = run_cli("check", cf.path)
    assert done.exit_code == 0
    plan = [line for line in done.stdout.splitlines() if line.startswith("run plan:")]
    assert plan == ["run plan: dt 0.05 s, 20 s (400 steps) a run, 8 run(s) = 2 variant(s) x 2 damping x "
                    "2 scale(s) x 1 record(s); linear newmark: implicit, unconditionally stable (average "
                    "acceleration: no numerical damping)"]


def test_each_run_says_how_newton_went_and_when_a_run_stopped(tmp_path):
    """ancf Newmark: the most Newton updates a step took and the worst residual accepted; a tolerance
    below the axial force's rounding makes Newton stop where it stalls, and summary counts those runs
    as marginal; one Newton update a step cannot converge: the run fails at the first step."""
    cf = portal(tmp_path, records=("elcentro",), zeta="[0.05]", analysis='formulation = "ancf"\ntolerance = 1e-8')
    report = run_campaign(cf, tmp_path / "ok.nc")
    with xr.open_dataset(report.path) as ds:
        assert (ds.status == "ok").all() and (ds.newton_iterations >= 1).all()
        assert float(ds.newton_residual.max()) <= 1e-4  # below √tolerance, the stall rule's ceiling
        assert np.isnan(ds.stopped_at).all() and ds.stopped_at.attrs["units"] == "s"
        assert summarize(ds).marginal == int((ds.newton_residual > 1e-8).sum())
    strict = portal(tmp_path, records=("elcentro",), zeta="[0.05]", name="strict.toml",
                    analysis='formulation = "ancf"\ntolerance = 1e-15')
    with xr.open_dataset(run_campaign(strict, tmp_path / "strict.nc").path) as ds:
        summary = summarize(ds)
        assert summary.marginal == ds.status.size and (ds.newton_residual > 1e-15).all()
        assert any(line.startswith(f"marginal: {ds.status.size} ok runs") for line in summary.lines())
    one = portal(tmp_path, records=("elcentro",), zeta="[0.05]", name="one.toml",
                 analysis='formulation = "ancf"\nmax_iterations = 1\ninitial = "undeformed"')
    with xr.open_dataset(run_campaign(one, tmp_path / "one.nc").path) as ds:
        assert (ds.status == "failed").all()
        np.testing.assert_allclose(ds.stopped_at.values, 0.01)  # the first step's sample was not reached
        assert (ds.stop_reason == "Newton did not converge in 1 iterations, with the step cut to dt/16 "
                                  "(or a singular matrix)").all()
    linear = run_campaign(portal(tmp_path, name="linear.toml"), tmp_path / "linear.nc")
    with xr.open_dataset(linear.path) as ds:
        assert np.isnan(ds.newton_residual).all() and (ds.newton_iterations == 0).all()
        assert (ds.stop_reason == "").all()


@pytest.mark.parametrize("formulation, integrator", [("linear", "newmark"), ("ancf", "newmark"),
                                                     ("linear", "central-difference")])
def test_why_a_run_stopped(formulation, integrator):
    """A non-finite ground sample makes a non-finite state; a huge one a runaway displacement; in a
    batch of linear runs (batched kernel) and one run at a time (ancf) alike."""
    from seisframe.solvers import make_outputs, run_many
    from test_modal_start import portal as portal_model

    model = portal_model(elements=2)
    ground = np.zeros((8, 201))
    ground[1, 50] = np.nan
    ground[2, 50:] = 1e15
    dt = 0.001 if integrator == "newmark" else 2e-6
    out = run_many(model, formulation, integrator, make_outputs(model, ["B"]), ground, dt,
                   np.zeros(model.n_coordinates), workers=1)
    assert list(out["status"][:3]) == ["ok", "diverged", "diverged"]
    assert list(out["stop_reason"][:3]) == ["", "non-finite state", "runaway displacement"]


def test_a_duration_that_cuts_a_record_s_strong_motion_says_so(tmp_path):
    """El Centro 180 reaches 95 % of its Arias intensity at 24.6 s (its D5-95 ends there, computed here
    from the file): an analysis of 10 s warns in one line, naming the record, what the frame feels and
    the duration that keeps it; one of 30 s does not."""
    import warnings as w

    from seisframe.campaign import InputTruncatedWarning
    from seisframe.records import read_record

    record = read_record(CLASSIC / RECORDS["elcentro"])
    cumulative = np.cumsum(record.acceleration ** 2)
    t95 = np.searchsorted(cumulative, 0.95 * cumulative[-1]) * record.dt
    felt = cumulative[int(10.0 / record.dt)] / cumulative[-1]
    assert 20 < t95 < 30
    with pytest.warns(InputTruncatedWarning) as caught:
        cf = portal(tmp_path, records=("elcentro",), duration=10.0)
        run_campaign(cf, tmp_path / "short.nc")
    caught = [c for c in caught if issubclass(c.category, InputTruncatedWarning)]  # not the step's line
    message = str(caught[0].message)
    assert len(caught) == 1 and "1 record(s), 'elcentro'" in message and f"as little as {felt:.1%}" in message
    assert f"analysis.duration = {np.ceil(t95):g} s keeps every one" in message
    with w.catch_warnings():
        w.simplefilter("error", InputTruncatedWarning)
        run_campaign(portal(tmp_path, records=("elcentro",), duration=30.0, name="long.toml"), tmp_path / "long.nc")
