"""ttr-shaping core: interfaces, registry, TTR artifact, cache, config and CLI.

Importing this package loads no plugin and never imports torch, casadi or pybullet.
"""

from ttr_core._version import __version__
from ttr_core.cache import TTRCache
from ttr_core.decomposed import DecomposedTTRFunction
from ttr_core.decomposition import Decomposed
from ttr_core.dynamics import ControlAffineDynamics, Dynamics, SampledControlDynamics
from ttr_core.grid import Grid
from ttr_core.hookspecs import hookimpl
from ttr_core.problem import TTRProblem
from ttr_core.registry import Registry, get_plugin_manager, get_registry
from ttr_core.sets import Ball, Box, Complement, Intersection, Set, Union
from ttr_core.solver import SolveProgress, Solver
from ttr_core.transform import RewardOutput, RewardTransform, TransitionBatch
from ttr_core.ttr import TTRFunction, load_ttr

__all__ = [
    "__version__", "Ball", "Box", "Complement", "ControlAffineDynamics", "Decomposed",
    "DecomposedTTRFunction", "Dynamics", "Grid", "Intersection", "Registry", "RewardOutput",
    "RewardTransform", "SampledControlDynamics", "Set", "SolveProgress", "Solver", "TTRCache",
    "TTRFunction", "TTRProblem", "TransitionBatch", "Union", "get_plugin_manager",
    "get_registry", "hookimpl", "load_ttr",
]
