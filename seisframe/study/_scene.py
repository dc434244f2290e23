"""The scene a study measures: variant 0 of a campaign, its first damping entry, its first scale and
its first records, over one duration, displacement at its output nodes.

A *yielding* scene (a frame with plastic hinges, ``[analysis] collapse`` or ``[scale] ida``) also
records its storey drifts (``[output] drifts``) and stops a run as the campaign does, at the collapse
drift; its intensity is the scene's scale (of ``[scale] ida``: chosen on the collapse ladder,
`seisframe.study._yielding`)."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .._errors import SeisframeError
from ..campaign import damping_table, prepare_variant, read_inputs, scale_factors, time_grid, unit_ground
from ..campaign._plan import ida_unit_factors
from ..model import beam_frequency_error, build_model
from ..solvers import critical_step, equilibrium, natural_modes

__all__ = ["State", "Scene", "prepare_scene", "is_yielding"]


@dataclass(frozen=True)
class State:
    """One mesh of the scene's frame under one formulation, ready to run.

    Attributes
    ----------
    model : seisframe.model.Model
    initial : ndarray (n,)
        Initial displacement, m (static equilibrium of this formulation, or zero).
    """

    model: object
    initial: np.ndarray


@dataclass
class Scene:
    """What every setting of a study runs, and what it is compared on.

    Attributes
    ----------
    campaign : seisframe.config.Campaign
        Variant 0 of the campaign file.
    text : str
        The campaign file's text.
    records : list of Record
        The first ``[study] records`` records, processed and time-scaled (empty: free vibration).
    factors : ndarray (n_records,)
        Factor of the first scale target applied to each record.
    alpha, beta : float
        Rayleigh coefficients of the first damping entry, 1/s and s, fitted once on the campaign's
        own mesh and formulation and used unchanged by every setting and the reference.
    duration : float
        s.
    base_dt : float
        The campaign's step, s.
    nodes : list of str
        Output nodes: ``[output] nodes``, or the named frame nodes (common to every mesh) when it
        says "all" or nothing.
    yielding : bool
        The frame has plastic hinges, or the campaign ``[analysis] collapse`` or ``[scale] ida``.
    drifts : list of (str, str)
        ``[output] drifts``: (upper, lower) node pairs whose drift ratios a yielding scene records.
    collapse_drift : float
        ``[analysis] collapse`` drift ratio (1); inf without one.
    intensity : float
        The scene's intensity in the units of `measure` (of ``[scale] ida``: set by the study).
    unit_factors : ndarray (n_records,)
        The factor on each unscaled record per unit of intensity: ``factors = intensity * unit_factors``.
    measure : str
        What the intensity is: ``scale factor`` (1), ``PGA`` or ``Sa(T = ... s)`` (m/s^2).
    """

    campaign: object
    text: str
    records: list
    factors: np.ndarray
    alpha: float
    beta: float
    duration: float
    base_dt: float
    nodes: list
    yielding: bool = False
    drifts: list = field(default_factory=list)
    collapse_drift: float = math.inf
    intensity: float = 1.0
    unit_factors: np.ndarray = field(default_factory=lambda: np.ones(0))
    measure: str = "scale factor"
    _states: dict = field(default_factory=dict, repr=False)
    _limits: dict = field(default_factory=dict, repr=False)
    _frequency_errors: dict = field(default_factory=dict, repr=False)

    @property
    def spec(self):
        """The campaign's ``[study]`` table."""
        return self.campaign.study

    def n_steps(self, dt):
        """Steps of length dt (s) in the scene's duration."""
        return max(int(math.floor(self.duration / dt + 1e-9)), 1)

    def ground(self, dt):
        """Scaled ground acceleration of each record at t = k dt, m/s^2: (n_records or 1, n_steps + 1).

        As ``seisframe run`` puts it on that step: anti-aliased when dt is coarser than a record's
        step (if ``[processing] resample``), linearly interpolated otherwise.
        """
        n = self.n_steps(dt)
        if not self.records:
            return np.zeros((1, n + 1))
        return self.factors[:, None] * self.unit(dt)

    def unit(self, dt):
        """Each record, unscaled, at t = k dt, m/s^2: (n_records, n_steps + 1), as `ground` puts it."""
        return unit_ground(self.records, dt, self.n_steps(dt), self.campaign.processing.resample)

    def set_intensity(self, intensity):
        """Scale the records to `intensity` (units of `measure`): one for all, or one a record."""
        self.intensity = np.asarray(intensity, dtype=float) if np.ndim(intensity) else float(intensity)
        self.factors = self.intensity * self.unit_factors

    @property
    def measure_units(self):
        """The units of `measure`: 1 for a scale factor, m/s^2 for PGA and Sa."""
        return "1" if self.measure == "scale factor" else "m/s^2"

    def state(self, refinement, formulation) -> State:
        """The frame with every member's elements times `refinement`, in its initial state."""
        key = (refinement, formulation)
        if key not in self._states:
            self._states[key] = _make_state(self.campaign, refinement, formulation)
        return self._states[key]

    def critical_step(self, refinement, formulation):
        """Critical central-difference step of that mesh and formulation, s (damping does not lower it)."""
        key = (refinement, formulation)
        if key not in self._limits:
            s = self.state(refinement, formulation)
            self._limits[key] = critical_step(s.model, formulation, s.initial)
        return self._limits[key]

    def frequency_error(self, refinement):
        """The largest ``|f / f_beam − 1|`` of the scene's first ``analysis.modes`` beam-theory modes, 1.

        The mesh's modes about the undeformed frame (``K_b`` and the axial tangent there: no geometric
        stiffness of gravity, the same for every formulation), each paired by shape with a mode of the
        converged beam-theory model (`seisframe.model.beam_frequency_error`, ``converged=True``). NaN
        when no mode pairs.
        """
        if refinement not in self._frequency_errors:
            built = [state.model for (r, _), state in self._states.items() if r == refinement]
            frame = refined_frame(self.campaign.frame, refinement)
            model = built[0] if built else build_model(frame, self.campaign.sections, self.campaign.hinge_laws)
            omega, shapes, _ = natural_modes(model.mass_matrix, model.stiffness)
            error, _, _ = beam_frequency_error(model, omega, shapes, frame, self.campaign.sections, self.campaign.analysis.modes, converged=True)
            self._frequency_errors[refinement] = float(np.nanmax(np.abs(error))) if np.any(np.isfinite(error)) else math.nan
        return self._frequency_errors[refinement]


def refined_frame(frame, refinement):
    """The frame spec with every member's ``elements`` multiplied by `refinement`."""
    members = [m.model_copy(update={"elements": m.elements * refinement}) for m in frame.members]
    return frame.model_copy(update={"members": members})


def _make_state(campaign, refinement, formulation):
    a = campaign.analysis
    model = build_model(refined_frame(campaign.frame, refinement), campaign.sections, campaign.hinge_laws)
    if a.initial == "static":
        u0 = equilibrium(model, formulation, a.load_steps, min(a.tolerance, 1e-10), a.max_iterations)
    else:
        u0 = np.zeros(model.n_coordinates)
    return State(model, u0)


def _scene_nodes(campaign, model):
    nodes = campaign.output.nodes
    if isinstance(nodes, list):
        return list(nodes)
    return list(model.node_names[: model.n_frame_nodes])


def _first_records(campaign_file, variant, n):
    if n > max(len(variant.records), 1):
        raise SeisframeError(f"study.records: {n} asked, the campaign has {len(variant.records)}")
    trimmed = variant.model_copy(update={"records": variant.records[:n]})
    if any(spec.axis != "x" for spec in trimmed.records):
        raise SeisframeError("study: the scene's records shake the frame along x only; a record with "
                             "direction = \"y\" cannot be one of its first [study] records")
    return read_inputs(dataclasses.replace(campaign_file, campaign=trimmed))


def is_yielding(campaign) -> bool:
    """A frame with plastic hinges, or a campaign with ``[analysis] collapse`` or ``[scale] ida``."""
    return (any(m.plastic_hinges for m in campaign.frame.members) or campaign.analysis.collapse is not None
            or campaign.scale.ida is not None)


def _intensity(c, records, variant, factors):
    """(intensity, unit factors, measure) of the scene's records: the first scale target, or the
    ``[scale] ida`` start (the study chooses its intensity on the collapse ladder later)."""
    scale = c.scale
    if scale.ida is not None:
        ida = scale.ida
        period = ida.period if ida.period is not None else variant.first_period
        units = ida_unit_factors(ida, records, np.array([period]))[0]
        measure = "PGA" if ida.measure == "pga" else f"Sa(T = {period:.4g} s)"
        return float(ida.start), np.asarray(units, dtype=float), measure
    target = float(scale.values[0])
    measure = {"factor": "scale factor", "pga": "PGA"}.get(scale.kind)
    if measure is None:
        period = scale.period if scale.period is not None else variant.first_period
        measure = f"Sa(T = {period:.4g} s)"
    return target, np.asarray(factors, dtype=float) / target, measure


def prepare_scene(campaign_file) -> Scene:
    """The scene of a campaign file's study.

    Parameters
    ----------
    campaign_file : seisframe.config.CampaignFile

    Raises
    ------
    SeisframeError
        When the campaign is not dynamic, asks for more records than it has, or has no duration.
    """
    c = campaign_file.variants[0]
    if c.analysis.type != "dynamic":
        raise SeisframeError(f"analysis.type: a study needs a dynamic campaign, not {c.analysis.type!r}")
    records = _first_records(campaign_file, c, c.study.records)
    analysis = c.analysis.model_copy(update={"duration": c.study.duration or c.analysis.duration})
    base_dt, n_steps = time_grid(analysis, records)
    duration = analysis.duration if analysis.duration is not None else n_steps * base_dt
    variant = prepare_variant(c)
    pairs, _ = damping_table(c, variant)
    alpha, beta = pairs[0]
    yielding = is_yielding(c)
    if records and c.scale.ida is None:
        factors = scale_factors(c.scale, records, variant.first_period)[0]
    else:
        factors = np.ones(len(records))
    scene = Scene(c, campaign_file.text, records, np.asarray(factors, dtype=float), float(alpha), float(beta),
                  float(duration), float(base_dt), _scene_nodes(c, variant.model))
    if yielding:
        scene.yielding = True
        scene.drifts = [tuple(pair) for pair in c.output.drifts]
        scene.collapse_drift = c.analysis.collapse.drift if c.analysis.collapse is not None else math.inf
        if records:
            intensity, scene.unit_factors, scene.measure = _intensity(c, records, variant, factors)
            scene.set_intensity(intensity)
    return scene
