"""Env steps per second of the torch-batched car, bare and with the TTR reward, from the same run.

For 1, 1024 and 4096 envs on the CPU (and on CUDA when available), it prints the bare
``step_tensors`` rate and the rate through ``VecTTRReward(VectorEnvToSB3(env))`` (numpy
observations, batched numba lookup), and their ratio. Goals (issue 13): wrapper overhead
<= 10 % at 4096 envs; >= 1 M env steps/s at 4096 envs for the bare car.

Run: python benchmarks/batched_env.py [--steps 50]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch
import yaml

from ttr_adapters.sb3 import VectorEnvToSB3, VecTTRReward
from ttr_plugins.envs.batched_car import BatchedCarEnv


def bare_rate(n: int, steps: int, device: str) -> float:
    env = BatchedCarEnv(num_envs=n, device=device)
    env.reset_tensors(seed=0)
    actions = torch.tensor([[1.0, 0.3]], device=env.device).repeat(n, 1)
    env.step_tensors(actions)
    start = time.perf_counter()
    for _ in range(steps):
        env.step_tensors(actions)
    if device == "cuda":
        torch.cuda.synchronize()
    return n * steps / (time.perf_counter() - start)


def wrapped_rate(n: int, steps: int, device: str) -> float:
    config = yaml.safe_load(open("examples/car_ttr.yaml"))
    config.pop("env")
    venv = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device)), config)
    venv.reset()
    actions = np.tile(np.array([[1.0, 0.3]], dtype=np.float32), (n, 1))
    venv.step(actions)
    start = time.perf_counter()
    for _ in range(steps):
        venv.step(actions)
    return n * steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=50)
    args = parser.parse_args()
    devices = ["cpu"] + (["cuda"] if torch.cuda.is_available() else [])
    print(f"torch {torch.__version__}, threads {torch.get_num_threads()}")
    for device in devices:
        for n in (1, 1024, 4096):
            steps = max(args.steps, 2000 // n)
            bare, wrapped = bare_rate(n, steps, device), wrapped_rate(n, steps, device)
            print(f"{device:>4} {n:>5} envs: bare {bare:12,.0f} steps/s   with VecTTRReward {wrapped:12,.0f} steps/s   "
                  f"overhead {100 * (bare / wrapped - 1):6.1f} %")


if __name__ == "__main__":
    main()
