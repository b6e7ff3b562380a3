"""The cells a grid solve starts from: free, goal or obstacle, and phi's first values.

Every grid solver (:class:`~ttr_core.solve.solver.Solver`) labels the cells with
:func:`cell_status` and starts from :func:`initial_values`: 0 on the goal (or the signed
arrival time of the goal's sub-cell boundary, :func:`goal_extension`) and :data:`BIG`
elsewhere, the boundary condition ``phi = 0`` on the goal of Eq. (HJPDE).
"""

from __future__ import annotations

import numpy as np

from ttr_core.errors import ProblemError
from ttr_core.problem.dynamics import Dynamics
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set

FREE, GOAL, OBSTACLE = 0, 1, 2
"""Cell status codes, as int8 (the compiled kernels read them as constants)."""
BIG = 1.0e6
"""Initial value of unsolved cells; values above BIG/2 after solving are unreachable."""


def cell_status(grid: Grid, states: np.ndarray, goal: Set, obstacles: Set | None) -> np.ndarray:
    """int8 status per cell of ``states = grid.states()``, shape ``(N,)``: FREE, GOAL or
    OBSTACLE (obstacles win).

    Raises:
        ProblemError: no grid point lies in the goal (field ``goal``), or the obstacles
            cover every one that does (field ``obstacles``).
    """
    in_goal = goal.contains(states, grid)
    if not in_goal.any():
        raise ProblemError(
            f"goal: the goal {goal.to_dict()} contains no grid point of the grid from {list(grid.lower)} to "
            f"{list(grid.upper)} with shape {list(grid.shape)}; move it inside the grid, enlarge it or refine the grid",
            field="goal", value=goal.to_dict(),
        )  # fmt: skip
    status = np.where(in_goal, GOAL, FREE).astype(np.int8)
    if obstacles is not None:
        status[obstacles.contains(states, grid)] = OBSTACLE
    if not (status == GOAL).any():
        raise ProblemError(
            f"obstacles: the obstacles cover every grid point of the goal {goal.to_dict()}; no state can reach it. "
            "Move the goal out of the obstacles or shrink them", field="obstacles", value=goal.to_dict(),
        )  # fmt: skip
    return status


def goal_extension(
    model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray, alpha: np.ndarray | None = None
) -> np.ndarray:
    """Signed arrival times (<= 0) for the goal cells, from the goal's signed distance.

    To first order in ``sd``, a state near the goal's edge arrives after
    ``sd / max_a(-grad(sd) . f(s, a))``; inside the goal that is negative and
    extends phi smoothly across the edge. Values are clipped to one cell's
    crossing time so that slow inward speeds cannot drag neighbours down.

    Args:
        alpha: per-cell bounds ``|f_i|``, shape ``(N, n)``; default: the model's.

    Returns:
        One value per goal cell, shape ``(G,)``.
    """
    inside = status == GOAL
    pts = states[inside]
    alpha_in = model.partial_max_magnitudes(pts) if alpha is None else alpha[inside]
    sd = goal.signed_distance(pts, grid)
    grad = np.empty_like(pts)
    for k, h in enumerate(grid.spacing):
        step = np.zeros(grid.ndim)
        step[k] = 1e-3 * h
        grad[:, k] = (goal.signed_distance(pts + step, grid) - goal.signed_distance(pts - step, grid)) / (2e-3 * h)
    inward = model.hamiltonian(pts, grad) + 1.0  # max_a (-grad(sd) . f)
    spacing = np.asarray(grid.spacing)
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing = np.min(np.where(alpha_in > 0, spacing / alpha_in, np.inf), axis=1)
        ext = np.where(inward > 0, sd / inward, 0.0)
    ext = np.maximum(ext, -np.where(np.isfinite(crossing), crossing, 0.0))
    return np.minimum(ext, 0.0)


def initial_values(
    model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray, subcell: bool,
    alpha: np.ndarray | None = None,
) -> np.ndarray:
    """phi before the first sweep, shape ``(N,)``: BIG off the goal; on it 0 (``"staircase"``)
    or, with ``subcell``, the signed arrival times of :func:`goal_extension`."""
    phi = np.where(status == GOAL, 0.0, BIG)
    if subcell:
        phi[status == GOAL] = goal_extension(model, grid, goal, states, status, alpha)
    return phi


def final_values(phi: np.ndarray, status: np.ndarray, unreachable: np.ndarray | None = None) -> np.ndarray:
    """phi after the last sweep as the TTR: 0 on the goal, inf on obstacles, on cells never
    reached (phi >= BIG/2) and where ``unreachable``, and nowhere below 0 (a time-to-reach is
    never negative; a signed goal-boundary arrival time, :func:`goal_extension`, can leave a
    free cell next to the goal a few milliseconds below)."""
    phi = np.maximum(np.array(phi, dtype=np.float64), 0.0)
    phi[status == GOAL] = 0.0
    never = (phi >= BIG / 2) | (status == OBSTACLE)
    if unreachable is not None:
        never |= unreachable
    return np.where(never, np.inf, phi)
