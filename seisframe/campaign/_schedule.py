"""Spreading batches over the local cores (threads: the kernels release the GIL) or a Dask cluster.

Either way the caller's thread alone receives the results, in the order they finish, and writes them:
HDF5 and netCDF-C are not thread-safe, so there is one writer. At most one batch a worker and one
more are in flight (the next is ready when a worker finishes), so memory is bounded by the batch, not
by the campaign.
"""
from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

from .._errors import SeisframeError
from ._batch import run_batch

__all__ = ["execute", "execute_as_ready", "local_workers", "dask_client", "interrupts_at_safe_points"]

POLL = 0.1
"""s between two looks at the workers and at Ctrl-C."""


@contextlib.contextmanager
def interrupts_at_safe_points():
    """Ctrl-C only sets a flag; the `check` this yields raises KeyboardInterrupt where stopping is safe.

    Python raises KeyboardInterrupt wherever the main thread happens to be, and netCDF4's Cython code
    (`_ensure_nc_success`) swallows it: a Ctrl-C that falls on a write is lost and the campaign runs on
    (seen one time in twenty). So the handler only records it, and the campaign looks between batches,
    every `POLL` seconds at most. Outside the main thread (where no handler can be set) `check` never raises.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: None
        return
    asked = threading.Event()

    def check():
        if asked.is_set():
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, lambda *_: asked.set())
    try:
        yield check
    finally:
        signal.signal(signal.SIGINT, previous)


def local_workers(workers=None) -> int:
    """Threads to use: `workers`, or every core of the machine."""
    return max(1, int(workers or os.cpu_count() or 1))


def execute(tasks, on_result, *, workers=None, scheduler=None, check=lambda: None):
    """Run every batch of `tasks`, handing each `BatchResult` to `on_result` as it comes.

    Parameters
    ----------
    tasks : iterable of BatchTask
        Consumed lazily.
    on_result : callable
        Called in the caller's thread with each result.
    workers : int, optional
        Local threads (default: the machine's cores).
    scheduler : distributed.Client, optional
        Send the batches to this Dask cluster instead.
    check : callable, optional
        Called between batches and every `POLL` seconds; raises KeyboardInterrupt to stop.
    """
    tasks = iter(tasks)
    execute_as_ready(lambda: next(tasks, None), on_result, workers=workers, scheduler=scheduler, check=check)


def execute_as_ready(next_task, on_result, *, workers=None, scheduler=None, check=lambda: None):
    """Run batches as they become ready, handing each `BatchResult` to `on_result` as it comes: each
    time a worker is free (and at the start) `next_task` is asked for the next batch; it may say none is
    ready yet (None) while others run, and a result may make more ready (an adaptive IDA's next runs).
    Ends when nothing runs and `next_task` has none.

    Parameters
    ----------
    next_task : callable
        () -> BatchTask, or None when none is ready now. Called in the caller's thread.
    on_result, workers, scheduler, check
        As `execute`.
    """
    if scheduler is not None:
        return _execute_dask(next_task, on_result, scheduler, check)
    return _execute_local(next_task, on_result, local_workers(workers), check)


def _ready(next_task, room):
    """Up to `room` batches from `next_task`, fewer when it has no more ready."""
    out = []
    while len(out) < room and (task := next_task()) is not None:
        out.append(task)
    return out


def _execute_local(next_task, on_result, workers, check):
    # a pool even for one worker: the caller's thread stays free to take Ctrl-C
    pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="seisframe")
    pending = set()
    try:
        pending.update(pool.submit(run_batch, task) for task in _ready(next_task, workers + 1))
        while pending:
            done, pending = wait(pending, timeout=POLL, return_when=FIRST_COMPLETED)
            check()
            for future in done:
                on_result(future.result())
            pending.update(pool.submit(run_batch, task) for task in _ready(next_task, workers + 1 - len(pending)))
    finally:  # on an interrupt: drop what has not started, do not wait for what has
        pool.shutdown(wait=not pending, cancel_futures=True)


def _execute_dask(next_task, on_result, client, check):
    from distributed import as_completed

    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    futures = [client.submit(run_batch, task, pure=False) for task in _ready(next_task, n_workers + 1)]
    flow = as_completed(futures)
    running = len(futures)
    try:
        while running:
            check()
            if not flow.has_ready():
                time.sleep(POLL)
                continue
            for future in flow.next_batch(block=False):
                running -= 1
                on_result(future.result())
                future.release()
            for task in _ready(next_task, n_workers + 1 - running):
                flow.add(client.submit(run_batch, task, pure=False))
                running += 1
    except BaseException:
        client.cancel(list(flow.futures) if hasattr(flow, "futures") else futures)
        raise


def dask_client(scheduler=None, workers=None):
    """A Dask client: of the cluster at `scheduler` (an address), or of a local cluster of `workers`
    processes on loopback. The caller closes it (and its cluster)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise SeisframeError("--scheduler/--workers need Dask: pip install 'seisframe[dask]'") from None
    if scheduler is not None:
        try:
            return Client(scheduler, timeout="5s")
        except (OSError, TimeoutError, ValueError) as error:
            raise SeisframeError(f"--scheduler: cannot reach a Dask scheduler at {scheduler} ({error})") from None
    cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None)
    return Client(cluster)
