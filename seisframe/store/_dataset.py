"""The result dataset of FORMATS.md, built from the campaign's arrays and written atomically."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .. import __version__
from .._atomic import write_atomically
from .._errors import SeisframeError

__all__ = ["build_dataset", "write_dataset", "open_result"]

RUN = ("variant", "damping", "scale", "record")
HISTORY = {
    "displacement": ("m", "displacement relative to the ground"),
    "velocity": ("m/s", "velocity relative to the ground"),
    "acceleration": ("m/s^2", "absolute acceleration"),
    "reaction": ("N", "support reaction force"),
}


def _variant_coords(result, n_var):
    coords = {"variant": ("variant", np.arange(n_var))}
    for k, key in enumerate(result["variant_keys"]):
        values = [v[k] for v in result["variant_values"]]
        coords[key] = ("variant", np.array(values, dtype=object if isinstance(values[0], str) else None))
    return coords


def _attrs(result):
    a = result["analysis"]
    return {
        "seisframe_version": __version__,
        "campaign": result["campaign_text"],
        "analysis_type": a.type,
        "formulation": a.formulation,
        "integrator": a.integrator,
        "initial": a.initial,
    }


def _base(result):
    n_var = result["frequency"].shape[0]
    ds = xr.Dataset(coords={
        **_variant_coords(result, n_var),
        "node": ("node", np.array(result["nodes"], dtype=object)),
        "axis": ("axis", np.array(["x", "y"], dtype=object)),
        "mode": ("mode", np.arange(1, result["frequency"].shape[1] + 1)),
        "node_position": (("node", "axis"), result["node_position"],
                          {"units": "m", "long_name": "reference position of the node (variant 0)"}),
    }, attrs=_attrs(result))
    ds["frequency"] = (("variant", "mode"), result["frequency"],
                       {"units": "Hz", "long_name": "natural frequency about the initial state (0: rigid-body mode)"})
    return ds


def build_dataset(result) -> xr.Dataset:
    """The xarray dataset of one campaign's result (see FORMATS.md)."""
    ds = _base(result)
    if result["kind"] == "static":
        ds["displacement"] = (("variant", "node", "axis"), result["displacement"],
                              {"units": "m", "long_name": "static displacement under gravity and loads"})
        ds = ds.assign_coords(support=("support", np.array(result["supports"], dtype=object)))
        ds["reaction"] = (("variant", "support", "axis"), result["reaction"],
                          {"units": "N", "long_name": "support reaction force"})
        return ds
    if result["kind"] == "modal":
        ds["mode_shape"] = (("variant", "mode", "node", "axis"), result["mode_shape"],
                            {"units": "1", "long_name": "mode shape, largest position component 1"})
        ds["rigid_modes"] = (("variant",), result["rigid_modes"],
                             {"units": "1", "long_name": "number of rigid-body (zero-frequency) modes"})
        return ds
    return _dynamic(ds, result)


def _dynamic(ds, result):
    records = result["records"]
    every = result["every"]
    dt = result["dt"]
    n_t = result["n_steps"] // every + 1
    ds.attrs["dt"] = dt
    ds.attrs["output_every"] = every
    ds = ds.assign_coords(
        damping=("damping", np.asarray(result["damping_values"], dtype=float),
                 {"long_name": "damping ratio" if result["damping_kind"] == "zeta" else "damping pair index",
                  "units": "1"}),
        time=("time", np.arange(n_t) * dt * every, {"units": "s", "long_name": "time"}),
    )
    run = ("variant", "damping", "scale", "record") if records else ("variant", "damping")
    if records:
        ds = ds.assign_coords(_record_coords(result))
    squeeze = (slice(None), slice(None)) + ((0, 0) if not records else ())
    for q, data in result["histories"].items():
        units, long_name = HISTORY[q]
        last = ("support", "axis") if q == "reaction" else ("node", "axis")
        if q == "reaction":
            ds = ds.assign_coords(support=("support", np.array(result["supports"], dtype=object)))
        ds[q] = ((*run, "time", *last), data[squeeze], {"units": units, "long_name": long_name})
        ds[f"peak_{q}"] = ((*run, *last), np.fmax.reduce(np.abs(data[squeeze]), axis=len(run)),
                           {"units": units, "long_name": f"peak absolute {long_name}"})
    ds["status"] = (run, result["status"][squeeze].astype(str),
                    {"long_name": "run status: ok, diverged or failed"})
    ds["rayleigh_alpha"] = (("variant", "damping"), result["rayleigh_alpha"],
                            {"units": "1/s", "long_name": "mass-proportional Rayleigh coefficient"})
    ds["rayleigh_beta"] = (("variant", "damping"), result["rayleigh_beta"],
                           {"units": "s", "long_name": "bending-stiffness-proportional Rayleigh coefficient"})
    ds["initial_displacement"] = (("variant", "node", "axis"), result["initial"],
                                  {"units": "m", "long_name": "initial displacement (static equilibrium or 0)"})
    if np.isfinite(result["critical_step"]).any():
        ds["critical_step"] = (("variant",), result["critical_step"],
                               {"units": "s", "long_name": "critical central-difference step"})
    if records:
        ds["scale_factor"] = (("variant", "scale", "record"), result["scale_factor"],
                              {"units": "1", "long_name": "factor applied to the record"})
        ground = result["scale_factor"][0][:, :, None] * result["unit_ground"][None, :, ::every]
        ds["ground_acceleration"] = (("scale", "record", "time"), ground,
                                     {"units": "m/s^2", "long_name": "scaled ground acceleration (variant 0's factor)"})
        ds.attrs["record_processing"] = result["processing"]
        ds = _intensity(ds, result)
    return ds


MEASURES = {  # name in the result: (key of intensity_measures, units, long name, power of the scale factor)
    "pga": ("pga", "m/s^2", "peak ground acceleration of the scaled input", 1),
    "pgv": ("pgv", "m/s", "peak ground velocity of the scaled input", 1),
    "pgd": ("pgd", "m", "peak ground displacement of the scaled input", 1),
    "arias_intensity": ("arias", "m/s", "Arias intensity of the scaled input", 2),
    "significant_duration": ("d5_95", "s", "significant duration D5-95 of the input", 0),
    "cav": ("cav", "m/s", "cumulative absolute velocity of the scaled input", 1),
}


def _intensity(ds, result):
    """Intensity measures of every input (variant, scale, record) and the records' 5 % spectra."""
    factor = result["scale_factor"]
    for name, (key, units, long_name, power) in MEASURES.items():
        ds[name] = (("variant", "scale", "record"), np.abs(factor) ** power * result["measures"][key][None, None, :],
                    {"units": units, "long_name": long_name})
    ds = ds.assign_coords(period=("period", result["periods"], {"units": "s", "long_name": "period"}))
    ds["spectrum"] = (("record", "period"), result["spectrum"],
                      {"units": "m/s^2", "long_name": "5 %-damped pseudo-spectral acceleration of the unscaled input"})
    return ds


def _record_coords(result):
    records = result["records"]

    def meta(key):
        return np.array([str(r.metadata.get(key, "")) for r in records], dtype=object)

    return {
        "scale": ("scale", np.asarray(result["scale_values"], dtype=float), {"kind": result["scale_kind"]}),
        "record": ("record", np.array([r.name for r in records], dtype=object)),
        "record_file": ("record", meta("source")),
        "record_event": ("record", meta("event")),
        "record_station": ("record", meta("station")),
        "record_component": ("record", meta("component")),
        "record_dt": ("record", np.array([float(r.metadata.get("dt", r.dt)) for r in records]),
                      {"units": "s", "long_name": "time step of the file"}),
        "record_npts": ("record", np.array([int(r.metadata.get("npts", r.npts)) for r in records]),
                        {"units": "1", "long_name": "number of points in the file"}),
        "record_units": ("record", meta("units")),
        "record_format": ("record", meta("format")),
    }


def write_dataset(ds: xr.Dataset, path) -> Path:
    """Write to netCDF4 atomically: a temporary file beside the target, renamed over it when complete."""
    return write_atomically(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4"), "result")


def open_result(path) -> xr.Dataset:
    """Open a result dataset written by ``seisframe run`` (lazily; the caller closes it).

    Raises
    ------
    SeisframeError
        The file is missing, not netCDF or not a seisframe result.
    """
    path = Path(path)
    if not path.is_file():
        raise SeisframeError(f"{path}: no such file")
    try:
        ds = xr.open_dataset(path)
    except Exception:  # netCDF-C's and xarray's own errors: not a readable netCDF file
        raise SeisframeError(f"{path}: not a readable netCDF file") from None
    if "seisframe_version" not in ds.attrs:
        ds.close()
        raise SeisframeError(f"{path}: not a seisframe result (no seisframe_version attribute)")
    return ds
