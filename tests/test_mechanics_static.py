"""Mechanics of the paper's element and of the frame assembly, against references no project code wrote:
Gauss quadrature of the shape functions, Euler-Bernoulli closed forms, the textbook Hermite beam, the
elastica (integrated here), the unit-load method, the lever rule."""
import functools
import textwrap
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from seisframe import SeisframeError
from seisframe.campaign import prepare_variant
from seisframe.config import FrameSpec, Section, load_campaign
from seisframe.model import build_model
from seisframe.model._element import (element_bending_stiffness, element_gravity_load, element_mass_matrix,
                                      shape_functions)
from seisframe.model._frame import axial_tangent
from seisframe.solvers import equilibrium, natural_modes

from campaigns import run_dataset

STEEL = dict(E=2.05e11, A=5e-3, I=5e-5, rho=7850.0)  # the FORMATS.md section


def frame(nodes, members, supports, *, elements=4, loads=None, hinges=(), masses=None, gravity=0.0, **section):
    """A model of straight members (pairs of node names), all of one section."""
    spec = FrameSpec(nodes=nodes, members=[{"from": a, "to": b, "section": "s", "elements": elements}
                                           for a, b in members],
                     supports=supports, loads=loads or {}, hinges=list(hinges), masses=masses or {},
                     gravity=gravity)
    return build_model(spec, {"s": Section(**{**STEEL, **section})})


def node_displacement(model, u, name):
    ix, iy = model.node_index[model.node_names.index(name)]
    return np.array([u[ix] if ix >= 0 else 0.0, u[iy] if iy >= 0 else 0.0])


# ----------------------------------------------------------------------------------- element matrices

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(4)  # exact to degree 7: SᵀS is degree 6
XI, WEIGHT = (GAUSS_X + 1) / 2, GAUSS_W / 2


def shape_matrix(xi, length, derivative=0):
    """The 2x8 S (or d²S/dx²) of paper eq. 3 at xi, from `shape_functions`; the second derivative by a
    central difference, which is exact (to rounding) for cubics."""
    if derivative == 0:
        n = shape_functions(xi, length)
    else:
        h = 1e-2
        n = (shape_functions(xi + h, length) - 2 * shape_functions(xi, length)
             + shape_functions(xi - h, length)) / (h * length) ** 2
    s = np.zeros((2, 8))
    s[0, 0::2] = n
    s[1, 1::2] = n
    return s


@pytest.mark.parametrize("length", [0.37, 2.0])
def test_mass_matrix_total_mass_and_quadrature(length):
    rho, area = 7850.0, 5e-3
    m = element_mass_matrix(rho, area, length)
    for axis in (0, 1):  # rigid translation along x, then y
        iota = np.zeros(8)
        iota[[axis, 4 + axis]] = 1.0
        assert iota @ m @ iota == pytest.approx(rho * area * length, rel=1e-13)
    quad = sum(w * rho * area * length * shape_matrix(x, length).T @ shape_matrix(x, length)
               for x, w in zip(XI, WEIGHT))
    np.testing.assert_allclose(m, quad, rtol=0, atol=1e-12 * np.abs(m).max())


@pytest.mark.parametrize("length", [0.37, 2.0])
def test_bending_stiffness_is_the_quadrature_of_curvature(length):
    young, inertia = 2.05e11, 5e-5
    k = element_bending_stiffness(young, inertia, length)
    quad = sum(w * young * inertia * length * shape_matrix(x, length, 2).T @ shape_matrix(x, length, 2)
               for x, w in zip(XI, WEIGHT))
    # the difference quotient loses ~eps/h² = 2e-12 of the largest entry
    np.testing.assert_allclose(k, quad, rtol=0, atol=1e-9 * np.abs(k).max())


@pytest.mark.parametrize("angle", [0.0, 0.7, np.pi / 2, 2.5])
def test_bending_stiffness_annihilates_rigid_translation_and_straight_state(angle):
    length = 0.8
    k = element_bending_stiffness(2.05e11, 5e-5, length)
    c, s = np.cos(angle), np.sin(angle)
    straight = np.array([0.3, -1.1, c, s, 0.3 + length * c, -1.1 + length * s, c, s])  # r'' = 0
    scale = np.abs(k).max() * np.abs(straight).max()
    for e in (straight, np.array([1.0, 0, 0, 0, 1.0, 0, 0, 0]), np.array([0, 1.0, 0, 0, 0, 1.0, 0, 0])):
        assert np.abs(k @ e).max() < 1e-13 * scale


@pytest.mark.parametrize("length", [0.37, 2.0])
def test_gravity_load_is_the_quadrature_of_weight(length):
    rho, area, g = 7850.0, 5e-3, 9.81
    quad = sum(w * length * shape_matrix(x, length).T @ np.array([0.0, -rho * area * g]) for x, w in zip(XI, WEIGHT))
    np.testing.assert_allclose(element_gravity_load(rho, area, length, g), quad, rtol=0,
                               atol=1e-13 * rho * area * g * length)


def test_axial_tangent_is_the_derivative_of_the_chord_force():
    """DESIGN §2: F = (EA ε / l_d)·[−d, +d], ε = (l_d − l)/l; its derivative on r_B is the 2x2 tangent."""
    ea, length = 1.0e9, 0.5
    chord = np.array([0.43, 0.31])  # stretched and rotated: the geometric term is nonzero

    def force(d):
        ld = np.hypot(*d)
        return ea * (ld - length) / length / ld * d

    h = 1e-7
    fd = np.column_stack([(force(chord + h * e) - force(chord - h * e)) / (2 * h) for e in np.eye(2)])
    np.testing.assert_allclose(axial_tangent(chord, ea, length), fd, rtol=1e-7)


# ------------------------------------------------------------------- cantilever natural frequencies

L_CANT = 2.0
BETA_L = np.array([brentq(lambda b: np.cos(b) * np.cosh(b) + 1, a, a + 1) for a in (1.5, 4.5, 7.5, 10.5)])
EB_OMEGA = BETA_L**2 / L_CANT**2 * np.sqrt(STEEL["E"] * STEEL["I"] / (STEEL["rho"] * STEEL["A"]))


def cantilever(elements, tip_load=(0.0, 0.0), **section):
    return frame({"A": (0.0, 0.0), "B": (L_CANT, 0.0)}, [("A", "B")], {"A": "fixed"},
                 elements=elements, loads={"B": tip_load}, **section)


def bending_omegas(model, modes=4):
    """The computed ω nearest each of the first `modes` Euler-Bernoulli ω, after checking that each is a transverse (y) mode of
    the horizontal cantilever and not a slope-stretch or axial one."""
    omega, shapes, rigid = natural_modes(model.mass_matrix, model.stiffness)
    assert rigid == 0
    y = model.free % 2 == 1  # coordinates come in (x, y) pairs: odd full index = y position or y slope
    out = []
    for target in EB_OMEGA[:modes]:
        k = int(np.argmin(np.abs(omega - target)))
        phi = shapes[:, k]
        m_phi = model.mass_matrix @ phi
        assert phi[y] @ m_phi[y] > 0.999 * (phi @ m_phi), f"mode {k} picked for {target:.1f} rad/s is no bending mode"
        out.append(omega[k])
    return np.array(out)


def hermite_cantilever_omegas(elements):
    """The textbook cubic-Hermite beam (transverse w, θ; consistent mass 156/22l/54/13l over 420)."""
    E, A, I, rho = STEEL["E"], STEEL["A"], STEEL["I"], STEEL["rho"]
    l = L_CANT / elements
    k = E * I / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l * l, -6 * l, 2 * l * l],
                                 [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l * l, -6 * l, 4 * l * l]])
    m = rho * A * l / 420 * np.array([[156, 22 * l, 54, -13 * l], [22 * l, 4 * l * l, 13 * l, -3 * l * l],
                                      [54, 13 * l, 156, -22 * l], [-13 * l, -3 * l * l, -22 * l, 4 * l * l]])
    K, M = np.zeros((2 * elements + 2,) * 2), np.zeros((2 * elements + 2,) * 2)
    for e in range(elements):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += m
    return np.sqrt(scipy.linalg.eigh(K[2:, 2:], M[2:, 2:], eigvals_only=True)[:4])


# DESIGN §2: "8 elements: first three within 0.06 %, the fourth 0.2 %; 16 elements: all four within 0.02 %".
# DESIGN quotes one significant figure. The cubic-Hermite consistent-mass values (any code: see the
# textbook comparison below) are 0.0002, 0.008, 0.061, 0.224 % at 8 elements, so the bounds are those
# figures read at their precision: 0.065 % and 0.25 %.
@pytest.mark.parametrize("elements, tolerance", [
    (8, [6.5e-4, 6.5e-4, 6.5e-4, 2.5e-3]),
    (16, [2e-4, 2e-4, 2e-4, 2e-4]),
])
def test_cantilever_bending_frequencies(elements, tolerance):
    omega = bending_omegas(cantilever(elements))
    error = np.abs(omega / EB_OMEGA - 1)
    assert np.all(error < tolerance), error
    # On a straight member the ANCF bending part is the Hermite beam: the same numbers to rounding.
    np.testing.assert_allclose(omega, hermite_cantilever_omegas(elements), rtol=1e-9)


def test_cantilever_first_frequency_converges_at_rate_four():
    """Hermite cubic (k = 3) for a 4th-order operator (m = 2): eigenvalue error ~ h^(2(k+1-m)) = h^4
    (Strang & Fix), and ω shares the rate."""
    elements = np.array([2, 4, 8])
    error = np.array([bending_omegas(cantilever(n), modes=1)[0] / EB_OMEGA[0] - 1 for n in elements])
    assert np.all(error > 0)  # consistent mass, conforming: from above
    slope = np.polyfit(np.log(L_CANT / elements), np.log(error), 1)[0]
    assert 3.5 < slope < 4.5, slope


# --------------------------------------------------------------------------- static cantilever

@functools.lru_cache
def elastica_tip(alpha):
    """Tip displacement (u_x/L, u_y/L) of the inextensible elastica, cantilever under a tip load with
    PL²/EI = alpha down: θ'' = alpha cos θ, θ(0) = 0, θ'(1) = 0, by shooting."""
    def rhs(_, y):
        theta, kappa, _x, _y = y
        return [kappa, alpha * np.cos(theta), np.cos(theta), np.sin(theta)]

    def end(kappa0):
        return solve_ivp(rhs, (0.0, 1.0), [0.0, kappa0, 0.0, 0.0], rtol=1e-12, atol=1e-14).y[:, -1]

    kappa0 = brentq(lambda k: end(k)[1], -alpha, 0.0, xtol=1e-14)
    _, _, x, y = end(kappa0)
    return x - 1.0, y


# A slender 1 cm square bar, L = 1 m: the elastica is inextensible, and the axial strain here
# (alpha·I/(A L²) = 2.5e-5) and the slope-stretch effects (r/L = 3e-3 times that) are far below 0.1 %.
SLENDER = dict(A=1e-4, I=1e-8 / 12)


def slender_tip(elements, alpha, formulation="ancf"):
    E, I = STEEL["E"], SLENDER["I"]
    spec = FrameSpec(nodes={"A": (0.0, 0.0), "B": (1.0, 0.0)},
                     members=[{"from": "A", "to": "B", "section": "s", "elements": elements}],
                     supports={"A": "fixed"}, loads={"B": (0.0, -alpha * E * I)}, gravity=0.0)
    model = build_model(spec, {"s": Section(**{**STEEL, **SLENDER})})
    return node_displacement(model, equilibrium(model, formulation), "B")


def test_elastica_reference_is_the_tabulated_one():
    """Mattiasson (1981) tabulates PL²/EI = 3: u_y/L = −0.60325, u_x/L = −0.25442 (DESIGN §2 rounds to
    −0.6036, −0.2543, each 0.05 % off). Guards the shooting above."""
    ux, uy = elastica_tip(3.0)
    assert ux == pytest.approx(-0.25442, abs=1e-5)
    assert uy == pytest.approx(-0.60325, abs=1e-5)


def test_elastica_large_deflection():
    """DESIGN §2: 16 elements reach the elastica to 0.1 %. The paper's element measures strain on the
    chord (eq. 8), which is shorter than the arc by (lκ)²/24: an O(h²) error, 0.2 % in u_x at 16
    elements here (u_y 0.05 %). So: u_y at 16 elements, both at 32 (Richardson: 0.05 %), within 0.1 %."""
    ref = np.array(elastica_tip(3.0))
    assert abs(slender_tip(16, 3.0)[1] / ref[1] - 1) < 1e-3
    np.testing.assert_allclose(slender_tip(32, 3.0), ref, rtol=1e-3)


def test_elastica_convergence_rate_is_two():
    """The chord-versus-arc error above is O((l κ)²): slope 2 of log error vs log h."""
    ref = np.array(elastica_tip(3.0))
    elements = np.array([8, 16, 32])
    error = np.array([np.linalg.norm(slender_tip(n, 3.0) - ref) for n in elements])
    slope = np.polyfit(np.log(1.0 / elements), np.log(error), 1)[0]
    assert 1.8 < slope < 2.2, (slope, error)


@pytest.mark.parametrize("elements", [1, 4, 16])
def test_linear_cantilever_tip_deflection_is_exact(elements):
    """Hermite cubics hold the exact cubic deflection of a tip-loaded cantilever: PL³/3EI to rounding."""
    P = 1.0e4
    model = cantilever(elements, (0.0, -P))
    u = node_displacement(model, equilibrium(model, "linear"), "B")
    assert u[1] == pytest.approx(-P * L_CANT**3 / (3 * STEEL["E"] * STEEL["I"]), rel=1e-9)
    assert abs(u[0]) < 1e-12


def test_ancf_matches_linear_for_a_tiny_load():
    """PL²/EI = 3e-4: the geometric nonlinearity is O(alpha²) relative (1e-7), the end shortening
    u_x ≈ −(3/5) u_y²/L (from ½∫ w′² dx): the two agree to 1e-6."""
    alpha = 3e-4
    lin, anc = slender_tip(8, alpha, "linear"), slender_tip(8, alpha, "ancf")
    assert anc[1] == pytest.approx(lin[1], rel=1e-6)
    assert lin[1] == pytest.approx(-alpha / 3, rel=1e-9)
    assert anc[0] == pytest.approx(-0.6 * anc[1] ** 2, rel=1e-2)  # the shortening the linear one lacks


def test_axial_tip_load_on_a_cantilever():
    """u = PL/EA: the linear field is exact in any element, whatever the mesh.

    It guards what a `fixed` support clamps: the slope's direction, not its length. Clamping the whole
    slope vector, its length too, would hold the axial strain to 0 at the support, and ∫|r''|² would
    then penalise the axial strain gradient: the bar would come out stiff by r/L (r = √(I/A)), 5 % here,
    growing with refinement (0.7 % at 1 element, 5 % at 64)."""
    P = 1.0e4
    for elements in (1, 4, 16):
        model = cantilever(elements, (P, 0.0))
        u = node_displacement(model, equilibrium(model, "linear"), "B")
        assert u[0] == pytest.approx(P * L_CANT / (STEEL["E"] * STEEL["A"]), rel=1e-9), elements


# ----------------------------------------------------------------------------------------- corners

def unit_load_flexibility(tree, positions, E, A, I):
    """Flexibility {(j, k): 2x2} between the loaded nodes of a cantilever tree by the unit-load method
    (Castigliano), bending and axial: δ_j = Σ_members ∫ (M m_j / EI + N n_j / EA) ds.

    tree: members (start, end), start nearer the clamp. The internal force at a section is the resultant
    of the loads beyond it; M is linear along a member, so Simpson's rule is exact for M·m."""
    children = {}
    for a, b in tree:
        children.setdefault(a, []).append(b)

    def beyond(node):
        out = [node]
        for c in children.get(node, []):
            out += beyond(c)
        return out

    nodes = [b for _, b in tree]
    flex = {(j, k): np.zeros((2, 2)) for j in nodes for k in nodes}
    for a, b in tree:
        pa, pb = np.asarray(positions[a], float), np.asarray(positions[b], float)
        length = np.hypot(*(pb - pa))
        t = (pb - pa) / length
        down = beyond(b)
        for s, w in ((0.0, 1 / 6), (0.5, 4 / 6), (1.0, 1 / 6)):
            r = pa + s * (pb - pa)
            for j in down:
                for k in down:
                    dj, dk = np.asarray(positions[j]) - r, np.asarray(positions[k]) - r
                    for p in range(2):
                        for q in range(2):
                            ep, eq = np.eye(2)[p], np.eye(2)[q]
                            mp = dj[0] * ep[1] - dj[1] * ep[0]
                            mq = dk[0] * eq[1] - dk[1] * eq[0]
                            flex[j, k][p, q] += w * length * (mp * mq / (E * I) + (ep @ t) * (eq @ t) / (E * A))
    return flex


# A = 1000x the steel section: EA/EI·l² ~ 1e4..1e5 keeps K well conditioned, and the axial compliance
# (I/(A L²) ~ 1e-6 of the bending one) times the slope-stretch error on it (r/L ~ 1e-3) is ~1e-9.
# Hermite cubics hold the exact solution under nodal loads, so what is left is rounding: rtol 1e-7.
STIFF_AXIAL = dict(A=5.0)


@pytest.mark.parametrize("angle", [90.0, 45.0, 120.0])
@pytest.mark.parametrize("load", [(0.0, -1000.0), (1000.0, 0.0), (600.0, 800.0)])
def test_bent_cantilever_tip_deflection(angle, load):
    """Column A(0,0)-B(0,3) clamped at A, rigid corner at B, arm of 2 m making `angle` with BA."""
    phi = np.radians(angle)
    positions = {"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (2.0 * np.sin(phi), 3.0 - 2.0 * np.cos(phi))}
    model = frame(positions, [("A", "B"), ("B", "C")], {"A": "fixed"}, elements=3, loads={"C": load},
                  **STIFF_AXIAL)
    u = node_displacement(model, equilibrium(model, "linear"), "C")
    flex = unit_load_flexibility([("A", "B"), ("B", "C")], positions, STEEL["E"], STIFF_AXIAL["A"], STEEL["I"])
    expected = flex["C", "C"] @ np.array(load)
    np.testing.assert_allclose(u, expected, rtol=0, atol=1e-7 * np.abs(expected).max())


def test_three_members_at_one_node():
    """A clamped column and two arms at B (one horizontal, one rising at 20°), loads at both tips."""
    positions = {"A": (0.0, 0.0), "B": (0.0, 3.0), "D": (-2.0, 3.0),
                 "E": (2.5 * np.cos(np.radians(20)), 3.0 + 2.5 * np.sin(np.radians(20)))}
    tree = [("A", "B"), ("B", "D"), ("B", "E")]
    loads = {"D": (300.0, -800.0), "E": (-500.0, -1200.0)}
    model = frame(positions, tree, {"A": "fixed"}, elements=3, loads=loads, **STIFF_AXIAL)
    u = equilibrium(model, "linear")
    flex = unit_load_flexibility(tree, positions, STEEL["E"], STIFF_AXIAL["A"], STEEL["I"])
    for j in ("B", "D", "E"):
        expected = sum(flex[j, k] @ np.array(f) for k, f in loads.items())
        np.testing.assert_allclose(node_displacement(model, u, j), expected, rtol=0,
                                   atol=1e-7 * np.abs(expected).max())


# ------------------------------------------------------------------------------ hinges, mechanisms

@pytest.mark.parametrize("hinged", [False, True])
def test_hinge_releases_the_rotation(hinged):
    """Beam clamped at both ends, load P at mid-span C. Rigid: PL³/192EI. A hinge at C makes two
    cantilevers of L/2 sharing the tip displacement, each carrying P/2: (P/2)(L/2)³/3EI = PL³/48EI."""
    span, P = 4.0, 1000.0
    model = frame({"A": (0.0, 0.0), "C": (span / 2, 0.0), "B": (span, 0.0)}, [("A", "C"), ("C", "B")],
                  {"A": "fixed", "B": "fixed"}, elements=2, loads={"C": (0.0, -P)}, hinges=["C"] if hinged else [])
    u = node_displacement(model, equilibrium(model, "linear"), "C")
    expected = P * span**3 / (48 if hinged else 192) / (STEEL["E"] * STEEL["I"])
    assert u[1] == pytest.approx(-expected, rel=1e-9)


def test_hinged_portal_on_pins_is_a_mechanism():
    """Pinned bases and hinges at both beam ends: a four-bar linkage, one degree of freedom."""
    model = frame({"A": (0, 0), "B": (0, 3), "C": (4, 3), "D": (4, 0)}, [("A", "B"), ("B", "C"), ("C", "D")],
                  {"A": "pinned", "D": "pinned"}, hinges=["B", "C"], loads={"C": (0.0, -1000.0)})
    omega, _, rigid = natural_modes(model.mass_matrix, model.stiffness)
    assert rigid == 1
    assert omega[1] > 1.0  # the next mode is a real, flexible one
    with pytest.raises(SeisframeError, match="mechanism"):
        equilibrium(model, "ancf")


def test_pendulum_has_one_rigid_mode():
    campaign = load_campaign(Path(__file__).parent.parent / "configs" / "pendulum.toml").variants[0]
    model = build_model(campaign.frame, campaign.sections)
    assert natural_modes(model.mass_matrix, model.stiffness)[2] == 1
    assert prepare_variant(campaign, "undeformed").rigid == 1


# ----------------------------------------------------------------------------------- static reactions

PORTAL_TOML = """
[sections.s]
E = 2.05e11
A = 5.0e-3
I = 5.0e-5
rho = 7850.0
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, 3.0], C = [4.0, 3.0], D = [4.0, 0.0] }}
members = [
  {{ from = "A", to = "B", section = "s", elements = 4 }},
  {{ from = "B", to = "C", section = "s", elements = 4 }},
  {{ from = "C", to = "D", section = "s", elements = 4 }},
]
supports = {{ A = "pinned", D = "roller" }}
masses = {{ B = 500.0 }}
loads = {{ C = [2000.0, -1000.0], B = [0.0, -3000.0] }}
gravity = 9.81
[analysis]
type = "static"
formulation = "{formulation}"
"""


def portal_statics():
    """Reactions of the statically determinate portal above (pinned A, roller D) by the lever rule."""
    g, w = 9.81, 7850.0 * 5e-3 * 9.81
    forces = [((0.0, 1.5), (0.0, -3 * w)), ((2.0, 3.0), (0.0, -4 * w)), ((4.0, 1.5), (0.0, -3 * w)),
              ((0.0, 3.0), (0.0, -500.0 * g)), ((4.0, 3.0), (2000.0, -1000.0)), ((0.0, 3.0), (0.0, -3000.0))]
    fx = sum(f[0] for _, f in forces)
    fy = sum(f[1] for _, f in forces)
    moment_a = sum(x * f[1] - y * f[0] for (x, y), f in forces)
    d_y = -moment_a / 4.0
    return np.array([[-fx, -fy - d_y], [0.0, d_y]]), fx, fy


@pytest.mark.parametrize("formulation", ["linear", "ancf"])
def test_static_campaign_reactions_balance_the_loads(tmp_path, formulation):
    path = tmp_path / "portal.toml"
    path.write_text(textwrap.dedent(PORTAL_TOML.format(formulation=formulation)))
    ds = run_dataset(load_campaign(path))
    assert list(ds.support.values) == ["A", "D"]
    reaction = ds.reaction.values[0]  # (support, axis)
    expected, fx, fy = portal_statics()
    scale = abs(fy)
    # force balance is exact in either formulation, to the Newton tolerance (1e-10 of the force level)
    assert reaction[:, 0].sum() == pytest.approx(-fx, abs=1e-8 * scale)
    assert reaction[:, 1].sum() == pytest.approx(-fy, abs=1e-8 * scale)
    assert reaction[1, 0] == 0.0  # a roller carries no horizontal force
    if formulation == "linear":  # small-displacement statics: the lever rule, exactly
        np.testing.assert_allclose(reaction, expected, rtol=0, atol=1e-8 * scale)
    else:  # the sway (4.4 mm) moves the loads: P-Δ shifts the vertical split by ~0.2 %
        np.testing.assert_allclose(reaction, expected, rtol=0, atol=3e-3 * scale)
