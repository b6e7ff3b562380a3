"""Where s~ comes from: one class per ``StateSpec.source``, each with the general read and the one-env reader.

:class:`~ttr_adapters.extract.StateExtractor` picks the class once, from :data:`SOURCES`,
and every wrapper reads the state through it: ``read`` for one env or a batch (numpy, with
the shape checked by the extractor), ``reader`` for the single-env wrapper's step (a closure
picked once, which falls back to the general read for anything unusual, so the clear error
is raised there), and ``read_tensors`` for a tensor env (rsl-rl), on the tensors' device.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.expressions import names_in, obs_positions
from ttr_adapters.step_scope import step_scope
from ttr_core.errors import ConfigError, StateShapeError

Reader = Callable[[Any, Any, dict], np.ndarray]
"""``(env, obs, info) -> s~ (n,)``, a new C-contiguous float64 array."""
F64 = np.float64


def _follow(target: Any, path: list[str]) -> Any:
    """``target.a.b`` for ``path = ["a", "b"]``, calling the result if it is callable."""
    for part in path:
        target = getattr(target, part)
    return target() if callable(target) else target


class _Source:
    """The state read from the observation (``source: obs``): ``obs[key][..., columns]``."""

    def __init__(self, extractor: Any) -> None:
        self.x = extractor
        self.spec = extractor.spec

    def read(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        value = obs[self.spec.key] if self.spec.key is not None else obs
        if self.x._index is not None:
            value = np.asarray(value)[..., self.x._index]
        return np.array(value, dtype=float)  # a copy, not a view of a buffer the env may reuse

    def reader(self, observation_space: Any, fallback: Reader) -> Reader:
        return _obs_reader(self.spec.key, self.x._index, observation_space, self.x.state_dim, fallback)

    def read_tensors(self, obs: Any, extras: dict, group: str | None) -> Any:
        value, index = obs[group], self.x._index
        if isinstance(index, np.ndarray):  # scattered columns: a torch index on the tensors' device, made once
            cached = self.__dict__.get("_tensor_index")
            if cached is None or cached.device != value.device:
                import torch

                cached = self.__dict__["_tensor_index"] = torch.as_tensor(index, dtype=torch.long, device=value.device)
            index = cached
        return value if index is None else value[..., index]


def _obs_reader(key: str | None, index: Any, observation_space: Any, n: int, fallback: Reader) -> Reader:
    spaces = getattr(observation_space, "spaces", None)
    space = observation_space if key is None else spaces.get(key) if isinstance(spaces, dict) else None
    width = getattr(space, "shape", None)
    if isinstance(index, slice) and width is not None and len(width) == 1 and index.indices(width[0]) == (0, width[0], 1):
        index = None  # the whole observation: no view to make

    def read_whole_obs(env: Any, obs: Any, info: dict) -> np.ndarray:
        if type(obs) is np.ndarray and obs.ndim == 1:
            state = obs.astype(F64)  # astype copies, and is cheaper than np.array(obs, dtype=...)
            if len(state) == n:
                return state
        return fallback(env, obs, info)

    def read_obs(env: Any, obs: Any, info: dict) -> np.ndarray:
        value = obs if key is None else obs[key]
        if type(value) is np.ndarray and value.ndim == 1:
            state = (value if index is None else value[index]).astype(F64)
            if len(state) == n:
                return state
        return fallback(env, obs, info)

    return read_whole_obs if key is None and index is None else read_obs


class _Info(_Source):
    """``source: info``: ``info[key]`` (rsl-rl: ``extras[key]``)."""

    def read(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        if self.spec.key not in info:
            raise StateShapeError(f"state.key {self.spec.key!r} is not in info (keys: {sorted(info)})")
        return np.asarray(info[self.spec.key], dtype=float)

    def reader(self, observation_space: Any, fallback: Reader) -> Reader:
        key, shape = self.spec.key, (self.x.state_dim,)

        def read_info(env: Any, obs: Any, info: dict) -> np.ndarray:
            value = info.get(key)
            state = np.array(value, dtype=F64) if value is not None else None
            return state if state is not None and state.shape == shape else fallback(env, obs, info)

        return read_info

    def read_tensors(self, obs: Any, extras: dict, group: str | None) -> Any:
        if self.spec.key not in extras:
            raise ConfigError(f"state.key {self.spec.key!r} is not in the env's extras (keys: {sorted(extras)})",
                              field="state.key", value=self.spec.key)
        return extras[self.spec.key].reshape(-1, self.x.state_dim)


class _Attr(_Source):
    """``source: attr``: an attribute path of ``env.unwrapped`` (of each sub-env of a vector env)."""

    def read(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        first, *rest = self.spec.path.split(".")
        if batched and hasattr(env, "get_attr"):  # a vector env: each sub-env's attribute
            return np.stack([_follow(v, rest) for v in env.get_attr(first)]).astype(float)
        return np.asarray(_follow(getattr(env.unwrapped, first), rest), dtype=float)

    def reader(self, observation_space: Any, fallback: Reader) -> Reader:
        first, *rest = self.spec.path.split(".")
        shape = (self.x.state_dim,)
        base: list = [None, None]  # the env last seen and its unwrapped env

        def read_attr(env: Any, obs: Any, info: dict) -> np.ndarray:
            if base[0] is not env:
                base[:] = env, env.unwrapped
            state = np.array(_follow(getattr(base[1], first), rest), dtype=F64)
            return state if state.shape == shape else fallback(env, obs, info)

        return read_attr

    def read_tensors(self, obs: Any, extras: dict, group: str | None) -> Any:
        raise ConfigError(f"state.source={self.spec.source!r} cannot be read from an rsl-rl VecEnv; use 'obs' (an "
                          "observation group: state.key) or 'info' (an extras key, such as terminal_state)",
                          field="state.source", value=self.spec.source)


class _Callable(_Attr):
    """``source: callable``: ``fn(env, obs, info)``."""

    def read(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        return np.asarray(self.x._fn(env, obs, info), dtype=float)

    def reader(self, observation_space: Any, fallback: Reader) -> Reader:
        fn, shape = self.x._fn, (self.x.state_dim,)

        def read_callable(env: Any, obs: Any, info: dict) -> np.ndarray:
            state = np.array(fn(env, obs, info), dtype=F64)
            return state if state.shape == shape else fallback(env, obs, info)

        return read_callable


class _Expression(_Attr):
    """``source: expression``: each component an expression of the step (:mod:`ttr_adapters.expressions`)."""

    def read(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        return self.x._components_of(env, obs, info, batched, scope)

    def reader(self, observation_space: Any, fallback: Reader) -> Reader:
        spec, shape = self.spec, (self.x.state_dim,)
        positions = obs_positions(spec.components or []) if not spec.define else None
        if positions is not None:  # components all obs[i]: the same as state.indices
            return _obs_reader(None, np.asarray(positions), observation_space, self.x.state_dim, fallback)
        define, components = self.x._define, self.x._components
        texts = [*spec.define.values(), *(spec.components or [])]
        only_obs = set().union(*(names_in(t, "state") for t in texts)) <= {"obs", *spec.define}

        def read_expression(env: Any, obs: Any, info: dict) -> np.ndarray:
            if only_obs and type(obs) is np.ndarray:  # the scope the expressions read, and no more
                scope = {"obs": obs if obs.dtype == F64 else obs.astype(F64)}
            else:
                scope = step_scope(env, obs, info, False)
            try:
                for name, fn in define:
                    scope[name] = fn(scope)
                state = np.array([fn(scope) for fn in components], dtype=F64)
            except Exception:  # noqa: BLE001 - the long way names the component and the cause
                state = None
            return state if state is not None and state.shape == shape else fallback(env, obs, info)

        return read_expression


#: The class behind each ``StateSpec.source``.
SOURCES: dict[str, type[_Source]] = {"obs": _Source, "info": _Info, "attr": _Attr, "callable": _Callable,
                                     "expression": _Expression}
