"""configs/moment_frame_hinges.py: the IMK hinges of configs/moment-frame-collapse.toml.

Its numbers against the published regressions evaluated by hand (Lignos & Krawinkler 2011 for the
W21x44 beam, Lignos et al. 2019 for the W10x33 columns of the first storey), its Ibarra-Krawinkler
spring against the member backbone it stands for (the spring, driven through seisframe's IMK kernel,
in series with the elastic member: the published rotations come back), and the campaign file against
what the script prints."""
import importlib.util
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from seisframe.hinges import HingeLaw
from seisframe.hinges._kernels import STATE, hinge_history

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "configs" / "moment_frame_hinges.py"
CONFIG = ROOT / "configs" / "moment-frame-collapse.toml"


@pytest.fixture(scope="module")
def script():
    spec = importlib.util.spec_from_file_location("moment_frame_hinges", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Hand evaluations (four-figure logarithms, so rel 2e-3), inputs from the AISC Shapes Database:
# W21x44: h/tw = 53.6, bf/2tf = 7.22, d = 20.7 in = 525.8 mm < 533 mm (the d < 21 in equations),
# L = 3.0 m (half the 6 m bay) so L/d = 5.706, Fy = 1.1 x 345 = 379.5 MPa so Fy/355 = 1.0690:
#   theta_p  = 0.0865 x 53.6^-0.365 x 7.22^-0.140 x 5.706^0.340 x 0.9865^-0.721 x 1.069^-0.230
#            = 0.0865 x 0.2338 x 0.7582 x 1.8079 x 1.0099 x 0.9848 = 0.02757 rad
#   theta_pc = 5.63 x 0.10546 x 0.20565 x 1.0038 x 0.9717 = 0.1191 rad
#   Lambda   = 495 x 0.004820 x 0.3084 x 0.9763 = 0.7183
#   M_y = 1.17 x Zx Fy = 1.17 x (95.4 x 16.387e-6 m^3) x 379.5e6 Pa = 694.2 kN m
BEAM = dict(theta_p=0.02757, theta_pc=0.1191, deterioration=0.7183, yield_moment=694.2e3, capping=1.11,
            residual=0.4, theta_u=0.2)
# W10x33, storey 1: P = 3 x (30 t x 9.81 + half a beam, 1.94 kN) + the column line, 5.06 kN = 893.8 kN;
# P_y = 9.71 in^2 x 379.5 MPa = 2377 kN, P/P_y = 0.3760 (> 0.2, > 0.35); h/tw = 27.1, Lb/ry =
# 3500 / 49.28 = 71.03:
#   theta_p  = 294 x 27.1^-1.7 x 71.03^-0.7 x 0.624^1.6 = 294 x 0.003664 x 0.05058 x 0.4702 = 0.02562 rad
#   theta_pc = 90 x 0.07141 x 0.03303 x 0.3076 = 0.0653 rad
#   Lambda   = 268000 x 27.1^-2.30 x 71.03^-1.30 x 0.624^1.19 = 268000 x 5.06e-4 x 3.92e-3 x 0.5705 = 0.303
#   M_y*     = 1.15 x 9/8 x 0.624 x (38.8 x 16.387e-6 x 379.5e6) = 1.2938 x 0.624 x 241.3 kN m = 194.8 kN m
#   M_max/M_y* = 12.5 x 27.1^-0.2 x 71.03^-0.4 x 0.624^0.4 = 0.97, so 1.0 (the lower bound)
#   M_r/M_y* = 0.5 - 0.4 x 0.376 = 0.3496
COLUMN = dict(theta_p=0.02562, theta_pc=0.0653, deterioration=0.303, yield_moment=194.8e3, capping=1.0,
              residual=0.3496, theta_u=0.15)


def test_the_beam_backbone_is_lignos_krawinkler_s_by_hand(script):
    backbone = script.lignos_krawinkler_2011("W21X44", 3.0, 3.0)
    for key, value in BEAM.items():
        assert backbone[key] == pytest.approx(value, rel=2e-3), key


def test_the_first_storey_column_backbone_is_lignos_2019_s_by_hand(script):
    assert script.axial_load_ratios()[0] == pytest.approx(0.3760, abs=2e-4)
    backbone = script.lignos_2019_column("W10X33", 3.5, script.axial_load_ratios()[0])
    for key, value in COLUMN.items():
        assert backbone[key] == pytest.approx(value, rel=3e-3), key


def test_the_deeper_beam_equations_are_taken_from_21_inches(script, monkeypatch):
    """A section 21 in deep or more takes the d >= 21 in set (0.318 ...), which reads L_b/r_y."""
    deep = dict(script.SHAPES["W21X44"], d=21.0)
    monkeypatch.setitem(script.SHAPES, "W21X44", deep)
    near = script.lignos_krawinkler_2011("W21X44", 3.0, 3.0)
    far = script.lignos_krawinkler_2011("W21X44", 3.0, 6.0)
    assert near["theta_p"] == pytest.approx(far["theta_p"] * 2.0 ** 0.0230)  # (Lb/ry)^-0.0230
    h_tw, bf_2tf, d, fy = 53.6, 7.22, 21.0 * 25.4, 379.5
    lam = 536 * h_tw ** -1.26 * bf_2tf ** -0.525 * (3000 / (1.26 * 25.4)) ** -0.130 * (fy / 355) ** -0.291
    assert near["deterioration"] == pytest.approx(lam)
    assert near["theta_pc"] == pytest.approx(7.50 * h_tw ** -0.610 * bf_2tf ** -0.710 * (3000 / 32.004) ** -0.110
                                             * (d / 533) ** -0.161 * (fy / 355) ** -0.320)


def _series(law, member, rotations):
    """The member end's rotation and moment: seisframe's IMK spring driven through `rotations` in series
    with the elastic member of end stiffness `member` (the member's rotation M / member added)."""
    moments, tangents = np.zeros_like(rotations), np.zeros_like(rotations)
    code, parameters = law.code, law.parameters()
    hinge_history(code, parameters, rotations, moments, tangents, np.zeros(STATE), np.zeros(STATE))
    return rotations + moments / member, moments


@pytest.mark.parametrize("name", ["column-1", "column-3", "beam"])
def test_the_spring_and_its_member_in_series_are_the_published_backbone(script, name):
    """Ibarra & Krawinkler's n = 10 spring with the member's I x 1.1: in series, the elastic stiffness is
    the member's own 6EI/L, the capping point is at theta_y + theta_p of the published backbone (theta_y
    = M_y / (6EI/L)), and the moment reaches zero theta_pc after it, along -M_c / theta_pc."""
    keys, backbone, _ = script.hinge_laws()[name]
    shape, length = ("W21X44", script.BAY) if name == "beam" else ("W10X33", script.STOREY)
    inertia = script.SHAPES[shape]["Ix"] * script.INCH ** 4
    own = 6 * script.E * inertia / length  # the bare member's 6EI/L
    member = 6 * script.E * script.modified_inertia(shape) / length
    assert 1 / (1 / member + 1 / keys["stiffness"]) == pytest.approx(own, rel=1e-12)
    law = HingeLaw(**keys)
    spring = np.linspace(0.0, 0.4, 400_001)  # rad, monotonic
    theta, moment = _series(law, member, spring)
    my, mc = backbone["yield_moment"], backbone["capping"] * backbone["yield_moment"]
    cap = theta[np.argmax(moment)] if backbone["capping"] > 1 else None
    theta_y = my / own
    if cap is not None:
        assert cap == pytest.approx(theta_y + backbone["theta_p"], rel=1e-4)
    # on the post-capping branch, above the residual: the assembly's slope is -M_c / theta_pc
    falling = (theta > theta_y + backbone["theta_p"] + 1e-3) & (moment > 1.05 * backbone["residual"] * my) & \
              (spring < keys["theta_u"])
    slope = np.polyfit(theta[falling], moment[falling], 1)[0]
    assert slope == pytest.approx(-mc / backbone["theta_pc"], rel=1e-4)


def test_the_beams_cannot_yield_before_their_columns(script):
    """The reason the beams have no hinges: at each joint the columns' capping moments sum below a
    beam's yield moment (joint equilibrium: the beam's end moment is the columns' sum)."""
    laws = script.hinge_laws()
    capped = {k: v[1]["capping"] * v[1]["yield_moment"] for k, v in laws.items() if k.startswith("column")}
    beam = laws["beam"][1]["yield_moment"]
    joints = [capped["column-1"] + capped["column-2"], capped["column-2"] + capped["column-3"], capped["column-3"]]
    assert max(joints) < beam
    assert f"{round(beam / 1e3)} kN m" in CONFIG.read_text()
    for joint in joints:
        assert f"{round(joint / 1e3)}" in CONFIG.read_text()


def test_the_campaign_file_holds_what_the_script_prints(script):
    printed = subprocess.run([sys.executable, str(SCRIPT)], capture_output=True, text=True, check=True).stdout
    blocks = tomllib.loads(printed)
    config = tomllib.loads(CONFIG.read_text())
    assert config["hinge_laws"] == blocks["hinge_laws"]
    assert config["sections"]["column"] == blocks["sections"]["column"]
    for name, (keys, _, _) in script.hinge_laws().items():  # and what it prints is what it computes
        for key, value in keys.items():
            printed_value = blocks["hinge_laws"][name][key]
            assert printed_value == (value if isinstance(value, str) else pytest.approx(value, rel=1e-5)), key


def test_the_campaign_file_is_the_script_s_frame(script):
    """The sections, masses and geometry the hinges were computed for are the campaign file's; every
    column end has its storey's law, the beams none."""
    config = tomllib.loads(CONFIG.read_text())
    frame, sections = config["frame"], config["sections"]
    w21 = script.SHAPES["W21X44"]
    assert sections["beam"]["A"] == pytest.approx(w21["A"] * script.INCH ** 2, rel=2e-3)
    assert sections["beam"]["I"] == pytest.approx(w21["Ix"] * script.INCH ** 4, rel=2e-3)
    assert sections["column"]["E"] == script.E and sections["beam"]["E"] == script.E
    assert frame["gravity"] == script.GRAVITY
    assert set(frame["masses"].values()) == {script.FLOOR_MASS / 2}
    for member in frame["members"]:
        (xa, ya), (xb, yb) = frame["nodes"][member["from"]], frame["nodes"][member["to"]]
        if member["section"] == "column":
            assert xa == xb and yb - ya == script.STOREY
            storey = round(yb / script.STOREY)
            law = f"column-{storey}"
            assert member["plastic_hinges"] == {"start": law, "end": law}
        elif member["section"] == "beam":
            assert ya == yb and xb - xa == script.BAY and "plastic_hinges" not in member
    loads = [fy for _, fy in frame["loads"].values()]
    assert loads == [-1.2e6] * 3 and set(frame["loads"]) <= set(frame["hinges"])  # on the leaning column alone
    assert math.isclose(config["scale"]["ida"]["period"], 1.70)
