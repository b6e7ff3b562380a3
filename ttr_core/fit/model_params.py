"""A model's numeric parameters by path (``max_speed``, ``constants.power``, ``control_upper[0]``) and their kind.

:func:`classify` tells a parameter that moves the control bounds (a ``"bound"``) from one
that changes ``f`` at fixed controls (a ``"dynamics"`` parameter), by trying it.

Example:
    >>> full, paths = numeric_parameters("dubins", {"speed": 2.0})
    >>> full, paths
    ({'speed': 2.0, 'max_turn_rate': 1.0}, ['speed', 'max_turn_rate'])
    >>> with_values(full, paths, [1.5, 0.5])
    {'speed': 1.5, 'max_turn_rate': 0.5}
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np

from ttr_core.errors import ConfigError
from ttr_core.pipeline import build_model

Kind = Literal["dynamics", "bound"]


def get_value(params: dict, path: str) -> float:
    """The number at ``path`` of ``params``."""
    key, _, index = path.partition("[")
    node: Any = params
    for part in key.split("."):
        node = node[part]
    return float(node[int(index[:-1])] if index else node)


def set_value(params: dict, path: str, value: float) -> dict:
    """A copy of ``params`` with ``path`` set to ``value``."""
    out = _deep_copy(params)
    key, _, index = path.partition("[")
    *parents, last = key.split(".")
    node = out
    for part in parents:
        node = node[part]
    if index:
        node[last][int(index[:-1])] = value
    else:
        node[last] = value
    return out


def with_values(params: dict, paths: Sequence[str], values: Sequence[float]) -> dict:
    """A copy of ``params`` with each of ``paths`` set to its value."""
    for path, value in zip(paths, values, strict=True):
        params = set_value(params, path, float(value))
    return params


def _deep_copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_deep_copy(v) for v in value]
    return value


def numeric_parameters(name: str, params: dict) -> tuple[dict, list[str]]:
    """The model's full parameters (config values over the defaults) and the paths of their numbers.

    A dataclass model contributes its ``float`` fields; any other model the numbers in its
    config parameters (nested dicts and lists, e.g. a CasADi model's ``constants`` and bounds).
    """
    model = build_model(name, params)
    if dataclasses.is_dataclass(model):
        full = {f.name: getattr(model, f.name) for f in dataclasses.fields(model) if f.init}
        paths = [f.name for f in dataclasses.fields(model) if f.init and f.type in ("float", float)]
        return full, paths
    paths: list[str] = []

    def walk(node: Any, prefix: str) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                walk(value, f"{prefix}.{key}" if prefix else str(key))
        elif isinstance(node, list):
            for i, value in enumerate(node):
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    paths.append(f"{prefix}[{i}]")
        elif isinstance(node, (int, float)) and not isinstance(node, bool) and prefix.count(".") >= 1:
            paths.append(prefix)  # a number inside a mapping (constants.power); top-level ints are settings

    walk(params, "")
    return _deep_copy(params), paths


def classify(name: str, params: dict, path: str, states: np.ndarray) -> Kind | None:
    """``"bound"`` if changing ``path`` by 1 % changes the control bounds, ``"dynamics"`` if it
    changes ``f`` at fixed states ``(K, n)`` and controls, None if it changes neither."""
    base = build_model(name, params)
    value = get_value(params, path)
    try:
        moved = build_model(name, set_value(params, path, value * 1.01 if value else 0.01))
    except ConfigError:
        moved = build_model(name, set_value(params, path, value * 0.99 if value else -0.01))
    if not all(np.allclose(a, b) for a, b in zip(base.control_bounds, moved.control_bounds, strict=True)):
        return "bound"
    controls = base.control_samples(3)
    s = np.repeat(states, len(controls), axis=0)
    a = np.tile(controls, (len(states), 1))
    return "dynamics" if not np.allclose(base.f(s, a), moved.f(s, a), rtol=1e-9, atol=1e-12) else None
