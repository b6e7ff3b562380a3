"""ttr-shaping core: interfaces, registry, TTR artifact, cache, config and CLI.

Importing this package loads no plugin and never imports torch, casadi or pybullet.
The public API is :data:`__all__` (docs/api.md); everything else is reached through its
module (``ttr_core.solve.solver.SolveProgress``, ``ttr_core.plugins.registry.get_plugin_manager``) and
may change between minor versions.
"""

import logging

from ttr_core._version import __version__
from ttr_core.artifact.base import TTRArtifact
from ttr_core.artifact.cache import TTRCache
from ttr_core.artifact.decomposed_ttr import DecomposedTTRFunction
from ttr_core.artifact.load import load_ttr
from ttr_core.artifact.ttr import TTRFunction
from ttr_core.errors import ConfigError, TTRError
from ttr_core.pipeline import TTRProblem
from ttr_core.plugins.hookspecs import hookimpl
from ttr_core.plugins.registry import Registry, get_registry
from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.dynamics import ControlAffineDynamics, Dynamics, SampledControlDynamics
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box, Complement, Intersection, Set, Union
from ttr_core.runtime.transform import RewardOutput, RewardTransform, Transition, TransitionBatch
from ttr_core.solve.solver import Solver

__all__ = [
    # models and decomposition
    "Dynamics", "ControlAffineDynamics", "SampledControlDynamics", "Decomposed",
    # the problem: grid, sets, solver
    "Grid", "Set", "Ball", "Box", "Union", "Intersection", "Complement", "Solver", "TTRProblem",
    # the artifact and its cache
    "TTRArtifact", "TTRFunction", "DecomposedTTRFunction", "load_ttr", "TTRCache",
    # rewards
    "RewardTransform", "Transition", "TransitionBatch", "RewardOutput",
    # plugins and errors
    "Registry", "get_registry", "hookimpl", "TTRError", "ConfigError",
    "__version__",
]

logging.getLogger("ttr_core").addHandler(logging.NullHandler())  # silent unless the application configures logging
