"""Env steps per second of the torch-batched car, bare and with the TTR reward, from the same run.

For 1, 1024 and 4096 envs on the CPU (and on CUDA when available) it prints:

* ``bare``: ``BatchedCarEnv.step_tensors`` with the default backend (on the CPU the
  compiled kernels; ``--torch`` adds the tensor-op backend as the baseline);
* ``rsl-rl``: the same env as an rsl-rl VecEnv (``TensorEnvToRslRl``), and through
  ``RslRlTTRReward`` (the TTR progress reward of ``examples/car_rsl_rl.yaml``), with the
  wrapper's overhead over the bare VecEnv;
* ``sb3``: ``VectorEnvToSB3(env)`` bare (numpy observations and one info dict per env, as
  SB3 wants them), and under ``VecTTRReward``.

Then the ratios against issue 27's goals (:data:`GOALS`), from the same table.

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
from ttr_tasks.batched_car import BatchedCarEnv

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
    np_actions = actions.cpu().numpy()
    sb3_plain = VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device))
    sb3_plain.reset()
    out["sb3 VecEnv"] = best_rate(lambda: sb3_plain.step(np_actions), n, max(2, steps // 4), repeats, device)
    sb3 = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device)), config)
    sb3.reset()
    out["sb3 VecTTRReward"] = best_rate(lambda: sb3.step(np_actions), n, max(2, steps // 4), repeats, device)
    return out


#: issue 27's goals, on the CPU: RslRlTTRReward's time per step over the bare rsl-rl VecEnv's (at most),
#: and VecTTRReward's throughput over the SB3 VecEnv it wraps (at least)
GOALS = {"rsl-rl time ratio": (1.10, (1024, 4096)), "sb3 throughput ratio": (0.5, (1024,))}


def goal_lines(found: list[dict]) -> list[str]:
    """One line per goal and env count: the ratio measured in this run, the goal, met or not."""
    lines = []
    for f in found:
        if f["device"] != "cpu":
            continue
        r = f["rates"]
        ratios = {"rsl-rl time ratio": r["rsl-rl VecEnv"] / r["rsl-rl + RslRlTTRReward"],
                  "sb3 throughput ratio": r["sb3 VecTTRReward"] / r["sb3 VecEnv"]}
        for name, (goal, sizes) in GOALS.items():
            if f["envs"] in sizes:
                met = ratios[name] <= goal if name.startswith("rsl-rl") else ratios[name] >= goal
                bound = "<=" if name.startswith("rsl-rl") else ">="
                lines.append(f"  {name} at {f['envs']:,} envs: {ratios[name]:.2f}x (goal {bound} {goal:.2f}x) "
                             f"{'met' if met else 'NOT met'}")
    return lines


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
    print("goals (issue 27), ratios from this table:", *goal_lines(found), sep="\n")
    return found


def rows_of(found: list[dict]) -> tuple[list[str], list[list]]:
    """The docs' table: one row per device and env count, steps/s per stack, and the overheads."""
    names = list(found[0]["rates"])
    columns = ["device", "envs", *names, "RslRlTTRReward overhead", "VecTTRReward / SB3 VecEnv"]
    rows = []
    for f in found:
        rows.append([f["device"], f"{f['envs']:,}", *(f"{f['rates'].get(n, float('nan')):,.0f}" for n in names),
                     f"{f['overhead_percent']:.1f} %", f"{f['rates']['sb3 VecTTRReward'] / f['rates']['sb3 VecEnv']:.2f}x"])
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
