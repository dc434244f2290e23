"""The `ancf` tangent about a loaded state carries the geometric stiffness. Closed form: a simply
supported beam under an axial force P, ω₁²(P) = ω₁²(0)(1 − P/P_E), P_E = π²EI/L² (exact for the
pinned-pinned Euler-Bernoulli beam, whose buckling and vibration modes are the same sine; P > 0 in
compression).

The paper's axial force acts on the chord of each element, so its geometric stiffness is that of a
chain of chords (a string), not the consistent one: the error falls as h². The beam's area is raised
100x at the same mass per length so that the shortening under load (P/EA) stays out of the comparison."""
import numpy as np
import pytest

from seisframe.config import FrameSpec, Section
from seisframe.model import build_model
from seisframe.solvers import equilibrium, natural_modes, tangent_stiffness

SECTION = Section(E=2.05e11, A=0.5, I=5.0e-5, rho=78.5)
LENGTH = 6.0
EULER = np.pi**2 * SECTION.E * SECTION.I / LENGTH**2


def first_frequency(compression, elements=32, formulation="ancf"):
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": (LENGTH, 0.0)},
                      members=[{"from": "A", "to": "B", "section": "s", "elements": elements}],
                      supports={"A": "pinned", "B": "roller"}, loads={"B": (-compression, 0.0)}, gravity=0.0)
    model = build_model(frame, {"s": SECTION})
    u = equilibrium(model, formulation)
    omega, _, _ = natural_modes(model.mass_matrix, tangent_stiffness(model, formulation, u))
    return omega[0]


def frequency_ratio_error(fraction, elements):
    ratio = (first_frequency(fraction * EULER, elements) / first_frequency(0.0, elements)) ** 2
    return ratio - (1.0 - fraction)


@pytest.mark.parametrize("fraction", [-0.6, -0.3, 0.3, 0.9])
def test_axial_load_moves_the_first_frequency_as_the_closed_form(fraction):
    """At 32 elements the chord error is (π/32)²/12 x P/P_E ≈ 8e-4 x |fraction| (measured: 3.9e-4 at
    fraction 0.5); bound 1e-3 x |fraction|."""
    assert abs(frequency_ratio_error(fraction, 32)) < 1e-3 * abs(fraction)


def test_the_geometric_stiffness_converges_as_h_squared():
    elements = np.array([4, 8, 16, 32])
    errors = np.array([abs(frequency_ratio_error(0.5, n)) for n in elements])
    slope = np.polyfit(np.log(1.0 / elements), np.log(errors), 1)[0]
    assert 1.9 < slope < 2.1, (slope, errors)


def test_the_linear_formulation_has_no_geometric_stiffness():
    loaded = first_frequency(0.5 * EULER, 8, "linear")
    assert loaded == pytest.approx(first_frequency(0.0, 8, "linear"), rel=1e-12)
