"""The explicit central-difference stepper, on the consistent mass matrix.

    (M/Δt² + C/(2Δt)) u₊ = Q − M ι a_g − f(u) + M (2u − u₋)/Δt² + C u₋/(2Δt)

Second order; stable for ``Δt < 2/ω_max`` (undamped), where the axial modes set ω_max. The caller
refuses a larger step unless the user forces it (`critical_step`).
"""
import numpy as np

from ._forces import internal_force
from ._implicit import FAILED, OK, initial_acceleration
from ._linalg import band_add, band_ldlt_factor, band_ldlt_solve, band_matvec_add
from ._record import divergence_code, effective_load, is_diverged, mark_lost, record_state
from .._jit import jit

__all__ = ["central_difference_run"]


@jit
def central_difference_run(system, outputs, ground_acceleration, dt, u0, v0, displacement, velocity,
                           acceleration, reaction):
    """One dynamic run by central difference; arguments and return code as `implicit_run`."""
    n = u0.shape[0]
    u = u0.copy()
    a = np.empty(n)
    if not initial_acceleration(system, u, v0, ground_acceleration[0], a):
        mark_lost(0, displacement, velocity, acceleration, reaction)
        return FAILED
    previous = np.empty(n)
    for i in range(n):
        previous[i] = u[i] - dt * v0[i] + 0.5 * dt * dt * a[i]
    lhs = np.empty_like(system.mass)
    band_add(system.mass, 1.0 / (dt * dt), system.damping, 0.5 / dt, lhs)
    if not band_ldlt_factor(lhs, lhs):
        mark_lost(0, displacement, velocity, acceleration, reaction)
        return FAILED
    rhs, work, following, v = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    n_steps = ground_acceleration.shape[0] - 1
    for step in range(n_steps + 1):
        effective_load(system, ground_acceleration[step], rhs)
        internal_force(u, system.stiffness, system.nonlinear, system.position_index, system.chord,
                       system.length, system.rigidity, work)
        for i in range(n):
            rhs[i] -= work[i]
            work[i] = (2.0 * u[i] - previous[i]) / (dt * dt)
        band_matvec_add(system.mass, work, 1.0, rhs)
        band_matvec_add(system.damping, previous, 0.5 / dt, rhs)
        band_ldlt_solve(lhs, rhs, following)
        if step % outputs.every == 0:
            for i in range(n):
                v[i] = (following[i] - previous[i]) / (2.0 * dt)
                a[i] = (following[i] - 2.0 * u[i] + previous[i]) / (dt * dt)
            record_state(system, outputs, step // outputs.every, u, v, a, ground_acceleration[step],
                         displacement, velocity, acceleration, reaction)
        previous, u, following = u, following, previous
        if is_diverged(u, system.divergence_limit):
            k = (step + 1) // outputs.every + ((step + 1) % outputs.every > 0)
            mark_lost(min(k, displacement.shape[0]), displacement, velocity, acceleration, reaction)
            return divergence_code(u)
    return OK
