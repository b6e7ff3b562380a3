"""A TTR problem built from a config: resolve plugins, solve, and cache.

Example:
    >>> import tempfile
    >>> problem = TTRProblem.from_config({
    ...     "model": {"name": "dubins"},
    ...     "grid": {"lower": [-2, -2, 0], "upper": [2, 2, "2*pi"], "shape": [9, 9, 8], "periodic": [2]},
    ...     "goal": {"type": "ball", "center": [0, 0], "radius": 0.6, "dims": [0, 1]},
    ... })
    >>> cache = TTRCache(tempfile.mkdtemp())
    >>> ttr, hit = problem.solve_cached(cache)
    >>> hit, problem.solve_cached(cache)[1]
    (False, True)
"""

from __future__ import annotations

import logging
import os
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel

from ttr_core.artifact.cache import CACHE_DIR_ENV, CacheWriteWarning, TTRCache, cache_key
from ttr_core.config.instantiate import instantiate
from ttr_core.config.schema import TTRConfig, load_config
from ttr_core.errors import ConfigError, ProblemError, SolverError, StateShapeError
from ttr_core.plugins.registry import Registry, get_registry
from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.dynamics import Dynamics, check_control_samples
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set, Union, set_from_dict
from ttr_core.solve.estimate import SolveSize, check_solve_size
from ttr_core.solve.solver import ProgressCallback

logger = logging.getLogger(__name__)


def build_model(name: str, params: dict[str, Any], registry: Registry | None = None, field_path: str = "model") -> Dynamics:
    """Instantiate the registered model ``name`` with validated ``params``."""
    registry = registry or get_registry()
    return instantiate(registry.model(name), params, f"{field_path}.params", f"model {name!r}")


def load_problem_config(source: str | os.PathLike | dict | BaseModel, registry: Registry | None = None) -> TTRConfig:
    """Validate a TTR config against :class:`TTRConfig` as the plugins extend it
    (``ttr_config_schema``: the adapters add their env sections, which a TTR problem ignores)."""
    return load_config(source, (registry or get_registry()).config_schema())


def _checked_set(region: Set, grid: Grid, field: str) -> Set:
    """``region``, after testing it on one grid point: dimensions beyond the grid's are named."""
    try:
        region.contains(np.asarray(grid.lower, dtype=float)[None], grid)
    except (StateShapeError, IndexError, ValueError) as exc:
        raise ConfigError(f"{field}: {exc}; a set's dims must lie in 0..{grid.ndim - 1} for this "
                          f"{grid.ndim}-dimensional grid", field=f"{field}.dims", value=region.to_dict()) from None
    return region


def _check_finite_model(model: Dynamics, grid: Grid, name: str, samples: int = 64) -> None:
    """Refuse a model whose ``f`` or ``|f_i|`` bounds are not finite at some grid states
    (a NaN parameter, ``1e999*cos(theta)``, ``sqrt`` of a negative state...)."""
    rng = np.random.default_rng(0)
    lower, upper = np.asarray(grid.lower, dtype=float), np.asarray(grid.upper, dtype=float)
    # every grid coordinate of every axis appears in some state (a pole such as 1/(x - 1) sits on a node)
    count = min(max(grid.shape), 4096)  # every node of axes up to 4,096 points (an oversized grid is refused later)
    nodes = np.stack([np.resize(rng.permutation(lo + h * np.arange(m) if m <= count else np.linspace(lo, hi, count)), count)
                      for lo, hi, h, m in zip(grid.lower, grid.upper, grid.spacing, grid.shape, strict=True)], axis=1)
    states = np.vstack([lower, upper, (lower + upper) / 2, rng.uniform(lower, upper, (samples, grid.ndim)), nodes])
    low, high = (np.asarray(b, dtype=float) for b in model.control_bounds)
    for controls in (low, high, (low + high) / 2):
        with np.errstate(all="ignore"):
            derivative = np.asarray(model.f(states, np.broadcast_to(controls, (len(states), len(controls)))))
            bounds = np.asarray(model.partial_max_magnitudes(states))
        for what, values in (("f(s, a)", derivative), ("the bound max_a |f_i(s, a)|", bounds)):
            bad = ~np.isfinite(values).all(axis=-1)
            if bad.any():
                state = states[np.flatnonzero(bad)[0]]
                raise ProblemError(
                    f"model: {what} of model {name!r} is not finite at the state {state.round(4).tolist()} (controls "
                    f"{controls.round(4).tolist()}); check its parameters and expressions", field="model",
                    value=model.params(),
                )  # fmt: skip


def _check_reachable(ttr: Any, model: Any) -> None:
    """Refuse a TTR under which no state outside the goal reaches it: every reward would be the cap
    (for a single grid, the cap would even be 0, the goal's value)."""
    for _, part in getattr(ttr, "components", [((), ttr)]):
        values = np.asarray(part.values)
        outside_goal = values != 0.0
        if outside_goal.any() and not (np.isfinite(values) & outside_goal).any():
            raise ProblemError(
                f"model: no state outside the goal can reach it under model {type(model).__name__} "
                f"{model.params()} (every such cell is unreachable); check the model's controls and parameters, "
                "the obstacles, and the control sample (control_points_per_dim, solver.settings.control_samples)",
                field="model", value=model.params(),
            )  # fmt: skip


@dataclass(frozen=True)
class TTRProblem:
    """Everything that determines a TTR function.

    Attributes:
        model: the approximate model (possibly :class:`~ttr_core.problem.decomposed_model.Decomposed`).
        grid: the computational grid.
        goal: the target set.
        obstacles: set trajectories may not enter, or None.
        solver: registered solver name.
        settings: solver settings.
    """

    model: Dynamics | Decomposed
    grid: Grid
    goal: Set
    obstacles: Set | None = None
    solver: str = "semi_lagrangian"
    settings: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_config(cls, source: str | os.PathLike | dict | BaseModel, registry: Registry | None = None) -> TTRProblem:
        """Build from a YAML path, a dict or a validated :class:`~ttr_core.config.schema.TTRConfig`
        (env-wrapping configs such as ``examples/car_ttr.yaml`` work too)."""
        registry = registry or get_registry()
        cfg = source if isinstance(source, TTRConfig) else load_problem_config(source, registry)
        model: Any = build_model(cfg.model.name, cfg.model.params, registry)
        if cfg.model.decomposition is not None:
            subsystems = cfg.model.decomposition
            if subsystems == "default":
                if not hasattr(model, "default_subsystems"):
                    raise ConfigError(
                        f"model.decomposition: model {cfg.model.name!r} has no default decomposition; "
                        "list the subsystems' dimensions instead, e.g. [[0, 1], [2, 3]]",
                        field="model.decomposition",
                        value=subsystems,
                    )
                subsystems = model.default_subsystems
            model = Decomposed(model, tuple(tuple(s) for s in subsystems))
        solver = registry.solver(cfg.solver.name)  # fail early on an unknown solver
        try:  # and on a bad setting: `ttr check` runs every check that `ttr solve` runs
            settings = solver().settings(**cfg.solver.settings)
        except SolverError as exc:
            if isinstance(exc, ConfigError):
                raise
            raise ConfigError(f"solver.settings: {exc}", field="solver.settings", value=cfg.solver.settings) from None
        if not isinstance(model, Decomposed):  # the control sample: points ** m, bounded before a solve allocates it
            check_control_samples(model, getattr(settings, "control_samples", None))
        grid = cfg.grid.build()
        if model.state_dim != grid.ndim:
            raise ConfigError(
                f"grid: model {cfg.model.name!r} has {model.state_dim} states {model.state_names[:8]} "
                f"but the grid has {grid.ndim} dimensions",
                field="grid.shape",
                value=list(grid.shape),
            )
        goal = _checked_set(set_from_dict(cfg.goal.model_dump()), grid, "goal")
        obstacles = None
        if cfg.obstacles:
            obstacles = Union(tuple(_checked_set(set_from_dict(o.model_dump()), grid, f"obstacles.{i}")
                                    for i, o in enumerate(cfg.obstacles)))
        _check_finite_model(model.model if isinstance(model, Decomposed) else model, grid, cfg.model.name)
        return cls(model, grid, goal, obstacles, cfg.solver.name, dict(cfg.solver.settings))

    def description(self) -> dict:
        """JSON-ready description: the input of the cache key."""
        model = self.model
        return {
            "model_class": f"{type(model).__module__}.{type(model).__qualname__}",
            "model_params": model.params(),
            "grid": self.grid.to_dict(),
            "goal": self.goal.to_dict(),
            "obstacles": self.obstacles.to_dict() if self.obstacles is not None else None,
            "solver": self.solver,
            "settings": self.settings,
        }

    @property
    def key(self) -> str:
        """Content-addressed cache key."""
        return cache_key(self.description())

    def solve(self, progress: ProgressCallback | None = None, registry: Registry | None = None) -> Any:
        """Solve without the cache, after checking that the solve fits in memory (:mod:`ttr_core.solve.estimate`)."""
        size = self.size()
        solver = (registry or get_registry()).solver(self.solver)()
        logger.info("solving %s on %s (%s cells, about %.0f MB) with %s %s", type(self.model).__name__,
                    list(self.grid.shape), f"{size.cells:,}", size.bytes / 1e6, self.solver, self.settings)
        start = time.perf_counter()
        try:
            ttr = solver.solve(self.model, self.grid, self.goal, self.obstacles, progress=progress, **self.settings)
            logger.info("solved in %.2f s: %s", time.perf_counter() - start, ttr.metadata.get("solve_stats"))
            _check_reachable(ttr, self.model)
            return ttr
        except SolverError as exc:
            if isinstance(exc, ConfigError):  # already names its field (goal, obstacles, model)
                raise
            raise ConfigError(f"solver.settings: {exc}", field="solver.settings", value=self.settings) from exc

    def size(self, registry: Registry | None = None) -> SolveSize:
        """The estimated size of the solve (the solver's own estimate where it has one, :meth:`Solver.memory_bytes`);
        a :class:`ConfigError` if it exceeds the memory limit."""
        if isinstance(self.model, Decomposed):
            return check_solve_size(self.grid, self.model.subsystems)
        solver = (registry or get_registry()).solver(self.solver)()
        estimate = solver.memory_bytes(self.model, self.grid, solver.settings(**self.settings))
        return check_solve_size(self.grid, None, estimate)

    def solve_cached(
        self, cache: TTRCache | None = None, progress: ProgressCallback | None = None, **policies: Any
    ) -> tuple[Any, bool]:
        """Load from ``cache`` or solve and store. Returns ``(ttr, came_from_cache)``."""
        cache = cache or TTRCache()
        found = cache.get(self.key, **policies)
        if found is not None:
            logger.info("TTR %s loaded from the cache %s", self.key, cache.directory)
            return found, True
        ttr = self.solve(progress)
        try:
            cache.put(self.key, ttr)
        except OSError as exc:  # the solve is not lost because the cache cannot keep it
            warnings.warn(f"the solved TTR could not be cached in {cache.directory} ({type(exc).__name__}: {exc}); "
                          f"it is used without caching. Set ${CACHE_DIR_ENV} or --cache-dir to a writable folder",
                          CacheWriteWarning, stacklevel=2)
        return (ttr.with_policy(**policies) if policies and hasattr(ttr, "with_policy") else ttr), False
