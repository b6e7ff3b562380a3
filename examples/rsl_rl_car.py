"""Train rsl-rl's PPO on the torch-batched car with the TTR reward (rsl-rl-lib 5.5 or later).

No rsl-rl code changes: ``TensorEnvToRslRl`` makes the batched car an rsl-rl ``VecEnv``,
``RslRlTTRReward`` replaces its sparse reward with the TTR reward of
``examples/car_rsl_rl.yaml``, and ``OnPolicyRunner`` trains as usual; TensorBoard shows
``/ttr/ep_shaped``, ``/ttr/ep_original``, ``/ttr/ep_ttr`` and ``/env/success_rate``.

Run: python examples/rsl_rl_car.py [--envs 1024] [--iterations 200] [--log-dir out/rsl_rl_car] [--config FILE]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch
from rsl_rl.runners import OnPolicyRunner

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
from ttr_plugins.envs.batched_car import BatchedCarEnv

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


def main(envs: int = 1024, iterations: int = 200, log_dir: str | None = "out/rsl_rl_car", steps_per_env: int = 24,
         device: str = "cpu", config: str | Path = CONFIG) -> OnPolicyRunner:
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=envs, device=device), seed=0), config)
    runner = OnPolicyRunner(env, train_cfg(steps_per_env), log_dir=log_dir, device=device)
    runner.learn(num_learning_iterations=iterations, init_at_random_ep_len=True)
    return runner


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=1024)
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--log-dir", default="out/rsl_rl_car")
    parser.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    parser.add_argument("--config", default=str(CONFIG), help="the TTR reward config (default: examples/car_rsl_rl.yaml)")
    args = parser.parse_args()
    main(args.envs, args.iterations, args.log_dir, device=args.device, config=args.config)
