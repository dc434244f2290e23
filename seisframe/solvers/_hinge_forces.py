"""Numba kernels of the plastic hinges on the free coordinates: relative rotation, force and tangent.

A plastic hinge joins two slope groups at one node: the joint's (``a``, shared by the members rigidly
connected there, or fixed at a clamp) and the member end's own (``b``). Both slopes are written in
the frame of the member's reference axes (`seisframe.model.Model`): the global slopes are
``R(φ) a`` and ``R(φ) b`` with the member's angle φ on both sides, and a rotation common to both
vectors changes neither their cross nor their dot product, so the hinge's relative rotation is

    θ = atan2(a × b, a · b)        (`ancf`: exact for any rotation)

the rotation of the member end relative to the joint, counter-clockwise positive (OpenSees's
zeroLength from the joint node to the member's node). It is unwrapped across ±π by taking the
branch nearest the committed rotation. In `linear` and `pdelta` it is linear in the coordinates
about the reference ``a = b = (1, 0)``: ``θ = b₁ − a₁``.

The hinge's internal force on the 4 slope coordinates ``(a₀, a₁, b₀, b₁)`` is ``M ∂θ/∂q`` and its
tangent ``k_t ∂θ/∂q ∂θ/∂qᵀ + M ∂²θ/∂q²`` (the second term vanishes when θ is linear), with M and
``k_t`` from the hinge law's trial state (`seisframe.hinges.hinge_trial`). With
``∂ angle(a)/∂a = (−a₁, a₀)/|a|²``:

    ∂θ/∂a = (a₁, −a₀)/|a|²,   ∂θ/∂b = (−b₁, b₀)/|b|²,
    ∂²θ/∂a² = −H(a),  ∂²θ/∂b² = H(b),  ∂²θ/∂a∂b = 0,
    H(x) = [[2x₀x₁, x₁² − x₀²], [x₁² − x₀², −2x₀x₁]] / |x|⁴.

Every kernel loops over the hinges of ``index`` (n_h, 4): the free index of ``a₀, a₁, b₀, b₁``, −1
where a coordinate is fixed (it keeps its reference value: 1 for a stretch, 0 for a rotation). With
no hinges they do nothing.
"""
import math

import numpy as np

from ..hinges._kernels import (MOMENT, STATE, TANGENT, THETA, commit, hinge_apply_failure,  # noqa: F401
                               hinge_failure_met, hinge_newton_tangent, hinge_start, hinge_trial)
from .._jit import jit
from ._linalg import assign

__all__ = ["hinge_slopes", "hinge_rotation", "rotation_gradient", "rotation_hessian", "hinge_states",
           "start_hinges", "add_hinge_force", "add_hinge_tangent_band", "add_hinge_tangent_dense", "commit_hinges",
           "hinge_energy_step", "note_failures", "settle_failures"]

_TWO_PI = 2.0 * math.pi


@jit
def hinge_slopes(u, index, h):
    """The joint's slope a and the member end's b of hinge h at the displacement u: (a₀, a₁, b₀, b₁), 1."""
    a0 = 1.0 + (u[index[h, 0]] if index[h, 0] >= 0 else 0.0)
    a1 = u[index[h, 1]] if index[h, 1] >= 0 else 0.0
    b0 = 1.0 + (u[index[h, 2]] if index[h, 2] >= 0 else 0.0)
    b1 = u[index[h, 3]] if index[h, 3] >= 0 else 0.0
    return a0, a1, b0, b1


@jit
def hinge_rotation(u, index, linear, h, near):
    """θ of hinge h at the displacement u, rad: ``b₁ − a₁`` when `linear`, else ``atan2(a × b, a · b)``
    on the branch nearest ``near`` (the committed rotation)."""
    a0, a1, b0, b1 = hinge_slopes(u, index, h)
    if linear:
        return b1 - a1
    raw = math.atan2(a0 * b1 - a1 * b0, a0 * b0 + a1 * b1)
    return raw - _TWO_PI * math.floor((raw - near) / _TWO_PI + 0.5)


@jit
def rotation_gradient(u, index, linear, h, out):
    """``∂θ/∂(a₀, a₁, b₀, b₁)`` of hinge h into out (4,), rad."""
    if linear:
        out[0], out[1], out[2], out[3] = 0.0, -1.0, 0.0, 1.0
        return
    a0, a1, b0, b1 = hinge_slopes(u, index, h)
    ra = a0 * a0 + a1 * a1
    rb = b0 * b0 + b1 * b1
    out[0], out[1] = a1 / ra, -a0 / ra
    out[2], out[3] = -b1 / rb, b0 / rb


@jit
def rotation_hessian(u, index, linear, h, out):
    """``∂²θ/∂(a₀, a₁, b₀, b₁)²`` of hinge h into out (4, 4), rad (0 when `linear`)."""
    out.fill(0.0)
    if linear:
        return
    a0, a1, b0, b1 = hinge_slopes(u, index, h)
    ra = (a0 * a0 + a1 * a1) ** 2
    rb = (b0 * b0 + b1 * b1) ** 2
    out[0, 0] = -2.0 * a0 * a1 / ra
    out[0, 1] = out[1, 0] = -(a1 * a1 - a0 * a0) / ra
    out[1, 1] = 2.0 * a0 * a1 / ra
    out[2, 2] = 2.0 * b0 * b1 / rb
    out[2, 3] = out[3, 2] = (b1 * b1 - b0 * b0) / rb
    out[3, 3] = -2.0 * b0 * b1 / rb


@jit
def hinge_states(n_hinges):
    """Work arrays of n hinges: (committed, trial), each (n, `STATE`)."""
    return np.zeros((n_hinges, STATE)), np.zeros((n_hinges, STATE))


@jit
def start_hinges(system, u, committed, trial):
    """The hinges' committed state at the displacement u: the virgin state, then one trial to θ(u) and
    its commit (the static state's rotation, reached monotonically: exact for a static state that
    loaded each hinge along one branch, as gravity does)."""
    for h in range(system.hinge_law.shape[0]):
        hinge_start(system.hinge_law[h], system.hinge_parameters[h], committed[h])
        theta = hinge_rotation(u, system.hinge_index, system.hinge_linear, h, 0.0)
        if theta != 0.0:
            hinge_trial(system.hinge_law[h], system.hinge_parameters[h], committed[h], theta, trial[h])
            commit(trial[h], committed[h])
    assign(trial, committed)


@jit
def add_hinge_force(system, u, committed, trial, out):
    """Trial states of the hinges at u (from the committed ones) and their force ``M ∂θ/∂q`` added to out, N."""
    index = system.hinge_index
    g = np.empty(4)
    for h in range(index.shape[0]):
        theta = hinge_rotation(u, index, system.hinge_linear, h, committed[h, THETA])
        moment, _ = hinge_trial(system.hinge_law[h], system.hinge_parameters[h], committed[h], theta, trial[h])
        rotation_gradient(u, index, system.hinge_linear, h, g)
        for c in range(4):
            if index[h, c] >= 0:
                out[index[h, c]] += moment * g[c]


@jit
def _hinge_block(system, u, trial, h, g, block):
    """``k_t g gᵀ + M ∂²θ/∂q²`` of hinge h at its trial state into block (4, 4), N m."""
    rotation_gradient(u, system.hinge_index, system.hinge_linear, h, g)
    rotation_hessian(u, system.hinge_index, system.hinge_linear, h, block)
    moment, tangent = trial[h, MOMENT], hinge_newton_tangent(system.hinge_law[h], trial[h])
    for r in range(4):
        for c in range(4):
            block[r, c] = tangent * g[r] * g[c] + moment * block[r, c]


@jit
def add_hinge_tangent_band(system, u, trial, scale, band):
    """Add ``scale`` times the hinges' tangent (at their trial states) to a symmetric upper band matrix."""
    index = system.hinge_index
    g, block = np.empty(4), np.empty((4, 4))
    bandwidth = band.shape[0] - 1
    for h in range(index.shape[0]):
        _hinge_block(system, u, trial, h, g, block)
        for r in range(4):
            i = index[h, r]
            if i < 0:
                continue
            for c in range(4):
                j = index[h, c]
                if j < i or j - i > bandwidth:
                    continue
                band[j - i, i] += scale * block[r, c]


@jit
def add_hinge_tangent_dense(system, u, trial, scale, out):
    """Add ``scale`` times the hinges' tangent (at their trial states) to the dense matrix out."""
    index = system.hinge_index
    g, block = np.empty(4), np.empty((4, 4))
    for h in range(index.shape[0]):
        _hinge_block(system, u, trial, h, g, block)
        for r in range(4):
            for c in range(4):
                if index[h, r] >= 0 and index[h, c] >= 0:
                    out[index[h, r], index[h, c]] += scale * block[r, c]


@jit
def hinge_energy_step(committed, trial):
    """``Σ_h ½ (M_c + M_t)(θ_t − θ_c)``: the work done on the hinges from committed to trial, J."""
    total = 0.0
    for h in range(committed.shape[0]):
        total += 0.5 * (committed[h, MOMENT] + trial[h, MOMENT]) * (trial[h, THETA] - committed[h, THETA])
    return total


@jit
def note_failures(system, committed, trial, met):
    """Keep in ``met`` (n_hinges,) the loss of strength each hinge's trial meets
    (`seisframe.hinges.hinge_failure_met`), the largest over the trials of a step."""
    for h in range(committed.shape[0]):
        met[h] = max(met[h], hinge_failure_met(system.hinge_law[h], committed[h], trial[h]))


@jit
def settle_failures(system, committed, met):
    """Carry into the committed states the losses of strength that the trials of a failed step met
    (`note_failures`): True if there was any, and the step should be done again from its start on the
    laws as they are after it."""
    any_loss = False
    for h in range(committed.shape[0]):
        if met[h] != 0.0:
            hinge_apply_failure(system.hinge_law[h], committed[h], met[h])
            any_loss = True
    return any_loss


@jit
def commit_hinges(trial, committed):
    """Commit every hinge's trial state (a converged step)."""
    for h in range(trial.shape[0]):
        commit(trial[h], committed[h])
