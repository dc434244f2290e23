"""Implicit steppers: Newmark average acceleration and HHT-α, with Newton on the tangent for `ancf`.

HHT-α (Hilber, Hughes, Taylor 1977), α in [−1/3, 0], ``γ = 1/2 − α``, ``β = (1 − α)²/4``:

    M a₁ + (1 + α)(C v₁ + f(u₁) − F₁) − α (C v₀ + f(u₀) − F₀) = 0

α = 0 is Newmark's average acceleration (trapezoidal) rule: second order, no numerical damping;
α < 0 damps the high (axial, slope-stretch) modes and stays second order.
"""
import math

import numpy as np

from ._forces import add_axial_tangent_band, internal_force, largest_chord_strain
from ._linalg import band_add, band_ldlt_factor, band_ldlt_solve, band_matvec, band_matvec_add
from ._record import divergence_code, effective_load, is_diverged, mark_lost, record_state
from .._jit import jit

__all__ = ["hht_parameters", "implicit_run", "initial_acceleration"]

OK, DIVERGED, FAILED, NON_FINITE = 0, 1, 2, 3
"""Return codes: diverged is a runaway displacement, non-finite a state with NaN or inf (both the
status `diverged`); failed: Newton did not converge, or a matrix was singular."""


def hht_parameters(alpha):
    """Newmark's (γ, β) of HHT-α: ``γ = 1/2 − α``, ``β = (1 − α)²/4``."""
    return 0.5 - alpha, 0.25 * (1.0 - alpha) ** 2





@jit
def _force(system, u, out):
    internal_force(u, system.stiffness, system.nonlinear, system.position_index, system.chord, system.length,
                   system.rigidity, out)


@jit
def initial_acceleration(system, u, v, ground_acceleration, out):
    """Solve ``M a = Q − M ι a_g − C v − f(u)`` for the starting acceleration a (m/s^2). False if M is singular."""
    n = u.shape[0]
    rhs = np.empty(n)
    force = np.empty(n)
    effective_load(system, ground_acceleration, rhs)
    _force(system, u, force)
    for i in range(n):
        rhs[i] -= force[i]
    band_matvec_add(system.damping, v, -1.0, rhs)
    factor = np.empty_like(system.mass)
    if not band_ldlt_factor(system.mass, factor):
        return False
    band_ldlt_solve(factor, rhs, out)
    return True


@jit
def _jacobian(system, u, c_mass, c_damping, c_stiffness, out):
    """``out = c_mass M + c_damping C + c_stiffness K_t(u)`` in band storage, then LDLᵀ in place."""
    band_add(system.mass, c_mass, system.damping, c_damping, out)
    band_add(out, 1.0, system.stiffness, c_stiffness, out)
    if system.nonlinear:
        add_axial_tangent_band(u, system.position_index, system.chord, system.length, system.rigidity,
                               c_stiffness, out)
    return band_ldlt_factor(out, out)


@jit
def newton_done(size, previous, tolerance, scale, rounding):
    """Newton has converged: the residual is below tolerance x force level, or it has stalled (no
    longer halves) at its rounding floor: below √tolerance x force level, or below ``rounding``, the
    rounding of the axial force, which on a stiff, light frame exceeds tolerance x force level."""
    if size <= tolerance * scale:
        return True
    return size > 0.5 * previous and size <= max(math.sqrt(tolerance) * scale, rounding)


@jit
def _norm(x):
    """Largest |x_i|; NaN if x holds a NaN (``max`` would skip it, and Newton accept a NaN residual)."""
    m = 0.0
    for i in range(x.shape[0]):
        a = abs(x[i])
        if a != a:
            return a
        m = max(m, a)
    return m


@jit
def implicit_run(system, outputs, ground_acceleration, dt, alpha, u0, v0, tolerance, max_iterations,
                 displacement, velocity, acceleration, reaction, newton):
    """One dynamic run by HHT-α (α = 0: Newmark average acceleration).

    Parameters
    ----------
    system : System
        The frame's arrays.
    outputs : Outputs
        What to record.
    ground_acceleration : ndarray (n_steps + 1,)
        a_g at t = k dt, m/s^2.
    dt : float
        Step, s.
    alpha : float
        HHT α in [−1/3, 0].
    u0, v0 : ndarray (n,)
        Initial displacement (m) and velocity (m/s) relative to the ground.
    tolerance : float
        Newton stops when the residual is below tolerance times the force level.
    max_iterations : int
        Newton iterations a step may take before the run is marked failed.
    displacement, velocity, acceleration : ndarray (n_records, n_outputs)
        Filled with relative displacement, relative velocity and absolute acceleration.
    reaction : ndarray (n_records, n_reaction_rows)
        Filled with support forces, N.
    newton : ndarray (2,) or (3,)
        Receives, for `ancf`, the most Newton updates a step took and the worst residual accepted,
        relative to the force level (above `tolerance` where Newton stalled at its rounding floor), and
        (with a third entry) the largest chord strain of an element over the run's steps.

    Returns
    -------
    int
        0 ok, 1 diverged (runaway displacement), 2 failed (Newton or a singular matrix), 3 diverged
        (non-finite state).
    """
    n = u0.shape[0]
    gamma = 0.5 - alpha
    beta = 0.25 * (1.0 - alpha) ** 2
    c0 = 1.0 / (beta * dt * dt)
    c1 = gamma / (beta * dt)
    c2 = 1.0 / (2.0 * beta) - 1.0
    u, v, a = u0.copy(), v0.copy(), np.empty(n)
    if not initial_acceleration(system, u, v, ground_acceleration[0], a):
        mark_lost(0, displacement, velocity, acceleration, reaction)
        return FAILED
    record_state(system, outputs, 0, u, v, a, ground_acceleration[0], displacement, velocity, acceleration, reaction)
    if system.nonlinear and newton.shape[0] > 2:
        newton[2] = max(newton[2], largest_chord_strain(u, system.position_index, system.chord, system.length))
    u1, v1, a1 = np.empty(n), np.empty(n), np.empty(n)
    force, load, old = np.empty(n), np.empty(n), np.empty(n)
    residual, delta, work = np.empty(n), np.empty(n), np.empty(n)
    jacobian = np.empty_like(system.mass)
    if not system.nonlinear and not _jacobian(system, u, c0, (1 + alpha) * c1, 1 + alpha, jacobian):
        mark_lost(0, displacement, velocity, acceleration, reaction)
        return FAILED
    _force(system, u, force)
    n_steps = ground_acceleration.shape[0] - 1
    for step in range(1, n_steps + 1):
        if alpha != 0.0:  # old = C v0 + f(u0) − F0
            effective_load(system, ground_acceleration[step - 1], load)
            band_matvec(system.damping, v, old)
            for i in range(n):
                old[i] += force[i] - load[i]
        effective_load(system, ground_acceleration[step], load)
        for i in range(n):
            u1[i] = u[i] + dt * v[i] + 0.5 * dt * dt * a[i]
        converged = False
        previous = np.inf
        for iteration in range(max_iterations):
            for i in range(n):
                a1[i] = c0 * (u1[i] - u[i] - dt * v[i]) - c2 * a[i]
                v1[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i])
            _force(system, u1, force)
            band_matvec(system.damping, v1, work)
            for i in range(n):
                residual[i] = (1.0 + alpha) * (work[i] + force[i] - load[i])
                if alpha != 0.0:
                    residual[i] -= alpha * old[i]
            band_matvec(system.mass, a1, work)
            scale = max(_norm(work), _norm(force), _norm(load), 1e-300)
            for i in range(n):
                residual[i] += work[i]
            if system.nonlinear:
                size = _norm(residual)
                if not math.isfinite(size):  # a non-finite load or state: no Newton can mend it
                    mark_lost(step // outputs.every + (step % outputs.every > 0), displacement, velocity,
                              acceleration, reaction)
                    return NON_FINITE
                if newton_done(size, previous, tolerance, scale, system.force_rounding):
                    converged = True
                    newton[0] = max(newton[0], iteration)
                    newton[1] = max(newton[1], size / scale)
                    break
                previous = size
                if not _jacobian(system, u1, c0, (1 + alpha) * c1, 1 + alpha, jacobian):
                    break
            band_ldlt_solve(jacobian, residual, delta)
            for i in range(n):
                u1[i] -= delta[i]
            if not system.nonlinear:  # one exact solve; bring a, v and f up to the solution
                for i in range(n):
                    a1[i] = c0 * (u1[i] - u[i] - dt * v[i]) - c2 * a[i]
                    v1[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i])
                if alpha != 0.0:
                    _force(system, u1, force)
                converged = True
                break
        u, u1 = u1, u
        v, v1 = v1, v
        a, a1 = a1, a
        if is_diverged(u, system.divergence_limit):
            mark_lost(step // outputs.every + (step % outputs.every > 0), displacement, velocity, acceleration, reaction)
            return divergence_code(u)
        if not converged:
            mark_lost(step // outputs.every + (step % outputs.every > 0), displacement, velocity, acceleration, reaction)
            return FAILED
        if system.nonlinear and newton.shape[0] > 2:
            newton[2] = max(newton[2], largest_chord_strain(u, system.position_index, system.chord, system.length))
        if step % outputs.every == 0:
            record_state(system, outputs, step // outputs.every, u, v, a, ground_acceleration[step], displacement,
                         velocity, acceleration, reaction)
    return OK
