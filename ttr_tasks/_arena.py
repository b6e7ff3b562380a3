"""What the paper's two pybullet tasks share: a headless arena (static boxes, a goal marker,
a camera) and :class:`ArenaTask`, the env base with the sparse outcome, rendering and closing."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from ttr_core.extras import require
from ttr_tasks.geometry import BoxObstacle, walls

__all__ = ["Arena", "ArenaTask", "BoxObstacle", "walls"]


class Arena:
    """A pybullet DIRECT-mode world with a ground plane, static boxes and a visual-only goal.

    Args:
        timestep: physics step in seconds.
        gravity: gravitational acceleration (m/s^2, positive).
        boxes: static obstacles (walls included).
        goal_box: ``(center, half_extents)`` of the translucent goal marker, or None.
        ground: add a collision plane at z = 0.
    """

    def __init__(
        self,
        timestep: float,
        gravity: float,
        boxes: Sequence[BoxObstacle],
        goal_box: tuple[Sequence[float], Sequence[float]] | None,
        ground: bool = True,
    ) -> None:
        pybullet = require("pybullet", "the pybullet tasks (TTRCar-v0, TTRPlanarQuad-v0)")
        from pybullet_utils.bullet_client import BulletClient

        self.p = pybullet
        self.client = BulletClient(connection_mode=pybullet.DIRECT)
        self.client.setGravity(0, 0, -gravity)
        self.client.setTimeStep(timestep)
        self.ground = -1
        if ground:
            self.ground = self.client.createMultiBody(0, self.client.createCollisionShape(pybullet.GEOM_PLANE))
        self.obstacle_ids = [self._static_box(b.center, b.half_extents, (0.45, 0.45, 0.5, 1.0)) for b in boxes]
        if goal_box is not None:
            center, half = goal_box
            visual = self.client.createVisualShape(pybullet.GEOM_BOX, halfExtents=list(half), rgbaColor=[0.1, 0.8, 0.2, 0.6])
            self.client.createMultiBody(0, -1, visual, basePosition=list(center))

    def _static_box(self, center: Sequence[float], half: Sequence[float], rgba: Sequence[float]) -> int:
        collision = self.client.createCollisionShape(self.p.GEOM_BOX, halfExtents=list(half))
        visual = self.client.createVisualShape(self.p.GEOM_BOX, halfExtents=list(half), rgbaColor=list(rgba))
        return self.client.createMultiBody(0, collision, visual, basePosition=list(center))

    def render(self, eye: Sequence[float], target: Sequence[float], up: Sequence[float], extent: float,
               size: int = 320) -> np.ndarray:
        """An orthographic-looking RGB image ``(size, size, 3)`` uint8 from a distant camera."""
        distance = float(np.linalg.norm(np.subtract(eye, target)))
        view = self.client.computeViewMatrix(list(eye), list(target), list(up))
        fov = float(np.degrees(2 * np.arctan(extent / 2 / distance)))
        projection = self.client.computeProjectionMatrixFOV(fov, 1.0, 0.1, distance + 50.0)
        _, _, rgba, _, _ = self.client.getCameraImage(
            size, size, view, projection, renderer=self.p.ER_TINY_RENDERER
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(size, size, 4)[:, :, :3].copy()

    def close(self) -> None:
        """Disconnect the physics client (a second call is a no-op)."""
        if self.client is not None:
            self.client.disconnect()
            self.client = None


class ArenaTask(gym.Env):
    """What the pybullet tasks share: the paper's sparse outcome, the camera, closing the world.

    Subclasses build ``self._world`` (an :class:`Arena`) on their first reset, set
    ``goal_lower`` / ``goal_upper`` and the class attribute ``camera``.

    Attributes:
        camera: keyword arguments of :meth:`Arena.render` (``eye``, ``target``, ``up``, ``extent``).
    """

    camera: ClassVar[dict[str, Any]]
    render_mode: str | None = None
    _world: Arena | None = None

    def _outcome(self, goal_state: np.ndarray, collision: bool) -> tuple[float, bool, dict]:
        """Sparse reward (+1000 goal, -400 collision, else 0), termination and info for one step."""
        success = not collision and bool(np.all(goal_state >= self.goal_lower) and np.all(goal_state <= self.goal_upper))
        reward = -400.0 if collision else (1000.0 if success else 0.0)
        return reward, success or collision, {"is_success": success, "collision": collision}

    def render(self) -> np.ndarray | None:
        """An RGB image ``(320, 320, 3)`` with the goal and obstacles, for ``render_mode="rgb_array"``."""
        if self.render_mode != "rgb_array":
            return None
        if self._world is None:
            self.reset()
        return self._world.render(**self.camera)

    def close(self) -> None:
        if self._world is not None:
            self._world.close()
            self._world = None
