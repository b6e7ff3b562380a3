"""Lax-Friedrichs sweeping (Kao, Osher and Qian 2004), the paper's TTR solver.

* :mod:`~ttr_plugins.solvers.lax_friedrichs.solver`: the settings and the solver, which
  samples the dynamics and runs the sweeps in the skeleton of :class:`~ttr_core.solve.solver.Solver`;
* :mod:`~ttr_plugins.solvers.lax_friedrichs.sweep`: the compiled Gauss-Seidel sweep.
"""

from ttr_plugins.solvers.lax_friedrichs.solver import LaxFriedrichsSettings, LaxFriedrichsSolver

__all__ = ["LaxFriedrichsSettings", "LaxFriedrichsSolver"]
