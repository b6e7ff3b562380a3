"""Goal-conditioned envs: one TTR in the goal's frame, or one TTR per goal.

gymnasium's ``GoalEnv`` convention draws a new goal every episode (``obs["desired_goal"]``).
A TTR is solved for one goal set, so there are two ways to serve every goal
(``goal_conditioned`` in the config, :class:`~ttr_adapters.config.GoalConditionSpec`):

* **goal frame** (:func:`to_goal_frame`): if the model's dynamics do not change when the
  state is translated along the goal's axes (and, for planar poses, rotated about the
  goal), then phi_g(s) = phi_0(s - g): the TTR of the goal at the origin, read at the state
  relative to the goal, serves every goal (Eq. (HJ_PDE) is unchanged by the substitution).
  :func:`check_goal_frame` tests that condition on the model before anything is solved.
* **per goal** (:class:`PerGoalTTR`): otherwise (obstacles fixed in the world, dynamics
  that depend on position) each goal gets its own solve, cached in memory and on disk.
  The state then carries the goal in extra columns, ``(N, n + k)``, so the reward stays a
  pure function of its input.
"""

from __future__ import annotations

import logging
import time
from collections import OrderedDict
from typing import Any

import numpy as np

from ttr_adapters.config import EnvTTRConfig, GoalConditionSpec
from ttr_core.errors import ConfigError
from ttr_core.pipeline import TTRProblem

logger = logging.getLogger(__name__)


def to_goal_frame(states: np.ndarray, goals: np.ndarray, spec: GoalConditionSpec) -> np.ndarray:
    """The states relative to their goals: ``s - g`` on the goal's axes, rotated into the goal's frame.

    Args:
        states: world-frame states ``(n,)`` or ``(N, n)``.
        goals: goals ``(k,)`` or ``(N, k)``, component ``j`` on state axis ``spec.goal_axes[j]``.
        spec: the ``goal_conditioned`` section.

    Returns:
        The relative states, the shape of ``states``. With ``rotation: [x, y, heading]``,
        ``(x', y') = R(-g_heading) (x - g_x, y - g_y)`` and ``heading' = heading - g_heading``.
    """
    relative = np.array(states, dtype=float, copy=True)
    goals = np.asarray(goals, dtype=float)
    axes = spec.goal_axes
    relative[..., axes] -= goals
    if spec.rotation is not None:
        ix, iy, ih = spec.rotation
        angle = goals[..., axes.index(ih)]
        c, s = np.cos(angle), np.sin(angle)
        dx, dy = relative[..., ix].copy(), relative[..., iy].copy()
        relative[..., ix] = c * dx + s * dy
        relative[..., iy] = -s * dx + c * dy
    return relative


def check_goal_frame(problem: TTRProblem, spec: GoalConditionSpec, samples: int = 256, seed: int = 0) -> None:
    """Check that one TTR in the goal's frame serves every goal: no obstacles, an invariant model.

    Translation along each goal axis (other than the rotation's heading) must leave
    ``f(s, a)`` unchanged, read from the model's ``state_dependence()`` where it is known and
    tested on ``samples`` random states and controls otherwise. A ``rotation`` must commute
    with ``f``: rotating the pose rotates the planar velocity and leaves the rest unchanged.

    Raises:
        ConfigError: field ``goal_conditioned.mode``, naming the axis or the obstacles, and
            pointing to ``mode: per_goal``.
    """
    model, grid = problem.model, problem.grid
    n = model.state_dim
    axes = spec.goal_axes
    if max(axes) >= n:
        raise ConfigError(f"goal_conditioned.axes: axis {max(axes)} is beyond the model's {n} state dimensions",
                          field="goal_conditioned.axes", value=axes)
    fix = "use mode: per_goal, which solves one TTR per goal"
    if problem.obstacles is not None:
        raise ConfigError(f"goal_conditioned.mode: goal_frame cannot keep obstacles fixed in the world while the goal "
                          f"moves; {fix}", field="goal_conditioned.mode", value="goal_frame")
    rng = np.random.default_rng(seed)
    lower, upper = np.asarray(grid.lower, float), np.asarray(grid.upper, float)
    states = rng.uniform(lower, upper, size=(samples, n))
    lo, hi = (np.broadcast_to(np.asarray(b, float), (model.control_dim,)) for b in model.control_bounds)
    controls = rng.uniform(lo, hi, size=(samples, model.control_dim))
    f = np.asarray(model.f(states, controls), dtype=float)
    heading = spec.rotation[2] if spec.rotation is not None else None
    depends = model.state_dependence()
    for axis in axes:
        if axis == heading:
            continue
        if depends is not None:
            invariant = axis not in depends
        else:
            shifted = states.copy()
            shifted[:, axis] += rng.uniform(-1, 1, samples) * (upper[axis] - lower[axis])
            invariant = np.allclose(model.f(shifted, controls), f, rtol=1e-7, atol=1e-9)
        if not invariant:
            raise ConfigError(f"goal_conditioned.mode: goal_frame needs dynamics that do not depend on state axis "
                              f"{axis}, but {type(model).__name__} does; {fix}",
                              field="goal_conditioned.mode", value="goal_frame")
    if spec.rotation is not None:
        ix, iy, ih = spec.rotation
        alpha = rng.uniform(-np.pi, np.pi, samples)
        c, s = np.cos(alpha), np.sin(alpha)
        rotated = states.copy()
        rotated[:, ix] = c * states[:, ix] - s * states[:, iy]
        rotated[:, iy] = s * states[:, ix] + c * states[:, iy]
        rotated[:, ih] = states[:, ih] + alpha
        expected = f.copy()
        expected[:, ix] = c * f[:, ix] - s * f[:, iy]
        expected[:, iy] = s * f[:, ix] + c * f[:, iy]
        if not np.allclose(model.f(rotated, controls), expected, rtol=1e-7, atol=1e-9):
            raise ConfigError(f"goal_conditioned.rotation: {type(model).__name__}'s dynamics change when the pose "
                              f"(axes {spec.rotation}) is rotated; drop rotation or {fix}",
                              field="goal_conditioned.rotation", value=spec.rotation)


class PerGoalTTR:
    """One TTR per goal, solved on first sight and cached; reads states with their goals ``(N, n + k)``.

    Args:
        config: the env config; its ``goal`` set, around the origin, is moved onto each goal.
        spec: the ``goal_conditioned`` section (``mode: per_goal``).

    Attributes:
        solves: ``(goal, seconds)`` of every TTR obtained (from the cache: a short time).
    """

    def __init__(self, config: EnvTTRConfig, spec: GoalConditionSpec) -> None:
        self.config, self.spec = config, spec
        self.base = TTRProblem.from_config(config)
        self.state_dim = self.base.model.state_dim
        self.grid = self.base.grid
        self._resolution = np.broadcast_to(np.asarray(spec.resolution, dtype=float), (len(spec.goal),))
        self._problems: OrderedDict[tuple, tuple[Any, Any]] = OrderedDict()
        self.solves: list[tuple[tuple, float]] = []
        if config.goal.type not in ("box", "ball"):
            raise ConfigError(f"goal_conditioned.mode: per_goal moves a box or ball goal onto each goal; the goal is "
                              f"a {config.goal.type}", field="goal.type", value=config.goal.type)

    def rounded(self, goals: np.ndarray) -> np.ndarray:
        """Goals ``(k,)`` or ``(N, k)`` rounded to the resolution (exact where it is 0)."""
        res, goals = self._resolution, np.asarray(goals, dtype=float)
        return np.where(res > 0, np.round(goals / np.where(res > 0, res, 1)) * res, goals)

    def key(self, goal: np.ndarray) -> tuple:
        """The cache key of ``goal`` ``(k,)``: rounded to the resolution."""
        return tuple(float(v) for v in self.rounded(goal))

    def for_goal(self, goal: np.ndarray) -> tuple[Any, Any]:
        """``(ttr, goal_set)`` of ``goal`` ``(k,)``, solving (or loading) it the first time."""
        key = self.key(goal)
        if key in self._problems:
            self._problems.move_to_end(key)
            return self._problems[key]
        start = time.perf_counter()
        problem = TTRProblem.from_config(self.config.model_copy(update={"goal": self._moved_goal(key)}))
        ttr, cached = problem.solve_cached()
        seconds = time.perf_counter() - start
        self.solves.append((key, seconds))
        logger.info("TTR for goal %s %s in %.2f s", key, "loaded from the cache" if cached else "solved", seconds)
        self._problems[key] = (ttr, problem.goal)
        if len(self._problems) > self.spec.max_goals:
            self._problems.popitem(last=False)
        return self._problems[key]

    def _moved_goal(self, goal: tuple) -> Any:
        """The config's goal section moved by ``goal`` on the goal's axes."""
        spec = self.config.goal
        dims = list(spec.dims) or list(range(self.state_dim))
        offsets = np.zeros(len(dims))
        for value, axis in zip(goal, self.spec.goal_axes, strict=True):
            if axis in dims:
                offsets[dims.index(axis)] = value
        if spec.type == "ball":
            return spec.model_copy(update={"center": list(np.asarray(spec.center) + offsets)})
        return spec.model_copy(update={"lower": list(np.asarray(spec.lower) + offsets),
                                       "upper": list(np.asarray(spec.upper) + offsets)})

    def groups(self, states: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, tuple[Any, Any]]]:
        """The rows of states with goals ``(N, n + k)`` by goal: ``(row indices, states (m, n), (ttr, goal set))``."""
        states = np.atleast_2d(np.asarray(states, dtype=float))
        n = self.state_dim
        goals = self.rounded(states[:, n:])  # one group per TTR, not per raw goal
        if not len(goals):
            return []
        unique, inverse = np.unique(goals, axis=0, return_inverse=True)
        return [(np.flatnonzero(inverse.ravel() == i), states[inverse.ravel() == i, :n], self.for_goal(g))
                for i, g in enumerate(unique)]

    def evaluate(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """phi and the outside flags of states with goals ``(N, n + k)``, each ``(N,)``."""
        states = np.atleast_2d(np.asarray(states, dtype=float))
        phi, outside = np.empty(len(states)), np.zeros(len(states), dtype=bool)
        for rows, part, (ttr, _) in self.groups(states):
            phi[rows], outside[rows] = ttr.evaluate(part)
        return phi, outside

    def evaluate_one(self, state: np.ndarray) -> tuple[float, bool]:
        """phi and the outside flag of one state with its goal ``(n + k,)``."""
        ttr, _ = self.for_goal(np.asarray(state[self.state_dim:]))
        return ttr.evaluate_one(np.asarray(state[: self.state_dim], dtype=float))

    def one_state_function(self) -> Any:
        """``state -> (phi, outside)`` for one state with its goal: :meth:`evaluate_one` (each goal
        has its own TTR, so there is no single compiled lookup to hand out)."""
        return self.evaluate_one


class PerGoalRegion:
    """The goal set of each row's own goal, for states with goals ``(N, n + k)`` (a ``Set``'s membership API)."""

    def __init__(self, ttrs: PerGoalTTR) -> None:
        self.ttrs = ttrs

    def contains(self, states: np.ndarray, grid: Any = None) -> np.ndarray:
        states = np.atleast_2d(np.asarray(states, dtype=float))
        flags = np.zeros(len(states), dtype=bool)
        for rows, part, (_, goal_set) in self.ttrs.groups(states):
            flags[rows] = goal_set.contains(part, self.ttrs.grid)
        return flags

    def contains_one(self, state: np.ndarray, grid: Any = None) -> bool:
        return bool(self.contains(np.asarray(state)[None])[0])

    def membership(self, grid: Any = None) -> Any:
        """``state (n,) -> bool`` (as :meth:`ttr_core.problem.sets.Set.membership`)."""
        return lambda state: self.contains_one(state, grid)
