"""Finished run sets kept beside the result while a campaign runs, so an interrupted one resumes.

A run set is one variant × damping: every scale and record of it, the unit the campaign runs at once.
Each is written to its own ``.npz`` in the checkpoint folder (temporary file, then rename: a piece is
whole or absent) the moment it is done. The folder holds the campaign's fingerprint; a changed campaign
(text, record files, seisframe version) starts afresh. The final result is written atomically and the
folder removed, so a good result is never replaced by a half-written one.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np

from .._errors import SeisframeError

__all__ = ["Checkpoint", "checkpoint_folder"]


def checkpoint_folder(result_path) -> Path:
    """The checkpoint folder of a result file: ``OUT.nc.partial`` beside it."""
    result_path = Path(result_path)
    return result_path.with_name(result_path.name + ".partial")


class Checkpoint:
    """The finished run sets of one campaign, on disk.

    Parameters
    ----------
    folder : path
        Where the pieces go.
    fingerprint : str
        What the campaign is; pieces of another fingerprint are discarded.
    """

    def __init__(self, folder, fingerprint: str):
        self.folder = Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            stamp = self.folder / "fingerprint"
            if not stamp.is_file() or stamp.read_text() != fingerprint:
                for piece in self.folder.glob("*.npz"):
                    piece.unlink()
                stamp.write_text(fingerprint)
        except OSError as error:
            raise SeisframeError(f"{self.folder}: cannot keep the checkpoint ({error.strerror})") from None

    def _path(self, key):
        return self.folder / f"{key}.npz"

    def done(self):
        """Keys of the finished run sets."""
        return sorted(p.stem for p in self.folder.glob("*.npz"))

    def load(self, key):
        """The arrays of a finished run set, or None."""
        path = self._path(key)
        if not path.is_file():
            return None
        with np.load(path, allow_pickle=False) as data:
            return {name: data[name] for name in data.files}

    def save(self, key, arrays):
        """Keep a finished run set (whole or not at all)."""
        path = self._path(key)
        tmp = path.with_name(path.stem + ".tmp.npz")
        np.savez(tmp, **arrays)
        os.replace(tmp, path)

    def remove(self):
        """Drop the folder once the result is written."""
        shutil.rmtree(self.folder, ignore_errors=True)
