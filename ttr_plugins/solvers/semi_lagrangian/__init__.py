"""Gauss-Seidel semi-Lagrangian sweeping, compiled with numba: the default solver.

The file names are the stages of a solve, in order; each numba kernel sits beside the
Python that calls it:

1. :mod:`~ttr_plugins.solvers.semi_lagrangian.classes`: stencil classes, the cells whose
   stencils are translates of each other (where ``f`` does not depend on an axis);
2. :mod:`~ttr_plugins.solvers.semi_lagrangian.landing`: ``f`` sampled on the classes'
   slab, and where each control lands in one step (Euler or the explicit midpoint rule);
3. :mod:`~ttr_plugins.solvers.semi_lagrangian.stencils`: the interpolation stencils of
   the landing points, per class and per cell, with the reader lists for locking
   (:mod:`~ttr_plugins.solvers.semi_lagrangian.readers`);
4. :mod:`~ttr_plugins.solvers.semi_lagrangian.sweep`: the Gauss-Seidel sweeps until phi
   converges (:mod:`~ttr_plugins.solvers.semi_lagrangian.locking`: block and axis
   unlocking where there are no reader lists).

:mod:`~ttr_plugins.solvers.semi_lagrangian.solver` holds the settings and chains the
stages in the skeleton of :class:`~ttr_core.solve.solver.Solver`.
"""

from ttr_plugins.solvers.semi_lagrangian.solver import SemiLagrangianSettings, SemiLagrangianSolver

__all__ = ["SemiLagrangianSettings", "SemiLagrangianSolver"]
