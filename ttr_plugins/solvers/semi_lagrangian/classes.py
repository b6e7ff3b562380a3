"""Stage 1 of a semi-Lagrangian solve: stencil classes, cells whose stencils are translates of each other.

Where the sampled dynamics do not depend on a grid axis (the Dubins car's ``x``
and ``y``, the quadrotor subsystem's position), every cell along that axis
lands at the same offset, so one stencil serves them all. A class is a point
of the sub-grid of the other (*dependent*) axes; its representative sits in the
middle of each invariant axis. The Dubins benchmark has 64 classes for 652,864
cells, so the stencils stay in cache and take no time to build.

A cell uses its class stencil when it is *regular*: at least ``margin`` cells
from the edges (and periodic seams) of the invariant axes, and no obstacle
within ``radius`` cells. Other cells rebuild their stencil at each visit from
the same offsets, with edge clamping and the obstacle rule. Reversing the class
stencils gives each class its *dependents*, the cells that read it
(:func:`~ttr_plugins.solvers.semi_lagrangian.readers.build_dependents`): a change unlocks
exactly those, unless an irregular cell lies within ``radius`` of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ttr_core.problem.grid import Grid


def _c_strides(shape: tuple[int, ...]) -> np.ndarray:
    """C-order element strides of ``shape`` (last axis 1), int64 ``(len(shape),)``."""
    return np.cumprod((1,) + tuple(shape[::-1]))[:-1][::-1].astype(np.int64)


def invariant_axes(
    grid: Grid, samples: list[np.ndarray], margin: int, dependence: tuple[int, ...] | None = None
) -> tuple[bool, ...]:
    """Axes along which stencils are translation invariant.

    With ``dependence`` (the model's declared state dependence) those are the axes
    it leaves out; otherwise the axes along which every array of ``samples`` (each
    ``(N, ...)``, one row per cell) is exactly constant, so an invariance is claimed
    only where the sampled dynamics are identical. Either way an axis counts only
    when it has at least ``2 margin + 1`` points, so that its representative has
    room on both sides.
    """
    flags = []
    for axis, m in enumerate(grid.shape):
        same = m >= 2 * margin + 1 and (dependence is None or axis not in dependence)
        for sample in samples if dependence is None else ():
            if not same:
                break
            field = sample.reshape(grid.shape + sample.shape[1:])
            same = bool(np.all(field == np.take(field, [0], axis=axis)))
        flags.append(same)
    return tuple(flags)


@dataclass(frozen=True)
class StencilClasses:
    """The class layout of a grid.

    Attributes:
        invariant: per axis, whether stencils are translation invariant along it, shape ``(d,)``.
        class_strides: flat class index of a cell is ``sum_k cur_k class_strides_k``
            (0 on invariant axes), shape ``(d,)``, int64.
        rep_cells: flat grid index of each class's representative, shape ``(C,)``, int64.
    """

    invariant: np.ndarray
    class_strides: np.ndarray
    rep_cells: np.ndarray

    @classmethod
    def of(cls, grid: Grid, invariant: tuple[bool, ...]) -> StencilClasses:
        """Classes over the dependent axes; representatives at the middle of the invariant ones."""
        dependent = [k for k, inv in enumerate(invariant) if not inv]
        sub_shape = tuple(grid.shape[k] for k in dependent)
        class_strides = np.zeros(grid.ndim, dtype=np.int64)
        class_strides[dependent] = _c_strides(sub_shape)
        coords = np.indices(sub_shape).reshape(len(dependent), -1) if dependent else np.zeros((0, 1), dtype=int)
        index = np.empty((grid.ndim, coords.shape[1]), dtype=np.int64)
        for k, m in enumerate(grid.shape):
            index[k] = m // 2 if invariant[k] else coords[dependent.index(k)]
        rep_cells = np.ravel_multi_index(tuple(index), grid.shape).astype(np.int64)
        return cls(np.asarray(invariant, dtype=np.bool_), class_strides, rep_cells)

    @property
    def count(self) -> int:
        """Number of classes ``C``."""
        return int(self.rep_cells.shape[0])


@dataclass(frozen=True)
class Slab:
    """Where the dynamics are sampled: all of each dependent axis, ``2 window + 1`` points of each invariant one.

    The landing offsets of every class are computed at the slab's copy of its
    representative, so ``f`` is evaluated on ``C (2 window + 1)^I`` states rather
    than the whole grid (the quadrotor subsystem: 41^3 x 5 instead of 41^4).

    Attributes:
        index: per axis, the grid indices the slab keeps, each ``(shape[k],)``.
        shape: the slab's shape, ``(d,)`` int64.
        strides: its C-order strides, ``(d,)`` int64.
        periodic: per axis, periodic in the slab (invariant axes are cut, so not), ``(d,)`` bool.
        rep_cells: flat slab index of each class's representative, ``(C,)`` int64.
    """

    index: tuple[np.ndarray, ...]
    shape: np.ndarray
    strides: np.ndarray
    periodic: np.ndarray
    rep_cells: np.ndarray

    @classmethod
    def of(cls, grid: Grid, classes: StencilClasses, window: int) -> Slab:
        """The slab of ``classes``; invariant axes need at least ``2 window + 1`` points."""
        index, rep_index = [], []
        full = np.stack(np.unravel_index(classes.rep_cells, grid.shape))
        for k, m in enumerate(grid.shape):
            if classes.invariant[k]:
                index.append(np.arange(m // 2 - window, m // 2 + window + 1))
                rep_index.append(np.full(classes.count, window))
            else:
                index.append(np.arange(m))
                rep_index.append(full[k])
        shape = tuple(len(i) for i in index)
        strides = _c_strides(shape)
        periodic = np.array([p and not inv for p, inv in zip(grid.is_periodic, classes.invariant, strict=True)], dtype=np.bool_)
        rep_cells = np.ravel_multi_index(tuple(rep_index), shape).astype(np.int64)
        return cls(tuple(index), np.asarray(shape, dtype=np.int64), strides, periodic, rep_cells)

    def states(self, grid: Grid) -> np.ndarray:
        """The slab's states in C order, shape ``(M, d)``."""
        axes = [axis[i] for axis, i in zip(grid.axes, self.index, strict=True)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, grid.ndim)

    def restrict(self, grid: Grid, sample: np.ndarray) -> np.ndarray:
        """A per-cell array ``(N, ...)`` of the whole grid cut down to the slab, ``(M, ...)``."""
        field = sample.reshape(grid.shape + sample.shape[1:])[np.ix_(*self.index)]
        return np.ascontiguousarray(field.reshape((-1,) + sample.shape[1:]))


def dilate(grid: Grid, mask: np.ndarray, radius: int) -> np.ndarray:
    """Cells within ``radius`` steps (in every axis at once: the ``(2 radius + 1)^d`` block) of ``mask``.

    Args:
        grid: the grid (periodic axes wrap).
        mask: shape ``(N,)`` bool.
        radius: the block's half-width in cells.

    Returns:
        Shape ``(N,)`` bool.
    """
    near = mask.reshape(grid.shape)
    for axis, periodic in enumerate(grid.is_periodic):  # separable: one axis at a time
        grown = near.copy()
        for shift in range(1, radius + 1):
            if periodic:
                grown |= np.roll(near, shift, axis) | np.roll(near, -shift, axis)
            else:
                lead = [slice(None)] * grid.ndim
                trail = [slice(None)] * grid.ndim
                lead[axis], trail[axis] = slice(shift, None), slice(None, -shift)
                grown[tuple(lead)] |= near[tuple(trail)]
                grown[tuple(trail)] |= near[tuple(lead)]
        near = grown
    return near.ravel()


def regular_cells(grid: Grid, obstacle: np.ndarray, invariant: tuple[bool, ...], margin: int, radius: int) -> np.ndarray:
    """Cells that may use their class stencil, shape ``(N,)`` bool.

    Args:
        grid: the grid.
        obstacle: obstacle cells, shape ``(N,)`` bool.
        invariant: the invariant axes.
        margin: cells kept clear of the edges and seams of invariant axes.
        radius: cells kept clear of obstacles (the stencil reach).
    """
    regular = ~dilate(grid, obstacle, radius).reshape(grid.shape)
    for axis, inv in enumerate(invariant):
        if inv:
            edge = [slice(None)] * grid.ndim
            edge[axis] = np.r_[0:margin, grid.shape[axis] - margin : grid.shape[axis]]
            regular[tuple(edge)] = False
    return regular.ravel()


@numba.njit(cache=True)
def unravel(flat, shape, out):
    """C-order index of ``flat`` into ``out`` (int64, shape ``(d,)``)."""
    rest = flat
    for i in range(shape.shape[0] - 1, -1, -1):
        out[i] = rest % shape[i]
        rest //= shape[i]


@numba.njit(cache=True, inline="always")
def class_of(cur, class_strides):
    """Class index of the cell at index ``cur``: ``sum_k cur_k class_strides_k`` (no temporary array)."""
    cls = 0
    for k in range(cur.shape[0]):
        cls += cur[k] * class_strides[k]
    return cls
