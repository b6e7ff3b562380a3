"""Choose a solver and a grid: each built-in solver on two grids, timed, against the closed-form TTR.

A problem with a known answer: a point at speed at most 1 to the disk of
radius 0.2 round the origin, whose TTR is ``|s| - 0.2``. For each solver and grid the
script prints the solve time and the mean and largest error. The full table, on the
Dubins car and the quadrotor, with hj_reachability as the baseline, is
``benchmarks/solvers.py`` (docs/solvers.md).

Run: python examples/choose_solver.py
"""

from __future__ import annotations

import importlib.util
import time

import numpy as np

from ttr_core import TTRProblem


def main(shapes: tuple[int, ...] = (41, 81)) -> list[tuple[str, int, float, float, float]]:
    solvers = ["semi_lagrangian", "lax_friedrichs"] + (["value_iteration"] if importlib.util.find_spec("torch") else [])
    rows = []
    for shape in (11, *shapes):  # the 11 x 11 solves compile (or load) the kernels, untimed
        for solver in solvers:
            problem = TTRProblem.from_config({
                "model": {"name": "isotropic", "params": {"dim": 2}},
                "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [shape, shape]},
                "goal": {"type": "ball", "center": [0, 0], "radius": 0.2},
                "solver": {"name": solver, "settings": {"tol": 1e-5}},
            })  # fmt: skip
            if shape == 11:
                problem.solve()
                continue
            start = time.perf_counter()
            phi = problem.solve()
            elapsed = time.perf_counter() - start
            states = problem.grid.states()
            exact = np.maximum(np.linalg.norm(states, axis=1) - 0.2, 0.0)
            error = np.abs(phi(states) - exact)
            rows.append((solver, shape, elapsed, float(error.mean()), float(error.max())))
    print(f"{'solver':<16} {'grid':>7} {'time (s)':>9} {'mean error':>11} {'max error':>10}")
    for solver, shape, elapsed, mean, worst in rows:
        print(f"{solver:<16} {shape:>3}x{shape:<3} {elapsed:9.3f} {mean:11.4f} {worst:10.4f}")
    return rows


if __name__ == "__main__":
    main()
