"""Modal superposition for the `linear` formulation, stepped exactly for piecewise-linear input.

On m mass-normalised modes Φ (``ΦᵀMΦ = I``, ``ΦᵀKΦ = Ω²``) the state ``x = [η, η̇]`` obeys
``ẋ = A x + B p(t)`` with ``p = [1, a_g]`` (the static load and the ground acceleration):

    A = [[0, I], [−Ω², −ΦᵀCΦ]],   B = [[0, 0], [ΦᵀQ, −ΦᵀMι]]

``ΦᵀCΦ`` need not be diagonal (C = αM + βK_b is not proportional to K = K_b + K_ax), and is kept whole.
With a_g linear within a step (as records are), the step is exact (the Nigam-Jennings idea for a
coupled system): ``x₊ = E₁₁ x + E₁₂ p + E₁₃ (p₊ − p)/Δt`` with E the exponential of
``[[A, B, 0], [0, 0, I], [0, 0, 0]] Δt``. The only error is the truncation to m modes.

The modes vibrate about the static state ``u_s = K⁻¹Q`` (the wrapper passes Q = 0 here and u_s as the
kernel's offset), so a frame at rest stays at its static displacement and its reactions carry the
whole weight whatever m is: the truncated modes keep their static part instead of losing it. A
mechanism (K singular) has no static state; its load then enters through ΦᵀQ as above.
"""
import numpy as np

from ._record import divergence_code, is_diverged, record_state
from .._jit import jit

__all__ = ["modal_operators", "modal_run"]


def modal_operators(modes, mass, damping, stiffness, load, ground_influence, dt):
    """The transition matrices of one step.

    Parameters
    ----------
    modes : ndarray (n, m)
        Mass-normalised mode shapes.
    mass, damping, stiffness : ndarray (n, n)
        M, C, K (dense).
    load, ground_influence : ndarray (n,)
        Q (N) and M ι (kg).
    dt : float
        Step, s.

    Returns
    -------
    tuple of ndarray
        E11 (2m, 2m), E12 (2m, 2), E13 (2m, 2) and the acceleration map: ``η̈ = G x + H p`` with
        G (m, 2m) and H (m, 2).
    """
    from scipy.linalg import expm  # on use: only the modal integrator needs it

    m = modes.shape[1]
    stiff = modes.T @ stiffness @ modes
    damp = modes.T @ damping @ modes
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-stiff, -damp]])
    B = np.zeros((2 * m, 2))
    B[m:, 0] = modes.T @ load
    B[m:, 1] = -(modes.T @ ground_influence)
    big = np.zeros((2 * m + 4, 2 * m + 4))
    big[: 2 * m, : 2 * m] = A
    big[: 2 * m, 2 * m: 2 * m + 2] = B
    big[2 * m: 2 * m + 2, 2 * m + 2:] = np.eye(2)
    E = expm(big * dt)
    E11 = E[: 2 * m, : 2 * m]
    E12 = E[: 2 * m, 2 * m: 2 * m + 2]
    E13 = E[: 2 * m, 2 * m + 2:] / dt
    return (np.ascontiguousarray(E11), np.ascontiguousarray(E12), np.ascontiguousarray(E13),
            np.ascontiguousarray(A[m:]), np.ascontiguousarray(B[m:]))


@jit
def modal_run(system, outputs, ground_acceleration, modes, E11, E12, E13, G, H, x0, offset, displacement, velocity,
              acceleration, reaction):
    """One dynamic run by exact modal stepping; records and return code as `implicit_run`.

    The displacement is ``offset + Φ η`` (m): the modes vibrate about `offset`, the static state under
    the load, whose part in the truncated modes is thus kept (static), not dropped.
    """
    n, m = modes.shape
    x, following = x0.copy(), np.empty(2 * m)
    p, q = np.empty(2), np.empty(2)
    u, v, a, eta_dd = np.empty(n), np.empty(n), np.empty(n), np.empty(m)
    n_steps = ground_acceleration.shape[0] - 1
    for step in range(n_steps + 1):
        p[0] = 1.0
        p[1] = ground_acceleration[step]
        if step % outputs.every == 0:
            for j in range(m):
                eta_dd[j] = H[j, 0] * p[0] + H[j, 1] * p[1]
                for k in range(2 * m):
                    eta_dd[j] += G[j, k] * x[k]
            for i in range(n):
                u[i] = offset[i]
                v[i] = a[i] = 0.0
                for j in range(m):
                    u[i] += modes[i, j] * x[j]
                    v[i] += modes[i, j] * x[m + j]
                    a[i] += modes[i, j] * eta_dd[j]
            if is_diverged(u, system.divergence_limit):
                return divergence_code(u)
            record_state(system, outputs, step // outputs.every, u, v, a, p[1], displacement, velocity,
                         acceleration, reaction)
        if step == n_steps:
            break
        q[0] = 0.0
        q[1] = ground_acceleration[step + 1] - p[1]
        for k in range(2 * m):
            total = 0.0
            for j in range(2 * m):
                total += E11[k, j] * x[j]
            following[k] = total + E12[k, 0] * p[0] + E12[k, 1] * p[1] + E13[k, 0] * q[0] + E13[k, 1] * q[1]
        x, following = following, x
    return 0
