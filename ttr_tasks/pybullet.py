"""Helpers that let any pybullet env expose a TTR state, a collision flag and lidar
(public as :mod:`ttr_tasks.pybullet`).

Three calls cover what the TTR reward needs from a pybullet simulation:

* :func:`body_state`: position, roll/pitch/yaw and world-frame velocities of a body;
  slice out the low-dimensional state s~ (``x, y, yaw`` for a ground robot,
  ``x, v_x, z, v_z, pitch, omega_y`` for a planar quadrotor).
* :func:`in_collision`: True when the body touches any other body (or one of a list).
* :func:`lidar`: ranges along a fan of rays from :func:`planar_ray_directions`,
  cast with one ``rayTestBatch`` call, starting outside the robot's own body.

Example (a robot of yours, attached to the TTR reward in a few lines)::

    from ttr_tasks.pybullet import body_state, in_collision
    state = body_state(client, robot)
    s_tilde = np.array([state.position[0], state.position[1], state.euler[2]])
    collided = in_collision(client, robot, others=obstacle_ids)
    reward = reward_fn(s_tilde[None], env_reward=np.zeros(1), terminated=np.array([collided]),
                       collided=np.array([collided])).reward[0]

All functions take the pybullet module or a ``BulletClient`` as ``client``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class BodyState:
    """Kinematic state of a pybullet body's base, in the world frame.

    Attributes:
        position: ``(x, y, z)``, shape ``(3,)``.
        euler: ``(roll, pitch, yaw)`` from the orientation quaternion, shape ``(3,)``.
        linear_velocity: shape ``(3,)``.
        angular_velocity: shape ``(3,)``.
    """

    position: np.ndarray
    euler: np.ndarray
    linear_velocity: np.ndarray
    angular_velocity: np.ndarray


def body_state(client: Any, body: int) -> BodyState:
    """The base pose and velocities of ``body``."""
    position, orientation = client.getBasePositionAndOrientation(body)
    linear, angular = client.getBaseVelocity(body)
    return BodyState(
        np.asarray(position), np.asarray(client.getEulerFromQuaternion(orientation)),
        np.asarray(linear), np.asarray(angular),
    )  # fmt: skip


def pitch_from_quaternion(quaternion: Sequence[float]) -> float:
    """Rotation about +y of a body whose orientation is a pure pitch, in ``(-pi, pi]``.

    Unlike the Euler pitch (which folds into ``[-pi/2, pi/2]``), this is the full angle
    of the body's x axis in the x-z plane, as a planar quadrotor needs.
    """
    x, y, z, w = quaternion
    # body x axis in the world: first column of the rotation matrix
    ax = 1 - 2 * (y * y + z * z)
    az = 2 * (x * z - w * y)
    return float(np.arctan2(-az, ax))


def in_collision(client: Any, body: int, others: Sequence[int] | None = None) -> bool:
    """True if ``body`` has a contact point with any body in ``others`` (default: any body)."""
    contacts = client.getContactPoints(bodyA=body)
    if others is None:
        return len(contacts) > 0
    targets = others if isinstance(others, (set, frozenset)) else set(others)
    return any(contact[2] in targets for contact in contacts)


def planar_ray_directions(count: int, plane: str = "xy", heading: float = 0.0) -> np.ndarray:
    """``count`` unit vectors evenly spread around a circle in the ``"xy"`` or ``"xz"`` plane.

    Args:
        count: number of rays (8 for the paper's tasks).
        plane: ``"xy"`` (ground robots) or ``"xz"`` (planar quadrotor).
        heading: angle of the first ray: the robot's yaw (``"xy"``) or pitch (``"xz"``).

    Returns:
        Shape ``(count, 3)``.
    """
    angles = heading + 2 * np.pi * np.arange(count) / count
    directions = np.zeros((count, 3))
    if plane == "xy":
        directions[:, 0], directions[:, 1] = np.cos(angles), np.sin(angles)
    elif plane == "xz":  # pitch psi rotates body x = (1, 0, 0) to (cos psi, 0, -sin psi)
        directions[:, 0], directions[:, 2] = np.cos(angles), -np.sin(angles)
    else:
        raise ValueError(f"plane must be 'xy' or 'xz'; got {plane!r}")
    return directions


def lidar(
    client: Any, origin: Sequence[float], directions: np.ndarray, min_range: float, max_range: float
) -> np.ndarray:
    """Ranges along ``directions`` ``(k, 3)`` from ``origin``, one ``rayTestBatch`` call.

    Rays start ``min_range`` from the origin, outside the robot's own body, so they never
    hit it. A ray that hits nothing reads ``max_range``.

    Returns:
        Distances from ``origin``, shape ``(k,)``, in ``[min_range, max_range]``.
    """
    origin = np.asarray(origin, dtype=float)
    starts = origin + min_range * directions
    ends = origin + max_range * directions
    hits = client.rayTestBatch(starts.tolist(), ends.tolist())
    fractions = np.array([hit[2] if hit[0] >= 0 else 1.0 for hit in hits])
    return min_range + fractions * (max_range - min_range)
