"""Config schema for "wrap any gym env by config": a TTR problem plus how to read the env.

Example (``examples/point_ttr.yaml``)::

    env: {id: "ttr_tasks:TTRPoint-v0"}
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

from ttr_adapters.expressions import CONSTANTS, FUNCTIONS, STEP_NAMES, compile_expression
from ttr_core.config.schema import Number, TTRConfig, _Strict, load_config
from ttr_core.plugins.hookspecs import hookimpl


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
    * ``callable``: ``fn = "module:function"`` called as ``fn(env, obs, info)``;
    * ``expression``: one arithmetic expression per state component in ``components``,
      over the observation, its Dict keys, ``info`` and ``env`` (:mod:`ttr_adapters.expressions`),
      with named intermediate values in ``define`` (also seen by ``goal_conditioned.goal``).
    """

    source: Literal["obs", "info", "attr", "callable", "expression"] = "obs"
    indices: list[int] | None = None
    slice: str | None = None
    key: str | None = None
    path: str | None = None
    fn: str | None = None
    components: list[str | float] | None = None
    define: dict[str, str | float] = {}
    nan: Literal["raise", "warn"] = "raise"
    """A state with no value (NaN, or an infinite angle): ``raise`` one error naming the source, the
    env and the step; ``warn`` reads it as the previous state (:mod:`ttr_adapters.nan_policy`)."""

    @model_validator(mode="after")
    def _needs(self) -> StateSpec:
        need = {"info": "key", "attr": "path", "callable": "fn", "expression": "components"}.get(self.source)
        if need and getattr(self, need) is None:
            raise ValueError(f"state.source={self.source!r} needs the field {need!r}")
        if self.source != "expression" and self.components is not None:
            raise ValueError("state.components needs state.source: expression")
        check_expressions(self.define, {f"state.components[{i}]": c for i, c in enumerate(self.components or [])})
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


def check_expressions(define: dict, expressions: dict) -> None:
    """Check ``define`` (in order) and ``expressions`` (field path -> text) against the whitelist.

    Names that only the env can tell (a Dict observation's keys) are checked when the env is wrapped.
    """
    reserved = set(STEP_NAMES) | set(CONSTANTS) | set(FUNCTIONS)
    for name, text in define.items():
        if not name.isidentifier() or name in reserved:
            raise ValueError(f"state.define: {name!r} cannot be defined (a name must be an identifier other than "
                             f"{', '.join(sorted(reserved))})")
        compile_expression(text, f"state.define.{name}")
    for field, text in expressions.items():
        compile_expression(text, field)


class GoalConditionSpec(_Strict):
    """A goal that changes between episodes (gymnasium's ``GoalEnv``: ``obs["desired_goal"]``).

    * ``goal``: one expression per goal component (the names of ``state`` expressions);
    * ``axes``: the state axes the goal's components give (default ``0 .. k-1``);
    * ``mode: goal_frame`` (default): one TTR serves every goal. The state is taken
      relative to the goal (``s - g`` on ``axes``) and, with ``rotation: [x, y, heading]``,
      rotated into the goal's frame; the config's ``goal`` set is then the goal region
      around the origin. This needs a model whose dynamics do not change under those
      translations and rotations, and no obstacles; both are checked.
    * ``mode: per_goal``: one TTR per goal, solved when the goal first appears and cached;
      the config's ``goal`` set (a box or ball around the origin) is moved onto each goal.
      Goals are rounded to ``resolution`` (a number, or one per goal component; 0 keeps them
      exact), and at most ``max_goals`` TTRs stay in memory.
    """

    goal: list[str | float]
    axes: list[int] | None = None
    mode: Literal["goal_frame", "per_goal"] = "goal_frame"
    rotation: list[int] | None = None
    resolution: Number | list[Number] = 0.0
    max_goals: int = 64
    achieved_state: list[str] | None = None
    """How hindsight relabelling (``compute_reward``) reads the state from ``achieved_goal``: one
    expression per state component; None: the achieved goal itself (:mod:`ttr_adapters.relabel`)."""

    @model_validator(mode="after")
    def _consistent(self) -> GoalConditionSpec:
        for i, text in enumerate(self.goal):
            compile_expression(text, f"goal_conditioned.goal[{i}]")
        for i, text in enumerate(self.achieved_state or []):
            compile_expression(text, f"goal_conditioned.achieved_state[{i}]")
        axes = self.goal_axes
        if len(axes) != len(self.goal) or len(set(axes)) != len(axes) or min(axes, default=0) < 0:
            raise ValueError(f"goal_conditioned.axes must be {len(self.goal)} distinct state axes, one per goal "
                             f"component; got {self.axes}")
        if self.rotation is not None:
            if self.mode != "goal_frame":
                raise ValueError("goal_conditioned.rotation is for mode: goal_frame")
            if len(self.rotation) != 3 or not set(self.rotation) <= set(axes):
                raise ValueError(f"goal_conditioned.rotation must be the [x, y, heading] axes, all among "
                                 f"goal_conditioned.axes {axes}; got {self.rotation}")
        if isinstance(self.resolution, list) and len(self.resolution) != len(self.goal):
            raise ValueError(f"goal_conditioned.resolution: give one number or {len(self.goal)}, one per goal "
                             f"component; got {self.resolution}")
        if self.max_goals < 1:
            raise ValueError(f"goal_conditioned.max_goals must be at least 1; got {self.max_goals}")
        return self

    @property
    def goal_axes(self) -> list[int]:
        """The state axes of the goal's components."""
        return list(self.axes) if self.axes is not None else list(range(len(self.goal)))


class TransformSpec(_Strict):
    """A registered reward transform and its parameters. The default is the recommended
    recipe, ``progress`` (``docs/transforms.md``, "Which reward when")."""

    name: str = "progress"
    params: dict[str, Any] = {}


class EnvTTRConfig(TTRConfig):
    """A TTR problem (model, grid, goal, obstacles, solver) plus the env and reward."""

    env: EnvSpec | None = None
    state: StateSpec = StateSpec()
    goal_conditioned: GoalConditionSpec | None = None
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
