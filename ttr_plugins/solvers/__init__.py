"""Built-in TTR solvers, registered through the ``ttr_register_solvers`` hook."""

from __future__ import annotations

import importlib.util

from ttr_core.plugins.hookspecs import hookimpl


@hookimpl
def ttr_register_solvers() -> dict[str, type]:
    from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver
    from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver

    solvers: dict[str, type] = {"lax_friedrichs": LaxFriedrichsSolver, "semi_lagrangian": SemiLagrangianSolver}
    if importlib.util.find_spec("torch") is None:  # the torch extra is optional
        return solvers
    from ttr_plugins.solvers.value_iteration import ValueIterationSolver

    solvers["value_iteration"] = ValueIterationSolver
    return solvers


@hookimpl
def ttr_unavailable_plugins() -> dict[str, dict[str, str]]:
    if importlib.util.find_spec("torch") is None:
        return {"solver": {"value_iteration": 'pip install "ttr-shaping[torch]" (value iteration runs on torch)'}}
    return {}

