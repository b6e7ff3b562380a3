"""Config schema for "wrap any gym env by config": a TTR problem plus how to read the env.

Example (``examples/point_ttr.yaml``)::

    env: {id: "ttr_plugins.envs:TTRPoint-v0"}
    state: {source: obs, indices: [0, 1]}
    goal_detection: {source: info, key: is_success}
    collision_detection: {source: none}
    transform: {name: ttr, params: {scale: 1.0}}
    model: {name: isotropic, params: {dim: 2, max_speed: 1.0}}
    grid: {lower: [-1, -1], upper: [1, 1], shape: [41, 41]}
    goal: {type: ball, center: [0.6, 0.6], radius: 0.15}
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, model_validator

from ttr_core.config import TTRConfig, _Strict, load_config
from ttr_core.hookspecs import hookimpl


class EnvSpec(_Strict):
    """The environment: a gymnasium id (``"module:Env-v0"`` imports the module first)
    or ``"module:Class"``, with keyword arguments."""

    id: str
    kwargs: dict[str, Any] = {}


class StateSpec(_Strict):
    """Where the low-dimensional state s~ comes from.

    * ``obs``: ``indices`` (a list) or ``slice`` (``"start:stop"``) of the observation,
      or of ``obs[key]`` for a Dict observation;
    * ``info``: ``info[key]``;
    * ``attr``: the dotted attribute ``path`` on ``env.unwrapped``;
    * ``callable``: ``fn = "module:function"`` called as ``fn(env, obs, info)``.
    """

    source: Literal["obs", "info", "attr", "callable"] = "obs"
    indices: list[int] | None = None
    slice: str | None = None
    key: str | None = None
    path: str | None = None
    fn: str | None = None

    @model_validator(mode="after")
    def _needs(self) -> StateSpec:
        need = {"info": "key", "attr": "path", "callable": "fn"}.get(self.source)
        if need and getattr(self, need) is None:
            raise ValueError(f"state.source={self.source!r} needs the field {need!r}")
        if self.slice is not None:
            parts = self.slice.split(":")
            if len(parts) not in (2, 3) or not all(p.strip().lstrip("-").isdigit() or p.strip() == "" for p in parts):
                raise ValueError(f"state.slice must look like 'start:stop'; got {self.slice!r}")
        return self


class EventSpec(_Strict):
    """How a goal or collision event is detected.

    * ``ttr_goal`` / ``obstacles``: s~ lies in the config's goal / obstacle set;
    * ``info``: ``bool(info[key])``;
    * ``terminated``: the step terminated (for goals: and no collision was detected);
    * ``callable``: ``fn = "module:function"`` called as ``fn(env, obs, info) -> bool``;
    * ``none``: never.
    """

    source: Literal["ttr_goal", "obstacles", "info", "terminated", "callable", "none"] = "none"
    key: str | None = None
    fn: str | None = None

    @model_validator(mode="after")
    def _needs(self) -> EventSpec:
        need = {"info": "key", "callable": "fn"}.get(self.source)
        if need and getattr(self, need) is None:
            raise ValueError(f"source={self.source!r} needs the field {need!r}")
        return self


class TransformSpec(_Strict):
    """A registered reward transform and its parameters."""

    name: str = "ttr"
    params: dict[str, Any] = {}


class EnvTTRConfig(TTRConfig):
    """A TTR problem (model, grid, goal, obstacles, solver) plus the env and reward."""

    env: EnvSpec | None = None
    state: StateSpec = StateSpec()
    goal_detection: EventSpec = EventSpec(source="ttr_goal")
    collision_detection: EventSpec = EventSpec(source="none")
    transform: TransformSpec = TransformSpec()
    gamma: float = 0.99
    strict: bool = False
    """Raise instead of warn on what is found only at run time (an event key that never appears in ``info``)."""


@hookimpl
def ttr_config_schema() -> type:
    """Hand the env sections to the core, so ``ttr solve`` and ``TTRProblem.from_config``
    take env-wrapping configs (and still check their env sections)."""
    return EnvTTRConfig


def load_env_config(source: str | os.PathLike | dict | BaseModel) -> EnvTTRConfig:
    """Validate an env-wrapping config (YAML path, dict or model)."""
    return load_config(source, EnvTTRConfig)


def config_source(source: str | os.PathLike | dict | BaseModel) -> str | dict:
    """A serialisable form of ``source`` for wrapper kwargs (an absolute path or a dict)."""
    if isinstance(source, BaseModel):
        return source.model_dump()
    if isinstance(source, dict):
        return source
    return str(Path(source).resolve())
