"""``[analysis] collapse``: a dynamic run whose drift ratio passes the limit stops with status
``collapsed``, at the first stored sample that passes it, keeping what it reached; so does a run whose
motion runs away. Checked against the same runs without the limit (their own histories)."""
from pathlib import Path

import numpy as np
import pytest

from campaigns import PORTAL_FRAME, check_result, run_cli, run_dataset
from seisframe.config import load_campaign

ROOT = Path(__file__).resolve().parents[1]
ELCENTRO = ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

SHAKEN = PORTAL_FRAME + f"""
[damping]
zeta = [0.05]
[[records]]
name = "elcentro"
file = "{ELCENTRO.as_posix()}"
[scale]
factor = [FACTORS]
[analysis]
formulation = "FORMULATION"
dt = 0.01
duration = 3.0
COLLAPSE
[output]
path = "out.nc"
nodes = ["A", "B", "C", "D"]
quantities = ["displacement", "acceleration", "reaction", "base_shear"]
drifts = [["B", "A"], ["C", "D"]]
"""


def campaign(tmp_path, factors="0.5, 1.0, 2.0", collapse="", name="c.toml", formulation="linear"):
    path = tmp_path / name
    path.write_text(SHAKEN.replace("FACTORS", factors).replace("COLLAPSE", collapse)
                    .replace("FORMULATION", formulation))
    return load_campaign(path)


@pytest.fixture(scope="module")
def free(tmp_path_factory):
    """The runs without a collapse limit: the reference."""
    return run_dataset(campaign(tmp_path_factory.mktemp("free")))


@pytest.fixture(scope="module")
def free_ancf(tmp_path_factory):
    """The same in `ancf`, whose runs go one at a time through the kernels that stop at the collapse."""
    return run_dataset(campaign(tmp_path_factory.mktemp("free"), formulation="ancf"))


def limited(tmp_path, limit, formulation="linear"):
    return run_dataset(campaign(tmp_path, collapse=f"collapse = {{ drift = {limit!r} }}", formulation=formulation))


@pytest.mark.parametrize("formulation", ["linear", "ancf"])
def test_a_run_collapses_exactly_when_and_where_its_drift_passes_the_limit(free, free_ancf, tmp_path, formulation):
    """`linear` runs batched and is cut after the run; `ancf` stops inside the kernel at the record that
    passes the limit: both end exactly where the free run's drift first passed it."""
    free = free_ancf if formulation == "ancf" else free
    peak = free.peak_drift_ratio.max("drift")
    assert (free.status == "ok").all()
    limit = float(peak.sel(scale=1.0).min()) * 0.9  # between the scales' peaks: some runs collapse, others not
    ds = limited(tmp_path, limit, formulation)
    collapsed = (peak > limit).values
    assert collapsed.any() and not collapsed.all()
    np.testing.assert_array_equal(ds.status.values == "collapsed", collapsed)
    assert (ds.status.values[~collapsed] == "ok").all()
    time = free.time.values
    drift = np.abs(free.drift_ratio).max("drift")  # (run dims, time)
    for at in zip(*np.nonzero(collapsed)):
        run = dict(zip(ds.status.dims, at))
        k = int(np.argmax(drift.isel(run).values > limit))  # the first sample beyond the limit
        assert float(ds.stopped_at.isel(run)) == time[k]
        assert "collapse limit" in str(ds.stop_reason.isel(run).values)
        for name in ("displacement", "drift_ratio", "base_shear", "reaction"):
            mine, theirs = ds[name].isel(run).values, free[name].isel(run).values
            np.testing.assert_array_equal(mine[: k + 1], theirs[: k + 1], err_msg=name)
            assert np.isnan(mine[k + 1:]).all(), name
            reached = np.abs(theirs[: k + 1]).max(axis=0)
            np.testing.assert_array_equal(ds[f"peak_{name}"].isel(run).values, reached, err_msg=name)
        assert np.isnan(ds.residual_drift_ratio.isel(run).values).all()
    for at in zip(*np.nonzero(~collapsed)):
        run = dict(zip(ds.status.dims, at))
        np.testing.assert_array_equal(ds.peak_drift_ratio.isel(run).values, free.peak_drift_ratio.isel(run).values)
        assert np.isnan(float(ds.stopped_at.isel(run)))
    assert (ds.run_key.values != free.run_key.values).all()  # the limit is in the run key
    check_result(ds.encoding.get("source") or _saved(ds, tmp_path))


def _saved(ds, tmp_path):
    path = tmp_path / "copy.nc"
    ds.to_netcdf(path)
    return path


HINGED = SHAKEN.replace(
    '{ from = "A", to = "B", section = "steel", elements = 2 }',
    '{ from = "A", to = "B", section = "steel", elements = 2, plastic_hinges = { start = "base" } }').replace(
    "[frame]", "[hinge_laws.base]\nlaw = \"bilinear\"\nyield_moment = 2.5e4\nstiffness = 2.0e8\nhardening = 0.02\n[frame]")
"""The portal with a kinematic bilinear hinge at its fixed base A, shaken hard enough to yield it."""


def test_a_collapsed_run_s_hinges_end_at_its_collapse_too(tmp_path):
    """The hinges' histories and peaks of a collapsed run are those up to its collapse sample, like its
    drifts': against the same runs without the limit (whose hinges yield and whose drift runs on)."""
    def hinged(collapse, name):
        path = tmp_path / name
        path.write_text(HINGED.replace("FACTORS", "10.0, 20.0, 40.0").replace("COLLAPSE", collapse)
                        .replace("FORMULATION", "linear"))
        return run_dataset(load_campaign(path))

    free = hinged("", "free.toml")
    assert (free.status == "ok").all() and float(free.peak_hinge_rotation.max()) > 0.01
    limit = float(free.peak_drift_ratio.max("drift").sel(scale=20.0).min()) * 0.9
    ds = hinged(f"collapse = {{ drift = {limit!r} }}", "limited.toml")
    collapsed = ds.status.values == "collapsed"
    assert collapsed.any() and not collapsed.all()
    drift, went_on = np.abs(free.drift_ratio).max("drift"), []
    for at in zip(*np.nonzero(collapsed)):
        run = dict(zip(ds.status.dims, at))
        k = int(np.argmax(drift.isel(run).values > limit))
        for name in ("hinge_rotation", "hinge_moment"):
            mine, theirs = ds[name].isel(run).values, free[name].isel(run).values
            np.testing.assert_array_equal(mine[: k + 1], theirs[: k + 1], err_msg=name)
            assert np.isnan(mine[k + 1:]).all(), name
        reached = np.abs(free.hinge_rotation.isel(run).values[: k + 1]).max(axis=0)
        np.testing.assert_array_equal(ds.peak_hinge_rotation.isel(run).values, reached)
        went_on.append((reached < free.peak_hinge_rotation.isel(run).values).any())
    assert any(went_on)  # some free run's hinge rotated further after the collapse sample


def test_a_limit_above_every_peak_changes_nothing_but_the_key(free, tmp_path):
    limit = float(free.peak_drift_ratio.max()) * 1.01
    ds = limited(tmp_path, limit)
    assert (ds.status == "ok").all()
    for name in ("displacement", "drift_ratio", "peak_drift_ratio", "residual_drift_ratio"):
        np.testing.assert_array_equal(ds[name].values, free[name].values, err_msg=name)


def test_a_runaway_collapses_with_a_limit_and_diverges_without(tmp_path):
    """A factor of 10^10 takes the linear portal's roof beyond the kernels' runaway limit (10^3 x the
    frame's size); a drift limit it never reaches in drift ratio still makes the runaway a collapse."""
    big = "1.0, 1.0e10"
    without = run_dataset(campaign(tmp_path, factors=big, name="without.toml"))
    assert (without.status.sel(scale=1.0) == "ok").all() and (without.status.sel(scale=1.0e10) == "diverged").all()
    ds = run_dataset(campaign(tmp_path, factors=big, collapse="collapse = { drift = 1.0e30 }", name="with.toml"))
    assert (ds.status.sel(scale=1.0) == "ok").all() and (ds.status.sel(scale=1.0e10) == "collapsed").all()
    runaway = ds.status.values == "collapsed"
    assert all("runaway displacement" in r for r in ds.stop_reason.values[runaway])
    np.testing.assert_array_equal(ds.stopped_at.values, without.stopped_at.values)
    assert np.isfinite(ds.peak_drift_ratio.values[runaway]).all()  # a collapsed run keeps what it reached
    assert np.isnan(without.peak_drift_ratio.values[without.status.values == "diverged"]).all()
    check_result(_saved(ds, tmp_path))


def test_a_collapsed_campaign_resumes_without_running_again(tmp_path):
    from seisframe.campaign import run_campaign

    c = campaign(tmp_path, factors="2.0", collapse="collapse = { drift = 1.0e-4 }")
    first = run_campaign(c, tmp_path / "r.nc")
    again = run_campaign(c, tmp_path / "r.nc")
    assert first.statuses == {"collapsed": 2} and again.statuses == first.statuses
    assert again.computed == 0 and again.kept == first.computed


@pytest.mark.parametrize("analysis, output, message", [
    ('collapse = { drift = 0.1 }', '', "analysis.collapse: the drift limit needs [output] drifts"),
    ('type = "static"\ncollapse = { drift = 0.1 }', 'drifts = [["B", "A"]]', "analysis.collapse: only a dynamic run"),
    ('collapse = { drift = -0.1 }', 'drifts = [["B", "A"]]', "analysis.collapse.drift"),
])
def test_a_collapse_that_cannot_be_read_is_one_line(tmp_path, analysis, output, message):
    text = (PORTAL_FRAME + f'[analysis]\nduration = 0.1\ndt = 0.01\n{analysis}\n'
            f'[output]\npath = "out.nc"\n{output}\n')
    (tmp_path / "c.toml").write_text(text)
    done = run_cli("run", tmp_path / "c.toml")
    assert done.exit_code != 0 and message in done.output, done.output
    assert len([line for line in done.output.strip().splitlines() if "analysis.collapse" in line]) == 1
    assert not (tmp_path / "out.nc").exists()


RECORDS = ROOT / "data" / "records" / "peer-classic"
UNLOADED = (PORTAL_FRAME.replace('loads = { C = [0.0, -1000.0] }', 'gravity = 0.0')
            .split("[variants]")[0])
"""The portal with no load, at rest at first: its drift is proportional to the record's scale."""
ELASTIC = UNLOADED + f"""
[damping]
zeta = [0.05]
[[records]]
name = "elcentro"
file = "{ELCENTRO.as_posix()}"
[[records]]
name = "sylmar"
file = "{(RECORDS / 'RSN1690_NORTH151_SYL090-hor1.AT2').as_posix()}"
[analysis]
formulation = "linear"
dt = 0.01
duration = 4.0
SCALE_AND_COLLAPSE
[output]
nodes = ["B"]
quantities = ["displacement"]
histories = false
drifts = [["B", "A"], ["C", "D"]]
"""

SA = 5.0
"""m/s^2: the Sa(T1, 5 %) of the reference runs."""


def test_the_adaptive_ida_brackets_the_closed_form_collapse_intensity(tmp_path):
    """Linear and at rest initially, the portal's peak drift is proportional to the intensity: it
    collapses above I* = I_ref x D / drift(I_ref), from reference runs scaled to Sa = I_ref by
    `[scale] sa`. The hunt's lowest collapse must lie within `precision` above I*, its highest ok run
    below it, and every run collapse exactly when its intensity is above I*."""
    assert "loads" not in UNLOADED
    path = tmp_path / "ref.toml"
    path.write_text(ELASTIC.replace("SCALE_AND_COLLAPSE", f"[scale]\nsa = [{SA}]"))
    ref = run_dataset(load_campaign(path))
    drift = ref.peak_drift_ratio.max("drift").isel(variant=0, damping=0, scale=0).values  # (record,)
    limit = float(drift[0]) * 7.3 / SA  # elcentro collapses above 7.3 m/s^2
    closed = SA * limit / drift
    precision, max_runs = 0.05, 10
    path = tmp_path / "ida.toml"
    path.write_text(ELASTIC.replace("SCALE_AND_COLLAPSE", f"collapse = {{ drift = {limit!r} }}\n[scale]\n"
                                    f"ida = {{ measure = \"sa\", start = 1.0, step = 2.0, precision = {precision}, "
                                    f"max_runs = {max_runs} }}"))
    from seisframe.campaign import run_campaign

    c = load_campaign(path)
    report = run_campaign(c, tmp_path / "ida.nc")
    ds = __import__("xarray").load_dataset(tmp_path / "ida.nc")
    assert ds.sizes["scale"] == max_runs and report.computed <= 2 * max_runs
    intensity = ds.ida_intensity.isel(variant=0, damping=0).transpose("record", "scale").values
    status = ds.status.isel(variant=0, damping=0).transpose("record", "scale").values
    lowest = ds.collapse_intensity.isel(variant=0, damping=0).values
    for r, star in enumerate(closed):
        runs = np.isfinite(intensity[r])
        assert runs.sum() <= max_runs
        np.testing.assert_array_equal(status[r][runs] == "collapsed", intensity[r][runs] > star,
                                      err_msg=f"{intensity[r]!r} {star!r}")
        highest_ok = intensity[r][runs & (status[r] == "ok")].max()
        assert highest_ok <= star < lowest[r] <= star * (1 + precision), (r, highest_ok, star, lowest[r])
    # the factors applied are Sa-scaling factors: intensity / factor is the record's own Sa, run after run
    own = (ds.ida_intensity.isel(damping=0) / ds.scale_factor).values
    np.testing.assert_allclose(own, np.broadcast_to(own[:, :1], own.shape), rtol=1e-12)
    check_result(tmp_path / "ida.nc")
    from seisframe.analysis import ida_curves

    curves = ida_curves(ds, "peak_drift_ratio").isel(variant=0, damping=0).transpose("record", "scale")
    assert (np.diff(curves.im.values, axis=1) > 0).all()  # each record's runs by intensity
    for r, star in enumerate(closed):  # the curve runs up to the highest ok run below the first collapse
        on = curves.on_curve.values[r]
        assert curves.im.values[r][on].max() <= star < curves.im.values[r][~on].min()
    again = run_campaign(c, tmp_path / "ida.nc")
    assert again.computed == 0 and again.statuses == report.statuses


def _spec(**keys):
    from seisframe.config._schema import IdaSpec

    return IdaSpec(**{"start": 1.0, "step": 2.0, "precision": 0.05, "max_runs": 12, **keys})


def _hunt(spec, capacity):
    """Every intensity `next_intensity` asks for a record that collapses above `capacity`."""
    from seisframe.campaign._ida import next_intensity

    tried = []
    while np.isfinite(i := next_intensity(spec, tried)):
        tried.append((i, i > capacity))
    return tried


def test_the_hunt_grows_its_steps_bisects_then_fills_the_largest_gaps():
    tried = _hunt(_spec(), 7.3)
    intensities = [i for i, _ in tried]
    assert intensities[:5] == [1.0, 3.0, 6.0, 10.0]  + [8.0]  # steps 2, 3, 4; then the bracket 6-10
    assert len(tried) == 12 and len(set(intensities)) == 12
    low = max(i for i, c in tried if not c)
    high = min(i for i, c in tried if c)
    assert low <= 7.3 < high and (high - low) / low < 0.05
    gaps = np.diff(sorted({0.0, *(i for i, c in tried if not c)}))
    assert gaps.max() <= 2.0  # the fill halves the widest gaps below (0-1, 1-3, 3-6 were 1, 2, 3)


def test_a_record_that_collapses_at_once_is_bisected_down_from_the_start():
    tried = _hunt(_spec(), 0.3)
    assert tried[0] == (1.0, True) and tried[1] == (0.5, True)
    high = min(i for i, c in tried if c)
    low = max(i for i, c in tried if not c)
    assert low <= 0.3 < high <= 0.3 * 1.05


def test_a_record_that_never_collapses_has_no_collapse_intensity():
    from seisframe.campaign._ida import collapse_intensity

    tried = _hunt(_spec(max_runs=5), 1e9)
    assert [i for i, _ in tried] == [1.0, 3.0, 6.0, 10.0, 15.0] and not any(c for _, c in tried)
    intensity = np.array([i for i, _ in tried]).reshape(1, 1, 5, 1)
    assert np.isnan(collapse_intensity(intensity, np.full(intensity.shape, "ok"))).all()
    status = np.array(["ok", "ok", "failed", "collapsed", "collapsed"]).reshape(intensity.shape)
    assert collapse_intensity(intensity, status).item() == 6.0  # a run not ok counts as a collapse


@pytest.mark.parametrize("extra, message", [
    ('[scale]\nida = { start = 1.0, step = 1.0 }\n', "scale.ida: the hunt looks for collapses"),
    ('[analysis]\ncollapse = { drift = 0.1 }\n[scale]\nida = { start = 1.0, step = 1.0 }\nfactor = [1.0]\n',
     "give one of factor, pga, sa, ida"),
    ('[analysis]\ncollapse = { drift = 0.1 }\n[scale]\nida = { start = 1.0, step = 1.0, measure = "pga", period = 1.0 }\n',
     "the PGA has no period"),
    ('[analysis]\ncollapse = { drift = 0.1 }\n[scale]\nida = { start = 1.0, step = -1.0 }\n', "scale.ida.step"),
])
def test_an_ida_that_cannot_hunt_is_one_line(tmp_path, extra, message):
    text = (PORTAL_FRAME + f'[[records]]\nname = "elcentro"\nfile = "{ELCENTRO.as_posix()}"\n' + extra
            + '[output]\npath = "out.nc"\ndrifts = [["B", "A"]]\n')
    (tmp_path / "c.toml").write_text(text)
    done = run_cli("check", tmp_path / "c.toml")
    assert done.exit_code != 0 and message in done.output, done.output
    assert not (tmp_path / "out.nc").exists()


def test_a_longer_hunt_of_pga_extends_the_stored_one(tmp_path):
    """The intensities follow from the outcomes alone, so a hunt of more runs repeats the shorter one's
    first runs (found stored, not run again); a PGA hunt's intensity is the scaled record's PGA."""
    from seisframe.campaign import run_campaign
    import xarray as xr

    def ida(max_runs):
        path = tmp_path / f"ida{max_runs}.toml"
        path.write_text(ELASTIC.replace("SCALE_AND_COLLAPSE", "collapse = { drift = 2.0e-4 }\n[scale]\nida = { "
                                        f"measure = \"pga\", start = 1.0, step = 1.0, max_runs = {max_runs} }}"))
        return load_campaign(path)

    short = run_campaign(ida(3), tmp_path / "ida.nc")
    first = xr.load_dataset(tmp_path / "ida.nc")
    longer = run_campaign(ida(5), tmp_path / "ida.nc")
    ds = xr.load_dataset(tmp_path / "ida.nc")
    assert short.computed == 6 and longer.computed == 4 and longer.kept == 6
    np.testing.assert_array_equal(ds.ida_intensity.isel(scale=slice(0, 3)).values, first.ida_intensity.values)
    assert ds.pga.dims == ds.ida_intensity.dims  # the hunts' inputs differ by damping
    np.testing.assert_allclose(ds.ida_intensity.values, ds.pga.values, rtol=1e-12)
