"""``target: goal`` for the distance transforms: the goal state G is the centre of the config's goal set.

A distance baseline should measure the distance to the same goal the TTR is solved for.
Writing ``transform: {name: distance_progress, params: {target: goal}}`` takes G from the
config's ``goal`` section (the centre of a box or a ball, on the dimensions it constrains), so
one reward definition serves every task, each with its own goal.

Example:
    >>> from ttr_core.problem.sets import Box
    >>> resolve_goal_target({"target": "goal", "scale": 2.0}, Box((3.5, 0.5), (4.5, 1.0), dims=(0, 2)), None)
    {'target': [4.0, 0.75], 'scale': 2.0, 'dims': [0, 2]}
"""

from __future__ import annotations

from typing import Any

from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set

GOAL = "goal"
"""The ``target`` value that asks for the goal set's centre."""


def resolve_goal_target(params: dict[str, Any], goal: Set | None, grid: Grid | None,
                        goal_conditioned: bool = False) -> dict[str, Any]:
    """The transform's ``params`` with ``target: goal`` replaced by the goal set's centre.

    ``dims`` defaults to the dimensions the goal constrains. Other params pass unchanged.

    Raises:
        ConfigError: naming ``transform.params.target``, where the goal moves
            (``goal_conditioned``) or has no centre (not a box or a ball).
    """
    if params.get("target") != GOAL:
        return params
    field = "transform.params.target"
    if goal_conditioned:
        raise ConfigError("transform.params.target: 'goal' is the centre of one fixed goal set, but with "
                          "goal_conditioned the goal moves every episode; give the target state as a list",
                          field=field, value=GOAL)
    centre = getattr(goal, "centre", None)
    if centre is None:
        raise ConfigError(f"transform.params.target: 'goal' takes the centre of a box or ball goal; this goal is "
                          f"{type(goal).__name__}: give the target state as a list", field=field, value=GOAL)
    resolved = dict(params)
    resolved["target"] = [float(v) for v in centre(grid)]
    resolved.setdefault("dims", [int(d) for d in goal.dims])
    return resolved
