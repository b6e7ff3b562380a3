"""Run a compiled per-row kernel on slices of its rows in Python threads.

The semi-Lagrangian setup kernels (landing points, stencils) compute each row (a cell or a
class) independently and release the GIL (``nogil=True``). Splitting their rows over
threads gives the speed of numba's ``parallel=True`` without its cost: parfor kernels took
twice as long to compile, and their OpenMP workers spin-wait on a busy machine and are not
fork-safe. Every thread writes only its own rows, so the result is bit-identical to one call.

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
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

MIN_ROWS_PER_THREAD = 2048
"""Fewer rows than this per thread run in the calling thread (threads cost more than they save)."""


def worker_count() -> int:
    """The CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def run_rows(n_rows: int, call: Callable[[int, int], None], min_rows: int = MIN_ROWS_PER_THREAD) -> None:
    """``call(start, stop)`` on consecutive slices covering ``range(n_rows)``, one slice per thread.

    Args:
        n_rows: the number of rows.
        call: runs the kernel on rows ``start:stop`` (it slices its row arrays itself).
        min_rows: the smallest slice worth a thread.
    """
    workers = max(1, min(worker_count(), n_rows // max(1, min_rows)))
    if workers == 1:
        call(0, n_rows)
        return
    bounds = np.linspace(0, n_rows, workers + 1).astype(int)
    with ThreadPoolExecutor(workers) as pool:
        for future in [pool.submit(call, int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]:
            future.result()  # re-raises a kernel's error
