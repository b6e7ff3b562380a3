"""Shaping transforms: the env's reward plus a potential's change, with the goal and collision rules.

| name | intermediate | goal | collision |
| --- | --- | --- | --- |
| ``potential`` | r_env + gamma Phi(s') - Phi(s), Phi = -scale phi | r_env (or ``goal_reward``) + shaping | ``collision_reward`` |
| ``distance_potential`` | the same with Phi = -scale d | r_env (or ``goal_reward``) + shaping | ``collision_reward`` |
| ``progress`` | r_env + scale (phi(s) - phi(s')), at most ``scale dt (1 + margin)`` | r_env (or ``goal_reward``) + progress | ``collision_reward`` |
| ``distance_progress`` | r_env + scale (d(s) - d(s')) | r_env (or ``goal_reward``) + progress | ``collision_reward`` |

All four take ``goal_reward`` (default None: the env's own reward on the goal step) and
``collision_reward`` (default -400, the paper's). A step that collided earns
``collision_reward`` alone, so a collision is never free, whatever the env pays for it, and
never pays a shaping term: with Phi = 0 at termination, a discounted potential would pay
``scale phi(s)`` for crashing far from the goal. ``collision_reward: null`` keeps the env's
reward and the shaping term on that step. No shaping on the first step after a reset.

Each is one formula (:mod:`ttr_plugins.transforms.step`), for one step, numpy and torch
batches and the fused kernel alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np  # noqa: F401 (the doctests use it)
from numba.extending import register_jitable

from ttr_core.errors import ConfigError
from ttr_core.runtime.elementwise import minimum, not_, where
from ttr_core.runtime.transform import TransitionBatch  # noqa: F401 (the doctests use it)
from ttr_plugins.transforms.rewards import (
    DISTANCE_POTENTIAL,
    DISTANCE_PROGRESS,
    POTENTIAL,
    PROGRESS,
    DistanceReward,
)
from ttr_plugins.transforms.step import FormulaTransform, optional, outcome, upper_bound


@register_jitable
def potential_difference(x, potential_next, potential_prev):  # noqa: ANN001, ANN201
    """``gamma Phi(s') - Phi(s)``, with ``Phi(s') = 0`` where the episode terminated and 0 on the
    first step after a reset."""
    potential_next = where(x.terminated, 0.0 * potential_next, potential_next)
    return where(x.valid_prev, x.gamma * potential_next - potential_prev, 0.0 * potential_next)


@register_jitable
def progress_term(x, gain):  # noqa: ANN001, ANN201
    """``gain``, or 0 on the first step after a reset and on a step that collided: a collision is judged by
    the collision reward alone, not by the TTR of the obstacle it ran into (phi jumps to its cap there)."""
    return where(x.collided | not_(x.valid_prev), 0.0 * gain, gain)


@register_jitable
def potential_step(x, scale, cap, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """Potential shaping with ``Phi = -scale min(phi, cap)``; parts: ``ttr``, ``shaping``, ``reward_original``."""
    phi, prev = minimum(x.phi, cap), minimum(x.prev_phi, cap)
    shaping = potential_difference(x, -scale * phi, -scale * prev)
    return outcome(x, shaping, goal_reward, collision_reward), phi, shaping, x.env_reward


@register_jitable
def distance_potential_step(x, scale, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """Potential shaping with ``Phi = -scale d``; parts: ``distance``, ``shaping``, ``reward_original``."""
    shaping = potential_difference(x, -scale * x.dist, -scale * x.prev_dist)
    return outcome(x, shaping, goal_reward, collision_reward), x.dist, shaping, x.env_reward


@register_jitable
def progress_step(x, scale, cap, bound, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """``scale (phi(s) - phi(s'))``, at most ``bound``; parts: ``ttr``, ``progress``, ``reward_original``."""
    phi, prev = minimum(x.phi, cap), minimum(x.prev_phi, cap)
    progress = progress_term(x, minimum(scale * (prev - phi), bound))
    return outcome(x, progress, goal_reward, collision_reward), phi, progress, x.env_reward


@register_jitable
def distance_progress_step(x, scale, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """``scale (d(s) - d(s'))``; parts: ``distance``, ``progress``, ``reward_original``."""
    progress = progress_term(x, scale * (x.prev_dist - x.dist))
    return outcome(x, progress, goal_reward, collision_reward), x.dist, progress, x.env_reward


@dataclass(frozen=True)
class _Outcomes:
    """``goal_reward`` and ``collision_reward`` of the shaping transforms (see the module docstring).

    Args:
        goal_reward: replaces the env's reward on a step that reached the goal (the shaping
            term is still added); None keeps the env's own.
        collision_reward: the whole reward of a step that collided; None keeps the env's
            reward plus the shaping term.
    """

    goal_reward: float | None = None
    collision_reward: float | None = -400.0

    def _events(self) -> tuple[float, float]:
        return optional(self.goal_reward), optional(self.collision_reward)


@dataclass(frozen=True)
class PotentialShaping(_Outcomes, FormulaTransform):
    """Potential-based shaping (Ng, Harada and Russell 1999) with ``Phi = -scale * phi``:

    ``r = r_env + gamma * Phi(s') - Phi(s)``, with ``Phi(s') = 0`` when the episode
    terminated (not truncated) and no shaping on the first step after a reset. Optimal
    policies of the environment's own reward are unchanged.

    Example:
        >>> b = TransitionBatch(np.zeros((1, 1)), np.array([3.0]), np.zeros(1, bool), np.zeros(1, bool),
        ...                     np.array([0.5]), prev_ttr=np.array([4.0]), valid_prev=np.ones(1, bool))
        >>> PotentialShaping()(b, gamma=1.0).reward.tolist()
        [1.5]
    """

    name: ClassVar[str] = "potential"
    needs_previous: ClassVar[bool] = True
    formula: ClassVar = potential_step
    parts: ClassVar = ("ttr", "shaping", "reward_original")
    kind: ClassVar[int] = POTENTIAL
    scale: float = 1.0
    cap: float | None = None

    def numbers(self) -> tuple[float, ...]:
        return (self.scale, upper_bound(self.cap), *self._events())


@dataclass(frozen=True)
class DistancePotentialShaping(_Outcomes, DistanceReward):
    """Potential-based shaping with the paper's distance: ``Phi = -scale * d(s)``.

    ``r = r_env + gamma Phi(s') - Phi(s)``, the same form as :class:`PotentialShaping`
    with the distance ``d`` of :class:`DistanceReward` in place of phi, so the two
    potentials can be compared on equal terms. It needs the previous state.

    Example:
        >>> r = DistancePotentialShaping(target=(0.0,), scale=2.0)
        >>> b = TransitionBatch(np.array([[1.0]]), np.zeros(1), np.zeros(1, bool), np.zeros(1, bool), np.zeros(1),
        ...                     prev_states=np.array([[3.0]]), valid_prev=np.ones(1, bool))
        >>> r(b, gamma=1.0).reward.tolist()   # 2 * (3 - 1)
        [4.0]
    """

    name: ClassVar[str] = "distance_potential"
    needs_previous: ClassVar[bool] = True
    formula: ClassVar = distance_potential_step
    parts: ClassVar = ("distance", "shaping", "reward_original")
    kind: ClassVar[int] = DISTANCE_POTENTIAL
    scale: float = 1.0

    def numbers(self) -> tuple[float, ...]:
        return (self.scale, *self._events())


@dataclass(frozen=True)
class TTRProgressReward(_Outcomes, FormulaTransform):
    """The time-to-reach a step took off: ``r = r_env + scale * (phi(s) - phi(s'))``.

    Potential shaping with ``Phi = -scale * phi`` but without discount and without zeroing
    ``Phi`` at termination: standing still earns 0 wherever it happens (the discounted
    form pays ``scale * (1 - gamma) * phi`` per step for standing far from the goal). It is
    not exactly policy-invariant under discounting; the sparse outcome still dominates. A
    step that collides earns ``collision_reward`` alone (phi jumps to its cap inside an
    obstacle, which would add a second, larger collision penalty that the distance lacks).

    Along the model's own trajectories phi falls by at most the time that passed, so a step
    of ``dt`` seconds that takes off much more than ``dt`` of TTR is an artefact (a jump
    across an interpolated obstacle band, a teleport at a reset), unless the real system
    outruns the model. With ``dt`` set, the progress term is at most
    ``scale * dt * (1 + margin)``.

    Args:
        scale: reward per second of TTR taken off.
        cap: upper bound applied to phi before the difference; None keeps the TTR's own.
        dt: the env's control period in the TTR's time unit; None leaves the gain unbounded.
        margin: how much faster than the model the real system may be (0.5: 50 %).
        goal_reward: the reward of a goal step (see :mod:`ttr_plugins.transforms.shaping`).
        collision_reward: the reward of a collision step (see the same).

    Example:
        >>> b = TransitionBatch(np.zeros((1, 1)), np.array([3.0]), np.zeros(1, bool), np.zeros(1, bool),
        ...                     np.array([0.0]), prev_ttr=np.array([4.0]), valid_prev=np.ones(1, bool))
        >>> TTRProgressReward(scale=10.0)(b, gamma=0.99).reward.tolist()
        [10.0]
        >>> TTRProgressReward(scale=10.0, dt=0.1)(b).reward.tolist()   # at most 10 * 0.1 * 1.5
        [1.5]
    """

    name: ClassVar[str] = "progress"
    needs_previous: ClassVar[bool] = True
    formula: ClassVar = progress_step
    parts: ClassVar = ("ttr", "progress", "reward_original")
    kind: ClassVar[int] = PROGRESS
    scale: float = 1.0
    cap: float | None = None
    dt: float | None = None
    margin: float = 0.5

    def __post_init__(self) -> None:
        if self.dt is not None and not (isinstance(self.dt, (int, float)) and math.isfinite(self.dt) and self.dt > 0):
            raise ConfigError(f"progress transform: dt={self.dt!r} must be a positive number of seconds per step "
                              "(the env's control period), or null", field="transform.params.dt", value=self.dt)
        if not (isinstance(self.margin, (int, float)) and math.isfinite(self.margin) and self.margin >= 0):
            raise ConfigError(f"progress transform: margin={self.margin!r} must be a number >= 0",
                              field="transform.params.margin", value=self.margin)

    def numbers(self) -> tuple[float, ...]:
        bound = None if self.dt is None else self.scale * self.dt * (1.0 + self.margin)
        return (self.scale, upper_bound(self.cap), upper_bound(bound), *self._events())


@dataclass(frozen=True)
class DistanceProgressReward(_Outcomes, DistanceReward):
    """:class:`TTRProgressReward` with the paper's distance: ``r = r_env + scale * (d(s) - d(s'))``.

    Example:
        >>> r = DistanceProgressReward(target=(0.0,), scale=2.0)
        >>> b = TransitionBatch(np.array([[1.0]]), np.zeros(1), np.zeros(1, bool), np.zeros(1, bool), np.zeros(1),
        ...                     prev_states=np.array([[3.0]]), valid_prev=np.ones(1, bool))
        >>> r(b).reward.tolist()
        [4.0]
    """

    name: ClassVar[str] = "distance_progress"
    needs_previous: ClassVar[bool] = True
    formula: ClassVar = distance_progress_step
    parts: ClassVar = ("distance", "progress", "reward_original")
    kind: ClassVar[int] = DISTANCE_PROGRESS
    scale: float = 1.0

    def numbers(self) -> tuple[float, ...]:
        return (self.scale, *self._events())
