"""Lax-Friedrichs sweeping (Kao, Osher and Qian 2004), the paper's TTR solver.

First order (``order=1``) is monotone and converges from above; ``order=2``
restarts from the first-order solution with WENO3 derivative reconstructions
(Zhang, Zhao and Qian 2006) for about one more digit of accuracy. See
:mod:`ttr_plugins.solvers.lax_friedrichs.sweep` for the update, the outflow boundary and
the obstacle treatment.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.cells import BIG, FREE, initial_values
from ttr_core.problem.dynamics import ControlAffineDynamics, Dynamics
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set
from ttr_core.solve.solver import Solver, SolverRun, check_setting
from ttr_plugins.solvers.lax_friedrichs import sweep as kernels
from ttr_plugins.solvers.sampled_dynamics import DynamicsSamples, control_points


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
        control_samples: points per control dimension for models that are not control-affine;
            None (the default): the model's ``control_points_per_dim``.
        goal_boundary: ``"subcell"`` (default) gives goal cells next to the goal's
            edge the signed arrival time ``sd / max_a(-grad(sd) . f)`` (<= 0) as
            stencil values, which removes the staircase error of the goal's edge;
            ``"staircase"`` holds every goal cell at 0.
    """

    order: int = 1
    tol: float = 1e-6
    max_sweeps: int = 1000
    dissipation: str = "local"
    control_samples: int | None = None
    goal_boundary: str = "subcell"

    def __post_init__(self) -> None:
        check_setting("order", self.order, (1, 2))
        check_setting("tol", self.tol, self.tol > 0, "positive")
        check_setting("max_sweeps", self.max_sweeps, self.max_sweeps >= 1, "at least 1")
        check_setting("dissipation", self.dissipation, ("local", "global"))
        check_setting("goal_boundary", self.goal_boundary, ("subcell", "staircase"))
        samples = self.control_samples
        check_setting("control_samples", samples, samples is None or samples >= 2, "at least 2 (or None)")


class LaxFriedrichsSolver(Solver):
    """Gauss-Seidel Lax-Friedrichs sweeping for ``max_a {-grad(phi) . f - 1} = 0``.

    Example:
        >>> from ttr_plugins.models.simple import Isotropic
        >>> from ttr_core.problem.sets import Ball
        >>> grid = Grid((-1.0,), (1.0,), (21,))
        >>> phi = LaxFriedrichsSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
        >>> round(float(phi(np.array([0.8]))), 6)
        0.8
    """

    name: ClassVar[str] = "lax_friedrichs"
    Settings: ClassVar[type] = LaxFriedrichsSettings

    def _start(self, model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray,
               settings: LaxFriedrichsSettings) -> LaxFriedrichsRun:
        sampled = not isinstance(model, ControlAffineDynamics)  # affine: min over the control set in closed form
        controls = (model.control_samples(control_points(model, settings.control_samples)) if sampled
                    else np.zeros((1, model.control_dim)))
        samples = DynamicsSamples.of(model, states, controls)
        alpha = np.ascontiguousarray(model.partial_max_magnitudes(states), dtype=float)
        if settings.dissipation == "global":
            alpha = np.ascontiguousarray(np.broadcast_to(alpha.max(axis=0), alpha.shape))
        phi = initial_values(model, grid, goal, states, status, settings.goal_boundary == "subcell", alpha)
        return LaxFriedrichsRun(grid, status, phi, samples, alpha, settings)


class LaxFriedrichsRun(SolverRun):
    """One Lax-Friedrichs solve: first order, then (``order=2``) WENO3 from the first-order phi."""

    cap_name = "max_sweeps"
    advice = "raise max_sweeps or tol, or check that the goal is reachable"

    def __init__(self, grid: Grid, status: np.ndarray, phi: np.ndarray, samples: DynamicsSamples,
                 alpha: np.ndarray, settings: LaxFriedrichsSettings) -> None:
        self.status, self.phi, self.samples, self.alpha, self.settings = status, phi, samples, alpha, settings
        self.stages = tuple(f"order {k}" for k in range(1, settings.order + 1))
        self.max_iterations, self.tol = settings.max_sweeps, settings.tol
        self.layout = grid.kernel_layout()
        self.spacing = np.asarray(grid.spacing, dtype=float)
        self.orderings = [np.array(o, dtype=np.bool_) for o in itertools.product((True, False), repeat=grid.ndim)]

    def start_stage(self, stage: str) -> None:
        self.order = int(stage.split()[-1])
        self.active = (self.status == FREE) & (self.phi < BIG / 2 if self.order > 1 else True)

    def iterate(self, n: int) -> tuple[float, bool]:
        s = self.samples
        change = kernels.sweep(
            self.phi, self.status, self.active, *self.layout, self.spacing, self.alpha,
            s.mode, s.f0, s.G, s.uc, s.ur, s.F, self.orderings[(n - 1) % len(self.orderings)], self.order, self.tol,
        )  # fmt: skip
        return float(change), not self.active.any()

    def values(self) -> np.ndarray:
        return self.phi

    def stats(self, iterations: dict[str, int]) -> dict:
        return {"sweeps": {stage.replace(" ", "_"): n for stage, n in iterations.items()}}
