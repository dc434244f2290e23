"""The peak error of a setting against the reference: the largest relative change of a peak."""
import math

import numpy as np

__all__ = ["PEAK_FLOOR", "peak_difference"]

PEAK_FLOOR = 0.01
"""Components whose reference peak is below this fraction of the largest are left out of the peak error."""


def peak_difference(u, u_ref):
    """max over components of ``|peak − peak_ref| / peak_ref``, peaks being max |u| over each one's
    own steps; components whose reference peak is below PEAK_FLOOR of the largest are left out.

    Parameters
    ----------
    u, u_ref : ndarray (n_t, n_components) and (n_t_ref, n_components)
        Histories of one quantity (any units, the same for both).

    Returns
    -------
    float
        1; NaN when the reference's largest peak is 0.
    """
    peak, peak_ref = np.abs(u).max(axis=0), np.abs(u_ref).max(axis=0)
    if peak_ref.max() == 0:
        return math.nan
    kept = peak_ref >= PEAK_FLOOR * peak_ref.max()
    return float(np.max(np.abs(peak[kept] - peak_ref[kept]) / peak_ref[kept]))
