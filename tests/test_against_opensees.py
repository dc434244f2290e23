"""seisframe's `linear` formulation against OpenSeesPy elasticBeamColumn frames (tests/opensees_reference.py):
natural frequencies of frames with corners, three members at a node and hinges, and a linear transient
under a real record."""
import os
import sys

import numpy as np
import pytest

import openseespy.opensees  # noqa: F401  (a reference: missing, it fails the suite; it needs libblas3, liblapack3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opensees_reference as ref  # noqa: E402

from seisframe.config import FrameSpec, Section  # noqa: E402
from seisframe.model import build_model  # noqa: E402
from seisframe.records import read_record  # noqa: E402
from seisframe.solvers import make_outputs, natural_modes, rayleigh_coefficients, run_many  # noqa: E402

STEEL = dict(E=2.05e11, A=5e-3, I=5e-5, rho=7850.0)
# EA x 100 at the same rho*A (same mass, same bending): suppresses everything axial, so what is left to
# compare is the frame assembly itself: corners, joints of three members, hinges, lumped masses
# (test_frames_match_opensees_with_axial_effects_suppressed).
BENDING = dict(E=2.05e11, A=0.5, I=5e-5, rho=78.5)
RECORD = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "data", "records", "peer-classic",
                      "RSN6_IMPVALL.I_I-ELC180-hor1.AT2")


def _rad(deg):
    return np.radians(deg)


FRAMES = {
    # FORMATS.md portal
    "portal": dict(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
                   members=[("A", "B"), ("B", "C"), ("C", "D")], supports={"A": "fixed", "D": "pinned"},
                   masses={"B": 500.0}),
    # a 120° corner between a clamped column and an arm
    "corner-120": dict(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0),
                              "C": (2.5 * np.sin(_rad(120)), 3.0 - 2.5 * np.cos(_rad(120)))},
                       members=[("A", "B"), ("B", "C")], supports={"A": "fixed"}),
    # three members at B: a clamped column and two free arms, one rising at 20°
    "tee": dict(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "D": (-2.0, 3.0),
                       "E": (2.5 * np.cos(_rad(20)), 3.0 + 2.5 * np.sin(_rad(20)))},
                members=[("A", "B"), ("B", "D"), ("B", "E")], supports={"A": "fixed"}),
    # three members at B at 120° from each other, to two clamps and a pin, one member pointing into B
    "wye": dict(nodes={"B": (0.0, 0.0), "S0": (0.0, -3.0),
                       "S1": (2.0 * np.cos(_rad(30)), 2.0 * np.sin(_rad(30))),
                       "S2": (2.5 * np.cos(_rad(150)), 2.5 * np.sin(_rad(150)))},
                members=[("B", "S0"), ("S1", "B"), ("B", "S2")],
                supports={"S0": "fixed", "S1": "pinned", "S2": "fixed"}),
    # clamped portal with the beam pinned to both columns
    "hinged-portal": dict(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
                          members=[("A", "B"), ("B", "C"), ("C", "D")], supports={"A": "fixed", "D": "fixed"},
                          hinges=["B", "C"], masses={"B": 500.0}),
}


def seisframe_model(spec, elements, section):
    fs = FrameSpec(nodes=spec["nodes"],
                   members=[{"from": a, "to": b, "section": "s", "elements": elements} for a, b in spec["members"]],
                   supports=spec["supports"], hinges=spec.get("hinges", []), masses=spec.get("masses", {}),
                   gravity=0.0)
    return build_model(fs, {"s": Section(**section)})


def opensees_frame(spec, elements, section):
    return {"nodes": spec["nodes"],
            "members": [{"from": a, "to": b, **section, "elements": elements} for a, b in spec["members"]],
            "supports": spec["supports"], "hinges": spec.get("hinges", []), "masses": spec.get("masses", {})}


def frequency_ratio(name, elements, section, n_modes=4):
    spec = FRAMES[name]
    model = seisframe_model(spec, elements, section)
    omega, _, rigid = natural_modes(model.mass_matrix, model.stiffness)
    assert rigid == 0
    ours = omega[:n_modes] / (2 * np.pi)
    theirs = ref.frequencies(opensees_frame(spec, elements, section), n_modes)
    return ours / theirs - 1


def test_design_portal_first_four_frequencies():
    """DESIGN §2: a fixed-fixed steel portal with 4 elements a member (no lumped mass): the first four
    frequencies within 0.05 % of OpenSees."""
    spec = dict(FRAMES["portal"], supports={"A": "fixed", "D": "fixed"}, masses={})
    model = seisframe_model(spec, 4, STEEL)
    omega, _, _ = natural_modes(model.mass_matrix, model.stiffness)
    theirs = ref.frequencies(opensees_frame(spec, 4, STEEL), 4)
    error = omega[:4] / (2 * np.pi) / theirs - 1
    assert np.all(np.abs(error) < 5e-4), error


def test_formats_portal_sway_modes():
    """The FORMATS.md portal (500 kg at B, D pinned), 4 elements a member: its first three modes, which
    bend the members, within 0.05 %. (Mode 4 bounces the mass on the column's axial stiffness: see
    test_steel_frames_are_stiffer_only_through_shared_joint_slopes.)"""
    error = frequency_ratio("portal", 4, STEEL, n_modes=3)
    assert np.all(np.abs(error) < 5e-4), error


@pytest.mark.parametrize("name", list(FRAMES))
def test_frames_match_opensees_with_axial_effects_suppressed(name):
    """The BENDING section (EA x 100, same mass and EI), 16 elements a member: what is left is the frame
    assembly itself (corners at any angle, three members at a joint, hinges, lumped masses, supports),
    and the first six frequencies of both codes agree both ways. Measured at 16 elements: |error| at
    most 1.3e-6 (wye mode 6; portal 3.3e-7, corner-120 4.7e-7, tee 7.7e-7, hinged portal 2.8e-8),
    the joint effect of the steel frames being scaled down with r/L. Bound 3e-6: an over-stiff or
    over-soft assembly (a wrong joint rotation, a lost hinge, a misplaced mass) moves these modes by
    1e-4 or more."""
    error = frequency_ratio(name, 16, BENDING, n_modes=6)
    assert np.all(np.abs(error) < 3e-6), error


@pytest.mark.parametrize("name", list(FRAMES))
def test_steel_frames_are_stiffer_only_through_shared_joint_slopes(name):
    """The real steel section, 16 elements a member, both codes mesh-converged (OpenSees moves < 1.2e-4
    from 8 to 16 elements on these modes; seisframe's bending part is the same Hermite beam).

    At a rigid joint the paper's members share one slope vector (eq. 30-32), its length included, so
    the axial strain is continuous through the joint: a constraint a standard beam model does not
    have. By Rayleigh's theorem of constraint it can only raise frequencies; so every seisframe
    frequency is at or above OpenSees' (slack 2e-5: both models converged to ~1e-5), and where no two
    members share a slope (the hinged portal: every member meets the others through a hinge) the two
    codes agree within 2e-5. Measured size of the joint effect on these frames at 16 elements: at most
    5.50e-3 (portal mode 4, the mass bouncing on the column), 3.0e-3 on the wye, 2.1e-3 on the tee,
    5.8e-4 on the 120° corner; bound 6e-3 above. (With the effect suppressed the agreement is two-sided
    to 3e-6: test_frames_match_opensees_with_axial_effects_suppressed.)"""
    error = frequency_ratio(name, 16, STEEL, n_modes=6)
    assert np.all(error > -2e-5), error
    assert np.all(error < 6e-3), error
    if name == "hinged-portal":
        assert np.all(np.abs(error) < 2e-5), error


def test_portal_linear_transient_el_centro():
    """FORMATS portal, El Centro 1940 (180), first 10 s, 2 % Rayleigh damping at modes 1-2, average-
    acceleration Newmark in both codes at the record's step.

    Node B x is mode 1 (10.97 Hz) almost alone; the codes' mode-1 frequencies differ by 8e-6 and a damped
    oscillator remembers ~1/(2πζ) cycles, so the phase drift is ~(Δf/f)/ζ = 4e-4 of the amplitude. The
    other differences are smaller still: the axial mass (OpenSees linear, ANCF cubic) shifts M ι and the
    higher modes only slightly, and OpenSees damps with β K (axial included) where seisframe takes β K_b
    (paper eq. 18), which touches only the axial modes that a horizontal excitation barely drives. Both
    start at rest with ag[0] = 0. Bound: 1e-3 of the peak (max difference) and of the RMS."""
    record = read_record(RECORD)
    dt = record.dt
    n_steps = int(round(10.0 / dt))
    ag = np.array(record.acceleration[:n_steps + 1], dtype=float)
    ag[0] = 0.0

    spec = FRAMES["portal"]
    model = seisframe_model(spec, 4, STEEL)
    omega, _, rigid = natural_modes(model.mass_matrix, model.stiffness)
    alpha, beta = rayleigh_coefficients(omega[rigid:], 0.02, [1, 2])
    result = run_many(model, "linear", "newmark", make_outputs(model, ["B"]), ag[None, :], dt,
                      np.zeros(model.n_coordinates), alpha=alpha, beta=beta, quantities=("displacement",))
    assert result["status"][0] == "ok"
    ours = result["displacement"][0, :, 0]

    theirs = ref.linear_ground_motion(opensees_frame(spec, 4, STEEL), ag, dt, n_steps, alpha=alpha, beta=beta,
                                      record_nodes=("B",))["displacement"]["B"][:, 0]
    assert ours.shape == theirs.shape
    peak = np.abs(theirs).max()
    assert peak > 5e-4  # a real response (1.3 mm), not two zeros
    difference = ours - theirs
    assert abs(np.abs(ours).max() / peak - 1) < 1e-3
    assert np.abs(difference).max() < 1e-3 * peak
    assert np.sqrt(np.mean(difference**2)) < 1e-3 * np.sqrt(np.mean(theirs**2))
