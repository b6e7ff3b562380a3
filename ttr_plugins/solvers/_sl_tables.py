"""The stencil tables a semi-Lagrangian solve sweeps with, built once per solve.

Every free cell gets one of three sources for its stencils (``cell_row``): its
class's shared stencil (CLASS), its own precomputed stencil (row ``>= 0``; cells
near an edge of an invariant axis or an obstacle), or a rebuild at each visit
(REBUILD; when the tables do not fit in ``stencil_memory_mb``). The reader lists
for locking come with them (:mod:`~ttr_plugins.solvers._sl_readers`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ttr_core.grid import Grid
from ttr_plugins.solvers import _lf_kernels as lf
from ttr_plugins.solvers import _sl_kernels as kernels
from ttr_plugins.solvers import _sl_readers as readers_of
from ttr_plugins.solvers import _sl_stencils as stencils
from ttr_plugins.solvers._sl_classes import StencilClasses, regular_cells
from ttr_plugins.solvers._sl_sampling import PARALLEL_KERNELS


def _stencil_arrays(rows: int, n_controls: int, n: int, index_dtype: type) -> tuple[np.ndarray, ...]:
    """Empty stencil tables for ``rows`` cells or classes: corner indices and weights ``(rows, K, 2^n)``,
    corner counts and normalised steps ``(rows, K)``."""
    return (
        np.zeros((rows, n_controls, 2**n), dtype=index_dtype),
        np.zeros((rows, n_controls, 2**n)),
        np.zeros((rows, n_controls), dtype=np.int32),
        np.full((rows, n_controls), np.inf),
    )


def _trimmed(index: np.ndarray, weight: np.ndarray, nnz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stencil tables cut to the widest stencil in use (often ``2^(n-1)``: the fastest dimension lands
    on a grid line), so that each visit streams half the memory."""
    width = max(int(nnz.max(initial=0)), 1)
    return np.ascontiguousarray(index[:, :, :width]), np.ascontiguousarray(weight[:, :, :width])


@dataclass(frozen=True)
class StencilTables:
    """Stencils and reader lists of one solve (``C`` classes, ``M`` cells with their own, ``K`` controls).

    Attributes:
        precomputed: whether the class stencils fit in memory (else every cell rebuilds).
        cell_row: per cell, CLASS, REBUILD or its row in ``cell_stencils``, ``(N,)`` int32.
        class_stencils: flat corner offsets ``(C, K, W)``, weights ``(C, K, W)``, corner
            counts ``(C, K)`` and normalised steps ``(C, K)``; ``W <= 2^n`` is the widest stencil.
        cell_stencils: the same four for the cells with their own, with flat indices, ``(M, ...)``.
        dep_start, dep_off: the class readers, ``(C + 1,)`` and ``(E,)`` (offsets).
        reader_start, readers: the readers among cells with their own stencils, ``(N + 1,)`` and ``(E',)``.
    """

    precomputed: bool
    cell_row: np.ndarray
    class_stencils: tuple[np.ndarray, ...]
    cell_stencils: tuple[np.ndarray, ...]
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
        cell_row = np.full(grid.size, kernels.REBUILD, dtype=np.int32)
        class_tables = _stencil_arrays(classes.count if precomputed else 0, n_controls, n, offset_dtype)
        cell_tables = _stencil_arrays(0, n_controls, n, offset_dtype)
        dep_start, dep_off = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64)
        reader_start, readers = np.zeros(grid.size + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
        if precomputed:
            with PARALLEL_KERNELS:
                stencils.build_class_stencils(classes.rep_cells, shape, strides, periodic, delta, step, *class_tables)
            class_tables = (*_trimmed(*class_tables[:3]), *class_tables[2:])
            regular = regular_cells(grid, status == lf.OBSTACLE, invariant, margin=radius, radius=radius)
            cell_row[regular] = kernels.CLASS
            own = np.flatnonzero(~regular & (status == lf.FREE))
            if (classes.count + len(own)) * entry_bytes <= budget:
                cell_tables = _stencil_arrays(len(own), n_controls, n, offset_dtype)
                with PARALLEL_KERNELS:
                    stencils.build_cell_stencils(own, shape, strides, periodic, classes.class_strides, status, delta,
                                                 step, *cell_tables)  # fmt: skip
                cell_tables = (*_trimmed(*cell_tables[:3]), *cell_tables[2:])
                cell_row[own] = np.arange(len(own), dtype=np.int32)
                reader_start, readers = readers_of.build_cell_readers(own, cell_tables[0], cell_tables[2], grid.size)
            dep_start, dep_off = readers_of.build_dependents(
                classes.rep_cells, shape, classes.class_strides, class_tables[0], class_tables[2]
            )
        return cls(precomputed, cell_row, class_tables, cell_tables, dep_start, dep_off, reader_start, readers)
