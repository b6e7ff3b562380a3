"""Goal and obstacle sets as (approximate) signed-distance functions.

A set is negative inside, zero on its boundary and positive outside. Periodic
dimensions of the grid wrap: a Box interval ``[5.9, 0.4]`` on an angle of period
``2 pi`` is the short arc through 0, and a Ball measures angular distance the
short way round. Sets combine with :class:`Union`, :class:`Intersection` and
:class:`Complement` (min, max and negation of the distances).

Example:
    >>> import numpy as np
    >>> from ttr_core.grid import Grid
    >>> grid = Grid((-1, -1), (1, 1), (5, 5))
    >>> disk = Ball(center=(0.0, 0.0), radius=0.5)
    >>> disk.contains(np.array([[0.0, 0.2], [0.9, 0.0]]), grid).tolist()
    [True, False]
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ttr_core.errors import ConfigError, StateShapeError
from ttr_core.grid import Grid

_SET_TYPES: dict[str, type[Set]] = {}


def _wrapped_difference(states: np.ndarray, ref: np.ndarray, dims: tuple[int, ...], grid: Grid | None) -> np.ndarray:
    """``states[:, dims] - ref`` with periodic dimensions wrapped into ``[-P/2, P/2)``."""
    diff = (states if dims == tuple(range(states.shape[1])) else states[:, list(dims)]) - ref
    if grid is not None and grid.periodic:
        periods = grid.periods
        for j, d in enumerate(dims):
            period = periods[d]
            if period is not None:
                diff[:, j] = np.mod(diff[:, j] + period / 2, period) - period / 2
    return diff


def _floats(state: Any) -> list[float]:
    """One state ``(n,)`` as Python numbers, read once (the scalar membership tests' input; a list is one already)."""
    if type(state) is list:
        return state
    return state.tolist() if type(state) is np.ndarray else [float(v) for v in state]


def _cached_membership(shape: Set, grid: Grid | None, make: Callable[[tuple | None], Callable]) -> Callable:
    """``make(periods)``: a set's one-state membership test, built once per grid's periods."""
    periods = grid.periods if grid is not None else None
    cache = shape.__dict__.setdefault("_membership_cache", {})
    member = cache.get(periods)
    if member is None:
        member = cache[periods] = make(periods)
    return member


class Set(ABC):
    """A subset of the state space, described by a signed distance."""

    type_name: ClassVar[str]

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        if "type_name" in cls.__dict__:
            _SET_TYPES[cls.type_name] = cls

    @abstractmethod
    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        """Signed distance of states ``(N, n)`` to the set's boundary, shape ``(N,)``.

        ``grid`` supplies the periodic dimensions; without it nothing wraps.
        """

    def contains(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        """Membership of states ``(N, n)``: boolean array of shape ``(N,)``."""
        return self.signed_distance(states, grid) <= 0.0

    def contains_one(self, state: np.ndarray, grid: Grid | None = None) -> bool:
        """Membership of one state ``(n,)`` as a bool: the single-env path. Box and Ball compute it
        in scalar arithmetic (several times faster than a batch of one); others use :meth:`contains`."""
        return bool(self.contains(np.asarray(state, dtype=float)[None], grid)[0])

    def membership(self, grid: Grid | None = None) -> Callable[[np.ndarray], bool]:
        """``state (n,) -> bool``, :meth:`contains_one` with ``grid`` bound: built once for a step loop
        (Box and Ball precompute their terms in Python floats)."""
        return lambda state: self.contains_one(state, grid)

    def on_grid(self, grid: Grid) -> np.ndarray:
        """Membership of every grid point, boolean array of shape ``grid.shape``."""
        return self.contains(grid.states(), grid).reshape(grid.shape)

    @abstractmethod
    def to_dict(self) -> dict:
        """JSON-ready description, inverse of :func:`set_from_dict`."""

    def project(self, dims: tuple[int, ...]) -> Set:
        """This set's projection onto state dimensions ``dims`` (for decomposition)."""
        raise ConfigError(
            f"{type(self).__name__} has no projection onto dimensions {dims}; use Box or Ball goals "
            "(or unions of them) with decomposed models",
            field="goal",
            value=self.to_dict(),
        )

    @staticmethod
    def _states(states: np.ndarray, dims: tuple[int, ...]) -> np.ndarray:
        if not (type(states) is np.ndarray and states.dtype == np.float64):
            states = np.asarray(states, dtype=float)
        if states.ndim != 2 or (dims and states.shape[1] <= max(dims)):
            raise StateShapeError(
                f"states must have shape (N, n) with n > {max(dims) if dims else 0}; got {states.shape}"
            )
        return states


@dataclass(frozen=True)
class Box(Set):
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
class Ball(Set):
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

    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        states = self._states(states, self.dims)
        centre = self.__dict__.get("_centre_array")
        if centre is None:
            centre = self.__dict__.setdefault("_centre_array", np.asarray(self.center))
        diff = _wrapped_difference(states, centre, self.dims, grid)
        return np.sqrt(np.einsum("ij,ij->i", diff, diff)) - self.radius

    def _terms(self, periods: tuple | None) -> tuple:
        """``(dim, centre, period)`` per measured dimension."""
        return tuple((d, self.center[j], periods[d] if periods is not None else None) for j, d in enumerate(self.dims))

    @staticmethod
    def _inside(values: Any, terms: tuple, radius: float) -> Any:
        """The one membership formula, ``sqrt(sum_d (s_d - c_d)^2) - radius <= 0`` (periodic differences
        wrapped): a bool on one state's floats, a boolean array on a batch's columns."""
        total: Any = 0.0
        for d, centre, period in terms:
            diff = values[d] - centre
            if period is not None:
                diff = (diff + period / 2) % period - period / 2
            total = total + diff * diff
        return total**0.5 - radius <= 0.0

    def contains(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        """Membership of states ``(N, n)``, shape ``(N,)``: :meth:`_inside` on the columns."""
        states = self._states(states, self.dims)
        inside = self._inside(states.T, self._terms(grid.periods if grid is not None else None), self.radius)
        return np.broadcast_to(inside, (len(states),)).copy() if np.ndim(inside) == 0 else inside

    def contains_one(self, state: np.ndarray, grid: Grid | None = None) -> bool:
        return _cached_membership(self, grid, self._member)(state)

    def membership(self, grid: Grid | None = None) -> Callable[[np.ndarray], bool]:
        return _cached_membership(self, grid, self._member)

    def _member(self, periods: tuple | None) -> Callable[[np.ndarray], bool]:
        terms, radius, inside = self._terms(periods), self.radius, self._inside

        def member(state: np.ndarray) -> bool:  # _inside on one state's Python floats
            return bool(inside(state.tolist() if type(state) is np.ndarray else _floats(state), terms, radius))

        return member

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


@dataclass(frozen=True)
class _Combination(Set):
    """A set built from ``sets`` by reducing their signed distances."""

    sets: tuple[Set, ...]

    @staticmethod
    @abstractmethod
    def _reduce(distances: np.ndarray) -> np.ndarray:
        """Combine distances of shape ``(len(sets), N)`` into ``(N,)``."""

    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        return self._reduce(np.stack([s.signed_distance(states, grid) for s in self.sets]))

    def project(self, dims: tuple[int, ...]) -> Set:
        return type(self)(tuple(s.project(dims) for s in self.sets))

    def to_dict(self) -> dict:
        return {"type": self.type_name, "sets": [s.to_dict() for s in self.sets]}


@dataclass(frozen=True)
class Union(_Combination):
    """Points in any of ``sets`` (minimum of the distances)."""

    type_name: ClassVar[str] = "union"
    _reduce = staticmethod(lambda distances: distances.min(axis=0))

    def contains_one(self, state: np.ndarray, grid: Grid | None = None) -> bool:
        return any(s.contains_one(state, grid) for s in self.sets)

    def membership(self, grid: Grid | None = None) -> Callable[[np.ndarray], bool]:
        members = tuple(s.membership(grid) for s in self.sets)
        return lambda state: any(member(state) for member in members)


@dataclass(frozen=True)
class Intersection(_Combination):
    """Points in all of ``sets`` (maximum of the distances)."""

    type_name: ClassVar[str] = "intersection"
    _reduce = staticmethod(lambda distances: distances.max(axis=0))

    def contains_one(self, state: np.ndarray, grid: Grid | None = None) -> bool:
        return all(s.contains_one(state, grid) for s in self.sets)

    def membership(self, grid: Grid | None = None) -> Callable[[np.ndarray], bool]:
        members = tuple(s.membership(grid) for s in self.sets)
        return lambda state: all(member(state) for member in members)


@dataclass(frozen=True)
class Complement(Set):
    """Points outside ``set`` (negated distance)."""

    type_name: ClassVar[str] = "complement"
    set: Set

    def signed_distance(self, states: np.ndarray, grid: Grid | None = None) -> np.ndarray:
        return -self.set.signed_distance(states, grid)

    def to_dict(self) -> dict:
        return {"type": "complement", "set": self.set.to_dict()}


def occupancy_boxes(
    map: list[list[Any]], cell_size: float = 1.0, center: tuple[float, float] = (0.0, 0.0),
    dims: tuple[int, int] = (0, 1), inflate: float = 0.0,
) -> Union:
    """The occupied cells of a 2-D occupancy map as a union of boxes (walls of a maze).

    The convention of gymnasium-robotics' mazes: row 0 is the top (largest y), the map is
    centred on ``center``, and a cell holding ``1`` is a wall (any other value, such as
    ``0``, ``"g"`` or ``"r"``, is free).

    Args:
        map: rows of cells, ``H`` lists of ``W`` values.
        cell_size: the side of a cell (gymnasium-robotics' ``maze_size_scaling``).
        center: the map's centre in the plane ``(x, y)``.
        dims: the state axes of ``x`` and ``y``.
        inflate: added to every side of every wall (the robot's radius).

    Example:
        >>> walls = occupancy_boxes([[1, 1], [0, 1]])
        >>> [(b.lower, b.upper) for b in walls.sets]
        [((-1.0, 0.0), (0.0, 1.0)), ((0.0, 0.0), (1.0, 1.0)), ((0.0, -1.0), (1.0, 0.0))]
    """
    height, width = len(map), max(len(row) for row in map)
    boxes = []
    for i, row in enumerate(map):
        for j, cell in enumerate(row):
            if cell == 1 and not isinstance(cell, bool):
                x = center[0] + (j - width / 2) * cell_size
                y = center[1] + (height / 2 - i - 1) * cell_size
                boxes.append(Box(lower=(x - inflate, y - inflate), upper=(x + cell_size + inflate, y + cell_size + inflate),
                                 dims=tuple(dims)))
    if not boxes:
        raise ConfigError("occupancy: the map has no wall (no cell holds 1)", field="map", value=map)
    return Union(tuple(boxes))


def set_from_dict(spec: dict) -> Set:
    """Build a set from its :meth:`Set.to_dict` form (or an ``occupancy`` map, built as a union of boxes).

    Raises:
        ConfigError: on an unknown ``type``.
    """
    kind = spec.get("type")
    if kind == "occupancy":
        return occupancy_boxes(**{k: v for k, v in spec.items() if k != "type"})
    if kind not in _SET_TYPES:
        raise ConfigError(
            f"unknown set type {kind!r}; expected one of {sorted([*_SET_TYPES, 'occupancy'])}", field="type", value=kind
        )
    body = {k: v for k, v in spec.items() if k != "type"}
    if kind in ("union", "intersection"):
        return _SET_TYPES[kind](tuple(set_from_dict(s) for s in body["sets"]))
    if kind == "complement":
        return Complement(set_from_dict(body["set"]))
    return _SET_TYPES[kind](**body)
