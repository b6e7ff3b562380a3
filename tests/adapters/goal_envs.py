"""A small goal-conditioned gymnasium env for the tests (gymnasium's GoalEnv observation keys)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np


class GoalPoint(gym.Env):
    """A point (or a pose) that moves by its action; each episode draws a goal from ``goals`` plus noise.

    Observation: ``{"observation": s (n,), "achieved_goal": s (n,), "desired_goal": g (n,)}``.
    """

    def __init__(self, dim: int = 2, goals: list | None = None, noise: float = 0.0, spread: float = 0.8,
                 step_size: float = 0.05) -> None:
        self.dim, self.noise, self.spread, self.step_size = dim, noise, spread, step_size
        self.goals = np.asarray(goals, dtype=float) if goals is not None else None
        box = gym.spaces.Box(-5.0, 5.0, (dim,), dtype=np.float64)
        self.observation_space = gym.spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = gym.spaces.Box(-1.0, 1.0, (dim,), dtype=np.float64)

    def _obs(self) -> dict:
        return {"observation": self.s.copy(), "achieved_goal": self.s.copy(), "desired_goal": self.g.copy()}

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        self.s = rng.uniform(-self.spread, self.spread, self.dim)
        if self.goals is None:
            self.g = rng.uniform(-self.spread, self.spread, self.dim)
        else:
            self.g = self.goals[rng.integers(len(self.goals))] + rng.uniform(-self.noise, self.noise, self.dim)
        return self._obs(), {}

    def step(self, action: np.ndarray) -> tuple[dict, float, bool, bool, dict]:
        self.s = self.s + self.step_size * np.clip(action, -1, 1)
        distance = float(np.linalg.norm(self.s[:2] - self.g[:2]))
        return self._obs(), -distance, False, False, {"is_success": distance < 0.1}
