"""Stage 3 of a semi-Lagrangian solve: the stencil tables it sweeps with, built once per solve.

Every free cell gets one of three sources for its stencils (``cell_row``): its
class's shared stencil (CLASS), its own precomputed stencil (row ``>= 0``; cells
near an edge of an invariant axis or an obstacle), or a rebuild at each visit
(REBUILD; when the tables do not fit in ``stencil_memory_mb``). The reader lists
for locking come with them (:mod:`~ttr_plugins.solvers.semi_lagrangian.readers`).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from ttr_core.problem.cells import FREE, OBSTACLE
from ttr_core.problem.grid import Grid
from ttr_core.threads import run_rows
from ttr_plugins.solvers.semi_lagrangian import readers as readers_of
from ttr_plugins.solvers.semi_lagrangian.classes import (
    StencilClasses,
    class_of,
    regular_cells,
    unravel,
)

CLASS, REBUILD = -1, -2
"""``cell_row`` codes: the cell shares its class stencil, or rebuilds its stencil at each visit."""


class StencilSet(NamedTuple):
    """Stencils of ``R`` rows (classes or cells) for ``K`` controls, as the sweep reads them."""

    index: np.ndarray
    """``(R, K, W)`` corners: flat offsets from the cell (class stencils) or flat indices (cell stencils)."""
    weight: np.ndarray
    """``(R, K, W)`` weights, normalised by ``1 - w_own``."""
    count: np.ndarray
    """``(R, K)`` int32 corners in use."""
    step: np.ndarray
    """``(R, K)`` normalised steps ``tau / (1 - w_own)`` (inf: the control does not count)."""

    @classmethod
    def empty(cls, rows: int, n_controls: int, n: int, index_dtype: type) -> StencilSet:
        """Tables for ``rows`` rows with room for ``W = 2^n`` corners, to be filled by a kernel."""
        return cls(np.zeros((rows, n_controls, 2**n), dtype=index_dtype), np.zeros((rows, n_controls, 2**n)),
                   np.zeros((rows, n_controls), dtype=np.int32), np.full((rows, n_controls), np.inf))

    def mirrored(self) -> StencilSet:
        """The rows in reverse order, so that a sweep that visits them in descending order reads
        its tables forward: on this hardware a backward stream of stencils is 2-3x slower."""
        return StencilSet(*(np.ascontiguousarray(t[::-1]) for t in self))

    def trimmed(self) -> StencilSet:
        """The tables cut to the widest stencil in use (often ``2^(n-1)``: the fastest dimension lands
        on a grid line), so that each visit streams half the memory."""
        width = max(int(self.count.max(initial=0)), 1)
        return self._replace(index=np.ascontiguousarray(self.index[:, :, :width]),
                             weight=np.ascontiguousarray(self.weight[:, :, :width]))


class StencilTables(NamedTuple):
    """Stencils and reader lists of one solve (``C`` classes, ``M`` cells with their own, ``K`` controls),
    passed to the compiled sweep as one typed argument.

    Attributes:
        precomputed: whether the class stencils fit in memory (else every cell rebuilds).
        mirrored: whether ``class_mirror`` and ``cell_mirror`` hold the two stencil sets with
            their rows reversed (:meth:`StencilSet.mirrored`), for the sweeps that run down the
            last axis; built when they fit in the memory budget too, else empty.
        cell_row: per cell, CLASS, REBUILD or its row in ``cell_stencils``, ``(N,)`` int32.
        class_stencils: the classes' stencils, as flat offsets from the cell, ``(C, ...)``.
        cell_stencils: the stencils of the cells with their own, as flat indices, ``(M, ...)``.
        dep_start, dep_off: the class readers, ``(C + 1,)`` and ``(E,)`` (offsets).
        reader_start, readers: the readers among cells with their own stencils, ``(N + 1,)`` and ``(E',)``.
    """

    precomputed: bool
    cell_row: np.ndarray
    class_stencils: StencilSet
    cell_stencils: StencilSet
    mirrored: bool
    class_mirror: StencilSet
    cell_mirror: StencilSet
    dep_start_mirror: np.ndarray
    dep_off_mirror: np.ndarray
    dep_start: np.ndarray
    dep_off: np.ndarray
    reader_start: np.ndarray
    readers: np.ndarray

    @classmethod
    def build(
        cls,
        grid: Grid,
        status: np.ndarray,
        classes: StencilClasses,
        invariant: tuple[bool, ...],
        delta: np.ndarray,
        step: np.ndarray,
        radius: int,
        memory_mb: float,
    ) -> StencilTables:
        """Tables for ``status`` ``(N,)`` from the classes' landing offsets ``delta`` ``(C, K, n)`` and steps ``(C, K)``."""
        n, n_controls = grid.ndim, step.shape[1]
        shape, strides, periodic = grid.kernel_layout()
        offset_dtype = np.int32 if grid.size < 2**31 else np.int64
        entry_bytes = n_controls * (2**n * (np.dtype(offset_dtype).itemsize + 8) + 12)
        budget = memory_mb * 2**20
        precomputed = classes.count * entry_bytes <= budget
        cell_row = np.full(grid.size, REBUILD, dtype=np.int32)
        class_tables = StencilSet.empty(classes.count if precomputed else 0, n_controls, n, offset_dtype)
        cell_tables = StencilSet.empty(0, n_controls, n, offset_dtype)
        dep_start, dep_off = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=offset_dtype)
        reader_start, readers = np.zeros(grid.size + 1, dtype=np.int32), np.zeros(0, dtype=offset_dtype)
        if precomputed:
            tables = tuple(class_tables)
            run_rows(len(classes.rep_cells), lambda a, b: build_class_stencils(
                classes.rep_cells[a:b], shape, strides, periodic, delta[a:b], step[a:b], *(t[a:b] for t in tables)))
            class_tables = class_tables.trimmed()
            regular = regular_cells(grid, status == OBSTACLE, invariant, margin=radius, radius=radius)
            cell_row[regular] = CLASS
            own = np.flatnonzero(~regular & (status == FREE))
            if (classes.count + len(own)) * entry_bytes <= budget:
                cell_tables = StencilSet.empty(len(own), n_controls, n, offset_dtype)
                tables = tuple(cell_tables)
                run_rows(len(own), lambda a, b: build_cell_stencils(
                    own[a:b], shape, strides, periodic, classes.class_strides, status, delta, step,
                    *(t[a:b] for t in tables)))  # fmt: skip
                cell_tables = cell_tables.trimmed()
                cell_row[own] = np.arange(len(own), dtype=np.int32)
                reader_start, readers = readers_of.build_cell_readers(own, cell_tables.index, cell_tables.count,
                                                                      grid.size)
                if len(readers) < 2**31:
                    reader_start, readers = reader_start.astype(np.int32), readers.astype(offset_dtype)
            dep_start, dep_off = readers_of.build_dependents(
                classes.rep_cells, shape, classes.class_strides, class_tables.index, class_tables.count
            )
            dep_off = dep_off.astype(offset_dtype)  # half the memory each change streams (int32 offsets)
        used = sum(t.nbytes for t in (*class_tables, *cell_tables))
        mirrored = precomputed and 2 * used <= budget
        class_mirror, cell_mirror = (t.mirrored() if mirrored else StencilSet(*(a[:0] for a in t))
                                     for t in (class_tables, cell_tables))
        dep_mirror = readers_of.mirrored_lists(dep_start, dep_off) if mirrored else (dep_start[:1], dep_off[:0])
        return cls(precomputed, cell_row, class_tables, cell_tables, mirrored, class_mirror, cell_mirror, *dep_mirror,
                   dep_start, dep_off, reader_start, readers)


@numba.njit(cache=True)
def cell_stencils(flat, cur, delta, step, shape, strides, periodic, status, check_obstacles, idx_out, w_out,
                   nnz_out, tau_out, lo_idx, hi_idx, frac):
    """Stencils of cell ``flat`` (index ``cur``, shape ``(d,)``) for every control, normalised.

    The cell's own interpolation weight ``w_s`` is solved exactly:
    ``phi = tau / (1 - w_s) + sum_{j != s} w_j / (1 - w_s) phi_j``.

    Args:
        delta: landing offsets in index units, shape ``(K, d)``.
        step: each control's time step, shape ``(K,)`` (inf: the control does not move).

    Writes, per control ``k``, the ``nnz_out[k]`` corners with nonzero weight other
    than the cell itself into ``idx_out[k, :nnz]`` (flat indices) and
    ``w_out[k, :nnz]`` (weights divided by ``1 - w_s``), each ``(K, 2^d)``, and
    ``tau_out[k] = tau_k / (1 - w_s)`` (inf where the control does not move or, with
    ``check_obstacles``, touches an obstacle). ``lo_idx``, ``hi_idx`` (int64) and
    ``frac`` (float64), each ``(d,)``, are scratch buffers (no allocation per cell).
    """
    d = shape.shape[0]
    for c in range(tau_out.shape[0]):
        tau_out[c] = np.inf
        nnz_out[c] = 0
        if step[c] == np.inf:
            continue
        for i in range(d):  # wrapped (periodic) or clamped onto the edge (outflow)
            m = shape[i]
            whole = np.floor(delta[c, i])
            part = delta[c, i] - whole
            j = cur[i] + int(whole)
            if periodic[i]:
                lo_idx[i] = j % m
                hi_idx[i] = (lo_idx[i] + 1) % m
                frac[i] = part
            elif j < 0:
                lo_idx[i], hi_idx[i], frac[i] = 0, 1, 0.0
            elif j == m - 1 and part == 0.0:  # exactly on the edge: the same corners as inside
                lo_idx[i], hi_idx[i], frac[i] = m - 1, m - 1, 0.0
            elif j >= m - 1:
                lo_idx[i], hi_idx[i], frac[i] = m - 2, m - 1, 1.0
            else:
                lo_idx[i], hi_idx[i], frac[i] = j, j + 1, part
        own = 0.0
        blocked = False
        count = 0
        for corner in range(1 << d):
            idx = 0
            w = 1.0
            for i in range(d):
                if (corner >> i) & 1:
                    idx += hi_idx[i] * strides[i]
                    w *= frac[i]
                else:
                    idx += lo_idx[i] * strides[i]
                    w *= 1.0 - frac[i]
            if w == 0.0:
                continue
            if check_obstacles and status[idx] == OBSTACLE:
                blocked = True
            if idx == flat:
                own += w
            else:
                idx_out[c, count] = idx
                w_out[c, count] = w
                count += 1
        if blocked or own >= 1.0 - 1e-12:
            continue
        stay = 1.0 - own
        for j in range(count):
            w_out[c, j] /= stay
        nnz_out[c] = count
        tau_out[c] = step[c] / stay


@numba.njit(cache=True, nogil=True)  # serial; run_rows splits the rows over threads
def build_class_stencils(rep_cells, shape, strides, periodic, delta, step, corner_off, corner_w, nnz, tau):
    """Stencils of each class's representative cell, as flat offsets from it.

    ``corner_off``/``corner_w`` ``(C, K, 2^d)``, ``nnz``/``tau`` ``(C, K)``, as
    written by :func:`cell_stencils`. Obstacles are not checked here: cells
    near one take the per-visit path.
    """
    d = shape.shape[0]
    n_controls = step.shape[1]
    no_status = np.zeros(1, dtype=np.int8)
    for c in range(rep_cells.shape[0]):
        cur = np.empty(d, dtype=np.int64)
        lo_idx = np.empty(d, dtype=np.int64)
        hi_idx = np.empty(d, dtype=np.int64)
        frac = np.empty(d)
        idx = np.empty((n_controls, 1 << d), dtype=np.int64)
        flat = rep_cells[c]
        unravel(flat, shape, cur)
        cell_stencils(flat, cur, delta[c], step[c], shape, strides, periodic, no_status, False, idx, corner_w[c],
                       nnz[c], tau[c], lo_idx, hi_idx, frac)
        for k in range(n_controls):
            for j in range(nnz[c, k]):
                corner_off[c, k, j] = idx[k, j] - flat


@numba.njit(cache=True, nogil=True)  # serial; run_rows splits the rows over threads
def build_cell_stencils(cells, shape, strides, periodic, class_strides, status, delta, step, corner_idx, corner_w,
                        nnz, tau):
    """Stencils of individual ``cells`` (flat indices, ``(M,)``), from their classes' offsets.

    For the cells that cannot share their class stencil (near an edge of an
    invariant axis or an obstacle): flat corner indices ``corner_idx`` and
    ``corner_w`` ``(M, K, 2^d)``, ``nnz``/``tau`` ``(M, K)``, with edge clamping
    and the obstacle rule.
    """
    d = shape.shape[0]
    n_controls = step.shape[1]
    chunk = 256
    for block in range((cells.shape[0] + chunk - 1) // chunk):
        cur = np.empty(d, dtype=np.int64)
        lo_idx = np.empty(d, dtype=np.int64)
        hi_idx = np.empty(d, dtype=np.int64)
        frac = np.empty(d)
        idx = np.empty((n_controls, 1 << d), dtype=np.int64)
        for row in range(block * chunk, min((block + 1) * chunk, cells.shape[0])):
            flat = cells[row]
            unravel(flat, shape, cur)
            cls = class_of(cur, class_strides)
            cell_stencils(flat, cur, delta[cls], step[cls], shape, strides, periodic, status, True, idx,
                           corner_w[row], nnz[row], tau[row], lo_idx, hi_idx, frac)
            for k in range(n_controls):
                for j in range(nnz[row, k]):
                    corner_idx[row, k, j] = idx[k, j]
