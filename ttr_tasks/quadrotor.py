"""TTRPlanarQuad-v0: the paper's planar quadrotor task in pybullet, with 8-beam lidar.

A rigid body (mass 1.25 kg, I_yy = 0.03 kg m^2, arms of 0.5 m) flies in the x-z plane:
after every physics step its y position, roll and yaw are reset, so only x, z and the
pitch psi move. Each rotor pushes along the body's z axis; gravity comes from pybullet,
translational and rotational drag are applied as external forces (C_D^v = 0.25,
C_D^psi = 0.02255), as in Eq. (6d_quad). Unlike the model, the body collides.

Observation ``(x, v_x, z, v_z, psi, omega, d1..d8)``: lidar rays every 45 degrees in the
flight plane, from the body's x axis, cast from outside the body.
Goal region ``S_g = {3.5 <= x <= 4.5, 8.5 <= z <= 9.5, 0.45 <= psi <= 1.05}``; start
uniform in ``{2.5 <= x, z <= 3.5}`` with ``psi_0`` uniform in ``[-0.17, 0.17]``.
Touching the ground, a wall or an obstacle is a collision: -400, terminated. The goal
gives +1000 and terminates; the time limit truncates.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from ttr_plugins.models.quadrotor import PlanarQuadrotor
from ttr_tasks._arena import Arena, ArenaTask, BoxObstacle, walls
from ttr_tasks.pybullet import (
    in_collision,
    lidar,
    pitch_from_quaternion,
    planar_ray_directions,
)

ARENA = ((0.0, 0.0), (6.0, 11.0))  # (x0, z0), (x1, z1)
OBSTACLES = (
    BoxObstacle((1.25, 0.0, 6.0), (0.75, 0.5, 0.5)),
    BoxObstacle((5.5, 0.0, 4.5), (0.5, 0.5, 0.5)),
)
BLOCKING_SLAB = BoxObstacle((4.3, 0.0, 7.0), (1.7, 0.5, 0.2))
"""x in [2.6, 6.0], z in [6.8, 7.2]: closes the straight line from the start area to S_g, leaving
a 2.6 m gap on the left, above the first box."""
PASSABLE_SLAB = BoxObstacle((3.2, 0.0, 7.0), (1.2, 0.5, 0.2))
"""x in [2.0, 4.4], z in [6.8, 7.2]: closes the straight line from the start area to S_g as
``BLOCKING_SLAB`` does, but leaves a 1.6 m gap on the right (the 1 m wide body fits level),
with 1.8 m between the second box's top and the slab to move over to it."""
LAYOUTS = {"paper": OBSTACLES, "blocked": OBSTACLES + (BLOCKING_SLAB,), "slab": OBSTACLES + (PASSABLE_SLAB,)}
GOAL_LOWER, GOAL_UPPER = (3.5, 8.5, 0.45), (4.5, 9.5, 1.05)  # on (x, z, psi)
START_LOWER, START_UPPER = (2.5, 2.5), (3.5, 3.5)


class TTRPlanarQuadEnv(ArenaTask):
    """Planar quadrotor to the paper's goal region, sparse reward, 8-beam lidar.

    Args:
        render_mode: None or ``"rgb_array"`` (a side view with goal and obstacles).
        model: the physical parameters (defaults: the paper's); also the TTR model's.
        dt: control period (s).
        substeps: physics steps per control step.
        lidar_range: maximum lidar range (m).
        layout: ``"paper"`` (the paper's two boxes), ``"blocked"`` (plus a slab across the
            straight line to the goal whose only ways round are narrower than the body) or
            ``"slab"`` (a slab across the straight line with a 1.6 m gap on the right, which
            the body fits through level). The decomposed TTR sees none of them.

    Attributes:
        goal_lower, goal_upper: the goal region on ``(x, z, psi)``.
        obstacles: the fixed obstacles (walls and ground not included).
    """

    camera = dict(eye=(3.0, -30.0, 5.5), target=(3.0, 0.0, 5.5), up=(0, 0, 1), extent=12.0)
    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}
    start_area = (tuple(START_LOWER[:2]), tuple(START_UPPER[:2]))
    """Where episodes start: ``(lower, upper)`` of the positions ((x, y) for the cars, (x, z) for the quadrotor)."""

    def __init__(
        self,
        render_mode: str | None = None,
        model: PlanarQuadrotor | None = None,
        dt: float = 0.05,
        substeps: int = 5,
        lidar_range: float = 10.0,
        layout: str = "paper",
    ) -> None:
        if layout not in LAYOUTS:
            raise ValueError(f"layout={layout!r} is not a quadrotor layout; choose one of {sorted(LAYOUTS)}")
        self.render_mode = render_mode
        self.model = model or PlanarQuadrotor()
        self.dt, self.substeps, self.lidar_range = dt, substeps, lidar_range
        self.goal_lower, self.goal_upper = np.array(GOAL_LOWER), np.array(GOAL_UPPER)
        self.obstacles, self.arena = LAYOUTS[layout], ARENA
        m = self.model
        self.action_space = spaces.Box(
            np.full(2, m.min_thrust, dtype=np.float32), np.full(2, m.max_thrust, dtype=np.float32)
        )
        big = 50.0
        low = np.array([-1.0, -big, -1.0, -big, -np.pi, -big] + [0.0] * 8, dtype=np.float32)
        high = np.array([7.0, big, 12.0, big, np.pi, big] + [lidar_range] * 8, dtype=np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._world: Arena | None = None
        self._state = np.zeros(6)

    def _build(self) -> None:
        m = self.model
        center = ((GOAL_LOWER[0] + GOAL_UPPER[0]) / 2, 0.0, (GOAL_LOWER[1] + GOAL_UPPER[1]) / 2)
        half = ((GOAL_UPPER[0] - GOAL_LOWER[0]) / 2, 0.02, (GOAL_UPPER[1] - GOAL_LOWER[1]) / 2)
        boxes = list(self.obstacles) + walls(ARENA[0], ARENA[1], thickness=0.2, height=1.0, plane="xz")
        self._world = world = Arena(self.dt / self.substeps, m.gravity, boxes, (center, half), ground=False)
        c, p = world.client, world.p
        body_half = [m.arm_length, 0.1, 0.04]
        shape = c.createCollisionShape(p.GEOM_BOX, halfExtents=body_half)
        visual = c.createVisualShape(p.GEOM_BOX, halfExtents=body_half, rgbaColor=[0.9, 0.3, 0.2, 1])
        self.body = c.createMultiBody(m.mass, shape, visual, basePosition=[3, 0, 3])
        c.changeDynamics(self.body, -1, linearDamping=0.0, angularDamping=0.0,
                         localInertiaDiagonal=[m.inertia, m.inertia, 2 * m.inertia])
        self._obstacle_set = frozenset(world.obstacle_ids)

    def _set_state(self, state: np.ndarray) -> None:
        x, vx, z, vz, psi, omega = state
        c = self._world.client
        c.resetBasePositionAndOrientation(self.body, [x, 0.0, z], c.getQuaternionFromEuler([0.0, psi, 0.0]))
        c.resetBaseVelocity(self.body, [vx, 0.0, vz], [0.0, omega, 0.0])

    def _read_state(self) -> np.ndarray:
        c = self._world.client
        position, orientation = c.getBasePositionAndOrientation(self.body)
        linear, angular = c.getBaseVelocity(self.body)
        psi = pitch_from_quaternion(orientation)
        return np.array([position[0], linear[0], position[2], linear[2], psi, angular[1]])

    def low_dim_state(self) -> np.ndarray:
        """The TTR state ``(x, v_x, z, v_z, psi, omega)``, shape ``(6,)``."""
        return self._state.copy()

    def _observation(self) -> np.ndarray:
        x, _, z, _, psi, _ = self._state
        rays = planar_ray_directions(8, "xz", heading=psi)
        ranges = lidar(self._world.client, (x, 0.0, z), rays, self.model.arm_length + 0.05, self.lidar_range)
        obs = np.concatenate([self._state, ranges])
        return np.clip(obs, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if self._world is None:
            self._build()
        x, z = self.np_random.uniform(START_LOWER, START_UPPER)
        psi = self.np_random.uniform(-0.17, 0.17)
        self._state = np.array([x, 0.0, z, 0.0, psi, 0.0])
        self._set_state(self._state)
        return self._observation(), {"is_success": False, "collision": False}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        t1, t2 = np.clip(np.asarray(action, dtype=np.float64), self.action_space.low, self.action_space.high)
        m, c, p = self.model, self._world.client, self._world.p
        collision = False
        for _ in range(self.substeps):
            _, vx, _, vz, _, omega = self._state
            # rotor thrusts along body z at x = -l (T1) and x = +l (T2): torque l (T1 - T2) about +y
            c.applyExternalForce(self.body, -1, [0, 0, float(t1)], [-m.arm_length, 0, 0], p.LINK_FRAME)
            c.applyExternalForce(self.body, -1, [0, 0, float(t2)], [m.arm_length, 0, 0], p.LINK_FRAME)
            position = c.getBasePositionAndOrientation(self.body)[0]
            c.applyExternalForce(self.body, -1, [-m.drag_translational * vx, 0, -m.drag_translational * vz],
                                 position, p.WORLD_FRAME)
            c.applyExternalTorque(self.body, -1, [0, -m.drag_rotational * omega, 0], p.WORLD_FRAME)
            c.stepSimulation()
            collision = collision or in_collision(c, self.body, self._obstacle_set)
            self._state = self._read_state()
            self._set_state(self._state)  # keep the body in the x-z plane, pitch only
        obs = self._observation()
        x, _, z, _, psi, _ = self._state
        s = np.array([x, z, psi])
        reward, terminated, info = self._outcome(s, collision)
        return obs, reward, terminated, False, info

    def ttr_config(self, points: tuple[int, ...] = (21, 13, 21, 13, 21, 13)) -> dict:
        """A TTR config dict for this env: the decomposed planar quadrotor on the arena's grid.

        The obstacles are not part of it: each couples x and z, which no subsystem of the
        (x, v_x, psi, omega) + (z, v_z, psi, omega) split contains, so the decomposed TTR
        cannot see them (the lidar part of the observation is how the policy learns them).
        """
        m = self.model
        return {
            "model": {"name": "planar_quadrotor", "params": {f: getattr(m, f) for f in m.params()},
                      "decomposition": "default"},
            "grid": {"lower": [0.0, -3.0, 0.0, -3.0, -np.pi / 2, -6.0], "upper": [6.0, 3.0, 11.0, 3.0, np.pi / 2, 6.0],
                     "shape": list(points)},
            "goal": {"type": "box", "lower": list(GOAL_LOWER), "upper": list(GOAL_UPPER), "dims": [0, 2, 4]},
            "solver": {"name": "semi_lagrangian", "settings": {"tol": 1.0e-3, "control_samples": 2}},
        }
