"""Env steps per second of the torch-batched car, bare and with the TTR reward, from the same run.

For 1, 1024 and 4096 envs on the CPU (and on CUDA when available) it prints:

* ``bare``: ``BatchedCarEnv.step_tensors`` with the default backend (on the CPU the
  compiled kernels; ``--torch`` adds the tensor-op backend as the baseline);
* ``rsl-rl``: the same env as an rsl-rl VecEnv (``TensorEnvToRslRl``), and through
  ``RslRlTTRReward`` (the TTR progress reward of ``examples/car_rsl_rl.yaml``), with the
  wrapper's overhead over the bare VecEnv;
* ``sb3``: ``VectorEnvToSB3(env)`` bare (numpy observations and one info dict per env, as
  SB3 wants them), and under ``VecTTRReward``;
* on the CPU, the numpy wrappers' compiled step (:mod:`ttr_adapters.fused_arrays`) against
  their general path, in the same rounds: ``VecTTRReward`` with and without it, and the
  env as a gymnasium ``VectorEnv``, bare and under ``TTRRewardVector`` with and without it.

Then the ratios against issue 27's goals (:data:`GOALS`), from the same table, and where the
wrapper's time goes at 1,024 and 4,096 envs (:func:`reward_split`: the env's step, the reward,
and in it the compiled call of lookup and transform, timed inside the step loop).

Goals (issue 13): wrapper overhead <= 10 % at 4096 envs; >= 1 M env steps/s at 4096 envs
on the CPU for the bare car. Each of ``--repeats`` rounds times a block of steps of every
stack in turn; a rate is from the stack's median block, and each goal's ratio (the overhead
column too) is the median of its per-round ratios, so that the machine's drift cancels
within a round (the best of separate timings, used before 2026-12-23, let one slow block of
the bare VecEnv read as a ratio of 1.01x at 4,096 envs, and 1.21x to 1.27x in the next runs).
With ``--load N`` the whole table is repeated with N CPU-bound processes running.

Stores the figures in ``results/bench/batched_env.json`` (:mod:`record`).

Run: python benchmarks/batched_env.py [--steps 50] [--torch] [--load 2] [--no-save]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import record
import torch
import yaml
from wrapper_overhead import Load

from ttr_adapters.gymnasium_vector import TTRRewardVector
from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
from ttr_adapters.sb3 import VectorEnvToSB3, VecTTRReward
from ttr_tasks.batched_car import BatchedCarEnv

CONFIG = "examples/car_rsl_rl.yaml"


def block_seconds(step: Callable[[], object], steps: int, device: str) -> float:
    """Seconds per call of ``steps`` calls of ``step``."""
    start = time.perf_counter()
    for _ in range(steps):
        step()
    if device == "cuda":
        torch.cuda.synchronize()
    return (time.perf_counter() - start) / steps


def rates(n: int, steps: int, repeats: int, device: str, with_torch: bool) -> tuple[dict[str, float], dict[str, float]]:
    """Env steps/s of each stack at ``n`` envs, and the goals' ratios, from ``repeats`` rounds that time every
    stack in turn (a block of ``steps`` calls each): the rates from each stack's median block, each ratio the
    median of its per-round ratios, so that the machine's drift cancels within a round."""
    actions = torch.tensor([[1.0, 0.3]], device=device).repeat(n, 1)
    stacks: dict[str, tuple[Callable[[], object], int]] = {}
    backends = ["auto"] + (["torch"] if with_torch and device == "cpu" else [])
    for backend in backends:
        env = BatchedCarEnv(num_envs=n, device=device, backend=backend)
        env.reset_tensors(seed=0)
        stacks[f"bare ({env.backend})"] = (lambda env=env: env.step_tensors(actions), steps)
    plain = TensorEnvToRslRl(BatchedCarEnv(num_envs=n, device=device), seed=0)
    stacks["rsl-rl VecEnv"] = (lambda: plain.step(actions), steps)
    wrapped = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=n, device=device), seed=0), CONFIG)
    stacks["rsl-rl + RslRlTTRReward"] = (lambda: wrapped.step(actions), steps)
    config = yaml.safe_load(open(CONFIG))
    config["state"] = {"source": "obs", "indices": [0, 1, 2]}
    np_actions = actions.cpu().numpy()
    sb3_plain = VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device))
    sb3_plain.reset()
    stacks["sb3 VecEnv"] = (lambda: sb3_plain.step(np_actions), max(2, steps // 4))
    sb3 = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=n, device=device)), config)
    sb3.reset()
    stacks["sb3 VecTTRReward"] = (lambda: sb3.step(np_actions), max(2, steps // 4))
    if device == "cpu":  # the numpy wrappers' compiled step against their general path (ttr_adapters.fused_arrays)
        sb3_general = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=n)), config, ttr=sb3.reward_fn.ttr)
        sb3_general._fused = None
        sb3_general.reset()
        stacks["sb3 VecTTRReward, general path"] = (lambda: sb3_general.step(np_actions), max(2, steps // 4))
        vector = BatchedCarEnv(num_envs=n)
        vector.reset(seed=0)
        stacks["gymnasium VectorEnv"] = (lambda: vector.step(np_actions), max(2, steps // 4))
        for name, fused in (("gymnasium TTRRewardVector", True), ("gymnasium TTRRewardVector, general path", False)):
            wrapped_vector = TTRRewardVector(BatchedCarEnv(num_envs=n), config, ttr=sb3.reward_fn.ttr)
            if not fused:
                wrapped_vector._fused = None
            wrapped_vector.reset(seed=0)
            stacks[name] = (lambda w=wrapped_vector: w.step(np_actions), max(2, steps // 4))
    for step, _ in stacks.values():
        step()  # compile and warm
    times: dict[str, list[float]] = {name: [] for name in stacks}
    for _ in range(repeats):
        for name, (step, count) in stacks.items():
            times[name].append(block_seconds(step, count, device))
    rate = {name: n / statistics.median(seconds) for name, seconds in times.items()}
    per_round = {"rsl-rl time ratio": [w / p for w, p in zip(times["rsl-rl + RslRlTTRReward"], times["rsl-rl VecEnv"], strict=True)]}
    for ratio, (wrapped_name, plain_name) in THROUGHPUT_RATIOS.items():
        if wrapped_name in times:
            per_round[ratio] = [p / w for w, p in zip(times[wrapped_name], times[plain_name], strict=True)]
    return rate, {name: statistics.median(values) for name, values in per_round.items()}


def reward_split(n: int, steps: int = 2000) -> dict[str, float]:
    """Where ``RslRlTTRReward``'s time goes at ``n`` envs, timed inside the step loop (us per step, medians):
    the env's step, the wrapper's reward, and in it the compiled call (the lookup and the transform; the
    rest is the Python and torch calls that hand it the tensors and wrap its results)."""
    wrapped = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=n), seed=0), CONFIG)
    stepper, clock = wrapped._fused, time.perf_counter
    fused = stepper.fused
    kernel = fused.step
    times: dict[str, list[float]] = {"env step": [], "reward": [], "kernel": []}

    def timed(name: str, call: Callable) -> Callable:
        def run(*args: object) -> object:
            start = clock()
            result = call(*args)
            times[name].append(clock() - start)
            return result
        return run

    fused.step = timed("kernel", kernel)  # on this instance only
    actions = torch.tensor([[1.0, 0.3]]).repeat(n, 1)
    for _ in range(steps):
        start = clock()
        obs, rewards, dones, extras = wrapped.env.step(actions)
        middle = clock()
        stepper.step(obs, rewards, dones, extras)
        times["env step"].append(middle - start)
        times["reward"].append(clock() - middle)
    split = {name: 1e6 * statistics.median(values[steps // 10:]) for name, values in times.items()}
    split["calls"] = split["reward"] - split["kernel"]
    return split


#: each throughput ratio: (wrapped stack, the stack it wraps)
THROUGHPUT_RATIOS = {
    "sb3 throughput ratio": ("sb3 VecTTRReward", "sb3 VecEnv"),
    "sb3 general path throughput ratio": ("sb3 VecTTRReward, general path", "sb3 VecEnv"),
    "gymnasium throughput ratio": ("gymnasium TTRRewardVector", "gymnasium VectorEnv"),
    "gymnasium general path throughput ratio": ("gymnasium TTRRewardVector, general path", "gymnasium VectorEnv"),
}
#: the stacks of the docs' first table (rsl-rl and SB3); numpy_rows() gives the numpy wrappers' own
MAIN_STACKS = ("bare (numba)", "bare (torch)", "rsl-rl VecEnv", "rsl-rl + RslRlTTRReward", "sb3 VecEnv",
               "sb3 VecTTRReward")


#: issue 27's goals, on the CPU: RslRlTTRReward's time per step over the bare rsl-rl VecEnv's (at most),
#: and VecTTRReward's throughput over the SB3 VecEnv it wraps (at least)
GOALS = {"rsl-rl time ratio": (1.10, (1024, 4096)), "sb3 throughput ratio": (0.5, (1024,))}


def goal_lines(found: list[dict]) -> list[str]:
    """One line per goal and env count: the ratio measured in this run, the goal, met or not."""
    lines = []
    for f in found:
        if f["device"] != "cpu":
            continue
        ratios = f["ratios"]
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
    print(f"\n{label}: env steps/s (median of {args.repeats} rounds, the stacks timed in turn in each)")
    found = []
    for device in devices:
        for n in (1, 1024, 4096):
            steps = max(args.steps, 2000 // n)
            r, ratios = rates(n, steps, args.repeats, device, args.torch)
            overhead = 100 * (ratios["rsl-rl time ratio"] - 1)
            cells = "  ".join(f"{name} {value:11,.0f}" for name, value in r.items())
            print(f"{device:>4} {n:>5} envs: {cells}  | TTR wrapper overhead {overhead:5.1f} %")
            found.append({"device": device, "envs": n, "rates": r, "ratios": ratios, "overhead_percent": overhead})
    print("goals (issue 27), ratios from this table:", *goal_lines(found), sep="\n")
    for f in found:
        if f["device"] == "cpu" and f["envs"] > 1:
            f["reward_split_us"] = split = reward_split(f["envs"])
            print(f"  where the reward's time goes at {f['envs']:,} envs (us per step, timed in the step loop): "
                  + ", ".join(f"{name} {value:.0f}" for name, value in split.items()))
    return found


def rows_of(found: list[dict]) -> tuple[list[str], list[list]]:
    """The docs' table: one row per device and env count, steps/s per stack, and the overheads."""
    names = [name for name in found[0]["rates"] if name in MAIN_STACKS]
    columns = ["device", "envs", *names, "RslRlTTRReward overhead", "VecTTRReward / SB3 VecEnv"]
    rows = []
    for f in found:
        rows.append([f["device"], f"{f['envs']:,}", *(f"{f['rates'].get(n, float('nan')):,.0f}" for n in names),
                     f"{f['overhead_percent']:.1f} %", f"{f['ratios']['sb3 throughput ratio']:.2f}x"])
    return columns, rows


def numpy_rows(found: list[dict]) -> tuple[list[str], list[list]]:
    """The docs' table of the numpy wrappers at each env count: throughput over the VecEnv they wrap, the compiled
    step against the general path (the same run)."""
    columns = ["envs", "VecTTRReward / SB3 VecEnv", "general path", "TTRRewardVector / gymnasium VectorEnv",
               "general path"]
    names = ["sb3 throughput ratio", "sb3 general path throughput ratio", "gymnasium throughput ratio",
             "gymnasium general path throughput ratio"]
    rows = [[f"{f['envs']:,}", *(f"{f['ratios'][name]:.2f}x" for name in names)]
            for f in found if f["device"] == "cpu" and names[-1] in f["ratios"]]
    return columns, rows


def split_rows(found: list[dict]) -> tuple[list[str], list[list]]:
    """The docs' table of :func:`reward_split`: one row per env count."""
    names = ["env step", "reward", "kernel", "calls"]
    rows = [[f"{f['envs']:,}", *(f"{f['reward_split_us'][name]:.0f}" for name in names),
             f"{f['reward_split_us']['reward'] / f['reward_split_us']['env step']:.2f}"]
            for f in found if "reward_split_us" in f]
    headers = {"kernel": "kernel, lookup included (us)"}
    return ["envs", *(headers.get(name, f"{name} (us)") for name in names), "reward / env step"], rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--torch", action="store_true", help="also time the tensor-op backend on the CPU")
    parser.add_argument("--load", type=int, default=0, help="CPU-bound background processes for a second table")
    record.add_arguments(parser, "batched_env")
    args = parser.parse_args()
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads; goals at 4096 envs on the CPU: bare "
          ">= 1,000,000 steps/s, TTR wrapper overhead <= 10 %")
    figures = {"quiet": table(args, "quiet")}
    tables = {"quiet": record.table(*rows_of(figures["quiet"])), "split": record.table(*split_rows(figures["quiet"])),
              "numpy_quiet": record.table(*numpy_rows(figures["quiet"]))}
    if args.load:
        with Load(args.load):  # the same background load as benchmarks/wrapper_overhead.py
            figures["busy"] = table(args, f"busy ({args.load} CPU-bound processes)")
        tables["busy"] = record.table(*rows_of(figures["busy"]))
        tables["numpy_busy"] = record.table(*numpy_rows(figures["busy"]))
    record.save(args, "batched_env", figures, tables)


if __name__ == "__main__":
    main()
