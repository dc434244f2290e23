"""The settings of a study: formulations × integrators × meshes × steps (and modes, for modal)."""
from __future__ import annotations

import itertools
from dataclasses import dataclass

from .._errors import SeisframeError

__all__ = ["Setting", "DT_FACTORS", "YIELDING_DT_FACTORS", "study_steps", "study_refinements", "expand_settings"]

DT_FACTORS = (0.25, 1, 4)
"""Default steps of the implicit and modal integrators: the campaign's step times these."""

YIELDING_DT_FACTORS = (0.25, 0.5, 1, 2)
"""Default steps of a yielding scene (plastic hinges, collapse or IDA): the campaign's step times
these, halved down to a quarter (the order of convergence is read off three successive halvings)
and one coarser (reported unstable where its runs fail)."""


@dataclass(frozen=True)
class Setting:
    """One way of solving the scene.

    Attributes
    ----------
    formulation : {"ancf", "linear", "pdelta"}
    integrator : {"newmark", "hht", "central-difference", "modal"}
    refinement : int
        Factor applied to every member's ``elements``.
    dt : float or None
        Step, s; None for central difference, whose step is `critical_fraction` of its critical step.
    critical_fraction : float or None
        Central difference only: the step as a fraction of the critical step.
    modes : int
        Modes kept (modal only; 0 otherwise).
    """

    formulation: str
    integrator: str
    refinement: int
    dt: float | None = None
    critical_fraction: float | None = None
    modes: int = 0


def study_steps(spec, base_dt, yielding=False):
    """The steps (s) of the implicit and modal integrators: ``[study] dt`` or base_dt × DT_FACTORS
    (× YIELDING_DT_FACTORS for a yielding scene)."""
    factors = YIELDING_DT_FACTORS if yielding else DT_FACTORS
    steps = spec.dt if spec.dt is not None else [base_dt * f for f in factors]
    return sorted(float(s) for s in steps)


def study_refinements(spec, yielding=False):
    """The mesh factors of the grid: ``[study] refinement``; a yielding scene whose table does not
    give it keeps the campaign's mesh alone ([1]: its study is of the step and the formulation)."""
    if yielding and "refinement" not in spec.model_fields_set:
        return [1]
    return sorted(spec.refinement)


def _for_integrator(formulation, integrator, refinement, spec, steps, default_modes, static, hinged):
    if integrator == "modal" and (formulation not in ("linear", "pdelta") or hinged):
        return []
    if formulation == "pdelta" and not static:  # linear about the static state: there is none to start from
        return []
    if integrator == "central-difference":
        return [Setting(formulation, integrator, refinement, critical_fraction=float(f))
                for f in sorted(spec.critical_fraction)]
    if integrator == "modal":
        return [Setting(formulation, integrator, refinement, dt, modes=m)
                for m in sorted(spec.modes or [default_modes]) for dt in steps]
    return [Setting(formulation, integrator, refinement, dt) for dt in steps]


def expand_settings(spec, base_dt, default_modes=6, static=True, hinged=False, yielding=False):
    """Every setting of a ``[study]`` table, in the order formulation, integrator, mesh, step.

    Parameters
    ----------
    spec : seisframe.config._schema.StudySpec
    base_dt : float
        The campaign's step, s.
    default_modes : int
        Modes kept by the modal integrator when ``[study] modes`` is not given.
    static : bool
        The scene starts from its static state (``pdelta``, linear about it, needs one).
    hinged : bool
        The frame has plastic hinges: no `modal` settings (its modes are the elastic frame's).
    yielding : bool
        A yielding scene (`seisframe.study._scene.is_yielding`): its default steps and mesh
        (`study_steps`, `study_refinements`).

    Raises
    ------
    SeisframeError
        When the grid is empty (modal asked for with ancf only).
    """
    steps = study_steps(spec, base_dt, yielding)
    settings = []
    for formulation, integrator, refinement in itertools.product(spec.formulations, spec.integrators,
                                                                 study_refinements(spec, yielding)):
        settings += _for_integrator(formulation, integrator, refinement, spec, steps, default_modes, static, hinged)
    if not settings:
        raise SeisframeError("study: the grid is empty (integrator 'modal' needs formulation 'linear', and a frame "
                             "without plastic hinges)")
    return settings
