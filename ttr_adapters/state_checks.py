"""Checks of the state section against the env's observation space, when the env is wrapped: the names
of the state and goal expressions, ``state.indices`` / ``state.key``, and each ``obs[i]`` position.

Each failure is one :class:`~ttr_core.errors.ConfigError` naming the field, the bad name or index, and
what there is; no check reads a step, so they run before the first ``reset``.
"""

from __future__ import annotations

from typing import Any

from ttr_adapters.config import GoalConditionSpec, StateSpec
from ttr_adapters.expressions import STEP_NAMES, names_in, positions_in
from ttr_core.errors import ConfigError


def check_expression_names(spec: StateSpec, goal: GoalConditionSpec | None, space: Any,
                           step_names: tuple[str, ...] = STEP_NAMES) -> None:
    """Check that state and goal expressions use only names that exist for this env.

    ``step_names``: the step's names the adapter can provide (an SB3 VecEnv: only ``obs``).

    Raises:
        ConfigError: naming the field, the unknown name and the names there are.
    """
    spaces = getattr(space, "spaces", None)
    known = set(step_names) | (set(spaces) if isinstance(spaces, dict) else set())
    fields = {f"state.define.{name}": text for name, text in spec.define.items()}
    fields.update({f"state.components[{i}]": text for i, text in enumerate(spec.components or [])})
    if goal is not None:
        fields.update({f"goal_conditioned.goal[{i}]": text for i, text in enumerate(goal.goal)})
    defined = set()
    for field, text in fields.items():
        unknown = names_in(text, field) - known - defined
        if unknown:
            name = sorted(unknown)[0]
            raise ConfigError(f"{field}: unknown name {name!r} in {text!r}; the names are "
                              f"{', '.join(sorted(known | defined))} (a Dict observation's keys are names; "
                              "define: adds more)", field=field, value=text)
        if field.startswith("state.define."):
            defined.add(field.removeprefix("state.define."))


def check_observation_indices(spec: StateSpec, space: Any) -> None:
    """Check ``state.indices`` / ``state.key`` against the env's observation space, when the env is wrapped.

    Raises:
        ConfigError: naming the field, the bad index or key and the observation's shape or keys.
    """
    if spec.source == "expression" and space is not None:
        _check_expression_positions(spec, space)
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


def _check_expression_positions(spec: StateSpec, space: Any) -> None:
    """Each ``obs[i]`` (or a Dict observation's ``key[i]``) of the state's expressions against the space."""
    spaces = getattr(space, "spaces", None)
    widths = {"obs": space.shape[-1]} if getattr(space, "shape", None) and len(space.shape) == 1 else {}
    if isinstance(spaces, dict):
        widths.update({key: sub.shape[-1] for key, sub in spaces.items() if getattr(sub, "shape", None)})
    texts = [(f"state.define.{name}", text) for name, text in spec.define.items()]
    texts += [(f"state.components[{i}]", text) for i, text in enumerate(spec.components or [])]
    for field, text in texts:
        for name, position in positions_in(text, field):
            width = widths.get(name) if name not in spec.define else None
            if width is not None and not -width <= position < width:
                raise ConfigError(f"{field}: {name}[{position}] in {text!r} is beyond {name!r}, which has {width} "
                                  f"elements (valid: 0 to {width - 1})", field=field, value=text)
