"""Running a campaign: every variant × damping × scale × record, into plain arrays for the store."""
from __future__ import annotations

import hashlib
import json
import tomllib
from dataclasses import dataclass

import numpy as np

from .._errors import SeisframeError
from ..model import build_model
from ..solvers import (critical_step, equilibrium, make_outputs, natural_modes, rayleigh_coefficients, run_many,
                       static_support_forces, tangent_stiffness)
from ._inputs import (DEFAULT_SPECTRUM_PERIODS, input_measures, processing_note, read_inputs, scale_factors,
                      time_grid, unit_ground)

__all__ = ["Variant", "prepare_variant", "output_nodes", "damping_table", "run_campaign", "fingerprint"]


@dataclass
class Variant:
    """One frame variant ready to run: its model, initial state and modes about it.

    Attributes
    ----------
    model : Model
    initial : ndarray (n,)
        Initial displacement, m (equilibrium under gravity and loads, or zero).
    omega : ndarray (n,)
        All circular frequencies about the initial state, rad/s, ascending (rigid-body modes 0).
    shapes : ndarray (n, n)
        Mass-normalised mode shapes.
    rigid : int
        Number of rigid-body modes.
    """

    model: object
    initial: np.ndarray
    omega: np.ndarray
    shapes: np.ndarray
    rigid: int

    @property
    def flexible_omega(self):
        """Circular frequencies of the flexible modes, rad/s."""
        return self.omega[self.rigid:]

    @property
    def first_period(self):
        """Period of the first flexible mode, s (inf for none)."""
        w = self.flexible_omega
        return 2 * np.pi / w[0] if len(w) else np.inf


def prepare_variant(campaign, initial=None) -> Variant:
    """Build the model of one variant, its initial state and its modes.

    Parameters
    ----------
    campaign : Campaign
        One validated variant.
    initial : {"static", "undeformed"}, optional
        Default: the campaign's analysis.initial.
    """
    a = campaign.analysis
    model = build_model(campaign.frame, campaign.sections)
    initial = initial or a.initial
    if initial == "static":
        u0 = equilibrium(model, a.formulation, a.load_steps, min(a.tolerance, 1e-10), a.max_iterations)
    else:
        u0 = np.zeros(model.n_coordinates)
    omega, shapes, rigid = natural_modes(model.mass_matrix, tangent_stiffness(model, a.formulation, u0))
    return Variant(model, u0, omega, shapes, rigid)


def output_nodes(campaign, model):
    """The mesh nodes the result keeps: the file's list, every mesh node ("all"), or the named ones."""
    nodes = campaign.output.nodes
    if nodes == "all":
        return list(model.node_names)
    return list(nodes) if nodes is not None else model.node_names[: model.n_frame_nodes]


def damping_table(campaign, variant):
    """Rayleigh (α, β) of each entry of the damping axis, and the axis' coordinate values."""
    d = campaign.damping
    if d is None:
        return [(0.0, 0.0)], [0.0]
    if d.zeta is None:
        return list(zip(d.alpha, d.beta)), list(range(len(d.alpha)))
    pairs = [rayleigh_coefficients(variant.flexible_omega, z, d.modes) for z in d.zeta]
    return pairs, list(d.zeta)


def mode_shapes(variant, model, nodes, n_modes):
    """Position components of the first modes at the output nodes, max |component| = 1: (mode, node, 2)."""
    rows = model.node_index[[model.node_names.index(n) for n in nodes]]
    shapes = np.zeros((n_modes, len(nodes), 2))
    for m in range(min(n_modes, variant.shapes.shape[1])):
        phi = variant.shapes[:, m]
        values = np.where(rows >= 0, phi[np.maximum(rows, 0)], 0.0)
        # normalise on every position coordinate, not only the kept ones
        positions = phi[model.node_index[model.node_index >= 0]]
        peak = positions[np.argmax(np.abs(positions))] if positions.size else 1.0
        shapes[m] = values / (peak if peak != 0 else 1.0)
    return shapes


def _frequencies(variant, n_modes):
    out = np.full(n_modes, np.nan)
    k = min(n_modes, len(variant.omega))
    out[:k] = variant.omega[:k] / (2 * np.pi)
    return out


def _check_explicit(campaign, variant, index, dt, force):
    if campaign.analysis.integrator != "central-difference":
        return np.nan
    a = campaign.analysis
    limit = critical_step(variant.model, a.formulation, variant.initial)
    if dt > limit and not (a.force or force):
        raise SeisframeError(
            f"analysis.dt: {dt:g} s is above the critical central-difference step {limit:.3g} s of variant "
            f"{index}; use a step below it, an implicit integrator, or set analysis.force = true (--force)")
    return limit


def run_campaign(campaign_file, *, force=False, progress=None, workers=None, checkpoint=None):
    """Run every analysis of a campaign file.

    Parameters
    ----------
    campaign_file : CampaignFile
    force : bool
        Run central difference above its critical step anyway.
    progress : callable, optional
        Called with (done, total) after each variant × damping.
    workers : int, optional
        Threads for the runs of one variant × damping.
    checkpoint : seisframe.store.Checkpoint, optional
        Where finished run sets are kept and found again (a dynamic campaign resumes from them).

    Returns
    -------
    dict
        Plain arrays and axis values, as `seisframe.store.build_dataset` takes them.
    """
    c = campaign_file.campaign
    kind = c.analysis.type
    if kind == "static":
        return _run_static(campaign_file)
    if kind == "modal":
        return _run_modal(campaign_file)
    return _run_dynamic(campaign_file, force, progress, workers, checkpoint)


def fingerprint(campaign_file, force=False) -> str:
    """What a campaign's results depend on: its tables (all but [study]), its record files (size and
    time), seisframe's version and --force. A checkpoint made for another fingerprint is not resumed."""
    from .. import __version__

    tables = {k: v for k, v in tomllib.loads(campaign_file.text).items() if k != "study"}
    digest = hashlib.sha256()
    digest.update(f"{__version__}\n{force}\n{json.dumps(tables, sort_keys=True, default=str)}".encode())
    for spec in campaign_file.campaign.records:
        path = campaign_file.resolve(spec.file)
        stat = path.stat() if path.is_file() else None
        digest.update(f"\n{path}:{stat.st_size if stat else -1}:{stat.st_mtime_ns if stat else -1}".encode())
    return digest.hexdigest()


def _common(campaign_file, variants, nodes):
    c = campaign_file.campaign
    return {
        "kind": c.analysis.type,
        "campaign_text": campaign_file.text,
        "analysis": c.analysis,
        "variant_keys": campaign_file.variant_keys,
        "variant_values": campaign_file.variant_values,
        "nodes": nodes,
        "node_position": _node_position(variants[0].model, nodes),
        "frequency": np.array([_frequencies(v, c.analysis.modes) for v in variants]),
    }


def _node_position(model, nodes):
    return model.node_position[[model.node_names.index(n) for n in nodes]]


def _same_nodes(campaign_file, variants):
    nodes = [output_nodes(cv, v.model) for cv, v in zip(campaign_file.variants, variants)]
    if any(n != nodes[0] for n in nodes):
        raise SeisframeError("output.nodes: \"all\" keeps every mesh node, and the variants mesh differently; "
                             "name the nodes to keep")
    return nodes[0]


def _run_static(campaign_file):
    variants = [prepare_variant(cv, "static") for cv in campaign_file.variants]
    nodes = _same_nodes(campaign_file, variants)
    out = _common(campaign_file, variants, nodes)
    out["displacement"] = np.array([_at_nodes(v.model, nodes, v.initial) for v in variants])
    out["reaction"] = np.array([_static_reaction(v, cv.analysis.formulation)
                                for cv, v in zip(campaign_file.variants, variants)])
    out["supports"] = variants[0].model.support_names
    return out


def _at_nodes(model, nodes, u):
    rows = model.node_index[[model.node_names.index(n) for n in nodes]]
    return np.where(rows >= 0, u[np.maximum(rows, 0)], 0.0)


def _static_reaction(variant, formulation):
    """Support forces (support, axis) of the static state, N, zero where an axis is free."""
    model = variant.model
    rows = static_support_forces(model, formulation, variant.initial)
    index = model.reaction_index
    return np.where(index >= 0, rows[np.maximum(index, 0)], 0.0)


def _run_modal(campaign_file):
    c = campaign_file.campaign
    variants = [prepare_variant(cv) for cv in campaign_file.variants]
    nodes = _same_nodes(campaign_file, variants)
    out = _common(campaign_file, variants, nodes)
    out["mode_shape"] = np.array([mode_shapes(v, v.model, nodes, c.analysis.modes) for v in variants])
    out["rigid_modes"] = np.array([v.rigid for v in variants])
    return out


def _run_dynamic(campaign_file, force, progress, workers, checkpoint):
    c = campaign_file.campaign
    a = c.analysis
    records = read_inputs(campaign_file)
    dt, n_steps = time_grid(a, records)
    unit = unit_ground(records, dt, n_steps, c.processing.resample) if records else np.zeros((1, n_steps + 1))
    variants = [prepare_variant(cv) for cv in campaign_file.variants]
    nodes = _same_nodes(campaign_file, variants)
    out = _common(campaign_file, variants, nodes)
    tables = [damping_table(cv, v) for cv, v in zip(campaign_file.variants, variants)]
    n_scale = len(c.scale.values) if records else 1
    n_record = max(len(records), 1)
    n_var, n_damp = len(variants), len(tables[0][0])
    n_t = n_steps // c.output.every + 1
    shape = (n_var, n_damp, n_scale, n_record)
    supports = variants[0].model.support_names
    quantities = c.output.quantities
    hist = {q: np.full((*shape, n_t, len(nodes), 2), np.nan) for q in quantities if q != "reaction"}
    if "reaction" in quantities:
        hist["reaction"] = np.full((*shape, n_t, len(supports), 2), np.nan)
    status = np.full(shape, "failed", dtype=object)
    factors = np.ones((n_var, n_scale, n_record))
    alpha, beta = np.zeros((n_var, n_damp)), np.zeros((n_var, n_damp))
    limits = np.full(n_var, np.nan)
    total, done = n_var * n_damp, 0
    for iv, (cv, v) in enumerate(zip(campaign_file.variants, variants)):
        pairs, _ = tables[iv]
        if records:
            factors[iv] = scale_factors(cv.scale, records, v.first_period)
        limits[iv] = _check_explicit(cv, v, iv, dt, force)
        ground = (factors[iv][:, :, None] * unit[None, :, :]).reshape(n_scale * n_record, -1)
        for idamp, (al, be) in enumerate(pairs):
            alpha[iv, idamp], beta[iv, idamp] = al, be
            key = f"variant-{iv}-damping-{idamp}"
            piece = checkpoint.load(key) if checkpoint is not None else None
            if piece is None:
                piece = _run_set(cv, v, nodes, ground, dt, al, be, quantities, workers)
                if checkpoint is not None:
                    checkpoint.save(key, piece)
            for q in hist:
                hist[q][iv, idamp] = piece[q].reshape(hist[q].shape[2:])
            status[iv, idamp] = piece["status"].reshape(n_scale, n_record)
            done += 1
            if progress:
                progress(done, total)
    out.update({
        "records": records, "dt": dt, "every": c.output.every, "n_steps": n_steps, "histories": hist, "status": status,
        "scale_factor": factors, "unit_ground": unit, "rayleigh_alpha": alpha, "rayleigh_beta": beta,
        "damping_values": tables[0][1], "damping_kind": "zeta" if (c.damping and c.damping.zeta) else "explicit",
        "scale_kind": c.scale.kind, "scale_values": c.scale.values, "supports": supports,
        "critical_step": limits, "initial": np.array([_at_nodes(v.model, nodes, v.initial) for v in variants]),
        "processing": processing_note(c.processing, c.scale.time),
    })
    if records:
        periods = np.asarray(c.output.spectrum_periods or DEFAULT_SPECTRUM_PERIODS, dtype=float)
        out["measures"], out["spectrum"] = input_measures(records, periods)
        out["periods"] = periods
    return out


def _run_set(campaign, variant, nodes, ground, dt, alpha, beta, quantities, workers):
    """Every run of one variant × damping: histories (run, time, node or support, 2) and status (run,)."""
    a = campaign.analysis
    outputs = make_outputs(variant.model, nodes, campaign.output.every)
    result = run_many(variant.model, a.formulation, a.integrator, outputs, ground, dt, variant.initial,
                      alpha=alpha, beta=beta, hht_alpha=a.hht_alpha, tolerance=a.tolerance,
                      max_iterations=a.max_iterations, modes=a.modes, quantities=quantities, workers=workers)
    n_runs, n_t = ground.shape[0], result["displacement"].shape[1]
    piece = {"status": result["status"].astype(str)}
    for q in quantities:
        if q == "reaction":
            piece[q] = _reaction_by_support(variant.model, result[q])
        else:
            piece[q] = result[q].reshape(n_runs, n_t, len(nodes), 2)
    return piece


def _reaction_by_support(model, rows):
    """(runs, time, rows) → (runs, time, support, 2), zero where a support leaves an axis free."""
    index = model.reaction_index
    picked = rows[..., np.maximum(index, 0)]
    return np.where(index >= 0, picked, 0.0)
