"""Steps per second of the pybullet tasks in DIRECT mode, lidar included.

For each env it prints the full ``env.step`` rate (random actions, resets included) and,
from the same run, the baseline: the bare physics of the same world (``stepSimulation``
``substeps`` times per control step, no control, no lidar, no state reads).
Goal: at least 2,000 env steps per second on this machine.

Run: python benchmarks/envs.py
"""

from __future__ import annotations

import time

import gymnasium as gym

import ttr_plugins.envs  # noqa: F401


def env_rate(env_id: str, steps: int = 5000) -> tuple[float, gym.Env]:
    env = gym.make(env_id)
    env.reset(seed=0)
    env.action_space.seed(0)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start), env


def physics_rate(env: gym.Env, steps: int = 5000) -> float:
    base = env.unwrapped
    client, substeps = base._world.client, base.substeps
    start = time.perf_counter()
    for _ in range(steps):
        for _ in range(substeps):
            client.stepSimulation()
    return steps / (time.perf_counter() - start)


def main() -> None:
    for env_id in ("ttr_plugins.envs:TTRCar-v0", "ttr_plugins.envs:TTRPlanarQuad-v0"):
        rate, env = env_rate(env_id)
        bare = physics_rate(env)
        substeps = env.unwrapped.substeps
        print(f"{env_id}: {rate:7.0f} env steps/s (goal >= 2000); bare physics of the same world "
              f"({substeps} substeps per step): {bare:7.0f} steps/s; env/physics {rate / bare:.2f}x")
        env.close()


if __name__ == "__main__":
    main()
