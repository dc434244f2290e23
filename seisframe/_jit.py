"""The one Numba decorator of seisframe's kernels, with the user's choice of caching and fastmath.

Environment (read once, at import):

- ``SEISFRAME_NUMBA_CACHE=1``: cache compiled kernels on disk (``cache=True``). Off by default: cache
  files can race between processes that share a disk (several Dask workers, a cluster).
- ``SEISFRAME_FASTMATH=1``: let LLVM reorder floating-point arithmetic (``fastmath=True``): faster,
  not bit-reproducible. Off by default.

Kernels compile lazily, at their first call, once per process.
"""
import os

import numba

__all__ = ["jit", "CACHE", "FASTMATH"]


def _flag(name):
    return os.environ.get(name, "").strip().lower() in ("1", "true", "yes", "on")


CACHE = _flag("SEISFRAME_NUMBA_CACHE")
FASTMATH = _flag("SEISFRAME_FASTMATH")


def jit(function=None, *, parallel=False):
    """``numba.njit(nogil=True)`` with the cache and fastmath settings above."""
    decorate = numba.njit(nogil=True, cache=CACHE, fastmath=FASTMATH, parallel=parallel)
    return decorate if function is None else decorate(function)
