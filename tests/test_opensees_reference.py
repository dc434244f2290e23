"""Checks of the OpenSeesPy reference (tests/opensees_reference.py) against
closed forms and an independent numpy assembly, before anything in seisframe
is compared with it."""

import math
import os
import sys

import numpy as np
import pytest

import openseespy.opensees  # noqa: F401  (a reference: missing, it fails the suite; it needs libblas3, liblapack3)
from scipy.integrate import solve_ivp  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opensees_reference as ref  # noqa: E402

STEEL = dict(E=2.05e11, rho=7850.0)
B_, H_ = 0.05, 0.10  # rectangular section, m
RECT = dict(A=B_ * H_, I=B_ * H_**3 / 12.0)


def member(a, b, n_el, **over):
    d = {"from": a, "to": b, **STEEL, **RECT, "elements": n_el}
    d.update(over)
    return d


def beam_frame(L, n_el, supports, **over):
    return {
        "nodes": {"A": (0.0, 0.0), "B": (L, 0.0)},
        "members": [member("A", "B", n_el, **over)],
        "supports": supports,
        "hinges": [],
        "masses": {},
    }


def eb_freq(beta_L, L, E, I, rho, A):
    return beta_L**2 / L**2 * math.sqrt(E * I / (rho * A)) / (2.0 * math.pi)


def portal_frame():
    m = dict(E=2.05e11, A=5e-3, I=5e-5, rho=7850.0, elements=4)
    return {
        "nodes": {"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
        "members": [dict(m, **{"from": "A", "to": "B"}),
                    dict(m, **{"from": "B", "to": "C"}),
                    dict(m, **{"from": "C", "to": "D"})],
        "supports": {"A": "fixed", "D": "pinned"},
        "hinges": [],
        "masses": {"B": 500.0},
    }


# ----------------------------------------------------------------- closed forms

def test_cantilever_first_three_bending_frequencies():
    L = 2.0
    f = ref.frequencies(beam_frame(L, 16, {"A": "fixed"}), 3)
    exact = [eb_freq(bl, L, STEEL["E"], RECT["I"], STEEL["rho"], RECT["A"])
             for bl in (1.8751, 4.6941, 7.8548)]
    np.testing.assert_allclose(f, exact, rtol=1e-3)


def test_simply_supported_first_frequency():
    L = 2.0
    f = ref.frequencies(beam_frame(L, 16, {"A": "pinned", "B": "roller"}), 1)
    exact = math.pi**2 / L**2 * math.sqrt(STEEL["E"] * RECT["I"] / (STEEL["rho"] * RECT["A"])) / (2 * math.pi)
    assert f[0] == pytest.approx(exact, rel=1e-3)


def test_midspan_hinge_fixed_fixed_beam():
    # Fixed-hinge-fixed beam of span 2a: symmetric mode = two free cantilevers
    # (beta a = 1.8751), antisymmetric mode = two fixed-pinned beams (3.9266).
    a = 2.0
    frame = {
        "nodes": {"A": (0.0, 0.0), "H": (a, 0.0), "B": (2 * a, 0.0)},
        "members": [member("A", "H", 8), member("H", "B", 8)],
        "supports": {"A": "fixed", "B": "fixed"},
        "hinges": ["H"],
        "masses": {},
    }
    f = ref.frequencies(frame, 2)
    exact = [eb_freq(bl, a, STEEL["E"], RECT["I"], STEEL["rho"], RECT["A"])
             for bl in (1.875104, 3.926602)]
    np.testing.assert_allclose(f, exact, rtol=1e-3)
    # without the hinge it is the clamped-clamped beam of span 2a (4.7300)
    frame["hinges"] = []
    f0 = ref.frequencies(frame, 1)
    assert f0[0] == pytest.approx(
        eb_freq(4.730041, 2 * a, STEEL["E"], RECT["I"], STEEL["rho"], RECT["A"]), rel=1e-3)


# ------------------------------------------------------------------- SDOF case

SD_L, SD_E, SD_I, SD_M = 3.0, 2.05e11, 5e-5, 1.0e4


def sdof_frame():
    return {
        "nodes": {"A": (0.0, 0.0), "B": (0.0, SD_L)},
        "members": [{"from": "A", "to": "B", "E": SD_E, "A": 5e-3, "I": SD_I,
                     "rho": 1e-3, "elements": 4}],
        "supports": {"A": "fixed"},
        "hinges": [],
        "masses": {"B": SD_M},
    }


def sdof_k():
    return 3.0 * SD_E * SD_I / SD_L**3


def test_sdof_frequency():
    f = ref.frequencies(sdof_frame(), 1)
    assert f[0] == pytest.approx(math.sqrt(sdof_k() / SD_M) / (2 * math.pi), rel=1e-3)


@pytest.mark.parametrize("kind", ["mass", "stiffness"])
def test_sdof_harmonic_ground_motion(kind):
    k, m, zeta = sdof_k(), SD_M, 0.05
    w = math.sqrt(k / m)
    alpha, beta = (2 * zeta * w, 0.0) if kind == "mass" else (0.0, 2 * zeta / w)
    a0, Om = 2.0, 2 * math.pi * 1.5
    dt, n = 0.002, 3000
    t = np.arange(n + 1) * dt
    ag = a0 * np.sin(Om * t)
    out = ref.linear_ground_motion(sdof_frame(), ag, dt, n, alpha=alpha, beta=beta,
                                   record_nodes=("B",))
    u = out["displacement"]["B"]
    assert out["time"].shape == (n + 1,)
    assert u.shape == (n + 1, 2)
    assert out["seconds"] > 0.0
    np.testing.assert_allclose(out["time"], t)

    c = 2 * zeta * w * m
    sol = solve_ivp(lambda tt, y: [y[1], (-c * y[1] - k * y[0]) / m - a0 * math.sin(Om * tt)],
                    (0.0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-14, method="DOP853")
    uref = sol.y[0]
    peak = np.abs(uref).max()
    assert np.abs(u[:, 0] - uref).max() < 0.01 * peak
    assert np.abs(u[:, 1]).max() < 1e-6 * peak


def test_gravity_static_offset_is_held():
    # horizontal cantilever under self weight + tip mass, no ground motion
    L, g, mt = 2.0, 9.81, 50.0
    frame = beam_frame(L, 16, {"A": "fixed"})
    frame["masses"] = {"B": mt}
    q = STEEL["rho"] * RECT["A"] * g
    EI = STEEL["E"] * RECT["I"]
    exact = -(q * L**4 / (8 * EI) + mt * g * L**3 / (3 * EI))
    n = 50
    out = ref.linear_ground_motion(frame, np.zeros(n + 1), 0.01, n, gravity=g,
                                   record_nodes=("B",))
    uy = out["displacement"]["B"][:, 1]
    np.testing.assert_allclose(uy, exact, rtol=1e-6)

# ------------------------------------- independent numpy model (same mesh)
# Written from the textbook matrices, not from opensees_reference, so that it
# checks the OpenSees model (supports, hinges, mass, damping, excitation).

def numpy_model(frame):
    """Returns (K, M, mr, dofs): K and M on the free DOFs; mr is the
    earthquake load per unit ground acceleration, M[free, :] @ r over *all*
    DOFs (consistent element mass couples free DOFs to the moving supports);
    dofs maps node name -> (position of x, position of y) in the free vector.
    Hinge nodes: each further member end gets its own rotation DOF and
    shares x, y with the node."""
    ndof = 0
    node_dofs = {}
    for nm, p in frame["nodes"].items():
        node_dofs[nm] = [ndof, ndof + 1, ndof + 2]
        ndof += 3
    hinges, used = set(frame.get("hinges", [])), set()

    def end(nm):
        nonlocal ndof
        if nm in hinges and nm in used:
            ndof += 1
            return [node_dofs[nm][0], node_dofs[nm][1], ndof - 1]
        used.add(nm)
        return node_dofs[nm]

    elems = []
    for mem in frame["members"]:
        pa = np.array(frame["nodes"][mem["from"]], float)
        pb = np.array(frame["nodes"][mem["to"]], float)
        n_el = mem["elements"]
        chain = [end(mem["from"])]
        for kk in range(1, n_el):
            chain.append([ndof, ndof + 1, ndof + 2])
            ndof += 3
        chain.append(end(mem["to"]))
        for kk in range(n_el):
            elems.append((chain[kk] + chain[kk + 1], pa + kk / n_el * (pb - pa),
                          pa + (kk + 1) / n_el * (pb - pa), mem))
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    rx = np.zeros(ndof)
    for dofs, p1, p2, mem in elems:
        d = p2 - p1
        L = np.hypot(*d)
        c, s = d / L
        E, A, I = mem["E"], mem["A"], mem["I"]
        ea, ei = E * A / L, E * I / L**3
        kl = np.zeros((6, 6))
        kl[np.ix_([0, 3], [0, 3])] = ea * np.array([[1, -1], [-1, 1]])
        kl[np.ix_([1, 2, 4, 5], [1, 2, 4, 5])] = ei * np.array(
            [[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
             [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
        mm = mem["rho"] * A * L / 420.0
        ml = np.zeros((6, 6))
        ml[np.ix_([0, 3], [0, 3])] = mm * np.array([[140, 70], [70, 140]])
        ml[np.ix_([1, 2, 4, 5], [1, 2, 4, 5])] = mm * np.array(
            [[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
             [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
        r = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
        T = np.zeros((6, 6))
        T[:3, :3] = T[3:, 3:] = r
        K[np.ix_(dofs, dofs)] += T.T @ kl @ T
        M[np.ix_(dofs, dofs)] += T.T @ ml @ T
        rx[dofs[0]] = rx[dofs[3]] = 1.0
    for nm, m in frame.get("masses", {}).items():
        M[node_dofs[nm][0], node_dofs[nm][0]] += m
        M[node_dofs[nm][1], node_dofs[nm][1]] += m
        rx[node_dofs[nm][0]] = 1.0
    fixmap = {"fixed": (0, 1, 2), "pinned": (0, 1), "roller": (1,)}
    fixed = {node_dofs[nm][q] for nm, kind in frame["supports"].items() for q in fixmap[kind]}
    free = [q for q in range(ndof) if q not in fixed]
    pos = {q: p for p, q in enumerate(free)}
    dofs = {nm: (pos.get(d[0]), pos.get(d[1])) for nm, d in node_dofs.items()}
    return K[np.ix_(free, free)], M[np.ix_(free, free)], M[free, :] @ rx, dofs


def numpy_newmark(K, M, C, p, dt):
    """Average-acceleration Newmark from rest with zero initial
    acceleration (OpenSees does not solve a0 from equilibrium); p is
    (n_steps+1, ndof)."""
    u = np.zeros(len(K))
    v = np.zeros_like(u)
    a = np.zeros_like(u)
    keff = K + 2.0 / dt * C + 4.0 / dt**2 * M
    out = [u.copy()]
    for k in range(1, len(p)):
        rhs = p[k] + M @ (4 / dt**2 * u + 4 / dt * v + a) + C @ (2 / dt * u + v)
        un = np.linalg.solve(keff, rhs)
        vn = 2 / dt * (un - u) - v
        a = 4 / dt**2 * (un - u) - 4 / dt * v - a
        u, v = un, vn
        out.append(u.copy())
    return np.array(out)


def hinged_portal():
    f = portal_frame()
    f["hinges"] = ["C"]          # beam pinned to the right column at C
    f["masses"] = {"B": 500.0, "C": 300.0}
    return f


@pytest.mark.parametrize("make", [portal_frame, hinged_portal], ids=["portal", "hinged"])
def test_portal_frequencies_match_numpy_assembly(make):
    frame = make()
    f = ref.frequencies(frame, 4)
    print(f"{make.__name__} frequencies (Hz):", ", ".join(f"{x:.6f}" for x in f))
    from scipy.linalg import eigh
    K, M, _, _ = numpy_model(frame)
    lam = eigh(K, M, eigvals_only=True)[:4]
    np.testing.assert_allclose(f, np.sqrt(lam) / (2 * math.pi), rtol=1e-7)


def _portal_histories(frame, alpha, beta, excitation="nodal"):
    dt, n = 0.005, 401
    t = np.arange(n + 1) * dt
    # ag[0] != 0 and ag[-1] != 0 on purpose (initial-state and end-of-series handling)
    ag = 3.0 * np.sin(2 * math.pi * 2.3 * t + 0.5) + 0.5
    out = ref.linear_ground_motion(frame, ag, dt, n, alpha=alpha, beta=beta,
                                   record_nodes=("B", "C"), excitation=excitation)
    K, M, mr, dofs = numpy_model(frame)
    U = numpy_newmark(K, M, alpha * M + beta * K, -np.outer(ag, mr), dt)
    want = {nm: U[:, list(dofs[nm])] for nm in ("B", "C")}
    return out, want


@pytest.mark.parametrize("make", [portal_frame, hinged_portal], ids=["portal", "hinged"])
@pytest.mark.parametrize("alpha,beta", [(0.0, 0.0), (0.8, 0.0), (0.0, 0.002), (0.8, 0.002)])
def test_portal_transient_matches_numpy_newmark(make, alpha, beta):
    # pins damping (C = alpha*M + beta*K on all mass), excitation, hinges
    out, want = _portal_histories(make(), alpha, beta)
    for nm in ("B", "C"):
        got = out["displacement"][nm]
        assert got.shape == want[nm].shape
        assert np.abs(got - want[nm]).max() < 1e-8 * np.abs(want[nm]).max()


def test_uniform_excitation_equals_nodal_for_lumped_mass_only():
    # UniformExcitation is right for nodal masses (element mass ~0 here)
    ag = 2.0 * np.sin(2 * math.pi * 1.5 * np.arange(501) * 0.002)
    a = ref.linear_ground_motion(sdof_frame(), ag, 0.002, 500, excitation="uniform")
    b = ref.linear_ground_motion(sdof_frame(), ag, 0.002, 500, excitation="nodal")
    ua, ub = a["displacement"]["B"], b["displacement"]["B"]
    assert np.abs(ua - ub).max() < 1e-9 * np.abs(ub).max()


@pytest.mark.xfail(strict=False, reason="OpenSees 3.7.1 ElasticBeam2d applies the element-mass "
                   "inertia load twice under UniformExcitation (element mass sees 2*ag)")
def test_uniform_excitation_with_element_mass():
    out, want = _portal_histories(portal_frame(), 0.8, 0.002, excitation="uniform")
    got = out["displacement"]["B"]
    assert np.abs(got - want["B"]).max() < 1e-6 * np.abs(want["B"]).max()
