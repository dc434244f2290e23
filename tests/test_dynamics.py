"""Dynamics: the Numba kernels against slow references, and the steppers against closed forms.

References are never seisframe code: `tests/naive.py` (dense numpy written from the equations), closed
forms (modal harmonic and ramp responses, the rigid compound pendulum) and SciPy (``eigh``,
``solve_ivp``). Tolerances are derived next to each assertion.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import naive
from seisframe.config import load_campaign
from seisframe.config._schema import FrameSpec, Section
from seisframe.model import build_model
from seisframe.model._element import element_bending_stiffness, element_gravity_load, element_mass_matrix
from seisframe.solvers import (
    Outputs,
    central_difference_run,
    critical_step,
    equilibrium,
    implicit_run,
    make_outputs,
    make_system,
    run_many,
)
from seisframe.solvers._forces import add_axial_tangent_dense, internal_force

ROOT = Path(__file__).resolve().parents[1]
EPS = np.finfo(float).eps

# A stocky steel section: r = √(I/A) = 0.1 m keeps the axial modes (which set the explicit step) within a
# few hundred steps of the first bending period.
STEEL = dict(E=2.0e11, A=1.0e-2, I=1.0e-4, rho=7850.0)


# ----------------------------------------------------------------------------- helpers


def cantilever(elements=2, length=2.0, section=STEEL, tip=None, gravity=0.0, angle=0.0):
    """A cantilever from A (fixed) to B, along ``angle`` (rad); ``tip``: (Fx, Fy) at B, N."""
    end = (length * math.cos(angle), length * math.sin(angle))
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": end},
                      members=[{"from": "A", "to": "B", "section": "s", "elements": elements}],
                      supports={"A": "fixed"}, loads={"B": tip} if tip else {}, gravity=gravity)
    return build_model(frame, {"s": Section(**section)})


def portal(elements=2, gravity=0.0, masses=None, loads=None, supports=None):
    """The portal of configs/portal.toml (3 m columns, 4 m beam, A fixed, D pinned)."""
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
                      members=[{"from": a, "to": b, "section": "c", "elements": elements}
                               for a, b in (("A", "B"), ("B", "C"), ("C", "D"))],
                      supports=supports or {"A": "fixed", "D": "pinned"}, masses=masses or {},
                      loads=loads or {}, gravity=gravity)
    return build_model(frame, {"c": Section(E=2.05e11, A=5.0e-3, I=5.0e-5, rho=7850.0)})


def pendulum(young=None):
    """The L-pendulum of configs/pendulum.toml, optionally with another E."""
    campaign = load_campaign(ROOT / "configs" / "pendulum.toml").campaign
    sections = dict(campaign.sections)
    if young is not None:
        sections = {k: s.model_copy(update={"E": young}) for k, s in sections.items()}
    return build_model(campaign.frame, sections), sections["bar"], campaign.analysis


def reference_frame(model, rigidity):
    """The naive frame of a model: its K_b and its connectivity, EA given by the test."""
    return naive.Frame(model.bending_stiffness, model.node_position, model.node_index, model.element_nodes,
                       rigidity)


def every_coordinate(model, every=1):
    """Outputs recording every free coordinate (x positions carry a_g in the absolute acceleration)."""
    return Outputs(index=np.arange(model.n_coordinates, dtype=np.int64),
                   ground=np.ascontiguousarray(model.ground_direction, dtype=float), every=every)


def run_kernel(kernel, system, outputs, ground, dt, u0, v0, *args):
    """Run one kernel, return (code, u, v, a, reactions)."""
    records = (len(ground) - 1) // outputs.every + 1
    width = len(outputs.index)
    disp, vel, acc = (np.full((records, width), np.nan) for _ in range(3))
    react = np.full((records, len(system.reaction_load)), np.nan)
    if kernel is implicit_run:
        alpha, tol, iters = args
        code = implicit_run(system, outputs, ground, dt, alpha, u0, v0, tol, iters, 4, disp, vel, acc, react,
                            np.zeros(2))
    else:
        code = central_difference_run(system, outputs, ground, dt, u0, v0, disp, vel, acc, react)
    return code, disp, vel, acc, react


def relative_error(x, reference):
    """Max-norm error relative to the reference's max norm."""
    return np.max(np.abs(np.asarray(x) - reference)) / np.max(np.abs(reference))


def observed_order(dts, errors):
    """Slope of log(error) against log(dt) by least squares."""
    return np.polyfit(np.log(dts), np.log(errors), 1)[0]


# ----------------------------------------------------------------------------- 1. kernels against naive


def test_element_matrices_match_quadrature_of_the_shape_functions():
    """Paper eq. 6 and 15 and the consistent weight: seisframe's closed forms = Gauss quadrature of eq. 3."""
    rho, area, young, inertia, length, g = 7850.0, 3e-3, 2e11, 4e-6, 0.7, 9.81
    for mine, theirs in ((naive.element_mass(rho, area, length), element_mass_matrix(rho, area, length)),
                         (naive.element_bending(young, inertia, length), element_bending_stiffness(young, inertia, length)),
                         (naive.element_gravity(rho, area, length, g), element_gravity_load(rho, area, length, g))):
        # quadrature exact for these polynomial degrees: only rounding of ~10 terms of mixed sign
        np.testing.assert_allclose(theirs, mine, rtol=0, atol=1e-13 * np.abs(mine).max())


def _free_element_map(model, rho, area, length):
    """Free index of each of the 8 element coordinates of a one-element, unsupported, x-aligned model.

    Positions come from node_index; slopes are told apart by the coupling they have in eq. 6: x_A with
    x'_A is +11 l/210 ρAl, with x'_B −13 l/420 ρAl (and y likewise), 0 with the y slopes.
    """
    (xa, ya), (xb, yb) = model.node_index[0], model.node_index[1]
    mass = model.mass_matrix / (rho * area * length)
    slopes = [i for i in range(8) if i not in (xa, ya, xb, yb)]

    def find(row, value):
        (hit,) = [j for j in slopes if abs(mass[row, j] - value) < 1e-12]
        return hit

    return np.array([xa, ya, find(xa, 11 * length / 210), find(ya, 11 * length / 210), xb, yb,
                     find(xa, -13 * length / 420), find(ya, -13 * length / 420)])


def test_internal_force_of_one_free_element():
    """``K_b e + F_ax(e)`` of one unsupported element, for a large arbitrary motion of all 8 coordinates."""
    s = dict(E=7e10, A=2e-3, I=3e-6, rho=2700.0)
    length = 1.3
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": (length, 0.0)},
                      members=[{"from": "A", "to": "B", "section": "s", "elements": 1}], gravity=0.0)
    model = build_model(frame, {"s": Section(**s)})
    where = _free_element_map(model, s["rho"], s["A"], length)
    rng = np.random.default_rng(1)
    e0 = np.array([0.0, 0.0, 1.0, 0.0, length, 0.0, 1.0, 0.0])
    system = make_system(model, "ancf")
    for _ in range(5):
        e = e0 + rng.normal(scale=0.05, size=8)  # strains of a few percent, rotations of ~0.1 rad
        u = np.zeros(8)
        u[where] = e - e0
        out = np.empty(8)
        internal_force(u, system.stiffness, True, system.position_index, system.chord, system.length,
                       system.rigidity, out)
        expected = naive.element_internal_force(e, s["E"], s["A"], s["I"], length)
        # terms ~EA ε and EI/l² e, summed once: rounding 1e-15 of the largest term
        np.testing.assert_allclose(out[where], expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def _frames():
    model = cantilever(elements=2)
    rng = np.random.default_rng(2)
    yield "cantilever", model, STEEL["E"] * STEEL["A"], rng.normal(scale=1e-3, size=model.n_coordinates)
    pend, bar, _ = pendulum()
    # a large rigid rotation (0.6 rad about the pin) plus a small elastic perturbation
    u = np.zeros(pend.n_coordinates)
    c, s_ = math.cos(0.6), math.sin(0.6)
    for node, (x, y) in enumerate(pend.node_position):
        ix, iy = pend.node_index[node]
        if ix >= 0:
            u[ix] = c * x - s_ * y - x
        if iy >= 0:
            u[iy] = s_ * x + c * y - y
    yield "pendulum", pend, bar.E * bar.A, u + rng.normal(scale=1e-5, size=pend.n_coordinates)


@pytest.mark.parametrize("name", ["cantilever", "pendulum"])
def test_internal_force_and_tangent_of_a_frame(name):
    model, rigidity, u = next((m, ea, u) for n, m, ea, u in _frames() if n == name)
    ref = reference_frame(model, rigidity)
    system = make_system(model, "ancf")
    out = np.empty(model.n_coordinates)
    internal_force(u, system.stiffness, True, system.position_index, system.chord, system.length,
                   system.rigidity, out)
    expected = ref.force(u)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-10 * np.abs(expected).max())

    tangent = model.bending_stiffness.copy()
    add_axial_tangent_dense(u, system.position_index, system.chord, system.length, system.rigidity, 1.0, tangent)
    scale = np.abs(tangent).max()
    # the complex step is exact to rounding: compare at 1e-10 of the largest entry
    np.testing.assert_allclose(tangent, naive.complex_step_tangent(ref.force, u), rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(tangent, ref.tangent(u), rtol=0, atol=1e-10 * scale)
    # central differences with h = 1e-6 of the element length: truncation (h/l)²/6 ~ 1e-13 of EA/l,
    # rounding eps |f| / h ≲ eps (EA ε) / (1e-6 l) ~ 1e-10 of EA/l at strains ≲ 1e-3
    h = 1e-6 * system.length.min()
    np.testing.assert_allclose(tangent, naive.central_tangent(ref.force, u, h), rtol=0, atol=1e-8 * scale)

    # the `linear` formulation: K u with K = K_b + the axial tangent at the reference
    linear = make_system(model, "linear")
    internal_force(u, linear.stiffness, False, linear.position_index, linear.chord, linear.length,
                   linear.rigidity, out)
    expected = ref.tangent(np.zeros_like(u)) @ u
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


def _dynamic_cases():
    """(name, model, EA, formulation, alpha, beta, dt, ground, u0, v0, integrator, hht α)."""
    rng = np.random.default_rng(3)
    cant = cantilever(elements=2, tip=(2e5, -6e5), gravity=9.81)
    n = cant.n_coordinates
    steps = 25
    ground = 3.0 * np.sin(2 * np.pi * 7.0 * 0.002 * np.arange(steps + 1))
    u0, v0 = rng.normal(scale=1e-3, size=n), rng.normal(scale=1e-2, size=n)
    ea = STEEL["E"] * STEEL["A"]
    for formulation in ("ancf", "linear"):
        for integ, a in (("newmark", 0.0), ("hht", -0.1)):
            yield (f"cantilever-{formulation}-{integ}", cant, ea, formulation, 0.8, 2e-4, 0.002, ground, u0, v0,
                   integ, a)
    pend, bar, analysis = pendulum()
    for integ, a in (("newmark", 0.0), ("hht", analysis.hht_alpha)):
        # 12 steps of 0.01 s: the pendulum turns by ~0.1 rad, the axial term is far from linear
        yield (f"pendulum-{integ}", pend, bar.E * bar.A, "ancf", 0.0, 0.0, 0.01, np.zeros(13),
               np.zeros(pend.n_coordinates), np.zeros(pend.n_coordinates), integ, a)


DYNAMIC = {case[0]: case for case in _dynamic_cases()}


def _naive_load(model, ground):
    return model.load[None, :] - ground[:, None] * model.ground_influence[None, :]


@pytest.mark.parametrize("name", list(DYNAMIC))
def test_implicit_run_matches_dense_newton(name):
    _, model, ea, formulation, alpha, beta, dt, ground, u0, v0, integ, hht_alpha = DYNAMIC[name]
    ref = reference_frame(model, ea)
    if formulation == "linear":
        k = ref.tangent(np.zeros(model.n_coordinates))
        force, tangent = (lambda u: k @ u), (lambda u: k)
    else:
        force, tangent = ref.force, ref.tangent
    mass = model.mass_matrix
    damping = alpha * mass + beta * model.bending_stiffness
    u, v, a = naive.hht(mass, damping, force, tangent, _naive_load(model, ground), dt, hht_alpha, u0, v0)
    system = make_system(model, formulation, alpha, beta)
    code, du, dv, da, _ = run_kernel(implicit_run, system, every_coordinate(model), ground, dt, u0, v0,
                                     hht_alpha, 1e-13, 50)
    assert code == 0
    # Dense Newton converges to rounding. The kernel stops once the residual is below tolerance x force
    # level, or where it stalls at its rounding floor: the chord strain's rounding (~eps x coordinate /
    # l) times EA, ~4 eps EA. A residual r moves the accelerations by ≲ r / F relative to the ones the
    # loads F cause, and u, v by less. For the cantilever that is below 1e-10; the pendulum weighs
    # 1e-3 N a node against EA = 5e4 N.
    level = np.abs(_naive_load(model, ground)).max()
    floor = 4 * np.finfo(float).eps * model.element_axial_rigidity.max()
    tol = 1e-10 + (1e-13 * level + floor) / level
    assert relative_error(du, u) < tol
    assert relative_error(dv, v) < tol
    assert relative_error(da - ground[:, None] * model.ground_direction, a) < tol


@pytest.mark.parametrize("name", ["cantilever-ancf-newmark", "cantilever-linear-newmark", "pendulum-newmark"])
def test_central_difference_run_matches_dense_reference(name):
    _, model, ea, formulation, alpha, _, _, _, u0, v0, _, _ = DYNAMIC[name]
    beta = 0.0  # stiffness-proportional damping on the stiff bending modes would shrink the stable step
    ref = reference_frame(model, ea)
    if formulation == "linear":
        k = ref.tangent(np.zeros(model.n_coordinates))
        force = lambda u: k @ u  # noqa: E731
    else:
        force = ref.force
    dt = 0.5 * 2.0 / np.sqrt(scipy.linalg.eigh(ref.tangent(u0), model.mass_matrix, eigvals_only=True).max())
    steps = 200
    ground = 2.0 * np.sin(2 * np.pi * 50.0 * dt * np.arange(steps + 1))
    mass = model.mass_matrix
    damping = alpha * mass + beta * model.bending_stiffness
    load = _naive_load(model, ground)
    u, v, a = naive.central_difference(mass, damping, force, load, dt, u0, v0)
    exact = naive.central_difference(mass, damping, force, load, dt, u0, v0, extended=True)
    system = make_system(model, formulation, alpha, beta)
    code, du, dv, da, _ = run_kernel(central_difference_run, system, every_coordinate(model), ground, dt, u0, v0)
    assert code == 0
    # The same recurrence in another order of operations. How far float64 rounding alone takes this
    # problem is measured by the dense reference against itself in 80-bit arithmetic: ~1e-12 for the
    # cantilever, ~3e-6 for the pendulum (EA / weight ~ 5e7 and M has slope eigenvalues ~1e-9 kg:
    # the rounding of the chord strain is amplified by M⁻¹ in the undamped axial modes at ω Δt = 1).
    # The kernel must be as close to the 80-bit result as float64 allows: within 4x the dense
    # reference's own rounding error, or 1e-10.
    du_ref = du, dv, da - ground[:, None] * model.ground_direction
    for mine, dense, extended in zip(du_ref, (u, v, a), (np.asarray(x, dtype=float) for x in exact)):
        tol = max(1e-10, 4 * relative_error(dense, extended))
        assert relative_error(mine, extended) < tol


# ----------------------------------------------------------------------------- 2. energy of free vibration

SLENDER = dict(E=2.0e11, A=4.0e-3, I=1.0e-6, rho=7850.0)  # L / r = 126 for the 2 m cantilever


def _free_vibration(formulation, steps=200, dt=1e-3, tolerance=1e-12):
    """Cantilever released from its static deflection under a tip load PL²/EI = 1, run without the load."""
    length, elements = 2.0, 4
    tip = (0.0, -SLENDER["E"] * SLENDER["I"] / length**2)
    loaded = cantilever(elements, length, SLENDER, tip=tip)
    free = cantilever(elements, length, SLENDER)
    assert np.array_equal(loaded.free, free.free) and not np.any(free.load)
    u0 = equilibrium(loaded, formulation)
    out = run_many(free, formulation, "newmark", every_coordinate(free), np.zeros((1, steps + 1)), dt, u0,
                   tolerance=tolerance, max_iterations=40, quantities=("displacement", "velocity", "acceleration"))
    assert out["status"][0] == "ok"
    return free, u0, out["displacement"][0], out["velocity"][0], out["acceleration"][0]


def test_newmark_conserves_the_energy_of_a_linear_system():
    """Average acceleration: ΔE = ½(v₀+v₁)ᵀM(v₁−v₀) + ½(u₀+u₁)ᵀK(u₁−u₀) = 0 exactly when M a = −K u."""
    model, u0, u, v, _ = _free_vibration("linear")
    k = reference_frame(model, SLENDER["E"] * SLENDER["A"]).tangent(np.zeros(model.n_coordinates))
    energy = 0.5 * np.einsum("ki,ij,kj->k", v, model.mass_matrix, v) + 0.5 * np.einsum("ki,ij,kj->k", u, k, u)
    assert np.abs(u).max() > 0.1 * np.abs(u0).max()  # it moves
    assert np.abs(v).max() > 0
    # only rounding: each step solves (4M/Δt² + K) u₁ = ..., relative error ≲ eps κ per step, κ ≲ 1e4
    # here (ω_max Δt ≈ 130); 200 steps leave ≲ 1e-9
    np.testing.assert_allclose(energy, energy[0], rtol=1e-9)


def test_newmark_energy_of_the_ancf_cantilever_changes_only_by_the_trapezoidal_defect():
    """For nonlinear forces average acceleration is not energy-conserving, but the change is known.

    With Δu = Δt(v₀+v₁)/2 and v₁−v₀ = Δt(a₀+a₁)/2 (exact in the scheme), and r = M a + f(u) the Newton
    residual, the energy E = ½vᵀMv + U(u) changes over a step by

        ΔE = [U(u₁) − U(u₀) − ½Δuᵀ(f₀ + f₁)] + ½Δuᵀ(r₀ + r₁)

    The bracket is the error of the trapezoidal rule on the work of f: O(|Δu|³ U'''), independent of
    the solver. So E_k − E_0 − Σ(defects) − Σ(residual work) must vanish to rounding, the residual work
    is bounded by the Newton tolerance, and the drift by Σ|defect| + Σ|residual work|.
    """
    model, u0, u, v, a = _free_vibration("ancf")
    ref = reference_frame(model, SLENDER["E"] * SLENDER["A"])
    mass = model.mass_matrix
    f = np.array([ref.force(x) for x in u])
    strain = np.array([ref.strain_energy(x) for x in u])
    energy = 0.5 * np.einsum("ki,ij,kj->k", v, mass, v) + strain
    residual = a @ mass + f  # M symmetric
    du = np.diff(u, axis=0)
    defect = np.diff(strain) - 0.5 * np.einsum("ki,ki->k", du, f[1:] + f[:-1])
    work = 0.5 * np.einsum("ki,ki->k", du, residual[1:] + residual[:-1])
    e0 = energy[0]
    assert np.abs(u).max() > 0.1 * np.abs(u0).max()  # it moves
    # Newton met its tolerance: |r| ≤ 1e-12 x force level + the rounding floor 64 eps EA
    floor = 64 * EPS * SLENDER["E"] * SLENDER["A"]
    level = np.maximum(np.abs(f).max(axis=1), np.abs(a @ mass).max(axis=1))
    assert np.all(np.abs(residual).max(axis=1) <= 1e-12 * level + floor)
    # the energy balance closes to rounding: terms ~E0, eps each, a few per step, 200 steps
    closing = energy[1:] - e0 - np.cumsum(defect) - np.cumsum(work)
    assert np.abs(closing).max() <= 200 * 16 * EPS * e0
    # and the drift is what the defect and the residual allow
    assert np.all(np.abs(energy - e0)[1:] <= np.cumsum(np.abs(defect)) + np.cumsum(np.abs(work)) + 200 * 16 * EPS * e0)


# ----------------------------------------------------------------------------- 3. order of convergence

ORDER_ZETA_1 = 0.02  # mass-proportional damping ratio at the first mode: C = αM keeps the modes uncoupled


def _order_problem():
    """Linear 3-element vertical cantilever, its modes (scipy) and a mass-proportional damping."""
    model = cantilever(elements=3, length=2.0, angle=np.pi / 2)
    # The same discrete ODE as the one seisframe steps: its K (= K_b + K_ax(q₀), checked against the naive
    # tangent above). The naive K differs from it by rounding, which moves ω₁ by eps (ω_max/ω₁)² ~ 1e-12.
    omega2, shapes = scipy.linalg.eigh(model.stiffness, model.mass_matrix)
    omega = np.sqrt(omega2)
    alpha = 2 * ORDER_ZETA_1 * omega[0]
    return model, omega, shapes, alpha


def _modal_exact(model, omega, shapes, alpha, node, t, mode_response, modes=None):
    """x, y displacement of a node: Σ φ_i η_i(t), η_i from a closed form; p_i = −φ_iᵀ M ι per unit a_g."""
    keep = slice(None) if modes is None else slice(0, modes)
    phi, w = shapes[:, keep], omega[keep]
    gamma = -(phi.T @ model.ground_influence)
    eta = np.array([mode_response(wi, alpha / (2 * wi), gi, t) for wi, gi in zip(w, gamma)])
    u = phi @ eta
    ix, iy = model.node_index[model.node_names.index(node)]
    return u[ix], u[iy]


def test_exact_harmonic_response_solves_the_ode():
    """The closed form against scipy.integrate.solve_ivp at rtol 1e-12 (a check of the reference)."""
    model, omega, shapes, alpha = _order_problem()
    big_omega, amp = 0.6 * omega[0], 2.0
    t = np.linspace(0, 3 * 2 * np.pi / omega[0], 200)
    ux, _ = _modal_exact(model, omega, shapes, alpha, "B", t,
                         lambda w, z, g, tt: naive.harmonic_mode(w, z, g * amp, big_omega, tt), modes=2)
    # the first two modes by solve_ivp on η'' + 2ζωη' + ω²η = p sin Ωt
    ix = model.node_index[model.node_names.index("B"), 0]
    total = np.zeros_like(t)
    for i in range(2):
        w, z = omega[i], alpha / (2 * omega[i])
        p = -(shapes[:, i] @ model.ground_influence) * amp
        sol = scipy.integrate.solve_ivp(lambda tt, y: [y[1], p * np.sin(big_omega * tt) - 2 * z * w * y[1] - w * w * y[0]],
                                        (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-12, atol=1e-16, method="DOP853")
        total += shapes[ix, i] * sol.y[0]
    assert relative_error(ux, total) < 1e-9


@pytest.mark.parametrize("integrator", ["newmark", "hht", "central-difference"])
def test_integrators_are_second_order(integrator):
    model, omega, shapes, alpha = _order_problem()
    period = 2 * np.pi / omega[0]
    big_omega, amp, duration = 0.6 * omega[0], 2.0, 2 * period
    if integrator == "central-difference":
        top = omega[-1]
        dts = [0.8 * 2 / top / 2**k for k in range(4)]
    else:
        dts = [period / 80 / 2**k for k in range(4)]  # ω₂Δt ≤ 0.5: the asymptotic range
    errors = []
    for dt in dts:
        steps = int(round(duration / dt))
        t = dt * np.arange(steps + 1)
        ground = amp * np.sin(big_omega * t)
        out = run_many(model, "linear", integrator, make_outputs(model, ["B"]), ground[None], dt,
                       np.zeros(model.n_coordinates), alpha=alpha, hht_alpha=-0.1)
        assert out["status"][0] == "ok"
        ux, uy = _modal_exact(model, omega, shapes, alpha, "B", t,
                              lambda w, z, g, tt: naive.harmonic_mode(w, z, g * amp, big_omega, tt))
        errors.append(relative_error(out["displacement"][0][:, 0], ux))
    slope = observed_order(dts, errors)
    assert 1.8 <= slope <= 2.3


@pytest.mark.parametrize("modes", [None, 3])
def test_modal_stepping_is_exact_for_piecewise_linear_ground_motion(modes):
    """A triangular pulse (knots on every grid): modal superposition = the closed-form ramp responses."""
    model, omega, shapes, alpha = _order_problem()
    period = 2 * np.pi / omega[0]
    peak, rise = 3.0, period / 4
    knots = [(0.0, peak / rise), (rise, -2 * peak / rise), (2 * rise, peak / rise)]  # (time, change of slope)
    kept = model.n_coordinates if modes is None else modes
    for dt in (period / 40, period / 160):
        t = dt * np.arange(int(round(3 * period / dt)) + 1)
        ground = np.interp(t, [0, rise, 2 * rise, t[-1]], [0, peak, 0, 0])
        out = run_many(model, "linear", "modal", make_outputs(model, ["B"]), ground[None], dt,
                       np.zeros(model.n_coordinates), alpha=alpha, modes=kept)
        assert out["status"][0] == "ok"

        def response(w, z, g, tt):
            return sum(naive.ramp_mode(w, z, g * ds, tt - tk) for tk, ds in knots)

        ux, uy = _modal_exact(model, omega, shapes, alpha, "B", t, response, modes=modes)
        # Exact stepping: no dependence on Δt. What is left: a computed mode's Rayleigh quotient φᵀKφ
        # and eigh's eigenvalue differ by ~eps λ_max, i.e. ω₁ by eps (ω_max/ω₁)² relative, a phase error
        # ω₁ t eps (ω_max/ω₁)² at the end (~5e-11 here), plus rounding.
        tol = omega[0] * t[-1] * EPS * (omega[-1] / omega[0]) ** 2 + 1e-13
        disp = out["displacement"][0]
        assert relative_error(disp[:, 0], ux) < tol
        assert np.abs(disp[:, 1] - uy).max() < tol * np.abs(ux).max()  # no vertical motion in the linear column


# ----------------------------------------------------------------------------- 4. linear and ancf


def _el_centro(n):
    """The first n+1 samples of El Centro 1940 180, m/s^2, read here from the AT2 text (units of g)."""
    lines = (ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2").read_text().splitlines()
    assert "NPTS=" in lines[3] and "DT=   .0100" in lines[3]
    values = np.array(" ".join(lines[4:]).split(), dtype=float) * 9.80665
    out = values[: n + 1].copy()
    out[0] = 0.0
    return out, 0.01


def test_linear_and_ancf_agree_at_small_amplitude_and_part_at_large():
    model = portal(elements=2, masses={"B": 500.0})
    ground, dt = _el_centro(400)
    height = 3.0
    outputs = make_outputs(model, ["B", "C"])

    def difference(scale):
        runs = {f: run_many(model, f, "newmark", outputs, scale * ground[None], dt, np.zeros(model.n_coordinates),
                            tolerance=1e-12, quantities=("displacement",)) for f in ("linear", "ancf")}
        assert all(r["status"][0] == "ok" for r in runs.values())
        lin, nonlin = runs["linear"]["displacement"][0], runs["ancf"]["displacement"][0]
        drift = np.abs(lin[:, 0]).max() / height
        return relative_error(nonlin[:, 0], lin[:, 0]), drift

    small = [difference(s) for s in (0.01, 0.1)]
    # The geometric terms are O(θ) relative to the linear ones (θ the drift ratio): the difference
    # relative to the response is c θ + O(θ²). Two amplitudes 10x apart at θ ~ 1e-6..1e-5 must give the
    # same c: the O(θ²) part moves it by ~θ (1e-5), and the Newton floor (64 eps EA ≈ 1.5e-5 N against
    # storey forces ~1e2..1e3 N, i.e. ≲ 1e-7 of the response) by ≲ 1e-7 / θ ≈ 2.5e-2 at most.
    (d1, t1), (d2, t2) = small
    assert 1e-7 < t1 < t2 < 1e-4
    assert d1 < t1 and d2 < t2  # relative difference ~ amplitude ratio, with c < 1
    assert abs((d1 / t1) / (d2 / t2) - 1) < 2.5e-2
    # sanity, not a tolerance: at a 1 % drift the two formulations part far more than at 1e-5
    d3, t3 = difference(30.0)
    assert t3 > 5e-3 and d3 > 100 * d1


# ----------------------------------------------------------------------------- 5. the rigid limit


def _rigid_pendulum_tip(bar, t):
    """Tip of the rigid L (arms O-K along x, K-T down, 0.3 m each) released from rest, by solve_ivp.

    A line mass ρA per arm (the element has no rotary inertia of the section): m = ρAL per arm,
    J_O = mL²/3 + (mL²/12 + m |OK + KT/2|²), centre of mass c = (0.225, −0.075) at rest. A rotation ψ
    (counter-clockwise) gives J ψ'' = −2m g x_c(ψ), x_c = 0.225 cos ψ + 0.075 sin ψ.
    """
    length = 0.3
    m = bar.rho * bar.A * length
    inertia = m * length**2 / 3 + m * (length**2 / 12 + length**2 + (length / 2) ** 2)
    xc, yc = 0.225, -0.075

    def rhs(_, y):
        return [y[1], -2 * m * 9.81 * (xc * math.cos(y[0]) - yc * math.sin(y[0])) / inertia]

    psi = scipy.integrate.solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-12, atol=1e-14,
                                    method="DOP853").y[0]
    c, s = np.cos(psi), np.sin(psi)
    return np.stack([0.3 * c + 0.3 * s, 0.3 * s - 0.3 * c], axis=1), psi


@pytest.mark.parametrize("integrator", ["newmark", "hht"])
def test_stiff_pendulum_falls_like_the_rigid_compound_pendulum(integrator):
    model, bar, analysis = pendulum(young=5e12)
    assert bar.E == 5e12 and model.node_names[2] == "T"
    duration, dts = 0.5, [2e-3, 1e-3, 5e-4]
    # elastic deflection: the whole L as a 0.6 m cantilever under 4 g (gravity + the centripetal and
    # tangential accelerations of a swing through 130°): 4 ρAg (0.6)⁴ / (8 EI) ≈ 1.5e-7 m
    elastic = 4 * bar.rho * bar.A * 9.81 * 0.6**4 / (8 * bar.E * bar.I)
    errors, tips = [], []
    for dt in dts:
        steps = int(round(duration / dt))
        t = dt * np.arange(steps + 1)
        out = run_many(model, "ancf", integrator, make_outputs(model, ["T"]), np.zeros((1, steps + 1)), dt,
                       np.zeros(model.n_coordinates), hht_alpha=analysis.hht_alpha, tolerance=1e-10,
                       max_iterations=40)
        assert out["status"][0] == "ok"
        tip = np.array([0.3, -0.3]) + out["displacement"][0]
        rigid, psi = _rigid_pendulum_tip(bar, t)
        assert np.degrees(psi.min()) < -120  # a large swing
        errors.append(np.hypot(*(tip - rigid).T).max())
        tips.append(tip[:: int(round(dts[0] / dt))])
    # the error is the time discretisation's (O(Δt²), Δt² ≫ the elastic part) ...
    assert errors[0] > errors[1] > errors[2]
    assert 1.8 <= observed_order(dts, errors) <= 2.3
    # ... and the finest run is within its Richardson estimate |u_Δt − u_2Δt| / 3 (x2) of the rigid one
    assert errors[2] <= 2 * np.abs(tips[2] - tips[1]).max() / 3 + elastic


# ----------------------------------------------------------------------------- 6. support reactions


def _iota(model, direction):
    """ι of one direction (0: x, 1: y) on the free coordinates and on the reaction rows."""
    free = np.zeros(model.n_coordinates)
    index = model.node_index[:, direction]
    free[index[index >= 0]] = 1.0
    rows = np.zeros(len(model.reaction_load))
    r = model.reaction_index[:, direction]
    rows[r[r >= 0]] = 1.0
    return free, rows


@pytest.mark.parametrize("formulation", ["ancf", "linear"])
def test_reactions_balance_the_momentum_of_the_whole_portal(formulation):
    """Σ R = ιᵀ M_full q̈_abs + α ιᵀ M_full q̇ − ιᵀ Q_full (+ the Newton residual), in x and in y.

    Summing the equations of motion of all coordinates along a translation ι: ιᵀK_b = 0 and the axial
    forces are internal (ιᵀF_ax = 0), so only inertia, the mass-proportional damping and the loads are
    left. M_full ι on the free coordinates is M ι + M_rfᵀ ι_rows; the fixed x positions move with the
    ground (a_abs = a_g), the fixed y ones not at all, and x and y positions are not coupled by M.
    """
    rho, area = 7850.0, 5.0e-3
    model = portal(elements=2, gravity=9.81, masses={"B": 500.0}, loads={"C": (0.0, -1000.0)})
    total_mass = rho * area * (3 + 4 + 3) + 500.0
    alpha, beta = 0.4, 2e-3
    ground, dt = _el_centro(150)
    ground *= 3.0
    u0 = equilibrium(model, formulation)
    out = run_many(model, formulation, "newmark", every_coordinate(model), ground[None], dt, u0, alpha=alpha,
                   beta=beta, tolerance=1e-10, quantities=("displacement", "velocity", "acceleration", "reaction"))
    assert out["status"][0] == "ok"
    u, v, a, reaction = (out[q][0] for q in ("displacement", "velocity", "acceleration", "reaction"))
    ref = reference_frame(model, 2.05e11 * area)
    f = np.array([ref.force(x) for x in u]) if formulation == "ancf" else u @ ref.tangent(0 * u0).T
    level = np.maximum.reduce([np.abs(a @ model.mass_matrix).max(axis=1), np.abs(f).max(axis=1),
                               np.abs(model.load[None] - ground[:, None] * model.ground_influence[None]).max(axis=1)])
    for direction in (0, 1):
        iota, iota_rows = _iota(model, direction)
        m_iota = model.mass_matrix @ iota + model.reaction_mass.T @ iota_rows
        if direction == 0:  # (M_full ι_x) on the rows, M_rr included: the model's reaction_ground
            np.testing.assert_allclose(m_iota, model.ground_influence, rtol=0, atol=1e-12 * total_mass)
            m_iota_rows = model.reaction_ground
            assert abs(m_iota @ iota + m_iota_rows @ iota_rows - total_mass) < 1e-12 * total_mass  # ιᵀMι
        else:  # only its x rows are needed (they move with the ground), where M_rr ι_y = 0
            m_iota_rows = model.reaction_mass @ iota
        ground_rows = _iota(model, 0)[1]  # the fixed x positions move with the ground
        inertia = a @ m_iota + ground * (m_iota_rows @ ground_rows)
        load = iota @ model.load + iota_rows @ model.reaction_load
        expected = inertia + alpha * (v @ m_iota) - load
        # Newton residual ≤ tolerance x level + 64 eps EA on each of the n rows; rounding of sums of
        # terms ~ the level
        tol = model.n_coordinates * (1e-10 * level + 64 * EPS * 2.05e11 * area) + 1e3 * EPS * level
        np.testing.assert_array_less(np.abs(reaction @ iota_rows - expected), tol)
        if direction == 1:
            assert abs(load + 9.81 * total_mass + 1000.0) < 1e-9 * abs(load)  # all the weight is in Q


@pytest.mark.parametrize("formulation", ["ancf", "linear"])
def test_vertical_reactions_carry_the_weight_at_rest(formulation):
    rho, area = 7850.0, 5.0e-3
    model = portal(elements=2, gravity=9.81, masses={"B": 500.0}, loads={"C": (0.0, -1000.0)})
    weight = 9.81 * (rho * area * 10 + 500.0) + 1000.0
    u0 = equilibrium(model, formulation)
    out = run_many(model, formulation, "newmark", make_outputs(model, ["B"]), np.zeros((1, 101)), 0.01, u0,
                   quantities=("displacement", "reaction"))
    _, iota_rows = _iota(model, 1)
    # the static solve leaves a residual ≤ 1e-10 of the load on each row; the run keeps it
    np.testing.assert_allclose(out["reaction"][0] @ iota_rows, weight, rtol=model.n_coordinates * 1e-10)
    np.testing.assert_allclose(out["displacement"][0], out["displacement"][0][:1].repeat(101, 0), rtol=0,
                               atol=1e-9 * np.abs(u0).max())


# ----------------------------------------------------------------------------- 7. divergence


@pytest.mark.parametrize("formulation", ["linear", "ancf"])
def test_central_difference_diverges_above_the_critical_step(formulation):
    model = cantilever(elements=4, length=2.0, tip=(0.0, -2e4), angle=np.pi / 2)
    step = critical_step(model, formulation)
    # the limit, found without the symmetric eigen-solve that gives it: the undamped central-difference
    # recurrence u₊ = (2I − Δt² M⁻¹K) u − u₋ has the amplification matrix below, whose spectral radius
    # (numpy's general eigvals) is 1 to rounding (measured 1 + 3e-15) up to the limit and jumps above
    # it: for ωΔt = 2(1 + δ), |λ| = 1 + 2√(2δ) + O(δ), 1.094 at δ = 1e-3
    n = model.n_coordinates
    k_over_m = np.linalg.solve(model.mass_matrix, model.stiffness)

    def spectral_radius(dt):
        amplification = np.block([[2 * np.eye(n) - dt**2 * k_over_m, -np.eye(n)], [np.eye(n), np.zeros((n, n))]])
        return np.abs(np.linalg.eigvals(amplification)).max()

    assert spectral_radius(0.999 * step) < 1 + 1e-12
    assert spectral_radius(1.001 * step) > 1.09
    u0 = equilibrium(model, formulation)
    steps = 600
    outputs = make_outputs(model, ["B"])
    # and the kernel keeps to it: within 1 % of the step, stable below and divergent above (600 steps)
    for factor, expected in ((0.99, "ok"), (1.01, "diverged")):
        ground = 0.5 * np.sin(2 * np.pi * 5.0 * factor * step * np.arange(steps + 1))
        near = run_many(model, formulation, "central-difference", outputs, ground[None], factor * step, u0)
        assert near["status"][0] == expected, factor
    ground = 0.5 * np.sin(2 * np.pi * 5.0 * 1.5 * step * np.arange(steps + 1))

    bad = run_many(model, formulation, "central-difference", outputs, ground[None], 1.5 * step, u0,
                   quantities=("displacement", "acceleration", "reaction"))
    assert bad["status"][0] == "diverged"
    disp = bad["displacement"][0]
    lost = np.flatnonzero(np.isnan(disp).any(axis=1))
    assert lost.size and np.all(np.diff(lost) == 1) and lost[-1] == steps  # NaN from the blow-up to the end
    first = lost[0]
    assert np.all(np.isfinite(disp[:first])) and np.all(np.isnan(disp[first:]))
    assert np.all(np.isnan(bad["acceleration"][0][first:])) and np.all(np.isnan(bad["reaction"][0][first:]))
    # |λ| = 6.85 a step at ω_max Δt = 3: it grew before it was stopped
    assert np.abs(disp[first - 1]).max() > 1e3 * np.abs(u0).max()

    good = run_many(model, formulation, "central-difference", outputs, ground[None], 0.9 * step, u0)
    assert good["status"][0] == "ok"
    assert np.all(np.isfinite(good["displacement"][0]))
    assert np.abs(good["displacement"][0]).max() < 10 * np.abs(u0).max()


def test_damping_does_not_lower_the_central_difference_limit():
    """With the centred velocity, a mode's characteristic polynomial (1 + ξωΔt)λ² − (2 − ω²Δt²)λ +
    (1 − ξωΔt) has the root −1 at ωΔt = 2 whatever ξ: heavy stiffness-proportional damping (ξ = 0.4 at
    ω_max) runs at 0.97 x 2/ω_max and diverges at 1.1 x."""
    model = cantilever(elements=4, length=2.0, angle=np.pi / 2)
    omega_max = np.sqrt(scipy.linalg.eigh(model.stiffness, model.mass_matrix, eigvals_only=True).max())
    beta = 2 * 0.4 / omega_max
    u0 = np.zeros(model.n_coordinates)
    steps = 2000
    outputs = make_outputs(model, ["B"])
    limit = critical_step(model, "linear")
    for factor, expected in ((0.97, "ok"), (1.1, "diverged")):
        dt = factor * limit
        ground = np.sin(2 * np.pi * 5.0 * dt * np.arange(steps + 1))[None]
        result = run_many(model, "linear", "central-difference", outputs, ground, dt, u0, beta=beta)
        assert result["status"][0] == expected, factor
