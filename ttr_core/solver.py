"""The solver interface: compute phi from a model, a grid, a goal and obstacles.

A solver plugin subclasses :class:`Solver`, names a frozen ``Settings``
dataclass, and implements :meth:`Solver._solve`. ``solve`` validates the
settings, so an unknown or mistyped setting fails before any work starts.
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from typing import Any, ClassVar

from ttr_core.decomposed_model import Decomposed
from ttr_core.decomposed_solve import solve_decomposed
from ttr_core.dynamics import Dynamics
from ttr_core.errors import SolverError
from ttr_core.grid import Grid
from ttr_core.progress import ProgressCallback, SolveProgress
from ttr_core.sets import Set
from ttr_core.ttr import TTRFunction

__all__ = ["ProgressCallback", "SolveProgress", "Solver", "check_setting"]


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

    def settings(self, **settings: Any) -> Any:
        """Validate keyword settings into a ``Settings`` instance.

        Raises:
            SolverError: an unknown setting name, naming the valid ones.
        """
        valid = {f.name for f in dataclasses.fields(self.Settings)}
        unknown = sorted(set(settings) - valid)
        if unknown:
            raise SolverError(
                f"solver {self.name!r} has no setting {unknown[0]!r}; valid settings: {sorted(valid)}"
            )
        return self.Settings(**settings)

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

    @abstractmethod
    def _solve(
        self,
        model: Dynamics,
        grid: Grid,
        goal: Set,
        obstacles: Set | None,
        settings: Any,
        progress: ProgressCallback | None,
    ) -> TTRFunction:
        """Do the work; ``settings`` is a validated ``Settings`` instance."""
