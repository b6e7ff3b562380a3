"""Speed and accuracy of the TTR solvers on the Dubins benchmark problem.

Problem: Dubins car, v = 1, |omega| <= 1, goal the disk of radius 0.5 at the origin
(free heading), grid over [-5, 5]^2 x [0, 2 pi). Error is measured against the exact
CS-path reference (tests/references.py) on interior cells: |x|, |y| <= 3.5 and more
than 2.5 m from the goal.

Run: python benchmarks/solvers.py [--scaling] [--big]
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.references import dubins_disk_ttr  # noqa: E402
from ttr_core import Ball, Grid  # noqa: E402
from ttr_core.errors import NotConvergedWarning  # noqa: E402
from ttr_plugins.models.dubins import DubinsCar  # noqa: E402
from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver  # noqa: E402

HJ_REACHABILITY = {"low accuracy": (29.0, 8.2), "high accuracy": (102.0, 1.35)}
"""Peer figures from the issue (2-core machine, same problem): seconds, mean % error."""


def run(shape: tuple[int, int, int], order: int, **settings) -> dict:
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), shape, periodic=(2,))
    goal = Ball((0.0, 0.0), 0.5, dims=(0, 1))
    solver = LaxFriedrichsSolver()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NotConvergedWarning)
        start = time.perf_counter()
        phi = solver.solve(DubinsCar(), grid, goal, order=order, **settings)
        elapsed = time.perf_counter() - start
    s = grid.states()
    mask = (np.abs(s[:, 0]) <= 3.5) & (np.abs(s[:, 1]) <= 3.5) & (np.hypot(s[:, 0], s[:, 1]) > 2.5)
    exact = dubins_disk_ttr(s[mask], 0.5)
    rel = np.abs(phi.values.ravel()[mask] - exact) / exact
    sweeps = sum(phi.metadata["solve_stats"]["sweeps"].values())
    return {
        "shape": shape, "order": order, "seconds": elapsed, "sweeps": sweeps,
        "ns_per_cell_sweep": 1e9 * elapsed / (sweeps * grid.size),
        "mean_err_pct": 100 * rel.mean(), "max_err_pct": 100 * rel.max(),
        "converged": not any(issubclass(w.category, NotConvergedWarning) for w in caught),
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scaling", action="store_true", help="also run 51^3, 101^3 (and 201^3 with --big)")
    parser.add_argument("--big", action="store_true")
    args = parser.parse_args()
    run((21, 21, 16), 1)  # compile the kernels outside the timings
    rows = [run((101, 101, 64), 1, tol=1e-4), run((101, 101, 64), 2, tol=1e-4, max_sweeps=300)]
    if args.scaling:
        sizes = [51, 101] + ([201] if args.big else [])
        rows += [run((n, n, n), 1, tol=1e-4) for n in sizes]
    print(f"{'grid':>16} {'order':>5} {'time s':>8} {'sweeps':>6} {'ns/cell/sweep':>13} {'mean %':>7} {'max %':>7} conv")
    for r in rows:
        print(
            f"{'x'.join(map(str, r['shape'])):>16} {r['order']:>5} {r['seconds']:>8.2f} {r['sweeps']:>6} "
            f"{r['ns_per_cell_sweep']:>13.1f} {r['mean_err_pct']:>7.2f} {r['max_err_pct']:>7.2f} {r['converged']}"
        )
    print("\nhj_reachability on the same problem (figures from the issue, 2 cores):")
    for label, (sec, err) in HJ_REACHABILITY.items():
        print(f"  {label:>14}: {sec:6.1f} s, mean error {err:.2f} %")
    first, second = rows[0], rows[1]
    print(
        f"ratios vs hj_reachability high accuracy: order 1 time {first['seconds'] / 102.0:.3f}x, "
        f"order 2 time {second['seconds'] / 102.0:.3f}x, order 2 error {second['mean_err_pct'] / 1.35:.2f}x"
    )


if __name__ == "__main__":
    main()
