"""TTRBatchedCar: the paper's car task for thousands of envs at once, stepped as torch tensors.

The GPU-ready counterpart of ``TTRCar-v0`` (same arena, layouts, start area, goal ``S_g``,
observation and outcome), without a physics engine: each env is a disk robot of radius
0.17 m with unicycle kinematics ``(x, y, theta)`` whose speed ``v`` and turn rate
``omega`` follow the commanded ones through a first-order lag (time constant ``lag``),
so the robot differs from the Dubins model of the TTR (it lags and can slow down or turn
in place), as the pybullet robot does. Collisions test the disk against every box; the
8 lidar ranges are exact ray-box intersections.

It is a ``gymnasium.vector.VectorEnv`` with ``SAME_STEP`` autoreset: the step that ends
an episode returns the reset observation, the real last one in ``info["final_obs"]``
(where ``info["_final_obs"]``), and ``info["is_success"]`` / ``info["collision"]``
describe the step that was taken. ``step_tensors`` gives the same step as tensors on the
env's device, for tensor-stepped learners.

Example:
    >>> env = BatchedCarEnv(num_envs=4)
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape
    (4, 13)
    >>> obs, reward, terminated, truncated, info = env.step(np.tile([1.0, 0.0], (4, 1)))
    >>> bool((obs[:, 3] > 0).all())    # the robots started to move forward
    True
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ttr_plugins.envs.car_layout import (
    ARENA,
    BODY_RADIUS,
    GOAL_LOWER,
    GOAL_UPPER,
    START_LOWER,
    START_UPPER,
    WALL_HEIGHT,
    WALL_THICKNESS,
    car_ttr_config,
    layout_obstacles,
)
from ttr_plugins.envs.geometry import walls

RAY_COUNT = 8
SPARSE_GOAL, SPARSE_COLLISION = 1000.0, -400.0


class BatchedCarEnv(VectorEnv):
    """``num_envs`` cars to the paper's goal region, sparse reward, 8-beam lidar, in torch.

    Args:
        num_envs: number of envs ``N``.
        device: torch device of the state tensors (``"cpu"``, ``"cuda"``).
        layout: ``"paper"``, ``"blocked"`` or ``"trap"`` (:mod:`ttr_plugins.envs.car_layout`).
        max_speed: bound on the commanded ``v`` (m/s), ``v`` in ``[0, max_speed]``.
        max_turn_rate: bound on the commanded ``|omega|`` (rad/s).
        dt: control period (s).
        substeps: integration steps per control period (collisions are tested at each).
        lag: time constant (s) of the first-order response of ``v`` and ``omega``.
        lidar_range: maximum lidar range (m).
        max_episode_steps: steps after which an episode is truncated.

    Attributes:
        state: ``(N, 5)`` tensor ``(x, y, theta, v, omega)``.
        boxes: ``(B, 4)`` tensor of ``(x_lo, y_lo, x_hi, y_hi)`` of obstacles and walls.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int = 16,
        device: str = "cpu",
        layout: str = "paper",
        max_speed: float = 1.0,
        max_turn_rate: float = 1.0,
        dt: float = 0.1,
        substeps: int = 2,
        lag: float = 0.1,
        lidar_range: float = 5.0,
        max_episode_steps: int = 400,
    ) -> None:
        import torch

        self.torch, self.device = torch, torch.device(device)
        self.num_envs, self.layout = int(num_envs), layout
        self.max_speed, self.max_turn_rate, self.dt, self.substeps, self.lag = max_speed, max_turn_rate, dt, substeps, lag
        self.lidar_range, self.max_episode_steps = lidar_range, max_episode_steps
        self.obstacles = layout_obstacles(layout)
        boxes = list(self.obstacles) + walls(ARENA[0], ARENA[1], WALL_THICKNESS, WALL_HEIGHT)
        self.boxes = torch.tensor([[*b.bounds((0, 1))[0], *b.bounds((0, 1))[1]] for b in boxes], dtype=torch.float64,
                                  device=self.device)
        self.single_action_space = spaces.Box(
            np.array([0.0, -max_turn_rate], dtype=np.float32), np.array([max_speed, max_turn_rate], dtype=np.float32)
        )
        low = np.array([-5.5, -5.5, -np.pi, -2 * max_speed, -4 * max_turn_rate] + [0.0] * RAY_COUNT, dtype=np.float32)
        high = np.array([5.5, 5.5, np.pi, 2 * max_speed, 4 * max_turn_rate] + [lidar_range] * RAY_COUNT, dtype=np.float32)
        self.single_observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._low = torch.as_tensor(low, dtype=torch.float64, device=self.device)
        self._high = torch.as_tensor(high, dtype=torch.float64, device=self.device)
        self._act_low = torch.as_tensor(self.single_action_space.low, dtype=torch.float64, device=self.device)
        self._act_high = torch.as_tensor(self.single_action_space.high, dtype=torch.float64, device=self.device)
        self._goal_lower = torch.as_tensor(GOAL_LOWER, dtype=torch.float64, device=self.device)
        self._goal_upper = torch.as_tensor(GOAL_UPPER, dtype=torch.float64, device=self.device)
        self._ray_angles = torch.arange(RAY_COUNT, dtype=torch.float64, device=self.device) * (2 * math.pi / RAY_COUNT)
        self.state = torch.zeros((self.num_envs, 5), dtype=torch.float64, device=self.device)
        self.episode_length = torch.zeros(self.num_envs, dtype=torch.long, device=self.device)
        self._generator = torch.Generator(device=self.device)
        self._generator.seed()

    # -- geometry ----------------------------------------------------------------------
    def _collides(self, xy: Any) -> Any:
        """True where the robot's disk at ``xy`` ``(N, 2)`` overlaps a box, bool ``(N,)``."""
        torch, b = self.torch, self.boxes
        nearest_x = torch.clamp(xy[:, None, 0], b[None, :, 0], b[None, :, 2])
        nearest_y = torch.clamp(xy[:, None, 1], b[None, :, 1], b[None, :, 3])
        gap2 = (xy[:, None, 0] - nearest_x) ** 2 + (xy[:, None, 1] - nearest_y) ** 2
        return (gap2 < BODY_RADIUS**2).any(1)

    def lidar(self, state: Any) -> Any:
        """Ranges ``(N, 8)`` along rays every 45 degrees from the heading, from the centre,
        in ``[BODY_RADIUS + 0.02, lidar_range]`` (as ``TTRCar-v0``'s ``rayTestBatch`` lidar)."""
        torch, b = self.torch, self.boxes
        angles = state[:, 2:3] + self._ray_angles[None]  # (N, R)
        dx, dy = torch.cos(angles), torch.sin(angles)
        dx = torch.where(dx.abs() < 1e-12, torch.full_like(dx, 1e-12), dx)[..., None]  # (N, R, 1)
        dy = torch.where(dy.abs() < 1e-12, torch.full_like(dy, 1e-12), dy)[..., None]
        ox, oy = state[:, 0, None, None], state[:, 1, None, None]
        tx1, tx2 = (b[None, None, :, 0] - ox) / dx, (b[None, None, :, 2] - ox) / dx  # (N, R, B)
        ty1, ty2 = (b[None, None, :, 1] - oy) / dy, (b[None, None, :, 3] - oy) / dy
        t_enter = torch.maximum(torch.minimum(tx1, tx2), torch.minimum(ty1, ty2))
        t_exit = torch.minimum(torch.maximum(tx1, tx2), torch.maximum(ty1, ty2))
        hit = (t_exit >= t_enter) & (t_exit >= 0)
        distance = torch.where(hit, t_enter.clamp(min=0.0), torch.full_like(t_enter, math.inf)).amin(-1)
        return distance.clamp(BODY_RADIUS + 0.02, self.lidar_range)

    def _observation(self, state: Any) -> Any:
        obs = self.torch.cat([state, self.lidar(state)], dim=1)
        return self.torch.minimum(self.torch.maximum(obs, self._low), self._high).float()

    def _sample_starts(self, count: int) -> Any:
        torch = self.torch
        u = torch.rand((count, 3), generator=self._generator, device=self.device, dtype=torch.float64)
        start = torch.zeros((count, 5), dtype=torch.float64, device=self.device)
        start[:, 0] = START_LOWER[0] + u[:, 0] * (START_UPPER[0] - START_LOWER[0])
        start[:, 1] = START_LOWER[1] + u[:, 1] * (START_UPPER[1] - START_LOWER[1])
        start[:, 2] = -math.pi + u[:, 2] * 2 * math.pi
        return start

    # -- gymnasium VectorEnv API ---------------------------------------------------------------
    def reset_tensors(self, *, seed: int | None = None) -> Any:
        """Reset every env; the observation ``(N, 13)`` as a float32 tensor."""
        if seed is not None:
            self._generator.manual_seed(int(seed))
        self.state = self._sample_starts(self.num_envs)
        self.episode_length.zero_()
        return self._observation(self.state)

    def reset(self, *, seed: int | list | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        if isinstance(seed, (list, tuple)):
            seed = seed[0]
        return self.reset_tensors(seed=seed).cpu().numpy(), {}

    def step_tensors(self, actions: Any) -> tuple[Any, Any, Any, Any, dict]:
        """One control step of every env, as tensors on the env's device.

        Args:
            actions: ``(N, 2)`` commanded ``(v, omega)``, clipped to the action space.

        Returns:
            ``(obs, reward, terminated, truncated, info)``; ``obs`` is the reset observation
            where an episode ended, ``info["final_obs"]`` the real last one, and
            ``info["terminal_state"]`` the last low-dimensional state ``(x, y, theta)``.
        """
        torch = self.torch
        command = torch.as_tensor(actions, dtype=torch.float64, device=self.device).reshape(self.num_envs, 2)
        command = torch.minimum(torch.maximum(command, self._act_low), self._act_high)
        h = self.dt / self.substeps
        blend = min(1.0, h / self.lag) if self.lag > 0 else 1.0
        s = self.state.clone()
        collided = torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)
        for _ in range(self.substeps):
            s[:, 3:5] += blend * (command - s[:, 3:5])
            s[:, 0] += h * s[:, 3] * torch.cos(s[:, 2])
            s[:, 1] += h * s[:, 3] * torch.sin(s[:, 2])
            s[:, 2] = torch.remainder(s[:, 2] + h * s[:, 4] + math.pi, 2 * math.pi) - math.pi
            collided |= self._collides(s[:, :2])
        pose = s[:, :3]
        in_goal = ((pose >= self._goal_lower) & (pose <= self._goal_upper)).all(1)
        success = in_goal & ~collided
        reward = torch.where(collided, SPARSE_COLLISION, torch.where(success, SPARSE_GOAL, 0.0))
        self.episode_length += 1
        terminated = collided | success
        truncated = (self.episode_length >= self.max_episode_steps) & ~terminated
        done = terminated | truncated
        final_obs = self._observation(s)
        info = {"is_success": success, "collision": collided, "terminal_state": pose.clone(),
                "final_obs": final_obs, "_final_obs": done}
        if bool(done.any()):
            s[done] = self._sample_starts(int(done.sum()))
            self.episode_length[done] = 0
        self.state = s
        obs = torch.where(done[:, None], self._observation(s), final_obs)
        return obs, reward, terminated, truncated, info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        obs, reward, terminated, truncated, info = self.step_tensors(actions)
        info = {key: value.cpu().numpy() for key, value in info.items()}
        return obs.cpu().numpy(), reward.cpu().numpy(), terminated.cpu().numpy(), truncated.cpu().numpy(), info

    def low_dim_state(self) -> np.ndarray:
        """The TTR states ``(x, y, theta)`` of every env, shape ``(N, 3)``."""
        return self.state[:, :3].cpu().numpy()

    def ttr_config(self, shape: tuple[int, int, int] = (81, 81, 48), inflate: float | None = None) -> dict:
        """The TTR config of this env's layout (the same as ``TTRCar-v0``'s for that layout)."""
        return car_ttr_config(self.layout, shape, self.max_speed, self.max_turn_rate, inflate)
