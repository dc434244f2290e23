"""The one Numba decorator of seisframe's kernels: compiled once, kept on disk, shared between processes.

Environment (read once, at import):

- ``SEISFRAME_NUMBA_CACHE``: compiled kernels are cached on disk unless it is ``0`` (``false``, ``no``,
  ``off``). A process then loads each kernel it calls in ~10 ms instead of compiling it (~30 s for
  all of them).
- ``SEISFRAME_CACHE_DIR``: the cache's root folder. Default: ``$NUMBA_CACHE_DIR/seisframe`` when
  ``NUMBA_CACHE_DIR`` is set, else the per-user cache folder (``$XDG_CACHE_HOME/seisframe``,
  ``~/.cache/seisframe`` on Linux; ``~/Library/Caches/seisframe`` on macOS). Point it at a local disk
  on a cluster whose home folder is slow; nothing breaks when it is shared.
- ``SEISFRAME_FASTMATH=1``: let LLVM reorder floating-point arithmetic (``fastmath=True``): faster,
  not bit-reproducible. Off by default.

Kernels compile lazily, at their first call, at most once per process (and once per machine with the
cache). `CACHE_DIR` is the folder in use (None when the cache is off).

What numba's own cache does (numba 0.68, ``numba/core/caching.py``), and what this module adds
------------------------------------------------------------------------------------------------

Each function has an index ``<module>.<name>-<line>.py311.nbi`` (numba's version, then a pickle of the
source file's stamp and a dict key → data file) and one data file per key ``....<n>.nbc`` (the
pickled object code). Both are written to a temporary ``<file>.tmp.<uuid>`` and renamed over the
target (``os.replace``): a reader never sees half a file. But:

1. The key is ``(signature, (target triple, host CPU name, CPU features), (sha256 of the bytecode,
   sha256 of the closure))``. It holds neither ``fastmath`` nor any other compile option, nor numba's
   optimisation settings (``NUMBA_OPT``, ``NUMBA_BOUNDSCHECK``, vectorisation, SVML): a fastmath
   process would load exact code and the other way round (pytensor met the same, its PR #1810).
   Here every setting that changes the machine code names a folder of its own:
   ``<root>/numba-0.68.1-py311-numpy2.4/<cpu>-exact-<hash>/`` (``-fastmath-`` with fastmath; the hash
   covers the CPU features and numba's code-generation settings), so two settings never meet.
2. ``save`` reads the index, adds its key, writes the index back and then the data file, numbered
   with the first number the index it read does not use. Two processes saving *different* keys of one
   function at once (two CPU models sharing a home folder over NFS, two signatures) can both take
   number 1: the index then names one key and the file holds the other's code: a process loads code
   built for another signature or another CPU (a crash, or SIGILL); numba's issue #10128 reports
   crashes from a cache race on NFS (its gufuncs). Here a data file is named by a hash of its key and of the source stamp, so a name
   holds one content only; the data file is written before the index that names it; and the
   read-modify-write of the index is done under an advisory lock (``fcntl.flock`` on
   ``<index>.lock``; where locking is unavailable, a lost index entry only costs a recompilation).
   Reading takes no lock: an index entry whose file is gone is a miss (numba catches the
   ``OSError``), then the kernel compiles and saves again.
3. The index is invalidated by the stamp of the function's own file only. A kernel that calls a kernel
   of another file (``implicit_run`` calls the banded solver of ``_linalg.py``) contains that code
   too, and numba does not notice when the other file changes (numba issue #1833; its documentation
   warns of it). Here the stamp also holds a hash of every seisframe file that defines kernels (those
   that import this decorator), so editing any kernel invalidates every cached kernel. Data files of
   stale stamps are removed when a kernel of the same function is saved again.
4. Numba's index records numba's version and the file names hold Python's (``py311``); numpy's is in
   the folder name too, since numba does not key on it.
5. Before loading, numba refreshes its whole CPU target: it imports every lowering registry (~0.3 s,
   a sixth of a warm ``seisframe run``), which only compiling needs. Here a load initialises just the
   runtime (NRT) and the one symbol table not registered by then (``numba.cpython.hashing``); a load
   that fails takes numba's path, and any compilation refreshes the target itself (numba 0.59-0.69;
   other versions always take numba's path). Loaded, compiled and uncached kernels give the same bits
   (the shipped portal's results compared value for value).
6. With ``SEISFRAME_FASTMATH=1`` only, numba's code loaded from its cache can round differently from
   the code the compiling process ran (1 ulp in `response_spectrum`, with numba's own ``cache=True``
   as with this cache): one more reason fastmath is not bit-reproducible.

Numba's ``cache=True`` and ``NUMBA_CACHE_DIR`` are not used as such: both are global to the process
(a user's own numba code would land in seisframe's folder, seisframe's in theirs). If numba's cache
internals change in a future numba version, this module warns once and compiles in every process
(correct, only slower).
"""
from __future__ import annotations

import contextlib
import hashlib
import inspect
import os
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np

__all__ = ["jit", "CACHE", "CACHE_DIR", "FASTMATH", "cache_root", "cache_folder"]

_PACKAGE = Path(__file__).resolve().parent
_STALE_TEMPORARY = 3600.0  # s: a temporary file this old was left by a killed process


def _flag(name):
    return os.environ.get(name, "").strip().lower() in ("1", "true", "yes", "on")


def _off(name):
    return os.environ.get(name, "").strip().lower() in ("0", "false", "no", "off")


FASTMATH = _flag("SEISFRAME_FASTMATH")


def cache_root() -> Path:
    """The cache's root folder: ``SEISFRAME_CACHE_DIR``, ``$NUMBA_CACHE_DIR/seisframe`` or the user's."""
    explicit = os.environ.get("SEISFRAME_CACHE_DIR", "").strip()
    if explicit:
        return Path(explicit).expanduser()
    numba_dir = os.environ.get("NUMBA_CACHE_DIR", "").strip()
    if numba_dir:
        return Path(numba_dir).expanduser() / "seisframe"
    from numba.misc.appdirs import AppDirs

    return Path(AppDirs(appname="seisframe", appauthor=False).user_cache_dir)


def cache_folder(fastmath=FASTMATH) -> Path:
    """The folder of the kernels compiled with these settings on this machine (see the module's notes)."""
    from numba.core import config
    from numba.core.codegen import get_host_cpu_features
    import llvmlite.binding as ll

    cpu = config.CPU_NAME or ll.get_host_cpu_name()
    features = config.CPU_FEATURES if config.CPU_FEATURES is not None else get_host_cpu_features()
    settings = repr((sys.platform, sys.implementation.cache_tag, cpu, features, int(config.OPT),
                     config.BOUNDSCHECK, config.DEBUGINFO_DEFAULT, config.LOOP_VECTORIZE,
                     config.SLP_VECTORIZE, config.ENABLE_AVX, config.USING_SVML, bool(fastmath)))
    digest = hashlib.sha256(settings.encode()).hexdigest()[:12]
    versions = (f"numba-{numba.__version__}-py{sys.version_info[0]}{sys.version_info[1]}"
                f"{getattr(sys, 'abiflags', '')}-numpy{'.'.join(np.__version__.split('.')[:2])}")
    mode = "fastmath" if fastmath else "exact"
    return cache_root() / versions / f"{_safe(cpu)}-{mode}-{digest}"


def _safe(text):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in str(text)) or "cpu"


_kernel_digest = None
_LIGHT_LOAD = (0, 59) <= tuple(int(p) for p in numba.__version__.split(".")[:2]) < (0, 70)
"""Load cached kernels without numba's full target refresh (see `load_overload`): checked on numba 0.68;
outside 0.59-0.69 numba's own path is taken."""


def _kernel_sources_digest():
    """sha256 of every seisframe source file that defines kernels (it imports this decorator)."""
    global _kernel_digest
    if _kernel_digest is None:
        digest = hashlib.sha256()
        for path in sorted(_PACKAGE.rglob("*.py")):
            data = path.read_bytes()
            if path.name == "_jit.py" or b"_jit import jit" in data:
                digest.update(str(path.relative_to(_PACKAGE)).encode() + b"\0" + data + b"\0")
        _kernel_digest = digest.hexdigest()
    return _kernel_digest


def _make_cache_class(folder):
    """numba's FunctionCache with seisframe's folder, stamp, data names and locked saves."""
    from numba.core.caching import (CompileResultCacheImpl, FunctionCache, IndexDataCacheFile, _CacheLocator,
                                    _SourceFileBackedLocatorMixin)

    class Locator(_SourceFileBackedLocatorMixin, _CacheLocator):
        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._cache_path = str(folder / self.get_suitable_cache_subpath(py_file))

        def get_cache_path(self):
            return self._cache_path

        def ensure_cache_path(self):
            os.makedirs(self._cache_path, exist_ok=True)

        def get_source_stamp(self):
            return super().get_source_stamp(), _kernel_sources_digest()

    class Impl(CompileResultCacheImpl):
        def __init__(self, py_func):  # numba's, with our locator alone (not NUMBA_CACHE_LOCATOR_CLASSES)
            self._lineno = py_func.__code__.co_firstlineno
            qualname = getattr(py_func, "__qualname__", py_func.__name__)
            source = inspect.getfile(py_func)
            self._locator = Locator.from_function(py_func, source)
            if self._locator is None:
                raise OSError(f"cannot cache {qualname}: no folder for {source}")
            module = os.path.splitext(os.path.basename(source))[0]
            self._filename_base = self.get_filename_base(f"{module}.{qualname}", getattr(sys, "abiflags", ""))

    class IndexDataFile(IndexDataCacheFile):
        def load(self, key):
            try:
                return super().load(key)
            except Exception:  # an unreadable index or data file is a miss: the kernel compiles again
                return None

        def save(self, key, data):
            stamp = hashlib.sha256(repr((key, self._source_stamp)).encode()).hexdigest()[:20]
            name = self._data_name_pattern.replace("{number:d}", stamp)
            with self._locked():
                self._save_data(name, data)  # before the index that names it
                try:
                    overloads = self._load_index()
                except Exception:  # unreadable: start it again
                    overloads = {}
                overloads[key] = name
                self._save_index(overloads)
                self._prune(set(overloads.values()))

        @contextlib.contextmanager
        def _locked(self):
            try:
                import fcntl
            except ImportError:  # not POSIX: no lock; a lost index entry costs a recompilation
                yield
                return
            with open(self._index_path + ".lock", "a+b") as handle:
                try:
                    fcntl.flock(handle, fcntl.LOCK_EX)
                except OSError:  # a file system without locks: as above
                    pass
                yield

        def _prune(self, keep):
            """Remove this function's data files no index entry names (stale stamps), and old temporaries."""
            prefix = self._index_name[: -len(".nbi")] + "."
            now = time.time()
            for entry in os.scandir(self._cache_path):
                name = entry.name
                if not name.startswith(prefix) or name in keep or name.endswith((".nbi", ".lock")):
                    continue
                try:
                    if ".tmp." in name:
                        if now - entry.stat().st_mtime > _STALE_TEMPORARY:
                            os.unlink(entry.path)
                    elif name.endswith(".nbc"):
                        os.unlink(entry.path)
                except OSError:
                    pass

    class Cache(FunctionCache):
        _impl_class = Impl

        def __init__(self, py_func):
            super().__init__(py_func)
            self._cache_file = IndexDataFile(self._cache_path, self._impl.filename_base,
                                             self._impl.locator.get_source_stamp())

        def load_overload(self, sig, target_context):
            if not _LIGHT_LOAD:
                return super().load_overload(sig, target_context)
            # numba refreshes the whole target context first: ~0.3 s of imports of every lowering
            # registry, which only compiling uses. Loading needs the runtime (NRT) and the symbols the
            # object code links to, all registered by then except the hash secret (numba.cpython.hashing).
            from numba.core.runtime import rtsys
            import numba.cpython.hashing  # noqa: F401

            with self._guard_against_spurious_io_errors():
                rtsys.initialize(target_context)
                try:
                    return self._load_overload(sig, target_context)
                except Exception:
                    target_context.refresh()  # numba's own path
                    return self._load_overload(sig, target_context)

    return Cache


def _setup():
    """(cache class, folder), or (None, None) when the cache is off or cannot be used."""
    if _off("SEISFRAME_NUMBA_CACHE") or numba.config.DISABLE_JIT:
        return None, None
    try:
        folder = cache_folder()
        folder.mkdir(parents=True, exist_ok=True)
        cache_class = _make_cache_class(folder)
    except (OSError, ImportError, AttributeError, TypeError) as error:
        warnings.warn(f"seisframe: kernels are not cached on disk ({error}); each process compiles them "
                      "(set SEISFRAME_CACHE_DIR to a writable folder, or SEISFRAME_NUMBA_CACHE=0 to silence this)",
                      RuntimeWarning, stacklevel=3)
        return None, None
    return cache_class, folder


_CACHE_CLASS, CACHE_DIR = _setup()
CACHE = _CACHE_CLASS is not None


def jit(function=None, *, parallel=False):
    """``numba.njit(nogil=True)`` with the fastmath setting, cached on disk as the module says."""
    decorate = numba.njit(nogil=True, fastmath=FASTMATH, parallel=parallel)

    def wrap(f):
        dispatcher = decorate(f)
        if _CACHE_CLASS is not None and hasattr(dispatcher, "enable_caching"):
            try:
                dispatcher._cache = _CACHE_CLASS(dispatcher.py_func)
            except (OSError, AttributeError, TypeError) as error:
                warnings.warn(f"seisframe: {f.__qualname__} is not cached on disk ({error})", RuntimeWarning,
                              stacklevel=3)
        return dispatcher

    return wrap if function is None else wrap(function)
