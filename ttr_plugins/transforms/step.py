"""One formula per transform: the inputs of one step, the event rules, and the paths derived from them.

A built-in transform is defined by one function, its *formula*: the reward of a step and
its parts, from a :data:`Step` and the transform's numbers. The formula uses plain
arithmetic and the selections of :mod:`ttr_core.runtime.elementwise`, and is ``register_jitable``,
so the one definition runs

* on Python floats: :meth:`FormulaTransform.single`, the single-env wrapper's path, as
  its scalar version (:mod:`ttr_core.runtime.scalar_formula`: the same source, selections written out);
* on numpy arrays or torch tensors on their device: :meth:`FormulaTransform.__call__`;
* compiled, one element at a time, inside the fused kernel of
  :mod:`ttr_plugins.transforms.fused` (rsl-rl on the CPU).

The three agree by construction; ``tests/plugins/transforms`` checks it on random steps.

Example:
    >>> from ttr_plugins.transforms.shaping import TTRProgressReward
    >>> step = Transition(np.zeros(1), 3.0, False, False, 0.0, prev_ttr=4.0)
    >>> TTRProgressReward(scale=10.0).single(step)
    (10.0, {'ttr': 3.0, 'progress': 10.0, 'reward_original': 0.0})
"""

from __future__ import annotations

import inspect
import math
from abc import abstractmethod
from collections import namedtuple
from collections.abc import Callable
from functools import cached_property
from typing import Any, ClassVar

import numpy as np
from numba.extending import register_jitable

from ttr_core.runtime.arrays import namespace
from ttr_core.runtime.elementwise import where
from ttr_core.runtime.scalar_formula import scalar_formula
from ttr_core.runtime.transform import (
    RewardOutput,
    RewardTransform,
    StepFunction,
    Transition,
    TransitionBatch,
)

#: The inputs of one step (scalars, or arrays ``(N,)`` of one batch). ``prev_phi`` and
#: ``prev_dist`` equal ``phi`` and ``dist`` where ``valid_prev`` is False (a reset);
#: ``dist`` and ``prev_dist`` are only filled for the distance transforms.
Step = namedtuple("Step", "phi prev_phi valid_prev reached_goal collided terminated outside env_reward dist "
                          "prev_dist gamma")  # fmt: skip

NONE = math.nan  # how an optional number that is None (goal_reward: null) enters a formula


@register_jitable
def events(x, intermediate, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """The paper's table: ``collision_reward`` on a collision (it wins), ``goal_reward`` at the goal."""
    return where(x.collided, collision_reward, where(x.reached_goal, goal_reward, intermediate))


@register_jitable
def outcome(x, shaping, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """``r_env + shaping``, with ``goal_reward`` replacing ``r_env`` at the goal and ``collision_reward``
    the whole reward of a collision; either is skipped where it is :data:`NONE`."""
    env_reward = where(x.reached_goal & (goal_reward == goal_reward), goal_reward, x.env_reward)
    return where(x.collided & (collision_reward == collision_reward), collision_reward, env_reward + shaping)


def optional(value: float | None) -> float:
    """A formula's number for an optional parameter: :data:`NONE` for None."""
    return NONE if value is None else float(value)


def upper_bound(value: float | None) -> float:
    """A formula's number for an optional upper bound: ``inf`` (no bound) for None."""
    return math.inf if value is None else float(value)


class FormulaTransform(RewardTransform):
    """A reward transform defined by its formula; the batched and the one-step paths are derived.

    Subclasses (frozen dataclasses) set :attr:`formula`, :attr:`parts` and :attr:`kind`, and
    return the formula's numbers from :meth:`numbers`.

    Attributes:
        formula: ``formula(step, *numbers) -> (reward, *parts)``, ``register_jitable``.
        parts: the names of the parts the formula returns after the reward.
        kind: the transform's code in the fused kernel (:mod:`ttr_plugins.transforms.fused`).
        uses_distance: True where the formula reads ``dist`` (:meth:`distance` is then defined).
    """

    formula: ClassVar[Callable[..., tuple]]
    parts: ClassVar[tuple[str, ...]]
    kind: ClassVar[int]
    uses_distance: ClassVar[bool] = False

    @abstractmethod
    def numbers(self) -> tuple[float, ...]:
        """The formula's arguments after the step, as floats (None as :data:`NONE` or ``inf``)."""

    @cached_property
    def _numbers(self) -> tuple[float, ...]:
        return tuple(float(v) for v in self.numbers())

    @cached_property
    def _scalar(self) -> Callable[..., tuple]:
        # the formula with its selections written out, the Step's fields as arguments
        return scalar_formula(type(self).formula, self.parts, Step._fields)

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        reward, *values = type(self).formula(self._batch_step(batch, gamma), *self._numbers)
        return RewardOutput(reward, dict(zip(self.parts, values, strict=True)))

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        # the single-env wrapper's path, once per env step: Python floats make the formula's arithmetic cheap
        phi = float(step.ttr)
        prev_ttr = step.prev_ttr
        if self.uses_distance:
            previous = step.prev_state
            dist = self.distance_one(step.state)
            prev_dist = dist if previous is None else self.distance_one(previous)
            valid = previous is not None
        else:
            dist = prev_dist = 0.0
            valid = prev_ttr is not None
        return self._scalar(phi, phi if prev_ttr is None else float(prev_ttr), valid, step.reached_goal,
                            step.collided, step.terminated, step.outside, float(step.env_reward), dist, prev_dist,
                            gamma, *self._numbers)  # (reward, {part: value})

    def step_function(self, gamma: float = 1.0, prefix: str = "") -> StepFunction:
        # the formula's scalar version once more, with this transform's numbers and gamma as constants in the
        # code and the parts keyed for info: a step pays for one call and its arithmetic
        first, *names = inspect.signature(type(self).formula).parameters
        fields = {f: f"{first}_{f}" for f in Step._fields}
        bind = {**dict(zip(names, self._numbers, strict=True)), fields["gamma"]: float(gamma),
                fields["valid_prev"]: True}  # the single-env wrapper has the state before every step
        arguments = tuple(fields[f] for f in ("phi", "prev_phi", "reached_goal", "collided", "terminated", "outside",
                                              "env_reward"))
        options = {"parts": tuple(prefix + p for p in self.parts), "fields": Step._fields,
                   "extra_parts": {prefix + "ttr": fields["phi"]}}
        if not self.uses_distance:
            bind[fields["dist"]] = bind[fields["prev_dist"]] = 0.0
            return scalar_formula(type(self).formula, **options, bind=bind, signature=("state", "prev_state", *arguments))
        scalar = scalar_formula(type(self).formula, **options, bind=bind,
                                signature=(*arguments, fields["dist"], fields["prev_dist"]))
        distance, last = self.distance_one, [None, 0.0]  # the last state's distance: the next step's previous one

        def step(state, prev_state, ttr, prev_ttr, reached_goal, collided, terminated, outside,  # noqa: ANN001, ANN202
                 env_reward):
            prev_dist = last[1] if prev_state is last[0] else distance(prev_state)  # the same array, never written to
            dist = distance(state)
            last[0], last[1] = state, dist
            return scalar(ttr, prev_ttr, reached_goal, collided, terminated, outside, env_reward, dist, prev_dist)

        return step

    def _batch_step(self, batch: TransitionBatch, gamma: float) -> Step:
        """The :data:`Step` of a batch, as arrays ``(N,)`` of its namespace."""
        xp = namespace(batch.ttr)
        phi = xp.asarray(batch.ttr, xp.float)
        prev = phi if batch.prev_ttr is None else xp.asarray(batch.prev_ttr, phi.dtype)
        flags = {name: xp.asarray(value, xp.bool) if value is not None else _falses(xp, len(phi))
                 for name, value in (("goal", batch.reached_goal), ("collided", batch.collided),
                                     ("terminated", batch.extras.get("terminated")), ("outside", batch.outside))}
        valid = _trues(xp, len(phi)) if batch.valid_prev is None else xp.asarray(batch.valid_prev, xp.bool)
        dist = prev_dist = phi
        if self.uses_distance:
            dist = xp.asarray(self.distance(batch.states), phi.dtype)
            prev_dist = dist if batch.prev_states is None else xp.asarray(self.distance(batch.prev_states), phi.dtype)
        return Step(phi, prev, valid, flags["goal"], flags["collided"], flags["terminated"], flags["outside"],
                    xp.asarray(batch.env_reward, phi.dtype), dist, prev_dist, float(gamma))


def _falses(xp: Any, n: int) -> Any:
    return xp.asarray(np.zeros(n, dtype=bool), xp.bool)


def _trues(xp: Any, n: int) -> Any:
    return xp.asarray(np.ones(n, dtype=bool), xp.bool)
