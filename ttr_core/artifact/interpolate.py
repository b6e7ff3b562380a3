"""Vectorized multilinear interpolation on a :class:`~ttr_core.problem.grid.Grid`.

One implementation per array backend. numpy: a compiled numba kernel over the batch
(serial for small batches, on slices in threads for large ones): unrolled for 2 to 4 dimensions
(:mod:`ttr_core.artifact.multilinear`), otherwise built on :func:`cell_corners` and :func:`corner`,
which the semi-Lagrangian solver's kernels call too. torch:
:func:`stencil_torch`, tensor operations only, so it runs on the tensor's device;
:func:`interpolate_torch` applies its stencils.
Both wrap periodic dimensions and clamp other dimensions to the grid, reporting
which states were outside.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numba
import numpy as np

from ttr_core.artifact.multilinear import (
    KERNELS,
    PERIODIC_LIMIT,
    index_units,
    one_state_layout,
    unpack_layout,
)
from ttr_core.problem.grid import Grid
from ttr_core.threads import run_rows

PARALLEL_MIN_STATES = 4096
"""Batches smaller than this run in the calling thread; larger ones are split over threads
(:func:`ttr_core.threads.run_rows`), at least half this many states per thread."""


@numba.njit(cache=True, inline="always")
def cell_corners(t, shape, strides, periodic, fracs, steps):  # noqa: ANN001, ANN201
    """The grid cell that holds a point, for multilinear interpolation (compiled; the one
    numba implementation, which the solvers' kernels call too).

    Args:
        t: the point in index units, ``(d,)``; may be the same array as ``fracs``.
        shape, strides, periodic: the grid's kernel layout, each ``(d,)``.
        fracs: out, the point's fraction of the way to the upper neighbour per axis, ``(d,)``.
        steps: out, the flat offset of the upper neighbour per axis (wrapped on periodic axes), ``(d,)``.

    Returns:
        ``(base, clamped)``: the flat index of the lower corner, and whether a non-periodic
        coordinate was clamped onto the grid.
    """
    base = 0
    clamped = False
    for d in range(shape.shape[0]):
        m = shape[d]
        x = t[d]
        if periodic[d]:
            x = x - np.floor(x / m) * m
            i0 = int(np.floor(x))
            if i0 >= m:
                i0 = m - 1
            step = strides[d] if i0 + 1 < m else -(m - 1) * strides[d]
        else:
            if x < 0.0:
                x, clamped = 0.0, True
            elif x > m - 1:
                x, clamped = float(m - 1), True
            i0 = int(np.floor(x))
            if i0 > m - 2:
                i0 = m - 2
            step = strides[d]
        base += i0 * strides[d]
        fracs[d] = x - i0
        steps[d] = step
    return base, clamped


@numba.njit(cache=True, inline="always")
def corner(c, base, fracs, steps):  # noqa: ANN001, ANN201
    """Flat index and weight of corner ``c`` of the cell of :func:`cell_corners` (bit ``d`` of
    ``c`` set: the upper neighbour along axis ``d``)."""
    w = 1.0
    idx = base
    for d in range(fracs.shape[0]):
        if (c >> d) & 1:
            w *= fracs[d]
            idx += steps[d]
        else:
            w *= 1.0 - fracs[d]
    return idx, w


@numba.njit(cache=True, inline="always")
def _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k, scratch):  # noqa: ANN001, ANN202
    """phi and the outside flag of state ``states[k]`` of ``(N, n)``: NaN and True for a NaN
    coordinate, or a periodic one beyond :data:`~ttr_core.artifact.multilinear.PERIODIC_LIMIT` cells
    (infinite, or so large that its wrap loses the cell).

    ``scratch`` is ``(fracs (n,), steps (n,) int64, weights (2**n,), indices (2**n,) int64, inverse (n,))``,
    allocated once per batch by :func:`_scratch` (``inverse`` is ``1 / spacing``, for
    :func:`~ttr_core.artifact.multilinear.index_units`). The ``2**n`` corner weights and indices are built one axis at
    a time (``2**n`` products in all, rather than ``n`` per corner). The state is read by
    index, not as a row view: a view per state costs two atomic reference-count updates,
    which threads contend for.
    """
    fracs, steps, weights, indices, inverse = scratch
    ndim = states.shape[1]
    for d in range(ndim):
        t = index_units(states[k, d], lower[d], inverse[d])  # as the unrolled kernels: the same outside flags
        if t != t or (periodic[d] and not abs(t) < PERIODIC_LIMIT):
            return np.nan, True  # no cell to read: NaN, or a periodic coordinate too large to wrap
        fracs[d] = t
    base, flag = cell_corners(fracs, shape, strides, periodic, fracs, steps)
    weights[0], indices[0] = 1.0, base
    filled = 1
    for d in range(ndim):  # corner c + filled: the upper neighbour of corner c along axis d
        f, step = fracs[d], steps[d]
        for c in range(filled):
            weights[c + filled] = weights[c] * f
            indices[c + filled] = indices[c] + step
            weights[c] *= 1.0 - f
        filled *= 2
    acc = 0.0
    for c in range(filled):
        if weights[c] != 0.0:
            acc += weights[c] * values[indices[c]]
    return acc, flag


@numba.njit(cache=True, inline="always")
def _scratch(spacing):  # noqa: ANN001, ANN202
    """The scratch arrays of :func:`_multilinear_point` for a grid of spacing ``spacing`` ``(n,)``."""
    ndim = spacing.shape[0]
    return (np.empty(ndim), np.empty(ndim, dtype=np.int64), np.empty(1 << ndim), np.empty(1 << ndim, dtype=np.int64),
            1.0 / spacing)


@numba.njit(cache=True, inline="always")
def _interpolate_range(values, lower, spacing, shape, strides, periodic, states, out, outside, start, stop):  # noqa: ANN001, ANN202
    """Interpolate ``states[start:stop]`` into ``out`` and ``outside``, with one scratch allocation."""
    scratch = _scratch(spacing)
    for k in range(start, stop):
        out[k], outside[k] = _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k, scratch)




@numba.njit(cache=True, nogil=True)
def _serial_kernel(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN202
    """The general-dimension kernel (5-D and up); it releases the GIL, for :func:`ttr_core.threads.run_rows`."""
    _interpolate_range(values, lower, spacing, shape, strides, periodic, states, out, outside, 0, states.shape[0])


@numba.njit(cache=True)
def interpolate_one(values, layout, state):  # noqa: ANN001, ANN201
    """``(phi, outside)`` of one state ``(n,)`` float64, as scalars: the single-env path, with no
    arrays to allocate for the result. ``values`` is flat; ``layout`` as :func:`one_state_args` gives it."""
    lower, spacing, shape, strides, periodic = unpack_layout(layout)
    return _multilinear_point(values, lower, spacing, shape, strides, periodic, state.reshape((1, state.shape[0])),
                              0, _scratch(spacing))


def one_state_kernel(ndim: int) -> Any:
    """The single-state kernel for ``ndim`` dimensions, ``kernel(*one_state_args(values, grid), state)``:
    unrolled for 2 to 4, else :func:`interpolate_one`."""
    return KERNELS[ndim][1] if ndim in KERNELS else interpolate_one


def one_state_args(values: np.ndarray, grid: Grid) -> tuple[np.ndarray, np.ndarray]:
    """The single-state kernels' first two arguments: the flat values and the grid's layout ``(5, n)``."""
    return np.ascontiguousarray(values, dtype=np.float64).reshape(-1), _one_state_layout(grid)


@lru_cache(maxsize=64)
def _one_state_layout(grid: Grid) -> np.ndarray:
    return one_state_layout(*grid_arrays(grid))


def interpolate_numpy(values: np.ndarray, grid: Grid, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interpolate ``values`` (shape ``grid.shape``) at states ``(N, n)``.

    Returns:
        ``(result, outside)``: float64 of shape ``(N,)`` and bool of shape ``(N,)``,
        True where a non-periodic coordinate was clamped to the grid. A state with a NaN
        (or an infinite periodic coordinate) gives NaN and ``outside``; an infinite
        non-periodic coordinate is clamped like any state beyond the grid.
    """
    flat = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
    states = np.ascontiguousarray(states, dtype=np.float64)
    out = np.empty(states.shape[0])
    outside = np.empty(states.shape[0], dtype=np.bool_)
    kernel = KERNELS[grid.ndim][0] if grid.ndim in KERNELS else _serial_kernel
    arrays = grid_arrays(grid)
    run_rows(states.shape[0], lambda a, b: kernel(flat, *arrays, states[a:b], out[a:b], outside[a:b]),
             min_rows=PARALLEL_MIN_STATES // 2)
    return out, outside


@lru_cache(maxsize=64)
def grid_arrays(grid: Grid) -> tuple[np.ndarray, ...]:
    """The kernel's per-grid arrays, built once per grid (grids are frozen and hashable)."""
    return (np.asarray(grid.lower, dtype=np.float64), np.asarray(grid.spacing, dtype=np.float64), *grid.kernel_layout())


def _torch_axis_terms(grid: Grid, states: Any) -> tuple[list, list, list, Any]:
    """Per dimension: flat offsets of the lower and upper neighbours, and the fraction."""
    import torch

    n_states, ndim = states.shape
    lower = torch.as_tensor(grid.lower, dtype=states.dtype, device=states.device)
    inverse = torch.as_tensor(1.0 / np.asarray(grid.spacing, dtype=np.float64), dtype=states.dtype, device=states.device)
    t = (states - lower) * inverse  # multilinear.index_units: the compiled kernels' bits in float64
    outside = torch.zeros(n_states, dtype=torch.bool, device=states.device)
    unreadable = torch.zeros(n_states, dtype=torch.bool, device=states.device)
    strides = grid.strides
    i0s, i1s, fracs = [], [], []
    for d in range(ndim):
        m = grid.shape[d]
        td = t[:, d]
        # as the compiled kernels (multilinear.unreadable): NaN, or a periodic coordinate with no cell
        bad = ~(td.abs() < PERIODIC_LIMIT) if d in grid.periodic else torch.isnan(td)
        unreadable |= bad
        td = torch.where(bad, torch.zeros_like(td), td)
        if d in grid.periodic:
            td = torch.remainder(td, m)
            i0 = torch.floor(td).long().clamp_(0, m - 1)
            i1 = torch.remainder(i0 + 1, m)
        else:
            outside |= (td < 0) | (td > m - 1)
            td = td.clamp(0, m - 1)
            i0 = torch.floor(td).long().clamp_(0, m - 2)
            i1 = i0 + 1
        fracs.append(td - i0.to(td.dtype))
        i0s.append(i0 * strides[d])
        i1s.append(i1 * strides[d])
    if bool(unreadable.any()):  # NaN weights: the value is NaN, as in the numpy path
        fracs = [torch.where(unreadable, torch.full_like(f, float("nan")), f) for f in fracs]
    return i0s, i1s, fracs, outside | unreadable


def interpolate_torch(values: Any, grid: Grid, states: Any, chunk: int = 65536) -> tuple[Any, Any]:
    """Torch version of :func:`interpolate_numpy`: the stencils of :func:`stencil_torch`
    applied to ``values``, ``chunk`` states at a time (bounded memory on large batches).

    Args:
        values: tensor of shape ``grid.shape`` on the same device as ``states``.
        states: tensor of shape ``(N, n)``.

    Returns:
        ``(result, outside)`` tensors of shape ``(N,)`` on ``states.device``.
    """
    import torch

    flat = values.reshape(-1)
    results, flags = [], []
    for start in range(0, max(states.shape[0], 1), chunk):
        idx, weights, outside = stencil_torch(grid, states[start:start + chunk])
        results.append((flat[idx] * weights.to(flat.dtype)).sum(dim=0))
        flags.append(outside)
    if len(results) == 1:
        return results[0], flags[0]
    return torch.cat(results), torch.cat(flags)


def stencil_torch(grid: Grid, states: Any) -> tuple[Any, Any, Any]:
    """Precomputed multilinear stencil: ``values.reshape(-1)[idx].mul(weights).sum(0)`` interpolates.

    Args:
        grid: the grid.
        states: tensor of shape ``(N, n)``.

    Returns:
        ``(idx, weights, outside)``: flat indices and weights of shape ``(2**n, N)``,
        and the out-of-grid mask of shape ``(N,)``.
    """
    import torch

    n_states, ndim = states.shape
    i0s, i1s, fracs, outside = _torch_axis_terms(grid, states)
    idx = torch.zeros((1, n_states), dtype=torch.long, device=states.device)
    weights = torch.ones((1, n_states), dtype=states.dtype, device=states.device)
    for d in range(ndim):  # corner c has bit d set when it takes the upper neighbour along d
        idx = torch.cat([idx + i0s[d], idx + i1s[d]])
        weights = torch.cat([weights * (1 - fracs[d]), weights * fracs[d]])
    return idx, weights, outside
