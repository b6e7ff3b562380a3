"""Goal and collision flags of an env step: an :class:`EventSpec` evaluated for one env or a batch.

Sources: an ``info`` key, the step's ``terminated`` flag, ``none``, a ``callable``, or
membership of the state in the TTR's goal set (``ttr_goal``) or its obstacles
(``obstacles``). :meth:`EventDetector.single` picks the one-env function once per config.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.config import EventSpec
from ttr_adapters.extract import import_callable
from ttr_core.errors import ConfigError, ConfigWarning


class EventDetector:
    """Evaluates a goal or collision :class:`EventSpec` to booleans.

    An ``info`` key is watched: if it has not appeared in ``info`` by the end of the first
    episode (:meth:`episode_ended`), the detector warns naming the key and the keys that
    were there (``strict``: raises), since a misspelt key would silently never fire.
    """

    def __init__(self, spec: EventSpec, region: Any = None, grid: Any = None, field: str = "goal_detection",
                 strict: bool = False) -> None:
        self.spec, self.region, self.grid, self.field, self.strict = spec, region, grid, field, strict
        self.watching = spec.source == "info"
        self._keys_seen: set[str] = set()
        self._fn = import_callable(spec.fn, f"{field}.fn") if spec.source == "callable" else None
        if spec.source in ("ttr_goal", "obstacles") and region is None:
            raise ConfigError(
                f"{field}.source={spec.source!r} but the config defines no such set",
                field=f"{field}.source",
                value=spec.source,
            )

    def single(self) -> Callable[[Any, Any, dict, np.ndarray, bool], bool]:
        """``(env, obs, info, state, terminated) -> flag`` for one env, picked once for the source.

        The same flag as :meth:`one` with ``other=False`` (the wrappers only ask for the goal
        when there was no collision).
        """
        src = self.spec.source
        if src == "info":
            key = self.spec.key

            def from_info(env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool) -> bool:
                if self.watching:
                    self.watch(info)
                return bool(info.get(key, False))

            return from_info
        if src == "terminated":
            return lambda env, obs, info, state, terminated: bool(terminated)
        if src == "none":
            return lambda env, obs, info, state, terminated: False
        if src in ("ttr_goal", "obstacles"):
            grid = self.grid
            member = self.region.membership(grid)
            if not grid.periodic:  # wrapping changes nothing: skip its copy
                return lambda env, obs, info, state, terminated: member(state)
            # Grid.wrap in Python floats: float % is numpy's mod (floor semantics, the same bits)
            wraps = [(d, grid.lower[d], grid.upper[d] - grid.lower[d]) for d in grid.periodic]

            def in_region(env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool) -> bool:
                values = state.tolist()
                for d, lo, period in wraps:
                    values[d] = lo + (values[d] - lo) % period
                return member(values)

            return in_region
        return lambda env, obs, info, state, terminated: self.one(env, obs, info, state, terminated)

    def one(self, env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool, other: bool = False) -> bool:
        """The flag of one env's step, state ``(n,)``: the single-env fast path of :meth:`__call__`."""
        src = self.spec.source
        if src == "info":
            if self.watching:
                self.watch(info)
            return bool(info.get(self.spec.key, False))
        if src == "terminated":
            return bool(terminated) and not other
        if src == "none":
            return False
        if src in ("ttr_goal", "obstacles"):
            return self.region.contains_one(self.grid.wrap(state), self.grid)
        return bool(self(env, obs, info, state[None], np.array([terminated]), np.array([other]))[0])

    def __call__(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray, other: np.ndarray | None = None) -> np.ndarray:
        """Flags of shape ``(N,)`` for states ``(N, n)``."""
        n = states.shape[0]
        src = self.spec.source
        if src in ("ttr_goal", "obstacles"):
            return self.region.contains(self.grid.wrap(states), self.grid)
        if src == "info":
            if self.watching:
                self.watch(info)
            value = info.get(self.spec.key, False)
            return np.broadcast_to(np.asarray(value, dtype=bool), (n,)).copy()
        if src == "terminated":
            flags = np.asarray(terminated, dtype=bool).reshape(n)
            return flags & ~other if other is not None else flags
        if src == "callable":
            return np.broadcast_to(np.asarray(self._fn(env, obs, info), dtype=bool), (n,)).copy()
        return np.zeros(n, dtype=bool)

    def watch(self, info: dict) -> None:
        """Note whether the watched key is in ``info`` (one step of one env)."""
        if self.spec.key in info:
            self.watching = False
        else:
            self._keys_seen.update(info)

    def episode_ended(self) -> None:
        """Called when the first episode ends: a watched key that never appeared is reported."""
        if not self.watching:
            return
        self.watching = False
        message = (f"{self.field}.key {self.spec.key!r} did not appear in info during the first episode; the keys "
                   f"were {sorted(self._keys_seen)}. The event is never detected: fix {self.field}.key")
        if self.strict:
            raise ConfigError(message + " (strict: true)", field=f"{self.field}.key", value=self.spec.key)
        warnings.warn(message + " (set strict: true to make this an error)", ConfigWarning, stacklevel=4)
