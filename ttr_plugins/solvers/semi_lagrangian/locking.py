"""Locking for the sweeps without reader lists: after a cell changes, unlock its ``3^d``
block (or its ``2 d`` axis neighbours), within ``radius`` cells, wrapping periodic axes.

:func:`~ttr_plugins.solvers.semi_lagrangian.sweep.sweep` uses these where a cell rebuilds
its stencil at each visit (no reader list) or when ``locking`` is ``"block"`` or ``"axes"``.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_core.problem.cells import FREE


@numba.njit(cache=True)
def axis_offsets(shape, strides, radius):
    """Flat offsets of the cells up to ``radius`` steps along each axis of an interior cell."""
    d = shape.shape[0]
    offsets = np.empty(2 * radius * d, dtype=np.int64)
    k = 0
    for i in range(d):
        for step in range(1, radius + 1):
            offsets[k] = step * strides[i]
            offsets[k + 1] = -step * strides[i]
            k += 2
    return offsets


@numba.njit(cache=True, inline="always")
def activate_axes(cur, shape, strides, periodic, status, active, radius):
    """Unlock the free cells up to ``radius`` steps along each axis from ``cur`` (edges and seams)."""
    d = shape.shape[0]
    base = 0
    for i in range(d):
        base += cur[i] * strides[i]
    for i in range(d):
        for step in range(1, radius + 1):
            for sign in (-1, 1):
                j = cur[i] + sign * step
                if periodic[i]:
                    j = j % shape[i]
                elif j < 0 or j >= shape[i]:
                    continue
                idx = base + (j - cur[i]) * strides[i]
                if status[idx] == FREE:
                    active[idx] = True


@numba.njit(cache=True)
def block_offsets(shape, strides, radius):
    """Flat offsets of the (2 radius + 1)^d block around an interior cell."""
    d = shape.shape[0]
    width = 2 * radius + 1
    total = width**d
    offsets = np.empty(total, dtype=np.int64)
    for code in range(total):
        rest = code
        o = 0
        for i in range(d):
            o += (rest % width - radius) * strides[i]
            rest //= width
        offsets[code] = o
    return offsets


@numba.njit(cache=True, inline="always")
def activate_block(cur, shape, strides, periodic, status, active, radius):
    """Unlock every free cell of the (2 radius + 1)^d block around ``cur``."""
    d = shape.shape[0]
    width = 2 * radius + 1
    total = width**d
    for code in range(total):
        rest = code
        idx = 0
        ok = True
        for i in range(d):
            o = rest % width - radius
            rest //= width
            j = cur[i] + o
            if periodic[i]:
                j = j % shape[i]
            elif j < 0 or j >= shape[i]:
                ok = False
                break
            idx += j * strides[i]
        if ok and status[idx] == FREE:
            active[idx] = True
