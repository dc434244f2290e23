"""Reading numbers from the text files users give (records, target spectra), with one-line errors."""
import math

from ._errors import SeisframeError

__all__ = ["is_number", "finite_number"]


def is_number(token: str) -> bool:
    """Whether ``float(token)`` succeeds (NaN and infinity included)."""
    try:
        float(token)
    except ValueError:
        return False
    return True


def finite_number(token: str, where: str) -> float:
    """``float(token)``, finite; else a `SeisframeError` ``"{where}'x' is not a number"`` (or ``finite``).

    Parameters
    ----------
    token : str
    where : str
        What the message starts with, e.g. ``"rec.txt, line 5: sample "``.
    """
    try:
        value = float(token)
    except ValueError:
        raise SeisframeError(f"{where}{token!r} is not a number") from None
    if not math.isfinite(value):
        raise SeisframeError(f"{where}{token!r} is not finite")
    return value
