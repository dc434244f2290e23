"""Lognormal fragility functions fitted by maximum likelihood (Baker 2015, "Efficient analytical
fragility function fitting using dynamic structural analysis", Earthquake Spectra 31(1)).

``P(exceedance | IM = x) = Φ(ln(x / θ) / β)``: θ the median capacity (units of the IM), β the
dispersion of ln IM. Two fits of the same result: ``ida``, from each record's IM at its first
exceedance of the limit along its IDA curve, and ``stripes``, from the count of exceeding runs at each
scale level (binomial likelihood). A run that is not ``ok`` (diverged, failed, collapsed) counts as an exceedance.

A fit whose data do not fix β (one level of mixed outcomes between levels where no record and every
record exceeds; capacities all equal) is returned ``identified = False`` with β = NaN, never the value
an optimiser stopped at, and a `NotIdentifiedWarning` (a `SeisframeWarning`) saying why in one line.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._errors import SeisframeError, SeisframeWarning
from ._ida import _in_order, ida_curves
from ._select import names

__all__ = ["METHODS", "BETA_SPAN", "FLAT", "NotIdentifiedWarning", "Fragility", "fragility", "collapse_fragility",
           "fit_capacities",
           "fit_stripes", "capacities"]

METHODS = ("stripes", "ida")

BETA_SPAN = (1e-3, 10.0)
"""The dispersions (1) over which the profile likelihood of β is traced; β is identified only where the
profile has its maximum inside, below which it falls by `FLAT` at both ends."""

FLAT = 0.5
"""Log-likelihood units: a profile within this of its maximum at an end of `BETA_SPAN` does not bound β
(the 1-D likelihood interval of about 68 % reaches that end)."""

PROFILE_POINTS = 49
"""Values of β, geometric over `BETA_SPAN`, at which the profile likelihood is traced."""


@dataclass(frozen=True)
class Fragility:
    """A fitted lognormal fragility function.

    Attributes
    ----------
    median : float
        θ, the IM at 50 % probability of exceedance, in `im_units`; NaN where the data do not fix it
        (then `median_between` brackets it).
    beta : float
        β, the standard deviation of ln IM capacity (dimensionless); NaN where not `identified`.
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
    identified : bool
        The likelihood has a maximum with β > 0 inside `BETA_SPAN` (for ``ida``: the capacities are not
        all equal). False: β is NaN, `note` says why.
    median_between : tuple of float or None
        Not identified: the IMs, in `im_units`, the median lies between (``stripes``: the highest IM at
        which no run exceeds below every exceeding one, 0 if none, and the lowest at which every run
        exceeds above every other one, inf if none; ``ida``: the common capacity twice). None when
        identified.
    note : str
        Not identified: the reason and the bracket in one line (also warned); "" when identified.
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
    identified: bool = True
    median_between: tuple | None = None
    note: str = ""

    def probability(self, im):
        """The probability of exceeding the limit at an intensity.

        Parameters
        ----------
        im : array_like
            Intensity measure, in `im_units` (0 and below: probability 0).

        Returns
        -------
        ndarray
            ``Φ(ln(im / median) / beta)``, same shape; NaN where the fit is not identified.
        """
        from scipy.special import ndtr

        im = np.asarray(im, dtype=float)
        if not self.identified:
            return np.full(im.shape, np.nan)
        if self.beta == 0.0:
            return (im >= self.median).astype(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.log(np.where(im > 0.0, im, 0.0) / self.median) / self.beta
        return ndtr(z)


@dataclass(frozen=True)
class _Fit:
    """What a fit gives: θ, β, whether β is identified, and if not the bracket of θ and why."""

    median: float
    beta: float
    identified: bool = True
    median_between: tuple | None = None
    note: str = ""


@dataclass(frozen=True)
class _Said:
    """How the messages say an IM: its value times `factor`, in `units` (the analysis stays in the IM's
    units; a plot says them as it draws them)."""

    factor: float
    units: str

    def number(self, value):
        """The said value of an IM, without units: ``2``."""
        return f"{value * self.factor:.4g}"

    def __call__(self, value):
        """An IM in words: ``2 m/s^2``."""
        return self.number(value) + (f" {self.units}" if self.units else "")


def _said(units):
    """`_Said` of the IM's `units` (said as stored), or of an object with ``factor`` and ``units`` (as a
    `seisframe.plots.Shown`: said as drawn)."""
    if isinstance(units, str):
        return _Said(1.0, units)
    return _Said(float(units.factor), str(units.units))


class NotIdentifiedWarning(SeisframeWarning):
    """A fragility whose data do not fix β: the fit returns β NaN and says why."""


def _not_identified(note, median, between):
    """A fit with β NaN, warned in one line (of the data, not of a file: no file named)."""
    warnings.warn_explicit(note, NotIdentifiedWarning, filename="", lineno=0, module="seisframe")
    return _Fit(median, float("nan"), identified=False, median_between=between, note=note)


def _negative_log_likelihood(parameters, log_im, exceeded):
    """−ln L of a lognormal fragility (ln θ, ln β) over runs at `log_im`, each exceeding or not."""
    from scipy.special import log_ndtr

    z = (log_im - parameters[0]) / np.exp(parameters[1])
    return -(log_ndtr(z[exceeded]).sum() + log_ndtr(-z[~exceeded]).sum())


def _minimise(function, start, args):
    """The minimum of a smooth function of (ln θ, ln β), from `start`: (θ, β, the minimum)."""
    from scipy.optimize import minimize

    found = minimize(function, np.asarray(start, dtype=float), args=args, method="Nelder-Mead",
                     options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20_000})
    return float(np.exp(found.x[0])), float(np.exp(found.x[1])), float(found.fun)


def _stripes_profile(log_im, exceeded, betas):
    """The profile log-likelihood of β: ln L maximised over ln θ at each β.

    For a fixed β, ln L is concave in ln θ (ln Φ is concave), so a bounded scalar search finds its one
    maximum: θ within 8 β (and one unit) of the runs' IMs, where Φ(±8) is 1 to 1e-15.

    Parameters
    ----------
    log_im : ndarray
        ln IM of each run.
    exceeded : ndarray of bool
    betas : ndarray
        β (> 0).

    Returns
    -------
    log_likelihood, log_median : ndarray
        (β,): the maximum of ln L and the ln θ reaching it.
    """
    from scipy.optimize import minimize_scalar

    best, where = np.empty(len(betas)), np.empty(len(betas))
    for i, beta in enumerate(betas):
        bounds = (log_im.min() - 8.0 * beta - 1.0, log_im.max() + 8.0 * beta + 1.0)
        found = minimize_scalar(lambda m: _negative_log_likelihood((m, np.log(beta)), log_im, exceeded),
                                bounds=bounds, method="bounded", options={"xatol": 1e-10})
        best[i], where[i] = -found.fun, found.x
    return best, where


def _refuse_separated(im, exceeded, said):
    """Refuse runs that all exceed, none of which does, or whose outcomes are separated in IM."""
    if not exceeded.any() or exceeded.all():
        raise SeisframeError(f"{'every' if exceeded.all() else 'no'} run exceeds the limit (IM "
                             f"{said(im.min())} to {said(im.max())}): nothing to fit (choose a "
                             "limit the runs reach at some levels only)")
    below, above = im[~exceeded].max(), im[exceeded].min()
    if below < above:
        raise SeisframeError(
            f"no record exceeds the limit at {said(below)} or below; every one exceeds at "
            f"{said(above)} or above: β cannot be estimated (add levels between, or use the ida method)")


def _stripes_bracket(im, exceeded):
    """The IMs the median lies between: the highest with no exceeding run at or below it, and the lowest
    with every run at or above it exceeding (0 and inf where there is none)."""
    first, last = im[exceeded].min(), im[~exceeded].max()
    below, above = im[~exceeded & (im < first)], im[exceeded & (im > last)]
    return (float(below.max()) if below.size else 0.0, float(above.min()) if above.size else float("inf"))


def _stripes_reason(im, exceeded, said, flat_at_zero):
    """Why the likelihood does not fix β, in words."""
    if not flat_at_zero:
        return f"the likelihood is flat in β up to {BETA_SPAN[1]:g} (the exceedances show no trend with the IM)"
    mixed = [x for x in np.unique(im) if 0 < exceeded[im == x].sum() < (im == x).sum()]
    if len(mixed) == 1:
        n, total = int(exceeded[im == mixed[0]].sum()), int((im == mixed[0]).sum())
        return f"only one level has mixed outcomes ({n}/{total} at {said(mixed[0])})"
    return "the likelihood is largest as β → 0"


def _in_words(between, said):
    """The bracket of θ in words (`said`: `_Said`)."""
    low, high = between
    if low > 0.0 and np.isfinite(high):
        return f"θ between {said.number(low)} and {said(high)}"
    if low > 0.0:
        return f"θ above {said(low)}"
    return f"θ below {said(high)}" if np.isfinite(high) else "θ not bracketed by the runs"


def _stripes(im, exceeded, units=""):
    """The stripes fit (see `fit_stripes`), with its identification (`units`: as `_said` takes them)."""
    said = _said(units)
    im, exceeded = np.asarray(im, dtype=float).ravel(), np.asarray(exceeded, dtype=bool).ravel()
    _refuse_separated(im, exceeded, said)
    log_im = np.log(im)
    betas = np.geomspace(*BETA_SPAN, PROFILE_POINTS)
    profile, log_median = _stripes_profile(log_im, exceeded, betas)
    k = int(np.argmax(profile))
    flat_at_zero, flat_at_large = profile[0] > profile[k] - FLAT, profile[-1] > profile[k] - FLAT
    if not (flat_at_zero or flat_at_large):  # an end at the maximum is within FLAT of it
        median, beta, _ = _minimise(_negative_log_likelihood, (log_median[k], np.log(betas[k])), (log_im, exceeded))
        return _Fit(median, beta)
    between = _stripes_bracket(im, exceeded)
    towards_zero = bool(flat_at_zero)
    advice = " (add levels there, or use the ida method)" if towards_zero else ""
    return _not_identified(f"β not identified: {_stripes_reason(im, exceeded, said, towards_zero)}; "
                           f"{_in_words(between, said)}{advice}", float("nan"), between)


def fit_stripes(im, exceeded, units=""):
    """Median and dispersion maximising the binomial likelihood of runs at given intensities.

    ``ln L = Σ_j [n_j ln Φ(z_j) + (N_j − n_j) ln(1 − Φ(z_j))]``, ``z_j = ln(IM_j / θ) / β`` (Baker
    2015, eq. 11): written run by run, so runs of one level need not share an IM. The maximum is sought
    from the best point of the profile likelihood of β (`_stripes_profile` over `BETA_SPAN`); where that
    profile has no maximum inside, or stays within `FLAT` of it at an end (one level of mixed outcomes
    between levels where no and every record exceeds: the likelihood grows as β → 0 and θ depends on
    β), β is not identified.

    Parameters
    ----------
    im : array_like
        The intensity measure of each run (> 0).
    exceeded : array_like of bool
        Whether the run exceeded the limit.
    units : str, optional
        The IM's units, for the messages.

    Returns
    -------
    median, beta : float
        θ in the units of `im`, β; both NaN where β is not identified (warned, `SeisframeWarning`).

    Raises
    ------
    SeisframeError
        No run exceeds, every run does, or the outcomes are separated (every exceeding run above every
        other one: β → 0, no maximum), said with the IMs where none and every record exceeds.
    """
    fit = _stripes(im, exceeded, units)
    return fit.median, fit.beta


def _negative_log_likelihood_censored(parameters, log_capacity, log_censored):
    """−ln L of lognormal capacities, some only known to be above a value (right-censored)."""
    from scipy.special import log_ndtr

    beta = np.exp(parameters[1])
    z = (log_capacity - parameters[0]) / beta
    return -(np.sum(-0.5 * z**2) - log_capacity.size * parameters[1] + log_ndtr(-(log_censored - parameters[0]) / beta).sum())


def _capacities_fit(capacity, censored_at=(), units=""):
    """The ida fit (see `fit_capacities`), with its identification (`units`: as `_said` takes them)."""
    said = _said(units)
    capacity = np.asarray(capacity, dtype=float).ravel()
    log_capacity = np.log(capacity)
    log_censored = np.log(np.asarray(censored_at, dtype=float).ravel())
    if log_capacity.size < 2:
        raise SeisframeError(f"{log_capacity.size} record(s) exceed the limit; the ida method needs 2 "
                             "or more (choose a lower limit, higher scales, or the stripes method)")
    mean, std = log_capacity.mean(), log_capacity.std(ddof=1)
    if std == 0.0 and not (log_censored > mean).any():
        common = float(capacity[0])
        return _not_identified(f"β not identified: the {log_capacity.size} records' capacities are all "
                               f"{said(common)} (the likelihood grows as β → 0); θ = {said(common)}",
                               common, (common, common))
    if not log_censored.size:
        return _Fit(float(np.exp(mean)), float(std))
    median, beta, _ = _minimise(_negative_log_likelihood_censored, (mean, np.log(max(std, 0.05))),
                                (log_capacity, log_censored))
    return _Fit(median, beta)


def fit_capacities(capacity, censored_at=(), units=""):
    """Median and dispersion of lognormal capacities.

    Complete data: ``ln θ = mean(ln IM_i)``, ``β = std(ln IM_i)`` with n − 1 (Baker 2015, eq. 2-3: the
    moments of ln IM). With records censored (capacity above the highest IM they were run at): the
    maximum of the censored likelihood ``Π φ(z_i)/β · Π (1 − Φ(z_k))``. Capacities all equal (records
    all stopping at one level, say), with no record censored above them: the likelihood grows without
    bound as β → 0; θ is that capacity, β is not identified.

    Parameters
    ----------
    capacity : array_like
        IM at each record's first exceedance (> 0).
    censored_at : array_like, optional
        For each record that never exceeded: the highest IM it was run at (> 0).
    units : str, optional
        The IM's units, for the messages.

    Returns
    -------
    median, beta : float
        β NaN where it is not identified (warned, `SeisframeWarning`).
    """
    fit = _capacities_fit(capacity, censored_at, units)
    return fit.median, fit.beta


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


SAME_LEVEL = 1e-9
"""Relative difference under which two runs of an adaptive IDA are at one intensity (one row of the counts)."""


def _counts(curves, exceeded, not_ok):
    """The observed exceedances per scale level; of an adaptive IDA (its scale axis the runs' index),
    per distinct intensity its runs were at."""
    if curves.attrs.get("scale_kind") == "ida":
        return _counts_by_intensity(curves["im"].values, exceeded, not_ok)
    table = pd.DataFrame({
        "im": curves["im"].median("record").values,
        "runs": np.full(curves.sizes["scale"], curves.sizes["record"]),
        "exceeded": exceeded.sum(axis=1), "not_ok": not_ok.sum(axis=1),
    }, index=pd.Index(curves["scale"].values, name="scale"))
    table["fraction"] = table["exceeded"] / table["runs"]
    return table


def _counts_by_intensity(im, exceeded, not_ok):
    """The observed exceedances of runs grouped by their intensity (to `SAME_LEVEL`), ascending: one row a
    distinct intensity (index ``level``, 0 up), its ``im`` the lowest of the group."""
    im, exceeded, not_ok = (np.asarray(a).ravel() for a in (im, exceeded, not_ok))
    kept = np.isfinite(im)
    im, exceeded, not_ok = im[kept], exceeded[kept], not_ok[kept]
    order = np.argsort(im, kind="stable")
    im, exceeded, not_ok = im[order], exceeded[order], not_ok[order]
    new_level = np.concatenate([[True], np.diff(im) > SAME_LEVEL * np.abs(im[1:])]) if im.size else np.zeros(0, bool)
    level = np.cumsum(new_level) - 1
    table = pd.DataFrame({"im": im[new_level], "runs": np.bincount(level), "exceeded": np.bincount(level, exceeded),
                          "not_ok": np.bincount(level, not_ok)}, index=pd.RangeIndex(int(new_level.sum()), name="level"))
    table[["exceeded", "not_ok"]] = table[["exceeded", "not_ok"]].astype(int)
    table["fraction"] = table["exceeded"] / table["runs"]
    return table


def fragility(source, limit, quantity="peak_displacement", *, method="stripes", node=None, support=None, axis="x",
              variant=None, damping=None, measure="auto", select=None, said=None):
    """The lognormal fragility of exceeding `limit`, fitted by maximum likelihood.

    Parameters
    ----------
    source : xarray.Dataset
        A result (the other arguments choose the curves, as `ida_curves`) or curves `ida_curves` gave,
        of one variant and one damping.
    limit : float or None
        The response that defines the limit state, in the quantity's units (> 0); None: the collapse
        fragility (`collapse_fragility`; `quantity`, `method` and the location are not used).
    quantity, node, support, axis, select, variant, damping, measure
        As `ida_curves`; with several variants or dampings, `variant` and `damping` are needed.
    method : {"stripes", "ida"}
        ``stripes``: the binomial likelihood of the exceeding runs at every scale level (every run
        counts on its own, ok or not). ``ida``: each record's IM at its first exceedance along its
        curve (`capacities`), fitted by `fit_capacities`.
    said : callable, optional
        How the messages (refusals, ``note``) say the IMs: the IM's units -> an object with ``factor``
        (said value per IM value) and ``units``, as ``functools.partial(seisframe.plots.shown,
        system="g")`` gives; None: in the IM's own units. The fit itself stays in the IM's units.

    Returns
    -------
    Fragility
        ``identified`` False (β NaN, ``note`` saying why, warned as a `SeisframeWarning`) where the data
        do not fix β: see `fit_stripes` and `fit_capacities`.

    Raises
    ------
    SeisframeError
        A limit that is not positive, an unknown method, a selection that is not there, or data that
        cannot be fitted (none or every run exceeding; separated outcomes, said with the IMs and units).
    """
    if method not in METHODS:
        raise SeisframeError(f"method '{method}' is unknown (one of {', '.join(METHODS)})")
    if limit is None:
        return collapse_fragility(source, variant=variant, damping=damping, measure=measure, said=said)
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
    units = common["im_units"] if said is None else said(common["im_units"])
    if method == "stripes":
        fit = _stripes(im, exceeded, units)
        return Fragility(fit.median, fit.beta, method, treated_as_exceedance=int(not_ok.sum()), **common,
                         **_identification(fit))
    capacity, stopped, highest = capacities(im, curves["response"].values, curves["on_curve"].values, limit)
    censored = np.isnan(capacity) & np.isfinite(highest)
    fit = _capacities_fit(capacity[np.isfinite(capacity)], highest[censored], units)
    series = pd.Series(capacity, index=pd.Index(curves["record"].values, name="record"), name="capacity")
    return Fragility(fit.median, fit.beta, method, treated_as_exceedance=int(stopped.sum()),
                     censored=int(censored.sum()), capacities=series, **common, **_identification(fit))


def collapse_fragility(ds, *, variant=None, damping=None, measure="auto", said=None):
    """The lognormal fragility of collapse, fitted to the records' collapse intensities.

    The capacities are `seisframe.analysis.collapse_intensities`: of an adaptive IDA its stored
    ``collapse_intensity`` (the lowest intensity whose run is not ok, to the hunt's precision), of an IDA
    on a grid of levels each record's lowest level whose run ``collapsed``. A record that never collapses
    is right-censored at the highest intensity it was run at (all its runs ok), and the fit is
    `fit_capacities`' (the moments of ln IM, or with censored records the censored likelihood).

    Parameters
    ----------
    ds : xarray.Dataset
        A dynamic result with records, of one variant and damping or with `variant` and `damping` given.
    variant, damping : optional
        As `ida_curves`.
    measure : str
        The intensity measure: ``auto`` (the scale's kind); of an adaptive IDA only its own measure
        (``sa`` or ``pga``), that of its stored collapse intensities.
    said : callable, optional
        As `fragility`.

    Returns
    -------
    Fragility
        ``method`` ``ida``, ``limit`` NaN, ``quantity`` ``collapse``; ``capacities`` each record's collapse
        intensity (NaN: censored), ``censored`` how many records never collapse, ``treated_as_exceedance``
        the records that collapse; ``counts`` the runs and those not ok at each level (of an adaptive
        IDA at each distinct intensity run).

    Raises
    ------
    SeisframeError
        A result with no collapse to read (no adaptive IDA, no run collapsed), another measure than an
        adaptive IDA's own, fewer than two records that collapse.
    """
    from ._measure import ida_measure, intensity_measure
    from ._p695 import collapse_intensities
    from ._select import require_records, select_runs
    from ..vocabulary import OK

    if "on_curve" in ds:
        raise SeisframeError("the collapse fragility (no limit) reads a result, not IDA curves: give the dataset")
    require_records(ds)
    own = ida_measure(ds)
    if own is not None and measure not in ("auto", own, "ida"):
        raise SeisframeError(f"measure '{measure}': the adaptive IDA's collapse intensities are in {own}; use "
                             f"measure auto (or give a limit to fit along the curves in {measure})")
    if own is None and not (ds["status"].astype(str) == "collapsed").any():
        raise SeisframeError("no run of the result collapsed (no [analysis] collapse, or none reached it): give "
                             "the limit of a peak response (--limit)")
    found = _single_curve_set(collapse_intensities(ds, measure="auto" if own else measure, variant=variant,
                                                   damping=damping), variant, damping)
    im = _single_curve_set(select_runs(intensity_measure(ds, "auto" if own else measure), ds, variant, damping),
                           variant, damping)
    status = _single_curve_set(select_runs(ds["status"].astype(str), ds, variant, damping), variant, damping)
    capacity, censored_at = found.values.astype(float), found["censored_at"].values.astype(float)
    im, status = _in_order(im), _in_order(status)  # (scale, record), a grid's levels ascending
    not_ok = (status != OK).values
    units = im.attrs.get("units", "")
    censored = np.isnan(capacity) & np.isfinite(censored_at)
    fit = _capacities_fit(capacity[np.isfinite(capacity)], censored_at[censored],
                          units if said is None else said(units))
    counts = _counts_by_intensity(im.values, not_ok, not_ok) if own else _counts(im.to_dataset(name="im"), not_ok, not_ok)
    series = pd.Series(capacity, index=pd.Index(found["record"].values, name="record"), name="capacity")
    return Fragility(fit.median, fit.beta, "ida", float("nan"), counts, treated_as_exceedance=int(np.isfinite(capacity).sum()),
                     censored=int(censored.sum()), capacities=series, measure=str(im.name), im_units=units,
                     quantity="collapse", units="", location="", **_identification(fit))


def _identification(fit):
    """The fields of a `Fragility` that say whether β is identified."""
    return dict(identified=fit.identified, median_between=fit.median_between, note=fit.note)
