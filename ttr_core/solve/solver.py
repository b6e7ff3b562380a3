"""The solver interface: compute phi from a model, a grid, a goal and obstacles.

A solver plugin subclasses :class:`Solver`, names a frozen ``Settings``
dataclass, and implements :meth:`Solver._start`, which prepares a
:class:`SolverRun` (its precomputation, its update). The skeleton in
:meth:`Solver._solve` does the rest, the same for every solver: cell labels,
the iteration loop with progress and the not-converged warning, and the final
values. ``solve`` validates the settings first, so an unknown or mistyped
setting fails before any work starts; decomposed models are solved one
subsystem at a time (:mod:`ttr_core.solve.decomposed_solve`).

Like hj_reachability's one ``solve`` with pluggable schemes, a new solver writes
only what differs.
"""

from __future__ import annotations

import dataclasses
import warnings
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from ttr_core.artifact.ttr import TTRFunction
from ttr_core.config.instantiate import instantiate
from ttr_core.errors import ConfigError, NotConvergedWarning, SettingsError, SolverError
from ttr_core.jit import compile_notice
from ttr_core.problem.cells import cell_status, final_values
from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.dynamics import Dynamics
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set
from ttr_core.solve.decomposed_solve import solve_decomposed
from ttr_core.solve.progress import ProgressCallback, SolveProgress

__all__ = ["ProgressCallback", "SolveProgress", "Solver", "SolverRun", "check_setting"]


def check_setting(name: str, value: Any, valid: bool | tuple, requirement: str = "") -> None:
    """Raise :class:`SolverError` naming the setting unless ``valid``.

    Args:
        name: the setting, e.g. ``"tol"``.
        value: its value.
        valid: a flag, or a tuple of the allowed values.
        requirement: what a valid value is, e.g. ``"positive"`` (for flags).

    Example:
        >>> check_setting("order", 3, (1, 2))
        Traceback (most recent call last):
        ...
        ttr_core.errors.SolverError: order must be one of (1, 2); got 3
    """
    if isinstance(valid, tuple):
        if value not in valid:
            raise SolverError(f"{name} must be one of {valid}; got {value!r}")
    elif not valid:
        raise SolverError(f"{name} must be {requirement}; got {value!r}")


class Solver(ABC):
    """Base class of TTR solvers.

    Attributes:
        name: registry name, e.g. ``"lax_friedrichs"``.
        Settings: frozen dataclass of the solver's settings with defaults.
        parallel_subsystems: True if subsystems of a decomposed model may be solved in
            parallel threads (the solver's hot loop releases the GIL and is thread-safe).
    """

    name: ClassVar[str]
    Settings: ClassVar[type]
    parallel_subsystems: ClassVar[bool] = False

    def memory_bytes(self, model: Dynamics, grid: Grid, settings: Any) -> int | None:
        """The peak memory of a solve in bytes where this solver knows it better than the generic
        per-cell bound (:mod:`ttr_core.solve.estimate`); None: the generic bound. ``settings`` is validated."""
        return None

    def settings(self, **settings: Any) -> Any:
        """Validate keyword settings into a ``Settings`` instance.

        Raises:
            SolverError: an unknown setting name, naming the valid ones.
            SettingsError: a setting of the wrong type or value (``solver.settings.<name>``;
                both a ``ConfigError`` and a ``SolverError``).
        """
        valid = {f.name for f in dataclasses.fields(self.Settings)}
        unknown = sorted(set(settings) - valid)
        if unknown:
            raise SolverError(
                f"solver {self.name!r} has no setting {unknown[0]!r}; valid settings: {sorted(valid)}"
            )
        try:  # by type: max_sweeps: 2.5 or tol: "small" are refused, naming the setting
            return instantiate(self.Settings, settings, "solver.settings", f"solver {self.name!r}")
        except ConfigError as exc:
            raise SettingsError(str(exc), field=exc.field, value=exc.value) from None

    def solve(
        self,
        model: Dynamics,
        grid: Grid,
        goal: Set,
        obstacles: Set | None = None,
        *,
        progress: ProgressCallback | None = None,
        **settings: Any,
    ) -> TTRFunction:
        """Solve Eq. (HJPDE) for the time-to-reach function.

        Args:
            model: the approximate dynamics; its state dimension must equal ``grid.ndim``.
            grid: the computational grid.
            goal: the target set Gamma, where phi = 0.
            obstacles: optional set that trajectories may not enter; phi = inf there.
            progress: called after every sweep or iteration.
            **settings: solver settings, see the solver's ``Settings``.

        Returns:
            The TTR function with its provenance metadata.
        """
        if model.state_dim != grid.ndim:
            raise SolverError(
                f"model {type(model).__name__} has {model.state_dim} states "
                f"{model.state_names} but the grid has {grid.ndim} dimensions"
            )
        config = self.settings(**settings)
        with compile_notice(f"the {self.name} solver's kernels"):
            if isinstance(model, Decomposed):
                ttr = solve_decomposed(self, model, grid, goal, obstacles, progress, **settings)
            else:
                ttr = self._solve(model, grid, goal, obstacles, config, progress)
        ttr.metadata.update(
            {
                "model": {"class": f"{type(model).__module__}.{type(model).__qualname__}", "params": model.params()},
                "solver": {"name": self.name, "settings": dataclasses.asdict(config)},
                "goal": goal.to_dict(),
                "obstacles": obstacles.to_dict() if obstacles is not None else None,
            }
        )
        ttr.metadata["content_hash"] = ttr.content_hash
        return ttr

    def _solve(
        self,
        model: Dynamics,
        grid: Grid,
        goal: Set,
        obstacles: Set | None,
        settings: Any,
        progress: ProgressCallback | None,
    ) -> TTRFunction:
        """The skeleton every grid solver shares; ``settings`` is a validated ``Settings``.

        1. label the cells (:func:`~ttr_core.problem.cells.cell_status`);
        2. let the solver prepare its run (:meth:`_start`: sample the dynamics, seed phi);
        3. iterate each stage until it converges or hits its cap (a
           :class:`~ttr_core.errors.NotConvergedWarning`), reporting progress;
        4. read phi as the TTR (:func:`~ttr_core.problem.cells.final_values`: 0 on the goal,
           inf where unreachable) with the run's statistics.
        """
        states = grid.states()
        status = cell_status(grid, states, goal, obstacles)
        run = self._start(model, grid, goal, states, status, settings)
        del states
        iterations: dict[str, int] = {}
        for stage in run.stages:
            run.start_stage(stage)
            converged, change, n = False, float("inf"), 0
            for n in range(1, run.max_iterations + 1):
                change, converged = run.iterate(n)
                if progress is not None:
                    progress(SolveProgress(n, float(change), run.max_iterations, stage))
                if converged:
                    break
            iterations[stage] = n
            if not converged:
                where = f" ({stage})" if len(run.stages) > 1 else ""
                warnings.warn(
                    f"{self.name}{where} did not converge in {run.cap_name}={run.max_iterations} "
                    f"(last max change {change:.3g} > tol {run.tol:g}); {run.advice}",
                    NotConvergedWarning,
                    stacklevel=3,
                )
        values = final_values(run.values(), status, run.unreachable())
        return TTRFunction(values.reshape(grid.shape), grid, {"solve_stats": run.stats(iterations)})

    @abstractmethod
    def _start(
        self, model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray, settings: Any
    ) -> SolverRun:
        """Prepare a solve: what this solver precomputes, and phi's first values.

        Args:
            states: every cell's state, ``grid.states()``, shape ``(N, n)``.
            status: every cell's :data:`~ttr_core.problem.cells.FREE`, ``GOAL`` or ``OBSTACLE``, ``(N,)``.
        """


class SolverRun(ABC):
    """One solve in progress: the part of the skeleton that differs between solvers.

    Attributes:
        stages: labels of the passes, run in order (Lax-Friedrichs: ``"order 1"``, ``"order 2"``).
        max_iterations: the cap on iterations per stage.
        tol: the tolerance, for the not-converged warning.
        cap_name: the setting that holds the cap, e.g. ``"max_sweeps"``.
        advice: what to change when the cap is hit.
    """

    stages: tuple[str, ...]
    max_iterations: int
    tol: float
    cap_name: str = "max_sweeps"
    advice: str = "raise max_sweeps or tol"

    def start_stage(self, stage: str) -> None:  # noqa: B027 (optional hook)
        """Called before the first iteration of each stage."""

    @abstractmethod
    def iterate(self, n: int) -> tuple[float, bool]:
        """Iteration ``n`` (from 1) of the current stage; returns ``(max change of phi, converged)``."""

    @abstractmethod
    def values(self) -> np.ndarray:
        """phi after the last iteration as float64, shape ``(N,)``; cells never reached hold >= BIG/2."""

    def unreachable(self) -> np.ndarray | None:
        """Cells to report unreachable besides those never reached, ``(N,)`` bool, or None."""
        return None

    @abstractmethod
    def stats(self, iterations: dict[str, int]) -> dict:
        """The ``solve_stats`` metadata, given the iterations each stage took."""
