"""Stage 4 of a semi-Lagrangian solve: the compiled Gauss-Seidel sweeps, and the run that calls them.

One call of :func:`sweep` visits every free cell once in one of the ``2^d``
orderings and applies the dynamic-programming form of Eq. (HJPDE),

    phi(s) = min_k [ tau_k + I[phi](y_k(s)) ],

where ``I`` is multilinear interpolation, ``y_k(s) = s + delta_k`` is the landing
point of control ``a_k`` after ``tau_k`` (offsets from
:func:`~ttr_plugins.solvers.semi_lagrangian.landing.landing_offsets`), and ``tau_k`` is
the time to cross exactly ``cfl`` cells along the fastest dimension, so every
landing point lies within the ``(2 ceil(cfl) + 1)^d`` block of cells around ``s``.
The cell's own interpolation weight ``w`` is solved exactly:
``phi = (tau + sum_{j != s} w_j phi_j) / (1 - w)``; this keeps slow dimensions (and
stiff models such as the planar quadrotor) from stalling the iteration.
Gauss-Seidel sweeps use each update at once, so values travel across the grid in
a few sweeps rather than one cell per iteration.

Edges: landing points beyond a non-periodic edge are clamped onto it (outflow).
Obstacles: a control whose landing stencil touches an obstacle cell is not
allowed, so paths never cut through or past obstacle cells (with ``cfl <= 1``).

Stencils are stored once per class of translated cells
(:mod:`~ttr_plugins.solvers.semi_lagrangian.classes`), once per cell for the cells near an
edge of an invariant axis or an obstacle, and rebuilt at each visit when they do
not fit in memory. Locking: a cell is recomputed only after a cell that its
stencils read changed by more than ``lock_tol`` (reader lists), or, near cells
that rebuild their stencils, after any cell of its block (or axes) changed.
A control whose stencil still touches an unreached cell (phi >= BIG/2) is
used only when no control has a fully reached stencil (see :func:`_best_value`).
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numba
import numpy as np

from ttr_core.problem.cells import BIG, FREE
from ttr_core.solve.solver import SolverRun
from ttr_plugins.solvers.semi_lagrangian.locking import (
    activate_axes,
    activate_block,
    axis_offsets,
    block_offsets,
)
from ttr_plugins.solvers.semi_lagrangian.stencils import CLASS, StencilTables, cell_stencils


class Landing(NamedTuple):
    """Where each class's controls land (stage 2), as the sweep reads it."""

    class_strides: np.ndarray
    """``(d,)`` int64: a cell's class is ``sum_k index_k class_strides_k``."""
    delta: np.ndarray
    """``(C, K, d)`` landing offsets in index units."""
    step: np.ndarray
    """``(C, K)`` time steps (inf: the control does not move)."""


@numba.njit(cache=True, inline="always")
def _best_value(phi, taint, base, idx, w, nnz, tau, best, best_taint):
    """``min(best, min_k (tau_k + sum_j w_kj phi_j))`` and the taint of the winner.

    Control ``k`` has ``nnz[k]`` corners; corner ``j`` is cell ``base + idx[k, j]``
    (``base`` 0 for flat indices, the cell itself for class offsets), with the
    normalised weights of :func:`~ttr_plugins.solvers.semi_lagrangian.stencils.cell_stencils`.
    Controls whose stencil touches an unreached cell (phi >= BIG/2) count only when
    no control has a fully reached stencil: every candidate is a Bellman update of
    an upper bound, so phi stays an upper bound either way. The taint
    ``sum_j w_kj taint_j`` (unreached cells: 1) is the share of the value that comes
    from never-reached cells; the solver reports cells whose final taint exceeds a
    tolerance as unreachable and removes the (tiny) taint from the rest.
    """
    half_big = BIG / 2
    clean = np.inf
    clean_control = -1
    polluted = np.inf
    polluted_control = -1
    for c in range(tau.shape[0]):
        if tau[c] == np.inf:
            continue
        acc = tau[c]
        top = 0.0
        for j in range(nnz[c]):
            value = phi[base + idx[c, j]]
            top = max(top, value)
            acc += w[c, j] * value
        if top < half_big:
            if acc < clean:
                clean, clean_control = acc, c
        elif acc < polluted:
            polluted, polluted_control = acc, c
    candidate, control = (clean, clean_control) if clean_control >= 0 else (polluted, polluted_control)
    if control < 0 or candidate >= best:
        return best, best_taint
    tacc = 0.0  # the taint of the winning control only
    for j in range(nnz[control]):
        tacc += w[control, j] * taint[base + idx[control, j]]
    return candidate, tacc


@numba.njit(cache=True, nogil=True)
def sweep(phi, taint, status, active, near_rebuild, layout, landing, tables, ascending, lock_tol, radius, axis_only):
    """One Gauss-Seidel sweep in the ordering ``ascending``; returns the max decrease of phi
    (BIG when a cell was reached for the first time: from ``phi >= BIG/2`` to below).

    Args:
        phi, taint: ``(N,)`` values and taints, updated in place.
        status, active: ``(N,)`` cell status and the cells still to visit (cleared on visit).
        near_rebuild: ``(N,)`` cells that unlock their block (or axes) instead of reader lists.
        layout: the grid's :class:`~ttr_core.problem.grid.KernelLayout`.
        landing: the classes' :class:`Landing`.
        tables: the :class:`~ttr_plugins.solvers.semi_lagrangian.stencils.StencilTables`.
        ascending: ``(d,)`` bool, the ordering; lock_tol, radius, axis_only: the locking rule.

    A cell with ``cell_row`` CLASS reads its class's stencil (``corner_off`` offsets,
    ``corner_w``, ``nnz``, ``tau``); one with a row ``>= 0`` its own precomputed
    stencil (``cell_idx``, ``cell_w``, ``cell_nnz``, ``cell_tau``); one with REBUILD
    rebuilds it from the class's ``delta`` and ``step``.
    A change unlocks the cells that read the changed cell: its class's readers
    (``dep_start``/``dep_off``: offsets, exact for cells that share their class
    stencil, harmless extras elsewhere) and the cells with their own stencils that
    read it (``reader_start``/``readers``); where ``near_rebuild``, its whole block
    (or axes) instead.
    """
    shape, strides, periodic = layout
    class_strides, delta, step = landing
    d = shape.shape[0]
    # down the last axis, read the mirrored tables (rows reversed), so that they stream forward
    flip = tables.mirrored and not ascending[d - 1]
    corner_off, corner_w, nnz, tau = tables.class_mirror if flip else tables.class_stencils
    cell_idx, cell_w, cell_nnz, cell_tau = tables.cell_mirror if flip else tables.cell_stencils
    class_top = corner_off.shape[0] - 1 if flip else 0
    cell_top = cell_idx.shape[0] - 1 if flip else 0
    cell_row = tables.cell_row
    dep_start, dep_off = (tables.dep_start_mirror, tables.dep_off_mirror) if flip else (tables.dep_start, tables.dep_off)
    reader_start, readers = tables.reader_start, tables.readers
    n_cells = phi.shape[0]
    n_controls = step.shape[1]
    counter = np.zeros(d, dtype=np.int64)
    cur = np.zeros(d, dtype=np.int64)
    idx_buf = np.zeros((n_controls, 1 << d), dtype=np.int64)
    w_buf = np.zeros((n_controls, 1 << d), dtype=corner_w.dtype)
    nnz_buf = np.zeros(n_controls, dtype=nnz.dtype)
    tau_buf = np.empty(n_controls)
    lo_buf = np.empty(d, dtype=np.int64)
    hi_buf = np.empty(d, dtype=np.int64)
    frac_buf = np.empty(d)
    unlock_offsets = axis_offsets(shape, strides, radius) if axis_only else block_offsets(shape, strides, radius)
    max_change = 0.0
    last = d - 1
    row_length = shape[last]
    for _ in range(n_cells // row_length):  # rows along the last (fastest) dimension
        row_flat = 0
        row_cls = 0
        for k in range(last):
            i = counter[k] if ascending[k] else shape[k] - 1 - counter[k]
            cur[k] = i
            row_flat += i * strides[k]
            row_cls += i * class_strides[k]
        k = last - 1
        while k >= 0:  # odometer over the other dimensions
            counter[k] += 1
            if counter[k] < shape[k]:
                break
            counter[k] = 0
            k -= 1
        for t in range(row_length):
            i = t if ascending[last] else row_length - 1 - t
            flat = row_flat + i * strides[last]
            if status[flat] != FREE or not active[flat]:
                continue
            cur[last] = i
            cls = row_cls + i * class_strides[last]
            active[flat] = False
            phi0 = phi[flat]
            row = cell_row[flat]
            if row == CLASS:
                r = class_top - cls if flip else cls
                best, best_taint = _best_value(phi, taint, flat, corner_off[r], corner_w[r], nnz[r], tau[r],
                                               phi0, taint[flat])
            elif row >= 0:
                r = cell_top - row if flip else row
                best, best_taint = _best_value(phi, taint, 0, cell_idx[r], cell_w[r], cell_nnz[r], cell_tau[r],
                                               phi0, taint[flat])
            else:
                cell_stencils(flat, cur, delta[cls], step[cls], shape, strides, periodic, status, True,
                               idx_buf, w_buf, nnz_buf, tau_buf, lo_buf, hi_buf, frac_buf)
                best, best_taint = _best_value(phi, taint, 0, idx_buf, w_buf, nnz_buf, tau_buf, phi0, taint[flat])
            if best >= phi0:
                continue
            change = phi0 - best
            phi[flat] = best
            taint[flat] = best_taint
            if phi0 >= BIG / 2 and best < BIG / 2:  # reached for the first time
                max_change = BIG
            elif change > max_change:  # a still-polluted cell's change is mostly its taint (x BIG)
                max_change = change
            if change <= lock_tol:
                continue
            if not near_rebuild[flat]:
                r = class_top - cls if flip else cls
                for e in range(dep_start[r], dep_start[r + 1]):
                    j = flat + dep_off[e]
                    if 0 <= j < n_cells:  # goal and obstacle cells too: iterate() masks them out
                        active[j] = True
                for e in range(reader_start[flat], reader_start[flat + 1]):
                    active[readers[e]] = True
                continue
            interior = True
            for k in range(d):
                if cur[k] < radius or cur[k] >= shape[k] - radius:
                    interior = False
            if interior:
                for o in unlock_offsets:
                    j = flat + o
                    if status[j] == FREE:
                        active[j] = True
            elif axis_only:
                activate_axes(cur, shape, strides, periodic, status, active, radius)
            else:
                activate_block(cur, shape, strides, periodic, status, active, radius)
    return max_change


class SemiLagrangianRun(SolverRun):
    """One semi-Lagrangian solve: sweeps over the ``2^d`` orderings with exact reader locking.

    With axis locking a sweep that leaves no cell active is verified by one sweep over
    every free cell, since axis locking can miss a diagonal dependant.
    """

    stages = ("semi-Lagrangian",)
    cap_name = "max_sweeps"
    advice = "raise max_sweeps or tol"

    def __init__(self, phi: np.ndarray, status: np.ndarray, layout: tuple, landing: Landing, tables: StencilTables,
                 near_rebuild: np.ndarray, locking: str, radius: int, tol: float, max_sweeps: int,
                 taint_tol: float, stats: dict) -> None:
        self.phi, self.status, self.layout, self.landing, self.tables = phi, status, layout, landing, tables
        self.near_rebuild, self.locking, self.radius, self.tol = near_rebuild, locking, radius, tol
        self.max_iterations, self.taint_tol, self._stats = max_sweeps, taint_tol, stats
        self.free = status == FREE
        self.active = self.free.copy()
        self.taint = np.where(self.free, 1.0, 0.0)
        self.orderings = [np.array(o, dtype=np.bool_) for o in itertools.product((True, False), repeat=len(layout[0]))]
        self.verifying = False

    def iterate(self, n: int) -> tuple[float, bool]:
        change = float(sweep(self.phi, self.taint, self.status, self.active, self.near_rebuild, self.layout,
                             self.landing, self.tables, self.orderings[(n - 1) % len(self.orderings)], self.tol,
                             self.radius, self.locking == "axes"))
        np.logical_and(self.active, self.free, out=self.active)  # the sweep unlocks readers whatever their status
        if self.active.any():
            self.verifying = False
            return change, False
        if self.locking != "axes" or (self.verifying and change <= self.tol):
            return change, True
        self.active[:] = self.free  # verify with one sweep over every cell
        self.verifying = True
        return change, False

    def values(self) -> np.ndarray:
        # phi = legit part + taint * BIG (the update is linear). Read the scheme as a Markov chain:
        # taint is the chance of ending in a never-reached cell, so a cell is unreachable when that
        # chance exceeds taint_tol, and otherwise its time is the legit part given it does not.
        return (self.phi - self.taint * BIG) / np.maximum(1.0 - self.taint, 1e-12)

    def unreachable(self) -> np.ndarray:
        return self.taint > self.taint_tol

    def stats(self, iterations: dict[str, int]) -> dict:
        return {"sweeps": iterations[self.stages[0]], **self._stats}
