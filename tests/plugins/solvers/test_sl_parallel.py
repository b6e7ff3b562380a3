"""Two-phase slab sweeps: the partition, and answers that do not depend on the thread count."""

import numpy as np
import pytest

from ttr_core.grid import Grid
from ttr_core.sets import Ball, Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.solvers import _sl_parallel
from ttr_plugins.solvers._sl_parallel import SLABS, SlabSweeper
from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver


@pytest.mark.parametrize("shape, radius", [((41, 5), 1), ((101, 7, 3), 2), ((8, 4), 1)])
def test_slabs_cover_the_first_axis_and_are_thicker_than_the_stencil_reach(shape, radius):
    """Slabs tile [0, m) in order, and each is more than the stencil reach thick (else one slab)."""
    with SlabSweeper(shape, radius) as sweeper:
        slabs = sweeper.slabs
    assert slabs[0][0] == 0 and slabs[-1][1] == shape[0]
    assert all(a[1] == b[0] for a, b in zip(slabs, slabs[1:], strict=False))
    assert len(slabs) in (1, SLABS)
    if len(slabs) == SLABS:
        assert min(hi - lo for lo, hi in slabs) >= radius + 1


def test_one_dimensional_and_thin_grids_sweep_as_one_slab():
    """A 1-D grid, or a first axis too short for the slabs, is swept whole."""
    for shape in [(50,), (5, 40)]:
        with SlabSweeper(shape, 1) as sweeper:
            assert sweeper.slabs == [(0, shape[0])]


def test_thread_count_does_not_change_the_answer(monkeypatch):
    """One core or two: the slab schedule is fixed, so the solve is bit-identical (also around a wall)."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (41, 41, 16), periodic=(2,))
    goal, wall = Ball((0.0, 0.0), 0.6, dims=(0, 1)), Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1))
    results = {}
    for cores in (1, 2):
        monkeypatch.setattr(_sl_parallel.os, "cpu_count", lambda cores=cores: cores)
        with SlabSweeper(grid.shape, 1) as sweeper:
            assert (sweeper._pool is not None) == (cores == 2)
        results[cores] = SemiLagrangianSolver().solve(DubinsCar(), grid, goal, wall, tol=1e-4).values
    np.testing.assert_array_equal(results[1], results[2])
    assert _sl_parallel._running == 0  # every solve gave its share of the cores back
