"""Lax-Friedrichs sweeping (Kao, Osher and Qian 2004), the paper's TTR solver.

First order (``order=1``) is monotone and converges from above; ``order=2``
restarts from the first-order solution with WENO3 derivative reconstructions
(Zhang, Zhao and Qian 2006) for about one more digit of accuracy. See
:mod:`ttr_plugins.solvers._lf_kernels` for the update, the outflow boundary and
the obstacle treatment.
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ttr_core.dynamics import ControlAffineDynamics, Dynamics, sampled_derivatives
from ttr_core.errors import NotConvergedWarning
from ttr_core.grid import Grid
from ttr_core.sets import Set
from ttr_core.solver import ProgressCallback, SolveProgress, Solver, check_setting
from ttr_core.ttr import TTRFunction
from ttr_plugins.solvers import _lf_kernels as kernels
from ttr_plugins.solvers._common import cell_status, goal_extension


@dataclass(frozen=True)
class LaxFriedrichsSettings:
    """Settings of :class:`LaxFriedrichsSolver`.

    Attributes:
        order: 1 (monotone first order) or 2 (WENO3 refinement of the first-order solution).
        tol: convergence tolerance on the max change of phi in a sweep; also the
            change below which a cell stays locked.
        max_sweeps: cap on sweeps per stage; hitting it warns with
            :class:`~ttr_core.errors.NotConvergedWarning`.
        dissipation: ``"local"`` (alpha at each cell) or ``"global"`` (max over the grid).
        control_samples: points per control dimension for models that are not control-affine.
        goal_boundary: ``"subcell"`` (default) gives goal cells next to the goal's
            edge the signed arrival time ``sd / max_a(-grad(sd) . f)`` (<= 0) as
            stencil values, which removes the staircase error of the goal's edge;
            ``"staircase"`` holds every goal cell at 0.
    """

    order: int = 1
    tol: float = 1e-6
    max_sweeps: int = 1000
    dissipation: str = "local"
    control_samples: int = 11
    goal_boundary: str = "subcell"

    def __post_init__(self) -> None:
        check_setting("order", self.order, (1, 2))
        check_setting("tol", self.tol, self.tol > 0, "positive")
        check_setting("max_sweeps", self.max_sweeps, self.max_sweeps >= 1, "at least 1")
        check_setting("dissipation", self.dissipation, ("local", "global"))
        check_setting("goal_boundary", self.goal_boundary, ("subcell", "staircase"))


def hamiltonian_data(model: Dynamics, states: np.ndarray, control_samples: int) -> dict[str, Any]:
    """Per-cell arrays from which the kernel evaluates ``min_a p . f(s, a)``."""
    n = states.shape[1]
    empty3 = np.zeros((1, 1, n))
    if isinstance(model, ControlAffineDynamics):
        lo, hi = (np.asarray(b, dtype=float) for b in model.control_bounds)
        mode = 1 if model.control_set == "ball" else 0
        return {
            "mode": mode,
            "f0": np.ascontiguousarray(model.drift(states), dtype=float),
            "G": np.ascontiguousarray(model.control_jacobian(states), dtype=float),
            "uc": (hi + lo) / 2,
            "ur": (hi - lo) / 2,
            "F": empty3,
        }
    derivs = sampled_derivatives(model, states, model.control_samples(control_samples))
    return {
        "mode": 2,
        "f0": np.zeros((1, n)),
        "G": np.zeros((1, n, 1)),
        "uc": np.zeros(1),
        "ur": np.zeros(1),
        "F": np.ascontiguousarray(derivs),
    }


class LaxFriedrichsSolver(Solver):
    """Gauss-Seidel Lax-Friedrichs sweeping for ``max_a {-grad(phi) . f - 1} = 0``.

    Example:
        >>> from ttr_plugins.models.simple import Isotropic
        >>> from ttr_core.sets import Ball
        >>> grid = Grid((-1.0,), (1.0,), (21,))
        >>> phi = LaxFriedrichsSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
        >>> round(float(phi(np.array([0.8]))), 6)
        0.8
    """

    name: ClassVar[str] = "lax_friedrichs"
    Settings: ClassVar[type] = LaxFriedrichsSettings

    def _solve(
        self,
        model: Dynamics,
        grid: Grid,
        goal: Set,
        obstacles: Set | None,
        settings: LaxFriedrichsSettings,
        progress: ProgressCallback | None,
    ) -> TTRFunction:
        states = grid.states()
        status = cell_status(grid, states, goal, obstacles)
        data = hamiltonian_data(model, states, settings.control_samples)
        alpha = np.ascontiguousarray(model.partial_max_magnitudes(states), dtype=float)
        if settings.dissipation == "global":
            alpha = np.ascontiguousarray(np.broadcast_to(alpha.max(axis=0), alpha.shape))
        phi = np.where(status == kernels.GOAL, 0.0, kernels.BIG)
        if settings.goal_boundary == "subcell":
            phi[status == kernels.GOAL] = goal_extension(model, grid, goal, states, status, alpha)
        shape, strides, periodic = grid.kernel_layout()
        spacing = np.asarray(grid.spacing, dtype=float)
        orderings = [np.array(o, dtype=np.bool_) for o in itertools.product((True, False), repeat=grid.ndim)]
        sweeps = {}
        for order in range(1, settings.order + 1):
            active = (status == kernels.FREE) & (phi < kernels.BIG / 2 if order > 1 else True)
            converged = False
            for n in range(1, settings.max_sweeps + 1):
                change = kernels.sweep(
                    phi, status, active, shape, strides, periodic, spacing,
                    alpha, data["mode"], data["f0"], data["G"], data["uc"], data["ur"], data["F"],
                    orderings[(n - 1) % len(orderings)], order, settings.tol,
                )
                if progress is not None:
                    progress(SolveProgress(n, float(change), settings.max_sweeps, f"order {order}"))
                if not active.any():
                    converged = True
                    break
            sweeps[f"order_{order}"] = n
            if not converged:
                warnings.warn(
                    f"lax_friedrichs (order {order}) did not converge in max_sweeps={settings.max_sweeps} "
                    f"sweeps (last max change {change:.3g} > tol {settings.tol:g}); raise max_sweeps "
                    "or tol, or check that the goal is reachable",
                    NotConvergedWarning,
                    stacklevel=3,
                )
        phi[status == kernels.GOAL] = 0.0
        values = np.where((phi >= kernels.BIG / 2) | (status == kernels.OBSTACLE), np.inf, phi)
        return TTRFunction(values.reshape(grid.shape), grid, {"solve_stats": {"sweeps": sweeps}})
