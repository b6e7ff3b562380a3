"""Built-in TTR solvers, registered through the ``ttr_register_solvers`` hook."""

from __future__ import annotations

from ttr_core.hookspecs import hookimpl


@hookimpl
def ttr_register_solvers() -> dict[str, type]:
    from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver

    solvers: dict[str, type] = {"lax_friedrichs": LaxFriedrichsSolver}
    return solvers
