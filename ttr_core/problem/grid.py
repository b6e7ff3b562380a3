"""Rectilinear state grids with optional periodic dimensions."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ttr_core.errors import InvalidGridError, StateShapeError


class KernelLayout(NamedTuple):
    """A grid's layout as compiled kernels take it (one argument, unpacked inside the kernel)."""

    shape: np.ndarray
    """``(n,)`` int64 points per dimension."""
    strides: np.ndarray
    """``(n,)`` int64 C-order strides of the flat index."""
    periodic: np.ndarray
    """``(n,)`` bool, True for periodic dimensions."""


@dataclass(frozen=True)
class Grid:
    """A regular grid over a box of the state space.

    Non-periodic dimension ``i`` has ``shape[i]`` points from ``lower[i]`` to
    ``upper[i]`` inclusive. A periodic dimension (an angle) excludes its upper
    endpoint, which is the same point as the lower one: its spacing is
    ``(upper - lower) / shape``.

    Args:
        lower: lower bound per dimension, length ``n``.
        upper: upper bound per dimension, length ``n``.
        shape: number of points per dimension, each at least 2.
        periodic: indices of the periodic dimensions.

    Example:
        >>> g = Grid(lower=(-1.0, 0.0), upper=(1.0, 6.0), shape=(3, 4), periodic=(1,))
        >>> g.spacing
        (1.0, 1.5)
        >>> g.axes[1].tolist()
        [0.0, 1.5, 3.0, 4.5]
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    shape: tuple[int, ...]
    periodic: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "lower", tuple(float(v) for v in self.lower))
        object.__setattr__(self, "upper", tuple(float(v) for v in self.upper))
        object.__setattr__(self, "shape", tuple(int(v) for v in self.shape))
        object.__setattr__(self, "periodic", tuple(sorted(int(v) for v in self.periodic)))
        n = len(self.lower)
        if n == 0:
            raise InvalidGridError("grid must have at least one dimension; got lower=()")
        if len(self.upper) != n or len(self.shape) != n:
            raise InvalidGridError(
                f"grid lower, upper and shape must have the same length; got "
                f"{len(self.lower)}, {len(self.upper)} and {len(self.shape)}"
            )
        for i, (lo, hi, m) in enumerate(zip(self.lower, self.upper, self.shape, strict=True)):
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise InvalidGridError(f"grid bounds of dimension {i} must be finite; got [{lo}, {hi}]")
            if not math.isfinite(hi - lo):
                raise InvalidGridError(f"grid dimension {i} spans [{lo}, {hi}], wider than a float can hold; "
                                       "use bounds within about +-1e307")
            if lo >= hi:
                raise InvalidGridError(
                    f"grid dimension {i} needs lower < upper; got lower={lo}, upper={hi}. "
                    "Swap them or widen the interval."
                )
            if m < 2:
                raise InvalidGridError(
                    f"grid dimension {i} needs at least 2 points; got shape[{i}]={m}. "
                    "Use 2 or more points (odd counts put a point on the interval's centre)."
                )
        for d in self.periodic:
            if not 0 <= d < n:
                raise InvalidGridError(f"periodic dimension {d} is out of range for a {n}-D grid")

    @cached_property
    def ndim(self) -> int:
        """Number of dimensions ``n``."""
        return len(self.shape)

    @cached_property
    def size(self) -> int:
        """Total number of grid points."""
        return math.prod(self.shape)  # a Python int: no int64 overflow for absurd shapes

    @cached_property
    def is_periodic(self) -> tuple[bool, ...]:
        """Per-dimension flag, True where the dimension wraps around."""
        return tuple(i in self.periodic for i in range(self.ndim))

    @cached_property
    def periods(self) -> tuple[float | None, ...]:
        """Per-dimension period ``upper - lower``, or None for non-periodic dimensions."""
        return tuple(
            (hi - lo) if p else None for lo, hi, p in zip(self.lower, self.upper, self.is_periodic, strict=True)
        )

    @cached_property
    def spacing(self) -> tuple[float, ...]:
        """Distance between neighbouring points per dimension."""
        return tuple(
            (hi - lo) / (m if p else m - 1)
            for lo, hi, m, p in zip(self.lower, self.upper, self.shape, self.is_periodic, strict=True)
        )

    @cached_property
    def strides(self) -> tuple[int, ...]:
        """C-order element strides of a value array of shape ``shape`` (last dimension 1)."""
        strides, step = [], 1
        for m in reversed(self.shape):
            strides.append(step)
            step *= m
        return tuple(reversed(strides))

    def kernel_layout(self) -> KernelLayout:
        """``(shape, strides, periodic)`` as the arrays compiled kernels take: int64, int64 and bool, each ``(n,)``."""
        return KernelLayout(
            np.asarray(self.shape, dtype=np.int64),
            np.asarray(self.strides, dtype=np.int64),
            np.asarray(self.is_periodic, dtype=np.bool_),
        )

    @property
    def axes(self) -> tuple[np.ndarray, ...]:
        """Coordinates along each dimension, arrays of shape ``(shape[i],)``."""
        return tuple(
            lo + h * np.arange(m) for lo, h, m in zip(self.lower, self.spacing, self.shape, strict=True)
        )

    def states(self) -> np.ndarray:
        """All grid points in C order, shape ``(size, n)``."""
        mesh = np.meshgrid(*self.axes, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=-1)

    def index_to_state(self, index: np.ndarray) -> np.ndarray:
        """Map integer multi-indices of shape ``(N, n)`` to states of shape ``(N, n)``."""
        index = np.asarray(index)
        self._check_width(index, "index")
        return np.asarray(self.lower) + index * np.asarray(self.spacing)

    def state_to_index(self, states: np.ndarray) -> np.ndarray:
        """Nearest grid multi-index for states of shape ``(N, n)``, wrapped or clipped.

        Returns:
            int64 array of shape ``(N, n)``.
        """
        states = np.asarray(states, dtype=float)
        self._check_width(states, "states")
        frac = (states - np.asarray(self.lower)) / np.asarray(self.spacing)
        index = np.rint(frac).astype(np.int64)
        shape = np.asarray(self.shape)
        periodic = np.asarray(self.is_periodic)
        wrapped = np.mod(index, shape)
        clipped = np.clip(index, 0, shape - 1)
        return np.where(periodic, wrapped, clipped)

    def wrap(self, states: np.ndarray) -> np.ndarray:
        """Wrap periodic coordinates into ``[lower, upper)``; shape ``(N, n)`` kept."""
        states = np.array(states, dtype=float, copy=True)
        for d in self.periodic:
            lo, period = self.lower[d], self.upper[d] - self.lower[d]
            states[..., d] = lo + np.mod(states[..., d] - lo, period)
        return states

    def subgrid(self, dims: tuple[int, ...]) -> Grid:
        """The grid restricted to ``dims`` (used by decomposition)."""
        dims = tuple(dims)
        return Grid(
            lower=tuple(self.lower[d] for d in dims),
            upper=tuple(self.upper[d] for d in dims),
            shape=tuple(self.shape[d] for d in dims),
            periodic=tuple(i for i, d in enumerate(dims) if d in self.periodic),
        )

    def to_dict(self) -> dict:
        """A JSON-ready description; ``Grid(**grid.to_dict()) == grid``."""
        return {
            "lower": list(self.lower),
            "upper": list(self.upper),
            "shape": list(self.shape),
            "periodic": list(self.periodic),
        }

    def _check_width(self, array: np.ndarray, what: str) -> None:
        if array.ndim != 2 or array.shape[1] != self.ndim:
            raise StateShapeError(
                f"{what} must have shape (N, {self.ndim}) for this {self.ndim}-D grid; "
                f"got shape {array.shape}"
            )
