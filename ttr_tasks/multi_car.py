"""TTRMultiCar: several Dubins cars in the paper's arena, each to its own goal, as a PettingZoo ParallelEnv.

The multi-agent test bed of :mod:`ttr_adapters.pettingzoo`. Each agent ``car_i`` is a
Dubins-like car (unicycle kinematics, speed in ``[0, max_speed]``, turn rate in
``[-max_turn_rate, max_turn_rate]``) of disk radius 0.17 m, in the walled 10 m x 10 m
arena of the car task with its three boxes. Agent ``i`` must reach the disk of radius
``goal_radius`` around its goal; it collides with walls, boxes and the other cars.
The sparse reward is +1000 at the goal and -400 on a collision; either ends that agent's
episode (it leaves ``agents``), and ``max_cycles`` steps truncate everyone's.

Observation of each agent, ``(6 + 2 (k - 1),)`` float32: its pose ``(x, y, cos theta,
sin theta)``, its goal ``(gx, gy)`` and the positions of the other cars relative to it
(zero for cars that have left). ``infos[agent]`` holds ``state`` (``(x, y, theta)``),
``goal``, ``is_success`` and ``collision``.

Example:
    >>> env = MultiCarEnv(num_cars=2)
    >>> obs, infos = env.reset(seed=0)
    >>> sorted(obs), obs["car_0"].shape, infos["car_1"]["state"].shape
    (['car_0', 'car_1'], (8,), (3,))
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from ttr_tasks.car_layout import ARENA, BODY_RADIUS, PAPER_OBSTACLES

GOALS = ((4.0, 4.0), (-4.0, 4.0), (4.0, -1.5), (-4.0, -1.5))
"""Goal centres of ``car_0`` ... ``car_3``."""
STARTS = ((0.6, -4.0), (-0.6, -4.0), (2.0, -3.2), (-2.0, -3.2))
"""Start centres (each jittered by up to 0.2 m, heading up, jittered by up to 0.5 rad)."""
GOAL_REWARD, COLLISION_REWARD = 1000.0, -400.0


class MultiCarEnv(ParallelEnv):
    """``num_cars`` (1 to 4) Dubins cars, each to its own goal disk, sparse reward.

    Args:
        num_cars: number of agents.
        max_speed: the speed's bound (an action bound).
        max_turn_rate: the turn rate's bound (an action bound).
        dt: control period (s); each step integrates 4 substeps.
        goal_radius: radius (m) of each goal disk around :data:`GOALS`.
        max_cycles: steps after which every agent is truncated.
    """

    metadata = {"name": "ttr_multi_car_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, num_cars: int = 2, max_speed: float = 1.0, max_turn_rate: float = 1.0, dt: float = 0.1,
                 goal_radius: float = 0.4, max_cycles: int = 300) -> None:
        if not 1 <= num_cars <= len(GOALS):
            raise ValueError(f"num_cars={num_cars} is not in 1..{len(GOALS)}")
        self.num_cars, self.max_speed, self.max_turn_rate, self.dt = num_cars, max_speed, max_turn_rate, dt
        self.goal_radius, self.max_cycles = goal_radius, max_cycles
        self.possible_agents = [f"car_{i}" for i in range(num_cars)]
        self.agents: list[str] = []
        self.goals = {agent: np.array(GOALS[i]) for i, agent in enumerate(self.possible_agents)}
        self.boxes = np.array([[*b.bounds((0, 1))[0], *b.bounds((0, 1))[1]] for b in PAPER_OBSTACLES])
        width = 6 + 2 * (num_cars - 1)
        self._observation_space = spaces.Box(-6.0, 6.0, (width,), dtype=np.float32)
        self._action_space = spaces.Box(np.array([0.0, -max_turn_rate], dtype=np.float32),
                                        np.array([max_speed, max_turn_rate], dtype=np.float32))
        self.states: dict[str, np.ndarray] = {}
        self._rng = np.random.default_rng()
        self._cycles = 0

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._action_space

    # -- geometry ------------------------------------------------------------------------
    def _hits_world(self, xy: np.ndarray) -> bool:
        (x0, y0), (x1, y1) = ARENA
        r = BODY_RADIUS
        if not (x0 + r <= xy[0] <= x1 - r and y0 + r <= xy[1] <= y1 - r):
            return True
        nearest = np.clip(xy, self.boxes[:, :2], self.boxes[:, 2:])
        return bool((((nearest - xy) ** 2).sum(1) < r * r).any())

    def _observe(self, agent: str) -> np.ndarray:
        x, y, theta = self.states[agent]
        others = [self.states[o][:2] - (x, y) if o in self.agents else np.zeros(2)
                  for o in self.possible_agents if o != agent]
        obs = np.concatenate([[x, y, math.cos(theta), math.sin(theta)], self.goals[agent], *others])
        return obs.astype(np.float32)

    def _info(self, agent: str, success: bool = False, collision: bool = False) -> dict:
        return {"state": self.states[agent].copy(), "goal": self.goals[agent].copy(), "is_success": success,
                "collision": collision}

    # -- PettingZoo API ----------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self._cycles = 0
        for i, agent in enumerate(self.agents):
            jitter = self._rng.uniform(-0.2, 0.2, 2)
            self.states[agent] = np.array([*(np.array(STARTS[i]) + jitter), math.pi / 2 + self._rng.uniform(-0.5, 0.5)])
        return {a: self._observe(a) for a in self.agents}, {a: self._info(a) for a in self.agents}

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        h = self.dt / 4
        for agent in self.agents:
            v, omega = np.clip(np.asarray(actions[agent], dtype=float), self._action_space.low, self._action_space.high)
            s = self.states[agent]
            for _ in range(4):
                s = s + h * np.array([v * math.cos(s[2]), v * math.sin(s[2]), omega])
            s[2] = (s[2] + math.pi) % (2 * math.pi) - math.pi
            self.states[agent] = s
        self._cycles += 1
        rewards, terminations, truncations, infos = {}, {}, {}, {}
        for agent in self.agents:
            xy = self.states[agent][:2]
            crash = self._hits_world(xy) or any(
                np.linalg.norm(self.states[o][:2] - xy) < 2 * BODY_RADIUS for o in self.agents if o != agent)
            success = not crash and float(np.linalg.norm(xy - self.goals[agent])) <= self.goal_radius
            rewards[agent] = COLLISION_REWARD if crash else (GOAL_REWARD if success else 0.0)
            terminations[agent] = crash or success
            truncations[agent] = self._cycles >= self.max_cycles and not terminations[agent]
            infos[agent] = self._info(agent, success, crash)
        observations = {agent: self._observe(agent) for agent in self.agents}
        self.agents = [a for a in self.agents if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The poses of all cars, ``(k, 3)``, flattened."""
        return np.concatenate([self.states[a] for a in self.possible_agents]).astype(np.float32)

    def render(self) -> None:
        return None

    def close(self) -> None:
        return None

    def ttr_config(self, agent: str, shape: tuple[int, int, int] = (61, 61, 36)) -> dict:
        """The TTR config of one agent: the Dubins car to its goal disk in the arena (other cars not included)."""
        from ttr_tasks.car_layout import car_ttr_config

        config = car_ttr_config("paper", shape, self.max_speed, self.max_turn_rate)
        gx, gy = self.goals[agent]
        config["goal"] = {"type": "ball", "center": [float(gx), float(gy)], "radius": self.goal_radius, "dims": [0, 1]}
        return config
