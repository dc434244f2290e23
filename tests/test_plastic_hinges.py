"""Plastic hinges in the frame model: the hinge table, the relative rotation of two slopes and its
derivatives (against tests/naive.py: atan2 of the global slopes, finite differences), static analysis
(against closed forms and OpenSeesPy: elasticBeamColumn members, zeroLength rotational Steel01
springs, equalDOF of the translations; tests/opensees_hinges.py) and dynamic analysis (OpenSeesPy
Newmark on the same model).

The hinges' elastic stiffness is K = n 6EI/L with n = 10 (the column's own 6EI/L: a nearly rigid
spring until it yields, as practice takes it): seisframe's hinge and OpenSees's zeroLength are both
that spring in series with the member, so the two models hold the same stiffness and need no
correction of the member's (an elastic spring in series would otherwise lower it by 1/(1 + n)).
"""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import naive
import opensees_hinges
from seisframe._errors import SeisframeError
from seisframe.config._schema import FrameSpec, HingeLawSpec, Section
from seisframe.model import build_model, coordinate_count
from seisframe.records import read_record
from seisframe.vocabulary import ENERGIES
from seisframe.solvers import critical_step, equilibrium, make_outputs, make_system, run_many
from seisframe.solvers._hinge_forces import (add_hinge_force, add_hinge_tangent_dense, hinge_rotation, hinge_states,
                                             rotation_gradient, rotation_hessian, start_hinges)

STEEL = dict(E=2.05e11, A=5e-3, I=5e-5, rho=7850.0)
HEIGHT, SPAN = 3.0, 4.0
K_HINGE = 10 * 6 * STEEL["E"] * STEEL["I"] / HEIGHT  # n 6EI/L, n = 10
M_Y = 1.0e5


def law(kind="elastic-plastic", hardening=None, yield_moment=M_Y, stiffness=K_HINGE):
    return HingeLawSpec(law=kind, yield_moment=yield_moment, stiffness=stiffness, hardening=hardening)


def model(nodes, members, supports, laws, *, loads=None, masses=None, gravity=0.0, elements=4, section=None):
    """A model whose members are (from, to, {end: law name}) triples, all of one section."""
    spec = FrameSpec(nodes=nodes, members=[{"from": a, "to": b, "section": "s", "elements": elements,
                                            "plastic_hinges": ends or None} for a, b, ends in members],
                     supports=supports, loads=loads or {}, masses=masses or {}, gravity=gravity)
    return build_model(spec, {"s": Section(**(section or STEEL))}, laws), spec


def cantilever(load=0.0, hinge=None, **kwargs):
    """A vertical column A-B, fixed at A with a plastic hinge at its base, lateral load at B."""
    return model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": hinge or law()}, loads={"B": (load, 0.0)}, **kwargs)[0]


def node_x(m, u, name):
    i = m.node_index[m.node_names.index(name)][0]
    return u[i] if i >= 0 else 0.0


# ----------------------------------------------------------------------------------------- the model


def test_a_plastic_hinge_gives_the_member_end_its_own_slope_group():
    plain = build_model(FrameSpec(nodes={"A": (0.0, 0.0), "B": (0.0, HEIGHT)},
                                  members=[{"from": "A", "to": "B", "section": "s", "elements": 4}],
                                  supports={"A": "fixed"}), {"s": Section(**STEEL)})
    hinged = cantilever()
    # the clamp's joint group is fixed whole (no member sees its length); the member end's group is
    # free: the base slope's rotation is a coordinate now
    assert hinged.n_coordinates == plain.n_coordinates + 1
    assert hinged.hinge_names == ["A-B:start"]
    assert list(hinged.hinge_index[0, :2]) == [-1, -1] and min(hinged.hinge_index[0, 2:]) >= 0
    assert hinged.hinge_law[0] == 0 and hinged.hinge_parameters[0, :2].tolist() == [K_HINGE, M_Y]


def test_hinge_coordinates_are_counted_without_meshing():
    m, spec = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT), "D": (SPAN, 0.0)},
                    [("A", "B", {"start": "p"}), ("B", "C", {"start": "p", "end": "p"}), ("C", "D", {"end": "p"})],
                    {"A": "fixed", "D": "fixed"}, {"p": law()}, loads={"B": (1.0, 0.0)})
    assert coordinate_count(spec) == m.n_coordinates
    assert m.hinge_names == ["A-B:start", "B-C:start", "B-C:end", "C-D:end"]


@pytest.mark.parametrize("supports, message", [
    ({"A": "pinned"}, "every member at node A has a plastic hinge there and the node is not a fixed support"),
])
def test_a_hinge_that_joins_nothing_is_refused(supports, message):
    with pytest.raises(SeisframeError, match=message):
        model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], supports, {"p": law()})


def test_a_plastic_hinge_at_a_revolute_hinge_is_refused():
    spec = FrameSpec(nodes={"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT)},
                     members=[{"from": "A", "to": "B", "section": "s"},
                              {"from": "B", "to": "C", "section": "s", "plastic_hinges": {"start": "p"}}],
                     supports={"A": "fixed", "C": "pinned"}, hinges=["B"])
    with pytest.raises(SeisframeError, match=r"frame.members\[1\].plastic_hinges.start: node B is a hinge"):
        build_model(spec, {"s": Section(**STEEL)}, {"p": law()})


# ------------------------------------------------------------------- rotation, force and tangent kernels


def _bent_portal():
    """A portal with a hinge at every beam end and column base, and a system at a displaced state."""
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT), "D": (SPAN, 0.0)},
                 [("A", "B", {"start": "p"}), ("B", "C", {"start": "p", "end": "p"}), ("C", "D", None)],
                 {"A": "fixed", "D": "fixed"}, {"p": law("bilinear", 0.02)}, elements=2)
    u = np.random.default_rng(7).normal(scale=0.3, size=m.n_coordinates)
    return m, u


def _slopes(m, u, h):
    full = [u[i] if i >= 0 else 0.0 for i in m.hinge_index[h]]
    return np.array([1.0 + full[0], full[1]]), np.array([1.0 + full[2], full[3]])


@pytest.mark.parametrize("formulation", ["ancf", "linear"])
def test_rotation_and_its_derivatives_against_atan2_and_finite_differences(formulation):
    m, u = _bent_portal()
    system = make_system(m, formulation)
    g, hessian = np.empty(4), np.empty((4, 4))
    for h in range(m.n_hinges):
        free = m.hinge_index[h] >= 0

        def theta(q):
            v = u.copy()
            v[m.hinge_index[h][free]] = q
            if formulation == "linear":
                a, b = _slopes(m, v, h)
                return b[1] - a[1]
            return naive.slope_rotation(*_slopes(m, v, h), m.hinge_angle[h])

        q = u[m.hinge_index[h][free]]
        assert hinge_rotation(u, system.hinge_index, system.hinge_linear, h, 0.0) == pytest.approx(theta(q), abs=1e-14)
        rotation_gradient(u, system.hinge_index, system.hinge_linear, h, g)
        rotation_hessian(u, system.hinge_index, system.hinge_linear, h, hessian)
        np.testing.assert_allclose(g[free], naive.finite_difference_gradient(theta, q), atol=1e-8)
        np.testing.assert_allclose(hessian[np.ix_(free, free)], naive.finite_difference_hessian(theta, q), atol=1e-6)


def test_rotation_is_unwrapped_across_pi():
    m = cantilever()
    system = make_system(m, "ancf")
    u = np.zeros(m.n_coordinates)
    b0, b1 = m.hinge_index[0, 2:]
    for target in (3.0, 3.3, -3.3, 2 * math.pi + 0.1):
        u[b0], u[b1] = math.cos(target) - 1.0, math.sin(target)
        near = target - 0.2  # the committed rotation, one step before
        assert hinge_rotation(u, system.hinge_index, False, 0, near) == pytest.approx(target, abs=1e-12)


def test_hinge_force_and_tangent_are_the_gradient_and_hessian_of_the_hinge_energy():
    """Below yield the hinge stores ½ K θ²: its force is the energy's gradient and its tangent the
    force's derivative (central differences of seisframe's force kernel, and of naive's θ)."""
    m, u = _bent_portal()
    u *= 1e-3  # elastic: |θ| below M_y / K
    system = make_system(m, "ancf")
    committed, trial = hinge_states(m.n_hinges)
    start_hinges(system, np.zeros_like(u), committed, trial)

    def energy(v):
        return sum(0.5 * K_HINGE * naive.slope_rotation(*_slopes(m, v, h), 0.0) ** 2 for h in range(m.n_hinges))

    def force(v):
        out = np.zeros_like(v)
        add_hinge_force(system, v, committed, trial, out)
        return out

    f = force(u)
    assert np.abs(trial[:, 0]).max() < M_Y / K_HINGE
    np.testing.assert_allclose(f, naive.finite_difference_gradient(energy, u, 1e-7), rtol=1e-6,
                               atol=1e-6 * np.abs(f).max())
    tangent = np.zeros((m.n_coordinates, m.n_coordinates))
    force(u)
    add_hinge_tangent_dense(system, u, trial, 1.0, tangent)
    numeric = np.column_stack([(force(u + e) - force(u - e)) / 2e-9 for e in np.eye(m.n_coordinates) * 1e-9])
    np.testing.assert_allclose(tangent, numeric, atol=1e-6 * np.abs(tangent).max())


# ------------------------------------------------------------------------------------------- statics

EI = STEEL["E"] * STEEL["I"]


@pytest.mark.parametrize("fraction", [0.5, 0.99])
def test_cantilever_below_yield_is_the_column_and_the_spring_in_series(fraction):
    """``u = P h³/3EI + P h²/K``: the cantilever's tip and the spring's rotation times the height."""
    load = fraction * M_Y / HEIGHT
    m = cantilever(load)
    u = equilibrium(m, "linear")
    assert node_x(m, u, "B") == pytest.approx(load * HEIGHT**3 / (3 * EI) + load * HEIGHT**2 / K_HINGE, rel=1e-10)
    u = equilibrium(m, "ancf")  # geometrically exact: second order off the linear closed form
    assert node_x(m, u, "B") == pytest.approx(load * HEIGHT**3 / (3 * EI) + load * HEIGHT**2 / K_HINGE, rel=2e-4)


def test_cantilever_under_cyclic_tip_displacement_traces_the_closed_form_loop():
    """The cantilever on an elastic-plastic base hinge, its tip driven (displacement control, as a
    pushover, the hinge committed each increment) through three cycles of ±4 times its yield
    displacement: the tip shear is the series law's, ``V = δ/f`` with ``f = h³/3EI + h²/K`` until
    ``V_y = M_y/h``, then V_y, unloading along 1/f; each cycle of amplitude δ dissipates
    ``4 V_y (δ − V_y f)`` (the parallelogram's area): the hinge's work is that, the first quarter's
    ``V_y (δ − V_y f)`` and the ``M_y²/2K`` it holds at the end."""
    from seisframe.solvers._pushover import _Work, _increment
    from seisframe.solvers._hinge_forces import commit_hinges, hinge_energy_step
    from seisframe.solvers._system import make_system

    m = cantilever()
    system = make_system(m, "linear")
    control = m.node_index[m.node_names.index("B")][0]
    pattern = np.zeros(m.n_coordinates)
    pattern[control] = 1.0  # 1 N at the tip: the load factor is the tip shear
    flexibility = HEIGHT ** 3 / (3 * EI) + HEIGHT ** 2 / K_HINGE
    v_y = M_Y / HEIGHT
    amplitude = 4.0 * v_y * flexibility
    quarter = np.linspace(0.0, amplitude, 41)[1:]
    path = np.concatenate([quarter, amplitude - 2 * quarter, -amplitude + 2 * quarter] * 1
                          + [amplitude - 2 * quarter, -amplitude + 2 * quarter] * 2)
    work = _Work(system, np.zeros(m.n_coordinates))
    u, lam, energy = np.zeros(m.n_coordinates), 0.0, 0.0
    tips, shears = [0.0], [0.0]
    for target in path:
        u, lam = _increment(system, u, lam, pattern, control, target, work, 1e-12, 30)
        energy += hinge_energy_step(work.committed, work.trial)
        commit_hinges(work.trial, work.committed)
        tips.append(u[control])
        shears.append(lam)
    tips, shears = np.array(tips), np.array(shears)
    # the closed-form loop: the shear follows the elastic line from the last reversal, capped at ±V_y
    expected, at, shear = [0.0], 0.0, 0.0
    for tip in tips[1:]:
        shear = float(np.clip(shear + (tip - at) / flexibility, -v_y, v_y))
        at = tip
        expected.append(shear)
    np.testing.assert_allclose(shears, expected, rtol=0, atol=1e-9 * v_y)
    assert np.abs(shears).max() == pytest.approx(v_y, rel=1e-12)
    loop = 4.0 * v_y * (amplitude - v_y * flexibility)  # each of the three full cycles after the first quarter
    first = v_y * (amplitude - v_y * flexibility)  # the first quarter's plastic excursion
    held = 0.5 * M_Y ** 2 / K_HINGE  # what the hinge still holds at the end, on its plateau
    assert energy == pytest.approx(first + 3 * loop + held, rel=1e-9)


def test_cantilever_collapses_at_the_plastic_load_when_linear():
    m = cantilever(1.01 * M_Y / HEIGHT)
    with pytest.raises(SeisframeError, match=r"carries 99.0\d* % of its loads.*A-B:start.*mechanism"):
        equilibrium(m, "linear")


def test_rigid_plastic_cantilever_beyond_the_plastic_load_leans_until_the_arm_shortens():
    """ancf, a rigid column: past P = M_y/h the hinge rotates at M = M_y until the lever arm of the
    horizontal load, h cos θ, is M_y/P: ``x = h sin θ``, ``y = h (cos θ − 1)``."""
    load = 1.05 * M_Y / HEIGHT
    stiff = dict(STEEL, I=1.0, A=1.0)
    m = cantilever(load, hinge=law(stiffness=1e4 * K_HINGE), section=stiff)
    u = equilibrium(m, "ancf", load_steps=50)
    theta = math.acos(M_Y / (load * HEIGHT))
    iy = m.node_index[m.node_names.index("B")][1]
    assert node_x(m, u, "B") == pytest.approx(HEIGHT * math.sin(theta), rel=1e-3)
    assert u[iy] == pytest.approx(HEIGHT * (math.cos(theta) - 1.0), rel=2e-3)


def _portal_frames(load, gravity_load):
    laws = {"col": law("bilinear", 0.05)}
    nodes = {"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT), "D": (SPAN, 0.0)}
    members = [("A", "B", {"start": "col"}), ("B", "C", None), ("C", "D", {"end": "col"})]
    loads = {"B": (load, -gravity_load), "C": (0.0, -gravity_load)}
    m, _ = model(nodes, members, {"A": "fixed", "D": "fixed"}, laws, loads=loads, gravity=9.81)
    spring = (M_Y, K_HINGE, 0.05)
    reference = {"nodes": nodes, "supports": {"A": "fixed", "D": "fixed"}, "loads": loads, "gravity": 9.81,
                 "members": [dict(STEEL, elements=4, **{"from": a, "to": b}, hinges={e: spring for e in (ends or {})})
                             for a, b, ends in members]}
    return m, reference


@pytest.mark.parametrize("load", [0.9, 1.6])  # x the lateral load at which the first base hinge yields
def test_portal_with_base_hinges_against_opensees(load):
    """Fixed-base portal, bilinear hinges at both column bases, gravity and a lateral load at B
    (0.9: elastic; 1.6: both bases past yield, hardening; the members stay elastic, so no mechanism).

    The paper's element is not the Hermite beam: the same portal without hinges sways 7e-5 (4
    elements a member) to 1.2e-4 (8) less than OpenSees's (measured), so displacements and hinge
    states agree to 1e-4 of the sway, not to the solvers' tolerance."""
    first_yield = 3.4 * M_Y / HEIGHT  # each base carries about 0.29 P h (OpenSees, elastic)
    m, reference = _portal_frames(load * first_yield, 2.0e4)
    nodes, springs = opensees_hinges.static(reference, steps=20)
    u = equilibrium(m, "linear", load_steps=20)
    scale = np.abs(nodes["B"][:2]).max()
    for name in "BC":
        i = m.node_index[m.node_names.index(name)]
        np.testing.assert_allclose(u[i], nodes[name][:2], rtol=0, atol=1e-4 * scale)
    committed, trial = hinge_states(m.n_hinges)
    system = make_system(m, "linear")
    start_hinges(system, u, committed, trial)
    for h, (rotation, moment) in enumerate(springs):
        assert committed[h, 0] == pytest.approx(rotation, rel=1e-4)
        assert committed[h, 1] == pytest.approx(moment, rel=1e-4)
    yielded = np.abs([moment for _, moment in springs]) > M_Y
    assert yielded.all() == (load > 1.5) and yielded.any() == (load > 1.0)


# ------------------------------------------------------------------------------------------- dynamics

RECORD = Path(__file__).parent.parent / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
COLUMN = dict(E=2.05e11, A=5e-3, I=5e-4, rho=1.0)  # stiff and nearly massless: the top mass and the hinge make it
TOP_MASS = 1.0e4
SDOF_HINGE = dict(yield_moment=6.0e4, stiffness=1.0e8, hardening=0.02)


def _el_centro(seconds=4.0):
    record = read_record(RECORD)
    ag = np.array(record.acceleration[: int(round(seconds / record.dt)) + 1], dtype=float)
    ag[0] = 0.0
    return ag, record.dt


def _sdof(formulation, integrator="newmark"):
    ag, dt = _el_centro()
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": HingeLawSpec(law="bilinear", **SDOF_HINGE)}, masses={"B": TOP_MASS}, elements=2,
                 section=COLUMN)
    result = run_many(m, formulation, integrator, make_outputs(m, ["B"]), ag[None, :], dt,
                      np.zeros(m.n_coordinates), quantities=("displacement",), tolerance=1e-10)
    return m, result


def _opensees_sdof():
    ag, dt = _el_centro()
    spring = (SDOF_HINGE["yield_moment"], SDOF_HINGE["stiffness"], SDOF_HINGE["hardening"])
    frame = {"nodes": {"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, "supports": {"A": "fixed"}, "masses": {"B": TOP_MASS},
             "members": [dict(COLUMN, elements=2, hinges={"start": spring}, **{"from": "A", "to": "B"})]}
    return opensees_hinges.transient(frame, ag, dt, "B")


@pytest.mark.parametrize("formulation, bound", [("linear", 2e-5), ("ancf", 2e-5)])
def test_yielding_column_under_el_centro_against_opensees(formulation, bound):
    """A column on a bilinear base hinge (Steel01, b = 0.02) carrying a top mass, 4 s of El Centro
    (180) at the record's step, Newmark average acceleration in both codes, no damping; the hinge
    yields both ways (plastic rotation 2.2e-3 rad). The top's displacement and the hinge's moment agree
    to 2e-5 of their peaks, its plastic rotation to 2e-5 of its peak, and the energy ``∫ M dθ`` to 2e-5
    (OpenSees's from its spring's rotation and moment); measured: 2-4e-6 and 1e-6, `ancf` as `linear`
    (the drift is 0.35 %: the geometric nonlinearity is below the bound)."""
    m, result = _sdof(formulation)
    assert result["status"][0] == "ok"
    x, rotation, moment = _opensees_sdof()
    ours = result["displacement"][0, :, 0]
    assert moment.max() > SDOF_HINGE["yield_moment"] and moment.min() < -SDOF_HINGE["yield_moment"]
    assert np.abs(ours - x).max() <= bound * np.abs(x).max()
    ours_moment = result["hinge_moment"][0, :, 0]
    assert np.abs(ours_moment - moment[:, 0]).max() <= bound * np.abs(moment).max()
    plastic = rotation[:, 0] - moment[:, 0] / SDOF_HINGE["stiffness"]
    assert np.abs(result["hinge_rotation"][0, :, 0] - plastic).max() <= bound * np.abs(plastic).max()
    energy = np.sum(0.5 * (moment[1:, 0] + moment[:-1, 0]) * np.diff(rotation[:, 0]))
    assert result["dissipated_energy"][0] == pytest.approx(energy, rel=bound)


def test_the_energy_balance_of_a_yielding_column():
    """The yielding column (undamped, El Centro): the input energy is the ground's work on the top mass,
    ``−m Σ ½(a_g,n + a_g,n+1)(x_n+1 − x_n)`` from the recorded top displacement (the column's own 0.015 kg
    left out: 1e-6 of it); the kinetic energy ½ m v² of the recorded last velocity; the hinge's work
    OpenSees's trapezoid of M dθ (test above); both to 1e-5 (1e-6 of the input for the small kinetic
    energy left at the end, where the column's mass shows); the balance input = kinetic + damping + strain +
    dissipated holds to 1e-9 by Newmark, and by HHT-α misses by its numerical damping, more at α = −0.1
    than at −0.05. Damped by C = 0.5 M: the damping's work is ``0.5 m Σ ½(v_n + v_n+1)(x_n+1 − x_n)``."""
    ag, dt = _el_centro()
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": HingeLawSpec(law="bilinear", **SDOF_HINGE)}, masses={"B": TOP_MASS}, elements=2,
                 section=COLUMN)
    errors = {}
    for alpha in (0.0, -0.05, -0.1):
        out = run_many(m, "linear", "newmark" if alpha == 0.0 else "hht", make_outputs(m, ["B"]), ag[None, :], dt,
                       np.zeros(m.n_coordinates), quantities=("displacement", "velocity"), tolerance=1e-10,
                       hht_alpha=alpha)
        assert out["status"][0] == "ok" and out["dissipated_energy"][0] > 100.0
        errors[alpha] = out["energy_balance_error"][0]
        if alpha == 0.0:
            x, v = out["displacement"][0, :, 0], out["velocity"][0, :, 0]
            ground = -TOP_MASS * np.sum(0.5 * (ag[1:] + ag[:-1]) * np.diff(x))
            assert out["input_energy"][0] == pytest.approx(ground, rel=1e-5)
            assert out["kinetic_energy"][0] == pytest.approx(0.5 * TOP_MASS * v[-1] ** 2, abs=1e-6 * ground)
            assert out["damping_energy"][0] == 0.0
            total = out["kinetic_energy"] + out["damping_energy"] + out["strain_energy"] + out["dissipated_energy"]
            assert total[0] == pytest.approx(out["input_energy"][0], rel=1e-9)
    assert errors[0.0] <= 1e-9
    assert 1e-6 < errors[-0.05] < errors[-0.1] < 1e-2
    damped = run_many(m, "linear", "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                      quantities=("displacement", "velocity"), tolerance=1e-10, alpha=0.5)  # C = 0.5 M, 1/s
    x, v = damped["displacement"][0, :, 0], damped["velocity"][0, :, 0]
    viscous = 0.5 * TOP_MASS * np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(x))
    assert damped["damping_energy"][0] == pytest.approx(viscous, rel=1e-5)
    assert damped["energy_balance_error"][0] <= 1e-9


def test_the_energy_balance_by_central_difference():
    """The damped yielding column (C = 0.5 M) by central difference at half its critical step keeps its
    balance to 1e-6 (its centred velocities and trapezoidal works are second order, not exact; measured
    2e-8), and its input, damping and hinge energies are Newmark's at dt/16 to twice the two codes'
    own changes (Newmark's from dt/8 to dt/16, central difference's from half to a quarter of the
    critical step; measured at 0.37-0.43 of that). The light column on one element, 2.5 s of the
    record (it yields from 1.9 s): central difference's step is small."""
    ag, dt = _el_centro(2.5)
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": HingeLawSpec(law="bilinear", **SDOF_HINGE)}, masses={"B": TOP_MASS}, elements=1,
                 section=COLUMN)

    def run(integrator, parts):
        fine = np.interp(np.arange(parts * (ag.size - 1) + 1) * dt / parts, np.arange(ag.size) * dt, ag)
        return run_many(m, "linear", integrator, make_outputs(m, ["B"], parts), fine[None, :], dt / parts,
                        np.zeros(m.n_coordinates), quantities=("displacement",), alpha=0.5, tolerance=1e-10)

    parts = int(np.ceil(dt / (0.5 * critical_step(m, "linear"))))
    explicit, finer = run("central-difference", parts), run("central-difference", 2 * parts)
    eighth, sixteenth = run("newmark", 8), run("newmark", 16)
    for run_ in (explicit, finer):
        assert run_["status"][0] == "ok" and run_["energy_balance_error"][0] <= 1e-6
    assert explicit["dissipated_energy"][0] > 0.1 * explicit["input_energy"][0]  # it yields
    for name in ("input_energy", "damping_energy", "dissipated_energy"):
        own = abs(finer[name][0] - explicit[name][0]) + abs(sixteenth[name][0] - eighth[name][0])
        assert abs(explicit[name][0] - sixteenth[name][0]) <= 2 * own, name


def test_modal_integration_of_a_hinged_frame_is_refused():
    with pytest.raises(SeisframeError, match="'modal' cannot run a frame with plastic hinges"):
        _sdof("linear", "modal")


# ------------------------------------------------------------------------------------------ campaigns

CHECK = Path(__file__).resolve().parents[2] / "shared" / "checks" / "check_result.py"


def _text_record(tmp_path):
    """The first 4 s of El Centro that `_el_centro` gives, as a two-column text file in m/s^2 (its first
    sample 0, so that OpenSees, which starts at zero acceleration, and seisframe start alike)."""
    ag, dt = _el_centro()
    path = tmp_path / "elcentro.txt"
    path.write_text("".join(f"{float(k * dt)!r} {float(a)!r}\n" for k, a in enumerate(ag)))
    return path


def _sdof_campaign(tmp_path, analysis="", output="", scale="factor = [0.5, 1.0]"):
    text = f"""
[sections.column]
E = {COLUMN["E"]}
A = {COLUMN["A"]}
I = {COLUMN["I"]}
rho = {COLUMN["rho"]}
[hinge_laws.base]
law = "bilinear"
yield_moment = {SDOF_HINGE["yield_moment"]}
stiffness = {SDOF_HINGE["stiffness"]}
hardening = {SDOF_HINGE["hardening"]}
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, {HEIGHT}] }}
members = [{{ from = "A", to = "B", section = "column", elements = 2, plastic_hinges = {{ start = "base" }} }}]
supports = {{ A = "fixed" }}
masses = {{ B = {TOP_MASS} }}
gravity = 0.0
[[records]]
name = "elcentro"
file = "{_text_record(tmp_path).as_posix()}"
units = "m/s2"
[scale]
{scale}
[analysis]
duration = 4.0
tolerance = 1e-10
{analysis}
[output]
nodes = ["B"]
quantities = ["displacement"]
{output}
"""
    path = tmp_path / "hinged.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("formulation", ["ancf", "linear"])
@pytest.mark.filterwarnings("ignore::seisframe.config.ImplausibleValueWarning")  # the SDOF: a soft hinge, on purpose
def test_a_campaign_stores_the_hinges_histories_peaks_and_energy(tmp_path, formulation):
    ds = _run(_sdof_campaign(tmp_path, f'formulation = "{formulation}"'), check=True)
    assert list(ds.plastic_hinge.values) == ["A-B:start"]
    assert ds.hinge_rotation.dims == ("variant", "damping", "scale", "record", "time", "plastic_hinge")
    assert ds.hinge_moment.attrs["units"] == "N m" and ds.hinge_rotation.attrs["units"] == "rad"
    assert (ds.status == "ok").all()
    np.testing.assert_array_equal(ds.peak_hinge_rotation, np.abs(ds.hinge_rotation).max("time"))
    assert ds.dissipated_energy.dims == ("variant", "damping", "scale", "record")
    _, rotation, moment = _opensees_sdof()  # the same record, scale 1
    ours = ds.hinge_moment.isel(variant=0, damping=0, record=0).sel(scale=1.0).values[:, 0]
    assert np.abs(ours - moment[:, 0]).max() <= 2e-5 * np.abs(moment).max()
    energy = np.sum(0.5 * (moment[1:, 0] + moment[:-1, 0]) * np.diff(rotation[:, 0]))
    assert ds.dissipated_energy.sel(scale=1.0).item() == pytest.approx(energy, rel=2e-5)
    for name in ENERGIES:  # the energy balance of each run, beside the hinges' work
        assert ds[name].dims == ds.dissipated_energy.dims and ds[name].attrs["units"] == ("1" if "error" in name
                                                                                           else "J")
    assert (ds.energy_balance_error < 1e-6).all()  # Newmark: to Newton's tolerance
    total = ds.kinetic_energy + ds.damping_energy + ds.strain_energy + ds.dissipated_energy
    np.testing.assert_allclose(total, ds.input_energy, rtol=1e-6)
    assert (ds.damping_energy == 0).all()  # the SDOF campaign is undamped


def _run(path, check=False):
    """Run a campaign file to ``out.nc`` beside it, check it with check_result.py, load it."""
    import xarray as xr

    from seisframe.campaign import run_campaign
    from seisframe.config import load_campaign

    report = run_campaign(load_campaign(path), path.parent / "out.nc")
    if check:
        done = subprocess.run([sys.executable, str(CHECK), str(report.path)], capture_output=True, text=True)
        assert done.returncode == 0, done.stdout + done.stderr
    return xr.load_dataset(report.path)


def test_a_frame_without_hinges_stores_no_hinge_variables(tmp_path):
    text = _sdof_campaign(tmp_path).read_text().replace(', plastic_hinges = { start = "base" }', "")
    path = tmp_path / "plain.toml"
    path.write_text(text)
    ds = _run(path)
    assert not {"hinge_rotation", "hinge_moment", "peak_hinge_rotation", "dissipated_energy"} & set(ds.variables)
    assert "plastic_hinge" not in ds.dims


def test_central_difference_with_hinges_converges_to_newmark():
    """Central difference (one trial and one commit a step) against Newmark with full Newton (itself
    against OpenSees above) on the yielding column, at 0.9 and at 0.225 of the critical step.

    Elastic, the two agree to 3e-5 of the peak displacement and converge at second order (measured).
    Yielding, the kinks of the law make the run sensitive to where a step meets them: the top's
    displacement agrees to 1e-3 of its peak at both steps (measured 1.0e-3, 8.6e-4), the moment
    converges at first order (6.7e-3, 2.2e-3 of its peak) and the energy at second (3.8e-4, 4.3e-5);
    Newmark alone converges as slowly (its differences between halved steps at the record's step:
    4e-2, 6e-3, 1.6e-3, 8e-4)."""
    ag, dt = _el_centro(3.0)
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": HingeLawSpec(law="bilinear", **SDOF_HINGE)}, masses={"B": TOP_MASS}, elements=1,
                 section=dict(COLUMN, rho=7850.0))
    outputs = make_outputs(m, ["B"])
    moment, energy = [], []
    for fraction in (0.9, 0.225):
        step = fraction * critical_step(m, "ancf")
        fine = np.interp(np.arange(0.0, 3.0, step), np.arange(len(ag)) * dt, ag)
        explicit, implicit = (run_many(m, "ancf", integrator, outputs, fine[None, :], step, np.zeros(m.n_coordinates),
                                       quantities=("displacement",), tolerance=1e-10)
                              for integrator in ("central-difference", "newmark"))
        assert explicit["status"][0] == implicit["status"][0] == "ok"
        assert np.abs(implicit["hinge_rotation"]).max() > 1e-3  # it yields

        def off(name):
            return np.abs(explicit[name][0, :, 0] - implicit[name][0, :, 0]).max() / np.abs(implicit[name]).max()

        assert off("displacement") < 1.5e-3
        moment.append(off("hinge_moment"))
        energy.append(abs(explicit["dissipated_energy"][0] / implicit["dissipated_energy"][0] - 1))
    assert moment[0] < 1e-2 and moment[1] < 0.5 * moment[0]
    assert energy[0] < 1e-3 and energy[1] < 0.25 * energy[0]


def test_pdelta_frame_with_hinges_at_rest_stays_at_its_static_state():
    """`pdelta` is linear about the static state: with the hinges' force at that state in its load, a
    portal under gravity left at rest does not move (Newmark, no ground motion)."""
    m, _ = _portal_frames(0.5 * M_Y / HEIGHT, 2.0e4)
    u0 = equilibrium(m, "pdelta")
    out = run_many(m, "pdelta", "newmark", make_outputs(m, ["B", "C"]), np.zeros((1, 51)), 0.01, u0,
                   quantities=("displacement",))
    assert out["status"][0] == "ok"
    start = out["displacement"][0, 0]
    np.testing.assert_allclose(out["displacement"][0], np.broadcast_to(start, out["displacement"][0].shape),
                               rtol=0, atol=1e-9 * np.abs(start).max())
    assert np.abs(out["hinge_moment"][0, -1]).min() > 0  # the hinges carry the lateral load's moment


def test_a_step_whose_newton_fails_is_cut_before_the_run_fails():
    """The yielding column (`ancf`, tolerance 1e-10) has steps that take 5 Newton updates: allowed 5
    iterations (4 updates), they fail and converge once cut into sub-steps (each then takes at most 4
    updates), and the run departs from the uncut one by a tenth of the uncut run's own discretisation
    error at most, that is of the same run at dt/2 throughout (measured: 3 steps cut, 1.2e-3 of the
    peak moment against 4.5e-2 at dt/2: the cut steps are integrated more finely); allowed no cut (`step_cuts = 0`), that step fails the run.
    With 1 iteration no step can converge (Newton needs an update and a check), nor its cuts: the run
    fails, saying why and down to which step, its records NaN from there."""
    m, full = _sdof("ancf")
    assert full["status"][0] == "ok" and full["newton_iterations"][0] == 5
    ag, dt = _el_centro()
    outputs = make_outputs(m, ["B"])

    def run(iterations, cuts=4):
        return run_many(m, "ancf", "newmark", outputs, ag[None, :], dt, np.zeros(m.n_coordinates),
                        quantities=("displacement",), tolerance=1e-10, max_iterations=iterations, step_cuts=cuts)

    cut = run(5)
    assert cut["status"][0] == "ok" and cut["newton_iterations"][0] <= 4
    fine = np.interp(np.arange(2 * (ag.size - 1) + 1) * dt / 2, np.arange(ag.size) * dt, ag)
    half = run_many(m, "ancf", "newmark", make_outputs(m, ["B"], 2), fine[None, :], dt / 2, np.zeros(m.n_coordinates),
                    quantities=("displacement",), tolerance=1e-10)
    differs = False
    for name in ("displacement", "hinge_moment"):
        reference = full[name][0, :, 0]
        off = np.abs(cut[name][0, :, 0] - reference).max()
        assert off <= 0.1 * np.abs(half[name][0, :, 0] - reference).max()
        differs |= off > 0
    assert differs  # the cut step was integrated in sub-steps
    uncut = run(5, cuts=0)
    assert uncut["status"][0] == "failed" and "cut to dt/1 " in uncut["stop_reason"][0]
    failed = run(1, cuts=3)
    assert failed["status"][0] == "failed"
    assert failed["stop_reason"][0] == ("Newton did not converge in 1 iterations, with the step cut to dt/8 "
                                        "(or a singular matrix)")
    assert np.isnan(failed["hinge_moment"][0, 1:]).all() and failed["hinge_moment"][0, 0] == 0.0


def test_portal_with_base_hinges_under_el_centro_against_opensees():
    """The portal on two bilinear base hinges (b = 0.05) with 20 t at each top corner, 4 s of El
    Centro (180) x 2, Newmark in both codes at the record's step: both hinges yield back and forth,
    where Newton on the hinges' tangents alone cycles between a law's branches (the update halving
    of `seisframe.solvers._implicit._line_search` ends that). `linear`: top displacement and hinge
    moments to 3e-4 of their peaks (measured 6e-5, 1e-4: the elastic portal is 1e-4 off OpenSees's,
    test_portal_with_base_hinges_against_opensees); `ancf` to 2e-3 (measured 6.5e-4, 1.2e-3: at 3.4 %
    drift the geometric terms it keeps, which OpenSees's Linear transformation drops, are ~1e-3)."""
    ag, dt = _el_centro()
    ag = 2.0 * ag
    spring = (M_Y, K_HINGE, 0.05)
    nodes = {"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT), "D": (SPAN, 0.0)}
    members = [("A", "B", {"start": "col"}), ("B", "C", None), ("C", "D", {"end": "col"})]
    masses = {"B": 2.0e4, "C": 2.0e4}
    light = dict(STEEL, rho=1.0)
    m, _ = model(nodes, members, {"A": "fixed", "D": "fixed"}, {"col": law("bilinear", 0.05)}, masses=masses,
                 section=light)
    reference = {"nodes": nodes, "supports": {"A": "fixed", "D": "fixed"}, "masses": masses,
                 "members": [dict(light, elements=4, **{"from": a, "to": b}, hinges={e: spring for e in (ends or {})})
                             for a, b, ends in members]}
    x, _, moment = opensees_hinges.transient(reference, ag, dt, "B")
    assert np.abs(moment).max() > 1.2 * M_Y and moment.min() < -M_Y  # yielding, both ways
    for formulation, bound in (("linear", 3e-4), ("ancf", 2e-3)):
        out = run_many(m, formulation, "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                       quantities=("displacement",))
        assert out["status"][0] == "ok"
        assert np.abs(out["displacement"][0, :, 0] - x).max() <= bound * np.abs(x).max()
        assert np.abs(out["hinge_moment"][0] - moment).max() <= bound * np.abs(moment).max()


def test_stiff_bilinear_hinges_at_every_member_end_against_opensees():
    """The portal with bilinear hinges (b = 0.05) at both column bases and both beam ends, each 100 times
    the column's 6EI/L, 8 s of El Centro x 2: Newton on the hinges' tangents overshoots from the plastic
    branch into the stiff elastic one and falls short back (before the line search the run failed at
    dt/16); regula falsi along the update (`seisframe.solvers._implicit._line_search`) ends it. Top
    displacement and hinge moments to 1e-5 of their peaks against OpenSeesPy (measured 1.0e-6)."""
    ag, dt = _el_centro(8.0)
    ag = 2.0 * ag
    stiffness = 10 * K_HINGE
    nodes = {"A": (0.0, 0.0), "B": (0.0, HEIGHT), "C": (SPAN, HEIGHT), "D": (SPAN, 0.0)}
    members = [("A", "B", {"start": "h"}), ("B", "C", {"start": "h", "end": "h"}), ("C", "D", {"end": "h"})]
    masses = {"B": 2.0e4, "C": 2.0e4}
    light = dict(STEEL, rho=1.0)
    m, _ = model(nodes, members, {"A": "fixed", "D": "fixed"}, {"h": law("bilinear", 0.05, stiffness=stiffness)},
                 masses=masses, section=light)
    spring = (M_Y, stiffness, 0.05)
    reference = {"nodes": nodes, "supports": {"A": "fixed", "D": "fixed"}, "masses": masses,
                 "members": [dict(light, elements=4, **{"from": a, "to": b}, hinges={e: spring for e in ends})
                             for a, b, ends in members]}
    x, _, moment = opensees_hinges.transient(reference, ag, dt, "B")
    assert np.abs(moment).max() > 2 * M_Y
    out = run_many(m, "linear", "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                   quantities=("displacement",))
    assert out["status"][0] == "ok"
    assert np.abs(out["displacement"][0, :, 0] - x).max() <= 1e-5 * np.abs(x).max()
    assert np.abs(out["hinge_moment"][0] - moment).max() <= 1e-5 * np.abs(moment).max()


def _imk_column(**law):
    """The stiff, light column with a top mass on an IMK base hinge (M_y 80 kN m, K 1e8 N m/rad, θ_p
    0.01, θ_pc 0.1, capping 1.1, residual 0.3, and `law`'s keys): seisframe's model and the OpenSeesPy
    frame of tests/opensees_hinges.py (IMKBilin, its arguments from `HingeLaw.imk_arguments`)."""
    keys = dict(yield_moment=8.0e4, stiffness=1.0e8, theta_p=0.01, theta_pc=0.1, capping=1.1, residual=0.3,
                deterioration=[60.0, 60.0, 120.0])
    imk = HingeLawSpec(law="imk", **{**keys, **law})
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"}, {"p": imk},
                 masses={"B": TOP_MASS}, elements=2, section=COLUMN)
    frame = {"nodes": {"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, "supports": {"A": "fixed"}, "masses": {"B": TOP_MASS},
             "members": [dict(COLUMN, elements=2, hinges={"start": ("IMKBilin", *imk.hinge_law().imk_arguments())},
                              **{"from": "A", "to": "B"})]}
    return m, frame


def test_deteriorating_imk_column_under_el_centro_against_opensees():
    """The column of the Steel01 test on an IMK hinge (OpenSees IMKBilin, its arguments from
    `HingeLaw.imk_arguments`) with cyclic deterioration, El Centro x 2: it passes its capping point
    (plastic rotation 0.053 rad, θ_p = 0.01) onto the negative post-capping branch, whose tangent (the
    secant of the step, as IMKBilin's) is negative, and Newmark's matrix stays positive through the top
    mass. Top displacement, hinge moment and energy to 1e-4 (measured 2.7e-5, 2.0e-5, 2e-6)."""
    ag, dt = _el_centro()
    ag = 2.0 * ag
    m, frame = _imk_column()
    x, rotation, moment = opensees_hinges.transient(frame, ag, dt, "B")
    assert np.abs(rotation[:, 0] - moment[:, 0] / 1.0e8).max() > 0.05  # past capping
    out = run_many(m, "linear", "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                   quantities=("displacement",), tolerance=1e-10)
    assert out["status"][0] == "ok"
    assert np.abs(out["displacement"][0, :, 0] - x).max() <= 1e-4 * np.abs(x).max()
    assert np.abs(out["hinge_moment"][0, :, 0] - moment[:, 0]).max() <= 1e-4 * np.abs(moment).max()
    energy = np.sum(0.5 * (moment[1:, 0] + moment[:-1, 0]) * np.diff(rotation[:, 0]))
    assert out["dissipated_energy"][0] == pytest.approx(energy, rel=1e-4)


@pytest.mark.parametrize("factor", [2.0, 3.0])
def test_newton_on_an_imk_hinge_takes_the_slope_of_its_branch(factor):
    """The IMK column with slow deterioration (Λ = 600) under El Centro x 2 and x 3 (θ_u = 0.06): with
    IMKBilin's secant from the committed state as its matrix, Newton converged linearly where a step
    left the unloading line for the backbone (ratio ~0.4): at x 2 it stalled at its rounding floor,
    2.5e-3 off OpenSees, and at x 3 it ran out of iterations and the run failed. On the slope of the
    branch (`seisframe.hinges.hinge_newton_tangent`) it takes at most 4 updates a step and both runs
    are OpenSeesPy's to 1e-4 of the peak (measured 3.5e-6, 2.1e-6)."""
    ag, dt = _el_centro()
    ag = factor * ag
    m, frame = _imk_column(theta_u=0.06, deterioration=[600.0, 600.0, 1200.0])
    x, _, moment = opensees_hinges.transient(frame, ag, dt, "B")
    out = run_many(m, "linear", "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                   quantities=("displacement",), tolerance=1e-10)
    assert out["status"][0] == "ok" and out["newton_iterations"][0] <= 4
    assert np.abs(out["displacement"][0, :, 0] - x).max() <= 1e-4 * np.abs(x).max()
    assert np.abs(out["hinge_moment"][0, :, 0] - moment[:, 0]).max() <= 1e-4 * np.abs(moment).max()


def test_an_imk_hinge_that_loses_its_strength_leaves_a_mechanism_that_moves_freely():
    """The deteriorating column at El Centro x 3: its hinge spends its energy at 2.61 s and IMKBilin sets
    its moment to 0 within that step, a jump no Newton iteration can straddle (before, the run failed
    there). The loss is carried into the committed state and the step done again: the run goes on.
    Up to the loss: OpenSeesPy to 1e-4 of the peak, the loss at the same sample. After it the column is
    a mechanism (no moment at its base, no gravity): its top moves as a free mass, x + ∬a_g linear in t
    (measured 1e-8 m over a 0.8 m drift). OpenSees is no reference there: its failed hinge keeps the
    tangent of its last trial (a secant of 1e19) and its displacement-increment test accepts the
    unbalanced steps, so its top stays still."""
    from scipy.integrate import cumulative_trapezoid

    ag, dt = _el_centro()
    ag = 3.0 * ag
    m, frame = _imk_column()
    x, _, moment = opensees_hinges.transient(frame, ag, dt, "B")
    lost = np.flatnonzero(moment[1:, 0] == 0.0)[0] + 1
    out = run_many(m, "linear", "newmark", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                   quantities=("displacement",), tolerance=1e-10)
    assert out["status"][0] == "ok"
    ours, hinge_moment = out["displacement"][0, :, 0], out["hinge_moment"][0, :, 0]
    assert np.flatnonzero(hinge_moment[1:] == 0.0)[0] + 1 == lost
    assert np.all(hinge_moment[lost:] == 0.0)
    assert np.abs(ours[:lost] - x[:lost]).max() <= 1e-4 * np.abs(x[:lost]).max()
    t = np.arange(ag.size) * dt
    ground = cumulative_trapezoid(cumulative_trapezoid(ag, t, initial=0.0), t, initial=0.0)
    after = slice(lost + 1, None)
    free = ours[after] + ground[after]
    line = np.polyval(np.polyfit(t[after], free, 1), t[after])
    assert np.ptp(ours[after]) > 0.5  # it moves
    assert np.abs(free - line).max() <= 1e-6 * np.ptp(ours[after])


@pytest.mark.parametrize("integrator", ["newmark", "central-difference"])
def test_a_hinged_run_stops_inside_the_kernel_at_the_record_whose_drift_passes_the_collapse_limit(integrator):
    """The yielding column under El Centro x 2 with a collapse drift between its records: the kernel
    returns `collapsed` at the first record whose |drift| = |x_B − x_A|/h passes it (computed here from
    the free run's records), its records up to there are the free run's bit for bit, NaN after, and
    the hinges' work stops there (less than the free run's: the rest of the record was not run).
    The column of steel (one element, as the central-difference test above), 2.5 s of the record."""
    ag, dt = _el_centro(2.5)
    ag = 2.0 * ag
    m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                 {"p": law("bilinear", **SDOF_HINGE)}, masses={"B": TOP_MASS}, elements=1,
                 section=dict(COLUMN, rho=7850.0))
    if integrator == "central-difference":
        dt_run = 0.5 * critical_step(m, "linear")
        every = max(1, int(round(dt / dt_run)))
        dt_run = dt / every
        ag = np.interp(np.arange(every * (ag.size - 1) + 1) * dt_run, np.arange(ag.size) * dt, ag)
    else:
        dt_run, every = dt, 1
    runs = {}
    for limit in (math.inf, None):
        if limit is None:  # between the free run's peak and its first records
            drift = np.abs(runs[math.inf]["displacement"][0, :, 0]) / HEIGHT
            limit = 0.5 * drift.max()
        outputs = make_outputs(m, ["A", "B"], every, drifts=[("B", "A")], collapse_drift=limit)
        runs[limit] = run_many(m, "linear", integrator, outputs, ag[None, :], dt_run, np.zeros(m.n_coordinates),
                               quantities=("displacement",))
    free, stopped = runs[math.inf], runs[limit]
    assert free["status"][0] == "ok" and stopped["status"][0] == "collapsed"
    assert stopped["stop_reason"][0] == "collapse drift ratio passed"
    drift = np.abs(free["displacement"][0, :, 2] - free["displacement"][0, :, 0]) / HEIGHT
    k = int(np.argmax(drift > limit))
    assert 0 < k < drift.size - 1
    for name in ("displacement", "hinge_rotation", "hinge_moment"):
        np.testing.assert_array_equal(stopped[name][0, : k + 1], free[name][0, : k + 1], err_msg=name)
        assert np.isnan(stopped[name][0, k + 1:]).all(), name
    assert 0.0 < stopped["dissipated_energy"][0] < free["dissipated_energy"][0]


def test_hht_with_hinges_against_opensees():
    """HHT-α on the yielding column against OpenSees's ``HHT 1 + α``. Elastic (M_y large) the two are
    one scheme: to 1e-5 of the peaks at α = −0.05 and −0.3 (measured 6.6e-7). Yielding they differ by
    design: OpenSees evaluates the law at the interpolated displacement ``u_{n+1+α}``, seisframe
    interpolates the forces, ``(1 + α) f(u_{n+1}) − α f(u_n)`` (Hilber-Hughes-Taylor's form, which
    commits each step's state at u_{n+1}); the two agree as α → 0 (measured 4.8e-3 of the peak
    displacement at α = −0.05, 3.4e-2 at −0.3)."""
    ag, dt = _el_centro()
    off = {}
    for yield_moment in (SDOF_HINGE["yield_moment"], 1e4 * SDOF_HINGE["yield_moment"]):
        spec = dict(SDOF_HINGE, yield_moment=yield_moment)
        m, _ = model({"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, [("A", "B", {"start": "p"})], {"A": "fixed"},
                     {"p": HingeLawSpec(law="bilinear", **spec)}, masses={"B": TOP_MASS}, elements=2, section=COLUMN)
        frame = {"nodes": {"A": (0.0, 0.0), "B": (0.0, HEIGHT)}, "supports": {"A": "fixed"}, "masses": {"B": TOP_MASS},
                 "members": [dict(COLUMN, elements=2, **{"from": "A", "to": "B"},
                                  hinges={"start": (yield_moment, spec["stiffness"], spec["hardening"])})]}
        for alpha in (-0.05, -0.3):
            x, _, moment = opensees_hinges.transient(frame, ag, dt, "B", hht_alpha=alpha)
            out = run_many(m, "linear", "hht", make_outputs(m, ["B"]), ag[None, :], dt, np.zeros(m.n_coordinates),
                           quantities=("displacement",), tolerance=1e-10, hht_alpha=alpha)
            assert out["status"][0] == "ok"
            ours = out["displacement"][0, :, 0], out["hinge_moment"][0, :, 0]
            off[yield_moment, alpha] = max(np.abs(ours[0] - x).max() / np.abs(x).max(),
                                           np.abs(ours[1] - moment[:, 0]).max() / np.abs(moment).max())
    elastic = 1e4 * SDOF_HINGE["yield_moment"]
    assert off[elastic, -0.05] < 1e-5 and off[elastic, -0.3] < 1e-5
    yielding = SDOF_HINGE["yield_moment"]
    assert off[yielding, -0.05] < 1e-2 and off[yielding, -0.05] < 0.3 * off[yielding, -0.3]


def test_a_study_of_a_hinged_frame_has_no_modal_settings():
    from seisframe.config._schema import StudySpec
    from seisframe.study._grid import expand_settings

    plain = expand_settings(StudySpec(), 0.01)
    hinged = expand_settings(StudySpec(), 0.01, hinged=True)
    assert {s.integrator for s in plain} - {s.integrator for s in hinged} == {"modal"}
    assert [s for s in plain if s.integrator != "modal"] == hinged
    with pytest.raises(SeisframeError, match="without plastic hinges"):
        expand_settings(StudySpec(integrators=["modal"]), 0.01, hinged=True)
