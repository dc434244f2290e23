"""The FEMA P695 collapse margin of an archetype (FEMA P695, "Quantification of Building Seismic
Performance Factors", June 2009, chapter 7): the median collapse intensity Ŝ_CT of the records, the
collapse margin ratio CMR = Ŝ_CT / S_MT, the spectral shape factor SSF (Tables 7-1a, 7-1b), the
adjusted ratio ACMR = SSF · CMR, the total collapse uncertainty β_TOT (eq. 7-5), and the acceptable
ACMR at 10 % and 20 % probability of collapse at the MCE (Table 7-3, from the lognormal).

Intensities are the spectral acceleration Sa(T, 5 %) at the scaling period, m/s^2 (the project's SI);
S_MT is in the same units. P695 takes T = C_u T_a, the code period (ASCE 7 §12.8.2), for S_MT and
the SSF, not the analytical T1 the records may have been scaled at: the period is an argument.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .._errors import SeisframeError
from ..vocabulary import COLLAPSED, OK, RUN_DIMS
from ._fragility import Fragility, _capacities_fit, capacities
from ._ida import _in_order, stopped_percentile
from ._measure import intensity_measure
from ._select import names, peak_variable, select_runs

__all__ = [
    "QUALITY", "SDCS", "SSF_PERIODS", "SSF_DUCTILITIES", "SSF_TABLE_7_1A", "SSF_TABLE_7_1B", "MCE_OVER_DESIGN",
    "BETA_STEP", "BETA_RTR_MAX", "CollapseMargin", "collapse_intensities", "median_collapse_intensity",
    "spectral_shape_factor", "record_to_record_dispersion", "total_dispersion", "acceptable_acmr", "mce_demand",
    "collapse_margin",
]

QUALITY = {"A": 0.10, "B": 0.20, "C": 0.35, "D": 0.50}
"""The dispersion (1) of each quality rating of the design requirements, test data and model, P695
§7.3.1 (A superior, B good, C fair, D poor)."""

SSF_PERIODS = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5)
"""The periods T (s) of the rows of Tables 7-1a and 7-1b: the first row is T ≤ 0.5 s, the last T ≥ 1.5 s."""

SSF_DUCTILITIES = (1.0, 1.1, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0)
"""The period-based ductilities μ_T of the columns of Tables 7-1a and 7-1b: the last is μ_T ≥ 8."""

SSF_TABLE_7_1A = np.array([
    [1.00, 1.02, 1.04, 1.06, 1.08, 1.09, 1.12, 1.14],
    [1.00, 1.02, 1.05, 1.07, 1.09, 1.11, 1.13, 1.16],
    [1.00, 1.03, 1.06, 1.08, 1.10, 1.12, 1.15, 1.18],
    [1.00, 1.03, 1.06, 1.09, 1.11, 1.14, 1.17, 1.20],
    [1.00, 1.03, 1.07, 1.09, 1.13, 1.15, 1.19, 1.22],
    [1.00, 1.04, 1.08, 1.10, 1.14, 1.17, 1.21, 1.25],
    [1.00, 1.04, 1.08, 1.11, 1.15, 1.18, 1.23, 1.27],
    [1.00, 1.04, 1.09, 1.12, 1.17, 1.20, 1.25, 1.30],
    [1.00, 1.05, 1.10, 1.13, 1.18, 1.22, 1.27, 1.32],
    [1.00, 1.05, 1.10, 1.14, 1.19, 1.23, 1.30, 1.35],
    [1.00, 1.05, 1.11, 1.15, 1.21, 1.25, 1.32, 1.37],
])
"""P695 Table 7-1a: the SSF of archetypes designed for SDC B, C or D_min (rows `SSF_PERIODS`, columns
`SSF_DUCTILITIES`). The printed values follow eq. B-4, exp(β1 (ε̄0 − ε̄(T))) with β1 = 0.14 (μ_T − 1)^0.42
(eq. B-3), ε̄0 = 1.0 and the far-field set's ε̄(T) = 0.6 (1.5 − T) (eq. B-1), to their two decimals."""

SSF_TABLE_7_1B = np.array([
    [1.00, 1.05, 1.10, 1.13, 1.18, 1.22, 1.28, 1.33],
    [1.00, 1.05, 1.11, 1.14, 1.20, 1.24, 1.30, 1.36],
    [1.00, 1.06, 1.11, 1.15, 1.21, 1.25, 1.32, 1.38],
    [1.00, 1.06, 1.12, 1.16, 1.22, 1.27, 1.35, 1.41],
    [1.00, 1.06, 1.13, 1.17, 1.24, 1.29, 1.37, 1.44],
    [1.00, 1.07, 1.13, 1.18, 1.25, 1.31, 1.39, 1.46],
    [1.00, 1.07, 1.14, 1.19, 1.27, 1.32, 1.41, 1.49],
    [1.00, 1.07, 1.15, 1.20, 1.28, 1.34, 1.44, 1.52],
    [1.00, 1.08, 1.16, 1.21, 1.29, 1.36, 1.46, 1.55],
    [1.00, 1.08, 1.16, 1.22, 1.31, 1.38, 1.49, 1.58],
    [1.00, 1.08, 1.17, 1.23, 1.32, 1.40, 1.51, 1.61],
])
"""P695 Table 7-1b: the SSF of archetypes designed for SDC D_max (as `SSF_TABLE_7_1A`, ε̄0 = 1.5)."""

SDCS = {"B": SSF_TABLE_7_1A, "Bmin": SSF_TABLE_7_1A, "Bmax": SSF_TABLE_7_1A, "C": SSF_TABLE_7_1A,
        "Cmin": SSF_TABLE_7_1A, "Cmax": SSF_TABLE_7_1A, "Dmin": SSF_TABLE_7_1A, "Dmax": SSF_TABLE_7_1B}
"""The seismic design categories of P695 (Table 5-1) and the SSF table each reads."""

MCE_OVER_DESIGN = 1.5
"""S_MT over the design (DE) spectrum's Sa at T: ASCE 7 takes the design spectrum as 2/3 of the MCE_R
(S_DS = 2/3 S_MS, S_D1 = 2/3 S_M1), so the MCE is 1.5 times the design spectrum."""

BETA_STEP = 0.025
"""β_TOT is rounded to the nearest multiple of this, as P695 Tables 7-2 and 7-3 list it."""

BETA_RTR_MAX = 0.4
"""β_RTR for μ_T ≥ 3 (P695 eq. 7-2: 0.1 + 0.1 μ_T, at most 0.4)."""


def spectral_shape_factor(period, ductility, sdc="Dmax"):
    """The spectral shape factor SSF of P695 Tables 7-1a (SDC B, C, D_min) and 7-1b (SDC D_max).

    Linear in T between the rows and in μ_T between the columns (bilinear, as P695 §7.2.2 allows
    linear interpolation between the tabulated values); T below 0.5 s reads the first row, above 1.5 s
    the last; μ_T above 8 the last column.

    Parameters
    ----------
    period : float
        The fundamental period T, s (P695: T = C_u T_a, the code period).
    ductility : float
        The period-based ductility μ_T = δ_u / δ_y,eff of the pushover (P695 eq. 6-6), ≥ 1.
    sdc : str
        The seismic design category, one of `SDCS`.

    Returns
    -------
    float
    """
    if sdc not in SDCS:
        raise SeisframeError(f"sdc '{sdc}' is not a P695 seismic design category (one of {', '.join(SDCS)})")
    _check_positive("period", period)
    if not (math.isfinite(ductility) and ductility >= 1.0):
        raise SeisframeError(f"ductility {ductility!r}: the period-based ductility μ_T is 1 or more")
    table = SDCS[sdc]
    t = min(max(float(period), SSF_PERIODS[0]), SSF_PERIODS[-1])
    mu = min(float(ductility), SSF_DUCTILITIES[-1])
    along_mu = np.array([np.interp(mu, SSF_DUCTILITIES, row) for row in table])
    return float(np.interp(t, SSF_PERIODS, along_mu))


def record_to_record_dispersion(ductility):
    """β_RTR of P695 eq. 7-2: 0.1 + 0.1 μ_T, at most `BETA_RTR_MAX` (0.4 from μ_T = 3 on).

    Parameters
    ----------
    ductility : float
        μ_T, ≥ 1.
    """
    if not (math.isfinite(ductility) and ductility >= 1.0):
        raise SeisframeError(f"ductility {ductility!r}: the period-based ductility μ_T is 1 or more")
    return min(0.1 + 0.1 * float(ductility), BETA_RTR_MAX)


def total_dispersion(beta_rtr, beta_dr, beta_td, beta_mdl, rounded=True):
    """β_TOT = √(β_RTR² + β_DR² + β_TD² + β_MDL²), P695 eq. 7-5.

    Parameters
    ----------
    beta_rtr, beta_dr, beta_td, beta_mdl : float
        The record-to-record, design-requirements, test-data and modelling dispersions (≥ 0).
    rounded : bool
        Round to the nearest `BETA_STEP` (0.025), as Tables 7-2a-d list β_TOT and Table 7-3 reads it.

    Returns
    -------
    float
    """
    for name, value in (("beta_rtr", beta_rtr), ("beta_dr", beta_dr), ("beta_td", beta_td), ("beta_mdl", beta_mdl)):
        if not (math.isfinite(value) and value >= 0.0):
            raise SeisframeError(f"{name} {value!r} is not a dispersion (a number 0 or more)")
    exact = math.sqrt(beta_rtr**2 + beta_dr**2 + beta_td**2 + beta_mdl**2)
    return round(exact / BETA_STEP) * BETA_STEP if rounded else exact


def acceptable_acmr(beta_total, probability):
    """The acceptable ACMR at a probability of collapse at the MCE: the ACMR at which the lognormal
    collapse fragility of dispersion β_TOT gives that probability, exp(−Φ⁻¹(p) β_TOT) (P695
    Table 7-3: ACMR10% = exp(1.2816 β_TOT), ACMR20% = exp(0.8416 β_TOT)).

    Parameters
    ----------
    beta_total : float
        β_TOT (> 0).
    probability : float
        The probability of collapse at the MCE, in (0, 1): 0.10 or 0.20 in P695.
    """
    from scipy.special import ndtri

    _check_positive("beta_total", beta_total)
    if not 0.0 < probability < 1.0:
        raise SeisframeError(f"probability {probability!r} is not between 0 and 1")
    return float(np.exp(-ndtri(probability) * beta_total))


def _check_positive(name, value):
    if not (isinstance(value, (int, float, np.number)) and math.isfinite(value) and value > 0.0):
        raise SeisframeError(f"{name} {value!r} is not a positive number")


# ----------------------------------------------------------------------------- collapse intensities

def _largest(peaks):
    """A peak variable's largest value over every dimension but the run axes (the largest storey drift)."""
    others = [d for d in peaks.dims if d not in RUN_DIMS]
    return peaks.max(others) if others else peaks


def _refuse_unknown(status, known, im, where, below=None):
    """Refuse a record whose search for collapse stops at a run that neither collapsed nor was ok (at or
    below the intensities `below` (record,), where given: the drift limit was reached there)."""
    for r in range(status.shape[1]):
        for j in range(status.shape[0]):
            if status[j, r] in known or (below is not None and im[j, r] > below[r]):
                break
            if status[j, r] != OK:
                raise SeisframeError(
                    f"{where(r)}: the run at {im[j, r]:.4g} m/s^2 {status[j, r]} before any collapse: its collapse "
                    f"intensity is not known (count it as a collapse with collapse_statuses, or rerun it)")


def _first_collapse(im, status, known):
    """(scale, record) -> each record's IM at its lowest collapsed run and the highest IM of a record
    that never collapses (NaN elsewhere)."""
    collapsed = np.isin(status, known)
    first = np.argmax(collapsed, axis=0)
    hit = collapsed.any(axis=0)
    columns = np.arange(im.shape[1])
    intensity = np.where(hit, im[first, columns], np.nan)
    return intensity, np.where(hit, np.nan, im[-1])


def _grid_set(im, status, response, limit, known, where):
    """One variant and damping of a grid IDA, (scale, record): the collapse intensity and the highest
    IM run without collapse (censored records), each (record,)."""
    if limit is None:
        _refuse_unknown(status, known, im, where)
        return _first_collapse(im, status, known)
    on_curve = np.cumprod(status == OK, axis=0).astype(bool)
    capacity, stopped, highest = capacities(im, response, on_curve, limit)
    reached = np.where(np.isnan(capacity) | stopped, np.inf, capacity)  # the limit reached on an ok run
    _refuse_unknown(status, known, im, where, below=reached)
    return capacity, np.where(np.isnan(capacity), highest, np.nan)


def _where(ds, v, d):
    """The words of a record of variant `v`, damping index `d`: ``record X (variant 0, damping 0.05)``."""
    damping = ds["damping"].values[d]
    return lambda r: f"record {ds['record'].values[r]} (variant {v}, damping {damping})"


def _one_set(data, v, d):
    """(scale, record) of variant `v`, damping index `d` (an intensity measure without damping: the variant's)."""
    data = data.isel(variant=v)
    return (data.isel(damping=d) if "damping" in data.dims else data).transpose("scale", "record")


def _ladder(im, *others):
    """One variant and damping's (scale, record) arrays with each record's runs by ascending intensity
    `im` (an adaptive IDA's scale axis is its runs' index; a grid's levels are already so, `_in_order`)."""
    order = np.argsort(im, axis=0, kind="stable")
    return [np.take_along_axis(a, order, axis=0) if a is not None else None for a in (im, *others)]


def _from_grid(ds, drift_limit, quantity, measure, known):
    """The collapse intensities of an IDA on its runs: a grid's (the scale axis a ladder of intensities)
    or, with `drift_limit`, an adaptive IDA's (each record's runs taken by ascending intensity)."""
    im = _in_order(intensity_measure(ds, measure))
    status = _in_order(ds["status"].astype(str))
    response = None
    if drift_limit is not None:
        response = _in_order(_largest(peak_variable(ds, quantity)))
    shape = (ds.sizes["variant"], ds.sizes["damping"], ds.sizes["record"])
    intensity, censored_at = np.full(shape, np.nan), np.full(shape, np.nan)
    for v in range(shape[0]):
        for d in range(shape[1]):
            values = None if response is None else _one_set(response, v, d).values
            ladder = _ladder(_one_set(im, v, d).values, _one_set(status, v, d).values, values)
            intensity[v, d], censored_at[v, d] = _grid_set(*ladder[:2], ladder[2], drift_limit, known, _where(ds, v, d))
    units = im.attrs.get("units", "")
    if drift_limit is None:
        words = f"lowest {im.name} whose run is {' or '.join(known)}"
    else:
        words = (f"{im.name} at which the largest {quantity} reaches {drift_limit:g} (linear in it between the "
                 f"levels), or the lowest whose run is {' or '.join(known)}")
    return _intensities(ds, intensity, censored_at, units, words)


def _intensities(ds, intensity, censored_at, units, words):
    """The DataArray `collapse_intensities` returns."""
    dims = ("variant", "damping", "record")
    coords = {d: ds[d].values for d in dims}
    censored = xr.DataArray(censored_at, dims=dims, coords=coords, attrs={
        "units": units, "long_name": "highest intensity run without collapse (censored records)"})
    return xr.DataArray(intensity, dims=dims, coords={**coords, "censored_at": censored}, name="collapse_intensity",
                        attrs={"units": units, "long_name": f"collapse intensity: the {words} (NaN: none collapses)"})


def _stored(ds):
    """The adaptive IDA's ``collapse_intensity``, censored where NaN at its record's highest ``ida_intensity``
    (every run of a record that never collapses is ok; NaN, not known, without ``ida_intensity``)."""
    stored = ds["collapse_intensity"].transpose("variant", "damping", "record")
    if "ida_intensity" in ds:
        censored = ds["ida_intensity"].max("scale").transpose(*stored.dims).where(stored.isnull())
    else:  # not known
        censored = xr.full_like(stored, np.nan)
    censored.attrs = {"units": stored.attrs.get("units", ""),
                      "long_name": "highest intensity run without collapse (censored records)"}
    return stored.assign_coords(censored_at=censored.drop_vars([c for c in censored.coords if c not in censored.dims]))\
        .rename("collapse_intensity")


def collapse_intensities(ds, *, drift_limit=None, quantity="peak_drift_ratio", measure="sa",
                         collapse_statuses=(COLLAPSED,), variant=None, damping=None):
    """Each record's collapse intensity, Sa(T) at the scaling period, m/s^2.

    A result of the adaptive IDA holds it (``collapse_intensity``: the lowest intensity that collapses,
    to the IDA's precision; NaN where none does up to ``max_runs``), and it is read as stored (unless
    `drift_limit` is given). Of an IDA on a grid of intensity levels (the ``scale`` axis, one ``status`` a
    run) it is worked out:

    - without `drift_limit`: the intensity of the lowest level whose run collapsed (status in
      `collapse_statuses`). This is P695's collapse point of the IDA on the levels run: the true point
      lies between that level and the one below, so the grid's spacing is its resolution (the adaptive
      IDA's bisection refines it);
    - with `drift_limit`: the intensity at which the largest peak of `quantity` (over its storeys,
      nodes...) first reaches the limit, linear in the response between the last level under it and the
      first at or above it (from zero response at zero intensity below the lowest level), as `capacities`
      interpolates; a collapsed run before the limit is reached gives its level's intensity. The user's
      collapse criterion on a result run without ``[analysis] collapse`` (an elastic frame, say).

    A record that never collapses is censored: NaN, and coordinate ``censored_at`` the highest intensity
    it was run at (of the adaptive IDA: its highest ``ida_intensity``, every run of it ok). A run that is neither ok nor a
    collapse (diverged, failed) before the record's collapse is refused: its collapse intensity is not
    known.

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records.
    drift_limit : float, optional
        The collapse criterion on `quantity`, in its units (a drift ratio as a ratio: 0.1 for 10 %).
    quantity : str
        The peak variable `drift_limit` is of (default ``peak_drift_ratio``, the storey drifts).
    measure : str
        The intensity measure (`intensity_measure`; default ``sa``, the Sa(T) the result was scaled to).
    collapse_statuses : tuple of str
        The run statuses that count as a collapse (default ``collapsed``; add ``diverged`` to count the
        runs whose solver gave up as collapses).
    variant, damping : optional
        One variant (index) and damping (value) only, as `select_runs`.

    Returns
    -------
    xarray.DataArray
        ``collapse_intensity`` (variant, damping, record), those chosen dropped, in the measure's units;
        coordinate ``censored_at``.

    Raises
    ------
    SeisframeError
        A result without records or without the measure, an unknown quantity, a limit that is not
        positive, a run neither ok nor collapsed before a record's collapse.
    """
    if drift_limit is not None:
        _check_positive("drift_limit", drift_limit)
    if "collapse_intensity" in ds and drift_limit is None:
        found = _stored(ds)
    else:
        if "status" not in ds or "scale" not in ds.dims:
            raise SeisframeError("the result has no runs along a scale axis: no collapse intensities (an IDA "
                                 "result is needed)")
        found = _from_grid(ds, drift_limit, quantity, measure, tuple(collapse_statuses))
    return select_runs(found, ds, variant, damping)


# ----------------------------------------------------------------------------- the margin

def _values(intensities):
    """The collapse intensities of one archetype as (values, censored_at, units, records)."""
    if isinstance(intensities, xr.DataArray):
        extra = [d for d in intensities.dims if d != "record"]
        for dim in extra:
            if intensities.sizes[dim] != 1:
                raise SeisframeError(f"collapse intensities along {dim} ({names(intensities[dim].values)}): choose "
                                     f"one ({dim}=, --{dim}): a margin is of one frame and damping")
        one = intensities.squeeze(extra, drop=False) if extra else intensities
        values = np.asarray(one.values, dtype=float).ravel()
        censored = (np.asarray(one["censored_at"].values, dtype=float).ravel() if "censored_at" in one.coords
                    else np.full(values.shape, np.nan))
        records = [str(r) for r in one["record"].values] if "record" in one.coords else []
        return values, censored, one.attrs.get("units", "m/s^2"), records
    values = np.asarray(intensities, dtype=float).ravel()
    return values, np.full(values.shape, np.nan), "m/s^2", []


def median_collapse_intensity(intensities):
    """Ŝ_CT: the median of the records' collapse intensities, the intensity at which half the records
    collapse (P695 chapter 6).

    The sample median (of an even count, the mean of the two middle values). A record that does not
    collapse (NaN: censored, its collapse intensity above the highest run) counts as above every other
    one: the median is still the data's as long as the middle values are not censored, i.e. fewer than
    half the records (of an odd count, at most (n − 1)/2) are censored.

    Parameters
    ----------
    intensities : array_like or xarray.DataArray
        The collapse intensities (NaN: censored), any units.

    Returns
    -------
    float

    Raises
    ------
    SeisframeError
        No records, a non-positive intensity, or too many records censored for the median.
    """
    values = _values(intensities)[0]
    return _median(values)


def _median(values):
    if values.size == 0:
        raise SeisframeError("no collapse intensities: no records")
    finite = values[np.isfinite(values)]
    if (finite <= 0.0).any():
        raise SeisframeError(f"a collapse intensity is {finite.min():.4g}: intensities are positive")
    median = float(stopped_percentile(np.where(np.isfinite(values), values, np.inf), 50.0))
    if not np.isfinite(median):
        raise SeisframeError(f"{values.size - finite.size} of the {values.size} records do not collapse: the median "
                             f"collapse intensity is above the highest intensity run (run higher intensities)")
    return median


@dataclass(frozen=True)
class CollapseMargin:
    """The FEMA P695 collapse margin of one archetype.

    Attributes
    ----------
    median : float
        Ŝ_CT, the median collapse intensity (`median_collapse_intensity`), in `units`.
    smt : float
        S_MT, the MCE spectral acceleration at `period`, in `units`.
    cmr : float
        CMR = Ŝ_CT / S_MT.
    ssf : float
        The spectral shape factor (`spectral_shape_factor`).
    acmr : float
        ACMR = SSF · CMR.
    period, ductility : float
        T (s) and μ_T the SSF and β_RTR were read at.
    sdc : str
        The seismic design category.
    beta_rtr, beta_dr, beta_td, beta_mdl : float
        The record-to-record (eq. 7-2), design-requirements, test-data and modelling dispersions.
    beta_total : float
        β_TOT (eq. 7-5), rounded to the nearest `BETA_STEP` when `rounded`: the one the acceptable ratios
        and the probability are of.
    beta_total_exact : float
        β_TOT unrounded.
    acmr10, acmr20 : float
        The acceptable ACMR at 10 % and 20 % probability of collapse at the MCE (`acceptable_acmr`).
    passes10, passes20 : bool
        ACMR ≥ ACMR10% (P695 chapter 7: the mean ACMR of a performance group must be; this archetype alone,
        its own group) and ACMR ≥ ACMR20% (every archetype must be).
    collapse_probability : float
        The probability of collapse at the MCE, Φ(−ln ACMR / β_TOT).
    records, censored : int
        The records, and those of them that did not collapse.
    units : str
        The intensities' units.
    fragility : Fragility
        P695's collapse fragility: lognormal, median Ŝ_CT, dispersion β_TOT (method ``p695``).
    record_to_record : Fragility or None
        The records' own lognormal fit (`fit_capacities`: the moments of ln Sa, or the censored
        likelihood where records did not collapse), method ``ida``; None where records are censored at an
        unknown level or fewer than two collapse.
    rounded : bool
        Whether β_TOT was rounded.
    """

    median: float
    smt: float
    cmr: float
    ssf: float
    acmr: float
    period: float
    ductility: float
    sdc: str
    beta_rtr: float
    beta_dr: float
    beta_td: float
    beta_mdl: float
    beta_total: float
    beta_total_exact: float
    acmr10: float
    acmr20: float
    passes10: bool
    passes20: bool
    collapse_probability: float
    records: int
    censored: int
    units: str
    fragility: Fragility
    record_to_record: Fragility | None = None
    rounded: bool = True

    def table(self) -> pd.DataFrame:
        """The margin as a table: one row a quantity (``quantity``, ``value``, ``units``)."""
        rows = [
            ("Ŝ_CT (median collapse intensity)", self.median, self.units),
            ("S_MT (MCE Sa at T)", self.smt, self.units),
            ("CMR = Ŝ_CT / S_MT", self.cmr, ""),
            (f"SSF (T = {self.period:g} s, μ_T = {self.ductility:g}, SDC {self.sdc})", self.ssf, ""),
            ("ACMR = SSF · CMR", self.acmr, ""),
            ("β_RTR", self.beta_rtr, ""), ("β_DR", self.beta_dr, ""), ("β_TD", self.beta_td, ""),
            ("β_MDL", self.beta_mdl, ""),
            (f"β_TOT{' (rounded to 0.025)' if self.rounded else ''}", self.beta_total, ""),
            ("ACMR10%", self.acmr10, ""), ("ACMR20%", self.acmr20, ""),
            ("P(collapse | MCE)", self.collapse_probability, ""),
        ]
        return pd.DataFrame(rows, columns=["quantity", "value", "units"])

    def lines(self) -> list:
        """The margin in words, one line a quantity, then the verdicts."""
        out = [f"{self.records} records, {self.censored} not collapsing"]
        for _, row in self.table().iterrows():
            out.append(f"  {row['quantity']:<44} {row['value']:.4g}" + (f" {row['units']}" if row["units"] else ""))
        out.append(f"  ACMR {self.acmr:.3g} {'>=' if self.passes10 else '<'} ACMR10% {self.acmr10:.3g}: "
                   f"{'pass' if self.passes10 else 'fail'} (the mean of a performance group)")
        out.append(f"  ACMR {self.acmr:.3g} {'>=' if self.passes20 else '<'} ACMR20% {self.acmr20:.3g}: "
                   f"{'pass' if self.passes20 else 'fail'} (each archetype)")
        return out


def _quality(quality, beta_dr, beta_td, beta_mdl):
    """β_DR, β_TD, β_MDL from the ratings (``"B,B,C"`` or a sequence of three) or as given."""
    if quality is not None:
        ratings = [q.strip().upper() for q in (quality.split(",") if isinstance(quality, str) else quality)]
        if len(ratings) != 3 or any(q not in QUALITY for q in ratings):
            raise SeisframeError(f"quality {quality!r}: three ratings, of the design requirements, test data and "
                                 f"model, each one of {', '.join(QUALITY)} (e.g. B,B,C)")
        return tuple(QUALITY[q] for q in ratings)
    given = (beta_dr, beta_td, beta_mdl)
    if any(b is None for b in given):
        raise SeisframeError("give the quality ratings (quality='B,B,B') or beta_dr, beta_td and beta_mdl")
    return tuple(float(b) for b in given)


def _fragilities(values, censored_at, median, beta_total, units):
    """P695's lognormal collapse fragility, and the records' own fit where it can be made."""
    empty = pd.DataFrame(columns=["im", "runs", "exceeded", "not_ok", "fraction"])
    common = dict(limit=float("nan"), counts=empty, treated_as_exceedance=0, measure="sa", im_units=units,
                  quantity="collapse")
    finite = np.isfinite(values)
    p695 = Fragility(median, beta_total, "p695", censored=int((~finite).sum()), **common)
    unknown = ~finite & ~np.isfinite(censored_at)
    if unknown.any() or finite.sum() < 2:
        return p695, None
    fit = _capacities_fit(values[finite], censored_at[~finite], units)
    own = Fragility(fit.median, fit.beta, "ida", censored=int((~finite).sum()), capacities=pd.Series(values),
                    identified=fit.identified, median_between=fit.median_between, note=fit.note, **common)
    return p695, own


def collapse_margin(intensities, smt, *, period, ductility, sdc="Dmax", quality=None, beta_dr=None, beta_td=None,
                    beta_mdl=None, beta_rtr=None, rounded=True):
    """The FEMA P695 collapse margin of an archetype from its records' collapse intensities.

    Ŝ_CT is the median of the intensities (`median_collapse_intensity`), CMR = Ŝ_CT / S_MT (chapter 6),
    ACMR = SSF · CMR (eq. 7-1, SSF from `spectral_shape_factor`), β_TOT from eq. 7-5 (β_RTR from eq.
    7-2 unless given), rounded to the nearest 0.025 as P695 lists it; the acceptable ACMR10% and
    ACMR20% from the lognormal (`acceptable_acmr`), and the verdicts ACMR ≥ each.

    Parameters
    ----------
    intensities : array_like or xarray.DataArray
        Collapse intensities Sa(T) of the records (`collapse_intensities`, of one variant and damping),
        m/s^2; NaN: censored.
    smt : float
        S_MT, the MCE spectral acceleration at `period`, in the intensities' units (`mce_demand` gives it
        from the result's target spectrum).
    period : float
        T, s: P695 takes T = C_u T_a (ASCE 7 §12.8.2), not the analytical T1, for S_MT and the SSF; the
        collapse intensities must be Sa at the same T for the CMR to be P695's.
    ductility : float
        μ_T, the period-based ductility of the pushover (eq. 6-6).
    sdc : str
        The seismic design category (`SDCS`): Table 7-1b for D_max, 7-1a otherwise.
    quality : str or sequence of str, optional
        The ratings A-D of the design requirements, test data and model (``"B,B,B"``); else give
        `beta_dr`, `beta_td`, `beta_mdl`.
    beta_dr, beta_td, beta_mdl, beta_rtr : float, optional
    rounded : bool
        Round β_TOT to the nearest 0.025 (default, as P695); False: use it as computed.

    Returns
    -------
    CollapseMargin

    Raises
    ------
    SeisframeError
        No intensities, too many censored for the median, S_MT or T not positive, μ_T below 1, an unknown
        SDC or rating, the dispersions not given.
    """
    values, censored_at, units, _ = _values(intensities)
    median = _median(values)
    _check_positive("smt", smt)
    _check_positive("period", period)
    ssf = spectral_shape_factor(period, ductility, sdc)
    dr, td, mdl = _quality(quality, beta_dr, beta_td, beta_mdl)
    rtr = record_to_record_dispersion(ductility) if beta_rtr is None else float(beta_rtr)
    exact = total_dispersion(rtr, dr, td, mdl, rounded=False)
    beta = total_dispersion(rtr, dr, td, mdl, rounded=rounded)
    cmr = median / float(smt)
    acmr = ssf * cmr
    acmr10, acmr20 = acceptable_acmr(beta, 0.10), acceptable_acmr(beta, 0.20)
    from scipy.special import ndtr

    p695, own = _fragilities(values, censored_at, median, beta, units)
    return CollapseMargin(
        median=median, smt=float(smt), cmr=cmr, ssf=ssf, acmr=acmr, period=float(period), ductility=float(ductility),
        sdc=sdc, beta_rtr=rtr, beta_dr=dr, beta_td=td, beta_mdl=mdl, beta_total=beta, beta_total_exact=exact,
        acmr10=acmr10, acmr20=acmr20, passes10=bool(acmr >= acmr10), passes20=bool(acmr >= acmr20),
        collapse_probability=float(ndtr(-math.log(acmr) / beta)), records=int(values.size),
        censored=int((~np.isfinite(values)).sum()), units=units, fragility=p695, record_to_record=own,
        rounded=rounded)


# ----------------------------------------------------------------------------- S_MT

def mce_demand(ds, period=None, *, multiple=MCE_OVER_DESIGN):
    """S_MT from the result's target spectrum: `multiple` times its Sa at `period`, m/s^2.

    The target (``[scale] target``, stored as ``target_spectrum`` on ``target_period``) is read at T by
    linear interpolation of log Sa in log T, as the campaign scales to it (exact on the 1/T branch of a
    design spectrum). The shipped ``data/spectra/asce7-dmax.csv`` is the ASCE 7 design spectrum (DE) of
    P695's SDC D_max (S_DS = 1.0 g, S_D1 = 0.6 g): S_MT is 1.5 times it (`MCE_OVER_DESIGN`, the
    default); give ``multiple=1`` for a target that is already the MCE spectrum.

    Parameters
    ----------
    ds : xarray.Dataset
        A result with a target spectrum.
    period : float, optional
        T, s (P695: C_u T_a). Default: the result's scaling period where all variants share one.
    multiple : float
        S_MT over the target's Sa (default 1.5: a design spectrum).

    Returns
    -------
    float
    """
    from ..config import TargetSpectrum

    if "target_spectrum" not in ds:
        raise SeisframeError("the result has no target spectrum ([scale] target): give S_MT")
    _check_positive("multiple", multiple)
    if period is None:
        if "scale_period" not in ds or np.unique(ds["scale_period"].values).size != 1:
            raise SeisframeError("give the period T of S_MT (the result has no single scaling period)")
        period = float(ds["scale_period"].values.ravel()[0])
    _check_positive("period", period)
    target = TargetSpectrum(Path(ds["target_spectrum"].attrs.get("file", "target")), ds["target_period"].values,
                            ds["target_spectrum"].values)
    sa = target.at(float(period))
    if not math.isfinite(sa):
        raise SeisframeError(f"T = {period:g} s is outside the target spectrum's periods "
                             f"({target.period[0]:g} to {target.period[-1]:g} s)")
    return multiple * sa
