"""Solve a decomposed model: every subsystem on its own grid, combined by max.

The paper's combination rule (Section "TTR Function as Approximate Reward"): each closed
subsystem of a :class:`~ttr_core.problem.decomposed_model.Decomposed` model is solved on the grid
restricted to its dimensions, with the goal and the obstacles it can see projected onto
them; ``max_k phi_k(s[dims_k])`` is a lower bound on the full TTR.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from ttr_core.artifact.decomposed_ttr import DecomposedTTRFunction
from ttr_core.problem.decomposed_model import Decomposed, set_dims
from ttr_core.problem.sets import Set, Union
from ttr_core.solve.progress import SolveProgress


def solve_decomposed(solver: Any, model: Decomposed, grid: Any, goal: Set, obstacles: Set | None, progress: Any, **settings: Any) -> Any:
    """Solve every subsystem with ``solver`` and combine them by max.

    Solvers that set ``parallel_subsystems = True`` (their hot loop releases the GIL)
    solve the subsystems in parallel threads, one per core at most; each subsystem's
    result is the same as in a sequential solve.
    """
    total = len(model.subsystems)

    def solve_one(k: int) -> Any:
        dims = model.subsystems[k]
        sub_obstacles = None
        if obstacles is not None:
            parts = [o for o in getattr(obstacles, "sets", (obstacles,)) if set_dims(o) <= set(dims)]
            if parts:
                sub_obstacles = Union(tuple(o.project(dims) for o in parts))

        def report(p: SolveProgress) -> None:
            if progress is not None:
                progress(SolveProgress(p.iteration, p.residual, p.max_iterations, f"subsystem {k + 1}/{total} {p.stage}".strip()))

        return solver.solve(model.subsystem_model(k), grid.subgrid(dims), goal.project(dims), sub_obstacles,
                            progress=report, **settings)

    workers = min(total, os.cpu_count() or 1) if getattr(solver, "parallel_subsystems", False) else 1
    if workers > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(solve_one, range(total)))
    else:
        results = [solve_one(k) for k in range(total)]
    return DecomposedTTRFunction(list(zip(model.subsystems, results, strict=True)), state_dim=model.state_dim)
