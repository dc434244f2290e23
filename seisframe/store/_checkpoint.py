"""Finished runs kept while a campaign runs, found again by what they depend on; one writer at a time.

Each finished batch of runs is written at once to its own ``.npz`` in ``OUT.nc.partial/`` (temporary
file, then rename: a piece is whole or absent), with the key of each run (a fingerprint of its model,
damping, record, scale and analysis settings). A campaign run again with the same output finds its
finished runs there, and in the previous result at ``OUT.nc`` (which stores ``run_key``), by key: an
extended campaign redoes only the runs whose keys are new; one that would discard stored runs (another
campaign, a changed axis) is refused unless forced (`seisframe.store.Discard`). The folder
holds a lock (``fcntl.flock``, released by the system when its process ends, however it ends), so a
second ``seisframe run`` on the same output is refused while the first is writing.
"""
from __future__ import annotations

import fcntl
import os
import shutil
import socket
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._errors import SeisframeError
from ..vocabulary import DIAGNOSTICS
from ._held import Discard, held_result

__all__ = ["checkpoint_folder", "RunStore", "Finished"]


def checkpoint_folder(result_path) -> Path:
    """The checkpoint folder of a result file: ``OUT.nc.partial`` beside it."""
    result_path = Path(result_path)
    return result_path.with_name(result_path.name + ".partial")


@dataclass(frozen=True)
class Finished:
    """Where the finished run of `key` is: a piece of the checkpoint (`source` its path, `at` the row)
    or the previous result (`source` its path, `at` the run's index in its run grid)."""

    key: str
    source: Path
    at: object
    in_result: bool


class RunStore:
    """The finished runs of one output: the checkpoint pieces and the previous result.

    Use as a context manager: entering makes the folder and takes the lock; leaving releases it and,
    when `finish` was called, removes the folder.

    Parameters
    ----------
    result_path : path
        The campaign's output file.
    """

    def __init__(self, result_path):
        self.result_path = Path(result_path)
        self.folder = checkpoint_folder(result_path)
        self._lock = None
        self._finished = False
        self._made_folder = False

    # -- the lock ---------------------------------------------------------------------------------
    def __enter__(self):
        try:
            self._made_folder = not self.folder.is_dir()
            self.folder.mkdir(parents=True, exist_ok=True)
            handle = open(self.folder / "lock", "a+")
        except OSError as error:
            raise SeisframeError(f"{self.folder}: cannot keep the checkpoint ({error.strerror})") from None
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            handle.close()
            raise SeisframeError(f"{self.result_path}: another seisframe run is writing it ({holder}); "
                                 "wait for it to finish or stop it") from None
        handle.seek(0)
        handle.truncate()
        handle.write(f"pid {os.getpid()} on {socket.gethostname()}")
        handle.flush()
        self._lock = handle
        return self

    def __exit__(self, *exc):
        if self._finished or (self._made_folder and not self.pieces()):
            shutil.rmtree(self.folder, ignore_errors=True)  # nothing worth keeping: leave nothing behind
        if self._lock is not None:
            self._lock.close()
            self._lock = None
        return False

    def finish(self):
        """The result is written: the folder goes when the store is left."""
        self._finished = True

    # -- the pieces -------------------------------------------------------------------------------
    def pieces(self):
        """The checkpoint's piece files."""
        return sorted(self.folder.glob("*.npz"))

    def save(self, name, keys, status, peaks, histories=None, diagnostics=None):
        """Keep a finished batch at once (whole or not at all).

        Parameters
        ----------
        name : str
            The piece's file stem (unique per batch).
        keys, status : ndarray (runs,) of str
        peaks : dict of str to ndarray (runs, ...)
            By peak variable (``peak_displacement``...).
        histories : dict of str to ndarray (runs, time, ...), optional
        diagnostics : dict of str to ndarray (runs,), optional
        """
        arrays = {"keys": np.asarray(keys, dtype=str), "status": np.asarray(status, dtype=str)}
        arrays.update(peaks)
        arrays.update({f"history_{q}": v for q, v in (histories or {}).items()})
        arrays.update({f"diagnostic_{k}": v for k, v in (diagnostics or {}).items()})
        path = self.folder / f"{name}.npz"
        tmp = self.folder / f"{name}.npz.tmp"  # not a piece until renamed
        with open(tmp, "wb") as handle:
            np.savez(handle, **arrays)
        os.replace(tmp, path)

    def finished(self, wanted, required=()):
        """Where each wanted run key is already done, and what of the stored runs would be discarded.

        Parameters
        ----------
        wanted : set of str
        required : sequence of str
            The variables a run must have been stored with (``peak_displacement``, ``history_displacement``...):
            a piece or a previous result without one of them (made by another seisframe) is not used.

        Returns
        -------
        found : dict of str to Finished
        discard : Discard
            The stored runs the campaign would not keep: of the previous result (every run of a result
            it cannot use: static, modal, another seisframe's, not a result) and of the checkpoint.
        """
        found, in_result, in_pieces = {}, 0, 0
        held = held_result(self.result_path)
        keys = _result_keys(self.result_path, [n.removeprefix("history_") for n in required])
        for key, at in keys:
            if key in wanted:
                found[key] = Finished(key, self.result_path, at, True)
            else:
                in_result += 1
        if held is not None and not keys:
            in_result = held.runs if held.kind else 1
        for piece, keys, stored in self._piece_keys():
            usable = set(required) <= stored  # else made by another seisframe: run again
            for row, key in enumerate(keys):
                if usable and key in wanted:
                    found[key] = Finished(key, piece, row, False)
                else:
                    in_pieces += 1
        return found, Discard(held, in_result, in_pieces, self.folder)

    def usable(self, required=()) -> dict:
        """Every run stored (in the previous result and the checkpoint) with the `required` variables (as
        `finished` takes them), by key: what an adaptive IDA's hunts may follow before they know their keys.

        Returns
        -------
        dict of str to Finished
        """
        found = {key: Finished(key, self.result_path, at, True)
                 for key, at in _result_keys(self.result_path, [n.removeprefix("history_") for n in required])}
        for piece, keys, stored in self._piece_keys():
            if set(required) <= stored:
                found.update((key, Finished(key, piece, row, False)) for row, key in enumerate(keys))
        return found

    def held_runs(self) -> int:
        """Finished runs of the checkpoint's pieces (of any campaign)."""
        return sum(len(keys) for _, keys, _ in self._piece_keys())

    def _piece_keys(self):
        """(piece, its run keys, the names it stores) of each piece of ours (others are skipped)."""
        for piece in self.pieces():
            try:
                with np.load(piece, allow_pickle=False) as data:
                    yield piece, data["keys"].astype(str), set(data.files)
            except (OSError, ValueError, KeyError):
                continue  # not a piece of ours


def _result_keys(path, required=()):
    """(key, run index) of every run of a previous result at path; nothing if there is none or it lacks
    a required variable."""
    if not Path(path).is_file():
        return []
    import netCDF4

    try:
        with netCDF4.Dataset(path) as nc:
            if "run_key" not in nc.variables or not set(required) <= set(nc.variables):
                return []
            keys = np.asarray(nc.variables["run_key"][...]).astype(str)
    except OSError:
        return []
    return [(key, np.unravel_index(flat, keys.shape)) for flat, key in enumerate(keys.reshape(-1))]


def read_finished(finished: list, peaks, histories):
    """Status, peaks and (optionally) histories of finished runs, grouped by the file they are in.

    Parameters
    ----------
    finished : list of Finished
    peaks : sequence of str
        The peak variables.
    histories : sequence of str
        The history variables (empty: none).

    Yields
    ------
    (Finished, str, dict, dict, dict)
        The run, its status, its peaks (name: (...)), its histories (name: (time, ...), empty
        unless `histories`) and its diagnostics (`DIAGNOSTICS`: NaN where a file
        made before them has none).
    """
    by_source = {}
    for f in finished:
        by_source.setdefault(f.source, []).append(f)
    for source, runs in by_source.items():
        if runs[0].in_result:
            yield from _read_result_runs(source, runs, peaks, histories)
        else:
            yield from _read_piece_runs(source, runs, peaks, histories)


def _missing(name, shape):
    """A diagnostic a file made before it has no value for: NaN, or no text."""
    return np.full(shape, "", dtype=object) if name == "stop_reason" else np.full(shape, np.nan)


def _read_piece_runs(path, runs, names, histories):
    with np.load(path, allow_pickle=False) as data:
        status = data["status"].astype(str)
        peaks = {name: data[name] for name in names}
        history = {q: data[f"history_{q}"] for q in histories}
        diagnostics = {k: data[f"diagnostic_{k}"] if f"diagnostic_{k}" in data.files else _missing(k, len(status))
                       for k in DIAGNOSTICS}
    for f in runs:
        yield (f, status[f.at], {q: v[f.at] for q, v in peaks.items()}, {q: v[f.at] for q, v in history.items()},
               {k: v[f.at] for k, v in diagnostics.items()})


def _read_result_runs(path, runs, names, histories):
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        nc.set_auto_mask(False)
        shape = nc.variables["run_key"].shape
        status = np.asarray(nc.variables["status"][...]).astype(str).reshape(shape)
        peaks = {name: np.asarray(nc.variables[name][...]) for name in names}
        diagnostics = {k: np.asarray(nc.variables[k][...]) if k in nc.variables else _missing(k, shape)
                       for k in DIAGNOSTICS}
        for f in runs:
            at = tuple(int(i) for i in f.at)
            history = {q: np.asarray(nc.variables[q][at]) for q in histories}
            yield f, status[at], {q: v[at] for q, v in peaks.items()}, history, {k: v[at] for k, v in diagnostics.items()}
