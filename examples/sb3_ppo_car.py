"""Stable-Baselines3 PPO on the torch-batched car with the TTR progress reward: a plain SB3 script.

``VecTTRReward`` replaces the car's sparse reward on the SB3 VecEnv, inside ``VecNormalize``
(which must be outside it), and ``TTRLoggerCallback`` logs the episode sums of the shaped
reward, the env's own reward and each reward part. Nothing in SB3 changes.

Run: python examples/sb3_ppo_car.py [--steps 150000]
"""

from __future__ import annotations

import argparse

import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from ttr_adapters.sb3 import TTRLoggerCallback, VectorEnvToSB3, VecTTRReward
from ttr_tasks.batched_car import BatchedCarEnv


def main(steps: int = 150_000, envs: int = 16, seed: int = 0) -> PPO:
    config = yaml.safe_load(open("examples/car_rsl_rl.yaml"))  # the car's TTR and the progress reward
    config["state"] = {"source": "obs", "indices": [0, 1, 2]}  # SB3 observations are plain arrays
    venv = VecMonitor(VectorEnvToSB3(BatchedCarEnv(num_envs=envs)))
    venv = VecNormalize(VecTTRReward(venv, config), norm_obs=True, norm_reward=True)
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=512, seed=seed, device="cpu", verbose=1)
    return model.learn(steps, callback=TTRLoggerCallback())


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=150_000)
    main(parser.parse_args().steps)
