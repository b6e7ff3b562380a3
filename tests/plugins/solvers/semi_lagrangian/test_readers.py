"""Reader lists: every cell's readers are exactly the cells whose stencils read it (brute force)."""

import numpy as np

from ttr_core.problem.cells import FREE, cell_status
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.solvers.sampled_dynamics import control_set_samples
from ttr_plugins.solvers.semi_lagrangian.landing import landing_offsets, sample_on_slab
from ttr_plugins.solvers.semi_lagrangian.stencils import CLASS, REBUILD, StencilTables


def _tables(cfl):
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (15, 13, 8), periodic=(2,))
    wall = Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1))
    status = cell_status(grid, grid.states(), Ball((0.0, 0.0), 1.0, dims=(0, 1)), wall)
    controls = control_set_samples(DubinsCar(), None)
    radius = int(np.ceil(cfl))
    invariant, classes, slab, samples = sample_on_slab(DubinsCar(), grid, grid.states(), controls, radius + 1)
    delta, step = landing_offsets(samples, slab, grid.spacing, controls, cfl, "rk2")
    tables = StencilTables.build(grid, status, classes, invariant, delta, step, radius, 2048.0)
    return grid, status, classes, tables


def _reads(grid, classes, tables, cell):
    """The cells the stencils of ``cell`` read, from whichever table it uses."""
    row = tables.cell_row[cell]
    if row == CLASS:
        cls = int(np.dot(np.unravel_index(cell, grid.shape), classes.class_strides))
        off, _, nnz, tau = tables.class_stencils
        return {cell + int(off[cls, k, j]) for k in range(nnz.shape[1]) if np.isfinite(tau[cls, k])
                for j in range(nnz[cls, k])}
    idx, _, nnz, tau = tables.cell_stencils
    return {int(idx[row, k, j]) for k in range(nnz.shape[1]) if np.isfinite(tau[row, k]) for j in range(nnz[row, k])}


def test_reader_lists_cover_every_reader_and_are_exact_inside():
    """Unlocking a cell's reader lists reaches every cell that reads it; away from edges, no other cell."""
    for cfl in (1.0, 2.0):
        grid, status, classes, tables = _tables(cfl)
        assert (tables.cell_row != REBUILD)[status == FREE].all()
        readers = {j: set() for j in range(grid.size)}
        deep_cells = 0
        for i in np.flatnonzero(status == FREE):
            for j in _reads(grid, classes, tables, int(i)):
                readers[j].add(int(i))
        for j in range(grid.size):
            cls = int(np.dot(np.unravel_index(j, grid.shape), classes.class_strides))
            listed = {j + int(o) for o in tables.dep_off[tables.dep_start[cls] : tables.dep_start[cls + 1]]}
            listed = {i for i in listed if 0 <= i < grid.size and status[i] == FREE}
            listed |= {int(i) for i in tables.readers[tables.reader_start[j] : tables.reader_start[j + 1]]}
            assert readers[j] <= listed, (cfl, j)
            index = np.unravel_index(j, grid.shape)
            deep = 3 <= index[0] < grid.shape[0] - 3 and (tables.cell_row[list(listed)] == CLASS).all()
            if deep:
                deep_cells += 1
                assert listed == readers[j], (cfl, j)
        assert deep_cells >= 100  # the exact check ran on a real share of the grid
