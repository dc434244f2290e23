"""A study on disk: study.csv, study.nc (xarray along `setting`) and pareto.png, each written atomically."""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import xarray as xr

from .. import __version__
from .._atomic import write_atomically
from .._errors import SeisframeError
from ..store import write_dataset
from ._plot import plot_pareto

__all__ = ["VARIABLES", "DEPARTURE_VARIABLES", "LADDER_VARIABLES", "study_dataset", "departure_table", "write_study",
           "default_folder"]

VARIABLES = {  # column: (units, long_name)
    "formulation": ("1", "formulation: ancf (large displacement) or linear"),
    "integrator": ("1", "time integrator"),
    "dt": ("s", "time step"),
    "elements": ("1", "total elements of the frame"),
    "refinement": ("1", "factor applied to every member's elements"),
    "modes": ("1", "modes kept by the modal integrator (0: not a modal setting)"),
    "steps": ("1", "time steps of one run"),
    "seconds_per_run": ("s", "wall time of one run on one thread, kernels compiled (NaN: not ok)"),
    "stable": ("1", "the run ended ok and, for central difference, dt is below the critical step"),
    "status": ("1", "run status: ok, diverged or failed"),
    "error_peak_displacement": ("1", "relative error of the peak displacement against the reference, worst component"),
    "error_rms_displacement": ("1", "RMS displacement error over time relative to the RMS of the reference's motion"),
    "reference": ("1", "what the errors are measured against"),
    "reference_error_peak_displacement": ("1", "upper estimate of the reference's own peak displacement error"),
    "reference_error_rms_displacement": ("1", "upper estimate of the reference's own RMS displacement error"),
    "critical_step": ("s", "critical central-difference step of this mesh and formulation"),
    "pareto": ("1", "on the Pareto front: no stable setting is both faster and more accurate (peak)"),
    "error_peak_acceleration": ("1", "relative error of the peak absolute acceleration against the reference, worst component"),
    "error_rms_acceleration": ("1", "RMS absolute acceleration error over time relative to the RMS of the reference's about its initial value"),
    "error_peak_reaction": ("1", "relative error of the peak support reaction against the reference, worst component"),
    "error_rms_reaction": ("1", "RMS support reaction error over time relative to the RMS of the reference's about its initial value"),
    "reference_error_peak_acceleration": ("1", "upper estimate of the reference's own peak acceleration error"),
    "reference_error_rms_acceleration": ("1", "upper estimate of the reference's own RMS acceleration error"),
    "reference_error_peak_reaction": ("1", "upper estimate of the reference's own peak reaction error"),
    "reference_error_rms_reaction": ("1", "upper estimate of the reference's own RMS reaction error"),
    "predicted_seconds": ("s", "wall time of the setting's measurement (run and timed batches) predicted by a probe"),
    "measured_seconds": ("s", "measured wall time of the setting's measurement (NaN: skipped)"),
    "error_frequency": ("1", "largest relative error of the mesh's first analysis.modes frequencies against converged beam theory (modes paired by shape)"),
    "error_peak_drift": ("1", "yielding scene: relative error of the peak storey drift ratio against the reference, worst drift pair and record (ok runs only)"),
    "error_peak_hinge_rotation": ("1", "yielding scene: relative error of the peak plastic hinge rotation against the reference, worst hinge and record (ok runs only)"),
    "error_collapse_intensity": ("1", "yielding scene with a collapse limit: relative error of the collapse intensity on the ladder against the reference's, worst record"),
    "collapse_intensity": ("ladder measure", "yielding scene with a collapse limit: intensity at which the peak drift ratio reaches the limit along the ladder, interpolated (median over the records; units of the ladder's measure)"),
    "reference_error_peak_drift": ("1", "Richardson estimate of the reference's own peak drift error, from its runs at dt, 2 dt and 4 dt"),
    "reference_error_peak_hinge_rotation": ("1", "Richardson estimate of the reference's own peak hinge rotation error"),
    "reference_error_collapse_intensity": ("1", "Richardson estimate of the reference's own collapse intensity error"),
    "peak_drift": ("1", "yielding scene: largest absolute storey drift ratio of the setting's scene runs (NaN: one failed)"),
    "peak_hinge_rotation": ("rad", "yielding scene: largest absolute plastic hinge rotation of the setting's scene runs (NaN: one failed)"),
    "collapsed_runs": ("1", "the setting's runs that collapsed: 'scene RECORD' (a timed run), 'RECORD at I' (a ladder run at intensity I)"),
    "failed_runs": ("1", "the setting's runs that failed or diverged without collapsing (the setting is then not stable)"),
}
"""Units and long name of every column of the study table."""

LADDER_VARIABLES = {  # variable: (dims, units, long_name)
    "ladder_intensity": (("record", "rung"), "ladder measure", "the collapse ladder's intensities (units of its measure; NaN pads)"),
    "ladder_peak_drift": (("setting", "record", "rung"), "1", "largest absolute drift ratio of each ladder run (NaN: not run)"),
    "ladder_status": (("setting", "record", "rung"), "1", "status of each ladder run: ok, collapsed, failed, diverged ('': not run)"),
    "ladder_collapse_intensity": (("setting", "record"), "ladder measure", "each record's collapse intensity on the ladder (NaN: the limit not reached)"),
    "reference_ladder_peak_drift": (("record", "rung"), "1", "the reference's largest absolute drift ratio of each ladder run"),
    "reference_ladder_status": (("record", "rung"), "1", "the reference's status of each ladder run"),
    "reference_collapse_intensity": (("record",), "ladder measure", "the reference's collapse intensity of each record"),
}
"""A yielding scene's collapse ladder in study.nc: dims, units and long name of each variable."""

DEPARTURE_VARIABLES = {  # column: (units, long_name)
    "departure_formulation": ("1", "the small-displacement formulation compared with ancf"),
    "departure_measure": ("1", "what is compared: peak drift ratio, or peak displacement (worst component)"),
    "departure_threshold": ("1", "the relative difference of the peaks searched for"),
    "departure_multiplier": ("1", "smallest multiplier of the scene's scale found with the difference at the threshold or above (NaN: none)"),
    "departure_difference": ("1", "relative difference of the peaks from ancf's at that multiplier"),
    "departure_below": ("1", "largest multiplier found below the threshold (NaN: none)"),
    "departure_difference_below": ("1", "relative difference of the peaks from ancf's there"),
    "departure_factor": ("1", "the departure multiplier as a factor on the unscaled record"),
    "departure_pga": ("m/s2", "PGA of the record on the study's finest step at the departure multiplier"),
}
"""Units and long name of every column of departure.csv (and variable of study.nc along `departure`)."""

STRINGS = ("formulation", "integrator", "status", "reference", "collapsed_runs", "failed_runs")


def _variable(table, name):
    values = table[name].to_numpy()
    if name in STRINGS:
        return values.astype(str).astype(object)
    return values.astype(bool) if name in ("stable", "pareto") else values


def _attrs(study):
    scene, ref = study.scene, study.reference
    out = {
        "seisframe_version": __version__,
        "campaign": scene.text,
        "reference": ref.label,
        "reference_step_change": list(ref.step_change),
        "reference_mesh_change": list(ref.mesh_change),
        "reference_error_frequency": scene.frequency_error(ref.refinement),
        "duration": scene.duration,
        "records": ", ".join(r.name for r in scene.records) or "none (free vibration)",
        "scale_factor": list(map(float, scene.factors)) if len(scene.factors) else [1.0],
        "rayleigh_alpha": scene.alpha,
        "rayleigh_beta": scene.beta,
        "nodes": ", ".join(scene.nodes),
        "scene": "variant 0, first damping entry, first scale, first [study] records records; "
                 "displacement relative to the ground and absolute acceleration at the output nodes, "
                 "support reactions, every step",
        "budget": scene.spec.budget,
    }
    if scene.yielding:
        out.update(_yielding_attrs(study))
    return out


def _yielding_attrs(study):
    scene, ref = study.scene, study.reference
    out = {
        "yielding": "plastic hinges, a collapse limit or an adaptive IDA: drifts, hinge rotations and the "
                    "collapse ladder measured; the reference on the grid's finest mesh",
        "scene_intensity": list(map(float, np.atleast_1d(scene.intensity))),
        "intensity_measure": scene.measure,
        "collapse_drift": scene.collapse_drift if np.isfinite(scene.collapse_drift) else "none",
        "reference_converged": int(ref.converged),
    }
    for quantity, c in ref.convergence.items():
        key = quantity.replace(" ", "_")
        out[f"reference_{key}_changes"] = [c.change, c.coarser_change]
        out[f"reference_{key}_order"] = c.order
    if ref.ladder is not None:
        out["ladder_cap"] = ref.ladder.cap
        out["ladder"] = (f"each record at its rungs (ladder_intensity, {scene.measure}), stopped past "
                         f"{ref.ladder.cap:g} drift; collapse intensity where the largest peak drift ratio first "
                         f"reaches {ref.ladder.limit:g}, linear in it between rungs (from 0 at 0)")
    return out


def _ladder_variables(study, ds):
    ref = study.reference
    ladder = ref.ladder
    n_settings = ds.sizes["setting"]
    shape = ladder.intensity.shape
    peak = np.full((n_settings, *shape), np.nan)
    status = np.full((n_settings, *shape), "", dtype=object)
    capacity = np.full((n_settings, shape[0]), np.nan)
    for i, climbed in enumerate(study.climbs):
        if climbed is not None:
            peak[i], status[i], capacity[i] = climbed.peak_drift, climbed.status, climbed.capacity
    values = {"ladder_intensity": ladder.intensity, "ladder_peak_drift": peak, "ladder_status": status,
              "ladder_collapse_intensity": capacity, "reference_ladder_peak_drift": ref.climb.peak_drift,
              "reference_ladder_status": ref.climb.status.astype(object),
              "reference_collapse_intensity": ref.climb.capacity}
    names = [r.name for r in study.scene.records]
    ds.coords["record"] = ("record", np.array(names, dtype=object), {"units": "1", "long_name": "the scene's records"})
    ds.coords["rung"] = ("rung", np.arange(shape[1]), {"units": "1", "long_name": "rung of the collapse ladder"})
    for name, (dims, units, long_name) in LADDER_VARIABLES.items():
        units = study.scene.measure_units if units == "ladder measure" else units
        value = values[name]
        value = value.astype(str).astype(object) if value.dtype == object else value
        ds[name] = (dims, value, {"units": units, "long_name": long_name})


def departure_table(study):
    """The departures as a table: one row a formulation, the columns of DEPARTURE_VARIABLES."""
    import pandas as pd

    fields = [name.removeprefix("departure_") for name in DEPARTURE_VARIABLES]
    return pd.DataFrame([[getattr(d, f) for f in fields] for d in study.departures],
                        columns=list(DEPARTURE_VARIABLES))


def _departure_variables(study, ds):
    table = departure_table(study)
    for name, (units, long_name) in DEPARTURE_VARIABLES.items():
        values = table[name].to_numpy()
        values = values.astype(str).astype(object) if values.dtype == object else values.astype(float)
        ds[name] = ("departure", values, {"units": units, "long_name": long_name})


def study_dataset(study) -> xr.Dataset:
    """The study table as an xarray Dataset along ``setting``, units and long_name on every variable."""
    table = study.table
    coords = {"setting": ("setting", np.arange(len(table)), {"units": "1", "long_name": "setting index"})}
    for name in ("formulation", "integrator"):
        coords[name] = ("setting", _variable(table, name), dict(zip(("units", "long_name"), VARIABLES[name])))
    ds = xr.Dataset(coords=coords, attrs=_attrs(study))
    for name in table.columns:
        if name not in coords:
            units, long_name = VARIABLES[name]
            units = study.scene.measure_units if units == "ladder measure" else units
            ds[name] = ("setting", _variable(table, name), {"units": units, "long_name": long_name})
    if study.reference.ladder is not None:
        _ladder_variables(study, ds)
    if study.departures:
        _departure_variables(study, ds)
    return ds


def default_folder(campaign_file) -> Path:
    """Where a study goes by default: ``<stem>-study`` beside the campaign's ``[output] path``."""
    target = campaign_file.output_file
    return target.parent / f"{target.stem}-study"


def _atomic(path, write):
    return write_atomically(path, write, "study")


def write_study(study, folder):
    """Write ``study.csv``, ``study.nc`` and ``pareto.png`` into a folder (made if need be), and
    ``departure.csv`` when the study searched for departures.

    Returns
    -------
    list of Path
        The files.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise SeisframeError(f"{folder}: cannot make the study folder ({error.strerror})") from None
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise SeisframeError("pareto.png needs matplotlib: pip install 'matplotlib>=3.7'") from None
    nc = write_dataset(study_dataset(study), folder / "study.nc")
    csv = _atomic(folder / "study.csv", lambda tmp: study.table.to_csv(tmp, index=False, float_format="%.6g"))
    label = textwrap.fill(f"errors against {study.reference.label}", 150)  # a yielding scene's is long
    title = f"{study.scene.campaign.title or 'study'}\n{label}"
    png = _atomic(folder / "pareto.png", lambda tmp: plot_pareto(study.table, tmp, study.reference.error[0], title))
    written = [csv, nc, png]
    if study.departures:
        table = departure_table(study)
        written.append(_atomic(folder / "departure.csv", lambda tmp: table.to_csv(tmp, index=False, float_format="%.6g")))
    return written
