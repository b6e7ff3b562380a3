"""Semi-Lagrangian value iteration in torch: ``phi(s) = min_a [dt + phi(s + f(s, a) dt)]``.

The dynamic-programming form of Eq. (HJPDE): from ``s``, follow ``f(s, a)``
for ``dt``, pay ``dt``, and continue from the interpolated value at the landing
point. Iterating from phi = BIG off the goal decreases phi monotonically to the
fixed point; cells never reached stay at infinity.

* Any model: the minimum runs over a finite control sample, so models that are
  not control-affine work unchanged (box corners and centre suffice for affine
  models with box controls, whose optimum is bang-bang).
* Any device: every array is a torch tensor on ``device``; the same code runs on
  CPU or GPU.
* Obstacles hold BIG, so any landing point whose interpolation stencil touches
  an obstacle cell costs BIG: with ``cfl <= 1`` a step moves at most one cell,
  so paths cannot jump across an obstacle.
* Grid edges: ``"clamp"`` (default) evaluates landing points outside the grid at
  the nearest edge point, an outflow condition like the Lax-Friedrichs solver's
  extrapolation; ``"constraint"`` forbids leaving the grid (phi = inf where
  every control leaves it).

Example:
    >>> from ttr_core.problem.sets import Ball
    >>> from ttr_plugins.models.simple import Isotropic
    >>> grid = Grid((-1.0,), (1.0,), (41,))
    >>> phi = ValueIterationSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
    >>> round(float(phi(np.array([0.8]))), 2)
    0.8
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ttr_core.artifact.interpolate import interpolate_torch, stencil_torch
from ttr_core.errors import SolverError
from ttr_core.problem.cells import BIG, FREE, initial_values
from ttr_core.problem.dynamics import Dynamics, control_points, sampled_derivatives
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set
from ttr_core.solve.estimate import BYTES_PER_CELL_PER_DIM
from ttr_core.solve.solver import Solver, SolverRun, check_setting
from ttr_plugins.solvers.sampled_dynamics import control_set_samples


@dataclass(frozen=True)
class ValueIterationSettings:
    """Settings of :class:`ValueIterationSolver`.

    Attributes:
        cfl: time step as a fraction of the fastest cell crossing,
            ``dt = cfl * min_i h_i / max_s alpha_i(s)``; at most 1 keeps obstacles watertight.
        dt: explicit time step; overrides ``cfl`` when set.
        tol: stop when the max change of phi in an iteration falls below this.
        max_iterations: cap; hitting it warns with :class:`~ttr_core.errors.NotConvergedWarning`.
        control_samples: points per control dimension; None (the default): 3 (corners and
            centre) for box-constrained control-affine models, else the model's
            ``control_points_per_dim`` (11 unless the model says otherwise).
        boundary: ``"clamp"`` (outflow) or ``"constraint"`` (paths may not leave the grid).
        device: torch device, e.g. ``"cpu"`` or ``"cuda"``.
        dtype: ``"float64"`` or ``"float32"`` (half the memory, fine on GPUs).
        goal_boundary: ``"subcell"`` seeds goal cells next to the goal's edge with
            their signed arrival time (<= 0), as the Lax-Friedrichs solver does;
            ``"staircase"`` holds every goal cell at 0.
        stencil_memory_mb: precompute every landing point's interpolation stencil
            when that (plus one iteration's gather) fits in this many MiB; else
            recompute the stencil each iteration (slower, little memory).
        evaluation_steps: cheap updates with each cell's best control held fixed
            after every full update (modified policy iteration; precomputed stencils only).
    """

    cfl: float = 1.0
    dt: float | None = None
    tol: float = 1e-6
    max_iterations: int = 5000
    control_samples: int | None = None
    boundary: str = "clamp"
    device: str = "cpu"
    dtype: str = "float64"
    goal_boundary: str = "subcell"
    stencil_memory_mb: float = 1024.0
    evaluation_steps: int = 4

    def __post_init__(self) -> None:
        check_setting("cfl", self.cfl, self.cfl > 0, "positive")
        check_setting("dt", self.dt, self.dt is None or self.dt > 0, "positive (or None)")
        check_setting("tol", self.tol, self.tol > 0, "positive")
        check_setting("max_iterations", self.max_iterations, self.max_iterations >= 1, "at least 1")
        samples = self.control_samples
        check_setting("control_samples", samples, samples is None or samples >= 2, "at least 2 (or None)")
        check_setting("evaluation_steps", self.evaluation_steps, self.evaluation_steps >= 0, ">= 0")
        check_setting("boundary", self.boundary, ("clamp", "constraint"))
        check_setting("goal_boundary", self.goal_boundary, ("subcell", "staircase"))
        check_setting("dtype", self.dtype, ("float64", "float32"))


def self_excluded_stencils(grid: Grid, landing: list) -> tuple[Any, Any, Any, Any]:
    """Stencils of every control's landing points with each cell's own weight split off.

    Args:
        grid: the grid.
        landing: per control, landing points of shape ``(N, n)``.

    Returns:
        ``(idx, weights, stay, outside)``: ``idx`` and ``weights`` of shape
        ``(K, 2**n, N)`` with the weight on the cell itself zeroed, ``stay = 1 -
        own weight`` of shape ``(K, N)`` (inf-safe: tiny values become 0 -> BIG), and
        ``outside`` of shape ``(K, N)``.
    """
    import torch

    parts = [stencil_torch(grid, points) for points in landing]
    idx = torch.stack([p[0] for p in parts])
    weights = torch.stack([p[1] for p in parts])
    outside = torch.stack([p[2] for p in parts])
    own = idx == torch.arange(idx.shape[-1], device=idx.device)
    stay = 1.0 - (weights * own).sum(dim=1)
    weights = torch.where(own, torch.zeros_like(weights), weights)
    # a control that cannot leave the cell never arrives: value (dt + ...) / 0 -> inf, clipped to BIG
    stay = torch.where(stay > 1e-12, stay, torch.zeros_like(stay))
    return idx, weights, stay, outside


class ValueIterationSolver(Solver):
    """Semi-Lagrangian value iteration on the grid, vectorized with torch (CPU or GPU)."""

    name: ClassVar[str] = "value_iteration"
    Settings: ClassVar[type] = ValueIterationSettings

    @staticmethod
    def _evaluate_policy(phi, free, improved, stencils, policy, dt, big, constrained, steps):  # noqa: ANN001, ANN205
        """``steps`` Bellman updates restricted to each cell's current best control.

        Each update is a valid Bellman step for one control, so with the
        ``min`` against phi the iterate stays an upper bound of the fixed point
        and decreases monotonically; it costs ``1/K`` of a full step.
        """
        import torch

        idx, weights, stay, outside = stencils
        cells = torch.arange(phi.shape[0], device=phi.device)
        idx_p, w_p = idx[policy, :, cells].T, weights[policy, :, cells].T  # (2^n, N)
        stay_p, out_p = stay[policy, cells], outside[policy, cells]
        current = torch.where(free, improved, phi)
        for _ in range(steps):
            value = ((current[idx_p] * w_p).sum(dim=0) + dt) / stay_p
            if constrained:
                value = torch.where(out_p, big, value)
            current = torch.where(free, torch.minimum(current, value), current)
        return current

    def memory_bytes(self, model: Dynamics, grid: Grid, settings: ValueIterationSettings) -> int:
        """Per cell: the generic arrays, the sampled derivatives and landing points ``(K, n)``, and the
        stencils ``(K, 2^n)`` of index and weight, counted four times (built, and the gather and product
        of each iteration). Measured on Dubins 81 x 81 x 32 (K = 3): 350-359 MB at peak, estimated 432 MB;
        it leaves out a fixed 10-30 MB (allocator pools), which a small grid's peak shows."""
        points = control_points(model, settings.control_samples)
        samples, n = points ** model.control_dim, grid.ndim
        itemsize = 4 if settings.dtype == "float32" else 8
        stencil = samples * 2**n * grid.size * (8 + itemsize) * 2
        per_cell = BYTES_PER_CELL_PER_DIM * n + samples * n * 8 * 2
        stencils = 2 * stencil if stencil <= settings.stencil_memory_mb * 2**20 else samples * n * itemsize * grid.size
        return grid.size * per_cell + stencils

    def _start(self, model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray,
               settings: ValueIterationSettings) -> ValueIterationRun:
        import torch

        try:
            device = torch.device(settings.device)
            torch.zeros(1, device=device)
        except (RuntimeError, AssertionError) as exc:
            raise SolverError(f"device {settings.device!r} is not available: {exc}") from None
        dtype = getattr(torch, settings.dtype)
        controls = control_set_samples(model, settings.control_samples)
        derivs = sampled_derivatives(model, states, controls)  # (N, K, n)
        alpha = np.abs(derivs).max(axis=(0, 1))
        spacing = np.asarray(grid.spacing)
        crossing = np.where(alpha > 0, spacing / np.where(alpha > 0, alpha, 1.0), np.inf).min()
        dt = settings.dt if settings.dt is not None else settings.cfl * float(crossing)
        if not np.isfinite(dt):
            raise SolverError("the model does not move on this grid (f = 0 everywhere); set dt explicitly")
        to = dict(device=device, dtype=dtype)
        landing = [torch.as_tensor(states + dt * derivs[:, k, :], **to) for k in range(len(controls))]
        del derivs
        stencil_bytes = len(controls) * (2**grid.ndim) * states.shape[0] * (8 + torch.finfo(dtype).bits // 8) * 2
        stencils = None
        if stencil_bytes <= settings.stencil_memory_mb * 2**20:  # gather once per iteration instead of 2^n times
            stencils = self_excluded_stencils(grid, landing)
            landing = []
        phi = initial_values(model, grid, goal, states, status, settings.goal_boundary == "subcell")
        return ValueIterationRun(grid, torch.as_tensor(phi, **to), torch.as_tensor(status == FREE, device=device),
                                 stencils, landing, dt, len(controls), settings)


class ValueIterationRun(SolverRun):
    """One value-iteration solve in torch: full Bellman updates, plus policy-evaluation steps."""

    cap_name = "max_iterations"
    advice = "raise max_iterations or cfl"
    stages = ("value iteration",)

    def __init__(self, grid: Grid, phi: Any, free: Any, stencils: Any, landing: list, dt: float, n_controls: int,
                 settings: ValueIterationSettings) -> None:
        import torch

        self.grid, self.phi, self.free, self.stencils, self.landing = grid, phi, free, stencils, landing
        self.dt, self.n_controls, self.settings = dt, n_controls, settings
        self.max_iterations, self.tol = settings.max_iterations, settings.tol
        self.big = torch.tensor(BIG, dtype=phi.dtype, device=phi.device)
        self.constrained = settings.boundary == "constraint"

    def iterate(self, n: int) -> tuple[float, bool]:
        import torch

        phi, dt, big = self.phi, self.dt, self.big
        if self.stencils is not None:
            idx, weights, stay, outside = self.stencils
            # phi_i = (dt + sum_{j != i} w_j phi_j) / (1 - w_i): the cell's own weight solved exactly
            value = ((phi[idx] * weights).sum(dim=1) + dt) / stay  # (K, N)
            if self.constrained:
                value = torch.where(outside, big, value)
            arrival, policy = value.min(dim=0)
            if self.settings.evaluation_steps > 0:  # modified policy iteration: cheap steps with the policy fixed
                phi = ValueIterationSolver._evaluate_policy(phi, self.free, torch.minimum(phi, arrival), self.stencils,
                                                            policy, dt, big, self.constrained,
                                                            self.settings.evaluation_steps)
        else:
            best = torch.full_like(phi, BIG)
            for points in self.landing:
                value, outside = interpolate_torch(phi, self.grid, points)
                if self.constrained:
                    value = torch.where(outside, big, value)
                best = torch.minimum(best, value)
            arrival = dt + best
        new = torch.where(self.free, torch.minimum(phi, arrival), phi)
        change = float((self.phi - new).max())  # monotone: new <= previous
        self.phi = new
        return change, change < self.tol

    def values(self) -> np.ndarray:
        import torch

        return self.phi.to(torch.float64).cpu().numpy()

    def stats(self, iterations: dict[str, int]) -> dict:
        return {"iterations": iterations[self.stages[0]], "dt": self.dt, "controls": self.n_controls,
                "device": str(self.phi.device)}
