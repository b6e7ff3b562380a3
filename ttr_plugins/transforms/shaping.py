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

Every transform works on numpy arrays and, unchanged, on torch tensors on their device
(:mod:`ttr_core.arrays`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np  # noqa: F401 (the doctests use it)

from ttr_core.arrays import namespace
from ttr_core.errors import ConfigError
from ttr_core.transform import RewardOutput, RewardTransform, Transition, TransitionBatch
from ttr_plugins.transforms.rewards import DistanceReward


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

    def _outcome(self, batch: TransitionBatch, env_reward: Any, shaping: Any) -> Any:
        """The reward ``(N,)``: ``env_reward + shaping`` with the goal and collision rules."""
        xp = namespace(shaping)
        if self.goal_reward is not None:
            env_reward = xp.where(xp.asarray(batch.reached_goal, xp.bool), self.goal_reward, env_reward)
        reward = env_reward + shaping
        if self.collision_reward is not None:
            reward = xp.where(xp.asarray(batch.collided, xp.bool), self.collision_reward, reward)
        return reward

    def _outcome_one(self, step: Transition, env_reward: float, shaping: float) -> float:
        """:meth:`_outcome` of one transition, in scalar arithmetic."""
        if step.collided and self.collision_reward is not None:
            return float(self.collision_reward)
        if step.reached_goal and self.goal_reward is not None:
            env_reward = float(self.goal_reward)
        return env_reward + shaping


@dataclass(frozen=True)
class PotentialShaping(_Outcomes, RewardTransform):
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
    scale: float = 1.0
    cap: float | None = None

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        xp, phi, prev = _ttr_pair(batch, self.cap)
        shaping = _potential_difference(batch, -self.scale * phi, -self.scale * prev, gamma)
        env_reward = xp.asarray(batch.env_reward, phi.dtype)
        return RewardOutput(self._outcome(batch, env_reward, shaping),
                            {"ttr": phi, "shaping": shaping, "reward_original": env_reward})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        phi = float(step.ttr)
        shaping = 0.0
        if step.prev_ttr is not None:
            prev = float(step.prev_ttr)
            if self.cap is not None:
                phi, prev = min(phi, self.cap), min(prev, self.cap)
            potential_next = 0.0 if step.terminated else -self.scale * phi
            shaping = gamma * potential_next + self.scale * prev
        elif self.cap is not None:
            phi = min(phi, self.cap)
        env_reward = float(step.env_reward)
        return self._outcome_one(step, env_reward, shaping), {"ttr": phi, "shaping": shaping,
                                                              "reward_original": env_reward}


def _ttr_pair(batch: TransitionBatch, cap: float | None) -> tuple[Any, Any, Any]:
    """The array namespace, phi(s') and phi(s) ``(N,)`` (phi(s') where there is no previous), capped."""
    xp = namespace(batch.ttr)
    phi = xp.asarray(batch.ttr, xp.float)
    prev = xp.asarray(batch.prev_ttr, phi.dtype) if batch.prev_ttr is not None else phi
    if cap is not None:
        phi, prev = xp.minimum(phi, cap), xp.minimum(prev, cap)
    return xp, phi, prev


def _potential_difference(batch: TransitionBatch, potential_next: Any, potential_prev: Any, gamma: float) -> Any:
    """``gamma Phi(s') - Phi(s)``, ``(N,)``, with ``Phi(s') = 0`` where the episode terminated
    and 0 where the previous state is not valid (the first step after a reset)."""
    xp = namespace(potential_next)
    terminal = batch.extras.get("terminated")
    if terminal is not None:
        potential_next = xp.where(terminal, 0.0, potential_next)
    shaping = gamma * potential_next - potential_prev
    if batch.valid_prev is not None:
        shaping = xp.where(batch.valid_prev, shaping, 0.0)
    return shaping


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
    scale: float = 1.0

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        xp, dist, prev = self._distance_pair(batch)
        shaping = _potential_difference(batch, -self.scale * dist, -self.scale * prev, gamma)
        env_reward = xp.asarray(batch.env_reward, dist.dtype)
        return RewardOutput(self._outcome(batch, env_reward, shaping),
                            {"distance": dist, "shaping": shaping, "reward_original": env_reward})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        dist, prev = self._distance_one_pair(step)
        shaping = 0.0
        if step.prev_ttr is not None:  # no shaping on the first step after a reset
            potential_next = 0.0 if step.terminated else -self.scale * dist
            shaping = gamma * potential_next + self.scale * prev
        env_reward = float(step.env_reward)
        return self._outcome_one(step, env_reward, shaping), {"distance": dist, "shaping": shaping,
                                                              "reward_original": env_reward}


@dataclass(frozen=True)
class TTRProgressReward(_Outcomes, RewardTransform):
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
        goal_reward, collision_reward: see :mod:`ttr_plugins.transforms.shaping`.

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
        bound = None if self.dt is None else float(self.scale * self.dt * (1.0 + self.margin))
        object.__setattr__(self, "_bound", bound)

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        xp, phi, prev = _ttr_pair(batch, self.cap)
        gain = self.scale * (prev - phi)
        if self._bound is not None:
            gain = xp.minimum(gain, self._bound)
        progress = _progress(batch, gain)
        env_reward = xp.asarray(batch.env_reward, phi.dtype)
        return RewardOutput(self._outcome(batch, env_reward, progress),
                            {"ttr": phi, "progress": progress, "reward_original": env_reward})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        phi = float(step.ttr)
        prev = float(step.prev_ttr) if step.prev_ttr is not None else phi
        if self.cap is not None:
            phi, prev = min(phi, self.cap), min(prev, self.cap)
        gain = self.scale * (prev - phi)
        if self._bound is not None:
            gain = min(gain, self._bound)
        progress = _progress_one(step, gain)
        env_reward = float(step.env_reward)
        return self._outcome_one(step, env_reward, progress), {"ttr": phi, "progress": progress,
                                                               "reward_original": env_reward}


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
    scale: float = 1.0

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        xp, dist, prev = self._distance_pair(batch)
        progress = _progress(batch, self.scale * (prev - dist))
        env_reward = xp.asarray(batch.env_reward, dist.dtype)
        return RewardOutput(self._outcome(batch, env_reward, progress),
                            {"distance": dist, "progress": progress, "reward_original": env_reward})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        dist, prev = self._distance_one_pair(step)
        progress = _progress_one(step, self.scale * (prev - dist))
        env_reward = float(step.env_reward)
        return self._outcome_one(step, env_reward, progress), {"distance": dist, "progress": progress,
                                                               "reward_original": env_reward}


def _progress(batch: TransitionBatch, progress: Any) -> Any:
    """``progress`` ``(N,)`` with 0 where the previous state is not valid (first step after a
    reset) and on a step that collided: a collision is judged by the collision reward alone,
    not by the TTR of the obstacle it ran into (phi jumps to its cap there)."""
    xp = namespace(progress)
    progress = xp.where(xp.asarray(batch.collided, xp.bool), 0.0, progress)
    if batch.valid_prev is None:
        return progress
    return xp.where(batch.valid_prev, progress, 0.0)


def _progress_one(step: Transition, progress: float) -> float:
    """:func:`_progress` of one transition: 0 on the first step after a reset and on a collision."""
    return 0.0 if step.collided or step.prev_ttr is None else progress
