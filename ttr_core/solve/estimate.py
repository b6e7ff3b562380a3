"""How big a solve is, before anything is allocated: cells, memory, and the limit that refuses it.

A solve keeps, per grid cell, the values, the cell status, the state coordinates and the
solver's per-cell work arrays (stencils, landing points). :data:`BYTES_PER_CELL_PER_DIM`
bounds that from above for the built-in solvers; a decomposed model solves each subsystem
on its own grid, so its largest subsystem counts. :func:`check_solve_size` refuses a solve
whose estimate exceeds the limit (``$TTR_MAX_SOLVE_GB``, by default 80 % of the machine's
memory) with a message that names the grid and the setting that raises the limit.

Example:
    >>> from ttr_core.problem.grid import Grid
    >>> estimate = estimate_cells(Grid((0, 0), (1, 1), (101, 101)), None)
    >>> estimate.cells, estimate.bytes > 0
    (10201, True)
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid

MAX_SOLVE_GB_ENV = "TTR_MAX_SOLVE_GB"
BYTES_PER_CELL_PER_DIM = 160
"""An upper bound of a built-in solver's memory per grid cell and state dimension (bytes), raised from 96
when the peaks of semi_lagrangian and lax_friedrichs solves on Dubins 81 x 81 x 32 were measured above it;
value_iteration adds its own (:meth:`~ttr_core.solve.solver.Solver.memory_bytes`)."""


@dataclass(frozen=True)
class SolveSize:
    """The size of the largest grid a solve works on.

    Attributes:
        cells: its number of cells.
        shape: its shape.
        bytes: the estimated memory of its solve.
    """

    cells: int
    shape: tuple[int, ...]
    bytes: int


def estimate_cells(grid: Grid, subsystems: Any) -> SolveSize:
    """The solve size of ``grid``, or of the largest subsystem grid when ``subsystems`` (dimension tuples) is given."""
    shapes = [tuple(grid.shape[d] for d in dims) for dims in subsystems] if subsystems else [tuple(grid.shape)]
    shape = max(shapes, key=math.prod)
    cells = math.prod(shape)
    return SolveSize(cells, shape, cells * len(shape) * BYTES_PER_CELL_PER_DIM)


def memory_limit() -> int:
    """The largest solve allowed, in bytes: ``$TTR_MAX_SOLVE_GB``, else 80 % of physical memory.

    Raises:
        ConfigError: ``$TTR_MAX_SOLVE_GB`` is not a positive number.
    """
    text = os.environ.get(MAX_SOLVE_GB_ENV)
    if text is not None:
        try:
            limit = float(text)
        except ValueError:
            limit = -1.0
        if not limit > 0:
            raise ConfigError(f"${MAX_SOLVE_GB_ENV}={text!r} is not a positive number of GB", field=MAX_SOLVE_GB_ENV,
                              value=text)
        return int(limit * 1e9)
    try:
        return int(0.8 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # not POSIX: 16 GB
        return 16 * 10**9


def check_solve_size(grid: Grid, subsystems: Any = None, solver_bytes: int | None = None) -> SolveSize:
    """The solve size, or a :class:`ConfigError` naming ``grid.shape`` if it exceeds :func:`memory_limit`.

    Args:
        solver_bytes: the solver's own estimate (:meth:`~ttr_core.solve.solver.Solver.memory_bytes`), used
            where it exceeds the generic one.
    """
    size = estimate_cells(grid, subsystems)
    if solver_bytes is not None and solver_bytes > size.bytes:
        size = SolveSize(size.cells, size.shape, int(solver_bytes))
    limit = memory_limit()
    if size.bytes > limit:
        raise ConfigError(
            f"grid.shape: a solve on {list(size.shape)} ({size.cells:,} cells) needs about {size.bytes / 1e9:,.1f} GB, "
            f"more than the limit of {limit / 1e9:,.1f} GB. Use a coarser grid or a decomposition "
            f"(model.decomposition), or raise the limit with ${MAX_SOLVE_GB_ENV}",
            field="grid.shape", value=list(grid.shape),
        )  # fmt: skip
    return size
