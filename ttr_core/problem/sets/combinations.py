"""Sets built from sets: :class:`Union`, :class:`Intersection` (min and max of the distances) and :class:`Complement`."""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.grid import Grid
from ttr_core.problem.sets.base import Set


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
