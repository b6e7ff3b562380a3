"""TTRPoint-v0: a point robot that must reach a small disk; the smallest goal-reaching task.

The robot moves with velocity commands, ``s' = s + dt * clip(a, -1, 1)`` (speed capped at
``max_speed``), in the square ``[-1, 1]^2``. The env's own reward is the paper's sparse
reward: +1000 on reaching the goal disk, -400 on leaving the square (a collision with
the wall), 0 otherwise. Its exact approximate model is ``isotropic`` with ``dim=2``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class PointGoalEnv(gym.Env):
    """Point robot to goal disk, sparse reward.

    Observation: ``(x, y)``; action: velocity ``(v_x, v_y)`` in ``[-1, 1]^2``.
    ``info`` has ``is_success`` and ``collision``.

    Args:
        goal: centre of the goal disk.
        goal_radius: its radius.
        max_speed: speed cap.
        dt: time step.
        start_low: the start box's lower corner.
        start_high: its upper corner.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        goal: tuple[float, float] = (0.6, 0.6),
        goal_radius: float = 0.15,
        max_speed: float = 1.0,
        dt: float = 0.1,
        start_low: tuple[float, float] = (-0.9, -0.9),
        start_high: tuple[float, float] = (-0.5, -0.5),
    ) -> None:
        self.goal = np.asarray(goal, dtype=np.float64)
        self.goal_radius, self.max_speed, self.dt = goal_radius, max_speed, dt
        self.start_low, self.start_high = np.asarray(start_low), np.asarray(start_high)
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.state = np.zeros(2)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.state = self.np_random.uniform(self.start_low, self.start_high)
        return self.state.astype(np.float32), {"is_success": False, "collision": False}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        v = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        speed = np.linalg.norm(v)
        if speed > self.max_speed:
            v = v * self.max_speed / speed
        self.state = self.state + self.dt * v
        success = bool(np.linalg.norm(self.state - self.goal) <= self.goal_radius)
        collision = bool(np.any(np.abs(self.state) > 1.0))
        if collision:
            self.state = np.clip(self.state, -1.0, 1.0)
        reward = 1000.0 if success else (-400.0 if collision else 0.0)
        return self.state.astype(np.float32), reward, success or collision, False, {"is_success": success, "collision": collision}
