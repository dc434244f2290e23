"""Numba kernels of the moment-rotation laws of plastic hinges, each written for one hinge.

Every law is a pair of arrays and two kernels:

- ``parameters`` (float64, `PARAMETERS` long): the law's constants, in the layout of its kernel
  (below); `seisframe.hinges.HingeLaw.parameters` builds it.
- ``state`` (float64, `STATE` long, the same for every law): ``state[THETA]`` the rotation (rad),
  ``state[MOMENT]`` the moment (N m), ``state[TANGENT]`` the tangent dM/dθ (N m/rad), then the law's
  history variables. A solver holds two per hinge: the *committed* state (the last converged step)
  and a *trial* state.
- ``<law>_trial(parameters, committed, rotation, trial) -> (moment, tangent)`` computes the state at
  a trial rotation from the committed state alone, writes it into ``trial`` and returns its moment and
  tangent; ``committed`` is never written. Repeated trials at one rotation give the same answer, and
  a trial that is not committed leaves no trace: a Newton iteration calls it as often as it likes.
- `commit` (``committed[:] = trial``) at convergence.

`hinge_start` writes the initial (virgin) state, `hinge_trial` dispatches on the law's code
(`ELASTIC_PLASTIC`, `BILINEAR`, `IMK`), `hinge_history` drives a rotation history (one trial and one
commit a step). Every kernel allocates nothing and runs as plain Python under ``NUMBA_DISABLE_JIT=1``
(divisions and powers go through `_divide` and `_power`, which give IEEE results there as compiled).

The laws
--------
``elastic-plastic`` (parameters ``[K, M_y]``): elastic ``K`` between ``±M_y``, perfectly plastic at
them; tangent ``K`` while ``|M| <= M_y`` holds on the elastic trial, else 0.

``bilinear`` (parameters ``[K, M_y, b]``): OpenSees ``Steel01`` (``SRC/material/uniaxial/Steel01.cpp``,
``setTrial`` and ``determineTrialState``) with ``a1 = a3 = 0`` (no isotropic hardening: its shifts
stay 1 and its load-reversal bookkeeping changes nothing), statement for statement: the elastic
trial ``c = M_c + K Δθ`` is bounded by the two lines ``bKθ ± (1 − b) M_y``; the tangent is ``K`` when
the trial is not bounded (``|M − c| < DBL_EPSILON``), else ``bK``; a step ``|Δθ| <= DBL_EPSILON``
(2.2e-16 rad) from the committed rotation changes nothing (the committed state is the trial).

``imk`` (parameters `IMK_PARAMETERS`: OpenSees ``IMKBilin``'s 21 inputs in its order): the modified
Ibarra-Medina-Krawinkler law with bilinear hysteresis, ``IMKBilin::setTrialStrain`` of
``SRC/material/uniaxial/IMKBilin.cpp`` statement for statement (the state is its committed history,
`IMK_STATE`). One difference: OpenSees's tangent on a step that changes nothing (a failed hinge, or
the committed rotation again) is whatever its last trial left; here it is the committed tangent, so
that a trial depends on the committed state alone (under trial-commit-trial-commit, as
``testUniaxialMaterial``/``setStrain`` drive it, the two agree). Like OpenSees, the tangent is the
secant of the step from the committed state, ``(M − M_c)/Δθ``, and 1e-6 where that is 0.
"""
from __future__ import annotations

import math

from .._jit import jit

__all__ = [
    "ELASTIC_PLASTIC", "BILINEAR", "IMK", "PARAMETERS", "STATE", "THETA", "MOMENT", "TANGENT", "IMK_PARAMETERS",
    "IMK_STATE", "elastic_plastic_trial", "bilinear_trial", "imk_trial", "hinge_start", "hinge_trial", "commit",
    "hinge_history", "hinge_newton_tangent", "imk_failure_met", "imk_apply_failure", "hinge_failure_met", "hinge_apply_failure",
]

ELASTIC_PLASTIC, BILINEAR, IMK = 0, 1, 2
"""The laws' codes, in the order of `seisframe.hinges.LAWS`."""

THETA, MOMENT, TANGENT = 0, 1, 2
"""Where every law's state holds its rotation (rad), moment (N m) and tangent (N m/rad)."""

IMK_PARAMETERS = (
    "Ke", "posUp_0", "posUpc_0", "posUu_0", "posFy_0", "posFcapFy_0", "posFresFy_0",
    "negUp_0", "negUpc_0", "negUu_0", "negFy_0", "negFcapFy_0", "negFresFy_0",
    "LAMBDA_S", "LAMBDA_C", "LAMBDA_K", "c_S", "c_C", "c_K", "D_pos", "D_neg",
)
"""The ``imk`` parameters: ``uniaxialMaterial('IMKBilin', tag, *these)``, negative-side magnitudes > 0."""

IMK_STATE = (
    "U", "Fi", "KgetTangent",
    "posUy", "posFy", "posUcap", "posFcap", "posFres", "posKp", "posKpc",
    "negUy", "negFy", "negUcap", "negFcap", "negFres", "negKp", "negKpc",
    "Kunload", "engAcml", "engDspt", "Failure_State", "onBackbone",
)
"""The ``imk`` state: IMKBilin's committed variables (its names; ``Ui`` is ``U``)."""

PARAMETERS = len(IMK_PARAMETERS)
STATE = len(IMK_STATE) + 1
"""The state's length: IMKBilin's variables, then the slope of the branch an ``imk`` trial is on
(`hinge_newton_tangent`)."""

_DBL_EPSILON = 2.220446049250313e-16
_TANGENT_FLOOR = 1e-6  # IMKBilin's tangent where its secant is 0

(_POS_UY, _POS_FY, _POS_UCAP, _POS_FCAP, _POS_FRES, _POS_KP, _POS_KPC, _NEG_UY, _NEG_FY, _NEG_UCAP, _NEG_FCAP,
 _NEG_FRES, _NEG_KP, _NEG_KPC, _KUNLOAD, _ENG_ACML, _ENG_DSPT, _FAILURE, _ON_BACKBONE, _BRANCH) = range(3, STATE)


@jit
def _divide(a, b):
    """``a / b`` with IEEE's answer for ``b = 0`` (±inf, or NaN for 0/0), compiled or not."""
    if b == 0.0:
        if a == 0.0 or a != a:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


@jit
def _power(base, exponent):
    """C's ``pow(base, exponent)`` for ``exponent > 0``: NaN for a negative base and a fractional exponent."""
    if base < 0.0 and exponent != math.floor(exponent):
        return math.nan
    if base != base:
        return math.nan
    return math.pow(base, exponent)


@jit
def _copy(source, target):
    for i in range(source.shape[0]):
        target[i] = source[i]


@jit
def commit(trial, committed):
    """Make the trial state the committed one (a converged step)."""
    _copy(trial, committed)


# ----------------------------------------------------------------------------- elastic-plastic


@jit
def elastic_plastic_trial(parameters, committed, rotation, trial):
    """Elastic-perfectly-plastic hinge at a trial rotation.

    Parameters
    ----------
    parameters : ndarray
        ``[K (N m/rad), M_y (N m)]`` first.
    committed : ndarray
        The committed state (read only).
    rotation : float
        The trial rotation, rad.
    trial : ndarray
        Written: the trial state.

    Returns
    -------
    moment : float
        N m.
    tangent : float
        dM/dθ, N m/rad: K while elastic, 0 on the plastic plateau.
    """
    _copy(committed, trial)
    stiffness, yield_moment = parameters[0], parameters[1]
    elastic = committed[MOMENT] + stiffness * (rotation - committed[THETA])
    trial[THETA] = rotation
    if abs(elastic) <= yield_moment:
        trial[MOMENT], trial[TANGENT] = elastic, stiffness
    else:
        trial[MOMENT], trial[TANGENT] = math.copysign(yield_moment, elastic), 0.0
    return trial[MOMENT], trial[TANGENT]


# ----------------------------------------------------------------------------- bilinear (Steel01)


@jit
def bilinear_trial(parameters, committed, rotation, trial):
    """Kinematic bilinear hinge (OpenSees Steel01, no isotropic hardening) at a trial rotation.

    Parameters
    ----------
    parameters : ndarray
        ``[K (N m/rad), M_y (N m), b (post-yield / elastic stiffness)]`` first.
    committed, rotation, trial
        As `elastic_plastic_trial`.

    Returns
    -------
    moment : float
        N m.
    tangent : float
        N m/rad: K inside the elastic band, bK on a bounding line.
    """
    _copy(committed, trial)
    e0, fy, b = parameters[0], parameters[1], parameters[2]
    d_strain = rotation - committed[THETA]
    if abs(d_strain) > _DBL_EPSILON:
        trial[THETA] = rotation
        fy_one_minus_b = fy * (1.0 - b)
        esh = b * e0
        c1 = esh * rotation
        c2 = 1.0 * fy_one_minus_b  # Steel01's TshiftN * fy (1 - b), TshiftN = 1
        c3 = 1.0 * fy_one_minus_b
        c = committed[MOMENT] + e0 * d_strain
        c1c3 = c1 + c3
        stress = c1c3 if c1c3 < c else c
        c1c2 = c1 - c2
        if c1c2 > stress:
            stress = c1c2
        trial[MOMENT] = stress
        trial[TANGENT] = e0 if abs(stress - c) < _DBL_EPSILON else esh
    return trial[MOMENT], trial[TANGENT]


# ----------------------------------------------------------------------------- imk (IMKBilin)


@jit
def _imk_start(p, state):
    """IMKBilin::revertToStart: the virgin backbone and state."""
    for i in range(state.shape[0]):
        state[i] = 0.0
    ke = p[0]
    pos_uy0 = p[4] / ke
    pos_fcap0 = p[5] * p[4]
    neg_uy0 = p[10] / ke
    neg_fcap0 = p[11] * p[10]
    state[_POS_UY] = pos_uy0
    state[_POS_FY] = p[4]
    state[_POS_UCAP] = pos_uy0 + p[1]
    state[_POS_FCAP] = pos_fcap0
    state[_POS_FRES] = p[4] * p[6]
    state[_POS_KP] = (pos_fcap0 - p[4]) / p[1]
    state[_POS_KPC] = -(pos_fcap0 / p[2])
    state[_NEG_UY] = -neg_uy0
    state[_NEG_FY] = -p[10]
    state[_NEG_UCAP] = -(neg_uy0 + p[7])
    state[_NEG_FCAP] = -neg_fcap0
    state[_NEG_FRES] = -(p[10] * p[12])
    state[_NEG_KP] = (neg_fcap0 - p[10]) / p[7]
    state[_NEG_KPC] = -(neg_fcap0 / p[8])
    state[TANGENT] = ke
    state[_KUNLOAD] = ke
    state[_BRANCH] = ke


@jit
def _imk_update_backbone(p, s, positive, beta_s, beta_c, ui_1, fi_1):
    """IMKBilin's new excursion: the backbone of the side the step heads to, deteriorated by β_S, β_C."""
    side = 0 if positive else 7  # offset of the negative side's variables in the state
    fy0 = p[4] if positive else p[10]
    d = p[19] if positive else p[20]
    fcap0 = p[5] * p[4] if positive else p[11] * p[10]
    kpc0 = fcap0 / (p[2] if positive else p[8])
    uy, fy, ucap, fcap = _POS_UY + side, _POS_FY + side, _POS_UCAP + side, _POS_FCAP + side
    fres, kp, kpc = _POS_FRES + side, _POS_KP + side, _POS_KPC + side
    ke, kunload = p[0], s[_KUNLOAD]
    fcap_proj = s[fcap] - s[kpc] * s[ucap]
    s[fy] *= (1 - beta_s * d)
    s[kp] *= (1 - beta_s * d)
    fcap_proj *= (1 - beta_c * d)
    s[uy] = s[fy] / ke
    if positive:
        s[kpc] = 0.0 if s[fy] < s[fres] else _divide(-kpc0 * (s[fy] - s[fres]), fy0 - s[fres])
    else:
        s[kpc] = 0.0 if s[fy] > s[fres] else _divide(-kpc0 * (s[fy] - s[fres]), -fy0 - s[fres])
    fy_proj = s[fy] - s[kp] * s[uy]
    s[ucap] = 0.0 if s[kp] <= s[kpc] else _divide(fcap_proj - fy_proj, s[kp] - s[kpc])
    s[fcap] = fy_proj + s[kp] * s[ucap]
    candidate_kp = _divide(s[fcap] - s[fres], s[ucap] - ui_1 - _divide(s[fres] - fi_1, kunload))
    beneath = s[fcap] < s[fres] if positive else s[fcap] > s[fres]
    if beneath:
        s[fy] = s[fres]
        s[fcap] = s[fres]
        s[kp] = 0.0
        s[kpc] = 0.0
        s[uy] = s[fy] / ke
        s[ucap] = 0.0
    elif candidate_kp > 0 and s[kp] > candidate_kp:
        s[kp] = candidate_kp


@jit
def _imk_on_backbone(s, positive, ui, fi):
    """The moment capped by the backbone of the side the step heads to: (moment, on the backbone);
    ``s[_BRANCH]`` gets the backbone's slope there when it caps the moment (0 on the residual)."""
    failure = s[_FAILURE]
    if positive:
        k_backbone = s[_POS_KP] if ui < s[_POS_UCAP] else s[_POS_KPC]
        fi_backbone = s[_POS_FCAP] + (ui - s[_POS_UCAP]) * k_backbone
        if fi_backbone < s[_POS_FRES] or failure == 4:
            fi_backbone = s[_POS_FRES]
            k_backbone = 0.0
        if failure == 3:
            fi_backbone = 0.0
            k_backbone = 0.0
        if fi > fi_backbone:
            s[_BRANCH] = k_backbone
            return fi_backbone, True
    else:
        k_backbone = s[_NEG_KP] if s[_NEG_UCAP] < ui else s[_NEG_KPC]
        fi_backbone = s[_NEG_FCAP] + (ui - s[_NEG_UCAP]) * k_backbone
        if fi_backbone > s[_NEG_FRES] or failure == 3:
            fi_backbone = s[_NEG_FRES]
            k_backbone = 0.0
        if failure == 4:
            fi_backbone = 0.0
            k_backbone = 0.0
        if fi < fi_backbone:
            s[_BRANCH] = k_backbone
            return fi_backbone, True
    return fi, s[_ON_BACKBONE] != 0.0


@jit
def _imk_residual_reached(s, ui, fi):
    """IMKBilin's ResP or ResN: the moment is on (or past) the residual branch of either side."""
    if s[_POS_KPC] == 0:
        res_p = fi == s[_POS_FRES]
    else:
        res_p = ui >= _divide(s[_POS_FRES] - s[_POS_FCAP] + s[_POS_KPC] * s[_POS_UCAP], s[_POS_KPC])
    if s[_NEG_KPC] == 0:
        res_n = fi == s[_NEG_FRES]
    else:
        res_n = ui <= _divide(s[_NEG_FRES] - s[_NEG_FCAP] + s[_NEG_KPC] * s[_NEG_UCAP], s[_NEG_KPC])
    return res_p or res_n


@jit
def _imk_step(p, s, ui_1, fi_1, ui, du):
    """IMKBilin::setTrialStrain's main code for a step du != 0 of a hinge not failed: the moment; s is
    updated in place (backbones, unloading stiffness, energies, failure state, on-backbone flag)."""
    ke = p[0]
    fy0 = p[4]
    fail_s = fail_c = fail_k = False
    beta_s = beta_c = 0.0
    on_backbone = s[_ON_BACKBONE] != 0.0
    if (on_backbone and fi_1 * du < 0) or (on_backbone and fi_1 == 0 and ui_1 * du <= 0):  # a reversal
        on_backbone = False
        kunload = s[_KUNLOAD]
        epj_k = s[_ENG_ACML] - 0.5 * _divide(fi_1, kunload) * fi_1
        ei_k = s[_ENG_ACML] - s[_ENG_DSPT] - 0.5 * _divide(fi_1, kunload) * fi_1
        beta_k = _power(_divide(ei_k, p[15] * fy0 - epj_k), p[18])
        fail_k = beta_k > 1
        beta_k = 0.0 if beta_k < 0 else (1.0 if beta_k > 1 else beta_k)
        s[_KUNLOAD] = kunload * (1 - beta_k)
        if s[_FAILURE] > 1:
            s[_KUNLOAD] = 0.5 * ke
    s[_ON_BACKBONE] = 1.0 if on_backbone else 0.0
    fi = fi_1 + s[_KUNLOAD] * du
    s[_BRANCH] = s[_KUNLOAD]  # the unloading line, unless the backbone caps it
    if not on_backbone and fi_1 * fi <= 0.0 and s[_FAILURE] > 0:  # a new excursion
        ei = max(0.0, s[_ENG_ACML] - s[_ENG_DSPT])
        beta_s = _power(_divide(ei, p[13] * fy0 - s[_ENG_ACML]), p[16])
        beta_c = _power(_divide(ei, p[14] * fy0 - s[_ENG_ACML]), p[17])
        fail_s = beta_s > 1
        fail_c = beta_c > 1
        beta_s = 0.0 if beta_s < 0 else (1.0 if beta_s > 1 else beta_s)
        beta_c = 0.0 if beta_c < 0 else (1.0 if beta_c > 1 else beta_c)
        s[_ENG_DSPT] = s[_ENG_ACML]
        _imk_update_backbone(p, s, du > 0, beta_s, beta_c, ui_1, fi_1)
    fi, on_backbone = _imk_on_backbone(s, du > 0, ui, fi)
    s[_ON_BACKBONE] = 1.0 if on_backbone else 0.0
    fi = _imk_failure(p, s, ui, du, fi, on_backbone, fail_s or fail_c or fail_k)
    s[_ENG_ACML] += 0.5 * (fi + fi_1) * du
    return fi


@jit
def _imk_failure(p, s, ui, du, fi, on_backbone, energy_exhausted):
    """IMKBilin's failure check: updates the failure state (0 elastic, 1 yielded, 2 residual reached, 3
    positive side lost, 4 negative side lost, 5 both) and returns the moment (0 on a failure)."""
    residual = _imk_residual_reached(s, ui, fi)
    fail_dp = du > 0 and ui >= p[3]
    fail_dn = du < 0 and ui <= -p[9]
    fail_rp = du > 0 and on_backbone and fi <= 0
    fail_rn = du < 0 and on_backbone and fi >= 0
    failure = s[_FAILURE]
    if energy_exhausted:
        fi = 0.0
        failure = 5.0
    elif fail_dp or fail_rp:
        fi = 0.0
        failure = 5.0 if failure == 4 else 3.0
    elif fail_dn or fail_rn:
        fi = 0.0
        failure = 5.0 if failure == 3 else 4.0
    elif failure < 2 and residual:
        failure = 2.0
    elif failure == 0 and on_backbone:
        failure = 1.0
    if failure >= 3 and fi == 0.0:  # a side lost: no slope
        s[_BRANCH] = 0.0
    s[_FAILURE] = failure
    return fi


@jit
def imk_trial(parameters, committed, rotation, trial):
    """Modified Ibarra-Medina-Krawinkler hinge (OpenSees IMKBilin) at a trial rotation.

    Parameters
    ----------
    parameters : ndarray
        `IMK_PARAMETERS`: ``Ke`` N m/rad; plastic rotations rad; moments N m; ratios; ``LAMBDA_*``
        rad (the reference energies are ``LAMBDA * posFy_0``, N m).
    committed, rotation, trial
        As `elastic_plastic_trial`.

    Returns
    -------
    moment : float
        N m.
    tangent : float
        The secant of the step from the committed state, N m/rad (1e-6 where it is 0).
    """
    _copy(committed, trial)
    ui_1, fi_1 = committed[THETA], committed[MOMENT]
    du = rotation - ui_1
    trial[THETA] = rotation
    if trial[_FAILURE] == 5:
        trial[MOMENT] = 0.0
        trial[_BRANCH] = 0.0
    elif du != 0:
        fi = _imk_step(parameters, trial, ui_1, fi_1, rotation, du)
        trial[MOMENT] = fi
        trial[TANGENT] = (fi - fi_1) / du
    if trial[TANGENT] == 0:
        trial[TANGENT] = _TANGENT_FLOOR
    return trial[MOMENT], trial[TANGENT]


# ----------------------------------------------------------------------------- any law


@jit
def hinge_start(law, parameters, state):
    """Write the initial state of a hinge of law code ``law``: no rotation, no moment, tangent K."""
    if law == IMK:
        _imk_start(parameters, state)
        return
    for i in range(state.shape[0]):
        state[i] = 0.0
    state[TANGENT] = parameters[0]


@jit
def hinge_trial(law, parameters, committed, rotation, trial):
    """The trial kernel of law code ``law`` (`ELASTIC_PLASTIC`, `BILINEAR`, `IMK`): (moment, tangent)."""
    if law == ELASTIC_PLASTIC:
        return elastic_plastic_trial(parameters, committed, rotation, trial)
    if law == BILINEAR:
        return bilinear_trial(parameters, committed, rotation, trial)
    return imk_trial(parameters, committed, rotation, trial)


@jit
def imk_failure_met(committed, trial):
    """The loss of strength a trial meets that its committed state has not: IMKBilin's failure state
    (3 positive side, 4 negative side, 5 both: its energy spent), else 0.

    IMKBilin sets the moment to 0 within the step that crosses the limit: a jump with no rotation
    between, which no Newton iteration on the residual can straddle (the iterates flip between the
    branch with the moment and the one without, the secant tangent driving the step to nothing).
    OpenSees's displacement-increment test accepts such a step with the jump unbalanced; seisframe
    carries the loss into the committed state (`imk_apply_failure`) and does the step again.
    """
    failure = trial[_FAILURE]
    if failure < 3 or failure == committed[_FAILURE]:
        return 0.0
    return failure


@jit
def imk_apply_failure(committed, failure):
    """Give the committed state the failure state `failure` (`imk_failure_met`) and no moment, as
    IMKBilin commits the step that fails, so that the step, done again from its start, is taken on the
    law as it is after the loss, continuous through the step (the side lost gives 0, the other side
    unloads from 0)."""
    committed[_FAILURE] = failure
    committed[MOMENT] = 0.0  # as IMKBilin commits the step that fails: Fi = 0 at the rotation reached
    committed[_BRANCH] = 0.0
    if failure == 5:
        committed[TANGENT] = _TANGENT_FLOOR


@jit
def hinge_failure_met(law, committed, trial):
    """The loss of strength of law code ``law`` that a trial meets (`imk_failure_met`; the other laws
    lose none: 0)."""
    if law == IMK:
        return imk_failure_met(committed, trial)
    return 0.0


@jit
def hinge_apply_failure(law, committed, failure):
    """Carry a loss of strength met by a trial (`hinge_failure_met`, not 0) into the committed state."""
    if law == IMK:
        imk_apply_failure(committed, failure)


@jit
def hinge_newton_tangent(law, trial):
    """The tangent a Newton iteration should use at a trial state, N m/rad: the law's own tangent,
    but for ``imk`` the slope of the branch the trial is on (unloading line, backbone, residual, or
    the `_TANGENT_FLOOR` where that is 0), instead of IMKBilin's secant from the committed state.

    The ``imk`` moment is piecewise linear in the rotation for a given committed state and direction
    of the step, so Newton on the branch slope lands on the branch's root at once; on the secant it
    only converges linearly (ratio ~0.4 where a step leaves the unloading line for the backbone) and
    can spend its iterations there. Only the matrix changes, not the residual: the converged step is
    the same to the tolerance.
    """
    if law == IMK:
        slope = trial[_BRANCH]
        return _TANGENT_FLOOR if slope == 0.0 else slope
    return trial[TANGENT]


@jit
def hinge_history(law, parameters, rotations, moments, tangents, committed, trial):
    """Drive a hinge from its initial state through ``rotations`` (rad), one trial and one commit a step.

    Writes ``moments`` (N m) and ``tangents`` (N m/rad), like ``rotations``; ``committed`` and
    ``trial`` (`STATE` long) are work arrays, ``committed`` ends as the last state.
    """
    hinge_start(law, parameters, committed)
    for i in range(rotations.shape[0]):
        moments[i], tangents[i] = hinge_trial(law, parameters, committed, rotations[i], trial)
        commit(trial, committed)
