"""Compiled CPU kernels of the torch-batched car: one fused loop per env instead of ~200 tensor ops.

On the CPU, torch spends most of a small step in dispatch and in broadcasting
(``(N, 8, B)`` ray-box tensors), about 4 to 15 ms per step at 4096 envs on these
machines. These numba kernels do the same arithmetic per env in one pass, on the env's
own tensors (``tensor.numpy()`` shares their memory), serially: a busy machine's cores
never wait for threads. :class:`~ttr_tasks.batched_car.BatchedCarEnv` uses them
for CPU tensors (``backend="auto"``) and its torch code on other devices;
``tests/tasks/test_batched_car.py`` checks that both give the same steps.

The model is the env's: per substep of length ``h``, the first-order lag
``(v, omega) += blend * (command - (v, omega))``, then the unicycle
``x += h v cos(theta)``, ``y += h v sin(theta)``, ``theta += h omega`` (wrapped to
``[-pi, pi)``), then the disk-versus-boxes and disk-versus-arena collision test.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, fastmath=True)
def _disk_collides(x, y, radius, arena, boxes):  # noqa: ANN001, ANN202
    """Whether the disk of ``radius`` at ``(x, y)`` leaves ``arena`` ``(4,)`` = ``(x0, y0, x1, y1)``
    or overlaps a box of ``boxes`` ``(B, 4)`` = ``(x_lo, y_lo, x_hi, y_hi)``."""
    if x < arena[0] + radius or x > arena[2] - radius or y < arena[1] + radius or y > arena[3] - radius:
        return True
    for b in range(boxes.shape[0]):
        nx = min(max(x, boxes[b, 0]), boxes[b, 2])
        ny = min(max(y, boxes[b, 1]), boxes[b, 3])
        if (x - nx) ** 2 + (y - ny) ** 2 < radius * radius:
            return True
    return False


@numba.njit(cache=True, fastmath=True)
def _observe_row(state, i, ray_cos, ray_sin, boxes, arena, range_min, range_max, low, high, obs, row, scratch):  # noqa: ANN001, ANN202
    """Write the observation of ``state[i]`` into ``obs[row]`` (see :func:`observe_kernel`).

    The loops over rays are innermost and branch-free, so they compile to vector instructions.
    """
    n_rays = ray_cos.shape[0]
    x, y = state[i, 0], state[i, 1]
    c0, s0 = math.cos(state[i, 2]), math.sin(state[i, 2])
    for d in range(5):
        obs[row, d] = min(max(state[i, d], low[d]), high[d])
    inv_dx, inv_dy, distance = scratch[0], scratch[1], scratch[2]
    for k in range(n_rays):
        dx = c0 * ray_cos[k] - s0 * ray_sin[k]
        dy = s0 * ray_cos[k] + c0 * ray_sin[k]
        inv_dx[k] = 1.0 / dx if abs(dx) > 1e-12 else 1e12
        inv_dy[k] = 1.0 / dy if abs(dy) > 1e-12 else 1e12
        distance[k] = min(((arena[2] if inv_dx[k] > 0 else arena[0]) - x) * inv_dx[k],
                          ((arena[3] if inv_dy[k] > 0 else arena[1]) - y) * inv_dy[k])
    for b in range(boxes.shape[0]):
        lo_x, hi_x, lo_y, hi_y = boxes[b, 0] - x, boxes[b, 2] - x, boxes[b, 1] - y, boxes[b, 3] - y
        for k in range(n_rays):
            tx1, tx2 = lo_x * inv_dx[k], hi_x * inv_dx[k]
            ty1, ty2 = lo_y * inv_dy[k], hi_y * inv_dy[k]
            t_enter = max(min(tx1, tx2), min(ty1, ty2))
            t_exit = min(max(tx1, tx2), max(ty1, ty2))
            hit = (t_exit >= t_enter) & (t_exit >= 0.0)
            distance[k] = min(distance[k], t_enter if hit else np.inf)
    for k in range(n_rays):
        obs[row, 5 + k] = min(max(min(max(distance[k], range_min), range_max), low[5 + k]), high[5 + k])


@numba.njit(cache=True, fastmath=True)
def observe_kernel(state, ray_cos, ray_sin, boxes, arena, range_min, range_max, low, high, obs):  # noqa: ANN001, ANN201
    """The observation ``(state, lidar)`` of every env, clipped to ``[low, high]``.

    Each ray leaves the centre at the heading plus a fixed angle (``ray_cos``, ``ray_sin``
    ``(R,)``: its rotation); it hits the arena's inner face at
    ``min((wall_x - x) / dx, (wall_y - y) / dy)`` over the walls it points at, and each
    box at the slab test's entry distance. Ranges are clipped to ``[range_min, range_max]``.

    Args:
        state: ``(N, 5)``; boxes ``(B, 4)``; arena ``(4,)``.
        low, high: ``(5 + R,)`` bounds of the observation.
        obs: out, ``(N, 5 + R)``.
    """
    scratch = np.empty((3, ray_cos.shape[0]))
    for i in range(state.shape[0]):
        _observe_row(state, i, ray_cos, ray_sin, boxes, arena, range_min, range_max, low, high, obs, i, scratch)


@numba.njit(cache=True, fastmath=True)
def step_kernel(state, command, world, sensor, episode_length, outcome, final_obs, pose):  # noqa: ANN001, ANN201
    """One control step of every env, in place, with its outcome and its last observation.

    Args:
        state: ``(N, 5)`` ``(x, y, theta, v, omega)``, advanced in place.
        command: ``(N, 2)`` commanded ``(v, omega)``, clipped here to the action bounds.
        world: ``(boxes (B, 4), arena (4,), radius, h, blend, substeps, act_low (2,),
            act_high (2,), goal_lower (3,), goal_upper (3,), max_steps, goal_reward,
            collision_reward)``: the obstacle boxes, the inside of the walls, the disk
            radius, the substep length, the lag's blend ``min(1, h / lag)``, the number of
            substeps, the action box, the goal box on ``(x, y, theta)``, the time limit and
            the sparse outcome rewards.
        sensor: ``(ray_cos, ray_sin, range_min, range_max, low, high)`` of :func:`observe_kernel`.
        episode_length: ``(N,)`` int, incremented in place.
        outcome: out, ``(reward (N,), collided, success, terminated, truncated)``, the flags
            bool ``(N,)``: a collision at any substep; in the goal without one; either; at the
            time limit without either.
        final_obs: out, ``(N, 5 + R)``, the observation after the step.
        pose: out, ``(N, 3)``, the pose ``(x, y, theta)`` after the step.
    """
    boxes, arena, radius, h, blend, substeps, act_low, act_high, goal_lower, goal_upper, max_steps, \
        goal_reward, collision_reward = world
    ray_cos, ray_sin, range_min, range_max, low, high = sensor
    reward, collided, success, terminated, truncated = outcome
    scratch = np.empty((3, ray_cos.shape[0]))
    for i in range(state.shape[0]):
        x, y, theta, v, omega = state[i, 0], state[i, 1], state[i, 2], state[i, 3], state[i, 4]
        v_command = min(max(command[i, 0], act_low[0]), act_high[0])
        omega_command = min(max(command[i, 1], act_low[1]), act_high[1])
        hit = False
        for _ in range(substeps):
            v += blend * (v_command - v)
            omega += blend * (omega_command - omega)
            x += h * v * math.cos(theta)
            y += h * v * math.sin(theta)
            theta = (theta + h * omega + math.pi) % (2.0 * math.pi) - math.pi
            hit = hit or _disk_collides(x, y, radius, arena, boxes)
        state[i, 0], state[i, 1], state[i, 2], state[i, 3], state[i, 4] = x, y, theta, v, omega
        pose[i, 0], pose[i, 1], pose[i, 2] = state[i, 0], state[i, 1], state[i, 2]
        in_goal = True
        for d in range(3):
            in_goal = in_goal and goal_lower[d] <= pose[i, d] <= goal_upper[d]
        collided[i] = hit
        success[i] = in_goal and not hit
        terminated[i] = hit or in_goal
        episode_length[i] += 1
        truncated[i] = episode_length[i] >= max_steps and not terminated[i]
        reward[i] = collision_reward if hit else (goal_reward if in_goal else 0.0)
        _observe_row(state, i, ray_cos, ray_sin, boxes, arena, range_min, range_max, low, high, final_obs, i, scratch)


@numba.njit(cache=True, fastmath=True)
def reset_kernel(state, rows, starts, episode_length, sensor, boxes, arena, obs):  # noqa: ANN001, ANN201
    """Restart the envs ``rows`` ``(K,)`` at ``starts`` ``(K, 5)``, and write their new
    observations into ``obs`` ``(N, 5 + R)``."""
    ray_cos, ray_sin, range_min, range_max, low, high = sensor
    scratch = np.empty((3, ray_cos.shape[0]))
    for j in range(rows.shape[0]):
        r = rows[j]
        for d in range(state.shape[1]):
            state[r, d] = starts[j, d]
        episode_length[r] = 0
        _observe_row(state, r, ray_cos, ray_sin, boxes, arena, range_min, range_max, low, high, obs, r, scratch)


def ray_rotations(count: int) -> tuple[np.ndarray, np.ndarray]:
    """``(cos, sin)`` of the ray angles ``2 pi k / count`` relative to the heading, each ``(count,)``."""
    angles = np.arange(count) * (2 * math.pi / count)
    return np.cos(angles), np.sin(angles)
