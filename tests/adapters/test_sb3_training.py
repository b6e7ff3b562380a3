"""A real training run: SB3 PPO learns the far point task with the TTR reward, not with the sparse one.

Slow (about a minute on a quiet machine, 15 on a busy one): `make test-all`. The default suite keeps
real PPO runs in tests/adapters/test_sb3.py and tests/experiments/test_experiment.py."""

import warnings

import numpy as np
import pytest
import yaml

CONFIG = "examples/point_far_ttr.yaml"
SEEDS = (0, 1, 2)
STEPS = 12_000


def success_rate(model, env_cfg, episodes=20):
    import gymnasium as gym

    env = gym.make(env_cfg["id"], **env_cfg["kwargs"])
    successes = 0
    for episode in range(episodes):
        obs, _ = env.reset(seed=1000 + episode)
        done = False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        successes += bool(info["is_success"])
    return successes / episodes


def train(transform, seed):
    from stable_baselines3 import PPO

    import ttr_adapters

    config = yaml.safe_load(open(CONFIG))
    config["transform"] = {"name": transform, "params": {}}
    env = ttr_adapters.make(config)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, learning_rate=3e-4, seed=seed, device="cpu", verbose=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model.learn(STEPS)
    return success_rate(model, config["env"])


@pytest.mark.slow
def test_ppo_learns_better_with_ttr_than_sparse():
    """Same seeds, same 12k-step budget: the TTR reward's mean success beats the sparse reward's by >= 0.3."""
    pytest.importorskip("stable_baselines3")
    ttr = [train("ttr", seed) for seed in SEEDS]
    sparse = [train("sparse", seed) for seed in SEEDS]
    print(f"success per seed: ttr {ttr}, sparse {sparse}")
    assert np.mean(ttr) - np.mean(sparse) >= 0.3
    assert max(ttr) >= 0.6
