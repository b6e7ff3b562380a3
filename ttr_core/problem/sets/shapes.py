"""The two primitive sets, :class:`Box` and :class:`Ball`, each with one membership formula for one state and for a batch."""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets.base import Set, _cached_membership, _floats, _wrapped_difference


class _FormulaSet(Set):
    """A set whose membership is one formula, ``_inside(values, terms)``, written once with Python
    operators so that it runs on one state's floats (the single-env path, a bool) and on a
    batch's columns ``(N,)`` (a boolean array) alike; ``_terms(periods)`` precomputes its
    constants for a grid's periods."""

    dims: tuple[int, ...]

    @abstractmethod
    def _terms(self, periods: tuple | None) -> tuple:
        """The formula's constants for a grid's ``periods`` (None: no grid), in Python floats."""

    @staticmethod
    @abstractmethod
    def _inside(values: Any, terms: tuple) -> Any:
        """Membership of ``values`` (one state's floats, or a batch's columns) given ``terms``."""

    def contains(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        """Membership of states ``(N, n)``, shape ``(N,)``: :meth:`_inside` on the columns."""
        states = self._states(states, self.dims)
        inside = self._inside(states.T, self._terms(grid.periods if grid is not None else None))
        return np.broadcast_to(inside, (len(states),)).copy() if np.ndim(inside) == 0 else inside

    def contains_one(self, state: np.ndarray, grid: Grid | None = None) -> bool:
        return _cached_membership(self, grid, self._member)(state)

    def membership(self, grid: Grid | None = None) -> Callable[[np.ndarray], bool]:
        return _cached_membership(self, grid, self._member)

    def _member(self, periods: tuple | None) -> Callable[[np.ndarray], bool]:
        terms, inside = self._terms(periods), self._inside

        def member(state: np.ndarray) -> bool:  # _inside on one state's Python floats
            return bool(inside(state.tolist() if type(state) is np.ndarray else _floats(state), terms))

        return member


@dataclass(frozen=True)
class Box(_FormulaSet):
    """The axis-aligned box ``lower <= s[dims] <= upper``; other dimensions are free.

    On a periodic dimension ``lower > upper`` means the interval wraps through the
    period's seam.

    Args:
        lower: per-dimension lower bounds, length ``len(dims)``.
        upper: per-dimension upper bounds.
        dims: the state dimensions the box constrains; defaults to ``0..len(lower)-1``.
    """

    type_name: ClassVar[str] = "box"
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    dims: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "lower", tuple(float(v) for v in self.lower))
        object.__setattr__(self, "upper", tuple(float(v) for v in self.upper))
        dims = tuple(int(d) for d in self.dims) or tuple(range(len(self.lower)))
        object.__setattr__(self, "dims", dims)
        if not (len(self.lower) == len(self.upper) == len(dims)):
            raise ConfigError(
                f"Box lower, upper and dims must have equal lengths; got {len(self.lower)}, "
                f"{len(self.upper)} and {len(dims)}",
                field="dims",
                value=list(dims),
            )

    def centre(self, grid: Grid | None = None) -> np.ndarray:
        """The box's centre on ``dims``, ``(len(dims),)``; across the seam of a periodic ``grid``
        dimension where ``lower > upper`` there."""
        return self._centre_half(grid.periods if grid is not None else None)[0].copy()

    def _centre_half(self, periods: tuple | None) -> tuple[np.ndarray, np.ndarray]:
        """The box's centre and half-widths on ``dims``, each ``(len(dims),)``, computed once per
        grid's ``periods`` (None: no grid)."""
        cache = self.__dict__.setdefault("_centre_half_cache", {})
        if periods not in cache:
            lower, upper = np.asarray(self.lower), np.asarray(self.upper)
            half, centre = (upper - lower) / 2, (upper + lower) / 2
            for j, d in enumerate(self.dims):  # a wrapping interval on a periodic dimension
                period = periods[d] if periods is not None else None
                if period is not None and lower[j] > upper[j]:
                    half[j] = (upper[j] + period - lower[j]) / 2
                    centre[j] = lower[j] + half[j]
            cache[periods] = (centre, half)
        return cache[periods]

    def _excess(self, states: np.ndarray, grid: Grid | None) -> np.ndarray:
        """Per constrained dimension, how far each state lies beyond the box's half-width, ``(N, len(dims))``."""
        states = self._states(states, self.dims)
        centre, half = self._centre_half(grid.periods if grid is not None else None)
        return np.abs(_wrapped_difference(states, centre, self.dims, grid)) - half

    def _terms(self, periods: tuple | None) -> tuple:
        """``(dim, centre, half, period)`` per constrained dimension, in Python floats."""
        centre, half = self._centre_half(periods)
        return tuple((d, float(centre[j]), float(half[j]), periods[d] if periods is not None else None)
                     for j, d in enumerate(self.dims))

    @staticmethod
    def _inside(values: Any, terms: tuple) -> Any:
        """The one membership formula, ``|s_d - centre| <= half`` on every constrained dimension (the
        periodic difference wrapped): on one state's Python floats a bool, on a batch's columns
        ``(N,)`` arrays a boolean array, the same arithmetic either way."""
        inside: Any = True
        for d, centre, half, period in terms:
            diff = values[d] - centre
            if period is not None:
                diff = (diff + period / 2) % period - period / 2
            inside = inside & (abs(diff) - half <= 0.0)
        return inside

    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        excess = self._excess(states, grid)
        outside = np.linalg.norm(np.maximum(excess, 0.0), axis=1)
        inside = np.minimum(excess.max(axis=1), 0.0)
        return outside + inside

    def project(self, dims: tuple[int, ...]) -> Set:
        keep = [j for j, d in enumerate(self.dims) if d in dims]
        return Box(
            lower=tuple(self.lower[j] for j in keep),
            upper=tuple(self.upper[j] for j in keep),
            dims=tuple(dims.index(self.dims[j]) for j in keep),
        )

    def to_dict(self) -> dict:
        return {"type": "box", "lower": list(self.lower), "upper": list(self.upper), "dims": list(self.dims)}


@dataclass(frozen=True)
class Ball(_FormulaSet):
    """The Euclidean ball ``|s[dims] - center| <= radius``; a cylinder when ``dims``
    leaves some dimensions free.

    Args:
        center: centre coordinates, length ``len(dims)``.
        radius: positive radius.
        dims: the state dimensions measured; defaults to ``0..len(center)-1``.
    """

    type_name: ClassVar[str] = "ball"
    center: tuple[float, ...]
    radius: float
    dims: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", tuple(float(v) for v in self.center))
        object.__setattr__(self, "radius", float(self.radius))
        dims = tuple(int(d) for d in self.dims) or tuple(range(len(self.center)))
        object.__setattr__(self, "dims", dims)
        if len(dims) != len(self.center):
            raise ConfigError(
                f"Ball center and dims must have equal lengths; got {len(self.center)} and {len(dims)}",
                field="dims",
                value=list(dims),
            )
        if not self.radius > 0:
            raise ConfigError(f"Ball radius must be positive; got {self.radius}", field="radius", value=self.radius)

    def centre(self, grid: Grid | None = None) -> np.ndarray:
        """The ball's centre on ``dims``, ``(len(dims),)``."""
        return np.asarray(self.center, dtype=float)

    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        states = self._states(states, self.dims)
        centre = self.__dict__.get("_centre_array")
        if centre is None:
            centre = self.__dict__.setdefault("_centre_array", np.asarray(self.center))
        diff = _wrapped_difference(states, centre, self.dims, grid)
        return np.sqrt(np.einsum("ij,ij->i", diff, diff)) - self.radius

    def _terms(self, periods: tuple | None) -> tuple:
        """``(radius, (dim, centre, period), ...)``: the radius, then one term per measured dimension."""
        return (self.radius, *((d, self.center[j], periods[d] if periods is not None else None)
                               for j, d in enumerate(self.dims)))

    @staticmethod
    def _inside(values: Any, terms: tuple) -> Any:
        """The one membership formula, ``sqrt(sum_d (s_d - c_d)^2) - radius <= 0`` (periodic differences
        wrapped): a bool on one state's floats, a boolean array on a batch's columns."""
        radius, *dimensions = terms
        total: Any = 0.0
        for d, centre, period in dimensions:
            diff = values[d] - centre
            if period is not None:
                diff = (diff + period / 2) % period - period / 2
            total = total + diff * diff
        return total**0.5 - radius <= 0.0

    def project(self, dims: tuple[int, ...]) -> Set:
        if not set(self.dims) <= set(dims):
            raise ConfigError(
                f"a Ball over dimensions {self.dims} has no exact projection onto {dims}; "
                "use a Box goal for decomposed models",
                field="goal",
                value=self.to_dict(),
            )
        return Ball(self.center, self.radius, tuple(dims.index(d) for d in self.dims))

    def to_dict(self) -> dict:
        return {"type": "ball", "center": list(self.center), "radius": self.radius, "dims": list(self.dims)}
