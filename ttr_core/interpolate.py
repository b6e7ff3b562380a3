"""Vectorized multilinear interpolation on a :class:`~ttr_core.grid.Grid`.

The numpy path is a compiled numba kernel that runs over the batch in parallel;
the torch path uses only tensor operations, so it runs on the tensor's device.
Both wrap periodic dimensions and clamp other dimensions to the grid, reporting
which states were outside.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numba
import numpy as np

from ttr_core.grid import Grid

PARALLEL_MIN_STATES = 4096
"""Batches smaller than this run the serial kernel: threads cost more than they save on a
few states, and on a busy machine waiting for them costs 100x more."""


@numba.njit(cache=True, inline="always")
def _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k):  # noqa: ANN001, ANN202
    """phi and the outside flag of state ``k``: NaN and True for a NaN (or an infinite periodic) coordinate."""
    ndim = states.shape[1]
    n_corners = 1 << ndim
    base = 0
    fracs = np.empty(ndim)
    steps = np.empty(ndim, dtype=np.int64)
    flag = False
    for d in range(ndim):
        x = states[k, d]
        t = (x - lower[d]) / spacing[d]
        m = shape[d]
        if x != x or (periodic[d] and (x == np.inf or x == -np.inf)):
            return np.nan, True  # no cell to read
        if periodic[d]:
            t = t - np.floor(t / m) * m
            i0 = int(np.floor(t))
            if i0 >= m:
                i0 = m - 1
            frac = t - i0
            step = strides[d] if i0 + 1 < m else -(m - 1) * strides[d]
        else:
            if t < 0.0:
                t, flag = 0.0, True
            elif t > m - 1:
                t, flag = float(m - 1), True
            i0 = int(np.floor(t))
            if i0 > m - 2:
                i0 = m - 2
            frac = t - i0
            step = strides[d]
        base += i0 * strides[d]
        fracs[d] = frac
        steps[d] = step
    acc = 0.0
    for c in range(n_corners):
        w = 1.0
        idx = base
        for d in range(ndim):
            if (c >> d) & 1:
                w *= fracs[d]
                idx += steps[d]
            else:
                w *= 1.0 - fracs[d]
        if w != 0.0:
            acc += w * values[idx]
    return acc, flag


# Two kernels with their own names, so numba's on-disk cache keeps them apart (one cache entry
# per function: a serial kernel loaded from a parallel one's entry would start OpenMP).
@numba.njit(parallel=True, cache=True)
def _parallel_kernel(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN202
    for k in numba.prange(states.shape[0]):
        out[k], outside[k] = _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k)


@numba.njit(cache=True)
def _serial_kernel(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN202
    for k in range(states.shape[0]):
        out[k], outside[k] = _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k)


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
    kernel = _serial_kernel if states.shape[0] < PARALLEL_MIN_STATES else _parallel_kernel
    kernel(flat, *_grid_arrays(grid), states, out, outside)
    return out, outside


@lru_cache(maxsize=64)
def _grid_arrays(grid: Grid) -> tuple[np.ndarray, ...]:
    """The kernel's per-grid arrays, built once per grid (grids are frozen and hashable)."""
    return (np.asarray(grid.lower, dtype=np.float64), np.asarray(grid.spacing, dtype=np.float64), *grid.kernel_layout())


def _torch_axis_terms(grid: Grid, states: Any) -> tuple[list, list, list, Any]:
    """Per dimension: flat offsets of the lower and upper neighbours, and the fraction."""
    import torch

    n_states, ndim = states.shape
    lower = torch.as_tensor(grid.lower, dtype=states.dtype, device=states.device)
    spacing = torch.as_tensor(grid.spacing, dtype=states.dtype, device=states.device)
    t = (states - lower) / spacing
    outside = torch.zeros(n_states, dtype=torch.bool, device=states.device)
    strides = grid.strides
    i0s, i1s, fracs = [], [], []
    for d in range(ndim):
        m = grid.shape[d]
        td = t[:, d]
        if d in grid.periodic:
            outside |= ~torch.isfinite(td)  # NaN or +-inf: no cell to read
            td = torch.remainder(td, m)
            i0 = torch.floor(td).long().clamp_(0, m - 1)
            i1 = torch.remainder(i0 + 1, m)
        else:
            outside |= (td < 0) | (td > m - 1) | torch.isnan(td)
            td = td.clamp(0, m - 1)
            i0 = torch.floor(td).long().clamp_(0, m - 2)
            i1 = i0 + 1
        fracs.append(td - i0.to(td.dtype))
        i0s.append(i0 * strides[d])
        i1s.append(i1 * strides[d])
    return i0s, i1s, fracs, outside


def interpolate_torch(values: Any, grid: Grid, states: Any) -> tuple[Any, Any]:
    """Torch version of :func:`interpolate_numpy`.

    Args:
        values: tensor of shape ``grid.shape`` on the same device as ``states``.
        states: tensor of shape ``(N, n)``.

    Returns:
        ``(result, outside)`` tensors of shape ``(N,)`` on ``states.device``.
    """
    import torch

    flat = values.reshape(-1)
    n_states, ndim = states.shape
    i0s, i1s, fracs, outside = _torch_axis_terms(grid, states)
    result = torch.zeros(n_states, dtype=flat.dtype, device=states.device)
    for c in range(1 << ndim):
        idx = torch.zeros(n_states, dtype=torch.long, device=states.device)
        w = torch.ones(n_states, dtype=states.dtype, device=states.device)
        for d in range(ndim):
            if (c >> d) & 1:
                idx = idx + i1s[d]
                w = w * fracs[d]
            else:
                idx = idx + i0s[d]
                w = w * (1 - fracs[d])
        result = result + w.to(flat.dtype) * flat[idx]
    return result, outside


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
