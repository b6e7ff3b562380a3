"""Built-in gymnasium tasks, registered with gymnasium when this module is imported.

* ``TTRPoint-v0``: a point robot to a disk (numpy only), the smallest goal-reaching task.
* ``TTRCar-v0``: the paper's car task in pybullet (docs/tasks/car.md).
* ``TTRPlanarQuad-v0``: the paper's planar quadrotor task in pybullet (docs/tasks/planar-quadrotor.md).

gymnasium 1.4 no longer reads env entry points, so registration happens here:
``gym.make("ttr_plugins.envs:TTRCar-v0")`` imports this module and then makes the env.
pybullet is imported only when a pybullet env is made.
"""

from __future__ import annotations

import gymnasium as gym

if "TTRPoint-v0" not in gym.registry:
    gym.register(id="TTRPoint-v0", entry_point="ttr_plugins.envs.point:PointGoalEnv", max_episode_steps=60)
if "TTRCar-v0" not in gym.registry:
    gym.register(id="TTRCar-v0", entry_point="ttr_plugins.envs.car:TTRCarEnv", max_episode_steps=400)
if "TTRPlanarQuad-v0" not in gym.registry:
    gym.register(id="TTRPlanarQuad-v0", entry_point="ttr_plugins.envs.quadrotor:TTRPlanarQuadEnv", max_episode_steps=300)
