"""Numba kernels for the forces of the paper's element on the free coordinates.

The internal force is ``K u + F_ax(u)``: a banded matrix product, plus, for the `ancf` formulation,
the chord-strain axial force of every element (paper eq. 8-10, with the ``− l`` the seed drops):
``F = (EA ε / l_d) [−d, +d]`` on the position coordinates, ``d = r_B − r_A``, ``ε = (l_d − l) / l``.
For the `linear` formulation ``K`` already holds the axial tangent at the reference configuration.
"""
import math

import numpy as np

from ._linalg import band_matvec
from .._jit import jit

__all__ = ["add_axial_force", "add_axial_tangent_band", "add_axial_tangent_dense", "internal_force", "largest_chord_strain"]




@jit
def _chord(u, index, chord, e):
    """Current chord r_B − r_A of element e, m (displacement of a fixed coordinate is 0)."""
    d0 = chord[e, 0]
    d1 = chord[e, 1]
    if index[e, 2] >= 0:
        d0 += u[index[e, 2]]
    if index[e, 0] >= 0:
        d0 -= u[index[e, 0]]
    if index[e, 3] >= 0:
        d1 += u[index[e, 3]]
    if index[e, 1] >= 0:
        d1 -= u[index[e, 1]]
    return d0, d1


@jit
def largest_chord_strain(u, position_index, chord, length):
    """The largest |ε| = |l_d / l − 1| of the elements at the displacement u, 1."""
    worst = 0.0
    for e in range(length.shape[0]):
        d0, d1 = _chord(u, position_index, chord, e)
        worst = max(worst, abs(math.sqrt(d0 * d0 + d1 * d1) / length[e] - 1.0))
    return worst


@jit
def add_axial_force(u, position_index, target_index, chord, length, rigidity, out):
    """Add the axial force of every element to ``out`` (N).

    Parameters
    ----------
    u : ndarray (n,)
        Displacements of the free coordinates, m and 1.
    position_index : ndarray (n_el, 4) of int
        Free index of x_A, y_A, x_B, y_B (−1 where fixed): where the displacement is read.
    target_index : ndarray (n_el, 4) of int
        Where each force component goes in ``out`` (−1: nowhere). Pass `position_index` for the
        free coordinates, or the reaction rows for the support forces.
    chord : ndarray (n_el, 2)
        Reference chords, m.
    length, rigidity : ndarray (n_el,)
        l (m) and EA (N).
    out : ndarray
        Accumulates the forces.
    """
    for e in range(length.shape[0]):
        d0, d1 = _chord(u, position_index, chord, e)
        current = math.sqrt(d0 * d0 + d1 * d1)
        factor = rigidity[e] * (current - length[e]) / (length[e] * current)
        f0 = factor * d0
        f1 = factor * d1
        if target_index[e, 0] >= 0:
            out[target_index[e, 0]] -= f0
        if target_index[e, 1] >= 0:
            out[target_index[e, 1]] -= f1
        if target_index[e, 2] >= 0:
            out[target_index[e, 2]] += f0
        if target_index[e, 3] >= 0:
            out[target_index[e, 3]] += f1


@jit
def _block2():
    return np.empty((2, 2))


@jit
def _tangent_block(u, position_index, chord, length, rigidity, e, block):
    """The 2x2 axial tangent ``(EA/l) n nᵀ + (EA ε / l_d)(I − n nᵀ)`` of element e into block."""
    d0, d1 = _chord(u, position_index, chord, e)
    current = math.sqrt(d0 * d0 + d1 * d1)
    n0 = d0 / current
    n1 = d1 / current
    along = rigidity[e] / length[e]
    across = rigidity[e] * (current - length[e]) / (length[e] * current)
    block[0, 0] = along * n0 * n0 + across * (1.0 - n0 * n0)
    block[0, 1] = (along - across) * n0 * n1
    block[1, 0] = block[0, 1]
    block[1, 1] = along * n1 * n1 + across * (1.0 - n1 * n1)


@jit
def add_axial_tangent_dense(u, position_index, chord, length, rigidity, scale, out):
    """Add ``scale`` times the axial tangent stiffness (N/m) to the dense matrix ``out``."""
    k = _block2()
    for e in range(length.shape[0]):
        _tangent_block(u, position_index, chord, length, rigidity, e, k)
        for a in range(4):
            i = position_index[e, a]
            if i < 0:
                continue
            for b in range(4):
                j = position_index[e, b]
                if j < 0:
                    continue
                sign = 1.0 if (a < 2) == (b < 2) else -1.0
                out[i, j] += scale * sign * k[a % 2, b % 2]


@jit
def add_axial_tangent_band(u, position_index, chord, length, rigidity, scale, band):
    """Add ``scale`` times the axial tangent stiffness (N/m) to a symmetric upper band matrix."""
    k = _block2()
    bandwidth = band.shape[0] - 1
    for e in range(length.shape[0]):
        _tangent_block(u, position_index, chord, length, rigidity, e, k)
        for a in range(4):
            i = position_index[e, a]
            if i < 0:
                continue
            for b in range(4):
                j = position_index[e, b]
                if j < i or j - i > bandwidth:
                    continue
                sign = 1.0 if (a < 2) == (b < 2) else -1.0
                band[j - i, i] += scale * sign * k[a % 2, b % 2]


@jit
def internal_force(u, stiffness_band, nonlinear, position_index, chord, length, rigidity, out):
    """``out = K u (+ F_ax(u) when nonlinear)``, N."""
    band_matvec(stiffness_band, u, out)
    if nonlinear:
        add_axial_force(u, position_index, position_index, chord, length, rigidity, out)
