"""ttr-shaping core: interfaces, registry, TTR artifact, cache, config and CLI.

Importing this package loads no plugin and never imports torch, casadi or pybullet.
The public API is :data:`__all__` (docs/api.md); everything else is reached through its
module (``ttr_core.solver.SolveProgress``, ``ttr_core.registry.get_plugin_manager``) and
may change between minor versions.
"""

import logging

from ttr_core._version import __version__
from ttr_core.artifact import TTRArtifact
from ttr_core.cache import TTRCache
from ttr_core.decomposed_model import Decomposed
from ttr_core.decomposed_ttr import DecomposedTTRFunction
from ttr_core.dynamics import ControlAffineDynamics, Dynamics, SampledControlDynamics
from ttr_core.errors import ConfigError, TTRError
from ttr_core.grid import Grid
from ttr_core.hookspecs import hookimpl
from ttr_core.load import load_ttr
from ttr_core.problem import TTRProblem
from ttr_core.registry import Registry, get_registry
from ttr_core.sets import Ball, Box, Complement, Intersection, Set, Union
from ttr_core.solver import Solver
from ttr_core.transform import RewardOutput, RewardTransform, Transition, TransitionBatch
from ttr_core.ttr import TTRFunction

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
