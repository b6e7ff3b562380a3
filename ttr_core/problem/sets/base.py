"""The set interface: a signed distance, membership of a batch and of one state, and the set-type registry."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from ttr_core.errors import ConfigError, StateShapeError
from ttr_core.problem.grid import Grid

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

    def __getstate__(self) -> dict:
        # the membership tests cached by _cached_membership are closures: rebuilt, not pickled
        return {k: v for k, v in self.__dict__.items() if k != "_membership_cache"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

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
