"""The target spectrum of ``[scale] target``: a CSV of period (s) and Sa (5 %, m/s^2), read and checked.

The file: one row a period, two columns, comma separated (blanks, tabs or semicolons also do where
there is no comma); ``#`` starts a comment; blank lines are skipped. The first row may be a header
naming the columns ``period`` and ``sa``; units in parentheses may follow each name (``period (s)``,
``sa (g)``) and must then agree with s and ``target_units``. A file without a header is two numeric
columns. Periods are positive and increasing, Sa positive, at least two rows. ``[scale] target_units`` says the units of the Sa column (default
``m/s2``; also ``g`` and ``gal``, as for records).

The target describes the ground motions of the record files; ``[scale] time`` applies to it as it
does to them: its periods are multiplied by the time factor (the accelerations stay), so the stored
target is on the same period axis as the stored spectra of the time-scaled inputs.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._errors import SeisframeError
from .._parse import finite_number, is_number

__all__ = ["TargetSpectrum", "read_target", "parse_target", "TARGET_KEY"]

TARGET_KEY = "scale.target"
"""The key every message about the target names."""

@dataclass(frozen=True)
class TargetSpectrum:
    """A target 5 %-damped pseudo-spectral acceleration, on the period axis of the time-scaled inputs.

    Attributes
    ----------
    file : Path
        The CSV it was read from.
    period : ndarray (n,)
        Periods, s, increasing, > 0 (the file's, times ``[scale] time``).
    sa : ndarray (n,)
        Sa at each period, m/s^2, > 0.
    units : str
        The units the file's Sa column was in.
    time_factor : float
        The ``[scale] time`` applied to the file's periods.
    """

    file: Path
    period: np.ndarray
    sa: np.ndarray
    units: str = "m/s2"
    time_factor: float = 1.0

    def covers(self, period: float) -> bool:
        """Whether `period` (s) lies within the target's periods."""
        return bool(self.period[0] <= period <= self.period[-1])

    def at(self, period: float) -> float:
        """Sa of the target at `period` (s), m/s^2: linear interpolation of log Sa against log T (exact
        for the power laws of design spectra, Sa ∝ 1/T and 1/T²); NaN outside the target's periods."""
        if not (math.isfinite(period) and self.covers(period)):
            return math.nan
        return float(np.exp(np.interp(math.log(period), np.log(self.period), np.log(self.sa))))

    def describe(self) -> str:
        """The target in words: its file, rows, period range (s) and Sa range (m/s^2)."""
        return (f"{self.file.name}: {len(self.period)} periods from {self.period[0]:.4g} to {self.period[-1]:.4g} s, "
                f"Sa {self.sa.min():.4g} to {self.sa.max():.4g} m/s^2")


def _fields(line: str) -> list:
    """The fields of one row: split at commas, else at semicolons, tabs or blanks; quotes stripped."""
    separator = r"\s*,\s*" if "," in line else r"[;\s]+"
    return [f.strip().strip('"\'') for f in re.split(separator, line.strip())]




def _header_units(name: str) -> str | None:
    """The units a header name gives in parentheses or brackets (``sa (g)``), lower case; None without."""
    found = re.search(r"[(\[]\s*([^)\]]*?)\s*[)\]]", name)
    return found.group(1).lower() if found else None


def _header(fields: list, line: str, where: str, units: str) -> None:
    """Accept a header row naming the columns period and sa (units may follow each name, and must then
    be s and the target's units), or refuse it."""
    from ..records import UNITS

    names = [f.lower() for f in fields]
    if len(names) != 2 or not names[0].startswith("period") or not names[1].startswith("sa"):
        raise SeisframeError(f"{where}: {line!r} is neither a header naming the columns period,sa nor two numbers")
    period_units, sa_units = _header_units(names[0]), _header_units(names[1])
    if period_units not in (None, "s", "sec"):
        raise SeisframeError(f"{where}: the header gives periods in {period_units!r}; give them in s")
    if sa_units in UNITS and UNITS[sa_units] != UNITS[units.lower()]:
        raise SeisframeError(f"{where}: the header gives sa in {sa_units!r} but target_units is {units!r}: set "
                             f"target_units = \"{sa_units}\" in [scale]")


def _rows(text: str, where: str, units: str) -> list:
    """The numeric rows of the file, (line number, period, sa), the header and comments left out."""
    rows, first = [], True
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        fields, at = _fields(line), f"{where}, line {number}"
        if first and not is_number(fields[0]):
            first = False
            _header(fields, line, at, units)
            continue
        first = False
        if len(fields) != 2:
            raise SeisframeError(f"{at}: {len(fields)} columns; give two, period (s) and sa")
        rows.append((number, finite_number(fields[0], f"{at}: "), finite_number(fields[1], f"{at}: ")))
    return rows


def _check(rows: list, where: str, units: str) -> None:
    """Refuse fewer than two rows, periods that are not positive and increasing, Sa that is not positive."""
    if len(rows) < 2:
        raise SeisframeError(f"{where}: {len(rows)} row(s) of period and sa; a target spectrum needs at least 2")
    previous = 0.0
    for number, period, sa in rows:
        if period <= 0:
            raise SeisframeError(f"{where}, line {number}: period {period:g} s is not positive (Sa at T = 0 is "
                                 "the PGA: start the target at a short period such as 0.01 s)")
        if period <= previous:
            raise SeisframeError(f"{where}, line {number}: period {period:g} s does not increase (the row before "
                                 f"is {previous:g} s)")
        if sa <= 0:
            raise SeisframeError(f"{where}, line {number}: sa {sa:g} {units} is not positive")
        previous = period


def parse_target(text: str, file, units: str = "m/s2", time_factor: float = 1.0, where: str = TARGET_KEY):
    """Read a target spectrum from the CSV's text.

    Parameters
    ----------
    text : str
        The file's text.
    file : path
        The file, for the result and the messages.
    units : str
        Units of the Sa column: a key of `seisframe.records.UNITS` (``m/s2``, ``g``, ``gal``...).
    time_factor : float
        ``[scale] time``: the periods are multiplied by it.
    where : str
        What a message starts with (the key and the file).

    Returns
    -------
    TargetSpectrum

    Raises
    ------
    SeisframeError
        One line naming `where` and the line: a row of other than two columns, a field that is not a
        finite number, fewer than two rows, periods not positive and increasing, Sa not positive.
    """
    from ..records import UNITS

    rows = _rows(text, where, units)
    _check(rows, where, units)
    values = np.array([(p, s) for _, p, s in rows], dtype=float)
    return TargetSpectrum(file=Path(file), period=values[:, 0] * time_factor, sa=values[:, 1] * UNITS[units.lower()],
                          units=units, time_factor=time_factor)


def read_target(path, units: str = "m/s2", time_factor: float = 1.0, source="campaign") -> TargetSpectrum:
    """Read and check the target spectrum file of ``[scale] target``.

    Parameters
    ----------
    path : path
        The CSV, resolved against the campaign file's folder.
    units : str
        Units of its Sa column (``[scale] target_units``).
    time_factor : float
        ``[scale] time``.
    source : str
        The campaign file, for the messages.

    Returns
    -------
    TargetSpectrum

    Raises
    ------
    SeisframeError
        ``SOURCE: scale.target: FILE...: what is wrong``, one line: a missing or unreadable file, or any
        refusal of `parse_target`.
    """
    path = Path(path)
    where = f"{source}: {TARGET_KEY}: {path}"
    if not path.is_file():
        raise SeisframeError(f"{where}: no such file")
    try:
        text = path.read_text(encoding="utf-8-sig")  # a spreadsheet's CSV may open with a byte-order mark
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) else "not a text file (UTF-8)"
        raise SeisframeError(f"{where}: cannot read the target spectrum ({reason})") from None
    return parse_target(text, path, units, time_factor, where)
