"""A pushover campaign: each variant's static state, then its lateral pattern pushed to the target drift.

The pattern (``[analysis] pattern``), forces on the free coordinates at load factor 1:

- ``"uniform"``: ``M ι``, the inertia forces of a uniform unit ground acceleration along x (every mass
  of the frame, lumped and the members' consistent mass, on the free coordinates), N per m/s²;
- ``"mode"``: ``M φ₁``, the first flexible mode's inertia forces, signed so that the control node moves
  in +x, largest component 1 N;
- a table ``{node = weight}``: a horizontal force of `weight` N at each node named.

The base shear is ``λ ιᵀP``, the pattern's horizontal resultant times λ: by the frame's horizontal
equilibrium, minus the change of the supports' horizontal reactions from the static state, positive
in the push direction.

Beside the curve each variant's FEMA P695 properties are stored (`seisframe.analysis.pushover_point`:
V_max, δ_y,eff, δ_u, μ_T, Ω), C0 from the fundamental lateral mode's shape at the control node (on the
full mesh, kept or not).
"""
import warnings

import numpy as np

from .._errors import SeisframeError, SeisframeWarning
from ..analysis import fundamental_lateral_mode, missing_properties, properties_dataset, pushover_point
from ..solvers import make_system
from ..solvers._pushover import pushover_solve
from ..store import PushoverResult
from ._plan import frame_info, same_nodes
from ._variants import at_nodes, mode_shapes, prepare_variant

__all__ = ["run_pushover", "load_pattern", "control_height"]


def control_height(frame, control):
    """Height of the control node above the lowest support, m."""
    if control not in frame.nodes:
        raise SeisframeError(f"analysis.control: no node {control!r} in [frame] nodes")
    height = frame.nodes[control][1] - min(frame.nodes[s][1] for s in frame.supports)
    if height <= 0:
        raise SeisframeError(f"analysis.control: node {control!r} is not above the lowest support (height "
                             f"{height:g} m): a roof drift needs a height")
    return height


def _x_index(model, node, key):
    """The free coordinate of a node's x position."""
    if node not in model.node_names:
        raise SeisframeError(f"{key}: no node {node!r} in [frame] nodes")
    index = int(model.node_index[model.node_names.index(node), 0])
    if index < 0:
        raise SeisframeError(f"{key}: node {node!r} cannot move horizontally (a support)")
    return index


def load_pattern(variant, pattern, control):
    """The lateral forces at load factor 1 on the free coordinates, N (see the module's docstring)."""
    model = variant.model
    if isinstance(pattern, dict):
        out = np.zeros(model.n_coordinates)
        for node, weight in pattern.items():
            out[_x_index(model, node, "analysis.pattern")] += weight
    elif pattern == "uniform":
        out = np.array(model.ground_influence, dtype=float)
    else:
        out = model.mass_matrix @ variant.shapes[:, variant.rigid]
        out /= np.abs(out).max()
        out *= np.sign(variant.shapes[control, variant.rigid]) or 1.0
    if not np.any(out):
        raise SeisframeError("analysis.pattern: the lateral load pattern is zero")
    return out


def _push(cv, variant):
    """One variant's push: (curve, pattern, control index, height)."""
    a = cv.analysis
    height = control_height(cv.frame, a.control)
    if variant.rigid:
        raise SeisframeError(f"frame: the structure is a mechanism ({variant.rigid} rigid-body mode(s)): it "
                             "cannot be pushed")
    control = _x_index(variant.model, a.control, "analysis.control")
    pattern = load_pattern(variant, a.pattern, control)
    system = make_system(variant.model, a.formulation, state=variant.initial)
    curve = pushover_solve(system, variant.initial, pattern, control, a.target_drift * height, a.steps,
                           a.tolerance, a.max_iterations)
    return curve, pattern, height


def run_pushover(campaign_file) -> PushoverResult:
    """Every variant's pushover curve.

    Raises
    ------
    SeisframeError
        For an unknown control or pattern node, a control node not above the supports, a mechanism.
    """
    variants = [prepare_variant(cv, "static") for cv in campaign_file.variants]
    nodes = same_nodes(campaign_file, variants)
    model = variants[0].model
    pushes = [_push(cv, v) for cv, v in zip(campaign_file.variants, variants)]
    control = campaign_file.campaign.analysis.control
    for k, (cv, (curve, pattern, height)) in enumerate(zip(campaign_file.variants, pushes)):
        if curve.reached < cv.analysis.steps:
            _say_stopped(campaign_file, k, cv, curve, pattern, height)
    lateral = [v.model.ground_direction for v in variants]
    info = frame_info(campaign_file, variants, nodes)
    shear = np.array([c.load_factor * (ix @ p) for (c, p, _), ix in zip(pushes, lateral)])
    hinges = list(model.hinge_names)
    plastic = [c.hinge_theta - c.hinge_moment / v.model.hinge_parameters[:, 0] for (c, _, _), v in zip(pushes, variants)]
    return PushoverResult(
        frame=info, control=control,
        roof_displacement=np.array([c.control for c, _, _ in pushes]), base_shear=shear,
        load_factor=np.array([c.load_factor for c, _, _ in pushes]),
        roof_drift=np.array([c.control / h for c, _, h in pushes]), hinges=hinges,
        hinge_rotation=np.array(plastic) if hinges else None,
        hinge_moment=np.array([c.hinge_moment for c, _, _ in pushes]) if hinges else None,
        displacement=np.array([at_nodes(v.model, nodes, c.displacement) for (c, _, _), v in zip(pushes, variants)]),
        reached_steps=np.array([c.reached for c, _, _ in pushes]),
        properties=_properties(campaign_file, variants, info, np.array([c.control for c, _, _ in pushes]), shear))


def _say_stopped(campaign_file, k, cv, curve, pattern, height):
    """One line naming the campaign file and the variant: where its push stopped, and whether past its
    peak (a storey that softens while the others unload can snap the control node back: displacement
    control of one node cannot follow that)."""
    reached = curve.control[: curve.reached + 1]
    shear = curve.load_factor[: curve.reached + 1]
    past = np.nanargmax(shear) < curve.reached
    words = (f"analysis: the push of variant {k} stopped at step {curve.reached} of {cv.analysis.steps}, roof drift "
             f"{100 * reached[-1] / height:.3g} % (Newton failed even with halved increments: "
             + ("past its peak, the base shear there "
                f"{shear[-1] / np.nanmax(shear):.3g} x the peak: a snap-back of the control node, or a mechanism"
                if past else "a mechanism") + "); the curve beyond is NaN")
    warnings.warn_explicit(SeisframeWarning(words), SeisframeWarning, filename=str(campaign_file.path), lineno=0,
                           module="seisframe")


def _properties(campaign_file, variants, info, roof, shear):
    """Each variant's P695 properties (`seisframe.analysis.pushover_point`) as a dataset on variant; NaN,
    with a warning, for a curve with no positive base shear."""
    control = campaign_file.campaign.analysis.control
    found = []
    for k, (cv, variant) in enumerate(zip(campaign_file.variants, variants)):
        mode = fundamental_lateral_mode(info.effective_mass[k, :, 0])
        phi = mode_shapes(variant, variant.model, [control], cv.analysis.modes)[mode, 0, 0]
        a = cv.analysis
        if not np.any(np.isfinite(shear[k][1:]) & (shear[k][1:] > 0)):
            warnings.warn_explicit(SeisframeWarning(f"analysis: variant {k}'s pushover curve has no positive base "
                                                    "shear: its V_max, yield point and ductility are NaN"),
                                   SeisframeWarning, filename=str(campaign_file.path), lineno=0, module="seisframe")
            found.append(missing_properties(a.code_period, a.design_base_shear))
            continue
        found.append(pushover_point(roof[k], shear[k], c0=phi * info.participation_factor[k, mode, 0],
                                    mass=float(info.participating_mass[k, 0]),
                                    first_period=1.0 / float(info.frequency[k, mode]), code_period=a.code_period,
                                    design_base_shear=a.design_base_shear))
    return properties_dataset(found, np.arange(len(variants)))
