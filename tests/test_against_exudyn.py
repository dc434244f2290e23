"""seisframe's large-displacement `ancf` dynamics against Exudyn's own planar ANCF cable
(tests/exudyn_reference.py: Gerstmayr's ANCFCable2D, the same nodal coordinates, shape functions and
mass matrix; rigid corners by linear slope constraints, pins by coordinate constraints).

What differs between the two, and so what the tolerances rest on (all measured, 1 s of motion,
tip position error over the arm length L = 0.6 m; Exudyn 1.13.6):
- The strain measures: Exudyn's axial strain is |r'| - 1 at Gauss points and its bending strain the
  material curvature (r' x r'')/|r'|^2; the paper's element uses the chord strain and |r''|. For a
  nearly inextensible beam both describe the same continuum, but they are different finite elements:
  the paper's element controls the slope length only through its bending term. The difference is a
  discretization difference: at a fixed mesh it does not change with dt (E = 1e6 Pa, 6 elements:
  6.0e-4 L at dt = 1e-3, 5e-4 and 2.5e-4), and it vanishes with the mesh like h^2 (6 -> 12 -> 24
  elements: 6.0e-4 -> 1.4e-4 -> 2.5e-5 L). It scales with the bending deflection (~1/E): with the
  paper's section (E = 5e8 Pa) the pendulum is nearly rigid and the two codes agree to 1e-7 L.
- Time integration: both use the trapezoidal rule (Newmark 1/4, 1/2) at the same dt, so the
  time-step error cancels in the difference: halving dt changes each code's tip by 4e-5 .. 1.5e-4 L
  (dt 1e-3 -> 5e-4 -> 2.5e-4), identically in both to 1e-5 L, while their difference stays put.
So: at the paper's stiffness, a tight bound that only the same discrete mechanics can meet; for a
visibly bending beam, a bound by the sum of the two codes' own mesh errors and a check that the
difference converges away under mesh refinement (a physics or assembly bug would not).
"""
import functools
import os
import sys

import numpy as np
import pytest

import exudyn  # noqa: F401  (a reference: missing, it fails the suite)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exudyn_reference as ref  # noqa: E402

from seisframe.config import FrameSpec, Section, load_campaign  # noqa: E402
from seisframe.model import build_model  # noqa: E402
from seisframe.solvers import make_outputs, run_many  # noqa: E402

PENDULUM_TOML = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "configs", "pendulum.toml")
PAPER = dict(E=5.0e8, A=1.0e-4, I=1.0e-8 / 12, rho=10.0)   # paper 4.2: 1 cm x 1 cm, rho = 10 kg/m^3
SOFT = dict(PAPER, E=1.0e6)   # bending visible: mid-node 1.7 % L off the chord; axial strain < 2e-4 (N < 3mg)
DURATION = 1.0
ARM = 0.6

STRAIGHT = {"nodes": {"O": (0.0, 0.0), "T": (0.6, 0.0)}, "members": [("O", "T")]}
L_SHAPE = {"nodes": {"O": (0.0, 0.0), "K": (0.3, 0.0), "T": (0.3, -0.3)}, "members": [("O", "K"), ("K", "T")]}


def _members(frame, elements):
    return [{"from": a, "to": b, "elements": elements} for a, b in frame["members"]]


def seisframe_tip(model, dt, integrator="newmark", hht_alpha=-0.05, tip="T"):
    n = int(round(DURATION / dt))
    result = run_many(model, "ancf", integrator, make_outputs(model, [tip]), np.zeros((1, n + 1)), dt,
                      np.zeros(model.n_coordinates), hht_alpha=hht_alpha, tolerance=1e-10, max_iterations=50)
    assert result["status"][0] == "ok"
    return result["displacement"][0][:, :2] + model.node_position[model.node_names.index(tip)]


@functools.lru_cache(maxsize=None)
def ours(frame_name, section_name, elements, dt, integrator="newmark", hht_alpha=-0.05):
    frame, section = {"straight": STRAIGHT, "L": L_SHAPE}[frame_name], {"paper": PAPER, "soft": SOFT}[section_name]
    spec = FrameSpec(nodes=frame["nodes"],
                     members=[{"from": a, "to": b, "section": "s", "elements": elements} for a, b in frame["members"]],
                     supports={"O": "pinned"}, gravity=9.81)
    return seisframe_tip(build_model(spec, {"s": Section(**section)}), dt, integrator, hht_alpha)


@functools.lru_cache(maxsize=None)
def theirs(frame_name, section_name, elements, dt):
    frame, section = {"straight": STRAIGHT, "L": L_SHAPE}[frame_name], {"paper": PAPER, "soft": SOFT}[section_name]
    out = ref.simulate(frame["nodes"], _members(frame, elements), section, pinned=["O"], record=["T"],
                       dt=dt, duration=DURATION, gravity=9.81, integrator="newmark")
    return out["position"]["T"]


def error(a, b):
    """Largest tip distance over the run, relative to the arm length."""
    return float(np.max(np.linalg.norm(a - b, axis=1)) / ARM)


def test_reference_keeps_constraints_and_starts_at_rest():
    """Sanity of the reference itself: the pinned end stays put, the L keeps its right angle, the tip starts
    at its reference position and the pendulum swings through a large angle."""
    out = ref.simulate(L_SHAPE["nodes"], _members(L_SHAPE, 3), PAPER, pinned=["O"], record=["O", "K", "T"],
                       dt=1e-3, duration=0.5)
    p = out["position"]
    assert np.abs(p["O"]).max() < 1e-12
    np.testing.assert_allclose(p["T"][0], (0.3, -0.3), atol=1e-15)
    ok, kt = p["K"] - p["O"], p["T"] - p["K"]
    cos = np.sum(ok * kt, axis=1) / np.linalg.norm(ok, axis=1) / np.linalg.norm(kt, axis=1)
    assert np.abs(cos).max() < 2e-3   # chords, so only up to the arms' (tiny) bending: measured 5.6e-4
    assert np.min(p["T"][:, 0]) < -0.1   # large motion: the tip passes to the other side of the pin


def test_straight_pendulum_paper_section():
    """Paper section (E = 5e8 Pa), one 0.6 m member, 6 elements, released horizontal. Measured 1.0e-7 L:
    the beam is nearly rigid (bending 3e-5 L), so the element difference (a few % of the bending
    deflection) is ~1e-6 L at most; the bound is that. The time-step error (4e-5 L per halving) would
    not pass it: the two codes take the same discrete steps."""
    assert error(ours("straight", "paper", 6, 5e-4), theirs("straight", "paper", 6, 5e-4)) < 1e-6


def test_l_pendulum_of_the_shipped_config():
    """configs/pendulum.toml (3 + 3 elements, square corner, pinned at O), trapezoidal rule at its dt against
    Exudyn with the corner as slope constraints x'2 = y'1, y'2 = -x'1. Measured 6.0e-7 L; bound 2e-6 L
    on the same reasoning as the straight pendulum (with 3 elements per arm the element difference is
    larger: 4.6e-7 .. 6.9e-7 L for dt = 1e-3 .. 2.5e-4)."""
    campaign = load_campaign(PENDULUM_TOML).campaign
    frame = campaign.frame
    assert {m.start + m.end for m in frame.members} == {"OK", "KT"} and frame.supports == {"O": "pinned"}
    section = campaign.sections["bar"]
    spec = {"nodes": dict(frame.nodes), "members": [(m.start, m.end) for m in frame.members]}
    dt = campaign.analysis.dt
    model = build_model(frame, campaign.sections)
    mine = seisframe_tip(model, dt)
    out = ref.simulate(spec["nodes"], [{"from": m.start, "to": m.end, "elements": m.elements} for m in frame.members],
                       dict(E=section.E, A=section.A, I=section.I, rho=section.rho), pinned=["O"], record=["T"],
                       dt=dt, duration=DURATION, gravity=frame.gravity)
    assert error(mine, out["position"]["T"]) < 2e-6


def test_l_pendulum_config_integrator_against_converged_exudyn():
    """The shipped config as it runs (HHT alpha = -0.1, dt = 5e-4) against Exudyn at dt/4. What is left is
    seisframe's time-step error: measured 1.1e-4 L (trapezoidal at the same dt: 1.2e-4 L; the
    halving differences 1.1e-4, 3.8e-5, 1.1e-5 L from dt = 5e-4 sum to ~1.6e-4 L). Bound 3e-4 L."""
    mine = ours("L", "paper", 3, 5e-4, "hht", -0.1)
    converged = theirs("L", "paper", 3, 1.25e-4)[::4]
    assert error(mine, converged) < 3e-4


@pytest.mark.parametrize("frame_name, coarse, fine, measured", [
    ("straight", 6, 24, (6.0e-4, 2.5e-5)),
    ("L", 3, 12, (1.7e-3, 6.1e-5)),
])
def test_flexible_pendulum_differs_only_by_discretization(frame_name, coarse, fine, measured):
    """Soft section (E = 1e6 Pa): the arms bend visibly. At the coarse mesh the two codes differ by the two
    elements' discretization errors: bounded by the sum of each code's own mesh error (coarse against
    fine), x1.25 for what the fine mesh still misses. Measured coarse/fine differences: see `measured`
    (straight 6.0e-4 / 2.5e-5 L, L-shape 1.7e-3 / 6.1e-5 L); own mesh errors straight 5.7e-4 + 1.7e-4 L,
    L-shape 1.4e-3 + 2.9e-4 L. Refining 4x must shrink the difference by more than 10x (h^2: 16x;
    measured 24x and 27x): a modelling or assembly error would not converge away."""
    dt = 5e-4
    ours_c, ours_f = ours(frame_name, "soft", coarse, dt), ours(frame_name, "soft", fine, dt)
    theirs_c, theirs_f = theirs(frame_name, "soft", coarse, dt), theirs(frame_name, "soft", fine, dt)
    at_coarse, at_fine = error(ours_c, theirs_c), error(ours_f, theirs_f)
    assert at_coarse < 1.25 * (error(ours_c, ours_f) + error(theirs_c, theirs_f))
    assert at_fine < at_coarse / 10
    assert at_coarse < 2 * measured[0] and at_fine < 2 * measured[1]
