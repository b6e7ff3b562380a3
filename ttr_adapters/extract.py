"""Read the low-dimensional state and the goal/collision flags out of an env step."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.config import EventSpec, StateSpec
from ttr_core.errors import ConfigError, StateShapeError


def import_callable(ref: str, field: str) -> Callable:
    """Resolve ``"module:function"``."""
    module, _, name = ref.partition(":")
    if not name:
        raise ConfigError(f"{field} must look like 'module:function'; got {ref!r}", field=field, value=ref)
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"{field}: cannot import {ref!r}: {exc}", field=field, value=ref) from exc


class StateExtractor:
    """Turns ``(env, obs, info)`` into s~ of shape ``(n,)`` (or ``(N, n)`` when batched)."""

    def __init__(self, spec: StateSpec, state_dim: int) -> None:
        self.spec, self.state_dim = spec, state_dim
        self._index: Any = None
        if spec.indices is not None:
            self._index = list(spec.indices)
        elif spec.slice is not None:
            parts = [int(p) if p.strip() else None for p in spec.slice.split(":")]
            self._index = slice(*parts)
        self._fn = import_callable(spec.fn, "state.fn") if spec.source == "callable" else None

    def __call__(self, env: Any, obs: Any, info: dict, batched: bool = False) -> np.ndarray:
        spec = self.spec
        if spec.source == "obs":
            value = obs[spec.key] if spec.key is not None else obs
            value = np.asarray(value, dtype=float)
            if self._index is not None:
                value = value[..., self._index]
        elif spec.source == "info":
            if spec.key not in info:
                raise StateShapeError(f"state.key {spec.key!r} is not in info (keys: {sorted(info)})")
            value = np.asarray(info[spec.key], dtype=float)
        elif spec.source == "attr":
            target = env.unwrapped
            for part in spec.path.split("."):
                target = getattr(target, part)
            value = np.asarray(target() if callable(target) else target, dtype=float)
        else:
            value = np.asarray(self._fn(env, obs, info), dtype=float)
        width = value.shape[-1] if value.ndim else 0
        if width != self.state_dim or value.ndim != (2 if batched else 1):
            raise StateShapeError(
                f"the state extracted by {spec.model_dump(exclude_none=True)} has shape {value.shape}; "
                f"the TTR model needs {'(N, ' if batched else '('}{self.state_dim}{')' if not batched else ')'}. "
                "Fix state.indices / state.slice."
            )
        return value


class EventDetector:
    """Evaluates a goal or collision :class:`EventSpec` to booleans."""

    def __init__(self, spec: EventSpec, region: Any = None, grid: Any = None, field: str = "goal_detection") -> None:
        self.spec, self.region, self.grid = spec, region, grid
        self._fn = import_callable(spec.fn, f"{field}.fn") if spec.source == "callable" else None
        if spec.source in ("ttr_goal", "obstacles") and region is None:
            raise ConfigError(
                f"{field}.source={spec.source!r} but the config defines no such set",
                field=f"{field}.source",
                value=spec.source,
            )

    def one(self, env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool, other: bool = False) -> bool:
        """The flag of one env's step, state ``(n,)``: the single-env fast path of :meth:`__call__`."""
        src = self.spec.source
        if src == "info":
            return bool(info.get(self.spec.key, False))
        if src == "terminated":
            return bool(terminated) and not other
        if src == "none":
            return False
        return bool(self(env, obs, info, state[None], np.array([terminated]), np.array([other]))[0])

    def __call__(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray, other: np.ndarray | None = None) -> np.ndarray:
        """Flags of shape ``(N,)`` for states ``(N, n)``."""
        n = states.shape[0]
        src = self.spec.source
        if src in ("ttr_goal", "obstacles"):
            return self.region.contains(self.grid.wrap(states), self.grid)
        if src == "info":
            value = info.get(self.spec.key, False)
            return np.broadcast_to(np.asarray(value, dtype=bool), (n,)).copy()
        if src == "terminated":
            flags = np.asarray(terminated, dtype=bool).reshape(n)
            return flags & ~other if other is not None else flags
        if src == "callable":
            return np.broadcast_to(np.asarray(self._fn(env, obs, info), dtype=bool), (n,)).copy()
        return np.zeros(n, dtype=bool)
