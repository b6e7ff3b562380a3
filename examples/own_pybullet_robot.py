"""Attach the TTR reward to your own pybullet simulation in a few lines.

A sphere "robot" is pushed through the paper's car arena by a hand-written
controller; every control step reads its low-dimensional state with the
ttr_tasks.pybullet helpers and rewards it with the car task's TTR.

Run: python examples/own_pybullet_robot.py
"""

from __future__ import annotations

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from ttr_adapters import TTRRewardFunction
from ttr_tasks.pybullet import body_state, in_collision

CONFIG = "examples/car_ttr.yaml"  # any TTR config: model, grid, goal, obstacles, transform


def main(steps: int = 60) -> list[float]:
    client = BulletClient(connection_mode=pybullet.DIRECT)
    client.setGravity(0, 0, -9.81)
    client.createMultiBody(0, client.createCollisionShape(pybullet.GEOM_PLANE))
    wall = client.createMultiBody(0, client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[1.5, 0.25, 0.25]),
                                  -1, [-1.5, 0.0, 0.25])
    robot = client.createMultiBody(2.0, client.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.17), -1, [0, -3, 0.17])

    reward_fn = TTRRewardFunction(CONFIG)  # solved once, then loaded from the cache
    rewards = []
    heading = np.pi / 2
    for _ in range(steps):
        client.resetBaseVelocity(robot, [np.cos(heading), np.sin(heading), 0], [0, 0, 0])  # your controller here
        for _ in range(6):
            client.stepSimulation()
        state = body_state(client, robot)
        s_tilde = np.array([[state.position[0], state.position[1], heading]])  # (x, y, theta)
        hit = in_collision(client, robot, others=[wall])
        out = reward_fn(s_tilde, env_reward=np.zeros(1), terminated=np.array([hit]), collided=np.array([hit]))
        rewards.append(float(out.reward[0]))
        if hit:
            break
        heading -= 0.015  # veer right, towards the goal at (4, 4)
    client.disconnect()
    return rewards


if __name__ == "__main__":
    rewards = main()
    print(f"{len(rewards)} steps; TTR rewards from {rewards[0]:.2f} to {rewards[-1]:.2f}")
