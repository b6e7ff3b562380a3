"""Stage 1 of the core's flow, the problem: the state grid, the goal and obstacle sets, the model.

``ds/dt = f(s, a)`` (:mod:`~ttr_core.problem.dynamics`, Eq. (approx_dyn) of the paper), the
grid it is solved on (:mod:`~ttr_core.problem.grid`), the goal and obstacles
(:mod:`ttr_core.problem.sets`), a model's decomposition into subsystems
(:mod:`~ttr_core.problem.decomposed_model`) and the cells a grid solve starts from
(:mod:`~ttr_core.problem.cells`). Nothing here solves anything.
"""
