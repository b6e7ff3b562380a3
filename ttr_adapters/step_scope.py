"""What a state expression sees at one step: ``obs``, ``info``, ``env`` and a Dict observation's keys.

``env`` is a read-only view: an attribute of ``env.unwrapped`` (or of each sub-env of a vector env,
stacked), never a method, so an expression reads state and never calls the env.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ttr_core.errors import ConfigError

Scope = dict[str, Any]
"""The names of one step, by name."""


def read_attribute(target: Any, name: str) -> Any:
    """``target.name``, on each sub-env of a vector env (stacked); a method is refused."""
    if isinstance(target, _EnvView):
        return target.get(name)
    return _not_a_method(getattr(target, name), name)


def _not_a_method(value: Any, name: str) -> Any:
    """``value``, unless it is a method: an expression reads state, it never calls the env (``env.reset``)."""
    if callable(value):
        raise ConfigError(f"env.{name} is a method; a state expression reads attributes only (use state.source: "
                          "callable to call code)", field="state", value=name)
    return value


class _EnvView:
    """``env`` in an expression: attributes of ``env.unwrapped``, or of each sub-env of a vector env."""

    __slots__ = ("env", "batched")

    def __init__(self, env: Any, batched: bool) -> None:
        self.env, self.batched = env, batched

    def get(self, name: str) -> Any:
        if self.batched and hasattr(self.env, "get_attr"):
            return np.stack([np.asarray(_not_a_method(v, name), dtype=float) for v in self.env.get_attr(name)])
        return _not_a_method(getattr(self.env.unwrapped, name), name)


def step_scope(env: Any, obs: Any, info: dict, batched: bool) -> Scope:
    """The names of one step: ``obs``, ``info``, ``env`` and a Dict observation's keys (arrays
    read as float64 once here, not at every subscript)."""
    scope: Scope = {key: _float64(value) for key, value in obs.items()} if isinstance(obs, dict) else {}
    scope.update(obs=obs if isinstance(obs, dict) else _float64(obs), info=info, env=_EnvView(env, batched))
    return scope


def _float64(value: Any) -> Any:
    return value.astype(np.float64) if type(value) is np.ndarray and value.dtype != np.float64 else value
