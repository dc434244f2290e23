"""The shipped campaigns: each validates, and the paper's two scenes run end to end (shortened) into a
FORMATS.md dataset, with the values their comments promise."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import solve_ivp

from seisframe.campaign import prepare_variant
from seisframe.config import load_campaign
from seisframe.store import write_dataset

from campaigns import run_dataset

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = sorted((ROOT / "configs").glob("*.toml"))
CHECK = ROOT.parent / "shared" / "checks" / "check_result.py"


@pytest.mark.parametrize("path", CONFIGS, ids=[p.stem for p in CONFIGS])
def test_shipped_campaign_validates(path):
    cf = load_campaign(path)
    for spec in cf.campaign.records:
        assert cf.resolve(spec.file).is_file(), spec.file


def shortened(path, tmp_path, duration):
    text = path.read_text().replace("\nduration = ", "\n# duration = ")
    text = text.replace("[analysis]", f"[analysis]\nduration = {duration}")
    text = text.replace('path = "../', f'path = "{tmp_path.as_posix()}/').replace('file = "../', f'file = "{ROOT.as_posix()}/')
    short = tmp_path / path.name
    short.write_text(text)
    return load_campaign(short)


def check_result(path):
    done = subprocess.run([sys.executable, str(CHECK), str(path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout


def test_crane_is_tuned_to_the_paper():
    """Paper §4.1: first mode 1.69 Hz, ζ = 0.18 % by C = αM with α = 2ζω₁ (the paper: 0.0373)."""
    cf = load_campaign(ROOT / "configs" / "crane.toml")
    variant = prepare_variant(cf.variants[0])
    assert variant.rigid == 0
    assert variant.flexible_omega[0] / (2 * np.pi) == pytest.approx(1.69, rel=1e-4)


def test_crane_runs_end_to_end(tmp_path):
    cf = shortened(ROOT / "configs" / "crane.toml", tmp_path, 1.0)
    ds = run_dataset(cf)
    out = write_dataset(ds, tmp_path / "crane.nc")
    check_result(out)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["dt"] == pytest.approx(0.01 * 0.125)  # the record's step at 1/8
        assert float(np.abs(ds.ground_acceleration).max()) == pytest.approx(1.69, rel=1e-9)
        w1 = 2 * np.pi * float(ds.frequency[0, 0])
        assert float(ds.rayleigh_alpha[0, 0]) == pytest.approx(2 * 0.0018 * w1, rel=1e-12)
        assert float(ds.rayleigh_beta[0, 0]) == 0.0
        assert (ds.status.values == "ok").all()


def test_pendulum_falls_and_swings(tmp_path):
    """Paper §4.2: a mechanism (one rigid-body mode) released from rest; the corner K falls below O, the
    pin holds and the stiff L swings as a rigid one would."""
    cf = shortened(ROOT / "configs" / "pendulum.toml", tmp_path, 0.3)
    ds = run_dataset(cf)
    out = write_dataset(ds, tmp_path / "pendulum.nc")
    check_result(out)
    with xr.open_dataset(out) as ds:
        assert float(ds.frequency[0, 0]) == 0.0 and float(ds.frequency[0, 1]) > 0.0
        assert (ds.status.values == "ok").all()
        k = ds.displacement.sel(node="K").isel(variant=0, damping=0)
        assert float(k.sel(axis="y")[-1]) < -0.1  # 0.3 s of free fall about O
        t = ds.time.values
        K, T = (ds.node_position.sel(node=n).values + ds.displacement.sel(node=n).isel(variant=0, damping=0).values
                for n in ("K", "T"))
    # the pin holds and the arm O-K does not stretch (EA = 5e4 N against 6e-3 N of weight): K stays
    # 0.3 m from O (measured to 2.0e-7)
    assert np.abs(np.hypot(*K.T) / 0.3 - 1).max() < 1e-6
    # and the frame swings as the rigid L of two uniform 0.3 m arms would (SciPy): the paper's section
    # is stiff (EI = 0.42 N m^2), so K follows it to 8.6e-5 of the arm and T, beyond the bending
    # corner, to 5.3e-4 (measured)
    L, m, g = 0.3, 10.0 * 1e-4 * 0.3, 9.81
    inertia = m * L**2 / 3 + m * L**2 / 12 + m * (L**2 + (L / 2) ** 2)  # about O
    centre = np.array([(L / 2 + L) / 2, -L / 4])  # of mass, undeformed

    def swing(_, y):
        c, s = np.cos(y[0]), np.sin(y[0])
        return [y[1], -2 * m * g * (c * centre[0] - s * centre[1]) / inertia]

    theta = solve_ivp(swing, (0.0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-12, atol=1e-14).y[0]
    c, s = np.cos(theta), np.sin(theta)
    assert theta[-1] < -1.0  # more than a radian of swing
    np.testing.assert_allclose(K, L * np.stack([c, s], 1), rtol=0, atol=3e-4 * L)
    np.testing.assert_allclose(T, L * np.stack([c + s, s - c], 1), rtol=0, atol=2e-3 * L)


def test_the_ida_frame_s_design_sa_at_t1_is_what_its_comment_says():
    """configs/moment-frame-ida.toml: the target spectrum at the scaling period is ASCE 7's SD1 / T1
    (T1 on the 1/T branch, TS = SD1/SDS = 0.6 s < T1 < TL = 8 s) = 0.6 g / 1.70 s, the 0.353 g its
    comment gives (and `seisframe check` prints)."""
    from seisframe.records import STANDARD_GRAVITY

    path = ROOT / "configs" / "moment-frame-ida.toml"
    cf = load_campaign(path)
    t1 = cf.campaign.scale.period
    sa = cf.target.at(t1) / STANDARD_GRAVITY
    assert sa == pytest.approx(0.6 / t1, rel=1e-3)  # log-log interpolation of the 1/T branch: exact
    assert f"{sa:.3f} g" in path.read_text() and f"{1.5 * sa:.3f} g" in path.read_text()  # design, MCE


def test_the_pushover_pushes_the_collapse_ida_s_frame():
    """configs/moment-frame-pushover.toml gives `seisframe margin` the μ_T of the collapse IDA's frame:
    the same sections, hinge laws and frame, table for table."""
    push = load_campaign(ROOT / "configs" / "moment-frame-pushover.toml").campaign
    ida = load_campaign(ROOT / "configs" / "moment-frame-collapse.toml").campaign
    assert push.analysis.type == "pushover" and ida.analysis.collapse is not None
    assert push.sections == ida.sections and push.hinge_laws == ida.hinge_laws and push.frame == ida.frame
    assert push.analysis.formulation == ida.analysis.formulation
