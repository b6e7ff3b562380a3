"""Wrap three envs by config alone: a built-in task, a gymnasium env and a third-party PettingZoo env.

Each YAML file names the env, where the low-dimensional state sits in its observation,
the approximate model, the grid, the goal and the reward transform; no Python is written
for any of them. The script steps each wrapped env with random actions and checks the
TTR part of every reward against phi at the state read from the observation.

Run: python examples/wrap_by_config.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import ttr_adapters

HERE = Path(__file__).parent


def single_env(config: str, indices: list[int], steps: int = 20, seed: int = 0) -> float:
    """Step ``ttr_adapters.make(config)``; the largest gap between ``info["ttr"]`` and phi of ``obs[indices]``."""
    env = ttr_adapters.make(HERE / config)
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    phi, gap = env.get_wrapper_attr("ttr"), 0.0  # the wrapper's TTR function
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        gap = max(gap, abs(info["ttr"] - float(phi(np.asarray(obs, dtype=float)[indices]))))
        if terminated or truncated:
            obs, _ = env.reset()
    env.close()
    return gap


def pettingzoo_env(steps: int = 10) -> float:
    """mpe2's simple_v3 through TTRRewardParallel and examples/mpe_simple_ttr.yaml; the same gap."""
    from mpe2 import simple_v3

    from ttr_adapters.pettingzoo import TTRRewardParallel

    env = TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=50), HERE / "mpe_simple_ttr.yaml")
    obs, _ = env.reset(seed=0)
    phi, gap = env.rewards_fn["agent_0"].ttr, 0.0
    for _ in range(steps):
        obs, _, _, _, infos = env.step({"agent_0": env.action_space("agent_0").sample()})
        gap = max(gap, abs(infos["agent_0"]["ttr"] - float(phi(obs["agent_0"][2:4].astype(float)))))
    return gap


def main() -> dict[str, float]:
    gaps = {
        "TTRPoint-v0 (built-in), examples/point_ttr.yaml": single_env("point_ttr.yaml", [0, 1]),
        "MountainCarContinuous-v0 (gymnasium, CasADi model)": single_env("gallery/mountain_car_ttr.yaml", [0, 1]),
    }
    try:
        gaps["mpe2 simple_v3 (PettingZoo, third-party)"] = pettingzoo_env()
    except ImportError:
        print("mpe2 is not installed (dev extra): skipping the PettingZoo env")
    for name, gap in gaps.items():
        print(f"{name}: info['ttr'] equals phi(state from obs) within {gap:.1e}")
    return gaps


if __name__ == "__main__":
    main()
