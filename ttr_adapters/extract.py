"""Read the low-dimensional state and the goal/collision flags out of an env step."""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.config import EventSpec, StateSpec
from ttr_core.errors import ConfigError, ConfigWarning, StateShapeError


def import_callable(ref: str, field: str) -> Callable:
    """Resolve ``"module:function"``."""
    module, _, name = ref.partition(":")
    if not name:
        raise ConfigError(f"{field} must look like 'module:function'; got {ref!r}", field=field, value=ref)
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"{field}: cannot import {ref!r}: {exc}", field=field, value=ref) from exc


def _follow(target: Any, path: list[str]) -> Any:
    """``target.a.b`` for ``path = ["a", "b"]``, calling the result if it is callable."""
    for part in path:
        target = getattr(target, part)
    return target() if callable(target) else target


class StateExtractor:
    """Turns ``(env, obs, info)`` into s~ of shape ``(n,)`` (or ``(N, n)`` when batched)."""

    def __init__(self, spec: StateSpec, state_dim: int) -> None:
        self.spec, self.state_dim = spec, state_dim
        self._index: Any = None
        if spec.indices is not None:
            indices = list(spec.indices)
            contiguous = indices == list(range(indices[0], indices[0] + len(indices))) and indices[0] >= 0
            # a contiguous run is a slice: a view, several times cheaper than fancy indexing
            self._index = slice(indices[0], indices[0] + len(indices)) if contiguous else np.asarray(indices)
        elif spec.slice is not None:
            parts = [int(p) if p.strip() else None for p in spec.slice.split(":")]
            self._index = slice(*parts)
        self._fn = import_callable(spec.fn, "state.fn") if spec.source == "callable" else None

    def __call__(self, env: Any, obs: Any, info: dict, batched: bool = False) -> np.ndarray:
        spec = self.spec
        if spec.source == "obs":
            value = obs[spec.key] if spec.key is not None else obs
            if self._index is not None:
                value = np.asarray(value)[..., self._index]
            value = np.asarray(value, dtype=float)
        elif spec.source == "info":
            if spec.key not in info:
                raise StateShapeError(f"state.key {spec.key!r} is not in info (keys: {sorted(info)})")
            value = np.asarray(info[spec.key], dtype=float)
        elif spec.source == "attr":
            first, *rest = spec.path.split(".")
            if batched and hasattr(env, "get_attr"):  # a vector env: each sub-env's attribute
                value = np.stack([_follow(v, rest) for v in env.get_attr(first)]).astype(float)
            else:
                value = np.asarray(_follow(getattr(env.unwrapped, first), rest), dtype=float)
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


def check_observation_indices(spec: StateSpec, space: Any) -> None:
    """Check ``state.indices`` / ``state.key`` against the env's observation space, when the env is wrapped.

    Raises:
        ConfigError: naming the field, the bad index or key and the observation's shape or keys.
    """
    if spec.source != "obs" or space is None:
        return
    if spec.key is not None:
        spaces = getattr(space, "spaces", None)
        if isinstance(spaces, dict):
            if spec.key not in spaces:
                raise ConfigError(f"state.key: {spec.key!r} is not a key of the observation (keys: {sorted(spaces)})",
                                  field="state.key", value=spec.key)
            space = spaces[spec.key]
    shape = getattr(space, "shape", None)
    if spec.indices is None or not shape:
        return
    width = shape[-1]
    bad = [i for i in spec.indices if not -width <= i < width]
    if bad:
        raise ConfigError(f"state.indices: index {bad[0]} is beyond the observation of shape {tuple(shape)} "
                          f"(valid: 0 to {width - 1})", field="state.indices", value=list(spec.indices))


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
