"""The shipped collapse frame (configs/moment-frame-collapse.toml: three storeys, IMK hinges at all 12
column ends, the leaning column, `pdelta`, collapse at 10 % drift) against OpenSeesPy models of it built
from the file alone (tests/opensees_collapse_frame.py): 8.5 s of Northridge, Beverly Hills - Mulholland
(RSN953, 009) at two scale factors, seisframe's own Rayleigh alpha and beta in both codes.

* x 0.1: elastic (every hinge's moment below its M_y), peak storey drift 0.5 %.
* x 1.0: the base hinges yield at 3.6 s, pass their capping point (theta_p = 0.0256 rad) at 7.7 s, run
  down the post-capping branch, and the first storey passes 10 % drift at 8.44 s: `collapsed`.

Two OpenSees models, and what separates each from seisframe:

1. ``pdelta="static"``: seisframe's `pdelta` scripted in OpenSees: linear about the static state with
   the geometric stiffness of its axial forces held at their static values (the columns take the Linear
   transformation and a zeroLength across each element of stiffness N0 / l_d). Measured: storey drifts
   to 1.8e-4 of their peaks and hinge moments to 3.0e-4 elastic; 2.6e-3 and 3.4e-3 through the collapse
   (a softening storey amplifies what still differs: the static state's tilted links, which seisframe's
   tangent keeps). The first three frequencies are 6e-6 apart; with P-Delta off in both codes
   (seisframe's `linear`, OpenSees's Linear transformation) the two agree to 5e-6 through yielding: all
   the rest lies in the P-Delta term.
2. ``pdelta="columns"``: the PDelta transformation of the columns, as an engineer scripts it. Measured:
   2.1e-3 of the peaks elastic (OpenSees's T1 2.5e-4 shorter); through the collapse 1.05 % in the first
   storey's drift, 1.13 % and 1.08 % in the base hinge's moment and plastic rotation, 1.85 % and 1.76 %
   in the upper storeys' drifts (of peaks 6 and 9 times smaller); up to the base hinge's capping point
   (7.5 s) 0.6 %, 0.9 %, 0.4 %. OpenSees's PDelta takes (a) the undeformed length, N / L, where seisframe
   linearises about the static state, N / l_d: the leaning column is 1.8e-3 shorter under its 3.6 MN,
   and P-Delta takes 22 % of the first mode's stiffness (T1 1.70 s, 1.50 s without it); (b) the
   element's basic axial force, at its j end, where the consistent geometric stiffness takes the
   element's mean (half its own weight more). These two are T1's 2.5e-4 (1.7e-4 and 0.8e-4) and most of
   the difference at collapse: OpenSees with N frozen at N0 / L is 0.95 % off in the first storey's
   drift, with N0 / l_d 0.46 %, with the mean N0 / l_d (model 1) 0.16 %. (c) The current axial force,
   where seisframe's `pdelta` holds the static one (by design: linear about the static state):
   overturning swings the first-storey columns' 0.9 MN by 0.3 MN, but a storey's columns share one
   drift and their swings cancel in its P-Delta; that is the 0.1 % left. Near the collapse the storey's
   stiffness is negative and P-Delta-dominated: a P-Delta 0.2 % apart grows to 1 % in drift.

Both runs of both models take no step cut in OpenSees (a failed step corrupts IMKBilin's state:
tests/opensees_collapse_frame.ALGORITHM).
"""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import opensees_collapse_frame as ocf
from seisframe.campaign import run_campaign
from seisframe.config import load_campaign

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "moment-frame-collapse.toml"
RECORD = "RSN953_NORTHR_MUL009"
FACTORS = (0.1, 1.0)
DURATION = 8.5
HINGE = "A-B:start"  # the left column's base: yields first, passes capping
BOUNDS = {  # pdelta model: (elastic x 0.1, through the collapse x 1.0), of each history's own peak
    "static": (4e-4, 4e-3),
    "columns": (3e-3, 2e-2),
}


@pytest.fixture(scope="module")
def seisframe_result(tmp_path_factory):
    folder = tmp_path_factory.mktemp("collapse-frame")
    text = ocf.campaign_text(CONFIG, records=[RECORD], scale=f"factor = {list(FACTORS)}",
                             analysis={"duration": str(DURATION)}, output={"histories": "true"})
    path = folder / "frame.toml"
    path.write_text(text)
    report = run_campaign(load_campaign(path), folder / "frame.nc")
    return xr.load_dataset(report.path)


@pytest.fixture(scope="module")
def campaign():
    return ocf.read_campaign(CONFIG)


@pytest.fixture(scope="module")
def opensees_runs(seisframe_result, campaign):
    ds = seisframe_result
    alpha, beta = float(ds.rayleigh_alpha[0, 0]), float(ds.rayleigh_beta[0, 0])
    return {(pdelta, s): ocf.run(campaign, RECORD, float(ds.scale_factor.values.reshape(-1)[s]), alpha=alpha,
                                 beta=beta, duration=DURATION, tolerance=1e-10, pdelta=pdelta)
            for pdelta in BOUNDS for s in range(len(FACTORS))}


def _off(ours, theirs):
    """max |ours - theirs| over the samples both have, relative to the peak |theirs|."""
    n = min(len(theirs), int(np.isfinite(ours).sum()))
    return np.abs(ours[:n] - theirs[:n]).max() / np.abs(theirs[:n]).max()


def test_the_ground_motion_is_the_record_read_here(seisframe_result, campaign):
    """The reference reads the .AT2 itself (mean removed, x the factor); at t = k dt, linearly between
    the record's 0.01 s samples, it is seisframe's stored input."""
    acceleration, record_dt = ocf.ground_motion(campaign, RECORD)
    ds = seisframe_result
    t = ds.time.values
    for s, factor in enumerate(FACTORS):
        assert float(ds.scale_factor.values.reshape(-1)[s]) == factor
        ours = ds.ground_acceleration.values[s, 0]
        theirs = factor * np.interp(t, np.arange(acceleration.size) * record_dt, acceleration, right=0.0)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12 * np.abs(theirs).max())


@pytest.mark.parametrize("pdelta", sorted(BOUNDS))
@pytest.mark.parametrize("s", range(len(FACTORS)))
def test_drifts_and_a_hinge_against_opensees(seisframe_result, opensees_runs, campaign, pdelta, s):
    """The three storey drift histories and the base hinge's moment (and, past yield, plastic rotation
    theta - M/K) to `BOUNDS` of their own peaks; both codes' runs ok (elastic: no hinge reaches M_y) or
    collapsed within two steps of each other (the hinge past capping, down its post-capping branch)."""
    ds, theirs = seisframe_result, opensees_runs[pdelta, s]
    bound = BOUNDS[pdelta][s]
    assert theirs["retried"] == 0
    status, stopped_at = str(ds.status.values.reshape(-1)[s]), float(ds.stopped_at.values.reshape(-1)[s])
    if s == 0:  # elastic
        assert status == theirs["status"] == "ok"
        yield_moment = [campaign["hinge_laws"][law]["yield_moment"] for m in campaign["frame"]["members"]
                        for law in (m.get("plastic_hinges") or {}).values()]
        assert np.all(np.abs(theirs["moment"]).max(axis=0) < yield_moment)
    else:  # through capping to the collapse
        assert status == theirs["status"] == "collapsed"
        assert abs(stopped_at - theirs["stopped_at"]) <= 2 * float(ds.attrs["dt"]) + 1e-9
    h = theirs["springs"].index(HINGE)
    plastic = theirs["rotation"][:, h] - theirs["moment"][:, h] / theirs["stiffness"][h]
    if s == 1:
        law = campaign["hinge_laws"]["column-1"]
        assert np.abs(plastic).max() > 2 * law["theta_p"]  # past its capping point
        assert abs(theirs["moment"][-1, h]) < 0.5 * law["yield_moment"]  # down the post-capping branch
    drift = ds.drift_ratio.values[0, 0, s, 0]
    off = {f"drift {name}": _off(drift[:, k], theirs["drift"][:, k]) for k, name in enumerate(ds.drift.values)}
    hinge = list(ds.plastic_hinge.values).index(HINGE)
    off["moment"] = _off(ds.hinge_moment.values[0, 0, s, 0, :, hinge], theirs["moment"][:, h])
    if s == 1:
        off["plastic rotation"] = _off(ds.hinge_rotation.values[0, 0, s, 0, :, hinge], plastic)
    worst = max(off, key=off.get)
    assert off[worst] <= bound, f"{worst}: {off[worst]:.2e} of its peak (all: { {k: f'{v:.1e}' for k, v in off.items()} })"


def test_every_hinge_moment_against_opensees_with_the_static_geometric_stiffness(seisframe_result, opensees_runs):
    """All 12 hinges' moments, each to its own peak, against the model with seisframe's `pdelta` physics
    (measured at most 3.0e-4 elastic, 3.4e-3 through the collapse: the top storey's hinges)."""
    ds = seisframe_result
    for s, bound in enumerate(BOUNDS["static"]):
        theirs = opensees_runs["static", s]
        assert list(ds.plastic_hinge.values) == theirs["springs"]
        for h in range(len(theirs["springs"])):
            off = _off(ds.hinge_moment.values[0, 0, s, 0, :, h], theirs["moment"][:, h])
            assert off <= bound, f"x {FACTORS[s]}, {theirs['springs'][h]}: {off:.2e}"
