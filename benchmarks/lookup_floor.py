"""What bounds the compiled 3-D TTR lookup: its arithmetic or the caches.

Two measurements, quiet and with ``--load`` CPU-bound processes (the benchmark starts them):

1. **By grid size.** The serial kernel every numpy path runs (:func:`~ttr_core.artifact.multilinear.serial3`,
   the lookup inside the fused vector step) on fresh random states at each call, in grids from
   0.04 MB (in L1) to beyond this machine's last-level cache, and on one batch again and again
   (its corners then cached: the arithmetic alone). Where the fresh cost stays near the cached one
   as the grid outgrows each cache, the lookup is bound by its arithmetic (the cell's index, the
   wrap of the angle, seven lerps); where it grows, by misses.
2. **In the step loop.** ``RslRlTTRReward``'s compiled call (lookup and transform) on the batched
   car, timed right after each env step (as ``benchmarks/batched_env.py`` splits the reward), and
   the same call replayed at once on the same arguments, where the env's step has had no chance to
   evict its data. Their ratio is what the env's step costs the reward in caches.
3. **Against the division baseline.** In the car's grid, :func:`serial3` against the same kernel with a
   division per coordinate (:func:`division_lookup.divided3`, the lookup before 2026-12-25), on the
   same fresh states, in alternating rounds: the speed-up of the inverse spacing, from one run.

Stores ``results/bench/lookup_floor.json`` (:mod:`record`); docs/rsl-rl.md quotes it.

Run: python benchmarks/lookup_floor.py [--load 2] [--states 1024] [--no-save]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import record
import torch
from division_lookup import divided3
from wrapper_overhead import Load

from ttr_core import Grid
from ttr_core.artifact.interpolate import grid_arrays
from ttr_core.artifact.multilinear import serial3

#: grid shapes (x, y, periodic heading) from L1-resident to beyond a 32 MB last-level cache
SHAPES = ((21, 21, 12), (41, 41, 24), (81, 81, 48), (121, 121, 72), (201, 201, 96), (301, 301, 128))
#: the shape the batched car's rsl-rl example solves (examples/car_rsl_rl.yaml)
CAR_SHAPE = (81, 81, 48)
CONFIG = "examples/car_rsl_rl.yaml"


def by_grid_size(n_states: int, rounds: int = 11, calls: int = 200) -> list[dict]:
    """One row per grid of :data:`SHAPES`: its size in MB and :func:`serial3`'s ns per state on ``n_states`` random
    states, fresh ones at each of ``calls`` calls (as each env step brings new states), and the first batch again
    at each call (its corners then sit in the caches: the arithmetic alone). Medians over ``rounds`` rounds that
    time every grid in turn, so that the machine's drift falls on every grid alike."""
    rng = np.random.default_rng(0)
    cases = []
    for shape in SHAPES:
        grid = Grid((-5.0, -5.0, -np.pi), (5.0, 5.0, np.pi), shape, periodic=(2,))
        values, arrays = rng.uniform(0.0, 10.0, grid.size), grid_arrays(grid)
        batches = rng.uniform(grid.lower, grid.upper, size=(calls, n_states, 3))
        out, outside = np.empty(n_states), np.empty(n_states, dtype=bool)
        serial3(values, *arrays, batches[0], out, outside)  # compile and warm
        cases.append((values, arrays, batches, out, outside))
    fresh: list[list[float]] = [[] for _ in SHAPES]
    same: list[list[float]] = [[] for _ in SHAPES]
    for _ in range(rounds):
        for k, (values, arrays, batches, out, outside) in enumerate(cases):
            for times, pick in ((fresh[k], range(calls)), (same[k], [0] * calls)):
                start = time.perf_counter()
                for c in pick:
                    serial3(values, *arrays, batches[c], out, outside)
                times.append((time.perf_counter() - start) / calls / n_states * 1e9)
    return [{"shape": list(shape), "mb": float(np.prod(shape)) * 8 / 2**20, "ns_per_state": statistics.median(f),
             "ns_per_state_cached": statistics.median(c)} for shape, f, c in zip(SHAPES, fresh, same, strict=True)]


def in_step_loop(n_envs: int, steps: int = 1500) -> dict[str, float]:
    """us per call of the wrapper's compiled step: right after each env step, and replayed at once on its arguments."""
    from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
    from ttr_tasks.batched_car import BatchedCarEnv

    wrapped = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=n_envs), seed=0), CONFIG)
    stepper, fused = wrapped._fused, wrapped._fused.fused
    kernel, clock = fused.step, time.perf_counter
    after_step, replayed = [], []

    def timed(*args: object, **kwargs: object) -> int:
        start = clock()
        result = kernel(*args, **kwargs)
        middle = clock()
        kernel(*args, **kwargs)  # the same call again: its data are as hot as they get
        after_step.append(middle - start)
        replayed.append(clock() - middle)
        return result

    fused.step = timed  # on this instance only
    actions = torch.tensor([[1.0, 0.3]]).repeat(n_envs, 1)
    for _ in range(steps):
        obs, rewards, dones, extras = wrapped.env.step(actions)
        stepper.step(obs, rewards, dones, extras)
    skip = steps // 10
    return {"after_step_us": 1e6 * statistics.median(after_step[skip:]),
            "replayed_us": 1e6 * statistics.median(replayed[skip:])}


def against_division(n_states: int, rounds: int = 61, calls: int = 40) -> dict[str, float]:
    """ns per state of :func:`serial3` and of the division baseline on fresh random states of the car's grid,
    each round timing ``calls`` calls of both in turn (medians over ``rounds`` rounds), the speed-up as the median
    of the rounds' ratios (this machine's drift, which moved a whole run's figures by 1.5x, cancels within a
    round), and the largest difference of values."""
    rng = np.random.default_rng(1)
    grid = Grid((-5.0, -5.0, -np.pi), (5.0, 5.0, np.pi), CAR_SHAPE, periodic=(2,))
    values, arrays = rng.uniform(0.0, 10.0, grid.size), grid_arrays(grid)
    batches = rng.uniform(grid.lower, grid.upper, size=(calls, n_states, 3))
    results = {kernel: (np.empty(n_states), np.empty(n_states, dtype=bool)) for kernel in (serial3, divided3)}
    for kernel, (out, outside) in results.items():
        kernel(values, *arrays, batches[0], out, outside)  # compile and warm
    (new, new_outside), (old, old_outside) = results.values()
    if not np.array_equal(new_outside, old_outside):
        raise RuntimeError("the division baseline flags other states as outside")
    times: dict = {kernel: [] for kernel in results}
    for _ in range(rounds):
        for kernel, (out, outside) in results.items():
            start = time.perf_counter()
            for c in range(calls):
                kernel(values, *arrays, batches[c], out, outside)
            times[kernel].append((time.perf_counter() - start) / calls / n_states * 1e9)
    ratios = [old / new for new, old in zip(times[serial3], times[divided3], strict=True)]
    return {"ns_per_state": statistics.median(times[serial3]), "ns_per_state_division": statistics.median(times[divided3]),
            "speedup": statistics.median(ratios), "max_abs_difference": float(np.max(np.abs(new - old)))}


def measure(n_states: int) -> dict:
    sizes = by_grid_size(n_states)
    loops = {str(n): in_step_loop(n) for n in (1024, 4096)}
    return {"by_grid_size": sizes, "in_step_loop": loops, "against_division": against_division(n_states)}


def division_rows(figures: dict) -> tuple[list[str], list[list]]:
    rows = [[label, f"{found['against_division']['ns_per_state']:.1f}",
             f"{found['against_division']['ns_per_state_division']:.1f}", f"{found['against_division']['speedup']:.2f}x",
             f"{found['against_division']['max_abs_difference']:.1e}"] for label, found in figures.items()]
    return ["run", "ns per state, the inverse spacing", "ns per state, a division per coordinate", "speed-up",
            "largest difference of phi"], rows


def size_rows(figures: dict) -> tuple[list[str], list[list]]:
    labels = list(figures)
    rows = []
    for k, shape in enumerate(SHAPES):
        first = figures[labels[0]]["by_grid_size"][k]
        car = " (the car's)" if shape == CAR_SHAPE else ""
        cells = []
        for label in labels:
            row = figures[label]["by_grid_size"][k]
            cells += [f"{row['ns_per_state']:.1f}", f"{row['ns_per_state_cached']:.1f}"]
        rows.append([" x ".join(map(str, shape)) + car, f"{first['mb']:.2f}", *cells])
    columns = ["grid", "MB (float64)"]
    for label in labels:
        columns += [f"ns per state, fresh states, {label}", f"the same states again, {label}"]
    return columns, rows


def loop_rows(figures: dict) -> tuple[list[str], list[list]]:
    labels = list(figures)
    rows = []
    for n in figures[labels[0]]["in_step_loop"]:
        cells = []
        for label in labels:
            loop = figures[label]["in_step_loop"][n]
            cells += [f"{loop['after_step_us']:.0f}", f"{loop['replayed_us']:.0f}",
                      f"{loop['after_step_us'] / loop['replayed_us']:.2f}"]
        rows.append([f"{int(n):,}", *cells])
    columns = ["envs"]
    for label in labels:
        columns += [f"after the env step (us), {label}", f"replayed (us), {label}", f"ratio, {label}"]
    return columns, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=1024, help="states per lookup call (the benchmark's env count)")
    parser.add_argument("--load", type=int, default=2, help="CPU-bound background processes for the busy run")
    record.add_arguments(parser, "lookup_floor")
    args = parser.parse_args()
    torch.set_num_threads(1)
    figures = {"quiet": measure(args.states)}
    with Load(args.load):
        figures[f"busy ({args.load})"] = measure(args.states)
    for label, found in figures.items():
        sizes = found["by_grid_size"]
        print(f"{label}: serial3 on {args.states:,} random states, ns per state by grid size: "
              + ", ".join(f"{row['mb']:.2f} MB {row['ns_per_state']:.1f} ({row['ns_per_state_cached']:.1f} cached)"
                          for row in sizes)
              + f"; largest / smallest grid {sizes[-1]['ns_per_state'] / sizes[0]['ns_per_state']:.2f}x")
        for n, loop in found["in_step_loop"].items():
            print(f"  {int(n):,} envs: the compiled call {loop['after_step_us']:.0f} us after the env step, "
                  f"{loop['replayed_us']:.0f} us replayed ({loop['after_step_us'] / loop['replayed_us']:.2f}x)")
        division = found["against_division"]
        print(f"  the car's grid: {division['ns_per_state']:.1f} ns per state against "
              f"{division['ns_per_state_division']:.1f} with a division per coordinate ({division['speedup']:.2f}x; "
              f"values within {division['max_abs_difference']:.1e})")
    tables = {"sizes": record.table(*size_rows(figures)), "loop": record.table(*loop_rows(figures)),
              "division": record.table(*division_rows(figures))}
    record.save(args, "lookup_floor", figures, tables)


if __name__ == "__main__":
    main()
