"""Per-step overhead of TTRReward and batched TTR lookup throughput.

Prints the raw env's step time (the baseline) and the wrapped env's, from the same run,
and the states per second of a batched lookup on a 3-D grid.

Run: python benchmarks/wrapper_overhead.py
"""

from __future__ import annotations

import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import ttr_plugins.envs  # noqa: F401
from ttr_adapters.gymnasium import TTRReward
from ttr_core import Grid, TTRFunction

CONFIG = Path(__file__).resolve().parents[1] / "examples" / "point_ttr.yaml"


def steps_per_second(env: gym.Env, n: int = 20000) -> float:
    env.reset(seed=0)
    action = np.zeros(2, dtype=np.float32)
    start = time.perf_counter()
    for _ in range(n):
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()
    return n / (time.perf_counter() - start)


def main() -> None:
    raw = gym.make("ttr_plugins.envs:TTRPoint-v0")
    wrapped = TTRReward(gym.make("ttr_plugins.envs:TTRPoint-v0"), CONFIG)
    steps_per_second(wrapped, 200)  # warm up numba
    raw_rate, wrapped_rate = steps_per_second(raw), steps_per_second(wrapped)
    overhead_us = 1e6 * (1 / wrapped_rate - 1 / raw_rate)
    print(f"raw env:     {raw_rate:10.0f} steps/s ({1e6 / raw_rate:.1f} us/step)")
    print(f"TTRReward:   {wrapped_rate:10.0f} steps/s ({1e6 / wrapped_rate:.1f} us/step)")
    print(f"overhead:    {overhead_us:.1f} us/step (goal <= 15), ratio {raw_rate / wrapped_rate:.2f}x")

    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (101, 101, 64), periodic=(2,))
    ttr = TTRFunction(np.random.default_rng(0).random(grid.shape), grid)
    states = np.random.default_rng(1).uniform(grid.lower, grid.upper, size=(10_000_000, 3))
    ttr(states[:1000])
    ttr(states[:10_000])  # warm both kernels: batches under 4,096 states run the serial one
    start = time.perf_counter()
    ttr(states)
    rate = len(states) / (time.perf_counter() - start)
    print(f"batched lookup (numba, 3-D, 10M states): {rate / 1e6:.1f} M states/s (goal >= 10)")


if __name__ == "__main__":
    main()
