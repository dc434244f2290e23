"""Recording one state into the preallocated output arrays (shared by every stepper)."""
import math

import numpy as np

from ._forces import add_axial_force
from .._jit import jit

__all__ = ["record_state", "mark_lost", "is_diverged", "divergence_code", "effective_load", "support_forces",
           "passed_collapse"]




@jit
def effective_load(system, ground_acceleration, out):
    """``out = Q − M ι a_g``, N."""
    for i in range(out.shape[0]):
        out[i] = system.load[i] - system.ground_influence[i] * ground_acceleration


@jit
def record_state(system, outputs, k, u, v, a, ground_acceleration, displacement, velocity, acceleration,
                 reaction):
    """Write state k: relative u (m), v (m/s), absolute acceleration (m/s^2), support forces (N).

    Output arrays of zero width are skipped; ``reaction`` rows follow the model's reaction rows.
    """
    index = outputs.index
    for j in range(index.shape[0]):
        i = index[j]
        if displacement.shape[1]:
            displacement[k, j] = u[i] if i >= 0 else 0.0
        if velocity.shape[1]:
            velocity[k, j] = v[i] if i >= 0 else 0.0
        if acceleration.shape[1]:
            acceleration[k, j] = (a[i] if i >= 0 else 0.0) + outputs.ground[j] * ground_acceleration
    if reaction.shape[1]:
        support_forces(system, u, v, a, ground_acceleration, reaction[k])


@jit
def support_forces(system, u, v, a, ground_acceleration, out):
    """The force each constrained position coordinate exerts on the frame, N (the reaction rows).

    ``out = M_r a + (M ι)_r a_g + C_r v + K_r u (+ F_ax,r(u) for ancf) − Q_r``: the residual of the
    equation of motion on the constrained rows, with a, v, u relative to the ground.
    """
    for r in range(out.shape[0]):
        total = system.reaction_ground[r] * ground_acceleration - system.reaction_load[r]
        for i in range(u.shape[0]):
            total += (system.reaction_mass[r, i] * a[i] + system.reaction_damping[r, i] * v[i]
                      + system.reaction_stiffness[r, i] * u[i])
        out[r] = total
    if system.nonlinear:
        add_axial_force(u, system.position_index, system.reaction_index, system.chord, system.length,
                        system.rigidity, out)


@jit
def passed_collapse(outputs, u):
    """True when the absolute drift ratio of a pair of ``outputs`` at the displacement u is beyond its
    collapse drift: ``|u_upper,x − u_lower,x| / h``, computed as the campaign computes it from the
    records (`seisframe.campaign._outputs.drift_ratios`), so that both find the same record."""
    index = outputs.drift_index
    for p in range(index.shape[0]):
        upper = u[index[p, 0]] if index[p, 0] >= 0 else 0.0
        lower = u[index[p, 1]] if index[p, 1] >= 0 else 0.0
        if abs((upper - lower) / outputs.drift_height[p]) > outputs.collapse_drift:
            return True
    return False


@jit
def mark_lost(k, displacement, velocity, acceleration, reaction):
    """Fill the records from k on with NaN: the run stopped there."""
    for out in (displacement, velocity, acceleration, reaction):
        out[k:] = np.nan


@jit
def is_diverged(u, limit):
    """True when u holds a non-finite value or one beyond ``limit``."""
    for i in range(u.shape[0]):
        if not (abs(u[i]) <= limit):
            return True
    return False


@jit
def divergence_code(u):
    """The return code of a run lost at the state u: 3 when u holds a non-finite value, else 1 (a
    finite displacement beyond the divergence limit: a runaway)."""
    for i in range(u.shape[0]):
        if not math.isfinite(u[i]):
            return 3
    return 1
