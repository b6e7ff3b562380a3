"""System decomposition, the model: closed low-dimensional subsystems of a model.

A :class:`Decomposed` model lists subsystems by their state dimensions,
possibly overlapping (the planar quadrotor uses (x, v_x, psi, omega) and
(z, v_z, psi, omega)). Each subsystem must be *closed*: the derivatives of its
dimensions depend only on those dimensions and the controls. Each subsystem is
solved on the grid restricted to its dimensions with the goal projected onto
them; the results combine by ``max`` into a
:class:`~ttr_core.artifact.decomposed_ttr.DecomposedTTRFunction`, a lower bound on the full
TTR (:mod:`ttr_core.solve.decomposed_solve` does the solving). An obstacle joins a
subsystem only if every dimension it constrains is one of the subsystem's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ttr_core.errors import SolverError
from ttr_core.problem.dynamics import (
    ControlAffineDynamics,
    Dynamics,
    SampledControlDynamics,
    check_batch,
)
from ttr_core.problem.sets import Set


def set_dims(s: Set) -> set[int]:
    """The state dimensions a set constrains."""
    if hasattr(s, "dims"):
        return set(s.dims)
    if hasattr(s, "sets"):
        return set().union(*(set_dims(c) for c in s.sets))
    if hasattr(s, "set"):
        return set_dims(s.set)
    raise SolverError(f"cannot tell which dimensions {s!r} constrains")


@dataclass(frozen=True)
class Decomposed:
    """A model split into subsystems, combined by ``max``.

    Args:
        model: the full model.
        subsystems: state dimensions of each subsystem, e.g. ``((0, 1, 4, 5), (2, 3, 4, 5))``.
        combine: only ``"max"`` (the paper's rule) is supported.
    """

    model: Dynamics
    subsystems: tuple[tuple[int, ...], ...]
    combine: str = "max"

    def __post_init__(self) -> None:
        object.__setattr__(self, "subsystems", tuple(tuple(int(d) for d in s) for s in self.subsystems))
        if self.combine != "max":
            raise SolverError(f"combine must be 'max' (a lower bound on the full TTR); got {self.combine!r}")
        n = self.model.state_dim
        for dims in self.subsystems:
            if not dims or len(set(dims)) != len(dims) or not all(0 <= d < n for d in dims):
                raise SolverError(f"subsystem {dims} must list distinct state dimensions in 0..{n - 1}")

    @property
    def state_dim(self) -> int:
        """Dimension of the full state."""
        return self.model.state_dim

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the full state."""
        return self.model.state_names

    def params(self) -> dict:
        """Parameters of the model and the split, for cache keys."""
        return {"model": self.model.params(), "model_class": type(self.model).__qualname__, "subsystems": self.subsystems}

    def subsystem_model(self, k: int) -> Dynamics:
        """The model of subsystem ``k``, restricted to its dimensions."""
        cls = ProjectedAffineDynamics if isinstance(self.model, ControlAffineDynamics) else ProjectedDynamics
        return cls(self.model, self.subsystems[k])


class _Projection:
    """Embed subsystem states into full states (other dimensions at a fill point)."""

    model: Dynamics
    dims: tuple[int, ...]

    def _setup(self, model: Dynamics, dims: tuple[int, ...], fill: np.ndarray | None) -> None:
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "dims", tuple(dims))
        object.__setattr__(self, "state_names", tuple(model.state_names[d] for d in dims))
        object.__setattr__(self, "control_names", model.control_names)
        object.__setattr__(self, "control_set", getattr(model, "control_set", "box"))
        object.__setattr__(self, "_fill", np.zeros(model.state_dim) if fill is None else np.asarray(fill, float))
        self._check_closed()

    def _embed(self, states: np.ndarray) -> np.ndarray:
        states = check_batch(states, len(self.dims), "subsystem states")
        full = np.tile(self._fill, (states.shape[0], 1))
        full[:, list(self.dims)] = states
        return full

    def _check_closed(self, samples: int = 64) -> None:
        rng = np.random.default_rng(0)
        n, m = self.model.state_dim, self.model.control_dim
        lo, hi = (np.asarray(b, float) for b in self.model.control_bounds)
        states = rng.normal(size=(samples, n))
        controls = lo + (hi - lo) * rng.random((samples, m))
        other = [d for d in range(n) if d not in self.dims]
        moved = states.copy()
        moved[:, other] += rng.normal(size=(samples, len(other))) * 3
        a = self.model.f(states, controls)[:, list(self.dims)]
        b = self.model.f(moved, controls)[:, list(self.dims)]
        if not np.allclose(a, b, rtol=1e-9, atol=1e-9):
            names = [self.model.state_names[d] for d in self.dims]
            raise SolverError(
                f"subsystem {names} (dims {self.dims}) is not closed: its derivatives depend on "
                f"states outside it. Add the missing dimensions to the subsystem."
            )

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.model.control_bounds

    def state_dependence(self) -> tuple[int, ...] | None:
        """The subsystem's dimensions that the full model depends on (a safe superset)."""
        full = self.model.state_dependence()
        return None if full is None else tuple(i for i, d in enumerate(self.dims) if d in full)

    def params(self) -> dict:
        return {"model": self.model.params(), "dims": self.dims}


class ProjectedAffineDynamics(_Projection, ControlAffineDynamics):
    """A closed subsystem of a control-affine model (itself control-affine)."""

    def __init__(self, model: ControlAffineDynamics, dims: tuple[int, ...], fill: np.ndarray | None = None) -> None:
        self._setup(model, dims, fill)

    def drift(self, states: np.ndarray) -> np.ndarray:
        return self.model.drift(self._embed(states))[:, list(self.dims)]

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        return self.model.control_jacobian(self._embed(states))[:, list(self.dims), :]


class ProjectedDynamics(_Projection, SampledControlDynamics):
    """A closed subsystem of a general model."""

    def __init__(self, model: Dynamics, dims: tuple[int, ...], fill: np.ndarray | None = None) -> None:
        self._setup(model, dims, fill)
        object.__setattr__(self, "control_points_per_dim", getattr(model, "control_points_per_dim", 11))

    def f(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        return self.model.f(self._embed(states), controls)[:, list(self.dims)]

    def optimal_control(self, states: np.ndarray, costates: np.ndarray) -> np.ndarray:
        full_p = np.zeros((costates.shape[0], self.model.state_dim))
        full_p[:, list(self.dims)] = costates
        return self.model.optimal_control(self._embed(states), full_p)

    def partial_max_magnitudes(self, states: np.ndarray) -> np.ndarray:
        return self.model.partial_max_magnitudes(self._embed(states))[:, list(self.dims)]
