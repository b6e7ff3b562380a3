"""The paper's reward functions (Table "reward functions") and the env's own reward.

| name | intermediate | goal | collision |
| --- | --- | --- | --- |
| ``sparse`` | 0 | +1000 | -400 |
| ``distance`` | -sqrt(sum_i w_i (s_i - g_i)^2) | +1000 | -400 |
| ``ttr`` | -phi(s~), Eq. (approx_r) | +1000 | -400 |
| ``env`` | r_env (phi is still computed and logged) | r_env | r_env |

The shaping transforms (``potential``, ``distance_potential``, ``progress``,
``distance_progress``) are in :mod:`ttr_plugins.transforms.shaping`. Every transform works
on numpy arrays and, unchanged, on torch tensors on their device (:mod:`ttr_core.arrays`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ttr_core.arrays import namespace
from ttr_core.errors import ConfigError
from ttr_core.transform import RewardOutput, RewardTransform, Transition, TransitionBatch


@dataclass(frozen=True)
class _EventRewards(RewardTransform):
    """Shared goal and collision terms (collision wins if both fire)."""

    goal_reward: float = 1000.0
    collision_reward: float = -400.0

    def _with_events(self, batch: TransitionBatch, intermediate: Any, parts: dict) -> RewardOutput:
        xp = namespace(intermediate)
        reward = xp.where(batch.reached_goal, self.goal_reward, intermediate)
        reward = xp.where(batch.collided, self.collision_reward, reward)
        parts["reward_original"] = xp.asarray(batch.env_reward, xp.float)
        return RewardOutput(reward, parts)

    def _single_with_events(self, step: Transition, intermediate: float, parts: dict) -> tuple[float, dict]:
        parts["reward_original"] = float(step.env_reward)
        if step.collided:
            return float(self.collision_reward), parts
        return (float(self.goal_reward) if step.reached_goal else intermediate), parts


@dataclass(frozen=True)
class SparseReward(_EventRewards):
    """0 for intermediate states, ``goal_reward`` at the goal, ``collision_reward`` on collision.

    Example:
        >>> b = TransitionBatch(np.zeros((3, 1)), np.zeros(3), np.array([1, 0, 0], bool), np.array([0, 1, 0], bool), np.zeros(3))
        >>> SparseReward()(b).reward.tolist()
        [1000.0, -400.0, 0.0]
    """

    name: ClassVar[str] = "sparse"
    needs_ttr: ClassVar[bool] = False

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        return self._with_events(batch, namespace(batch.ttr).zeros(len(batch.ttr)), {})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        return self._single_with_events(step, 0.0, {})


@dataclass(frozen=True)
class EnvReward(RewardTransform):
    """The env's own reward, unchanged: the baseline of a comparison, with phi still logged.

    Example:
        >>> b = TransitionBatch(np.zeros((2, 1)), np.array([3.0, 1.0]), np.zeros(2, bool), np.zeros(2, bool),
        ...                     np.array([-1.0, 5.0]))
        >>> EnvReward()(b).reward.tolist()
        [-1.0, 5.0]
    """

    name: ClassVar[str] = "env"

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        reward = namespace(batch.ttr).asarray(batch.env_reward, batch.ttr.dtype)
        return RewardOutput(reward, {"reward_original": reward})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        return float(step.env_reward), {"reward_original": float(step.env_reward)}


@dataclass(frozen=True)
class TTRShapedReward(_EventRewards):
    """Eq. (approx_r): ``-scale * min(phi, cap)`` for intermediate states.

    Args:
        scale: multiplies phi.
        cap: upper bound applied to phi (unreachable or out-of-grid states); None keeps the
            TTR function's own cap.
        outside_value: if set, phi of states outside the TTR grid is replaced by this value.

    Example:
        >>> b = TransitionBatch(np.zeros((2, 1)), np.array([2.5, 9.0]), np.zeros(2, bool), np.zeros(2, bool), np.zeros(2))
        >>> TTRShapedReward(cap=5.0)(b).reward.tolist()
        [-2.5, -5.0]
    """

    name: ClassVar[str] = "ttr"
    scale: float = 1.0
    cap: float | None = None
    outside_value: float | None = None

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        xp = namespace(batch.ttr)
        phi = xp.asarray(batch.ttr, xp.float)
        if self.outside_value is not None and batch.outside is not None:
            phi = xp.where(batch.outside, self.outside_value, phi)
        if self.cap is not None:
            phi = xp.minimum(phi, self.cap)
        return self._with_events(batch, -self.scale * phi, {"ttr": phi})

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        phi = float(step.ttr)
        if self.outside_value is not None and step.outside:
            phi = float(self.outside_value)
        if self.cap is not None:
            phi = min(phi, self.cap)
        return self._single_with_events(step, -self.scale * phi, {"ttr": phi})


@dataclass(frozen=True)
class DistanceReward(_EventRewards):
    """The paper's distance baseline: ``-scale * sqrt((x-x_g)^2 + (y-y_g)^2 + lambda (theta-theta_g)^2)``.

    Args:
        scale: multiplies the distance (1: the paper's reward).
        target: the goal state ``G`` on ``dims``.
        dims: which low-dimensional state components enter the distance.
        weights: per-dimension weights (``lambda`` for the angle); default all 1.
        angle_dims: positions *within dims* whose differences are wrapped into [-pi, pi).

    Example:
        >>> r = DistanceReward(target=(0.0, 0.0, 0.0), weights=(1.0, 1.0, 4.0), angle_dims=(2,))
        >>> b = TransitionBatch(np.array([[3.0, 4.0, 2 * np.pi]]), np.zeros(1), np.zeros(1, bool), np.zeros(1, bool), np.zeros(1))
        >>> round(float(r(b).reward[0]), 6)
        -5.0
    """

    name: ClassVar[str] = "distance"
    needs_ttr: ClassVar[bool] = False
    target: tuple[float, ...] = ()
    dims: tuple[int, ...] = ()
    weights: tuple[float, ...] = ()
    angle_dims: tuple[int, ...] = ()
    scale: float = 1.0

    def __post_init__(self) -> None:
        if not self.target:
            raise ConfigError("distance transform needs 'target', the goal state G", field="transform.params.target", value=self.target)
        dims = tuple(self.dims) or tuple(range(len(self.target)))
        if len(dims) != len(self.target) or (self.weights and len(self.weights) != len(dims)):
            raise ConfigError(
                f"distance transform: target {self.target}, dims {dims} and weights {self.weights} must have equal lengths",
                field="transform.params",
                value={"target": self.target, "dims": dims, "weights": self.weights},
            )
        object.__setattr__(self, "dims", dims)
        weights = self.weights or (1.0,) * len(dims)
        # (dimension, target, weight, is an angle) per term, as Python floats: the scalar path's loop
        terms = tuple((d, float(self.target[j]), float(weights[j]), j in self.angle_dims) for j, d in enumerate(dims))
        object.__setattr__(self, "_terms", terms)

    def distance(self, states: Any) -> Any:
        """``d(s)`` of states ``(N, n)``, shape ``(N,)`` (numpy or torch)."""
        xp = namespace(states)
        states = xp.asarray(states, xp.float)
        diff = states[:, list(self.dims)] - xp.asarray(self.target, states.dtype)
        for j in self.angle_dims:
            diff[:, j] = xp.remainder(diff[:, j] + np.pi, 2 * np.pi) - np.pi
        weights = xp.asarray(self.weights if self.weights else [1.0] * len(self.dims), states.dtype)
        return xp.sqrt((weights * diff**2).sum(1))

    def distance_one(self, state: np.ndarray) -> float:
        """``d(s)`` of one state ``(n,)`` in scalar arithmetic (the single-env path; the same
        operations in the same order as :meth:`distance`, so the same bits)."""
        values = state.tolist() if type(state) is np.ndarray else [float(v) for v in state]
        total = 0.0
        for d, target, weight, angle in self._terms:
            diff = values[d] - target
            if angle:
                diff = (diff + math.pi) % (2 * math.pi) - math.pi
            total += weight * (diff * diff)
        return math.sqrt(total)

    def _distance_one_pair(self, step: Transition) -> tuple[float, float]:
        """d(s') and d(s) of one transition (d(s') where there is no previous state)."""
        dist = self.distance_one(step.state)
        return dist, (self.distance_one(step.prev_state) if step.prev_state is not None else dist)

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        dist = self.distance_one(step.state)
        return self._single_with_events(step, -self.scale * dist, {"distance": dist})

    def _distance_pair(self, batch: TransitionBatch) -> tuple[Any, Any, Any]:
        """The array namespace, d(s') and d(s) ``(N,)`` (d(s') where there is no previous state)."""
        dist = self.distance(batch.states)
        prev = self.distance(batch.prev_states) if batch.prev_states is not None else dist
        return namespace(dist), dist, prev

    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        dist = self.distance(batch.states)
        return self._with_events(batch, -self.scale * dist, {"distance": dist})
