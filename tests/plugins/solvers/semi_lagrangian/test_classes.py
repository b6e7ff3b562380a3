"""Translation classes of semi-Lagrangian stencils: detection, layout, and which cells may share."""

import itertools

import numpy as np

from ttr_core.problem.grid import Grid
from ttr_plugins.solvers.semi_lagrangian.classes import (
    StencilClasses,
    invariant_axes,
    regular_cells,
)


def test_invariant_axes_are_those_the_samples_do_not_vary_along():
    """An axis is invariant exactly when every sample array is constant along it."""
    grid = Grid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (5, 6, 7))
    s = grid.states()
    drift = np.stack([np.cos(s[:, 2]), np.sin(s[:, 2]), np.zeros(len(s))], axis=1)
    jacobian = np.broadcast_to(s[:, 1:2, None], (len(s), 3, 1))
    assert invariant_axes(grid, [drift], margin=1) == (True, True, False)
    assert invariant_axes(grid, [drift, jacobian], margin=1) == (True, False, False)
    assert invariant_axes(grid, [drift], margin=3) == (False, False, False)  # axes too short for the margin
    assert invariant_axes(grid, [], margin=1, dependence=(2,)) == (True, True, False)  # declared, not sampled
    assert invariant_axes(grid, [], margin=3, dependence=(2,)) == (False, False, False)


def test_classes_cover_the_dependent_axes_with_representatives_in_the_middle():
    """Each cell's class index points at a representative with the same dependent coordinates."""
    grid = Grid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (5, 4, 3))
    classes = StencilClasses.of(grid, (True, False, False))
    assert classes.count == 12
    reps = np.stack(np.unravel_index(classes.rep_cells, grid.shape), axis=1)
    assert (reps[:, 0] == 2).all()
    for index in itertools.product(*(range(m) for m in grid.shape)):
        rep = reps[int(np.dot(index, classes.class_strides))]
        assert tuple(rep[1:]) == index[1:]


def test_regular_cells_keep_clear_of_invariant_edges_and_obstacles():
    """A cell shares its class stencil only away from invariant edges and obstacle blocks (brute force)."""
    grid = Grid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (9, 8, 6), periodic=(2,))
    obstacle = np.zeros(grid.shape, dtype=bool)
    obstacle[4, 1, 0] = True
    invariant = (True, False, True)
    got = regular_cells(grid, obstacle.ravel(), invariant, margin=1, radius=1).reshape(grid.shape)
    for index in itertools.product(*(range(m) for m in grid.shape)):
        near = abs(index[0] - 4) <= 1 and abs(index[1] - 1) <= 1 and min(index[2], 6 - index[2]) <= 1
        edge = any(inv and (i < 1 or i > m - 2) for inv, i, m in zip(invariant, index, grid.shape, strict=True))
        assert got[index] == (not near and not edge), index


def test_slab_keeps_a_window_of_each_invariant_axis_around_the_representatives():
    """The slab's states are the grid's states at its indices, and its representatives sit at the classes' cells."""
    from ttr_plugins.solvers.semi_lagrangian.classes import Slab

    grid = Grid((0.0, -1.0, 0.0), (1.0, 1.0, 2 * np.pi), (9, 7, 6), periodic=(2,))
    classes = StencilClasses.of(grid, (True, False, False))
    slab = Slab.of(grid, classes, window=2)
    assert tuple(slab.shape) == (5, 7, 6) and list(slab.index[0]) == [2, 3, 4, 5, 6]
    assert list(slab.periodic) == [False, False, True]
    states = grid.states()
    np.testing.assert_array_equal(slab.states(grid), slab.restrict(grid, states))
    np.testing.assert_array_equal(slab.states(grid)[slab.rep_cells], states[classes.rep_cells])
