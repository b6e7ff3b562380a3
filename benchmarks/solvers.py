"""Speed and accuracy of the TTR solvers on the Dubins benchmark problem, plus the quadrotor.

Problem: Dubins car, v = 1, |omega| <= 1, goal the disk of radius 0.5 at the origin
(free heading), grid 101 x 101 x 64 over [-5, 5]^2 x [0, 2 pi). Error is measured
against the exact CS-path reference (tests/references.py) on interior cells:
|x|, |y| <= 3.5 and more than 2.5 m from the goal.

With ``--hj`` and the ``bench`` extra installed (hj-reachability, jax), hj_reachability
solves the same problem in the same run (a backward reachable tube, then the first time
the value is <= 0), and the ratios are taken against it; without it there is no baseline
and no ratio is printed.

Stores the figures and tables in ``results/bench/solvers.json`` (:mod:`record`).

Run: python benchmarks/solvers.py [--scaling] [--big] [--quad] [--quad-points 41] [--hj] [--no-save]
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.references import dubins_disk_ttr  # noqa: E402
from ttr_core import Ball, Box, Grid  # noqa: E402
from ttr_core.errors import NotConvergedWarning  # noqa: E402
from ttr_core.plugins.registry import get_registry  # noqa: E402
from ttr_core.problem.decomposed_model import Decomposed  # noqa: E402
from ttr_plugins.models.dubins import DubinsCar  # noqa: E402
from ttr_plugins.models.quadrotor import PlanarQuadrotor  # noqa: E402

GOAL = Ball((0.0, 0.0), 0.5, dims=(0, 1))
REPEAT = 3
"""Runs of each sub-second semi_lagrangian row; the table shows the best (timeit's convention)."""


def dubins_grid(shape: tuple[int, int, int]) -> Grid:
    return Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), shape, periodic=(2,))


def errors(grid: Grid, values: np.ndarray) -> tuple[float, float]:
    s = grid.states()
    mask = (np.abs(s[:, 0]) <= 3.5) & (np.abs(s[:, 1]) <= 3.5) & (np.hypot(s[:, 0], s[:, 1]) > 2.5)
    exact = dubins_disk_ttr(s[mask], 0.5)
    rel = np.abs(values.ravel()[mask] - exact) / exact
    return 100 * float(rel.mean()), 100 * float(rel.max())


def run(label: str, solver: str, shape: tuple[int, int, int], repeat: int = 1, **settings) -> dict:
    """Solve the Dubins problem ``repeat`` times; the time is the best run (the machine is shared)."""
    grid = dubins_grid(shape)
    instance = get_registry().solver(solver)()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NotConvergedWarning)
        elapsed = float("inf")
        for _ in range(repeat):
            start = time.perf_counter()
            phi = instance.solve(DubinsCar(), grid, GOAL, **settings)
            elapsed = min(elapsed, time.perf_counter() - start)
    stats = phi.metadata["solve_stats"]
    passes = stats.get("iterations") or stats.get("sweeps")
    passes = sum(passes.values()) if isinstance(passes, dict) else passes
    mean, worst = errors(grid, phi.values)
    return {
        "label": label, "shape": shape, "seconds": elapsed, "passes": passes,
        "ns_per_cell_pass": 1e9 * elapsed / (passes * grid.size), "mean": mean, "max": worst,
        "converged": not any(issubclass(w.category, NotConvergedWarning) for w in caught),
    }


def run_hj_reachability(shape: tuple[int, int, int], accuracy: str, horizon: float = 12.0, steps: int = 241) -> dict:
    """hj_reachability's backward reachable tube; TTR = first time the value is <= 0."""
    import hj_reachability as hj
    import jax.numpy as jnp

    class Dubins(hj.ControlAndDisturbanceAffineDynamics):
        def __init__(self) -> None:
            super().__init__(
                control_mode="min", disturbance_mode="max",
                control_space=hj.sets.Box(jnp.array([-1.0]), jnp.array([1.0])),
                disturbance_space=hj.sets.Box(jnp.array([0.0]), jnp.array([0.0])),
            )  # fmt: skip

        def open_loop_dynamics(self, state, time):  # noqa: ANN001, ANN202
            return jnp.array([jnp.cos(state[2]), jnp.sin(state[2]), 0.0])

        def control_jacobian(self, state, time):  # noqa: ANN001, ANN202
            return jnp.array([[0.0], [0.0], [1.0]])

        def disturbance_jacobian(self, state, time):  # noqa: ANN001, ANN202
            return jnp.zeros((3, 1))

    ours = dubins_grid(shape)
    box = hj.sets.Box(jnp.array(ours.lower), jnp.array(ours.upper))
    grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(box, shape, periodic_dims=2)
    settings = hj.SolverSettings.with_accuracy(accuracy, hamiltonian_postprocessor=hj.solver.backwards_reachable_tube)
    times = np.linspace(0.0, -horizon, steps)
    start = time.perf_counter()
    initial = jnp.linalg.norm(grid.states[..., :2], axis=-1) - 0.5
    tube = np.asarray(hj.solve(settings, Dubins(), grid, times, initial, progress_bar=False))
    elapsed = time.perf_counter() - start
    # first crossing of 0, linearly interpolated between the two time steps around it (fair to the peer)
    reached = tube <= 0
    first = np.where(reached.any(axis=0), reached.argmax(axis=0), steps - 1)
    before = np.maximum(first - 1, 0)
    v0 = np.take_along_axis(tube, before[None], 0)[0]
    v1 = np.take_along_axis(tube, first[None], 0)[0]
    weight = np.where((first > 0) & (v0 > v1), v0 / np.where(v0 > v1, v0 - v1, 1.0), 1.0)
    ttr = -(times[before] + weight * (times[first] - times[before]))
    mean, worst = errors(ours, ttr)
    return {"label": f"hj_reachability {accuracy}", "shape": shape, "seconds": elapsed, "passes": steps,
            "ns_per_cell_pass": 1e9 * elapsed / (steps * ours.size), "mean": mean, "max": worst, "converged": True}


QUAD_GOAL_S = 5.0
"""The decomposed quadrotor's goal on 2 cores (issue 27; it was 10 s)."""


def quadrotor(points: int) -> dict:
    """The paper's decomposed planar quadrotor: two 4-D subsystems at ``points`` per axis."""
    quad = PlanarQuadrotor()
    grid = Grid((0.0, -3.0, 0.0, -3.0, -np.pi / 2, -6.0), (5.0, 3.0, 10.0, 3.0, np.pi / 2, 6.0), (points,) * 6)
    goal = Box((3.5, 8.5, 0.45), (4.5, 9.5, 1.05), dims=(0, 2, 4))
    solver = get_registry().solver("semi_lagrangian")()
    start = time.perf_counter()
    phi = solver.solve(Decomposed(quad, quad.default_subsystems), grid, goal, tol=1e-3, control_samples=2)
    elapsed = time.perf_counter() - start
    sweeps = [c.metadata["solve_stats"]["sweeps"] for _, c in phi.components]
    print(f"\ndecomposed planar quadrotor, 2 subsystems of {points}^4 = {points**4:,} cells, semi_lagrangian "
          f"(bang-bang thrust corners): {elapsed:.1f} s, sweeps {sweeps}; goal <= {QUAD_GOAL_S:g} s, the paper: 90 s "
          f"(ratio to the paper {elapsed / 90:.2f}x)")
    start_phi = float(phi(np.array([3.0, 0, 3.0, 0, 0, 0])))
    print(f"  phi at the start-area centre (x=3, z=3, at rest): {start_phi:.3f} s")
    return {"points": points, "cells_per_subsystem": points**4, "seconds": elapsed, "sweeps": sweeps,
            "phi_start": start_phi, "bandwidth": sweep_bandwidth(quad, grid, goal)}


def copy_bandwidth(mb: int = 256, repeats: int = 5) -> float:
    """GB/s of one thread's numpy copy of ``mb`` MB (read plus write), best of ``repeats``."""
    source = np.ones(mb * 2**20 // 8)
    target = np.empty_like(source)
    best = min(_timed(lambda: np.copyto(target, source)) for _ in range(repeats))
    return 2 * source.nbytes / best / 1e9


def _timed(call) -> float:  # noqa: ANN001
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def sweep_bandwidth(quad: PlanarQuadrotor, grid: Grid, goal: Box) -> dict:
    """The first subsystem's full sweep (every cell visited) against the memory bandwidth, one thread.

    A sweep that visits every free cell once streams its class stencil tables once per cell
    (``stencil_bytes_per_visit``); dividing those bytes by the sweep's time gives the table
    bandwidth it reaches, set against a numpy copy in the same run. Ascending and descending
    last axis are timed apart (the mirrored tables bring them closer), and a sweep with no unlocking.
    """
    from ttr_core.problem.cells import cell_status
    from ttr_plugins.solvers.semi_lagrangian.solver import (
        SemiLagrangianSettings,
        SemiLagrangianSolver,
    )
    from ttr_plugins.solvers.semi_lagrangian.sweep import sweep

    model = Decomposed(quad, quad.default_subsystems).subsystem_model(0)
    dims = list(quad.default_subsystems[0])
    sub_grid = Grid(tuple(grid.lower[d] for d in dims), tuple(grid.upper[d] for d in dims),
                    tuple(grid.shape[d] for d in dims))
    sub_goal = goal.project(tuple(dims))
    states = sub_grid.states()
    status = cell_status(sub_grid, states, sub_goal, None)
    settings = SemiLagrangianSettings(tol=1e-3, control_samples=2)
    run = SemiLagrangianSolver()._start(model, sub_grid, sub_goal, states, status, settings)
    for n in range(1, 11):  # ten sweeps in: values and taints as mid-solve
        run.iterate(n)
    phi, taint = run.phi.copy(), run.taint.copy()
    row_bytes = sum(a[:1].nbytes for a in run.tables.class_stencils)
    visits = int(run.free.sum())
    seconds = {}
    cases = (("ascending", run.orderings[0], run.tol), ("descending", run.orderings[1], run.tol),
             ("ascending, no unlocking", run.orderings[0], np.inf))  # lock_tol inf: no change unlocks a reader
    for label, ordering, lock_tol in cases:
        times = []
        for _ in range(3):
            run.phi[:], run.taint[:], run.active[:] = phi, taint, run.free
            times.append(_timed(lambda o=ordering, t=lock_tol: sweep(
                run.phi, run.taint, run.status, run.active, run.near_rebuild, run.layout, run.landing, run.tables, o,
                t, run.radius, False)))
        seconds[label] = min(times)
    copy = copy_bandwidth()
    table_gb = visits * row_bytes / 1e9
    rates = {label: table_gb / t for label, t in seconds.items()}
    print(f"  one full sweep of subsystem 0 ({visits:,} cells, {row_bytes} bytes of class stencil per visit, "
          f"{table_gb:.2f} GB): ascending last axis {1e3 * seconds['ascending']:.0f} ms = "
          f"{rates['ascending']:.1f} GB/s of tables, descending {1e3 * seconds['descending']:.0f} ms = "
          f"{rates['descending']:.1f} GB/s; a numpy copy in this run: {copy:.1f} GB/s (one thread; "
          f"ratio {rates['ascending'] / copy:.2f}); with no unlocking {1e3 * seconds['ascending, no unlocking']:.0f} ms "
          f"(unlocking: {1 - seconds['ascending, no unlocking'] / seconds['ascending']:.0%} of the sweep)")
    return {"cells": visits, "bytes_per_visit": row_bytes, "sweep_ms": {k: 1e3 * v for k, v in seconds.items()},
            "table_gb_per_s": rates, "copy_gb_per_s": copy}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scaling", action="store_true", help="semi_lagrangian on 51^3 and 101^3 (201^3 with --big)")
    parser.add_argument("--big", action="store_true")
    parser.add_argument("--quad", action="store_true", help="the decomposed quadrotor")
    parser.add_argument("--quad-points", type=int, default=41)
    parser.add_argument("--hj", action="store_true", help="also run hj_reachability (needs the bench extra)")
    record.add_arguments(parser, "solvers")
    args = parser.parse_args()
    for solver in ("lax_friedrichs", "semi_lagrangian"):
        run("warm-up", solver, (21, 21, 16))  # compile the numba kernels outside the timings
    shape = (101, 101, 64)
    rows = [
        run("lax_friedrichs order 1", "lax_friedrichs", shape, order=1, tol=1e-4),
        run("lax_friedrichs order 2", "lax_friedrichs", shape, order=2, tol=1e-4, max_sweeps=300),
        run("semi_lagrangian euler", "semi_lagrangian", shape, REPEAT, tol=1e-3, integrator="euler"),
        run("semi_lagrangian euler cfl=2", "semi_lagrangian", shape, REPEAT, tol=1e-3, integrator="euler", cfl=2.0),
        run("semi_lagrangian rk2", "semi_lagrangian", shape, REPEAT, tol=1e-3),
        run("semi_lagrangian rk2 cfl=2", "semi_lagrangian", shape, REPEAT, tol=1e-3, cfl=2.0),
    ]
    if "value_iteration" in get_registry().entries["solver"]:
        rows.append(run("value_iteration (torch cpu)", "value_iteration", shape, tol=1e-4))
    hj_rows = []
    if args.hj:
        try:
            hj_rows = [run_hj_reachability(shape, "low"), run_hj_reachability(shape, "very_high")]
            print("hj_reachability:", [(r["label"], round(r["seconds"], 2), round(r["mean"], 2)) for r in hj_rows])
        except ImportError as exc:
            print(f"hj_reachability not installed ({exc}); pip install -e '.[bench]'")
    if args.scaling:
        rows += [run(f"semi_lagrangian rk2 {n}^3", "semi_lagrangian", (n, n, n), tol=1e-3)
                 for n in [51, 101] + ([201] if args.big else [])]
    print(f"\nDubins benchmark, grid {'x'.join(map(str, shape))} (error vs exact CS paths, interior cells; "
          f"semi_lagrangian 101x101x64 rows: best of {REPEAT} runs, the others one run)")
    print(f"{'solver':>32} {'grid':>12} {'time s':>8} {'passes':>6} {'ns/cell/pass':>12} {'mean %':>7} {'max %':>7} conv")
    for r in rows + hj_rows:
        print(f"{r['label']:>32} {'x'.join(map(str, r['shape'])):>12} {r['seconds']:>8.2f} {r['passes']:>6} "
              f"{r['ns_per_cell_pass']:>12.1f} {r['mean']:>7.2f} {r['max']:>7.2f} {r['converged']}")
    main_rows = [r for r in rows if r["shape"] == shape]
    tables = {"dubins": record.table(
        ["solver", "grid", "time", "passes", "ns / cell / pass", "mean error", "max error", "converged"],
        [[r["label"] + (" (baseline)" if r in hj_rows else ""), "x".join(map(str, r["shape"])), f"{r['seconds']:.2f} s",
          r["passes"], f"{r['ns_per_cell_pass']:.1f}", f"{r['mean']:.2f} %", f"{r['max']:.2f} %",
          "yes" if r["converged"] else "no (cap)"] for r in main_rows + hj_rows])}
    if hj_rows:
        best = hj_rows[-1]
        print(f"\nbaseline, measured in this run: {best['label']} {best['seconds']:.2f} s, mean error {best['mean']:.2f} %")
        print("ratios against it (time ratio < 1 is faster, error ratio < 1 is more accurate):")
        ratio_rows = []
        for r in main_rows:
            print(f"  {r['label']:>32}: time {r['seconds'] / best['seconds']:6.3f}x, error {r['mean'] / best['mean']:5.2f}x")
            ratio_rows.append([r["label"], f"{r['seconds'] / best['seconds']:.3f}x", f"{best['seconds'] / r['seconds']:.0f}x",
                               f"{r['mean'] / best['mean']:.2f}x"])
        tables["ratios"] = record.table([f"solver (against {best['label']}, same run)", "time ratio", "speed-up",
                                         "error ratio"], ratio_rows)
    else:
        print("\nno baseline in this run: pass --hj with the bench extra installed (pip install -e '.[bench]')")
    first = min((r for r in main_rows if "euler" in r["label"]), key=lambda r: r["seconds"])
    accurate = min((r for r in main_rows if r["mean"] < 1.35), key=lambda r: r["seconds"])
    print(f"goals: first order <= 0.5 s: {first['label']} {first['seconds']:.2f} s "
          f"({'met' if first['seconds'] <= 0.5 else 'NOT met'}); accurate variant <= 2 s with mean error < 1.35 % "
          f"(stretch 1 %): {accurate['label']} {accurate['seconds']:.2f} s at {accurate['mean']:.2f} % "
          f"({'met' if accurate['seconds'] <= 2 else 'NOT met'}{', stretch met' if accurate['mean'] < 1 else ''})")
    goals = [["first order <= 0.5 s", f"{first['label']}: {first['seconds']:.2f} s at {first['mean']:.2f} %",
              "met" if first["seconds"] <= 0.5 else "NOT met"],
             ["accurate variant <= 2 s, mean error < 1.35 % (stretch 1 %)",
              f"{accurate['label']}: {accurate['seconds']:.2f} s at {accurate['mean']:.2f} %",
              ("met" if accurate["seconds"] <= 2 else "NOT met") + (", stretch met" if accurate["mean"] < 1 else "")]]
    scaling = [r for r in rows if r["shape"] != shape]
    if scaling:
        tables["scaling"] = record.table(
            ["grid", "cells", "time", "sweeps", "ns / cell / pass", "mean error"],
            [["x".join(map(str, r["shape"])), f"{int(np.prod(r['shape'])):,}", f"{r['seconds']:.2f} s", r["passes"],
              f"{r['ns_per_cell_pass']:.1f}", f"{r['mean']:.2f} %"] for r in scaling])
    quad = quadrotor(args.quad_points) if args.quad else None
    if quad:
        goals.append([f"decomposed quadrotor, 2 x {quad['points']}^4, <= {QUAD_GOAL_S:g} s (the paper: 90 s)",
                      f"{quad['seconds']:.1f} s, sweeps {quad['sweeps']}",
                      "met" if quad["seconds"] <= QUAD_GOAL_S else "NOT met"])
    tables["goals"] = record.table(["goal", "measured", "verdict"], goals)
    if quad:
        band = quad["bandwidth"]
        tables["bandwidth"] = record.table(
            ["full sweep of one 41^4 subsystem", "time", "class-stencil bytes read", "GB/s", "of a numpy copy"],
            [[f"last axis {k}", f"{band['sweep_ms'][k]:.0f} ms", f"{band['cells']:,} x {band['bytes_per_visit']} B",
              f"{band['table_gb_per_s'][k]:.1f}", f"{band['table_gb_per_s'][k] / band['copy_gb_per_s']:.2f}x"]
             for k in ("ascending", "descending", "ascending, no unlocking")]
            + [["numpy copy, one thread (read + write)", "", "", f"{band['copy_gb_per_s']:.1f}", "1.00x"]])
    record.save(args, "solvers", {"dubins": main_rows, "baseline": hj_rows, "scaling": scaling, "quadrotor": quad},
                tables)


if __name__ == "__main__":
    main()
