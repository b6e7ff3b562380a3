"""The unrolled 2-, 3- and 4-D interpolation kernels agree with the general one and are exact on multilinear functions."""

import itertools

import numba
import numpy as np
import pytest

from ttr_core.artifact.interpolate import (
    _multilinear_point,
    _scratch,
    grid_arrays,
    interpolate_numpy,
    one_state_args,
    one_state_kernel,
)
from ttr_core.problem.grid import Grid


@numba.njit
def general_kernel(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    """The general-dimension kernel, whatever the dimension (the reference)."""
    scratch = _scratch(spacing)
    for k in range(states.shape[0]):
        out[k], outside[k] = _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k, scratch)


def grid_of(ndim: int, periodic: tuple[int, ...]) -> Grid:
    shapes = {2: (13, 9), 3: (11, 7, 8), 4: (7, 6, 5, 8)}
    return Grid(tuple(-1.0 - d for d in range(ndim)), tuple(2.0 + d for d in range(ndim)), shapes[ndim], periodic=periodic)


def awkward_states(grid: Grid, n: int, seed: int) -> np.ndarray:
    """Random states inside and beyond the grid, exactly on nodes and edges, and NaN / inf coordinates."""
    rng = np.random.default_rng(seed)
    lower, upper = np.array(grid.lower), np.array(grid.upper)
    states = rng.uniform(lower - 1.5, upper + 1.5, size=(n, grid.ndim))
    states[: n // 4] = lower + (upper - lower) * rng.integers(0, 2, size=(n // 4, grid.ndim))  # corners
    bad = rng.random(states.shape) < 0.02
    states[bad] = rng.choice([np.nan, np.inf, -np.inf, 1e300], size=bad.sum())
    return states


@pytest.mark.parametrize("ndim, periodic", [(2, ()), (2, (1,)), (3, ()), (3, (2,)), (3, (0, 2)), (4, (2,)), (4, (0, 1, 2, 3))])
def test_unrolled_kernels_match_the_general_kernel(ndim, periodic):
    """Values within 1e-12, NaN at the same states, and the same outside flags, in batches and one state at a time."""
    grid = grid_of(ndim, periodic)
    values = np.random.default_rng(ndim).random(grid.shape)
    states = awkward_states(grid, 6000, seed=len(periodic))  # above 4,096: the parallel kernel
    result, outside = interpolate_numpy(values, grid, states)
    ref, ref_outside = np.empty(len(states)), np.empty(len(states), dtype=bool)
    general_kernel(values.reshape(-1), *grid_arrays(grid), states, ref, ref_outside)
    assert np.array_equal(np.isnan(result), np.isnan(ref)) and np.isnan(ref).any()
    np.testing.assert_allclose(result[~np.isnan(ref)], ref[~np.isnan(ref)], rtol=0, atol=1e-12)
    assert np.array_equal(outside, ref_outside)
    small, small_outside = interpolate_numpy(values, grid, states[:100])  # the serial kernel
    assert np.array_equal(small, result[:100], equal_nan=True) and np.array_equal(small_outside, outside[:100])
    for k in range(0, 100, 7):
        one, one_outside = one_state_kernel(ndim)(*one_state_args(values, grid), states[k])
        assert (one == result[k] or (np.isnan(one) and np.isnan(result[k]))) and one_outside == outside[k]


@pytest.mark.parametrize("ndim", [2, 3, 4])
def test_multilinear_functions_are_reproduced_exactly(ndim):
    """A function linear in each coordinate separately (a sum of products over subsets) is interpolated exactly inside the grid."""
    grid = grid_of(ndim, ())
    rng = np.random.default_rng(7)
    subsets = [s for r in range(ndim + 1) for s in itertools.combinations(range(ndim), r)]
    coefficients = rng.normal(size=len(subsets))

    def f(points: np.ndarray) -> np.ndarray:
        return sum(c * np.prod(points[:, list(s)], axis=1) for c, s in zip(coefficients, subsets, strict=True))

    values = f(grid.states()).reshape(grid.shape)
    inside = rng.uniform(grid.lower, grid.upper, size=(500, ndim))
    result, outside = interpolate_numpy(values, grid, inside)
    np.testing.assert_allclose(result, f(inside), rtol=1e-10, atol=1e-10)
    assert not outside.any()


def test_prefetch_is_a_hint_that_changes_nothing():
    """prefetch compiles for float64 arrays, never faults at the ends of the array, and leaves it unchanged."""
    from ttr_core.artifact.multilinear import prefetch

    @numba.njit
    def touch(values):
        for i in (0, values.shape[0] // 2, values.shape[0] - 1):
            prefetch(values, i)
        return values.sum()

    values = np.random.default_rng(0).random(1000)
    before = values.copy()
    assert touch(values) == pytest.approx(before.sum(), rel=1e-12)
    np.testing.assert_array_equal(values, before)
