"""The mirrored stencil tables: the sweeps down the last axis read them forward, with results
identical to reading the forward tables backward."""

import itertools

import numpy as np

from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.quadrotor import PlanarQuadrotor
from ttr_plugins.solvers.semi_lagrangian.readers import mirrored_lists
from ttr_plugins.solvers.semi_lagrangian.solver import SemiLagrangianSettings, SemiLagrangianSolver
from ttr_plugins.solvers.semi_lagrangian.sweep import sweep


def _run(model, grid, goal, obstacles=None, **settings):
    """A prepared semi-Lagrangian run, before its first sweep."""
    from ttr_core.problem.cells import cell_status

    states = grid.states()
    status = cell_status(grid, states, goal, obstacles)
    return SemiLagrangianSolver()._start(model, grid, goal, states, status, SemiLagrangianSettings(**settings))


def _problems():
    dubins = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 19, 16), periodic=(2,))
    wall = Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1))
    yield _run(DubinsCar(), dubins, Ball((0.0, 0.0), 1.0, dims=(0, 1)), wall)
    quad = PlanarQuadrotor()
    sub = Decomposed(quad, quad.default_subsystems).subsystem_model(0)
    grid = Grid((0.0, -3.0, -np.pi / 2, -6.0), (5.0, 3.0, np.pi / 2, 6.0), (9, 9, 9, 9))
    yield _run(sub, grid, Box((3.5, 0.45), (4.5, 1.05), dims=(0, 2)), control_samples=2)


def test_mirrored_lists_reverse_the_rows():
    start = np.array([0, 2, 2, 5])
    values = np.array([1, 2, 3, 4, 5])
    out_start, out = mirrored_lists(start, values)
    rows = [values[start[r] : start[r + 1]].tolist() for r in range(3)]
    mirrored = [out[out_start[r] : out_start[r + 1]].tolist() for r in range(3)]
    assert mirrored == rows[::-1]


def test_the_mirrored_tables_hold_the_rows_in_reverse_order():
    for run in _problems():
        tables = run.tables
        assert tables.mirrored
        for forward, mirror in ((tables.class_stencils, tables.class_mirror), (tables.cell_stencils, tables.cell_mirror)):
            for a, b in zip(forward, mirror, strict=True):
                assert b.shape == a.shape and b.flags.c_contiguous
                np.testing.assert_array_equal(b, a[::-1])


def test_sweeps_read_the_same_stencils_through_the_mirror():
    """From the same state, every ordering gives the same phi, taint and next active set with the
    mirrored tables as with the forward ones alone (bit for bit)."""
    for run in _problems():
        plain = run.tables._replace(mirrored=False)
        for _ in range(3):  # a few sweeps in, where values and locks are mixed
            run.iterate(1)
        start = run.phi.copy(), run.taint.copy(), run.active.copy()
        for ascending in itertools.product((True, False), repeat=len(run.layout[0])):
            ordering = np.array(ascending, dtype=np.bool_)
            results = []
            for tables in (run.tables, plain):
                phi, taint, active = (a.copy() for a in start)
                change = sweep(phi, taint, run.status, active, run.near_rebuild, run.layout, run.landing, tables,
                               ordering, run.tol, run.radius, False)
                results.append((change, phi, taint, active & run.free))
            (c1, *a1), (c2, *a2) = results
            assert c1 == c2
            for x, y in zip(a1, a2, strict=True):
                np.testing.assert_array_equal(x, y)
            assert not np.array_equal(results[0][1], start[0])  # the sweep did work


def test_the_mirror_is_left_out_when_it_does_not_fit_the_memory_budget():
    run = _problems().__next__()
    used = sum(a.nbytes for t in (run.tables.class_stencils, run.tables.cell_stencils) for a in t)
    dubins = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 19, 16), periodic=(2,))
    tight = _run(DubinsCar(), dubins, Ball((0.0, 0.0), 1.0, dims=(0, 1)), Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1)),
                 stencil_memory_mb=1.9 * used / 2**20)  # the forward tables fit, not twice
    assert tight.tables.precomputed and not tight.tables.mirrored
    assert len(tight.tables.class_mirror.index) == 0
