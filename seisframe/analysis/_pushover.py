"""The properties FEMA P695 reads from a pushover curve (§6.3, "Nonlinear static (pushover) analysis"):
the maximum base shear V_max, the effective yield roof displacement δ_y,eff (eq. 6-7), the ultimate
roof displacement δ_u (at 0.8 V_max on the descending branch), the period-based ductility
μ_T = δ_u / δ_y,eff (eq. 6-6) and the overstrength Ω = V_max / V (eq. 6-5).

δ_y,eff = C0 (V_max / W) (g / 4π²) max(T, T1)² (eq. 6-7), where

- C0 = φ_1,r Γ_1 (eq. 6-8: φ_1,r Σ m_x φ_1,x / Σ m_x φ²_1,x with a consistent mass matrix for Σ m_x: the
  stored ``participation_factor`` Γ of the stored ``mode_shape`` φ, read at the control node), of the
  fundamental lateral mode: of the stored modes, the one of the largest effective modal mass along x
  (mode 1 of a regular frame);
- W / g the seismic mass: the mass the ground moves through the frame horizontally
  (``participating_mass`` along x: every mass, lumped and the members' consistent mass, less what the
  supports carry directly), so that g cancels and a campaign with ``gravity = 0`` has one too;
- T1 the fundamental lateral mode's period (``natural_period``, about the static state), T the code
  period C_u T_a (``[analysis] code_period``) where given, else T1.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .._errors import SeisframeError
from ..vocabulary import PUSHOVER_PROPERTIES, attributes

__all__ = ["ULTIMATE_FRACTION", "PushoverProperties", "PUSHOVER_PROPERTIES", "fundamental_lateral_mode",
           "ultimate_point", "pushover_point", "missing_properties", "properties_dataset",
           "pushover_ductility", "pushover_properties"]

ULTIMATE_FRACTION = 0.8
"""δ_u is where the base shear has dropped to this fraction of V_max after the peak (P695 §6.3: 20 %
strength loss)."""


@dataclass(frozen=True)
class PushoverProperties:
    """The FEMA P695 properties of one pushover curve.

    Attributes
    ----------
    max_base_shear : float
        V_max, the largest base shear of the curve, N.
    effective_yield_displacement : float
        δ_y,eff, eq. 6-7, m.
    ultimate_displacement : float
        δ_u, m: where the base shear first drops to 0.8 V_max after V_max (linear between the steps);
        the last point of the curve where it never does (`ultimate_censored`).
    ultimate_base_shear : float
        The base shear at δ_u, N (0.8 V_max, or the last point's).
    ultimate_censored : bool
        The curve never drops to 0.8 V_max: δ_u is its last point and μ_T a lower bound.
    period_based_ductility : float
        μ_T = δ_u / δ_y,eff, eq. 6-6, 1.
    overstrength : float
        Ω = V_max / V, eq. 6-5, 1 (NaN without a design base shear V).
    c0 : float
        C0 = φ_1,r Γ_1, eq. 6-8, 1.
    effective_yield_period : float
        max(T, T1), the period of eq. 6-7, s.
    code_period : float
        T = C_u T_a, s (NaN: not given, T1 used).
    design_base_shear : float
        V, N (NaN: not given).
    """

    max_base_shear: float
    effective_yield_displacement: float
    ultimate_displacement: float
    ultimate_base_shear: float
    ultimate_censored: bool
    period_based_ductility: float
    overstrength: float
    c0: float
    effective_yield_period: float
    code_period: float
    design_base_shear: float


def fundamental_lateral_mode(effective_mass_x) -> int:
    """The index of the fundamental lateral mode: the largest effective modal mass along x.

    Parameters
    ----------
    effective_mass_x : array_like (mode,)
        Effective modal masses along x, kg (NaN past the last mode).
    """
    mass = np.asarray(effective_mass_x, dtype=float)
    if not np.isfinite(mass).any() or np.nanmax(mass) <= 0.0:
        raise SeisframeError("no mode moves along x: the frame has no fundamental lateral mode (C0, T1)")
    return int(np.nanargmax(mass))


def _finite_curve(roof, shear):
    roof, shear = np.asarray(roof, dtype=float), np.asarray(shear, dtype=float)
    kept = np.isfinite(roof) & np.isfinite(shear)
    return roof[kept], shear[kept]


def ultimate_point(roof, shear, fraction=ULTIMATE_FRACTION):
    """Where the base shear first drops to `fraction` of its maximum after the maximum (P695 §6.3).

    Linear between the two steps that bracket it (the curve is drawn as straight lines between its
    steps); the last point of the curve where it never drops that far.

    Parameters
    ----------
    roof, shear : array_like (step,)
        The pushover curve: roof displacement (m) and base shear (N); NaN steps (past a stop) left out.
    fraction : float
        Of V_max, default `ULTIMATE_FRACTION` (0.8).

    Returns
    -------
    displacement, base_shear : float
        δ_u (m) and the base shear there (N).
    censored : bool
        True where the curve never drops to the fraction: δ_u is the last point.
    """
    x, v = _finite_curve(roof, shear)
    peak = int(np.argmax(v))
    limit = fraction * v[peak]
    dropped = np.nonzero(v[peak:] <= limit)[0]
    if dropped.size == 0:
        return float(x[-1]), float(v[-1]), True
    k = peak + int(dropped[0])
    t = (v[k - 1] - limit) / (v[k - 1] - v[k])
    return float(x[k - 1] + t * (x[k] - x[k - 1])), float(limit), False


def _optional(value):
    return float("nan") if value is None or not math.isfinite(value) else float(value)


def pushover_point(roof, shear, *, c0, mass, first_period, code_period=None, design_base_shear=None):
    """The P695 properties of one pushover curve (see the module's docstring).

    Parameters
    ----------
    roof, shear : array_like (step,)
        Roof displacement from the static state (m) and base shear (N), step 0 the static state.
    c0 : float
        φ_1,r Γ_1 of the fundamental lateral mode (eq. 6-8), 1.
    mass : float
        W / g, the seismic mass, kg.
    first_period : float
        T1, s.
    code_period : float, optional
        T = C_u T_a, s; None or NaN: T1.
    design_base_shear : float, optional
        V, N; None or NaN: Ω is NaN.

    Returns
    -------
    PushoverProperties

    Raises
    ------
    SeisframeError
        A curve with no positive base shear, a mass or period that is not positive.
    """
    x, v = _finite_curve(roof, shear)
    if x.size < 2 or v.max() <= 0.0:
        raise SeisframeError("the pushover curve has no positive base shear: no V_max, no yield point")
    for name, value in (("mass", mass), ("first_period", first_period)):
        if not (math.isfinite(value) and value > 0.0):
            raise SeisframeError(f"{name} {value!r} is not positive: no effective yield displacement")
    code, design = _optional(code_period), _optional(design_base_shear)
    v_max = float(v.max())
    period = max(first_period, code) if math.isfinite(code) else float(first_period)
    yield_displacement = c0 * v_max / mass * period ** 2 / (4.0 * math.pi ** 2)  # (V/W) g T²/4π², W = m g
    ultimate, at_ultimate, censored = ultimate_point(x, v)
    return PushoverProperties(
        max_base_shear=v_max, effective_yield_displacement=float(yield_displacement), ultimate_displacement=ultimate,
        ultimate_base_shear=at_ultimate, ultimate_censored=censored,
        period_based_ductility=float(ultimate / yield_displacement), overstrength=v_max / design,
        c0=float(c0), effective_yield_period=float(period), code_period=code, design_base_shear=design)


def missing_properties(code_period=None, design_base_shear=None) -> PushoverProperties:
    """The properties of a curve that has none (a push stopped before any positive base shear): NaN."""
    nan = float("nan")
    return PushoverProperties(nan, nan, nan, nan, True, nan, nan, nan, nan, _optional(code_period),
                              _optional(design_base_shear))


NO_DESIGN_SHEAR = "NaN: no design base shear given ([analysis] design_base_shear)"
"""The note of the overstrength where no design base shear is given."""


def properties_dataset(properties, variant) -> xr.Dataset:
    """The properties of each variant as variables on ``variant``, with units and long names.

    Parameters
    ----------
    properties : sequence of PushoverProperties
        One a variant.
    variant : array_like
        The ``variant`` coordinate.
    """
    out = xr.Dataset(coords={"variant": ("variant", np.asarray(variant))})
    for name in PUSHOVER_PROPERTIES:
        values = np.array([getattr(p, name) for p in properties])
        out[name] = (("variant",), values, attributes(name))
    if np.isnan(out["overstrength"].values).any():
        out["overstrength"].attrs["note"] = NO_DESIGN_SHEAR
    if out["ultimate_censored"].values.any():
        out["ultimate_censored"].attrs["note"] = (f"the curve never drops to {ULTIMATE_FRACTION:g} V_max: "
                                                  "ultimate_displacement is its last point, "
                                                  "period_based_ductility a lower bound")
    return out


def _per_variant(value, n, name):
    """A scalar or one value a variant, as an array (n,)."""
    values = np.broadcast_to(np.asarray(np.nan if value is None else value, dtype=float), (n,))
    if values.shape != (n,):
        raise SeisframeError(f"{name}: give one value or one a variant ({n})")
    return values


def _stored(ds, name, n):
    return ds[name].values.astype(float) if name in ds else np.full(n, np.nan)


def _c0(ds, mode):
    """C0 of each variant from the stored mode shape at the control node, or the stored ``c0``."""
    control = ds.attrs.get("control")
    nodes = [str(n) for n in ds["node"].values]
    if control in nodes and "mode_shape" in ds:
        phi = ds["mode_shape"].sel(axis="x").transpose("variant", "mode", "node").values[:, :, nodes.index(control)]
        gamma = ds["participation_factor"].sel(axis="x").transpose("variant", "mode").values
        rows = np.arange(phi.shape[0])
        return phi[rows, mode] * gamma[rows, mode]
    if "c0" in ds:
        return ds["c0"].values.astype(float)
    raise SeisframeError(f"the control node {control!r} is not among the kept nodes and the result stores no c0")


def pushover_properties(ds, *, code_period=None, design_base_shear=None) -> xr.Dataset:
    """The FEMA P695 properties of each variant's pushover curve (see the module's docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        A pushover result (``roof_displacement``, ``base_shear`` on variant, step; the modes).
    code_period : float or array_like (variant,), optional
        T = C_u T_a, s. Default: the result's ``code_period`` (``[analysis] code_period``), else T1.
    design_base_shear : float or array_like (variant,), optional
        V, N. Default: the result's ``design_base_shear`` (``[analysis] design_base_shear``), else none
        (Ω NaN, its attribute ``note`` says why).

    Returns
    -------
    xarray.Dataset
        `PUSHOVER_PROPERTIES` on ``variant``, with units and long names.

    Raises
    ------
    SeisframeError
        Not a pushover result, a curve without positive base shear, a frame without a lateral mode.
    """
    if "base_shear" not in ds or "roof_displacement" not in ds or "step" not in ds.dims:
        raise SeisframeError("not a pushover result (no roof_displacement, base_shear on step): run [analysis] "
                             "type = \"pushover\"")
    n = ds.sizes["variant"]
    code = _stored(ds, "code_period", n) if code_period is None else _per_variant(code_period, n, "code_period")
    design = (_stored(ds, "design_base_shear", n) if design_base_shear is None
              else _per_variant(design_base_shear, n, "design_base_shear"))
    mass_x = ds["effective_modal_mass"].sel(axis="x").transpose("variant", "mode").values
    modes = np.array([fundamental_lateral_mode(row) for row in mass_x])
    c0 = _c0(ds, modes)
    period = ds["natural_period"].transpose("variant", "mode").values[np.arange(n), modes]
    mass = ds["participating_mass"].sel(axis="x").values
    roof = ds["roof_displacement"].transpose("variant", "step").values
    shear = ds["base_shear"].transpose("variant", "step").values
    found = [pushover_point(roof[v], shear[v], c0=c0[v], mass=float(mass[v]), first_period=float(period[v]),
                            code_period=code[v], design_base_shear=design[v]) for v in range(n)]
    return properties_dataset(found, ds["variant"].values)


def pushover_ductility(ds, variant=None):
    """μ_T of a pushover result, for the collapse margin (P695 eq. 6-6, read by Tables 7-1 and eq. 7-2).

    Parameters
    ----------
    ds : xarray.Dataset
        A pushover result with its stored properties (or one they are computed from).
    variant : int, optional
        The variant's index; needed where the result has several.

    Returns
    -------
    ductility : float
        μ_T.
    censored : bool
        The curve never dropped to 0.8 V_max: μ_T is a lower bound (the SSF and β_RTR it gives are
        the conservative side of the true ones).
    """
    found = ds if "period_based_ductility" in ds else pushover_properties(ds)
    n = found.sizes["variant"]
    if variant is None:
        if n != 1:
            raise SeisframeError(f"the pushover result has {n} variants: choose one (--variant)")
        variant = 0
    if not (isinstance(variant, (int, np.integer)) and 0 <= variant < n):
        raise SeisframeError(f"variant {variant} is not in the pushover result (variant 0 to {n - 1})")
    mu = float(found["period_based_ductility"].values[variant])
    if not math.isfinite(mu):
        raise SeisframeError(f"variant {variant}'s pushover has no period-based ductility (its curve has no "
                             "positive base shear)")
    return mu, bool(found["ultimate_censored"].values[variant])
