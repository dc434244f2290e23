"""The FEMA P695 properties of a pushover (seisframe.analysis._pushover, stored by the pushover
campaign) against closed forms no code here wrote:

- a cantilever column with a base hinge and a tip mass (a column of negligible mass, rho = 1): an SDOF,
  k = 1/(h³/3EI + h²/K), T1 = 2π√(m/k), C0 = 1, so P695 eq. 6-7 gives δ_y,eff = V_max/k (T ≤ T1) or
  V_max T²/(4π² m); V_max the plastic load M_y/h (elastic-plastic) or, with kinematic hardening b, the
  load at the target roof displacement δ_t from M = M_y + bK(θ − θ_y), δ = V h³/3EI + θ h;
- the same column with an IMK base hinge (IMKBilin's backbone: cap M_c at θ_y + θ_p, then the slope
  −M_c/θ_pc in total rotation): V_max = M_c/h, and δ_u where M = 0.8 M_c:
  δ_u = 0.8 M_c h²/3EI + (θ_y + θ_p + 0.2 θ_pc) h (P695 §6.3);
- a two-mass cantilever (masses at h and 2h, base hinge): its lateral flexibility
  f(a, b) = a²(3b − a)/6EI + ab/K (a ≤ b), the 2 × 2 eigenproblem for T1 and φ, C0 = φ_r Σmφ / Σmφ²
  (P695 eq. 6-8), V_max = 3M_y/5h under the pattern (1, 2).

One element a member: the cubic Hermite element is exact for end loads, and the mass matrix's
lightest coordinates stay heavy enough that the generalized eigenproblem's rounding (ε times its
largest eigenvalue) is far below 1e-5 of ω₁² (with 4 elements a member and rho = 1 the first
frequency of these columns is 1.7e-5 low from that rounding alone).
"""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from campaigns import run_cli
from seisframe._errors import SeisframeError
from seisframe.analysis import PUSHOVER_PROPERTIES, pushover_properties, ultimate_point
from seisframe.campaign import run_campaign
from seisframe.config import load_campaign
from seisframe.plots import PlotOptions
from seisframe.plots._api import draw

CHECK = Path(__file__).resolve().parent.parent.parent / "shared" / "checks" / "check_result.py"
E, A, I = 2.05e11, 5e-3, 5e-5
HEIGHT = 3.0
K_HINGE = 10 * 6 * E * I / HEIGHT
M_Y = 1.0e5
MASS = 1.0e4
FLEXIBLE = 1.0 / (HEIGHT ** 3 / (3 * E * I) + HEIGHT ** 2 / K_HINGE)  # the column and its hinge in series, N/m
T1 = 2 * math.pi * math.sqrt(MASS / FLEXIBLE)

# IMK: cap at 6 cm roof displacement, a step of 1 mm lands on it
CAPPING, THETA_PC, CAP_DISPLACEMENT = 1.1, 0.1, 0.06
M_C = CAPPING * M_Y
THETA_P = (CAP_DISPLACEMENT - M_C * HEIGHT ** 2 / (3 * E * I)) / HEIGHT - M_Y / K_HINGE

LAWS = {
    "elastic-plastic": 'law = "elastic-plastic"',
    "bilinear": 'law = "bilinear"\nhardening = 0.05',
    "imk": f'law = "imk"\ncapping = {CAPPING}\ntheta_p = {THETA_P!r}\ntheta_pc = {THETA_PC}',
}


def column(law, drift=0.02, steps=20, extra="", nodes='["B"]'):
    return f"""
[sections.s]
E = {E}
A = {A}
I = {I}
rho = 1.0
[hinge_laws.p]
{LAWS[law]}
yield_moment = {M_Y}
stiffness = {K_HINGE}
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, {HEIGHT}] }}
members = [{{ from = "A", to = "B", section = "s", elements = 1, plastic_hinges = {{ start = "p" }} }}]
supports = {{ A = "fixed" }}
masses = {{ B = {MASS} }}
gravity = 0.0
[analysis]
type = "pushover"
formulation = "linear"
control = "B"
target_drift = {drift}
pattern = {{ B = 1.0 }}
steps = {steps}
{extra}
[output]
nodes = {nodes}
"""


def run(tmp_path, text, name="c"):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    report = run_campaign(load_campaign(path), tmp_path / f"{name}.nc")
    done = subprocess.run([sys.executable, str(CHECK), str(report.path), "--type", "static"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    return xr.load_dataset(report.path)


def hardening_shear(target, b=0.05):
    """V at roof displacement `target` of the column with a bilinear base hinge past yield: V h = M_y +
    bK(θ − M_y/K), θ = (target − V h³/3EI)/h."""
    return (M_Y * (1 - b) + b * K_HINGE * target / HEIGHT) / (HEIGHT + b * K_HINGE * HEIGHT ** 2 / (3 * E * I))


@pytest.mark.parametrize("law", ["elastic-plastic", "bilinear"])
def test_sdof_column_yield_point_is_v_max_over_k(tmp_path, law):
    ds = run(tmp_path, column(law, extra="design_base_shear = 2.0e4"))
    target = 0.02 * HEIGHT
    v_max = M_Y / HEIGHT if law == "elastic-plastic" else hardening_shear(target)
    assert ds.max_base_shear.item() == pytest.approx(v_max, rel=1e-9)
    assert ds.c0.item() == pytest.approx(1.0, rel=1e-5)  # the column's own mass: 0.015 kg beside 10^4
    assert ds.effective_yield_period.item() == pytest.approx(T1, rel=1e-5)
    assert ds.effective_yield_displacement.item() == pytest.approx(v_max / FLEXIBLE, rel=1e-5)
    assert bool(ds.ultimate_censored.item()) and "lower bound" in ds.ultimate_censored.attrs["note"]
    assert ds.ultimate_displacement.item() == pytest.approx(target, rel=1e-12)  # never drops: the last point
    assert ds.period_based_ductility.item() == pytest.approx(target * FLEXIBLE / v_max, rel=1e-5)
    assert ds.overstrength.item() == pytest.approx(v_max / 2.0e4, rel=1e-9)
    assert np.isnan(ds.code_period.item()) and ds.design_base_shear.item() == 2.0e4
    for name in PUSHOVER_PROPERTIES:
        assert ds[name].dims == ("variant",) and "units" in ds[name].attrs and "long_name" in ds[name].attrs


def test_code_period_above_t1_sets_the_yield_displacement(tmp_path):
    """T = 1.5 T1: δ_y,eff = C0 V_max T²/(4π² m); T = 0.5 T1 leaves T1. No design base shear: Ω NaN, said."""
    ds = run(tmp_path, column("elastic-plastic", extra=f"code_period = {1.5 * T1!r}"))
    v_max = M_Y / HEIGHT
    assert ds.effective_yield_period.item() == pytest.approx(1.5 * T1, rel=1e-12)
    expected = v_max * (1.5 * T1) ** 2 / (4 * math.pi ** 2 * MASS)
    assert ds.effective_yield_displacement.item() == pytest.approx(expected, rel=1e-5)
    assert ds.effective_yield_displacement.item() == pytest.approx(2.25 * v_max / FLEXIBLE, rel=1e-5)
    assert np.isnan(ds.overstrength.item()) and "design_base_shear" in ds.overstrength.attrs["note"]
    below = pushover_properties(ds, code_period=0.5 * T1, design_base_shear=1.0e4)
    assert below.effective_yield_displacement.item() == pytest.approx(v_max / FLEXIBLE, rel=1e-5)
    assert below.overstrength.item() == pytest.approx(v_max / 1.0e4, rel=1e-12)


def test_imk_column_softens_to_the_hand_ultimate_displacement(tmp_path):
    """The push passes the cap into the post-capping branch: V_max = M_c/h, δ_u where M = 0.8 M_c."""
    ds = run(tmp_path, column("imk", drift=0.08, steps=240))
    assert ds.reached_steps.item() == 240
    v = ds.base_shear.values[0]
    assert v[-1] < 0.8 * v.max()  # the curve descends past 0.8 V_max
    assert ds.max_base_shear.item() == pytest.approx(M_C / HEIGHT, rel=1e-9)
    expected = 0.8 * M_C * HEIGHT ** 2 / (3 * E * I) + (M_Y / K_HINGE + THETA_P + 0.2 * THETA_PC) * HEIGHT
    assert not bool(ds.ultimate_censored.item())
    assert ds.ultimate_displacement.item() == pytest.approx(expected, rel=1e-9)
    assert ds.ultimate_base_shear.item() == pytest.approx(0.8 * M_C / HEIGHT, rel=1e-9)
    assert ds.period_based_ductility.item() == pytest.approx(expected / (M_C / HEIGHT / FLEXIBLE), rel=1e-5)
    again = pushover_properties(ds)  # from the stored curve and modes: what the campaign stored
    for name in PUSHOVER_PROPERTIES:
        np.testing.assert_allclose(again[name].values, ds[name].values, rtol=1e-12)


def test_ultimate_point_between_steps_and_censored():
    """Linear between the bracketing steps; a dip below 0.8 V_max before the peak does not count."""
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, np.nan])
    v = np.array([0.0, 0.5, 1.0, 0.9, 0.7, 0.6, np.nan])
    assert ultimate_point(x, v) == (pytest.approx(3.5), pytest.approx(0.8), False)
    assert ultimate_point(x[:4], v[:4]) == (3.0, 0.9, True)


TWO_MASSES = (1.0e4, 5.0e3)


def two_storey(nodes='["B", "C"]'):
    return f"""
[sections.s]
E = {E}
A = {A}
I = {I}
rho = 1.0
[hinge_laws.p]
law = "elastic-plastic"
yield_moment = {M_Y}
stiffness = {K_HINGE}
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, {HEIGHT}], C = [0.0, {2 * HEIGHT}] }}
members = [
  {{ from = "A", to = "B", section = "s", elements = 1, plastic_hinges = {{ start = "p" }} }},
  {{ from = "B", to = "C", section = "s", elements = 1 }},
]
supports = {{ A = "fixed" }}
masses = {{ B = {TWO_MASSES[0]}, C = {TWO_MASSES[1]} }}
gravity = 0.0
[analysis]
type = "pushover"
formulation = "linear"
control = "C"
target_drift = 0.03
pattern = {{ B = 1.0, C = 2.0 }}
steps = 30
[output]
nodes = {nodes}
"""


def two_storey_by_hand():
    """T1, C0 = φ_r Σmφ/Σmφ² of the cantilever's flexibility with the base spring, and V_max = 3M_y/5h."""
    heights = np.array([HEIGHT, 2 * HEIGHT])
    a, b = np.minimum.outer(heights, heights), np.maximum.outer(heights, heights)
    flexibility = a ** 2 * (3 * b - a) / (6 * E * I) + np.outer(heights, heights) / K_HINGE
    mass = np.diag(TWO_MASSES)
    inverse_omega2, shapes = np.linalg.eig(flexibility @ mass)  # F M φ = φ / ω²
    first = int(np.argmax(inverse_omega2))
    phi = shapes[:, first]
    c0 = phi[1] * (phi @ mass @ np.ones(2)) / (phi @ mass @ phi)
    return 2 * math.pi * math.sqrt(inverse_omega2[first]), c0, 3 * M_Y / (5 * HEIGHT)


@pytest.mark.parametrize("nodes", ['["B", "C"]', '["B"]'])
def test_two_mass_cantilever_c0_and_yield_displacement_by_hand(tmp_path, nodes):
    """P695 eq. 6-7 by hand with the hand mode shape; the roof (C) kept or not (the campaign reads the
    mode on the full mesh; the result's own C0 is what `pushover_properties` falls back to)."""
    ds = run(tmp_path, two_storey(nodes))
    period, c0, v_max = two_storey_by_hand()
    assert ds.c0.item() == pytest.approx(c0, rel=1e-5)
    assert ds.effective_yield_period.item() == pytest.approx(period, rel=1e-5)
    assert ds.max_base_shear.item() == pytest.approx(v_max, rel=1e-9)
    yield_displacement = c0 * v_max / sum(TWO_MASSES) * period ** 2 / (4 * math.pi ** 2)
    assert ds.effective_yield_displacement.item() == pytest.approx(yield_displacement, rel=1e-5)
    assert ds.period_based_ductility.item() == pytest.approx(0.03 * 2 * HEIGHT / yield_displacement, rel=1e-5)
    if nodes == '["B", "C"]':  # by hand from the stored mode shape and participation factor
        phi = ds.mode_shape.sel(variant=0, mode=1, axis="x", node="C").item()
        gamma = ds.participation_factor.sel(variant=0, mode=1, axis="x").item()
        assert phi * gamma == pytest.approx(ds.c0.item(), rel=1e-12)
    again = pushover_properties(ds)
    np.testing.assert_allclose(again.c0.values, ds.c0.values, rtol=1e-12)
    if nodes == '["B"]':
        with pytest.raises(SeisframeError, match="not among the kept nodes"):
            pushover_properties(ds.drop_vars("c0"))


def test_plot_marks_the_yield_and_ultimate_points(tmp_path):
    ds = run(tmp_path, column("imk", drift=0.08, steps=240))
    ax = draw(ds, "pushover", PlotOptions(), "c.nc").axes[0]
    lines = {ln.get_gid(): ln for ln in ax.lines}
    drift = 100 / HEIGHT  # % of roof drift per m
    np.testing.assert_allclose(lines["yield_point"].get_xydata(),
                               [[drift * ds.effective_yield_displacement.item(), ds.max_base_shear.item() / 1e3]],
                               rtol=1e-12)
    np.testing.assert_allclose(lines["ultimate_point"].get_xydata(),
                               [[drift * ds.ultimate_displacement.item(), 0.8 * M_C / HEIGHT / 1e3]], rtol=1e-9)
    labels = ax.get_legend_handles_labels()[1]
    assert any("δ_y,eff" in t for t in labels) and any("0.8 V_max" in t and "μ_T =" in t for t in labels)
    # a result without the stored properties is marked from the properties computed from it
    older = ds.drop_vars(list(PUSHOVER_PROPERTIES))
    ax = draw(older, "pushover", PlotOptions(), "c.nc").axes[0]
    point = [ln for ln in ax.lines if ln.get_gid() == "yield_point"][0]
    np.testing.assert_allclose(point.get_xydata(), lines["yield_point"].get_xydata(), rtol=1e-12)


def test_summary_prints_the_properties(tmp_path):
    ds = run(tmp_path, column("imk", drift=0.08, steps=240, extra="design_base_shear = 2.0e4"))
    done = run_cli("summary", tmp_path / "c.nc")
    assert done.exit_code == 0, done.output
    line = [t for t in done.output.splitlines() if t.strip().startswith("variant 0:")][0]
    for value in ("max_base_shear", "effective_yield_displacement", "ultimate_displacement",
                  "period_based_ductility", "overstrength", "c0"):
        assert f"{ds[value].item():.4g}" in line, value
    assert "at 0.8 V_max: μ_T =" in line


@pytest.mark.parametrize("key", ["code_period = 0.0", "design_base_shear = -1.0"])
def test_bad_property_keys_are_one_line(tmp_path, key):
    path = tmp_path / "c.toml"
    path.write_text(column("elastic-plastic", extra=key))
    with pytest.raises(SeisframeError) as error:
        run_campaign(load_campaign(path), tmp_path / "out.nc")
    assert key.split()[0] in str(error.value) and "\n" not in str(error.value).strip()
