"""Read the low-dimensional state s~ (and its goal) out of an env step: the one state reader of every wrapper.

Where the state comes from is one class per source (:mod:`ttr_adapters.state_sources`); the flags
are in :mod:`ttr_adapters.events`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.config import GoalConditionSpec, StateSpec
from ttr_adapters.expressions import compile_expression
from ttr_adapters.goals import to_goal_frame
from ttr_adapters.state_sources import SOURCES
from ttr_adapters.step_scope import step_scope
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


def state_columns(spec: StateSpec) -> slice | list[int] | None:
    """The observation columns of ``state.indices`` / ``state.slice``: a slice where they are a
    contiguous run (a view, several times cheaper than fancy indexing), else the list of indices;
    None for the whole observation. Every adapter reads the state's columns through this."""
    if spec.indices is not None:
        indices = list(spec.indices)
        if indices == list(range(indices[0], indices[0] + len(indices))) and indices[0] >= 0:
            return slice(indices[0], indices[0] + len(indices))
        return indices
    if spec.slice is not None:
        return slice(*[int(p) if p.strip() else None for p in spec.slice.split(":")])
    return None


class StateExtractor:
    """Turns ``(env, obs, info)`` into s~ of shape ``(n,)`` (or ``(N, n)`` when batched).

    With a ``goal_conditioned`` section the goal ``g`` ``(k,)`` is read too: the state is
    returned in the goal's frame (``goal_frame``) or with the goal appended, ``(n + k,)``
    (``per_goal``), see :mod:`ttr_adapters.goals`.
    """

    def __init__(self, spec: StateSpec, state_dim: int, goal: GoalConditionSpec | None = None) -> None:
        self.spec, self.state_dim, self.goal = spec, state_dim, goal
        self._define = [(name, compile_expression(text, f"state.define.{name}")) for name, text in spec.define.items()]
        self._components = [compile_expression(text, f"state.components[{i}]")
                            for i, text in enumerate(spec.components or [])]
        self._goal = [compile_expression(text, f"goal_conditioned.goal[{i}]") for i, text in enumerate(goal.goal)] \
            if goal is not None else []
        columns = state_columns(spec)
        self._index: Any = np.asarray(columns) if isinstance(columns, list) else columns
        self._fn = import_callable(spec.fn, "state.fn") if spec.source == "callable" else None
        self._plain_obs = spec.source == "obs" and goal is None  # the single-env fast path applies
        self._source = SOURCES[spec.source](self)

    def __call__(self, env: Any, obs: Any, info: dict, batched: bool = False) -> np.ndarray:
        if self._plain_obs and not batched:
            # the single-env fast path of `state`: one array, its index, float64; anything else goes the long way
            value = obs if self.spec.key is None else obs[self.spec.key]
            if type(value) is np.ndarray and value.ndim == 1:
                # a copy: an env that reuses its observation buffer must not change the previous state
                value = np.array(value if self._index is None else value[self._index], dtype=np.float64)
                if value.shape[0] == self.state_dim:
                    return value
        if self.goal is None:
            return self.state(env, obs, info, batched)
        scope = self._scope(env, obs, info, batched)
        state = self.state(env, obs, info, batched, scope)
        goal = _stack([_evaluate(fn, scope, f"goal_conditioned.goal[{i}]", self.goal.goal[i])
                       for i, fn in enumerate(self._goal)], batched, "goal_conditioned.goal")
        if self.goal.mode == "goal_frame":
            return to_goal_frame(state, goal, self.goal)
        return np.concatenate([state, np.broadcast_to(goal, state.shape[:-1] + goal.shape[-1:])], axis=-1)

    def reader(self, observation_space: Any = None) -> Callable[[Any, Any, dict], np.ndarray]:
        """``(env, obs, info) -> s~`` for one env: a function picked once for this config, so a
        step pays for no dispatch on the source.

        It returns a new C-contiguous float64 array ``(n,)`` (an env may reuse or mutate its
        buffers, and the previous state must not change), equal to :meth:`__call__`'s.
        A state of the wrong shape goes the long way, which raises the clear error.

        Args:
            observation_space: the env's; where ``state.indices`` or ``state.slice`` select the
                whole of a 1-D observation, the reader skips the selection.
        """
        if self.goal is not None:
            return lambda env, obs, info: np.ascontiguousarray(self(env, obs, info), dtype=np.float64)
        return self._source.reader(observation_space, self.state)

    def read_tensors(self, obs: Any, extras: dict, group: str | None = None) -> Any:
        """The state ``(N, n)`` of a tensor env's step (rsl-rl), on its device: observation group
        ``group`` of ``obs`` (a ``TensorDict``), or ``extras[state.key]``.

        Raises:
            ConfigError: a source a tensor env cannot give (``attr``, ``callable``, ``expression``),
                or an extras key that is not there.
        """
        return self._source.read_tensors(obs, extras, group)

    def _components_of(self, env: Any, obs: Any, info: dict, batched: bool, scope: dict | None) -> np.ndarray:
        """The ``components`` expressions evaluated on the step, ``(n,)`` or ``(N, n)``."""
        scope = scope if scope is not None else self._scope(env, obs, info, batched)
        return _stack([_evaluate(fn, scope, f"state.components[{i}]", self.spec.components[i])
                       for i, fn in enumerate(self._components)], batched, "state.components")

    def _scope(self, env: Any, obs: Any, info: dict, batched: bool) -> dict:
        scope = step_scope(env, obs, info, batched)
        for name, fn in self._define:
            scope[name] = _evaluate(fn, scope, f"state.define.{name}", self.spec.define[name])
        return scope

    def state(self, env: Any, obs: Any, info: dict, batched: bool = False, scope: dict | None = None) -> np.ndarray:
        """The model's state s~ ``(n,)`` or ``(N, n)``, before any goal conditioning."""
        spec = self.spec
        value = self._source.read(env, obs, info, batched, scope)
        width = value.shape[-1] if value.ndim else 0
        if width != self.state_dim or value.ndim != (2 if batched else 1):
            raise StateShapeError(
                f"the state extracted by {spec.model_dump(exclude_none=True)} has shape {value.shape}; "
                f"the TTR model needs {'(N, ' if batched else '('}{self.state_dim}{')' if not batched else ')'}. "
                "Fix state.indices / state.slice."
            )
        return value


def _evaluate(fn: Any, scope: dict, field: str, text: Any) -> Any:
    """``fn(scope)``, with a failure turned into one ConfigError naming the field and what is missing."""
    try:
        return fn(scope)
    except ConfigError as exc:  # a method read as an attribute
        raise ConfigError(f"{field}: {text!r}: {exc}", field=field, value=text) from None
    except KeyError as exc:
        keys = sorted(str(k) for k in scope["info"]) if isinstance(scope.get("info"), dict) else []
        raise ConfigError(f"{field}: {text!r} reads the key {exc} that this env's step does not have "
                          f"(info keys: {keys[:20]}; a Dict observation's keys are names of their own)",
                          field=field, value=text) from None
    except (IndexError, TypeError, AttributeError, ValueError, ZeroDivisionError, OverflowError) as exc:
        raise ConfigError(f"{field}: {text!r} cannot be read from this env's step: {type(exc).__name__}: "
                          f"{str(exc)[:160]}", field=field, value=text) from None


def _stack(values: list, batched: bool, field: str) -> np.ndarray:
    """Scalar (or ``(N,)``) expression values stacked into ``(n,)`` (or ``(N, n)``)."""
    if not batched:
        try:  # one env: numbers, the fast way
            value = np.array(values, dtype=np.float64)
        except (TypeError, ValueError):
            value = None
        if value is not None and value.ndim == 1:
            return value
    try:
        return np.stack(np.broadcast_arrays(*values), axis=-1).astype(float, copy=False)
    except ValueError as exc:
        shapes = [np.shape(v) for v in values]
        raise StateShapeError(f"{field}: the values have shapes {shapes}; each component must be one number per "
                              f"env{' (N,)' if batched else ''}: index a vector with [i] ({exc})") from exc
