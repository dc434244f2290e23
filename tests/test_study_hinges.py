"""`seisframe study` of a yielding scene: step and formulation against the peak drift, the peak hinge
rotation and the collapse intensity of a converged reference.

The scene: the shared steel portal (tests/campaigns.py, 2 elements a member) with both bases fixed
and a kinematic bilinear plastic hinge at each (M_y = 25 kN m, K = 2e8 N m/rad, 2 % hardening), 5 %
damping, under one cycle of a 5 Hz sine of 30 m/s^2 given at 4 ms steps (then free vibration for
0.8 s): both hinges yield (plastic rotation 4.6e-4 rad, drift 0.21 %). Every step of the grid
divides the record's, so every setting sees the same piecewise-linear input and the error is the
integrator's (as tests/test_study.py's cantilever). A collapse limit of 1 % drift puts the scene's
collapse intensity at about 2.6 times its scale, found on a ladder of scales.
"""
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from campaigns import PORTAL_FRAME
from seisframe.config import load_campaign
from seisframe.solvers import natural_modes, tangent_stiffness
from seisframe.study import (YIELDING_COLUMNS, expand_settings, is_yielding, prepare_scene, run_study, simulate,
                             study_refinements, study_steps, write_study)
from seisframe.study._yielding import settle
from test_study import rows

LIMIT = 0.01
HEIGHT = 3.0  # the portal's columns, m: drift = x / HEIGHT with the bases A and D fixed

HINGED_PORTAL = PORTAL_FRAME.replace(
    '{ from = "A", to = "B", section = "steel", elements = 2 }',
    '{ from = "A", to = "B", section = "steel", elements = 2, plastic_hinges = { start = "base" } }').replace(
    '{ from = "C", to = "D", section = "steel", elements = 2 }',
    '{ from = "C", to = "D", section = "steel", elements = 2, plastic_hinges = { end = "base" } }').replace(
    'supports = { A = "fixed", D = "pinned" }', 'supports = { A = "fixed", D = "fixed" }').replace(
    "[frame]", '[hinge_laws.base]\nlaw = "bilinear"\nyield_moment = 2.5e4\nstiffness = 2.0e8\nhardening = 0.02\n'
    "[frame]")

SCENE = HINGED_PORTAL + f"""
[damping]
zeta = [0.05]
[[records]]
name = "pulse"
file = "pulse.txt"
units = "m/s2"
[analysis]
dt = 0.004
duration = 1.0
ITERATIONS
collapse = {{ drift = {LIMIT} }}
[output]
path = "results/out.nc"
nodes = ["B", "C"]
drifts = [["B", "A"], ["C", "D"]]
SCALE
"""

GRID = """
[study]
formulations = ["ancf", "linear", "pdelta"]
integrators = ["newmark", "hht", "central-difference"]
dt = [0.001, 0.002, 0.004]
min_time = 0.02
"""


def write_campaign(folder, study=GRID, iterations="", scale=""):
    """The hinged portal campaign and its pulse in `folder`; returns the campaign's path."""
    assert HINGED_PORTAL != PORTAL_FRAME and HINGED_PORTAL.count("plastic_hinges") == 2
    t = np.arange(0.0, 1.0 + 1e-9, 0.004)
    a = 30.0 * np.sin(2 * np.pi * 5.0 * t) * (t <= 0.2)
    np.savetxt(folder / "pulse.txt", np.column_stack([t, a]))
    path = folder / "campaign.toml"
    path.write_text(SCENE.replace("ITERATIONS", iterations).replace("SCALE", scale) + study)
    return path


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hinged-study")
    campaign = load_campaign(write_campaign(folder))
    result = run_study(campaign)
    files = write_study(result, folder / "out")
    return campaign, result, files


def peak_drifts(response):
    """(records, pairs) peak |drift ratio| of a scene response from its displacements, here: the bases
    are fixed, so each storey's drift is its top node's x over the column's height."""
    x = response.displacement[..., 0::2]  # nodes B, C
    return np.abs(x / HEIGHT).max(axis=1)


def capacity(intensity, peak, limit):
    """The intensity at which the peak drift first reaches the limit along the rungs, linear in the
    drift between the last rung below and the first at or above it, from (0, 0): written here from the
    definition, not from seisframe."""
    previous_i, previous_d = 0.0, 0.0
    for i, d in zip(intensity, peak):
        if not np.isfinite(i):
            break
        if d >= limit:
            return previous_i + (limit - previous_d) / (d - previous_d) * (i - previous_i)
        previous_i, previous_d = i, d
    return math.nan


# ----------------------------------------------------------------------------- the grid and the table

def test_a_yielding_scene_varies_the_step_and_the_formulation_on_the_campaign_mesh(study, tmp_path):
    campaign, result, _ = study
    c = campaign.campaign
    assert is_yielding(c)
    settings = expand_settings(c.study, 0.004, hinged=True, yielding=True)
    # 3 formulations x (newmark, hht at 3 steps + central difference); no modal; the campaign's mesh
    assert len(settings) == len(result.table) == 21
    assert {s.integrator for s in settings} == {"newmark", "hht", "central-difference"}
    assert (result.table.refinement == 1).all() and (result.table.elements == 6).all()
    # without [study] dt and refinement: the campaign's step x 1/4, 1/2, 1, 2 on its own mesh
    bare = load_campaign(write_campaign(tmp_path, study="")).campaign.study
    assert study_steps(bare, 0.004, yielding=True) == pytest.approx([0.001, 0.002, 0.004, 0.008])
    assert study_steps(bare, 0.004) == pytest.approx([0.001, 0.004, 0.016])  # an elastic scene's, unchanged
    assert study_refinements(bare, yielding=True) == [1] and study_refinements(bare) == [1, 2]


def test_the_yielding_columns_are_there_and_finite(study):
    _, result, files = study
    csv = pd.read_csv(files[0], keep_default_na=False, na_values=[""])
    assert list(csv.columns[-len(YIELDING_COLUMNS):]) == YIELDING_COLUMNS
    assert csv.stable.all() and (csv.status == "ok").all()
    numbers = [c for c in YIELDING_COLUMNS if c not in ("collapsed_runs", "failed_runs")]
    assert np.isfinite(csv[numbers].to_numpy(float)).all()
    assert (csv.seconds_per_run > 0).all() and (csv.measured_seconds >= csv.seconds_per_run).all()
    # the scene yields, and stays well clear of the collapse
    assert (csv.peak_hinge_rotation > 1e-4).all() and (csv.peak_drift < 0.5 * LIMIT).all()
    assert csv.failed_runs.isna().all()
    with xr.open_dataset(files[1]) as ds:
        for name in YIELDING_COLUMNS + ["ladder_intensity", "ladder_peak_drift", "ladder_status"]:
            assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
        # collapsed_runs names exactly the ladder runs stored as collapsed, at their intensities
        for i in range(ds.sizes["setting"]):
            status, peak = ds.ladder_status.values[i, 0], ds.ladder_peak_drift.values[i, 0]
            collapsed = status == "collapsed"
            assert (peak[collapsed] > LIMIT).all() and (peak[status == "ok"] <= LIMIT).all()
            named = [f"pulse at {v:.4g}" for v in ds.ladder_intensity.values[0][collapsed]]
            assert csv.collapsed_runs[i] == "; ".join(named)


# ----------------------------------------------------------------------------- convergence in the step

@pytest.mark.parametrize("formulation", ["ancf", "pdelta", "linear"])
@pytest.mark.parametrize("integrator", ["newmark", "hht"])
def test_the_error_of_a_yielding_run_shrinks_with_the_step(study, formulation, integrator):
    """Newmark (and HHT, alpha = -0.05) are second order. The hinges' yield and unloading are kinks of
    the force-rotation law: the step that crosses one has a local error of O(dt^2) instead of O(dt^3);
    finitely many such steps keep the global error of order 2, but at the grid's steps (40 to 10 steps
    a period of the portal's first mode) they weigh: the RMS error's slope on log dt measured here is
    1.80-1.85 (ancf, pdelta) and 2.1 (linear), and 1.93-2.05 between 5e-4 and 1.25e-4 s (measured
    while writing this test against a reference at 6.25e-5 s). A slope above 1.5 excludes a scheme
    that a kink would have made first order (slope 1) with room for that spread.

    The peaks (storey drift, plastic hinge rotation) and the collapse intensity are extremes over
    samples, not smooth in dt: they are required to fall monotonically, and the finest step's peak
    drift error to be within Newmark's period elongation (omega_1 dt)^2 / 12 of the portal's first
    mode at that step (the phase a peak can lose in the cycle that reaches it); `linear`'s, which
    leaves out the chord's geometric terms, within that plus its own difference from ancf's at the
    reference's step (7e-4 at this drift)."""
    campaign, result, _ = study
    table = rows(result.table, formulation=formulation, integrator=integrator)
    dt, rms = table.dt.to_numpy(), table.error_rms_displacement.to_numpy()
    assert np.all(np.diff(rms) > 0)
    slope = np.polyfit(np.log(dt), np.log(rms), 1)[0]
    assert 1.5 < slope < 2.3, (slope, rms)
    for name in ("error_peak_drift", "error_peak_hinge_rotation", "error_collapse_intensity"):
        if formulation == "ancf":  # linear and pdelta: their small formulation difference can stop the fall
            assert np.all(np.diff(table[name].to_numpy()) > 0), (name, table[name].to_numpy())
    scene = prepare_scene(campaign)
    state = scene.state(1, "ancf")
    omega, _, _ = natural_modes(state.model.mass_matrix, tangent_stiffness(state.model, "ancf", state.initial))
    omega_1 = omega[omega > 1e-6].min()
    bound = (omega_1 * dt[0]) ** 2 / 12  # 6.4e-4 at 1 ms
    if formulation == "linear":  # plus its own difference from ancf's peak drift at the reference's step
        h = result.reference.response.dt
        mine, theirs = (peak_drifts(simulate(scene, f, "newmark", 1, h)) for f in ("linear", "ancf"))
        bound += np.max(np.abs(mine - theirs) / theirs)
    assert table.error_peak_drift.iloc[0] < bound, (table.error_peak_drift.iloc[0], bound)


def test_the_reference_reports_its_own_convergence(study):
    """Its label says what the Richardson check of dt, 2 dt, 4 dt gave, and its reference_error_*
    columns are the estimates c1 / (2^p - 1), c1 and c2 being the relative changes of the peak drift
    from 2 dt to dt and from 4 dt to 2 dt (recomputed here from three runs of the reference's setting
    and drifts taken from their displacements), p = log2(c2 / c1) at most 2."""
    campaign, result, _ = study
    ref = result.reference
    assert "Richardson on dt, 2 dt, 4 dt" in ref.label and ": converged (each within 1 %)" in ref.label
    assert ref.converged and set(ref.convergence) == {"peak drift", "peak hinge rotation", "collapse intensity"}
    h = ref.response.dt
    assert h == pytest.approx(0.001 / 8)
    scene = prepare_scene(campaign)
    peaks = [peak_drifts(simulate(scene, "ancf", "newmark", 1, step)) for step in (h, 2 * h, 4 * h)]
    c1 = np.max(np.abs(peaks[1] - peaks[0]) / peaks[0])
    c2 = np.max(np.abs(peaks[2] - peaks[1]) / peaks[1])
    p = min(math.log2(c2 / c1), 2.0)
    estimate = c1 / (2 ** p - 1)
    table = result.table
    assert table.reference_error_peak_drift.iloc[0] == pytest.approx(estimate, rel=1e-6)
    assert (table.reference_error_peak_drift == table.reference_error_peak_drift.iloc[0]).all()
    # far below what it measures, and an honest estimate: halving its step changes it by less
    newmark = rows(table, formulation="ancf", integrator="newmark")
    assert estimate < 0.1 * newmark.error_peak_drift.min()
    finer = peak_drifts(simulate(scene, "ancf", "newmark", 1, h / 2))
    assert np.max(np.abs(finer - peaks[0]) / peaks[0]) <= estimate
    for column in ("reference_error_peak_hinge_rotation", "reference_error_collapse_intensity"):
        assert 0 < table[column].iloc[0] < 0.01


# ----------------------------------------------------------------------------- the collapse intensity

def test_the_collapse_intensity_error_is_the_difference_of_the_interpolated_intensities(study):
    _, result, files = study
    with xr.open_dataset(files[1]) as ds:
        rungs = ds.ladder_intensity.values[0]
        ref_peak = ds.reference_ladder_peak_drift.values[0]
        # the ladder brackets the reference's crossing of the limit, with rungs inside the bracket
        assert np.nanmin(ref_peak) < LIMIT < np.nanmax(ref_peak) and np.all(np.diff(rungs[np.isfinite(rungs)]) > 0)
        reference = capacity(rungs, ref_peak, LIMIT)
        assert float(ds.reference_collapse_intensity.values[0]) == pytest.approx(reference, rel=1e-12)
        for i in range(ds.sizes["setting"]):
            mine = capacity(rungs, ds.ladder_peak_drift.values[i, 0], LIMIT)
            assert float(ds.collapse_intensity.values[i]) == pytest.approx(mine, rel=1e-12)
            assert float(ds.error_collapse_intensity.values[i]) == pytest.approx(abs(mine - reference) / reference,
                                                                                 rel=1e-9, abs=1e-15)
    assert 2.0 < reference < 3.0  # about 2.6 times the scene's scale, as the docstring says


# ----------------------------------------------------------------------------- runs that fail, runs that collapse

def test_a_setting_whose_runs_fail_is_not_stable(tmp_path):
    """Newton allowed 8 iterations and no step cut: the coarse step's yielding runs fail (the reference's
    fine one, and the step of 1 ms, converge). The failed setting says which of its runs failed."""
    grid = '[study]\nformulations = ["ancf"]\nintegrators = ["newmark"]\ndt = [0.001, 0.004]\nmin_time = 0.001\n'
    result = run_study(load_campaign(write_campaign(tmp_path, grid, iterations="max_iterations = 8\nstep_cuts = 0")))
    fine, coarse = rows(result.table).itertuples()
    assert fine.stable and fine.status == "ok" and fine.failed_runs == ""
    assert not coarse.stable and coarse.status == "failed" and coarse.failed_runs.startswith("scene pulse")
    assert math.isnan(coarse.seconds_per_run) and math.isnan(coarse.error_peak_drift) and math.isnan(coarse.peak_drift)


def test_settle_names_the_collapses_as_a_campaign_does():
    """A run past the limit is collapsed and its records end at the first sample past it; a runaway is
    collapsed; a failure before the limit stays failed."""
    drift = np.array([[0.0, 0.005, 0.012, 0.02], [0.0, 0.004, 0.006, 0.003], [0.0, 0.001, 0.002, 0.002],
                      [0.0, 0.02, np.nan, np.nan]])[..., None]
    other = drift.copy()
    status = settle(np.array(["ok", "ok", "failed", "diverged"]),
                    np.array(["", "", "Newton did not converge", "runaway displacement"]), drift, LIMIT, (other,))
    assert list(status) == ["collapsed", "ok", "failed", "collapsed"]
    assert np.isnan(drift[0, 3:]).all() and drift[0, 2, 0] == 0.012 and np.isnan(other[0, 3:]).all()
    assert np.isfinite(drift[1]).all()


# ----------------------------------------------------------------------------- an adaptive IDA's scene

def test_an_ida_scene_climbs_the_hunt_and_runs_at_its_highest_rung_clear_of_collapse(tmp_path):
    """``[scale] ida`` on the PGA: the ladder is the hunt's (start, start + step, then steps growing by
    half a step each) up to the first rung past the limit and one more, two rungs inside that bracket;
    the scene runs at the highest rung where the reference's drift is within half the limit."""
    grid = '[study]\nformulations = ["ancf", "linear"]\nintegrators = ["newmark"]\ndt = [0.002]\nmin_time = 0.001\n'
    scale = "[scale]\nida = { measure = \"pga\", start = 10.0, step = 20.0 }"
    campaign = load_campaign(write_campaign(tmp_path, grid, scale=scale))
    result = run_study(campaign)
    ref = result.reference
    rungs, peak = ref.ladder.intensity[0], ref.climb.peak_drift[0]
    hunt = [10.0, 30.0, 60.0, 100.0, 150.0, 210.0]
    at = dict(zip(rungs, peak))
    first = next(i for i, r in enumerate(hunt) if at[r] >= LIMIT)  # the first hunted rung past the limit
    low, high = hunt[first - 1], hunt[first]
    expected = sorted(hunt[: first + 2] + [low + (high - low) / 3, low + 2 * (high - low) / 3])
    np.testing.assert_allclose(rungs, expected, rtol=1e-12)
    clear = rungs[(peak <= LIMIT / 2) & (ref.climb.status[0] == "ok")].max()
    scene = result.scene
    assert scene.intensity == pytest.approx([clear]) and scene.measure == "PGA"
    pga = np.abs(scene.ground(0.002)[0]).max()
    assert pga == pytest.approx(clear, rel=1e-6)  # the pulse's peak is a sample of the record
    assert result.table.stable.all() and np.isfinite(result.table.error_collapse_intensity).all()
    assert (result.table.peak_drift <= 0.6 * LIMIT).all()
