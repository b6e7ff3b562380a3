"""Goal and collision flags of an env step: an :class:`EventSpec` evaluated for one env or a batch.

Sources: an ``info`` key, the step's ``terminated`` flag, ``none``, a ``callable``, or
membership of the state in the TTR's goal set (``ttr_goal``) or its obstacles
(``obstacles``). Each source is one small class with a one-env path (``one``) and a batch
path (``batch``, ``batch_infos`` for SB3's one info dict per env, ``batch_tensors`` for rsl-rl's
tensors, and ``kernel_mode`` for its compiled step); :class:`EventDetector`
picks the class once, from :data:`SOURCES`, and every wrapper (single, vector, SB3, rsl-rl,
PettingZoo) asks it.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.config import EventSpec
from ttr_adapters.extract import import_callable
from ttr_core.errors import ConfigError, ConfigWarning

OneFlag = Callable[[Any, Any, dict, np.ndarray, bool], bool]
"""``(env, obs, info, state (n,), terminated) -> flag`` for one env."""


class _Never:
    """``source: none``: the event never happens.

    The base of every source: ``one`` is a closure built by ``_build`` (a closure is cheaper to
    call per step than a method's attribute lookups), rebuilt after unpickling.
    """

    excludes_other = False
    kernel_mode: str | None = "none"
    """How the compiled rsl-rl step reads the flag (``ttr_plugins.transforms.fused``): ``"none"``,
    ``"terminated"``, ``"array"`` (an extras tensor), or None where it cannot."""

    def __init__(self, detector: EventDetector) -> None:
        self._field = detector.field
        self._build()

    def _build(self) -> None:
        self.one: OneFlag = lambda env, obs, info, state, terminated: False

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k != "one"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._build()

    def batch(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray) -> np.ndarray:
        return np.zeros(states.shape[0], dtype=bool)

    def batch_infos(self, obs: Any, infos: list[dict], states: np.ndarray, terminated: np.ndarray,
                    columns: dict | None) -> np.ndarray:
        """Flags ``(N,)`` where the step's info is one dict per env (SB3's VecEnv), ``columns`` the
        vector env's own arrays where it has them; sources that read no info ignore both."""
        return self.batch(None, obs, {}, states, terminated)

    def batch_tensors(self, extras: dict, states: Any, terminated: Any) -> Any:
        """Flags ``(N,)`` of a tensor env's step (rsl-rl): ``extras`` a dict of tensors, ``terminated`` a
        bool tensor; the flags on the states' device."""
        return terminated.new_zeros(states.shape[0], dtype=terminated.dtype)


class _Terminated(_Never):
    """``source: terminated``: the step's own flag, except where the other event explains it."""

    excludes_other = True
    kernel_mode = "terminated"

    def _build(self) -> None:
        self.one = lambda env, obs, info, state, terminated: bool(terminated)

    def batch_tensors(self, extras: dict, states: Any, terminated: Any) -> Any:
        return terminated

    def batch(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray) -> np.ndarray:
        return np.array(terminated, dtype=bool).reshape(states.shape[0])  # a copy: the caller may change it


class _InfoKey(_Never):
    """``source: info``: ``info[key]``, the key watched until it first appears."""

    kernel_mode = "array"

    def __init__(self, detector: EventDetector) -> None:
        self._key, self._detector, self._field = detector.spec.key, detector, detector.field
        self._build()

    def _build(self) -> None:
        key, detector = self._key, self._detector

        def one(env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool) -> bool:
            if detector.watching:
                detector.watch(info)
            return bool(info.get(key, False))

        self.one = one

    def batch(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray) -> np.ndarray:
        if self._detector.watching:
            self._detector.watch(info)
        return np.broadcast_to(np.asarray(info.get(self._key, False), dtype=bool), (states.shape[0],)).copy()

    def batch_infos(self, obs: Any, infos: list[dict], states: np.ndarray, terminated: np.ndarray,
                    columns: dict | None) -> np.ndarray:
        if self._detector.watching:
            for info in infos:
                self._detector.watch(info)
        if columns is not None and self._key in columns:  # the vector env's array: no per-env loop
            column = np.asarray(columns[self._key])
            if column.shape == (len(infos),):
                return column.astype(bool)
        return np.fromiter((bool(info.get(self._key, False)) for info in infos), dtype=bool, count=len(infos))

    def batch_tensors(self, extras: dict, states: Any, terminated: Any) -> Any:
        if self._key not in extras.keys():  # a tensor env's extras hold every key at every step: a miss is a typo
            keys = sorted(map(str, extras.keys()))
            raise ConfigError(f"{self._field}.key {self._key!r} is not in the env's extras (keys: {keys})",
                              field=f"{self._field}.key", value=self._key)
        return extras[self._key].reshape(states.shape[0]).bool()


class _Callable(_Never):
    """``source: callable``: ``fn(env, obs, info)``, a flag or one per env."""

    kernel_mode = None

    def __init__(self, detector: EventDetector) -> None:
        self._fn = import_callable(detector.spec.fn, f"{detector.field}.fn")
        self._field = detector.field
        self._build()

    def _build(self) -> None:
        self.one = lambda env, obs, info, state, terminated: bool(self.batch(env, obs, info, state[None], None)[0])

    def batch(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray) -> np.ndarray:
        return np.broadcast_to(np.asarray(self._fn(env, obs, info), dtype=bool), (states.shape[0],)).copy()

    def batch_infos(self, obs: Any, infos: list[dict], states: np.ndarray, terminated: np.ndarray,
                    columns: dict | None) -> np.ndarray:
        raise self._unsupported("an SB3 VecEnv")

    def batch_tensors(self, extras: dict, states: Any, terminated: Any) -> Any:
        raise self._unsupported("an rsl-rl VecEnv")

    def _unsupported(self, where: str) -> ConfigError:
        return ConfigError(f"{self._field}.source='callable' is not supported on {where} (it has no env to call it "
                           "with); use an info key, terminated, ttr_goal or obstacles", field=f"{self._field}.source",
                           value="callable")


class _InRegion(_Never):
    """``source: ttr_goal`` or ``obstacles``: the state's membership of the TTR's set."""

    kernel_mode = None

    def __init__(self, detector: EventDetector) -> None:
        if detector.region is None:
            source = detector.spec.source
            raise ConfigError(f"{detector.field}.source={source!r} but the config defines no such set",
                              field=f"{detector.field}.source", value=source)
        self._region, self._grid = detector.region, detector.grid
        self._build()

    def _build(self) -> None:
        grid = self._grid
        member = self._region.membership(grid)
        if not grid.periodic:  # wrapping changes nothing: skip its copy
            self.one = lambda env, obs, info, state, terminated: member(state)
            return
        # Grid.wrap in Python floats: float % is numpy's mod (floor semantics, the same bits)
        wraps = [(d, grid.lower[d], grid.upper[d] - grid.lower[d]) for d in grid.periodic]

        def in_region(env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool) -> bool:
            values = state.tolist()
            for d, lo, period in wraps:
                values[d] = lo + (values[d] - lo) % period
            return member(values)

        self.one = in_region

    def batch(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray) -> np.ndarray:
        return self._region.contains(self._grid.wrap(states), self._grid)

    def batch_tensors(self, extras: dict, states: Any, terminated: Any) -> Any:
        host = states.detach().cpu().numpy() if hasattr(states, "detach") else np.asarray(states, dtype=float)
        flags = self.batch(None, None, {}, host, None)
        return terminated.new_tensor(flags) if hasattr(terminated, "new_tensor") else flags


#: The class behind each ``EventSpec.source``.
SOURCES: dict[str, type[_Never]] = {"none": _Never, "terminated": _Terminated, "info": _InfoKey,
                                    "callable": _Callable, "ttr_goal": _InRegion, "obstacles": _InRegion}


class EventDetector:
    """Evaluates a goal or collision :class:`EventSpec` to booleans.

    An ``info`` key is watched: if it has not appeared in ``info`` by the end of the first
    episode (:meth:`episode_ended`), the detector warns naming the key and the keys that
    were there (``strict``: raises), since a misspelt key would silently never fire.

    ``other`` (the other event's flags, the collision for the goal) matters to the
    ``terminated`` source alone: a step that ended in a collision did not reach the goal.
    """

    def __init__(self, spec: EventSpec, region: Any = None, grid: Any = None, field: str = "goal_detection",
                 strict: bool = False) -> None:
        self.spec, self.region, self.grid, self.field, self.strict = spec, region, grid, field, strict
        self.watching = spec.source == "info"
        self._keys_seen: set[str] = set()
        self._source = SOURCES[spec.source](self)
        self.kernel_mode: str | None = self._source.kernel_mode
        """How a compiled step reads this flag (``"none"``, ``"terminated"``, ``"array"``), or None."""
        self.tests_own_set = (field, spec.source) in (("goal_detection", "ttr_goal"), ("collision_detection", "obstacles"))
        """True where the flag is the reward function's own set test (it tests it itself, per goal)."""

    def single(self) -> OneFlag:
        """``(env, obs, info, state, terminated) -> flag`` for one env: :meth:`one` with ``other=False``
        (the wrappers only ask for the goal when there was no collision)."""
        return self._source.one

    def one(self, env: Any, obs: Any, info: dict, state: np.ndarray, terminated: bool, other: bool = False) -> bool:
        """The flag of one env's step, state ``(n,)``."""
        if other and self._source.excludes_other:
            return False
        return self._source.one(env, obs, info, state, terminated)

    def __call__(self, env: Any, obs: Any, info: dict, states: np.ndarray, terminated: np.ndarray,
                 other: np.ndarray | None = None) -> np.ndarray:
        """Flags of shape ``(N,)`` for states ``(N, n)``."""
        flags = self._source.batch(env, obs, info, states, terminated)
        return flags & ~other if other is not None and self._source.excludes_other else flags

    def from_infos(self, obs: Any, infos: list[dict], states: np.ndarray, terminated: np.ndarray,
                   other: np.ndarray | None = None, columns: dict | None = None) -> np.ndarray:
        """Flags ``(N,)`` for states ``(N, n)`` where the info is one dict per env (SB3's VecEnv).

        ``columns``: the vector env's info arrays (``VectorEnvToSB3.vector_info``), read whole
        where they hold the key.
        """
        flags = self._source.batch_infos(obs, infos, states, terminated, columns)
        return flags & ~other if other is not None and self._source.excludes_other else flags

    def from_tensors(self, extras: dict, states: Any, terminated: Any, other: Any = None) -> Any:
        """Flags ``(N,)`` of a tensor env's step (rsl-rl), on the states' device: ``extras`` a dict of
        tensors, ``terminated`` and ``other`` bool tensors.

        Raises:
            ConfigError: an ``info`` key that is not in ``extras``, or a ``callable`` source.
        """
        flags = self._source.batch_tensors(extras, states, terminated)
        return flags & ~other if other is not None and self._source.excludes_other else flags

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
