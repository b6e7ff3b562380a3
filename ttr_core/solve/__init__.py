"""Stage 2 of the core's flow, the solve: phi from a problem, the TTR of the stationary HJ PDE.

The solver interface (:mod:`~ttr_core.solve.solver`; the solvers themselves are plugins),
the combination of a decomposed model's subsystem solves (:mod:`~ttr_core.solve.decomposed_solve`),
the size of a solve before it starts (:mod:`~ttr_core.solve.estimate`) and its progress
reports (:mod:`~ttr_core.solve.progress`).
"""
