"""Two Dubins cars, each to its own goal, with per-agent TTR rewards on a PettingZoo ParallelEnv.

``TTRRewardParallel`` gives each agent the reward of its section of
``examples/multi_car_ttr.yaml`` (shared model, grid and obstacles; its own goal). A
greedy controller that turns each car towards lower TTR drives both home; the example
prints each agent's episode totals from ``infos[agent]["ttr_episode"]``.

Run: python examples/pettingzoo_multi_car.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ttr_adapters.pettingzoo import TTRRewardParallel
from ttr_tasks.multi_car import MultiCarEnv

CONFIG = Path(__file__).with_name("multi_car_ttr.yaml")
TURNS = np.linspace(-1.0, 1.0, 9)


def greedy_action(ttr, state: np.ndarray) -> np.ndarray:
    """Full speed, with the turn rate whose 0.1 s Dubins arc ends at the lowest TTR."""
    candidates = []
    for omega in TURNS:
        s = state.copy()
        for _ in range(5):
            s = s + 0.02 * np.array([np.cos(s[2]), np.sin(s[2]), omega])
        candidates.append(s)
    return np.array([1.0, TURNS[int(np.argmin(ttr(np.array(candidates))))]], dtype=np.float32)


def main(seed: int = 0) -> dict[str, dict[str, float]]:
    env = TTRRewardParallel(MultiCarEnv(num_cars=2), CONFIG)
    _, infos = env.reset(seed=seed)
    states = {agent: infos[agent]["state"] for agent in env.agents}
    totals: dict[str, dict[str, float]] = {}
    while env.agents:
        actions = {agent: greedy_action(env.rewards_fn[agent].ttr, states[agent]) for agent in env.agents}
        _, rewards, terminations, truncations, infos = env.step(actions)
        for agent in rewards:
            states[agent] = infos[agent]["state"]
            if "ttr_episode" in infos[agent]:
                totals[agent] = infos[agent]["ttr_episode"] | {"success": float(infos[agent]["is_success"])}
    for agent, sums in sorted(totals.items()):
        print(f"{agent}: success {sums['success']:.0f}, shaped return {sums['shaped']:8.1f}, "
              f"env return {sums['original']:7.1f}, TTR progress {sums['progress']:5.2f} s")
    return totals


if __name__ == "__main__":
    main()
