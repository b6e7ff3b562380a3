"""Train rsl-rl's PPO on the torch-batched car with the TTR reward (rsl-rl-lib 5.5 or later).

No rsl-rl code changes: ``TensorEnvToRslRl`` makes the batched car an rsl-rl ``VecEnv``,
``RslRlTTRReward`` replaces its sparse reward with the TTR reward of
``examples/car_rsl_rl.yaml``, and ``OnPolicyRunner`` trains as usual; TensorBoard shows
``/ttr/ep_shaped``, ``/ttr/ep_original``, ``/ttr/ep_ttr`` and ``/env/success_rate``.

``--record FILE.json`` also stores the share of the episodes that ended at the goal in
each iteration (counted by :class:`EpisodeOutcomes`), and a one-row table of the run for
``docs/rsl-rl.md`` (``results/rsl_rl/``).

Run: python examples/rsl_rl_car.py [--envs 1024] [--iterations 200] [--log-dir out/rsl_rl_car] [--config FILE]
                                   [--layout paper] [--record FILE.json]
"""

from __future__ import annotations

import argparse
import datetime
import json
import sys
import time
from pathlib import Path

import torch
from rsl_rl.runners import OnPolicyRunner

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
from ttr_tasks.batched_car import BatchedCarEnv

CONFIG = Path(__file__).with_name("car_rsl_rl.yaml")


def train_cfg(steps_per_env: int = 24) -> dict:
    """The runner config: rsl-rl-lib 5.5+ keys (``obs_groups``, ``actor``/``critic`` models, ``algorithm``)."""
    model = {"class_name": "MLPModel", "hidden_dims": [128, 128], "activation": "elu", "obs_normalization": True}
    return {
        "num_steps_per_env": steps_per_env,
        "save_interval": 50,
        "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
        "actor": {**model, "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.6}},
        "critic": model,
        "algorithm": {"class_name": "PPO", "learning_rate": 1e-3, "num_learning_epochs": 5, "num_mini_batches": 4,
                      "gamma": 0.99, "lam": 0.95, "entropy_coef": 0.005, "desired_kl": 0.01},
    }


class EpisodeOutcomes:
    """Counts, per learning iteration, the episodes that ended and those that ended at the goal.

    It replaces ``env.step`` of an rsl-rl VecEnv whose ``extras`` carry ``is_success`` (the
    batched car's do); rsl-rl calls ``step`` ``steps_per_env`` times per iteration.

    Attributes:
        ended: episodes that ended, per iteration.
        goal: of those, the ones that reached the goal.
    """

    def __init__(self, env: RslRlTTRReward, steps_per_env: int) -> None:
        self.steps_per_env, self.ended, self.goal, self._steps = steps_per_env, [], [], 0
        self._step = env.step
        env.step = self.step

    def step(self, actions: torch.Tensor) -> tuple:
        obs, rewards, dones, extras = self._step(actions)
        if self._steps % self.steps_per_env == 0:
            self.ended.append(0)
            self.goal.append(0)
        self._steps += 1
        ended = dones.bool()
        self.ended[-1] += int(ended.sum())
        self.goal[-1] += int((extras["is_success"].bool() & ended).sum())
        return obs, rewards, dones, extras

    def shares(self) -> list[float]:
        """The goal share of the episodes that ended, per iteration (0 where none ended)."""
        return [g / e if e else 0.0 for g, e in zip(self.goal, self.ended, strict=True)]


def main(envs: int = 1024, iterations: int = 200, log_dir: str | None = "out/rsl_rl_car", steps_per_env: int = 24,
         device: str = "cpu", config: str | Path = CONFIG, layout: str = "paper",
         record: str | Path | None = None) -> OnPolicyRunner:
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=envs, device=device, layout=layout), seed=0), config)
    outcomes = EpisodeOutcomes(env, steps_per_env)
    runner = OnPolicyRunner(env, train_cfg(steps_per_env), log_dir=log_dir, device=device)
    start = time.perf_counter()
    runner.learn(num_learning_iterations=iterations, init_at_random_ep_len=True)
    if record is not None:
        save_record(Path(record), outcomes, envs * steps_per_env, time.perf_counter() - start, config, layout)
    return runner


def save_record(path: Path, outcomes: EpisodeOutcomes, steps_per_iteration: int, wall_s: float,
                config: str | Path, layout: str) -> None:
    """Store the run's per-iteration goal shares and its one-row table (``docs/rsl-rl.md``)."""
    shares = outcomes.shares()
    first = next((i for i, s in enumerate(shares) if s >= 0.9), None)
    marks = [i for i in (9, 19, 29, 49, 99, 199) if i < len(shares)]
    row = [f"`{Path(config).name}`" if not isinstance(config, dict) else "config dict",
           ", ".join(f"{shares[i]:.2f} at {i + 1}" for i in marks),
           "not reached" if first is None else f"{(first + 1) * steps_per_iteration / 1e6:.2f} M (iteration {first + 1})",
           f"{(len(shares)) * steps_per_iteration / 1e6:.2f} M in {wall_s:.0f} s"]
    data = {"command": "python examples/rsl_rl_car.py " + " ".join(sys.argv[1:]),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "layout": layout, "steps_per_iteration": steps_per_iteration, "wall_s": wall_s,
            "goal_share": shares, "ended": outcomes.ended,
            "tables": {"run": {"columns": ["reward config", "goal share of ended episodes, at iteration",
                                           "env steps to 0.90", "env steps, wall time"], "rows": [row]}}}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n")
    print(f"stored in {path}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=1024)
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--log-dir", default="out/rsl_rl_car")
    parser.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    parser.add_argument("--config", default=str(CONFIG), help="the TTR reward config (default: examples/car_rsl_rl.yaml)")
    parser.add_argument("--layout", default="paper", help="the car layout: paper, blocked or trap")
    parser.add_argument("--record", default=None, help="store the per-iteration goal shares in this JSON file")
    parser.add_argument("--threads", type=int, default=1,
                        help="torch CPU threads (default 1: small nets run several times slower with more here)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    main(args.envs, args.iterations, args.log_dir, device=args.device, config=args.config, layout=args.layout,
         record=args.record)
