"""TTRCar-v0: the paper's simple-car task in pybullet, a TurtleBot-sized robot with 8-beam lidar.

The robot is a differential drive: a 0.34 m disk body on two velocity-controlled
wheels and a low-friction caster. An action commands ``(v, omega)``; the wheel
motors track it with bounded torque, so the real motion lags and slips a little
and differs from the Dubins model the TTR comes from (the setting the paper is about).

Observation ``(x, y, theta, v, omega, d1..d8)``: the base pose and velocities, and 8
lidar ranges at 45-degree steps from the heading, cast from outside the body.
Goal region ``S_g = {3.7 <= x <= 4.3, 3.7 <= y <= 4.3, 0.45 <= theta <= 1.05}``.
The env's own reward is the paper's sparse one: +1000 at the goal, -400 on touching a
wall or obstacle (both terminate); the time limit truncates.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from gymnasium import spaces

from ttr_tasks import layout_barrier
from ttr_tasks._arena import Arena, ArenaTask, walls
from ttr_tasks.car_layout import (
    ARENA,
    BODY_RADIUS,
    CAR_SITE,
    GOAL_LOWER,
    GOAL_UPPER,
    PAPER_OBSTACLES,
    START_LOWER,
    START_UPPER,
    car_layout,
    car_ttr_config,
)
from ttr_tasks.pybullet import body_state, in_collision, lidar, planar_ray_directions

OBSTACLES = PAPER_OBSTACLES
WHEEL_RADIUS, TRACK = 0.035, 0.23


class TTRCarEnv(ArenaTask):
    """Differential-drive robot to the paper's goal region, sparse reward, 8-beam lidar.

    Args:
        render_mode: None or ``"rgb_array"`` (a top-down image with goal and obstacles).
        max_speed: bound on the commanded ``v`` (m/s); ``v`` is in ``[0, max_speed]``.
        max_turn_rate: bound on the commanded ``|omega|`` (rad/s).
        dt: control period (s); the physics runs at ``dt / substeps``.
        substeps: physics steps per control step.
        lidar_range: maximum lidar range (m).
        layout: ``"paper"`` (the paper's three boxes), ``"blocked"`` (plus a wall across the
            straight line to the goal) or ``"trap"`` (a U-shaped cup in front of the goal),
            see :mod:`ttr_tasks.car_layout`; or data: a list of boxes
            ``[{lower: [x, y], upper: [x, y]}, ...]`` or ``{generator: NAME, seed: N}``
            (:mod:`ttr_tasks.layouts`), checked when the env is made.

    Attributes:
        goal_lower, goal_upper: the goal region on ``(x, y, theta)``.
        obstacles: the fixed obstacles (walls not included), as :class:`BoxObstacle`.
        stratum: ``"open"`` or ``"blocked"``: whether the straight line from the start area's
            centre to the goal misses every box.
        arena: ``((x0, y0), (x1, y1))``, the walled area.
    """

    camera = dict(eye=(0, 0, 30), target=(0, 0, 0), up=(0, 1, 0), extent=11.0)
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    start_area = (tuple(START_LOWER[:2]), tuple(START_UPPER[:2]))
    """Where episodes start: ``(lower, upper)`` of the positions ((x, y) for the cars, (x, z) for the quadrotor)."""

    def __init__(
        self,
        render_mode: str | None = None,
        max_speed: float = 1.0,
        max_turn_rate: float = 1.0,
        dt: float = 0.1,
        substeps: int = 6,
        lidar_range: float = 5.0,
        layout: Any = "paper",
    ) -> None:
        self.render_mode = render_mode
        self.max_speed, self.max_turn_rate, self.dt, self.substeps = max_speed, max_turn_rate, dt, substeps
        self.lidar_range = lidar_range
        self.goal_lower, self.goal_upper = np.array(GOAL_LOWER), np.array(GOAL_UPPER)
        self.layout = layout
        self._layout = resolved = car_layout(layout)  # resolved (generated, checked) once
        self.obstacles, self.stratum, self.arena = resolved.obstacles, resolved.stratum, ARENA
        self.action_space = spaces.Box(
            np.array([0.0, -max_turn_rate], dtype=np.float32), np.array([max_speed, max_turn_rate], dtype=np.float32)
        )
        low = np.array([-5.5, -5.5, -np.pi, -2 * max_speed, -4 * max_turn_rate] + [0.0] * 8, dtype=np.float32)
        high = np.array([5.5, 5.5, np.pi, 2 * max_speed, 4 * max_turn_rate] + [lidar_range] * 8, dtype=np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._world: Arena | None = None

    # -- world -------------------------------------------------------------------------
    def _build(self) -> None:
        goal_center = ((GOAL_LOWER[0] + GOAL_UPPER[0]) / 2, (GOAL_LOWER[1] + GOAL_UPPER[1]) / 2, 0.005)
        goal_half = ((GOAL_UPPER[0] - GOAL_LOWER[0]) / 2, (GOAL_UPPER[1] - GOAL_LOWER[1]) / 2, 0.005)
        boxes = list(self.obstacles) + walls(ARENA[0], ARENA[1], thickness=0.2, height=0.5)
        self._world = world = Arena(self.dt / self.substeps, 9.81, boxes, (goal_center, goal_half))
        c, p = world.client, world.p
        base = c.createCollisionShape(p.GEOM_CYLINDER, radius=BODY_RADIUS, height=0.09)
        base_visual = c.createVisualShape(p.GEOM_CYLINDER, radius=BODY_RADIUS, length=0.09, rgbaColor=[0.2, 0.3, 0.9, 1])
        wheel = c.createCollisionShape(p.GEOM_CYLINDER, radius=WHEEL_RADIUS, height=0.02)
        caster = c.createCollisionShape(p.GEOM_SPHERE, radius=WHEEL_RADIUS / 2)
        sideways = c.getQuaternionFromEuler([np.pi / 2, 0, 0])
        self.robot = c.createMultiBody(
            baseMass=5.0, baseCollisionShapeIndex=base, baseVisualShapeIndex=base_visual,
            basePosition=[0, 0, WHEEL_RADIUS + 0.03],
            linkMasses=[0.2, 0.2, 0.05, 0.05], linkCollisionShapeIndices=[wheel, wheel, caster, caster],
            linkVisualShapeIndices=[-1, -1, -1, -1],
            linkPositions=[[0, TRACK / 2, -0.03], [0, -TRACK / 2, -0.03],
                           [0.8 * BODY_RADIUS, 0, -0.03 - WHEEL_RADIUS / 2], [-0.8 * BODY_RADIUS, 0, -0.03 - WHEEL_RADIUS / 2]],
            linkOrientations=[sideways, sideways, [0, 0, 0, 1], [0, 0, 0, 1]],
            linkInertialFramePositions=[[0, 0, 0]] * 4, linkInertialFrameOrientations=[[0, 0, 0, 1]] * 4,
            linkParentIndices=[0, 0, 0, 0],
            linkJointTypes=[p.JOINT_REVOLUTE, p.JOINT_REVOLUTE, p.JOINT_FIXED, p.JOINT_FIXED],
            linkJointAxis=[[0, 0, 1]] * 4,
        )  # fmt: skip
        for link in (2, 3, -1):
            c.changeDynamics(self.robot, link, lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0)
        for link in (0, 1):
            c.changeDynamics(self.robot, link, lateralFriction=1.0)
            c.setJointMotorControl2(self.robot, link, p.VELOCITY_CONTROL, force=0)
        self._rays = planar_ray_directions(8)
        self._obstacle_set = frozenset(world.obstacle_ids)

    def _drive(self, v: float, omega: float) -> None:
        left, right = (v - omega * TRACK / 2) / WHEEL_RADIUS, (v + omega * TRACK / 2) / WHEEL_RADIUS
        # the wheels' joint axes point along -y in the world, so forward rolling is a negative joint speed
        self._world.client.setJointMotorControlArray(
            self.robot, [0, 1], self._world.p.VELOCITY_CONTROL, targetVelocities=[-left, -right], forces=[6.0, 6.0]
        )

    # -- gymnasium API -------------------------------------------------------------------
    def low_dim_state(self) -> np.ndarray:
        """The TTR state ``(x, y, theta)``, shape ``(3,)``."""
        state = body_state(self._world.client, self.robot)
        return np.array([state.position[0], state.position[1], state.euler[2]])

    def _observation(self) -> np.ndarray:
        state = body_state(self._world.client, self.robot)
        yaw = state.euler[2]
        heading = np.array([np.cos(yaw), np.sin(yaw)])
        v = float(state.linear_velocity[:2] @ heading)
        rays = self._rays.copy()
        rays[:, 0], rays[:, 1] = (np.cos(yaw) * self._rays[:, 0] - np.sin(yaw) * self._rays[:, 1],
                                  np.sin(yaw) * self._rays[:, 0] + np.cos(yaw) * self._rays[:, 1])
        origin = (state.position[0], state.position[1], 0.1)
        ranges = lidar(self._world.client, origin, rays, BODY_RADIUS + 0.02, self.lidar_range)
        obs = np.concatenate([[state.position[0], state.position[1], yaw, v, state.angular_velocity[2]], ranges])
        return np.clip(obs, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if self._world is None:
            self._build()
        c = self._world.client
        x, y = self.np_random.uniform(START_LOWER, START_UPPER)
        theta = self.np_random.uniform(-np.pi, np.pi)
        c.resetBasePositionAndOrientation(self.robot, [x, y, WHEEL_RADIUS + 0.03], c.getQuaternionFromEuler([0, 0, theta]))
        c.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0])
        for joint in (0, 1):
            c.resetJointState(self.robot, joint, 0.0, 0.0)
        self._drive(0.0, 0.0)
        return self._observation(), {"is_success": False, "collision": False}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        v, omega = np.clip(np.asarray(action, dtype=np.float64), self.action_space.low, self.action_space.high)
        self._drive(float(v), float(omega))
        c = self._world.client
        collision = False
        for _ in range(self.substeps):
            c.stepSimulation()
            collision = collision or in_collision(c, self.robot, self._obstacle_set)
        obs = self._observation()
        s = self.low_dim_state()
        s[2] = (s[2] + np.pi) % (2 * np.pi) - np.pi
        reward, terminated, info = self._outcome(s, collision)
        return obs, reward, terminated, False, info

    # -- geometry for the TTR config ---------------------------------------------------------
    @functools.cached_property
    def distance_barrier(self) -> float:
        """How far (m) following the distance to the goal must climb back up in this layout
        (:mod:`ttr_tasks.layout_barrier`; the ``trap`` stratum of the benchmark), on first use."""
        return layout_barrier.distance_barrier(self.obstacles, CAR_SITE).barrier

    def ttr_config(self, shape: tuple[int, int, int] = (81, 81, 48), inflate: float | None = None) -> dict:
        """A TTR config dict (model, grid, goal, obstacles, solver) derived from this env's geometry.

        Obstacles and walls are grown by the robot's radius (plus 5 cm) so the Dubins car's
        point state stays clear of them.
        """
        return car_ttr_config(self._layout, shape, self.max_speed, self.max_turn_rate, inflate)
