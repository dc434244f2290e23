"""The plain arrays a stepper kernel needs, gathered from a model, a formulation and a damping."""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from ._linalg import to_band

__all__ = ["System", "make_system", "Outputs", "make_outputs"]

System = namedtuple("System", [
    "mass", "damping", "stiffness", "nonlinear", "position_index", "chord", "length", "rigidity",
    "load", "ground_influence", "reaction_mass", "reaction_damping", "reaction_stiffness",
    "reaction_index", "reaction_ground", "reaction_load", "divergence_limit", "force_rounding",
])
System.__doc__ = """Arrays of one frame for the kernels: bands (b+1, n) of M (kg), C (N s/m) and K
(N/m: K_b for `ancf`, K_b + K_ax(q0) for `linear`), the element table for the axial force, Q (N), M ι
(kg), the rows that give the support reactions, the displacement beyond which a run diverged (m), and
a bound on the rounding of the axial force (N): the chord length is known to ~eps x the coordinates,
so the force to ~eps x |q| x EA/l; Newton accepts a residual that has stalled below it."""

Outputs = namedtuple("Outputs", ["index", "ground", "every"])
Outputs.__doc__ = """What a kernel records: the free index of each output coordinate (−1: fixed), 1
where its absolute acceleration includes a_g (the x ones), and the step between records."""


def _band(matrix, bandwidth):
    out = np.zeros((bandwidth + 1, matrix.shape[0]))
    to_band(np.ascontiguousarray(matrix), bandwidth, out)
    return out


def make_system(model, formulation, alpha=0.0, beta=0.0, direction="x") -> System:
    """Gather the kernel arrays of a model.

    Parameters
    ----------
    model : seisframe.model.Model
    formulation : {"ancf", "linear"}
    alpha, beta : float
        Rayleigh coefficients of ``C = αM + βK_b``, 1/s and s.
    direction : {"x", "y"}
        The ground motion's direction (y: a vertical component).
    """
    influence, _, reaction_ground = model.ground(direction)
    nonlinear = formulation == "ancf"
    stiffness = model.bending_stiffness if nonlinear else model.stiffness
    damping = alpha * model.mass_matrix + beta * model.bending_stiffness
    bandwidth = model.half_bandwidth
    reaction_stiffness = model.reaction_bending if nonlinear else model.reaction_bending + model.reaction_axial
    size = max(np.ptp(model.node_position, axis=0).max(), 1.0)
    return System(
        mass=_band(model.mass_matrix, bandwidth),
        damping=_band(damping, bandwidth),
        stiffness=_band(stiffness, bandwidth),
        nonlinear=nonlinear,
        position_index=model.element_position_index,
        chord=model.element_chord,
        length=model.element_length,
        rigidity=model.element_axial_rigidity,
        load=model.load.copy(),
        ground_influence=influence.copy(),
        reaction_mass=np.ascontiguousarray(model.reaction_mass),
        reaction_damping=np.ascontiguousarray(alpha * model.reaction_mass + beta * model.reaction_bending),
        reaction_stiffness=np.ascontiguousarray(reaction_stiffness),
        reaction_index=model.element_reaction_index,
        reaction_ground=reaction_ground.copy(),
        reaction_load=model.reaction_load.copy(),
        divergence_limit=1e3 * size,
        force_rounding=16 * np.finfo(float).eps * np.abs(model.reference).max()
        * (model.element_axial_rigidity / model.element_length).max(),
    )


def make_outputs(model, nodes, every=1, direction="x") -> Outputs:
    """The output coordinates of the named mesh nodes, x then y for each; the absolute acceleration
    adds a_g to the component along the ground motion's `direction`."""
    rows = [model.node_names.index(n) for n in nodes]
    index = model.node_index[rows].reshape(-1).astype(np.int64)
    ground = np.tile([0.0, 1.0] if direction == "y" else [1.0, 0.0], len(rows))
    return Outputs(index=np.ascontiguousarray(index), ground=ground, every=int(every))
