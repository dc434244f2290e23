"""The scale of the record at which a small-displacement model departs from ``ancf``.

On the study's scene (its first record), at the study's finest setting (Newmark, the finest step
of the grid, the finest mesh), the scale multiplier s of the scene's record is searched for at
which the relative difference of the peak drift ratio (of ``[output] drifts``; without drifts: the
peak displacement at the output nodes, worst component, as ``error_peak_displacement``) between
``linear`` (or ``pdelta``) and ``ancf`` reaches a threshold: s doubled (or halved) from 1 until the
difference crosses it, then bisected geometrically between the last two multipliers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ..campaign import damping_stiffness
from ..solvers import make_outputs, run_many
from ..vocabulary import OK
from ._peaks import PEAK_FLOOR

__all__ = ["Departure", "LADDER", "BISECTIONS", "find_departures", "departure_measure"]

LADDER = 12
"""Doublings (or halvings) of the scale tried from the scene's before giving up."""

BISECTIONS = 5
"""Geometric bisections of the bracket [s, 2 s]: the multiplier is then known to 2^(1/32), 2 %."""


@dataclass(frozen=True)
class Departure:
    """Where one formulation departs from ``ancf``.

    Attributes
    ----------
    formulation : str
        ``linear`` or ``pdelta``.
    measure : str
        What is compared: ``peak drift ratio`` or ``peak displacement``.
    threshold : float
        The relative difference searched for (1).
    multiplier : float
        Smallest multiplier of the scene's scale found at which the difference reaches `threshold`
        (1); NaN when none did within LADDER doublings.
    difference : float
        The relative difference there (1; inf when the ``ancf`` run did not end ok there).
    below : float
        Largest multiplier found below the threshold, the other end of the bracket (NaN: none,
        within LADDER halvings).
    difference_below : float
        The relative difference there (1).
    factor, pga : float
        `multiplier` as the factor on the unscaled record (1) and the record's PGA there (m/s^2).
    """

    formulation: str
    measure: str
    threshold: float
    multiplier: float
    difference: float
    below: float
    difference_below: float
    factor: float
    pga: float


def _drift_nodes(scene):
    drifts = scene.campaign.output.drifts
    if not drifts:
        return list(scene.nodes), None
    nodes = list(dict.fromkeys(n for pair in drifts for n in pair))
    position = scene.campaign.frame.nodes
    pairs = [(nodes.index(u), nodes.index(lo), position[u][1] - position[lo][1]) for u, lo in drifts]
    return nodes, pairs


def departure_measure(scene):
    """``peak drift ratio`` with ``[output] drifts``, else ``peak displacement``."""
    return "peak drift ratio" if scene.campaign.output.drifts else "peak displacement"


class _Search:
    """Peaks of each formulation at each multiplier, run on demand and kept."""

    def __init__(self, scene, dt, refinement):
        self.scene, self.dt, self.refinement = scene, dt, refinement
        self.nodes, self.pairs = _drift_nodes(scene)
        self.ground = scene.ground(dt)[:1]
        self.peaks = {}

    def _histories(self, displacement):
        if self.pairs is None:
            return displacement
        x = displacement[..., 0::2]
        return np.stack([(x[..., u] - x[..., lo]) / h for u, lo, h in self.pairs], axis=-1)

    def run(self, formulation, multipliers):
        """Peak |history| of each component at each multiplier (NaN rows: the run did not end ok)."""
        todo = [m for m in multipliers if (formulation, m) not in self.peaks]
        if todo:
            state = self.scene.state(self.refinement, formulation)
            a = self.scene.campaign.analysis
            result = run_many(state.model, formulation, "newmark", make_outputs(state.model, self.nodes),
                              np.asarray(todo)[:, None] * self.ground, self.dt, state.initial,
                              alpha=self.scene.alpha, beta=self.scene.beta, tolerance=a.tolerance,
                              max_iterations=a.max_iterations, step_cuts=a.step_cuts, quantities=("displacement",), workers=2,
                              damping_stiffness=damping_stiffness(self.scene.campaign))
            for m, u, status in zip(todo, result["displacement"], result["status"]):
                peak = np.abs(self._histories(u)).max(axis=0)
                self.peaks[formulation, m] = peak if status == OK else np.full_like(peak, np.nan)
        return [self.peaks[formulation, m] for m in multipliers]

    def differences(self, formulation, multipliers):
        """Relative difference of each multiplier's peaks from ancf's (inf where either run failed)."""

        out = []
        for peak, reference in zip(self.run(formulation, multipliers), self.run("ancf", multipliers)):
            if not (np.all(np.isfinite(peak)) and np.all(np.isfinite(reference))) or reference.max() == 0:
                out.append(math.inf)
                continue
            kept = reference >= PEAK_FLOOR * reference.max()
            out.append(float(np.max(np.abs(peak[kept] - reference[kept]) / reference[kept])))
        return out


def _bracket(search, formulation, threshold):
    """(below, d_below, above, d_above) around the threshold by doubling or halving, two at a time."""
    d1 = search.differences(formulation, [1.0])[0]
    up = d1 < threshold
    last, d_last = 1.0, d1
    for k in range(1, LADDER + 1, 2):
        rungs = [2.0 ** (k if up else -k), 2.0 ** ((k + 1) if up else -(k + 1))]
        for rung, d in zip(rungs, search.differences(formulation, rungs)):
            if (d >= threshold) == up:
                return (last, d_last, rung, d) if up else (rung, d, last, d_last)
            last, d_last = rung, d
    return (last, d_last, math.nan, math.nan) if up else (math.nan, math.nan, last, d_last)


def _departure(search, formulation, threshold):
    below, d_below, above, d_above = _bracket(search, formulation, threshold)
    if math.isfinite(below) and math.isfinite(above):
        for _ in range(BISECTIONS):
            middle = math.sqrt(below * above)
            d = search.differences(formulation, [middle])[0]
            if d >= threshold:
                above, d_above = middle, d
            else:
                below, d_below = middle, d
    scene = search.scene
    factor = float(scene.factors[0]) if len(scene.factors) else 1.0
    pga = float(np.abs(search.ground[0]).max()) if scene.records else 0.0
    return Departure(formulation, departure_measure(scene), threshold, above, d_above, below, d_below,
                     above * factor, above * pga)


def find_departures(scene, threshold, dt, refinement, formulations=("linear", "pdelta")):
    """Where each small-displacement formulation departs from ancf by `threshold` on the scene.

    Parameters
    ----------
    scene : Scene
    threshold : float
        Relative difference of the peaks, e.g. 0.05.
    dt : float
        Newmark's step, s (the study's finest).
    refinement : int
        The mesh (the study's finest).
    formulations : sequence of str
        ``pdelta`` is left out for a scene that does not start from its static state.

    Returns
    -------
    list of Departure

    Raises
    ------
    SeisframeError
        For a scene without records (free vibration: there is no scale to vary).
    """
    if not scene.records:
        raise SeisframeError("study.departure: the scene has no [[records]]: there is no record's scale to vary")
    search = _Search(scene, dt, refinement)
    static = scene.campaign.analysis.initial == "static"
    return [_departure(search, f, threshold) for f in formulations if f != "pdelta" or static]
