"""Pieces every grid solver shares: cell status, the sub-cell goal boundary, control samples."""

from __future__ import annotations

import numpy as np

from ttr_core.dynamics import ControlAffineDynamics, Dynamics
from ttr_core.errors import SolverError
from ttr_core.grid import Grid
from ttr_core.sets import Set
from ttr_plugins.solvers import _lf_kernels as kernels


def cell_status(grid: Grid, states: np.ndarray, goal: Set, obstacles: Set | None) -> np.ndarray:
    """int8 status per cell of ``states = grid.states()``: FREE, GOAL or OBSTACLE (obstacles win)."""
    status = np.where(goal.contains(states, grid), kernels.GOAL, kernels.FREE).astype(np.int8)
    if obstacles is not None:
        status[obstacles.contains(states, grid)] = kernels.OBSTACLE
    if not (status == kernels.GOAL).any():
        raise SolverError(
            f"the goal {goal.to_dict()} contains no grid point; enlarge it or refine the grid"
        )
    return status


def goal_extension(
    model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray, alpha: np.ndarray | None = None
) -> np.ndarray:
    """Signed arrival times (<= 0) for the goal cells, from the goal's signed distance.

    To first order in ``sd``, a state near the goal's edge arrives after
    ``sd / max_a(-grad(sd) . f(s, a))``; inside the goal that is negative and
    extends phi smoothly across the edge. Values are clipped to one cell's
    crossing time so that slow inward speeds cannot drag neighbours down.
    """
    inside = status == kernels.GOAL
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


def control_set_samples(model: Dynamics, points: int | None) -> np.ndarray:
    """The finite control set of the minimum, shape ``(K, m)``; ball controls are mapped onto the sphere."""
    affine_box = isinstance(model, ControlAffineDynamics) and model.control_set == "box"
    samples = model.control_samples(points or (3 if affine_box else 11))
    if isinstance(model, ControlAffineDynamics) and model.control_set == "ball":
        lo, hi = (np.asarray(b, dtype=float) for b in model.control_bounds)
        centre, radius = (hi + lo) / 2, (hi - lo)[0] / 2
        offsets = samples - centre
        norms = np.linalg.norm(offsets, axis=1, keepdims=True)
        keep = norms[:, 0] > 0
        samples = np.vstack([centre[None, :], centre + radius * offsets[keep] / norms[keep]])
        samples = np.unique(np.round(samples, 12), axis=0)
    return samples
