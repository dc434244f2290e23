"""Lognormal fragility functions fitted by maximum likelihood (Baker 2015, "Efficient analytical
fragility function fitting using dynamic structural analysis", Earthquake Spectra 31(1)).

``P(exceedance | IM = x) = Φ(ln(x / θ) / β)``: θ the median capacity (units of the IM), β the
dispersion of ln IM. Two fits of the same result: ``ida``, from each record's IM at its first
exceedance of the limit along its IDA curve, and ``stripes``, from the count of exceeding runs at each
scale level (binomial likelihood). A run that is not ``ok`` (diverged, failed) counts as an exceedance.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._errors import SeisframeError
from ._ida import ida_curves
from ._select import names

__all__ = ["METHODS", "Fragility", "fragility", "fit_capacities", "fit_stripes", "capacities"]

METHODS = ("stripes", "ida")


@dataclass(frozen=True)
class Fragility:
    """A fitted lognormal fragility function.

    Attributes
    ----------
    median : float
        θ, the IM at 50 % probability of exceedance, in `im_units`.
    beta : float
        β, the standard deviation of ln IM capacity (dimensionless).
    method : str
        ``ida`` (capacities along each record's curve) or ``stripes`` (binomial counts per level).
    limit : float
        The limit of the response, in `units`.
    counts : pandas.DataFrame
        One row a scale level (index ``scale``, ascending): ``im`` (median over the records of the
        level's IM), ``runs`` (N_j), ``exceeded`` (n_j, the runs at or above the limit or not ok),
        ``not_ok`` (of them, the runs not ok), ``fraction`` (n_j / N_j).
    treated_as_exceedance : int
        Runs not ok counted as exceedances (``stripes``: every run not ok; ``ida``: the records whose
        curve stops before reaching the limit).
    censored : int
        ``ida``: records that reach neither the limit nor a run not ok (their capacity is above the
        highest IM run, a right-censored observation); 0 for ``stripes``.
    capacities : pandas.Series or None
        ``ida``: each record's IM at its first exceedance (NaN: censored), in `im_units`.
    measure, im_units : str
        The intensity measure and its units.
    quantity, units, location : str
        The response, its units and where it is taken.
    """

    median: float
    beta: float
    method: str
    limit: float
    counts: pd.DataFrame
    treated_as_exceedance: int
    censored: int = 0
    capacities: pd.Series | None = None
    measure: str = ""
    im_units: str = ""
    quantity: str = ""
    units: str = ""
    location: str = ""

    def probability(self, im):
        """The probability of exceeding the limit at an intensity.

        Parameters
        ----------
        im : array_like
            Intensity measure, in `im_units` (0 and below: probability 0).

        Returns
        -------
        ndarray
            ``Φ(ln(im / median) / beta)``, same shape.
        """
        from scipy.special import ndtr

        im = np.asarray(im, dtype=float)
        if self.beta == 0.0:
            return (im >= self.median).astype(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.log(np.where(im > 0.0, im, 0.0) / self.median) / self.beta
        return ndtr(z)


def _negative_log_likelihood(parameters, log_im, exceeded):
    """−ln L of a lognormal fragility (ln θ, ln β) over runs at `log_im`, each exceeding or not."""
    from scipy.special import log_ndtr

    z = (log_im - parameters[0]) / np.exp(parameters[1])
    return -(log_ndtr(z[exceeded]).sum() + log_ndtr(-z[~exceeded]).sum())


def _minimise(function, start, args):
    """The minimum of a smooth function of (ln θ, ln β), from `start`."""
    from scipy.optimize import minimize

    found = minimize(function, np.asarray(start, dtype=float), args=args, method="Nelder-Mead",
                     options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20_000})
    return float(np.exp(found.x[0])), float(np.exp(found.x[1]))


def fit_stripes(im, exceeded):
    """Median and dispersion maximising the binomial likelihood of runs at given intensities.

    ``ln L = Σ_j [n_j ln Φ(z_j) + (N_j − n_j) ln(1 − Φ(z_j))]``, ``z_j = ln(IM_j / θ) / β`` (Baker
    2015, eq. 11): written run by run, so runs of one level need not share an IM.

    Parameters
    ----------
    im : array_like
        The intensity measure of each run (> 0).
    exceeded : array_like of bool
        Whether the run exceeded the limit.

    Returns
    -------
    median, beta : float
        θ in the units of `im`, β.

    Raises
    ------
    SeisframeError
        No run exceeds, every run does, or the outcomes are separated (every exceeding run above every
        other one: β → 0, no maximum).
    """
    im, exceeded = np.asarray(im, dtype=float).ravel(), np.asarray(exceeded, dtype=bool).ravel()
    if not exceeded.any() or exceeded.all():
        raise SeisframeError(f"{'every' if exceeded.all() else 'no'} run exceeds the limit: nothing "
                             "to fit (choose a limit the runs reach at some levels only)")
    if im[~exceeded].max() < im[exceeded].min():
        raise SeisframeError(
            f"every run above IM {im[~exceeded].max():.4g} exceeds the limit and none below "
            f"{im[exceeded].min():.4g}: the dispersion cannot be estimated (add levels between, or use the ida method)")
    log_im = np.log(im)
    start = (0.5 * (log_im[exceeded].min() + log_im[~exceeded].max()), np.log(0.4))
    return _minimise(_negative_log_likelihood, start, (log_im, exceeded))


def _negative_log_likelihood_censored(parameters, log_capacity, log_censored):
    """−ln L of lognormal capacities, some only known to be above a value (right-censored)."""
    from scipy.special import log_ndtr

    beta = np.exp(parameters[1])
    z = (log_capacity - parameters[0]) / beta
    return -(np.sum(-0.5 * z**2) - log_capacity.size * parameters[1] + log_ndtr(-(log_censored - parameters[0]) / beta).sum())


def fit_capacities(capacity, censored_at=()):
    """Median and dispersion of lognormal capacities.

    Complete data: ``ln θ = mean(ln IM_i)``, ``β = std(ln IM_i)`` with n − 1 (Baker 2015, eq. 2-3: the
    moments of ln IM). With records censored (capacity above the highest IM they were run at): the
    maximum of the censored likelihood ``Π φ(z_i)/β · Π (1 − Φ(z_k))``.

    Parameters
    ----------
    capacity : array_like
        IM at each record's first exceedance (> 0).
    censored_at : array_like, optional
        For each record that never exceeded: the highest IM it was run at (> 0).

    Returns
    -------
    median, beta : float
    """
    log_capacity = np.log(np.asarray(capacity, dtype=float).ravel())
    log_censored = np.log(np.asarray(censored_at, dtype=float).ravel())
    if log_capacity.size < 2:
        raise SeisframeError(f"{log_capacity.size} record(s) exceed the limit; the ida method needs 2 "
                             "or more (choose a lower limit, higher scales, or the stripes method)")
    mean, std = log_capacity.mean(), log_capacity.std(ddof=1)
    if not log_censored.size:
        return float(np.exp(mean)), float(std)
    return _minimise(_negative_log_likelihood_censored, (mean, np.log(max(std, 0.05))), (log_capacity, log_censored))


def capacities(im, response, on_curve, limit):
    """Each record's IM at its first exceedance of `limit` along its curve.

    Between the last point under the limit and the first at or above it, the IM is interpolated
    linearly in the response (from (0, 0) below the lowest level); at a run that is not ok (the curve
    stops) it is that run's IM.

    Parameters
    ----------
    im, response : ndarray
        (scale, record), the scale ascending; response NaN off the curve.
    on_curve : ndarray of bool
        (scale, record).
    limit : float

    Returns
    -------
    capacity : ndarray
        (record,): NaN for a record that never exceeds.
    not_ok : ndarray of bool
        (record,): the capacity is at a run that is not ok.
    highest : ndarray
        (record,): the IM of each curve's last point (NaN for none).
    """
    n_scale, n_record = im.shape
    capacity, not_ok, highest = np.full(n_record, np.nan), np.zeros(n_record, bool), np.full(n_record, np.nan)
    for r in range(n_record):
        previous_im, previous_response = 0.0, 0.0
        for j in range(n_scale):
            if not on_curve[j, r]:
                capacity[r], not_ok[r] = im[j, r], True
                break
            highest[r] = im[j, r]
            if response[j, r] >= limit:
                share = (limit - previous_response) / (response[j, r] - previous_response)
                capacity[r] = previous_im + share * (im[j, r] - previous_im)
                break
            previous_im, previous_response = im[j, r], response[j, r]
    return capacity, not_ok, highest


def _single_curve_set(curves, variant, damping):
    """Refuse curves still along variant or damping (a fragility is of one frame and damping)."""
    for dim, given in (("variant", variant), ("damping", damping)):
        if dim in curves.dims:
            if curves.sizes[dim] != 1:
                raise SeisframeError(f"give {dim}= (the result has {dim} {names(curves[dim].values)})")
            curves = curves.isel({dim: 0})
    return curves


def _counts(curves, exceeded, not_ok):
    """The observed exceedances per scale level."""
    table = pd.DataFrame({
        "im": curves["im"].median("record").values,
        "runs": np.full(curves.sizes["scale"], curves.sizes["record"]),
        "exceeded": exceeded.sum(axis=1), "not_ok": not_ok.sum(axis=1),
    }, index=pd.Index(curves["scale"].values, name="scale"))
    table["fraction"] = table["exceeded"] / table["runs"]
    return table


def fragility(source, limit, quantity="peak_displacement", *, method="stripes", node=None, support=None, axis="x",
              variant=None, damping=None, measure="auto", select=None):
    """The lognormal fragility of exceeding `limit`, fitted by maximum likelihood.

    Parameters
    ----------
    source : xarray.Dataset
        A result (the other arguments choose the curves, as `ida_curves`) or curves `ida_curves` gave,
        of one variant and one damping.
    limit : float
        The response that defines the limit state, in the quantity's units (> 0).
    quantity, node, support, axis, select, variant, damping, measure
        As `ida_curves`; with several variants or dampings, `variant` and `damping` are needed.
    method : {"stripes", "ida"}
        ``stripes``: the binomial likelihood of the exceeding runs at every scale level (every run
        counts on its own, ok or not). ``ida``: each record's IM at its first exceedance along its
        curve (`capacities`), fitted by `fit_capacities`.

    Returns
    -------
    Fragility

    Raises
    ------
    SeisframeError
        A limit that is not positive, an unknown method, a selection that is not there, or data that
        cannot be fitted.
    """
    if method not in METHODS:
        raise SeisframeError(f"method '{method}' is unknown (one of {', '.join(METHODS)})")
    if not (np.isfinite(limit) and limit > 0.0):
        raise SeisframeError(f"limit {limit!r} is not a positive number")
    curves = source if "on_curve" in source else ida_curves(
        source, quantity, node=node, support=support, axis=axis, variant=variant, damping=damping, measure=measure,
        select=select)
    curves = _single_curve_set(curves, variant, damping).transpose("scale", "record")
    im, peak = curves["im"].values, curves["peak"].values
    not_ok = curves["status"].values != "ok"
    with np.errstate(invalid="ignore"):
        exceeded = not_ok | (peak >= limit)
    common = dict(limit=float(limit), counts=_counts(curves, exceeded, not_ok), measure=curves.attrs["measure"],
                  im_units=curves["im"].attrs.get("units", ""), quantity=curves.attrs["quantity"],
                  units=curves["peak"].attrs.get("units", ""), location=curves.attrs["location"])
    if method == "stripes":
        median, beta = fit_stripes(im, exceeded)
        return Fragility(median, beta, method, treated_as_exceedance=int(not_ok.sum()), **common)
    capacity, stopped, highest = capacities(im, curves["response"].values, curves["on_curve"].values, limit)
    censored = np.isnan(capacity) & np.isfinite(highest)
    median, beta = fit_capacities(capacity[np.isfinite(capacity)], highest[censored])
    series = pd.Series(capacity, index=pd.Index(curves["record"].values, name="record"), name="capacity")
    return Fragility(median, beta, method, treated_as_exceedance=int(stopped.sum()), censored=int(censored.sum()),
                     capacities=series, **common)
