"""The batched car's geometry in torch: the disk robot against the arena and the boxes, and its lidar.

Used by :class:`~ttr_tasks.batched_car.BatchedCarEnv`'s torch backend (CUDA and CPU tensors);
the numba backend's kernels (:mod:`ttr_tasks.batched_car_kernels`) compute the same tests
row by row, and ``tests/tasks/test_batched_car.py`` checks that both agree.

Example:
    >>> import torch
    >>> boxes = torch.tensor([[1.0, -1.0, 2.0, 1.0]], dtype=torch.float64)  # x0, y0, x1, y1
    >>> disk_collides(torch, torch.tensor([[0.9, 0.0], [0.0, 0.0]], dtype=torch.float64), boxes).tolist()
    [True, False]
"""

from __future__ import annotations

import math
from typing import Any

from ttr_tasks.car_layout import ARENA, BODY_RADIUS


def disk_collides(torch: Any, xy: Any, boxes: Any) -> Any:
    """True where the robot's disk at ``xy`` ``(N, 2)`` overlaps a box ``(B, 4)`` or leaves the arena, bool ``(N,)``."""
    (x0, y0), (x1, y1) = ARENA
    r = BODY_RADIUS
    hit = (xy[:, 0] < x0 + r) | (xy[:, 0] > x1 - r) | (xy[:, 1] < y0 + r) | (xy[:, 1] > y1 - r)
    if len(boxes):
        nearest_x = torch.clamp(xy[:, None, 0], boxes[None, :, 0], boxes[None, :, 2])
        nearest_y = torch.clamp(xy[:, None, 1], boxes[None, :, 1], boxes[None, :, 3])
        gap2 = (xy[:, None, 0] - nearest_x) ** 2 + (xy[:, None, 1] - nearest_y) ** 2
        hit |= (gap2 < r * r).any(1)
    return hit


def lidar_ranges(torch: Any, state: Any, boxes: Any, ray_angles: Any, lidar_range: float) -> Any:
    """Ranges ``(N, R)`` along rays at ``ray_angles`` ``(R,)`` from the heading of ``state`` ``(N, >=3)``,
    from the centre, in ``[BODY_RADIUS + 0.02, lidar_range]`` (as ``TTRCar-v0``'s ``rayTestBatch`` lidar).

    The arena's inner faces are hit at ``min((wall_x - x) / dx, (wall_y - y) / dy)`` over
    the walls the ray points at; each box by the slab test on the ray ``(N, R, B)``.
    """
    (x0, y0), (x1, y1) = ARENA
    angles = state[:, 2:3] + ray_angles[None]  # (N, R)
    dx, dy = torch.cos(angles), torch.sin(angles)
    tiny = 1e-12
    inv_dx = 1.0 / torch.where(dx.abs() < tiny, torch.full_like(dx, tiny), dx)  # (N, R)
    inv_dy = 1.0 / torch.where(dy.abs() < tiny, torch.full_like(dy, tiny), dy)
    ox, oy = state[:, 0:1], state[:, 1:2]
    wall_x = torch.where(inv_dx > 0, x1 - ox, x0 - ox) * inv_dx
    wall_y = torch.where(inv_dy > 0, y1 - oy, y0 - oy) * inv_dy
    distance = torch.minimum(wall_x, wall_y)
    if len(boxes):
        inv_dx, inv_dy = inv_dx[..., None], inv_dy[..., None]  # (N, R, 1)
        lo_x, hi_x = (boxes[None, :, 0] - ox)[:, None], (boxes[None, :, 2] - ox)[:, None]  # (N, 1, B)
        lo_y, hi_y = (boxes[None, :, 1] - oy)[:, None], (boxes[None, :, 3] - oy)[:, None]
        tx1, tx2, ty1, ty2 = lo_x * inv_dx, hi_x * inv_dx, lo_y * inv_dy, hi_y * inv_dy  # (N, R, B)
        t_enter = torch.maximum(torch.minimum(tx1, tx2), torch.minimum(ty1, ty2))
        t_exit = torch.minimum(torch.maximum(tx1, tx2), torch.maximum(ty1, ty2))
        hit = (t_exit >= t_enter) & (t_exit >= 0)
        hits = torch.where(hit, t_enter, torch.full_like(t_enter, math.inf)).amin(-1)
        distance = torch.minimum(distance, hits)
    return distance.clamp(BODY_RADIUS + 0.02, lidar_range)
