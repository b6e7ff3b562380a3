"""Progress reports of a running solve: what a solver tells the CLI's progress bar."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class SolveProgress:
    """One progress report from a running solve.

    Attributes:
        iteration: sweep or iteration number, from 1.
        residual: max change of phi in that iteration.
        max_iterations: the iteration cap.
        stage: free-form stage label, e.g. ``"order 1"`` or ``"subsystem 2/2"``.
    """

    iteration: int
    residual: float
    max_iterations: int
    stage: str = ""


ProgressCallback = Callable[[SolveProgress], None]
