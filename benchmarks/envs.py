"""Steps per second of the pybullet tasks in DIRECT mode, lidar included.

For each env it prints the full ``env.step`` rate (random actions, resets included) and,
from the same run, the baseline: the bare physics of the same world (``stepSimulation``
``substeps`` times per control step, no control, no lidar, no state reads).
Goal: at least 2,000 env steps per second on this machine.

Stores the figures in ``results/bench/envs.json`` (:mod:`record`).

Run: python benchmarks/envs.py [--no-save]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import record

import ttr_tasks  # noqa: F401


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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    record.add_arguments(parser, "envs")
    args = parser.parse_args()
    figures, rows = {}, []
    for env_id in ("ttr_tasks:TTRCar-v0", "ttr_tasks:TTRPlanarQuad-v0"):
        rate, env = env_rate(env_id)
        bare = physics_rate(env)
        substeps = env.unwrapped.substeps
        print(f"{env_id}: {rate:7.0f} env steps/s (goal >= 2000); bare physics of the same world "
              f"({substeps} substeps per step): {bare:7.0f} steps/s; env/physics {rate / bare:.2f}x")
        figures[env_id] = {"env_steps_per_s": rate, "physics_steps_per_s": bare, "substeps": substeps}
        rows.append([f"`{env_id.split(':')[1]}`", f"{rate:,.0f}", f"{bare:,.0f} ({substeps} substeps a step)",
                     f"{rate / bare:.2f}x", "met" if rate >= 2000 else "NOT met"])
        env.close()
    record.save(args, "envs", figures, {"rates": record.table(
        ["env", "env steps/s", "bare physics, steps/s (baseline)", "env / physics", "goal >= 2,000"], rows)})


if __name__ == "__main__":
    main()
