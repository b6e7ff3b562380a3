"""Time and error of ``semi_lagrangian`` on isotropic models against the control sample of their ball.

An isotropic model (``ds/dt = a``, ``|a| <= v``) has a ball of controls; ``semi_lagrangian``
minimizes over a sample of its sphere, the points of a grid of ``p`` per dimension mapped onto
it (:func:`~ttr_plugins.solvers.sampled_dynamics.control_set_samples`). Each direction is a
landing stencil per cell and sweep, so the solve's time grows with their number, which grows as
``p`` to the number of controls. The default ``p`` (:func:`~ttr_core.problem.dynamics.control_points`)
was 11 in every dimension (13,857 directions in 4-D); it is now the most, and odd, that keeps
the grid within ``7^4`` points (7 in 4-D; an even number leaves the axes' own directions out).

For a ball goal of radius ``r`` around ``c`` the TTR is ``max(|s - c| - r, 0) / v`` (closed
form), so each solve reports its mean and max error against it, relative to the mean TTR.
Rows: 3-D on 41^3 and 4-D on 11^4, at several ``p``, the default marked; quiet, and with
``--load`` CPU-bound processes of its own (the default and the old default only), wall and
CPU time.

Stores the figures in ``results/bench/ball_controls.json`` (:mod:`record`).

Run: python benchmarks/ball_controls.py [--load 2] [--no-save]
"""

from __future__ import annotations

import argparse
import sys
import time
from contextlib import nullcontext
from pathlib import Path

import numpy as np
import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from wrapper_overhead import Load  # noqa: E402

from ttr_core import Grid  # noqa: E402
from ttr_core.plugins.registry import get_registry  # noqa: E402
from ttr_core.problem.dynamics import control_points  # noqa: E402
from ttr_core.problem.sets.shapes import Ball  # noqa: E402
from ttr_plugins.models.simple import Isotropic  # noqa: E402
from ttr_plugins.solvers.sampled_dynamics import control_set_samples  # noqa: E402

#: (control dimensions, grid points per axis, points per control dimension to time)
CASES = ((3, 41, (7, 9, 11)), (4, 11, (3, 5, 7, 11)))
OLD_DEFAULT = 11
CENTRE, RADIUS = 0.3, 0.25


def solve_row(dim: int, n: int, points: int) -> dict:
    """One solve: directions, wall and CPU seconds, sweeps and errors against the closed form."""
    model = Isotropic(dim=dim, max_speed=1.0)
    grid = Grid((-1.0,) * dim, (1.0,) * dim, (n,) * dim)
    centre = np.full(dim, CENTRE)
    exact = np.maximum(np.linalg.norm(grid.states() - centre, axis=1) - RADIUS, 0.0).reshape(grid.shape)
    solver = get_registry().solver("semi_lagrangian")()
    wall, cpu = time.perf_counter(), time.process_time()
    phi = solver.solve(model, grid, Ball(centre, RADIUS), control_samples=points)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    error = np.abs(np.asarray(phi.values) - exact)
    return {"dim": dim, "grid": n, "points": points, "directions": len(control_set_samples(model, points)),
            "default": points == control_points(model, None), "wall_s": wall, "cpu_s": cpu,
            "sweeps": phi.metadata["solve_stats"]["sweeps"], "mean_rel_error": float(error.mean() / exact.mean()),
            "max_error": float(error.max())}


def table(load: int) -> list[dict]:
    """Every case quiet (``load`` 0), or the default and the old default under ``load`` processes."""
    rows = []
    with Load(load) if load else nullcontext():
        for dim, n, points in CASES:
            default = control_points(Isotropic(dim=dim, max_speed=1.0), None)
            for p in points if not load else sorted({default, OLD_DEFAULT}):
                row = solve_row(dim, n, p)
                rows.append(row)
                print(f"  {dim}-D on {n}^{dim}, {p} points per control ({row['directions']:,} directions"
                      f"{', the default' if row['default'] else ''}): {row['wall_s']:.1f} s wall, "
                      f"{row['cpu_s']:.1f} s CPU, {row['sweeps']} sweeps, mean error {row['mean_rel_error']:.2%} "
                      f"of the mean TTR, max {row['max_error']:.3f}", flush=True)
    return rows


def speedups(rows: list[dict]) -> dict[str, float]:
    """Per dimension where the default changed: the old default's wall time over the default's."""
    found = {}
    for dim in {r["dim"] for r in rows}:
        new = next(r for r in rows if r["dim"] == dim and r["default"])
        old = next(r for r in rows if r["dim"] == dim and r["points"] == OLD_DEFAULT)
        if old is not new:
            found[f"{dim}-D"] = old["wall_s"] / new["wall_s"]
    return found


def rows_of(rows: list[dict]) -> tuple[list[str], list[list]]:
    columns = ["controls", "grid", "points per control", "sampled controls", "wall (s)", "CPU (s)", "sweeps",
               "mean error / mean TTR", "max error"]
    return columns, [[f"{r['dim']}", f"{r['grid']}^{r['dim']}", f"{r['points']}{' (default)' if r['default'] else ''}",
                      f"{r['directions']:,}", f"{r['wall_s']:.1f}", f"{r['cpu_s']:.1f}", r["sweeps"],
                      f"{r['mean_rel_error']:.2%}", f"{r['max_error']:.3f}"] for r in rows]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--load", type=int, default=0, help="CPU-bound background processes for a second table")
    record.add_arguments(parser, "ball_controls")
    args = parser.parse_args()
    print("quiet:")
    figures = {"quiet": table(0)}
    tables = {"quiet": record.table(*rows_of(figures["quiet"]))}
    figures["speedup_quiet"] = speedups(figures["quiet"])
    if args.load:
        print(f"busy ({args.load} CPU-bound processes):")
        figures["busy"] = table(args.load)
        tables["busy"] = record.table(*rows_of(figures["busy"]))
        figures["speedup_busy"] = speedups(figures["busy"])
    for label in ("quiet", "busy"):
        if f"speedup_{label}" in figures:
            print(f"{label}: the old default ({OLD_DEFAULT} points per control) over the new, wall: "
                  + ", ".join(f"{k} {v:.1f}x" for k, v in figures[f"speedup_{label}"].items()))
    record.save(args, "ball_controls", figures, tables)


if __name__ == "__main__":
    main()
