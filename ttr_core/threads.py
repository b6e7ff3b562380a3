"""Run a compiled row kernel on slices of its rows in Python threads: the library's only parallelism.

The batched TTR lookup and the semi-Lagrangian setup kernels compute each row (a state, a
cell, a class) independently and release the GIL (``nogil=True``). Splitting their rows over
threads gives the speed of numba's ``parallel=True`` without its costs:

* parfor kernels take about twice as long to compile;
* their OpenMP workers spin-wait, which on a busy machine (a learner training beside the
  env) slows a call down many times;
* OpenMP is not fork-safe: once a process has run a parfor kernel, a forked worker
  (gymnasium's ``AsyncVectorEnv``, SB3's ``SubprocVecEnv`` with ``fork``) that runs one
  is killed ("fork() called from a process already using GNU OpenMP").

Every thread writes only its own rows, so the result is bit-identical to one call. There
are as many slices as CPUs, at most ``NUMBA_NUM_THREADS`` (as for numba's own threads). The
threads live in one pool per process, made at first use and made afresh in a forked child
(a child inherits the pool object but not its threads).

Example:
    >>> out = np.zeros(10)
    >>> def fill(a, b):
    ...     out[a:b] = np.arange(a, b)
    >>> run_rows(10, fill, min_rows=2)
    >>> out.tolist() == list(range(10))
    True
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np

MIN_ROWS_PER_THREAD = 2048
"""Fewer rows than this per thread run in the calling thread (threads cost more than they save)."""

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def worker_count() -> int:
    """The CPUs this process may run on, at most ``NUMBA_NUM_THREADS`` (set it to 1 for no threads)."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        cpus = os.cpu_count() or 1
    return max(1, min(cpus, int(numba.config.NUMBA_NUM_THREADS)))


def _shared_pool() -> ThreadPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max(1, worker_count() - 1), thread_name_prefix="ttr-rows")
        return _pool


def _forget_pool() -> None:
    """In a forked child: the inherited pool has no threads; the next call makes a new one."""
    global _pool, _pool_lock
    _pool, _pool_lock = None, threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)


def run_rows(n_rows: int, call: Callable[[int, int], None], min_rows: int = MIN_ROWS_PER_THREAD) -> None:
    """``call(start, stop)`` on consecutive slices covering ``range(n_rows)``, one slice per CPU at most.

    The calling thread runs the first slice itself while the pool's threads run the others.

    Args:
        n_rows: the number of rows.
        call: runs the kernel on rows ``start:stop`` (it slices its row arrays itself).
        min_rows: the smallest slice worth a thread.
    """
    workers = max(1, min(worker_count(), n_rows // max(1, min_rows)))
    if workers == 1:
        call(0, n_rows)
        return
    bounds = np.linspace(0, n_rows, workers + 1).astype(int).tolist()
    pool = _shared_pool()
    futures = [pool.submit(call, a, b) for a, b in zip(bounds[1:-1], bounds[2:], strict=True)]
    try:
        call(bounds[0], bounds[1])
    finally:
        for future in futures:
            future.result()  # waits for every slice, and re-raises a kernel's error
