"""Env steps per second of the torch-batched car, bare and with the TTR reward, from the same run.

For 1, 1024 and 4096 envs on the CPU (and on CUDA when available) it prints:

* ``bare``: ``BatchedCarEnv.step_tensors`` with the default backend (on the CPU the
  compiled kernels; ``--torch`` adds the tensor-op backend as the baseline);
* ``rsl-rl``: the same env as an rsl-rl VecEnv (``TensorEnvToRslRl``), and through
  ``RslRlTTRReward`` (the TTR progress reward of ``examples/car_rsl_rl.yaml``), with the
  wrapper's overhead over the bare VecEnv;
* ``sb3``: ``VecTTRReward(VectorEnvToSB3(env))`` (numpy observations and one info dict per
  env, as SB3 wants them).

Goals (issue 13): wrapper overhead <= 10 % at 4096 envs; >= 1 M env steps/s at 4096 envs
on the CPU for the bare car. Each rate is the best of ``--repeats`` timings; with
``--load N`` the whole table is repeated with N CPU-bound processes running.

Stores the figures in ``results/bench/batched_env.json`` (:mod:`record`).

Run: python benchmarks/batched_env.py [--steps 50] [--torch] [--load 2] [--no-save]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import record
import torch
import yaml
from wrapper_overhead import Load

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
from ttr_adapters.sb3 import VectorEnvToSB3, VecTTRReward
from ttr_plugins.envs.batched_car import BatchedCarEnv

CONFIG = "examples/car_rsl_rl.yaml"


def best_rate(step: Callable[[], object], n: int, steps: int, repeats: int, device: str) -> float:
    """Best env steps/s of ``steps`` calls of ``step`` over ``repeats`` timings."""
    step()
    best = 0.0
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            step()
        if device == "cuda":
            torch.cuda.synchronize()
        best = max(best, n * steps / (time.perf_counter() - start))
    return best


def rates(n: int, steps: int, repeats: int, device: str, with_torch: bool) -> dict[str, float]:
    actions = torch.tensor([[1.0, 0.3]], device=device).repeat(n, 1)
    out: dict[str, float] = {}
    backends = ["auto"] + (["torch"] if with_torch and device == "cpu" else [])
    for backend in backends:
        env = BatchedCarEnv(num_envs=n, device=device, backend=backend)
        env.reset_tensors(seed=0)
        out[f"bare ({env.backend})"] = best_rate(lambda env=env: env.step_tensors(actions), n, steps, repeats, device)
    plain = TensorEnvToRslRl(BatchedCarEnv(num_envs=n, device=device), seed=0)
    out["rsl-rl VecEnv"] = best_rate(lambda: plain.step(actions), n, steps, repeats, device)
    wrapped = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=n, device=device), seed=0), CONFIG)
    out["rsl-rl + RslRlTTRReward"] = best_rate(lambda: wrapped.step(actions), n, steps, repeats, device)
    config = yaml.safe_load(open(CONFIG))
    config["state"] = {"source": "obs", "indices": [0, 1, 2]}
    sb3 = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device)), config)
    sb3.reset()
    np_actions = actions.cpu().numpy()
    out["sb3 VecTTRReward"] = best_rate(lambda: sb3.step(np_actions), n, max(2, steps // 4), repeats, device)
    return out


def table(args: argparse.Namespace, label: str) -> list[dict]:
    """Print one table of rates; returns its rows (device, envs, rates, overhead)."""
    devices = ["cpu"] + (["cuda"] if torch.cuda.is_available() else [])
    print(f"\n{label}: env steps/s (best of {args.repeats})")
    found = []
    for device in devices:
        for n in (1, 1024, 4096):
            steps = max(args.steps, 2000 // n)
            r = rates(n, steps, args.repeats, device, args.torch)
            overhead = 100 * (r["rsl-rl VecEnv"] / r["rsl-rl + RslRlTTRReward"] - 1)
            cells = "  ".join(f"{name} {value:11,.0f}" for name, value in r.items())
            print(f"{device:>4} {n:>5} envs: {cells}  | TTR wrapper overhead {overhead:5.1f} %")
            found.append({"device": device, "envs": n, "rates": r, "overhead_percent": overhead})
    return found


def rows_of(found: list[dict]) -> tuple[list[str], list[list]]:
    """The docs' table: one row per device and env count, steps/s per stack, and the overheads."""
    names = list(found[0]["rates"])
    columns = ["device", "envs", *names, "RslRlTTRReward overhead", "VecTTRReward / bare"]
    rows = []
    for f in found:
        bare = next(v for k, v in f["rates"].items() if k.startswith("bare"))
        rows.append([f["device"], f"{f['envs']:,}", *(f"{f['rates'].get(n, float('nan')):,.0f}" for n in names),
                     f"{f['overhead_percent']:.1f} %", f"{f['rates']['sb3 VecTTRReward'] / bare:.2f}x"])
    return columns, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--torch", action="store_true", help="also time the tensor-op backend on the CPU")
    parser.add_argument("--load", type=int, default=0, help="CPU-bound background processes for a second table")
    record.add_arguments(parser, "batched_env")
    args = parser.parse_args()
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads; goals at 4096 envs on the CPU: bare "
          ">= 1,000,000 steps/s, TTR wrapper overhead <= 10 %")
    figures = {"quiet": table(args, "quiet")}
    tables = {"quiet": record.table(*rows_of(figures["quiet"]))}
    if args.load:
        with Load(args.load):  # the same background load as benchmarks/wrapper_overhead.py
            figures["busy"] = table(args, f"busy ({args.load} CPU-bound processes)")
        tables["busy"] = record.table(*rows_of(figures["busy"]))
    record.save(args, "batched_env", figures, tables)


if __name__ == "__main__":
    main()
