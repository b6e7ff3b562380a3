"""Deterministic two-phase parallel Gauss-Seidel sweeps for the semi-Lagrangian solver.

The first axis is cut into ``SLABS`` slabs, each at least ``radius + 1`` cells
thick, numbered in the sweep's direction. A sweep updates the even slabs, then
the odd ones. Slabs of one phase never read or write each other's values (a
stencil reaches ``radius`` cells, less than the slab between them), so they are
swept in parallel threads, and the result does not depend on the number of
threads or on their timing: bit-identical to sweeping the slabs one after the
other, on any machine. The only shared writes are unlock flags (``True``) set on
the other phase's cells.

Several solves at once (the subsystems of a decomposed model) share the cores:
each takes ``cpu_count // running`` threads, which changes nothing in the results.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ttr_plugins.solvers import _sl_kernels as kernels

SLABS = 4
"""Slabs per sweep (two per phase): part of the algorithm, so fixed, not the thread count."""

_running = 0
_running_lock = threading.Lock()


class SlabSweeper:
    """Runs one Gauss-Seidel sweep as two phases of slabs, in parallel threads when cores allow.

    Args:
        shape: the grid shape.
        radius: the stencil reach in cells; grids whose first axis cannot hold
            ``SLABS`` slabs of ``radius + 1`` cells (and 1-D grids) sweep as one slab.
    """

    def __init__(self, shape: tuple[int, ...], radius: int) -> None:
        global _running
        m = shape[0]
        count = SLABS if len(shape) >= 2 and m >= SLABS * (radius + 1) else 1
        edges = [round(k * m / count) for k in range(count + 1)]
        self.slabs = [(edges[k], edges[k + 1]) for k in range(count)]
        if count == 1:
            self.slabs = [(0, m)]
        with _running_lock:
            _running += 1
            threads = max(1, (os.cpu_count() or 1) // _running)
        self._pool = ThreadPoolExecutor(max_workers=min(threads, count // 2)) if count > 1 and threads > 1 else None
        self._closed = False

    def sweep(self, arrays: tuple, ordering: np.ndarray, lock_tol: float, radius: int, axis_only: bool) -> float:
        """One sweep in ``ordering``; returns the max change over all slabs."""
        def run(slab: tuple[int, int]) -> float:
            return kernels.sweep(*arrays, ordering, lock_tol, radius, axis_only, slab[0], slab[1])

        change = 0.0
        for phase in (self.slabs[0::2], self.slabs[1::2]):
            results = list(self._pool.map(run, phase)) if self._pool is not None else [run(s) for s in phase]
            change = max([change, *results])
        return change

    def __enter__(self) -> SlabSweeper:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Release the threads (and this solve's share of the cores); idempotent."""
        global _running
        if self._closed:
            return
        self._closed = True
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        with _running_lock:
            _running -= 1
