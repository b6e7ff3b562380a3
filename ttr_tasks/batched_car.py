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

import functools
import math
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ttr_core.jit import compile_notice
from ttr_tasks import layout_barrier
from ttr_tasks.batched_car_geometry import disk_collides, lidar_ranges
from ttr_tasks.batched_car_kernels import (
    observe_kernel,
    ray_rotations,
    reset_kernel,
    step_kernel,
)
from ttr_tasks.car_layout import (
    ARENA,
    BODY_RADIUS,
    CAR_SITE,
    GOAL_LOWER,
    GOAL_UPPER,
    START_LOWER,
    START_UPPER,
    car_layout,
    car_ttr_config,
)

RAY_COUNT = 8
_WARM_DTYPES: set[str] = set()
SPARSE_GOAL, SPARSE_COLLISION = 1000.0, -400.0


def _numpy_copy(tensor: Any) -> Any:
    """A CPU tensor's copy made by numpy on this thread. Not ``Tensor.clone``: torch splits a large copy over
    its intra-op threads, which on cores busy with training wait for each other (3x slower steps at 4,096
    envs under load, ``benchmarks/batched_env.py --load 2``)."""
    import torch

    return torch.from_numpy(tensor.numpy().copy())


class BatchedCarEnv(VectorEnv):
    """``num_envs`` cars to the paper's goal region, sparse reward, 8-beam lidar, in torch.

    Args:
        num_envs: number of envs ``N``.
        device: torch device of the state tensors (``"cpu"``, ``"cuda"``).
        layout: ``"paper"``, ``"blocked"`` or ``"trap"`` (:mod:`ttr_tasks.car_layout`), or
            data: a list of boxes ``[{lower: [x, y], upper: [x, y]}, ...]`` or
            ``{generator: NAME, seed: N}`` (:mod:`ttr_tasks.layouts`), checked here.
        max_speed: bound on the commanded ``v`` (m/s), ``v`` in ``[0, max_speed]``.
        max_turn_rate: bound on the commanded ``|omega|`` (rad/s).
        dt: control period (s).
        substeps: integration steps per control period (collisions are tested at each).
        lag: time constant (s) of the first-order response of ``v`` and ``omega``.
        lidar_range: maximum lidar range (m).
        max_episode_steps: steps after which an episode is truncated.
        dtype: ``"float32"`` (the default, as GPU simulators use) or ``"float64"`` for the
            state and the geometry.
        backend: how a step is computed: ``"torch"`` (tensor operations, any device),
            ``"numba"`` (fused compiled loops, CPU only,
            :mod:`~ttr_tasks.batched_car_kernels`) or ``"auto"`` (the default:
            numba on the CPU, torch elsewhere). Both give the same steps.

    Attributes:
        state: ``(N, 5)`` tensor ``(x, y, theta, v, omega)``.
        boxes: ``(B, 4)`` tensor of ``(x_lo, y_lo, x_hi, y_hi)`` of the layout's obstacles
            (the arena's walls are tested analytically, as the inside of ``ARENA``).
        stratum: ``"open"`` or ``"blocked"``: whether the straight line from the start area's
            centre to the goal misses every box.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}
    start_area = (tuple(START_LOWER[:2]), tuple(START_UPPER[:2]))
    """Where episodes start: ``(lower, upper)`` of the positions ((x, y) for the cars, (x, z) for the quadrotor)."""

    def __init__(
        self,
        num_envs: int = 16,
        device: str = "cpu",
        layout: Any = "paper",
        max_speed: float = 1.0,
        max_turn_rate: float = 1.0,
        dt: float = 0.1,
        substeps: int = 2,
        lag: float = 0.1,
        lidar_range: float = 5.0,
        max_episode_steps: int = 400,
        dtype: str = "float32",
        backend: str = "auto",
    ) -> None:
        import torch

        if dtype not in ("float32", "float64"):
            raise ValueError(f"dtype={dtype!r} is not supported; use 'float32' or 'float64'")
        self.torch, self.device, self.dtype = torch, torch.device(device), getattr(torch, dtype)
        if backend not in ("auto", "torch", "numba"):
            raise ValueError(f"backend={backend!r} is not a backend; use 'auto', 'torch' or 'numba'")
        if backend == "numba" and self.device.type != "cpu":
            raise ValueError(f"backend='numba' runs on the CPU only, not on device={device!r}; use 'torch' or 'auto'")
        self.backend = ("numba" if self.device.type == "cpu" else "torch") if backend == "auto" else backend
        self.num_envs, self.layout = int(num_envs), layout
        self.max_speed, self.max_turn_rate, self.dt, self.substeps, self.lag = max_speed, max_turn_rate, dt, substeps, lag
        self.lidar_range, self.max_episode_steps = lidar_range, max_episode_steps
        self._layout = resolved = car_layout(layout)  # resolved (generated, checked) once
        self.obstacles, self.stratum = resolved.obstacles, resolved.stratum
        self.boxes = torch.tensor([[*b.bounds((0, 1))[0], *b.bounds((0, 1))[1]] for b in self.obstacles],
                                  dtype=self.dtype, device=self.device).reshape(-1, 4)
        self.single_action_space = spaces.Box(
            np.array([0.0, -max_turn_rate], dtype=np.float32), np.array([max_speed, max_turn_rate], dtype=np.float32)
        )
        low = np.array([-5.5, -5.5, -np.pi, -2 * max_speed, -4 * max_turn_rate] + [0.0] * RAY_COUNT, dtype=np.float32)
        high = np.array([5.5, 5.5, np.pi, 2 * max_speed, 4 * max_turn_rate] + [lidar_range] * RAY_COUNT, dtype=np.float32)
        self.single_observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._low = torch.as_tensor(low, dtype=self.dtype, device=self.device)
        self._high = torch.as_tensor(high, dtype=self.dtype, device=self.device)
        self._act_low = torch.as_tensor(self.single_action_space.low, dtype=self.dtype, device=self.device)
        self._act_high = torch.as_tensor(self.single_action_space.high, dtype=self.dtype, device=self.device)
        self._goal_lower = torch.as_tensor(GOAL_LOWER, dtype=self.dtype, device=self.device)
        self._goal_upper = torch.as_tensor(GOAL_UPPER, dtype=self.dtype, device=self.device)
        self._ray_angles = torch.arange(RAY_COUNT, dtype=self.dtype, device=self.device) * (2 * math.pi / RAY_COUNT)
        start_lower = [START_LOWER[0], START_LOWER[1], -math.pi]
        self._start_lower = torch.tensor(start_lower, dtype=self.dtype, device=self.device)
        self._start_span = torch.tensor([START_UPPER[0], START_UPPER[1], math.pi], dtype=self.dtype,
                                        device=self.device) - self._start_lower
        self._arena = np.array([*ARENA[0], *ARENA[1]], dtype=float)
        self._ray_cos, self._ray_sin = ray_rotations(RAY_COUNT)
        self.state = torch.zeros((self.num_envs, 5), dtype=self.dtype, device=self.device)
        self.episode_length = torch.zeros(self.num_envs, dtype=torch.long, device=self.device)
        self._generator = torch.Generator(device=self.device)
        self._generator.seed()
        if self.backend == "numba" and dtype not in _WARM_DTYPES:
            with compile_notice(f"the batched car's {dtype} step kernels"):
                self._warm_kernels()
            _WARM_DTYPES.add(dtype)

    def _warm_kernels(self) -> None:
        """Compile (or load from numba's disk cache) the kernels for this dtype, on a scratch copy of one env."""
        scratch = BatchedCarEnv.__new__(BatchedCarEnv)
        scratch.__dict__.update(self.__dict__)
        scratch.num_envs = 1
        scratch.state = self.torch.zeros((1, 5), dtype=self.dtype)
        scratch.episode_length = self.torch.full((1,), self.max_episode_steps, dtype=self.torch.long)
        scratch._observation(scratch.state)
        scratch.step_tensors(self.torch.zeros((1, 2), dtype=self.dtype))  # truncates: runs the other two kernels

    # -- geometry (the torch path; the numba kernels inline the same tests) ---------------
    def _collides(self, xy: Any) -> Any:
        """True where the robot's disk at ``xy`` ``(N, 2)`` overlaps a box or leaves the arena, bool ``(N,)``."""
        return disk_collides(self.torch, xy, self.boxes)

    def lidar(self, state: Any) -> Any:
        """Ranges ``(N, 8)`` along rays every 45 degrees from the heading (:func:`~ttr_tasks.batched_car_geometry.lidar_ranges`)."""
        return lidar_ranges(self.torch, state, self.boxes, self._ray_angles, self.lidar_range)

    def _observation(self, state: Any) -> Any:
        if self.backend == "numba":
            obs = np.empty((len(state), 5 + RAY_COUNT), dtype=np.float32)
            observe_kernel(state.contiguous().numpy(), *self._sensor()[:2], self.boxes.numpy(), self._arena,
                           *self._sensor()[2:], obs)
            return self.torch.from_numpy(obs)
        obs = self.torch.cat([state, self.lidar(state)], dim=1)
        return self.torch.minimum(self.torch.maximum(obs, self._low), self._high).to(self.torch.float32)

    def _sample_starts(self, count: int) -> Any:
        torch = self.torch
        u = torch.rand((count, 3), generator=self._generator, device=self.device, dtype=self.dtype)
        start = torch.zeros((count, 5), dtype=self.dtype, device=self.device)
        start[:, :3] = self._start_lower + u * self._start_span  # (x, y) in the start area, theta in [-pi, pi)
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
        command = torch.as_tensor(actions, dtype=self.dtype, device=self.device).reshape(self.num_envs, 2)
        if self.backend == "numba":
            s, outcome, final_obs, pose = self._step_numba(command.contiguous())
        else:
            s, outcome, final_obs, pose = self._step_torch(command)
        reward, collided, success, terminated, truncated = outcome
        done = terminated | truncated
        info = {"is_success": success, "collision": collided, "terminal_state": pose,
                "final_obs": final_obs, "_final_obs": done}
        obs = final_obs
        reset = done.nonzero().squeeze(1)
        if len(reset):  # only the reset envs need a new observation
            starts = self._sample_starts(len(reset))
            if self.backend == "numba":
                obs = _numpy_copy(final_obs)
                reset_kernel(s.numpy(), reset.numpy(), starts.numpy(), self.episode_length.numpy(), self._sensor(),
                             self.boxes.numpy(), self._arena, obs.numpy())
            else:
                s[reset] = starts
                self.episode_length[reset] = 0
                obs = final_obs.clone()
                obs[reset] = self._observation(s[reset])
        self.state = s
        return obs, reward, terminated, truncated, info

    def _step_torch(self, command: Any) -> tuple[Any, tuple, Any, Any]:
        """The step as tensor operations: ``(state, outcome, final_obs, pose)`` (as :func:`step_kernel`)."""
        torch = self.torch
        command = torch.minimum(torch.maximum(command, self._act_low), self._act_high)
        h, blend = self._substep()
        s = self.state.clone()
        collided = torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)
        for _ in range(self.substeps):
            s[:, 3:5] += blend * (command - s[:, 3:5])
            s[:, 0] += h * s[:, 3] * torch.cos(s[:, 2])
            s[:, 1] += h * s[:, 3] * torch.sin(s[:, 2])
            s[:, 2] = torch.remainder(s[:, 2] + h * s[:, 4] + math.pi, 2 * math.pi) - math.pi
            collided |= self._collides(s[:, :2])
        in_goal = ((s[:, :3] >= self._goal_lower) & (s[:, :3] <= self._goal_upper)).all(1)
        terminated = collided | in_goal
        self.episode_length += 1
        truncated = (self.episode_length >= self.max_episode_steps) & ~terminated
        reward = torch.where(collided, SPARSE_COLLISION, torch.where(in_goal, SPARSE_GOAL, 0.0))
        outcome = (reward, collided, in_goal & ~collided, terminated, truncated)
        return s, outcome, self._observation(s), s[:, :3].clone()

    def _step_numba(self, command: Any) -> tuple[Any, tuple, Any, Any]:
        """The same step in one compiled loop (:func:`~ttr_tasks.batched_car_kernels.step_kernel`)."""
        torch, n = self.torch, self.num_envs
        s = _numpy_copy(self.state)
        outcome = (torch.empty(n, dtype=torch.float32), *(torch.empty(n, dtype=torch.bool) for _ in range(4)))
        final_obs = torch.empty((n, 5 + RAY_COUNT), dtype=torch.float32)
        pose = torch.empty((n, 3), dtype=self.dtype)
        h, blend = self._substep()
        world = (self.boxes.numpy(), self._arena, BODY_RADIUS, h, blend, self.substeps, self._act_low.numpy(),
                 self._act_high.numpy(), self._goal_lower.numpy(), self._goal_upper.numpy(), self.max_episode_steps,
                 SPARSE_GOAL, SPARSE_COLLISION)
        step_kernel(s.numpy(), command.numpy(), world, self._sensor(), self.episode_length.numpy(),
                    tuple(t.numpy() for t in outcome), final_obs.numpy(), pose.numpy())
        return s, outcome, final_obs, pose

    def _substep(self) -> tuple[float, float]:
        """The substep length ``h`` and the lag's blend factor ``min(1, h / lag)``."""
        h = self.dt / self.substeps
        return h, (min(1.0, h / self.lag) if self.lag > 0 else 1.0)

    def _sensor(self) -> tuple:
        return self._ray_cos, self._ray_sin, BODY_RADIUS + 0.02, self.lidar_range, self._low.numpy(), self._high.numpy()

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        obs, reward, terminated, truncated, info = self.step_tensors(actions)
        info = {key: value.cpu().numpy() for key, value in info.items()}
        return obs.cpu().numpy(), reward.cpu().numpy(), terminated.cpu().numpy(), truncated.cpu().numpy(), info

    def low_dim_state(self) -> np.ndarray:
        """The TTR states ``(x, y, theta)`` of every env, shape ``(N, 3)``."""
        return self.state[:, :3].cpu().numpy()

    @functools.cached_property
    def distance_barrier(self) -> float:
        """How far (m) following the distance to the goal must climb back up in this layout
        (:mod:`ttr_tasks.layout_barrier`; the ``trap`` stratum of the benchmark), on first use."""
        return layout_barrier.distance_barrier(self.obstacles, CAR_SITE).barrier

    def ttr_config(self, shape: tuple[int, int, int] = (81, 81, 48), inflate: float | None = None) -> dict:
        """The TTR config of this env's layout (the same as ``TTRCar-v0``'s for that layout)."""
        return car_ttr_config(self._layout, shape, self.max_speed, self.max_turn_rate, inflate)
