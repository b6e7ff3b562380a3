"""Reader lists: for each cell, the cells whose semi-Lagrangian stencils read it.

Locking recomputes a cell only after a cell it reads has changed. Reversing the
stencils gives that set exactly: :func:`build_dependents` reverses the class
stencils (one list of offsets per class, valid for every cell that shares its
class stencil), :func:`build_cell_readers` the stencils of the cells that keep
their own. :func:`~ttr_plugins.solvers.semi_lagrangian.sweep.sweep` unlocks both lists.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_plugins.solvers.semi_lagrangian.classes import class_of, unravel


@numba.njit(cache=True, nogil=True)
def build_dependents(rep_cells, shape, class_strides, corner_off, nnz):
    """For each class, the flat offsets of the cells whose class stencils read a cell of it.

    The reverse of the class stencils: cell ``j`` of class ``t`` is read by the
    regular cells ``j + dep_off[dep_start[t]:dep_start[t + 1]]`` (sorted, unique),
    so a change at ``j`` unlocks exactly those. Returns ``(dep_start, dep_off)``,
    shapes ``(C + 1,)`` and ``(E,)``, int64.
    """
    d = shape.shape[0]
    n_classes = rep_cells.shape[0]
    cur = np.empty(d, dtype=np.int64)
    counts = np.zeros(n_classes + 1, dtype=np.int64)
    for c in range(n_classes):  # pass 1: count entries per target class
        for k in range(nnz.shape[1]):
            for j in range(nnz[c, k]):
                unravel(rep_cells[c] + corner_off[c, k, j], shape, cur)
                counts[class_of(cur, class_strides) + 1] += 1
    start = np.cumsum(counts)
    offsets = np.empty(start[-1], dtype=np.int64)
    fill = start[:-1].copy()
    for c in range(n_classes):  # pass 2: the reader's offset from the target cell
        for k in range(nnz.shape[1]):
            for j in range(nnz[c, k]):
                unravel(rep_cells[c] + corner_off[c, k, j], shape, cur)
                t = class_of(cur, class_strides)
                offsets[fill[t]] = -corner_off[c, k, j]
                fill[t] += 1
    dep_start = np.zeros(n_classes + 1, dtype=np.int64)
    dep_off = np.empty(start[-1], dtype=np.int64)
    n = 0
    for t in range(n_classes):  # sort and drop duplicates (several controls read the same cell)
        segment = np.sort(offsets[start[t] : start[t + 1]])
        for e in range(segment.shape[0]):
            if e == 0 or segment[e] != segment[e - 1]:
                dep_off[n] = segment[e]
                n += 1
        dep_start[t + 1] = n
    return dep_start, dep_off[:n].copy()


@numba.njit(cache=True, nogil=True)
def build_cell_readers(cells, corner_idx, nnz, n_cells):
    """The reverse of per-cell stencils: cell ``j`` is read by ``readers[start[j]:start[j + 1]]``.

    Args:
        cells: the cells with their own stencils, ``(M,)``.
        corner_idx: their corners, ``(M, K, 2^d)``; ``nnz`` ``(M, K)`` counts them.
        n_cells: the grid size ``N``.

    Returns:
        ``(start, readers)``: shapes ``(N + 1,)`` and ``(E,)``, int64; each reader once per cell.
    """
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for row in range(cells.shape[0]):
        for k in range(nnz.shape[1]):
            for j in range(nnz[row, k]):
                counts[corner_idx[row, k, j] + 1] += 1
    start = np.cumsum(counts)
    readers = np.empty(start[-1], dtype=np.int64)
    fill = start[:-1].copy()
    for row in range(cells.shape[0]):
        for k in range(nnz.shape[1]):
            for j in range(nnz[row, k]):
                target = corner_idx[row, k, j]
                if fill[target] > start[target] and readers[fill[target] - 1] == cells[row]:
                    continue  # the same reader through another control
                readers[fill[target]] = cells[row]
                fill[target] += 1
    out_start = np.zeros(n_cells + 1, dtype=np.int64)
    n = 0
    for t in range(n_cells):  # compact away the slots the duplicates left
        for e in range(start[t], fill[t]):
            readers[n] = readers[e]
            n += 1
        out_start[t + 1] = n
    return out_start, readers[:n].copy()


def mirrored_lists(start: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lists in compressed form (row ``r`` is ``values[start[r]:start[r + 1]]``, ``R`` rows) with
    the rows in reverse order: row ``R - 1 - r`` of the result is row ``r``.

    Example:
        >>> mirrored_lists(np.array([0, 2, 3]), np.array([5, 6, 7]))
        (array([0, 1, 3]), array([7, 5, 6]))
    """
    counts = np.diff(start)[::-1]
    out_start = np.concatenate(([0], np.cumsum(counts))).astype(start.dtype)
    source = np.repeat(start[:-1][::-1] - out_start[:-1], counts) + np.arange(out_start[-1])
    return out_start, values[source]
