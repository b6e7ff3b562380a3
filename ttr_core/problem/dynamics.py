"""The approximate-model interface: ds/dt = f(s, a), Eq. (approx_dyn) of the paper.

A model is a frozen dataclass, so it hashes by value and its parameters key the
cache. Three levels of convenience:

* :class:`Dynamics`: implement ``f``, ``optimal_control`` and
  ``partial_max_magnitudes`` yourself.
* :class:`ControlAffineDynamics`: ``f = f0(s) + G(s) a`` with box controls;
  write only ``drift`` and ``control_jacobian``.
* :class:`SampledControlDynamics`: any ``f``; the optimal control and the
  dissipation bounds come from a dense sample of the control box.

Sign convention: the TTR Hamiltonian of Eq. (HJPDE) is
``H(s, p) = max_a {-p . f(s, a)} - 1``, so the optimal control for costate ``p``
is the one that *minimizes* ``p . f(s, a)``.
"""

from __future__ import annotations

import dataclasses
import itertools
from abc import ABC, abstractmethod

import numpy as np

from ttr_core.errors import ConfigError, SolverError, StateShapeError


def check_batch(array: np.ndarray, width: int, what: str) -> np.ndarray:
    """Return ``array`` as float64 of shape ``(N, width)`` or raise :class:`StateShapeError`."""
    array = np.asarray(array, dtype=float)
    if array.ndim != 2 or array.shape[1] != width:
        raise StateShapeError(f"{what} must have shape (N, {width}); got shape {array.shape}")
    return array


def sampled_derivatives(model: Dynamics, states: np.ndarray, samples: np.ndarray) -> np.ndarray:
    """``f(s, a_k)`` for every state and every control sample: shape ``(N, K, n)``.

    Args:
        model: any model.
        states: shape ``(N, n)``.
        samples: controls, shape ``(K, m)``.
    """
    n, k = states.shape[0], samples.shape[0]
    derivs = model.f(np.repeat(states, k, axis=0), np.tile(samples, (n, 1)))
    return derivs.reshape(n, k, model.state_dim)


def checked_state_dependence(model: Dynamics) -> tuple[int, ...] | None:
    """``model.state_dependence()``, checked: None, or distinct state indices in ``0..n-1``.

    Raises:
        SolverError: naming the model and the value it returned.
    """
    value = model.state_dependence()
    if value is None:
        return None
    n = model.state_dim
    try:
        dims = tuple(int(d) for d in value)
        valid = all(float(d) == float(v) for d, v in zip(dims, value, strict=True))
    except (TypeError, ValueError):
        dims, valid = (), False
    if not valid or len(set(dims)) != len(dims) or not all(0 <= d < n for d in dims):
        raise SolverError(
            f"{type(model).__name__}.state_dependence() returned {value!r}; return None (unknown) or the "
            f"distinct indices in 0..{n - 1} of the states that f reads, e.g. (2,) for theta of (x, y, theta)"
        )
    return tuple(sorted(dims))


class Dynamics(ABC):
    """Base class of approximate system models.

    Subclasses are frozen dataclasses and set these attributes:

    Attributes:
        state_names: names of the ``n`` state components, e.g. ``("x", "y", "theta")``.
        control_names: names of the ``m`` controls.
    """

    state_names: tuple[str, ...]
    control_names: tuple[str, ...]

    @property
    def state_dim(self) -> int:
        """Number of states ``n``."""
        return len(self.state_names)

    @property
    def control_dim(self) -> int:
        """Number of controls ``m``."""
        return len(self.control_names)

    @property
    @abstractmethod
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of the control box, each of shape ``(m,)``."""

    @abstractmethod
    def f(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """Time derivative of the state.

        Args:
            states: shape ``(N, n)``.
            controls: shape ``(N, m)``.

        Returns:
            ds/dt, shape ``(N, n)``.
        """

    @abstractmethod
    def optimal_control(self, states: np.ndarray, costates: np.ndarray) -> np.ndarray:
        """Control that minimizes ``p . f(s, a)`` over the control box.

        Args:
            states: shape ``(N, n)``.
            costates: the gradient ``p`` of the TTR function, shape ``(N, n)``.

        Returns:
            shape ``(N, m)``.
        """

    @abstractmethod
    def partial_max_magnitudes(self, states: np.ndarray) -> np.ndarray:
        """Bound ``max_a |f_i(s, a)|`` per state component: the Lax-Friedrichs
        dissipation coefficients ``alpha_i(s)``.

        Args:
            states: shape ``(N, n)``.

        Returns:
            shape ``(N, n)``, non-negative.
        """

    def state_dependence(self) -> tuple[int, ...] | None:
        """The state dimensions that ``f`` depends on, or None when unknown (the default).

        Solvers may share work along the other dimensions (the semi-Lagrangian
        solver computes one stencil per point of the dependent dimensions, see
        :doc:`solvers`). Declare it only when it is exact; listing a dimension
        that ``f`` ignores is safe, leaving out one it uses is not.

        Example:
            >>> from ttr_plugins.models.dubins import DubinsCar
            >>> DubinsCar().state_dependence()  # only theta: the car moves the same way everywhere
            (2,)
        """
        return None

    def hamiltonian(self, states: np.ndarray, costates: np.ndarray) -> np.ndarray:
        """``H(s, p) = max_a {-p . f(s, a)} - 1`` of Eq. (HJPDE); shape ``(N,)``."""
        states = check_batch(states, self.state_dim, "states")
        costates = check_batch(costates, self.state_dim, "costates")
        controls = self.optimal_control(states, costates)
        return -np.einsum("ni,ni->n", costates, self.f(states, controls)) - 1.0

    def control_samples(self, points_per_dim: int = 11) -> np.ndarray:
        """A regular sample of the control box including its corners, shape ``(K, m)``."""
        lo, hi = (np.asarray(b, dtype=float) for b in self.control_bounds)
        axes = [np.linspace(a, b, points_per_dim) for a, b in zip(lo, hi, strict=True)]
        return np.array(list(itertools.product(*axes)), dtype=float).reshape(-1, len(lo))

    def params(self) -> dict:
        """The model's parameters as a JSON-ready dict (the dataclass fields)."""
        if dataclasses.is_dataclass(self):
            return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        return {}


class ControlAffineDynamics(Dynamics):
    """``f(s, a) = f0(s) + G(s) a`` with ``a`` in a box (or a Euclidean ball).

    Subclasses write :meth:`drift` and :meth:`control_jacobian` and set
    :attr:`control_bounds`; the bang-bang optimal control and the exact
    dissipation bounds follow. Set ``control_set = "ball"`` for controls in the
    Euclidean ball of centre ``(lo + hi) / 2`` and radius ``(hi - lo) / 2``
    (every bound pair must then have the same width), as in isotropic motion.

    Attributes:
        control_set: ``"box"`` (default) or ``"ball"``.

    Example:
        >>> from ttr_plugins.models.dubins import DubinsCar
        >>> car = DubinsCar(speed=1.0, max_turn_rate=1.0)
        >>> car.optimal_control(np.zeros((1, 3)), np.array([[0.0, 0.0, 2.0]])).tolist()
        [[-1.0]]
    """

    control_set: str = "box"

    def _centre_radius(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = (np.asarray(b, dtype=float) for b in self.control_bounds)
        return (hi + lo) / 2, (hi - lo) / 2

    @abstractmethod
    def drift(self, states: np.ndarray) -> np.ndarray:
        """Open-loop drift ``f0(s)``: states ``(N, n)`` to ``(N, n)``."""

    @abstractmethod
    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        """Control matrix ``G(s)``: states ``(N, n)`` to ``(N, n, m)``."""

    def f(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        controls = check_batch(controls, self.control_dim, "controls")
        return self.drift(states) + np.einsum("nij,nj->ni", self.control_jacobian(states), controls)

    def optimal_control(self, states: np.ndarray, costates: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        costates = check_batch(costates, self.state_dim, "costates")
        centre, radius = self._centre_radius()
        switching = np.einsum("ni,nij->nj", costates, self.control_jacobian(states))
        if self.control_set == "ball":  # a* = c - r G^T p / |G^T p|
            norm = np.linalg.norm(switching, axis=1, keepdims=True)
            return centre - radius[0] * switching / np.where(norm > 0, norm, 1.0)
        # p.G a is minimized at the lower bound where p.G > 0 (bang-bang).
        return np.where(switching > 0, centre - radius, centre + radius)

    def partial_max_magnitudes(self, states: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        centre, radius = self._centre_radius()
        jac = self.control_jacobian(states)
        base = np.abs(self.drift(states) + jac @ centre)
        if self.control_set == "ball":  # max over the ball: |f0_i + G_i c| + r |G_i|_2
            return base + radius[0] * np.linalg.norm(jac, axis=2)
        # max over the box of |f0_i + G_i a| = |f0_i + G_i c| + |G_i| r  (exact).
        return base + np.abs(jac) @ radius


class SampledControlDynamics(Dynamics):
    """A model that is not control-affine: optimize over a dense control sample.

    Subclasses write :meth:`f` and :attr:`control_bounds`. The optimal control is
    the best of :meth:`control_samples`, so it is exact only up to the sample.

    Attributes:
        control_points_per_dim: sample density used by :meth:`control_samples`.
    """

    control_points_per_dim: int = 11

    def _all_controls(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        samples = self.control_samples(self.control_points_per_dim)
        return samples, sampled_derivatives(self, states, samples)

    def optimal_control(self, states: np.ndarray, costates: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        costates = check_batch(costates, self.state_dim, "costates")
        samples, derivs = self._all_controls(states)
        return samples[np.argmin(np.einsum("nki,ni->nk", derivs, costates), axis=1)]

    def partial_max_magnitudes(self, states: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        return np.abs(self._all_controls(states)[1]).max(axis=1)


MAX_CONTROL_SAMPLES = 1_000_000
"""The most control samples a solve may use (``points ** m``): beyond it the sample alone would not fit."""


BALL_SAMPLE_POINTS = 7**4
"""The most grid points of a ball control set's default sample (:func:`control_points`), which the
solvers map onto the sphere: 11 per dimension up to 3 controls, 7 for 4, 3 for 5 to 7. From 8
controls on even 3 per dimension exceed it, and the model's own points apply (which
:func:`check_control_samples` refuses beyond :data:`MAX_CONTROL_SAMPLES`, naming the setting)."""


def control_points(model: Dynamics, points: int | None) -> int:
    """Points per control dimension: the solver's ``control_samples`` if set, else the model's own.

    The one knob of docs/solvers.md: a model that is not control-affine samples its controls
    with its ``control_points_per_dim`` (default 11), and every solver uses that unless its
    ``control_samples`` setting overrides it. A box-constrained control-affine model needs
    only the box's corners and centre (3), where the minimum of a linear function lies. A
    ball-constrained one needs only the sphere, sampled by the grid's points mapped onto it:
    the model's points per dimension, but at most :data:`BALL_SAMPLE_POINTS` points in all, and
    an odd number (so that the axes' own directions are in the sample). ``benchmarks/ball_controls.py``
    measured 11^4 points (13,857 directions, each a landing stencil per cell and sweep) against 7^4.
    """
    if points is not None:
        return int(points)
    if isinstance(model, ControlAffineDynamics):
        if model.control_set == "box":
            return 3
        own = within = int(getattr(model, "control_points_per_dim", 11))
        while within > 3 and (within**model.control_dim > BALL_SAMPLE_POINTS or within % 2 == 0):
            within -= 1
        return within if within**model.control_dim <= BALL_SAMPLE_POINTS or within == own else own
    return int(getattr(model, "control_points_per_dim", 11))


def check_control_samples(model: Dynamics, points: int | None, field: str = "solver.settings.control_samples") -> int:
    """The number of control samples of ``model`` at ``points`` per dimension (:func:`control_points`).

    Raises:
        ConfigError: fewer than 2 points per dimension, or more than :data:`MAX_CONTROL_SAMPLES` samples.
    """
    per_dim = control_points(model, points)
    if per_dim < 2:
        raise ConfigError(f"{field}: {per_dim} control points per dimension; at least 2 (the bounds) are needed",
                          field=field, value=per_dim)
    count = per_dim ** model.control_dim
    if count > MAX_CONTROL_SAMPLES:
        raise ConfigError(f"{field}: {per_dim} points per control dimension make {per_dim}**{model.control_dim} = "
                          f"{count:.3g} control samples, over {MAX_CONTROL_SAMPLES:,}; use fewer points per dimension "
                          "or a decomposition", field=field, value=per_dim)
    return count
