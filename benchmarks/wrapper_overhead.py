"""Per-step overhead of the TTR reward wrappers, quiet and on a busy machine, and batched lookup throughput.

The matrix: each state source (obs, info, attr, callable) x each event source (info,
ttr_goal, none) with the ``ttr`` transform, and each registered transform with the obs
state and info events, on ``TTRPoint-v0`` (a numpy env of about 10-50 us per step). Every
cell reports the wrapped env's step time minus the raw env's, both measured in the same
run, in 15 alternating short blocks, and that overhead relative to the raw step. The first
row is a floor: a hand-written wrapper (:class:`FloorWrapper`) doing only the work any TTR
wrapper must; each cell times the floor in its own blocks too (raw, floor, wrapped in turn), and
its ratio over the floor (issue 27's goal, in thread CPU time) is the median of the blocks'
ratios, so that neither the machine's drift between cells nor a disturbed block enters it. Each
cell also gives the overhead in this thread's CPU time: under load it
leaves out the time the scheduler gives the background processes, so it shows the work a
step does apart from its share of the cores. It runs twice: on a quiet machine, and with ``--load`` CPU-bound
processes that the benchmark starts itself (a learner keeps the cores busy during
training). torch is imported first, as in a training script. Then the batched numpy lookup
on a 3-D grid, quiet and under load.

Stores the figures in ``results/bench/wrapper_overhead.json`` (:mod:`record`).

Run: python benchmarks/wrapper_overhead.py [--load 2] [--steps 3000] [--quick] [--no-save]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numba
import numpy as np
import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import gymnasium as gym  # noqa: E402
import torch  # noqa: E402,F401  (imported as in a training script: its thread pools exist)

import ttr_tasks  # noqa: E402,F401
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector  # noqa: E402
from ttr_core import Grid, TTRFunction  # noqa: E402
from ttr_core.artifact.interpolate import _multilinear_point, _scratch, grid_arrays  # noqa: E402
from ttr_core.artifact.multilinear import serial3  # noqa: E402
from ttr_core.plugins.registry import get_registry  # noqa: E402
from ttr_tasks.point import PointGoalEnv  # noqa: E402

GOAL_US = 15.0


class PointWithInfo(PointGoalEnv):
    """TTRPoint with its state also in ``info["state"]`` (the raw baseline uses it too)."""

    def step(self, action):  # noqa: ANN001, ANN201
        obs, reward, terminated, truncated, info = super().step(action)
        info["state"] = self.state
        return obs, reward, terminated, truncated, info

    def reset(self, *, seed=None, options=None):  # noqa: ANN001, ANN201
        obs, info = super().reset(seed=seed, options=options)
        info["state"] = self.state
        return obs, info


def point_state(env, obs, info):  # noqa: ANN001, ANN201
    """The ``callable`` state source of the benchmark."""
    return env.unwrapped.state


STATE_SOURCES = {
    "obs": {"source": "obs", "indices": [0, 1]},
    "info": {"source": "info", "key": "state"},
    "attr": {"source": "attr", "path": "state"},
    "callable": {"source": "callable", "fn": "__main__:point_state"},
    "expression": {"source": "expression", "components": ["obs[0]", "obs[1]"]},
}
EVENT_SOURCES = {
    "info": ({"source": "info", "key": "is_success"}, {"source": "info", "key": "collision"}),
    "ttr_goal": ({"source": "ttr_goal"}, {"source": "none"}),
    "none": ({"source": "none"}, {"source": "none"}),
}
TRANSFORM_PARAMS = {
    "distance": {"target": [0.6, 0.6]}, "distance_progress": {"target": [0.6, 0.6]},
    "distance_potential": {"target": [0.6, 0.6]},
}


def config(state: dict, events: tuple[dict, dict], transform: str) -> dict:
    return {
        "state": state, "goal_detection": events[0], "collision_detection": events[1],
        "transform": {"name": transform, "params": TRANSFORM_PARAMS.get(transform, {})},
        "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
        "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [41, 41]},
        "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15},
    }


def time_steps(env: gym.Env, n: int) -> tuple[float, float]:
    """Wall-clock and CPU seconds per step over ``n`` steps of a fixed action (resets included, as in
    training). CPU time is this thread's (``time.thread_time``): it leaves out the time the scheduler
    gives other processes, so under load it shows the work a step does, apart from its share of the cores."""
    env.reset(seed=0)
    action = np.array([0.3, 0.2], dtype=np.float32)
    start, cpu = time.perf_counter(), time.thread_time()
    for _ in range(n):
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()
    return (time.perf_counter() - start) / n, (time.thread_time() - cpu) / n


def overhead(raw: gym.Env, wrapped: gym.Env, floor: gym.Env, n: int, pairs: int = 15
             ) -> tuple[float, float, float, float]:
    """The raw step time, the wall-clock overhead and the CPU overhead (us), and the cell's CPU overhead over the
    floor's, medians over ``pairs`` short blocks of ``n // 5`` steps, raw, floor and wrapped in turn.

    The ratio is taken block by block, ``(wrapped - raw) / (floor - raw)`` in thread CPU time: a slowdown of the
    machine that lasts the block scales all three and cancels, and the median leaves out a block disturbed
    in part.
    """
    block = max(200, n // 5)
    raws, walls, cpus, ratios = [], [], [], []
    for _ in range(pairs):
        r, r_cpu = time_steps(raw, block)
        _, f_cpu = time_steps(floor, block)
        w, w_cpu = time_steps(wrapped, block)
        raws.append(r)
        walls.append(w - r)
        cpus.append(w_cpu - r_cpu)
        ratios.append((w_cpu - r_cpu) / (f_cpu - r_cpu) if f_cpu > r_cpu else float("inf"))
    return (*(1e6 * statistics.median(v) for v in (raws, walls, cpus)), statistics.median(ratios))


def busy(stop: mp.Event) -> None:
    x = 0
    while not stop.is_set():
        for _ in range(100_000):
            x += 1


class Load:
    """``n`` CPU-bound processes in the background while the block runs."""

    def __init__(self, n: int) -> None:
        self.n, self.stop, self.procs = n, mp.Event(), []

    def __enter__(self) -> Load:
        self.procs = [mp.Process(target=busy, args=(self.stop,), daemon=True) for _ in range(self.n)]
        for p in self.procs:
            p.start()
        time.sleep(0.5)
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        for p in self.procs:
            p.join()


class FloorWrapper(gym.Wrapper):
    """The reference: the least any TTR wrapper does per step, written by hand for this one config
    (a float64 copy of the state, one compiled lookup, two info flags, the reward, a copied info
    dict with three keys). Its overhead is this machine's floor for the matrix's cells."""

    def __init__(self, env: gym.Env, ttr: TTRFunction) -> None:
        super().__init__(env)
        self.kernel, self.args = ttr._one_kernel, ttr._one_args

    def step(self, action):  # noqa: ANN001, ANN201
        obs, reward, terminated, truncated, info = self.env.step(action)
        phi, _ = self.kernel(*self.args, np.array(obs, dtype=np.float64))
        reward = 1000.0 if info.get("is_success", False) else -400.0 if info.get("collision", False) else -phi
        info = dict(info)
        info["ttr"], info["reward_original"], info["reward_shaped"] = phi, 0.0, reward
        return obs, reward, terminated, truncated, info


#: issue 27's goal for the one-env wrapper: its overhead at most this many times the floor's, in thread CPU time
FLOOR_GOAL = 1.5
#: the cells its ratio is quoted for: the default config's (obs state, info events, the recipe's transform), the
#: paper's transform, and over all cells the median and the worst
FLOOR_CELLS = ("obs, info, progress", "obs, info, ttr", "median cell", "worst cell")


def floor_ratios(results: dict, load: int) -> dict[str, dict[str, float]]:
    """Per run (quiet, under load): :data:`FLOOR_CELLS`' overhead in thread CPU time over the floor's, each cell
    against the floor timed in its own blocks (:func:`overhead`)."""
    ratios = {}
    for label, key in (("quiet", "quiet"), (f"busy ({load})", f"load {load}")):
        cells = {f"{state}, {events}, {transform}": ratio
                 for state, events, transform, _, _, _, ratio in results[key] if state != "floor"}
        ratios[label] = {**{name: cells[name] for name in FLOOR_CELLS[:2] if name in cells},  # (--quick: no progress)
                         "median cell": statistics.median(cells.values()), "worst cell": max(cells.values())}
    return ratios


def matrix(n: int, quick: bool) -> list[tuple[str, str, str, float, float, float]]:
    cells = [("floor", "info", "ttr")]  # the reference row: FloorWrapper
    cells += [(s, e, "ttr") for s in STATE_SOURCES for e in EVENT_SOURCES]
    transforms = sorted(get_registry().entries["transform"])
    cells += [("obs", "info", t) for t in transforms if t != "ttr"]
    if quick:
        cells = cells[:3] + [("obs", "info", "potential")]
    rows = []
    floor = None
    for state, events, transform in cells:
        raw = gym.wrappers.TimeLimit(PointWithInfo(), 60)
        wrapped = TTRReward(gym.wrappers.TimeLimit(PointWithInfo(), 60),
                            config(STATE_SOURCES.get(state, STATE_SOURCES["obs"]), EVENT_SOURCES[events], transform))
        if state == "floor":
            floor = wrapped = FloorWrapper(gym.wrappers.TimeLimit(PointWithInfo(), 60), wrapped.ttr)
        time_steps(wrapped, 200)  # compile and warm
        rows.append((state, events, transform, *overhead(raw, wrapped, floor, n)))
    return rows


@numba.njit
def general_kernel(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    """The baseline: the general-dimension kernel (corner weights in scratch arrays), serial."""
    scratch = _scratch(spacing)
    for k in range(states.shape[0]):
        out[k], outside[k] = _multilinear_point(values, lower, spacing, shape, strides, periodic, states, k, scratch)


def lookup_rate(n_states: int) -> dict[str, float]:
    """M states/s of a batched 3-D lookup of ``n_states`` at once (``TTRFunction``, default: parallel),
    of the serial kernel (one thread), of the general kernel (the baseline), and us per one-state call."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (101, 101, 64), periodic=(2,))
    ttr = TTRFunction(np.random.default_rng(0).random(grid.shape), grid)
    states = np.random.default_rng(1).uniform(grid.lower, grid.upper, size=(n_states, 3))
    flat, arrays = ttr._capped.reshape(-1), grid_arrays(grid)
    out, outside = np.empty(n_states), np.empty(n_states, dtype=bool)
    ttr(states[:1000])
    ttr(states[:10_000])  # warm both kernels: batches under 4,096 states run the serial one
    ttr.evaluate_one(states[0])  # and the one-state kernel
    general_kernel(flat, *arrays, states[:10], out, outside)

    def rate(run: Any) -> float:
        start = time.perf_counter()
        run()
        return n_states / (time.perf_counter() - start) / 1e6

    rates = {
        "batched": rate(lambda: ttr(states)),
        "serial": rate(lambda: serial3(flat, *arrays, states, out, outside)),
        "general": rate(lambda: general_kernel(flat, *arrays, states, out, outside)),
    }
    one = states[:2000]
    start = time.perf_counter()
    for s in one:
        ttr.evaluate_one(s)
    rates["one_us"] = 1e6 * (time.perf_counter() - start) / len(one)
    return rates


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--load", type=int, default=2, help="CPU-bound background processes for the busy run")
    parser.add_argument("--steps", type=int, default=3000, help="steps per cell and env: 15 alternating blocks of steps/5")
    parser.add_argument("--lookup-states", type=int, default=5_000_000)
    parser.add_argument("--quick", action="store_true", help="three cells only (a smoke run)")
    record.add_arguments(parser, "wrapper_overhead")
    args = parser.parse_args()

    results = {"quiet": matrix(args.steps, args.quick)}
    with Load(args.load):
        results[f"load {args.load}"] = matrix(args.steps, args.quick)
    print(f"TTRReward overhead per step (us; goal <= {GOAL_US:g}), TTRPoint-v0, torch imported, median of 15 alternating blocks of "
          f"{max(200, args.steps // 5)} steps; raw = the unwrapped env's step time in the same run")
    print("(the floor row is a hand-written wrapper doing the least work any TTR wrapper must; /fl = the cell's CPU "
          "overhead over the floor's, both timed in the cell's own blocks (raw, floor, wrapped in turn), median "
          "of the blocks' ratios; % = overhead "
          "relative to the raw step, which drifts with this machine's speed; cpu = the overhead in this "
          "thread's CPU time, without the time the scheduler gave the background processes)")
    print(f"{'state':>10} {'events':>9} {'transform':>19} | {'quiet raw':>9} {'overhead':>8} {'%':>4} {'cpu':>5} "
          f"{'/fl':>5} | {'busy raw':>8} {'overhead':>8} {'%':>4} {'cpu':>5} {'/fl':>5}")
    worst, floor, cell_rows = {}, {}, []
    for quiet, loaded in zip(results["quiet"], results[f"load {args.load}"], strict=True):
        state, events, transform, raw_q, over_q, cpu_q, ratio_q = quiet
        raw_l, over_l, cpu_l, ratio_l = loaded[3:]
        if state == "floor":
            floor = {"quiet": over_q, "busy": over_l}
        else:
            worst["quiet"] = max(worst.get("quiet", 0.0), over_q)
            worst["busy"] = max(worst.get("busy", 0.0), over_l)
        print(f"{state:>10} {events:>9} {transform:>19} | {raw_q:9.1f} {over_q:8.1f} {100 * over_q / raw_q:3.0f}% "
              f"{cpu_q:5.1f} {ratio_q:5.2f} | {raw_l:8.1f} {over_l:8.1f} {100 * over_l / raw_l:3.0f}% {cpu_l:5.1f} "
              f"{ratio_l:5.2f}")
        cell_rows.append([state, events, transform, f"{raw_q:.1f}", f"{over_q:.1f} ({100 * over_q / raw_q:.0f} %)",
                          f"{cpu_q:.1f}", f"{ratio_q:.2f}x", f"{raw_l:.1f}",
                          f"{over_l:.1f} ({100 * over_l / raw_l:.0f} %)", f"{cpu_l:.1f}", f"{ratio_l:.2f}x"])
    print(f"worst overhead: quiet {worst['quiet']:.1f} us, busy {worst['busy']:.1f} us "
          f"({'met' if max(worst.values()) <= GOAL_US else 'NOT met'}: goal <= {GOAL_US:g} us in every cell); "
          f"the floor: quiet {floor['quiet']:.1f} us, busy {floor['busy']:.1f} us")

    floor_ratio = floor_ratios(results, args.load)
    print("issue 27's goal: each cell's overhead in thread CPU time at most "
          f"{FLOOR_GOAL:g}x the floor's, quiet and under load:")
    for label, ratios in floor_ratio.items():
        met = all(ratio <= FLOOR_GOAL for ratio in ratios.values())
        print(f"  {label}: " + ", ".join(f"{name} {ratio:.2f}x" for name, ratio in ratios.items())
              + f" ({'met' if met else 'NOT met'})")

    vec = gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=64, vectorization_mode="sync")
    raw_vec = gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=64, vectorization_mode="sync")
    wrapped_vec = TTRRewardVector(vec, config(STATE_SOURCES["obs"], EVENT_SOURCES["info"], "ttr"))
    for env in (raw_vec, wrapped_vec):
        env.reset(seed=0)
    actions = np.tile(np.array([0.3, 0.2], dtype=np.float32), (64, 1))
    raws, overheads = [], []
    for env in (raw_vec, wrapped_vec):
        env.step(actions)
    for _ in range(9):  # alternating blocks, as for the single env
        block = {}
        for name, env in (("raw", raw_vec), ("wrapped", wrapped_vec)):
            start = time.perf_counter()
            for _ in range(40):
                env.step(actions)
            block[name] = 1e6 * (time.perf_counter() - start) / 40 / 64
        raws.append(block["raw"])
        overheads.append(block["wrapped"] - block["raw"])
    print(f"TTRRewardVector, 64 envs: raw {statistics.median(raws):.1f} us per env step, overhead "
          f"{statistics.median(overheads):.1f} us per env step (median of 9 alternating blocks)")

    quiet = lookup_rate(args.lookup_states)
    with Load(args.load):
        busy = lookup_rate(args.lookup_states)
    print(f"batched numpy lookup (3-D 101x101x64, {args.lookup_states:,} random states), M states/s "
          "(goal >= 20 quiet, and never below one thread under load):")
    for name, label in (("batched", "TTRFunction (default kernel)"), ("serial", "serial kernel (one thread)"),
                        ("general", "general kernel, serial (the baseline)")):
        print(f"  {label:>38}: quiet {quiet[name]:5.1f}, busy {busy[name]:5.1f}")
    print(f"one state per call (evaluate_one): quiet {quiet['one_us']:.1f} us, busy {busy['one_us']:.1f} us")
    floor_row = next(r for r in cell_rows if r[0] == "floor")
    median_quiet = statistics.median(q[4] for q in results["quiet"] if q[0] != "floor")
    median_busy_cpu = statistics.median(q[5] for q in results[f"load {args.load}"] if q[0] != "floor")
    by_transform = [r for r in cell_rows if r[0] == "floor" or (r[0], r[1]) == ("obs", "info")]
    tables = {
        "transforms": record.table(["transform (obs state, info events)", "quiet overhead us", "quiet cpu / floor",
                                    "busy overhead us", "busy cpu us", "busy cpu / floor"],
                                   [["floor (the baseline)" if r[0] == "floor" else f"`{r[2]}`", r[4], r[6], r[8], r[9],
                                     r[10]] for r in by_transform]),
        "cells": record.table(["state", "events", "transform", "quiet raw us", "quiet overhead us", "quiet cpu us",
                               "quiet cpu / floor", f"busy ({args.load}) raw us", "busy overhead us", "busy cpu us",
                               "busy cpu / floor"], cell_rows),
        "summary": record.table(["figure", "quiet", f"busy ({args.load} CPU-bound processes)"], [
            ["floor (hand-written wrapper, the baseline), overhead us", floor_row[4], floor_row[8]],
            ["median cell, overhead us", f"{median_quiet:.1f}",
             f"{statistics.median(q[4] for q in results[f'load {args.load}'] if q[0] != 'floor'):.1f}"],
            ["median cell, overhead in thread CPU time us",
             f"{statistics.median(q[5] for q in results['quiet'] if q[0] != 'floor'):.1f}", f"{median_busy_cpu:.1f}"],
            ["worst cell, overhead us", f"{worst['quiet']:.1f}", f"{worst['busy']:.1f}"],
            *([f"{name} over the floor's, thread CPU time (goal <= {FLOOR_GOAL:g}x)",
               *(f"{floor_ratio[label][name]:.2f}x" for label in floor_ratio)]
              for name in FLOOR_CELLS if name in floor_ratio["quiet"]),
            ["TTRRewardVector, 64 envs, overhead per env step us",
             f"{statistics.median(overheads):.1f} (raw {statistics.median(raws):.1f})", ""],
            ["batched lookup, default kernel, M states/s", f"{quiet['batched']:.1f}", f"{busy['batched']:.1f}"],
            ["batched lookup, serial kernel (one thread), M states/s", f"{quiet['serial']:.1f}", f"{busy['serial']:.1f}"],
            ["batched lookup, general kernel (the baseline), M states/s", f"{quiet['general']:.1f}",
             f"{busy['general']:.1f}"],
            ["one state per call (evaluate_one) us", f"{quiet['one_us']:.1f}", f"{busy['one_us']:.1f}"],
        ]),
    }
    record.save(args, "wrapper_overhead", {"cells": results, "floor_ratios": floor_ratio,
                                           "vector": {"raw_us": raws, "overhead_us": overheads},
                                           "lookup": {"quiet": quiet, "busy": busy}}, tables)


if __name__ == "__main__":
    main()
