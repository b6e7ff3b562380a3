"""Stage 4 of the core's flow, the runtime: TTR values and event flags in, rewards out, at every env step.

The reward-transform interface (:mod:`~ttr_core.runtime.transform`), numpy-or-torch arrays
(:mod:`~ttr_core.runtime.arrays`), the element-wise selections a transform formula is written
with (:mod:`~ttr_core.runtime.elementwise`) and the one-step version derived from a formula
(:mod:`~ttr_core.runtime.scalar_formula`). The transforms themselves are plugins.
"""
