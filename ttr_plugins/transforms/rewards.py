"""The paper's reward functions (Table "reward functions") and the env's own reward.

| name | intermediate | goal | collision |
| --- | --- | --- | --- |
| ``sparse`` | 0 | +1000 | -400 |
| ``distance`` | -sqrt(sum_i w_i (s_i - g_i)^2) | +1000 | -400 |
| ``ttr`` | -phi(s~), Eq. (approx_r) | +1000 | -400 |
| ``env`` | r_env (phi is still computed and logged) | r_env | r_env |

The shaping transforms (``potential``, ``distance_potential``, ``progress``,
``distance_progress``) are in :mod:`ttr_plugins.transforms.shaping`. Each transform is one
formula (:mod:`ttr_plugins.transforms.step`): the same code computes the reward of one step,
of numpy and torch batches, and, compiled, inside the fused kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, ClassVar

import numpy as np
from numba.extending import register_jitable

from ttr_core.errors import ConfigError
from ttr_core.runtime.arrays import namespace
from ttr_core.runtime.elementwise import minimum, where
from ttr_core.runtime.transform import TransitionBatch  # noqa: F401 (the doctests use it)
from ttr_plugins.transforms.step import FormulaTransform, events, optional, upper_bound

# the fused kernel's code of each transform (ttr_plugins.transforms.fused)
SPARSE, ENV, TTR, DISTANCE, POTENTIAL, DISTANCE_POTENTIAL, PROGRESS, DISTANCE_PROGRESS = range(8)


@register_jitable
def sparse_step(x, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """0 for intermediate states; parts: ``reward_original``."""
    return events(x, 0.0 * x.env_reward, goal_reward, collision_reward), x.env_reward


@register_jitable
def env_step(x):  # noqa: ANN001, ANN201
    """The env's reward; parts: ``reward_original``."""
    return x.env_reward, x.env_reward


@register_jitable
def ttr_step(x, scale, cap, outside_value, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """Eq. (approx_r), ``-scale min(phi, cap)``; parts: ``ttr``, ``reward_original``."""
    phi = where(x.outside & (outside_value == outside_value), outside_value, x.phi)
    phi = minimum(phi, cap)
    return events(x, -scale * phi, goal_reward, collision_reward), phi, x.env_reward


@register_jitable
def distance_step(x, scale, goal_reward, collision_reward):  # noqa: ANN001, ANN201
    """``-scale d(s')``; parts: ``distance``, ``reward_original``."""
    return events(x, -scale * x.dist, goal_reward, collision_reward), x.dist, x.env_reward


@register_jitable
def distance_row(state, dims, target, weights, angles):  # noqa: ANN001, ANN201
    """``d(s)`` of one state ``(n,)``: ``sqrt(sum_j w_j (s_{dims_j} - G_j)^2)``, angle differences wrapped."""
    total = 0.0
    for j in range(len(dims)):
        diff = state[dims[j]] - target[j]
        if angles[j]:
            diff = (diff + math.pi) % (2 * math.pi) - math.pi
        total += weights[j] * (diff * diff)
    return math.sqrt(total)


@dataclass(frozen=True)
class SparseReward(FormulaTransform):
    """0 for intermediate states, ``goal_reward`` at the goal, ``collision_reward`` on collision.

    Example:
        >>> b = TransitionBatch(np.zeros((3, 1)), np.zeros(3), np.array([1, 0, 0], bool), np.array([0, 1, 0], bool), np.zeros(3))
        >>> SparseReward()(b).reward.tolist()
        [1000.0, -400.0, 0.0]
    """

    name: ClassVar[str] = "sparse"
    formula: ClassVar = sparse_step
    parts: ClassVar = ("reward_original",)
    kind: ClassVar[int] = SPARSE
    goal_reward: float = 1000.0
    collision_reward: float = -400.0

    def numbers(self) -> tuple[float, ...]:
        return self.goal_reward, self.collision_reward


@dataclass(frozen=True)
class EnvReward(FormulaTransform):
    """The env's own reward, unchanged: the baseline of a comparison, with phi still logged.

    Example:
        >>> b = TransitionBatch(np.zeros((2, 1)), np.array([3.0, 1.0]), np.zeros(2, bool), np.zeros(2, bool),
        ...                     np.array([-1.0, 5.0]))
        >>> EnvReward()(b).reward.tolist()
        [-1.0, 5.0]
    """

    name: ClassVar[str] = "env"
    formula: ClassVar = env_step
    parts: ClassVar = ("reward_original",)
    kind: ClassVar[int] = ENV

    def numbers(self) -> tuple[float, ...]:
        return ()


@dataclass(frozen=True)
class TTRShapedReward(FormulaTransform):
    """Eq. (approx_r): ``-scale * min(phi, cap)`` for intermediate states.

    Args:
        scale: multiplies phi.
        cap: upper bound applied to phi (unreachable or out-of-grid states); None keeps the
            TTR function's own cap.
        outside_value: if set, phi of states outside the TTR grid is replaced by this value.
        goal_reward: the reward of a goal step.
        collision_reward: the reward of a collision step.

    Example:
        >>> b = TransitionBatch(np.zeros((2, 1)), np.array([2.5, 9.0]), np.zeros(2, bool), np.zeros(2, bool), np.zeros(2))
        >>> TTRShapedReward(cap=5.0)(b).reward.tolist()
        [-2.5, -5.0]
    """

    name: ClassVar[str] = "ttr"
    formula: ClassVar = ttr_step
    parts: ClassVar = ("ttr", "reward_original")
    kind: ClassVar[int] = TTR
    goal_reward: float = 1000.0
    collision_reward: float = -400.0
    scale: float = 1.0
    cap: float | None = None
    outside_value: float | None = None

    def numbers(self) -> tuple[float, ...]:
        return (self.scale, upper_bound(self.cap), optional(self.outside_value), self.goal_reward,
                self.collision_reward)


@dataclass(frozen=True)
class DistanceReward(FormulaTransform):
    """The paper's distance baseline: ``-scale * sqrt((x-x_g)^2 + (y-y_g)^2 + lambda (theta-theta_g)^2)``.

    Args:
        scale: multiplies the distance (1: the paper's reward).
        target: the goal state ``G`` on ``dims``.
        dims: which low-dimensional state components enter the distance.
        weights: per-dimension weights (``lambda`` for the angle); default all 1.
        angle_dims: positions *within dims* whose differences are wrapped into [-pi, pi).
        goal_reward: the reward of a goal step.
        collision_reward: the reward of a collision step.

    Example:
        >>> r = DistanceReward(target=(0.0, 0.0, 0.0), weights=(1.0, 1.0, 4.0), angle_dims=(2,))
        >>> b = TransitionBatch(np.array([[3.0, 4.0, 2 * np.pi]]), np.zeros(1), np.zeros(1, bool), np.zeros(1, bool), np.zeros(1))
        >>> round(float(r(b).reward[0]), 6)
        -5.0
    """

    name: ClassVar[str] = "distance"
    formula: ClassVar = distance_step
    parts: ClassVar = ("distance", "reward_original")
    kind: ClassVar[int] = DISTANCE
    uses_distance: ClassVar[bool] = True
    goal_reward: float = 1000.0
    collision_reward: float = -400.0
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

    def numbers(self) -> tuple[float, ...]:
        return self.scale, self.goal_reward, self.collision_reward

    @property
    def terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(dims, target, weights, angles)`` of :func:`distance_row`, as arrays ``(k,)``."""
        weights = self.weights or (1.0,) * len(self.dims)
        angles = [j in self.angle_dims for j in range(len(self.dims))]
        return (np.asarray(self.dims, np.int64), np.asarray(self.target, np.float64),
                np.asarray(weights, np.float64), np.asarray(angles, np.bool_))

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
        """``d(s)`` of one state ``(n,)``, by :func:`distance_row` in Python arithmetic (the single-env path)."""
        values = state.tolist() if type(state) is np.ndarray else [float(v) for v in state]
        return distance_row(values, *self._row_terms)

    @cached_property
    def _row_terms(self) -> tuple[tuple, ...]:
        dims, target, weights, angles = self.terms
        return tuple(dims.tolist()), tuple(target.tolist()), tuple(weights.tolist()), tuple(angles.tolist())
