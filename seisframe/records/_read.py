"""Ground-motion records: the `Record` type and `read_record` for AT2, two-column text and ObsPy.

Every record is held in SI units: acceleration in m/s^2, time step in s.  The reader converts from
the file's units (`UNITS`) once; nothing downstream knows what the file said.

Formats
-------
- PEER NGA ``.AT2`` (units of g).  Line 2 holds ``event..., station, component`` (comma separated),
  line 4 either ``NPTS=  4096, DT= 0.0100 SEC`` or, in older files, two bare numbers ``4096 0.0100``;
  the samples follow, any number a line.
- Plain two-column text: ``time acceleration`` a line, separated by blanks or a comma; ``#`` starts a
  comment; one header line of column names is allowed.  The time column must be uniform (to 0.1 % of
  the step, the rounding of printed times); the record starts at its first sample whatever its time.
  The file does not say its units, so `units` is required.
- Everything `obspy.read` reads: samples are counts times ``stats.calib``.  For K-NET/KiK-net ASCII
  and Kinemetrics EVT that product is in m/s^2 (the default); for any other format `units` is required.

A file is read as AT2 when its extension is ``.AT2`` (any case) or its first line starts with
``PEER``; else as two-column text when its first data line holds two numbers; else by ObsPy.
"""

import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seisframe._errors import SeisframeError
from seisframe._parse import finite_number, is_number

__all__ = ["Record", "read_record", "STANDARD_GRAVITY", "UNITS", "PLAUSIBLE_PGA", "PLAUSIBLE_MAX_STEP"]

STANDARD_GRAVITY = 9.80665
"""Standard gravity, m/s^2 (the g of records in units of g)."""

UNITS = {
    "g": STANDARD_GRAVITY,
    "m/s2": 1.0,
    "m/s^2": 1.0,
    "gal": 0.01,
    "cm/s2": 0.01,
    "cm/s^2": 0.01,
}
"""Accepted acceleration units (case-insensitive) and their value in m/s^2."""

_CANONICAL = {"g": "g", "m/s2": "m/s2", "m/s^2": "m/s2", "gal": "gal", "cm/s2": "gal", "cm/s^2": "gal"}

# ObsPy formats whose counts * calib are in m/s^2.
_CALIBRATED_FORMATS = {"KNET", "KINEMETRICS_EVT"}

PLAUSIBLE_PGA = (0.01, 30.0)
"""PGA range of real accelerograms, m/s^2: a record outside it is read with an `ImplausibleValueWarning`.

Above 30 m/s^2 (3 g): no horizontal record has exceeded ~2.7 g (K-NET MYG004, Tohoku 2011; the largest
vertical, 3.9 g at IWTH25, Iwate-Miyagi 2008); a file in gal read as g is x981 too large, in m/s^2
read as g x9.8. Below 0.01 m/s^2 (1 gal, 0.001 g): a motion of no structural interest, or a file in g
read as gal (/981) or as m/s^2 in g."""

PLAUSIBLE_MAX_STEP = 0.1
"""Coarsest plausible record step, s: accelerographs sample at 50-200 Hz (0.005-0.02 s); a larger step
is read with an `ImplausibleValueWarning` (a time column in ms?)."""

_SLIP_HIGH = {"g": "is the file in gal (cm/s^2) or m/s^2, not g?",
              "m/s2": "is the file in gal (cm/s^2) or mm/s^2, not m/s^2?",
              "gal": "is the file in mm/s^2, not gal?"}
_SLIP_LOW = {"g": "a weak motion, or a file in other units than g?",
             "m/s2": "a weak motion, or a file in g, not m/s^2?",
             "gal": "a weak motion, or a file in g or m/s^2, not gal?"}


@dataclass(frozen=True, eq=False)
class Record:
    """One component of ground acceleration, sampled uniformly.

    Parameters
    ----------
    name : str
        Name of the record (the ``record`` coordinate of a result).
    dt : float
        Time step, s.  Positive and finite.
    acceleration : numpy.ndarray
        Ground acceleration, m/s^2, sample ``k`` at time ``k * dt``.  Stored as a read-only float64
        copy; every sample finite.
    metadata : dict
        What the file said: ``event``, ``station``, ``component`` (str, ``""`` when unknown), ``dt``
        (s) and ``npts`` as read from the file, ``units`` (the file's units, one of ``g``, ``m/s2``,
        ``gal``), ``source`` (the path) and ``format`` (``AT2``, ``text`` or the ObsPy format).
        Processing leaves it unchanged.
    """

    name: str
    dt: float
    acceleration: np.ndarray
    metadata: dict = field(default_factory=dict)

    def __post_init__(self):
        dt = float(self.dt)
        if not (math.isfinite(dt) and dt > 0.0):
            raise SeisframeError(f"record {self.name!r}: time step {self.dt!r} s is not positive")
        acc = np.array(self.acceleration, dtype=np.float64)
        if acc.ndim != 1 or acc.size == 0:
            raise SeisframeError(f"record {self.name!r}: acceleration must be a non-empty 1-D array")
        if not np.all(np.isfinite(acc)):
            raise SeisframeError(f"record {self.name!r}: acceleration has NaN or infinite samples")
        acc.flags.writeable = False
        object.__setattr__(self, "dt", dt)
        object.__setattr__(self, "acceleration", acc)
        object.__setattr__(self, "metadata", dict(self.metadata))

    @property
    def npts(self):
        """Number of samples."""
        return self.acceleration.size

    @property
    def duration(self):
        """Time of the last sample, s: ``(npts - 1) * dt``."""
        return (self.npts - 1) * self.dt

    @property
    def time(self):
        """Sample times ``k * dt``, s."""
        return np.arange(self.npts) * self.dt


def read_record(path, *, name=None, units=None, channel=None):
    """Read one ground-acceleration component from a file.

    Parameters
    ----------
    path : str or os.PathLike
        AT2, two-column text or any file ObsPy reads (see the module notes for detection).
    name : str, optional
        Record name; default: the file name without its extension.
    units : str, optional
        Units of the file's samples: ``"g"``, ``"m/s2"`` (``"m/s^2"``) or ``"gal"`` (``"cm/s2"``,
        ``"cm/s^2"``).  Required for two-column text and for ObsPy formats other than K-NET and
        Kinemetrics EVT; for AT2 it must be ``g`` if given.
    channel : str, optional
        Channel code of the trace to take from a multi-trace ObsPy file (e.g. ``"EW"``).

    Returns
    -------
    Record
        Acceleration in m/s^2.

    Raises
    ------
    SeisframeError
        With one line naming the file (and the line): missing or empty file, non-numeric or
        non-finite sample, NPTS disagreeing with the samples, non-uniform time column, unknown
        units, absent or ambiguous channel, unreadable format.

    Warns
    -----
    seisframe.config.ImplausibleValueWarning
        One line naming the record, when its PGA is outside `PLAUSIBLE_PGA` (0.01-30 m/s^2) or its
        step above `PLAUSIBLE_MAX_STEP` (0.1 s): likely units that are not the file's.
    """
    path = Path(path)
    if not path.is_file():
        raise SeisframeError(f"{path}: no such file")
    raw = path.read_bytes()
    if not raw.strip():
        raise SeisframeError(f"{path}: file is empty")
    unit = None if units is None else _unit(path, units)
    text = _as_text(raw)
    if path.suffix.lower() == ".at2" or (text is not None and text.lstrip().startswith("PEER")):
        if unit is not None and unit != "g":
            raise SeisframeError(f"{path}: an AT2 file is in units of g, not {units!r}")
        if text is None or not raw.isascii():
            text = raw.decode("latin-1")
        del raw  # from here the text alone: a long record's bytes are not held twice
        dt, samples, meta = _parse_at2(path, text)
    elif text is not None and _looks_two_column(text):
        if unit is None:
            raise SeisframeError(f"{path}: a two-column text file does not say its units: give units")
        dt, samples, meta = _parse_two_column(path, text)
        meta["units"] = unit
    else:
        dt, samples, meta = _read_obspy(path, unit, channel)
    meta = {"event": "", "station": "", "component": "", **meta, "source": str(path)}
    acceleration = samples * UNITS[meta["units"]]
    record = Record(name=path.stem if name is None else name, dt=dt, acceleration=acceleration, metadata=meta)
    _check_plausible(record, path)
    return record


def _check_plausible(record, path):
    """Warn (`ImplausibleValueWarning`, one line naming the record, its value and the likely slip) when
    the record's PGA is outside `PLAUSIBLE_PGA` or its step above `PLAUSIBLE_MAX_STEP`."""
    messages = []
    peak = float(np.abs(record.acceleration).max())
    units = record.metadata["units"]
    low, high = PLAUSIBLE_PGA
    if peak > high:
        messages.append(f"record {record.name!r}: PGA {peak:.4g} m/s^2 ({peak / STANDARD_GRAVITY:.3g} g) read in "
                        f"{units} is above {high:g} m/s^2 (3 g), beyond recorded horizontal motions (~2.7 g at most): "
                        + _SLIP_HIGH[units])
    elif peak < low:
        messages.append(f"record {record.name!r}: PGA {peak:.4g} m/s^2 ({peak / STANDARD_GRAVITY:.3g} g) read in "
                        f"{units} is below {low:g} m/s^2 (1 gal): " + _SLIP_LOW[units])
    if record.dt > PLAUSIBLE_MAX_STEP:
        messages.append(f"record {record.name!r}: a step of {record.dt:g} s is coarser than any accelerograph's "
                        f"(0.005-0.02 s, at most {PLAUSIBLE_MAX_STEP:g} s): a time column in ms?")
    if messages:
        from ..config._plausible import warn_implausible  # on use: records stay free of pydantic

        for message in messages:
            warn_implausible(message, path)


def _unit(path, units):
    """The canonical name (``g``, ``m/s2``, ``gal``) of ``units``; error naming it when unknown."""
    key = str(units).strip().lower()
    if key not in UNITS:
        raise SeisframeError(
            f"{path}: unknown units {units!r} (expected one of {', '.join(sorted(UNITS))})"
        )
    return _CANONICAL[key]


def _as_text(raw):
    """The file as text, or None when it looks binary."""
    if b"\x00" in raw[:4096]:
        return None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return None




def _parse_at2(path, text):
    """``(dt, samples in g, metadata)`` of a PEER AT2 file."""
    lines, body = _split_header(text, 4)
    if len(lines) < 4:
        raise SeisframeError(f"{path}: an AT2 file needs 4 header lines, found {len(lines)}")
    stated = _UNITS_OF.search(lines[2])
    if stated and stated.group(1).upper().rstrip(".,;") != "G":
        raise SeisframeError(f"{path}, line 3: not an acceleration in units of g: {lines[2].strip()!r}")
    npts, dt = _at2_npts_dt(path, lines[3])
    samples = _at2_samples(path, body, npts)
    fields = [f.strip() for f in lines[1].split(",")]
    meta = {"dt": dt, "npts": npts, "units": "g", "format": "AT2"}
    if len(fields) >= 3:
        meta.update(event=", ".join(fields[:-2]), station=fields[-2], component=fields[-1])
    else:
        meta["event"] = lines[1].strip()
    return dt, samples, meta


_LINE_BREAK = re.compile("\r\n|[\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029]")
"""The line boundaries of `str.splitlines`."""


def _split_header(text, count):
    """The first `count` lines of `text` (as `str.splitlines` gives them; fewer if it has fewer) and
    the text after them, without splitting the rest into lines."""
    lines, start = [], 0
    for match in _LINE_BREAK.finditer(text):
        lines.append(text[start:match.start()])
        start = match.end()
        if len(lines) == count:
            return lines, text[start:]
    if start < len(text):
        lines.append(text[start:])
    return lines, ""


def _at2_samples(path, body, npts):
    """The samples of an AT2 file (the text after its header), in g, as float64.

    Parsed at once by NumPy: no list of Python floats, so a record of 10⁶ samples costs its 8 MB and
    its text, not 40 MB more. Anything unusual (a token that is not a plain number, a count that is
    not NPTS, a non-finite sample) is parsed again token by token, for the error naming the line.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)  # older NumPy: stops at a bad token and warns
        try:
            samples = np.fromstring(body, sep=" ")
        except (ValueError, DeprecationWarning):
            samples = None
    if samples is not None and samples.size == npts and np.isfinite(samples).all():
        return samples
    values = [finite_number(tok, f"{path}, line {i}: sample ") for i, line in enumerate(body.splitlines(), 5) for tok in line.split()]
    if len(values) != npts:
        raise SeisframeError(f"{path}, line 4: header says NPTS={npts} but the file holds {len(values)} samples")
    return np.array(values)


_UNITS_OF = re.compile(r"UNITS\s+OF\s+(\S+)", re.IGNORECASE)
_NPTS = re.compile(r"NPTS\s*=\s*([0-9]+)", re.IGNORECASE)
_DT = re.compile(r"DT\s*=\s*([-+0-9.eE]+)", re.IGNORECASE)


def _at2_npts_dt(path, line):
    """NPTS and DT from header line 4, either ``NPTS= n, DT= dt SEC`` or ``n dt``."""
    npts, dt = _NPTS.search(line), _DT.search(line)
    if npts and dt:
        tokens = [npts.group(1), dt.group(1)]
    else:
        tokens = line.replace(",", " ").split()[:2]
    try:
        npts, dt = float(tokens[0]), float(tokens[1])
    except (ValueError, IndexError):
        raise SeisframeError(f"{path}, line 4: cannot read NPTS and DT from {line.strip()!r}") from None
    if npts != int(npts) or npts < 1:
        raise SeisframeError(f"{path}, line 4: NPTS {tokens[0]!r} is not a positive integer")
    if not (math.isfinite(dt) and dt > 0.0):
        raise SeisframeError(f"{path}, line 4: DT {tokens[1]!r} is not positive")
    return int(npts), dt


def _data_lines(text):
    """``(line number, [tokens])`` of the non-blank, non-comment lines."""
    for lineno, line in enumerate(text.splitlines(), 1):
        tokens = line.split("#", 1)[0].replace(",", " ").split()
        if tokens:
            yield lineno, tokens




def _looks_two_column(text):
    """True when the first data line (after at most one header line) holds two numbers."""
    for i, (_, tokens) in enumerate(_data_lines(text)):
        numeric = [is_number(t) for t in tokens]
        if len(tokens) == 2 and all(numeric):
            return True
        if i > 0 or any(numeric):
            return False
    return False


def _parse_two_column(path, text):
    """``(dt, samples, metadata)`` of a ``time acceleration`` text file."""
    rows = list(_data_lines(text))
    if not all(is_number(t) for t in rows[0][1]):
        rows = rows[1:]  # one header line of column names
    times, samples = [], []
    for lineno, tokens in rows:
        if len(tokens) != 2:
            raise SeisframeError(
                f"{path}, line {lineno}: expected 2 columns (time, acceleration), found {len(tokens)}"
            )
        times.append(finite_number(tokens[0], f"{path}, line {lineno}: sample "))
        samples.append(finite_number(tokens[1], f"{path}, line {lineno}: sample "))
    if len(times) < 2:
        raise SeisframeError(f"{path}: a two-column file needs at least 2 samples to give the time step")
    times = np.array(times)
    dt = (times[-1] - times[0]) / (times.size - 1)
    deviation = np.abs(times - (times[0] + dt * np.arange(times.size)))
    if not dt > 0.0 or deviation.max() > 1e-3 * abs(dt):
        k = int(np.argmax(deviation)) if dt > 0.0 else 0
        raise SeisframeError(
            f"{path}, line {rows[k][0]}: time column is not uniform (time {times[k]!r}, step {dt!r} s)"
        )
    return dt, np.array(samples), {"dt": dt, "npts": times.size, "format": "text"}


def _read_obspy(path, unit, channel):
    """``(dt, counts * calib, metadata)`` of the one trace an ObsPy file gives."""
    import obspy  # import on use: it takes a second

    with warnings.catch_warnings(record=True) as caught:  # what ObsPy's format probing says
        warnings.simplefilter("always")
        try:
            stream = obspy.read(str(path))
        except Exception as exc:  # ObsPy raises many types for a file it cannot read
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise SeisframeError(
                f"{path}: not an AT2, two-column text or ObsPy-readable file ({reason})"
            ) from None
    for warning in caught:  # only worth hearing when the file was read
        warnings.warn(warning.message, warning.category, stacklevel=3)
    trace = _pick_trace(path, stream, channel)
    fmt = str(trace.stats.get("_format", ""))
    if unit is None:
        if fmt not in _CALIBRATED_FORMATS:
            raise SeisframeError(f"{path}: the {fmt or 'ObsPy'} file does not say its units: give units")
        unit = "m/s2"
    samples = np.asarray(trace.data, dtype=np.float64) * float(trace.stats.calib)
    if not np.all(np.isfinite(samples)):
        k = int(np.argmin(np.isfinite(samples)))
        raise SeisframeError(f"{path}: sample {k} of channel {trace.stats.channel!r} is not finite")
    meta = {
        "event": _obspy_event(trace),
        "station": str(trace.stats.station),
        "component": str(trace.stats.channel),
        "dt": float(trace.stats.delta),
        "npts": int(trace.stats.npts),
        "units": unit,
        "format": fmt,
    }
    return float(trace.stats.delta), samples, meta


def _pick_trace(path, stream, channel):
    """The trace with channel code ``channel``, or the only trace."""
    present = sorted({str(tr.stats.channel) for tr in stream})
    if channel is not None:
        traces = [tr for tr in stream if tr.stats.channel == channel]
        if not traces:
            raise SeisframeError(f"{path}: no channel {channel!r} (channels present: {', '.join(present)})")
    elif len(stream) > 1:
        raise SeisframeError(
            f"{path}: {len(stream)} traces, give channel (channels present: {', '.join(present)})"
        )
    else:
        traces = list(stream)
    if len(traces) > 1:
        raise SeisframeError(
            f"{path}: {len(traces)} traces of channel {traces[0].stats.channel!r} (gaps?): merge them first"
        )
    return traces[0]


def _obspy_event(trace):
    """The event origin time where the format gives one (K-NET), else ``""``."""
    knet = trace.stats.get("knet")
    if knet is not None and "evot" in knet:
        return str(knet["evot"])
    return ""
