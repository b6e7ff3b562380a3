"""Configs: YAML read safely, numbers as safe arithmetic, the TTR problem's schema, plugins built from parameters.

The schema (:mod:`~ttr_core.config.schema`) is re-exported here, so ``from ttr_core.config import
TTRConfig, load_config`` works as before 0.4. The one safe-arithmetic evaluator
(:mod:`~ttr_core.config.arithmetic`) serves the config numbers (:mod:`~ttr_core.config.numbers`),
the state expressions and the CasADi strings.
"""

from ttr_core.config.schema import (
    BallSpec,
    BoxSpec,
    ComplementSpec,
    GridSpec,
    IntersectionSpec,
    ModelSpec,
    OccupancySpec,
    SolverSpec,
    TTRConfig,
    UnionSpec,
    format_validation_error,
    load_config,
)

__all__ = ["BallSpec", "BoxSpec", "ComplementSpec", "GridSpec", "IntersectionSpec", "ModelSpec", "OccupancySpec",
           "SolverSpec", "TTRConfig", "UnionSpec", "format_validation_error", "load_config"]
