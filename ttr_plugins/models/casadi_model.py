"""Dynamics declared symbolically with CasADi, in Python or as strings in a config.

From Python, hand over SX symbols and the expression::

    import casadi as ca
    s = ca.SX.sym("s", 3)            # x, y, theta
    u = ca.SX.sym("u", 1)            # omega
    f = ca.vertcat(ca.cos(s[2]), ca.sin(s[2]), u)
    model = CasadiDynamics.from_symbols(s, u, f, control_bounds=([-1], [1]))

From a config, give expression strings (parsed safely by
:mod:`ttr_plugins.models.expressions`)::

    model:
      name: casadi
      params:
        states: [x, y, theta]
        controls: [omega]
        f: ["v*cos(theta)", "v*sin(theta)", "omega"]
        constants: {v: 1.0}
        control_lower: [-1]
        control_upper: [1]

The model is *control-affine* when the Jacobian ``df/du`` does not depend on
``u``. Then it is an :class:`AffineCasadiDynamics`: drift ``f(s, 0)`` and
``G(s) = df/du`` come from CasADi, so the bang-bang optimal control and exact
Lax-Friedrichs dissipation bounds follow. Otherwise it is a
:class:`SampledCasadiDynamics`, which optimizes over a regular sample of the
control box (``control_points_per_dim`` per control), exact only up to that sample.

Example:
    >>> model = CasadiDynamics.from_expressions(
    ...     states=["x", "v"], controls=["u"], f=["v", "u"], control_lower=[-1], control_upper=[1])
    >>> type(model).__name__, model.f(np.array([[0.0, 2.0]]), np.array([[0.5]])).tolist()
    ('AffineCasadiDynamics', [[2.0, 0.5]])
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from ttr_core.errors import ConfigError
from ttr_core.problem.dynamics import (
    ControlAffineDynamics,
    Dynamics,
    SampledControlDynamics,
    check_batch,
)
from ttr_core.problem.grid import Grid
from ttr_plugins.models.expressions import parse_expression


def _bounds(values: Any, width: int, field: str) -> np.ndarray:
    array = np.asarray(values, dtype=float).reshape(-1)
    if array.shape != (width,) or not np.all(np.isfinite(array)):
        raise ConfigError(f"{field}: expected {width} finite numbers, got {values!r}", field=field, value=values)
    return array


class CasadiDynamics(Dynamics):
    """Base of the CasADi-declared models; build one with :meth:`from_symbols` or :meth:`from_expressions`.

    Attributes:
        state_names: names of the ``n`` states.
        control_names: names of the ``m`` controls.
        expression: the SX column ``f(s, u)``, shape ``(n, 1)``.
        state_bounds: optional ``(lower, upper)`` arrays of shape ``(n,)``, used by :meth:`grid`.
    """

    def __init__(
        self,
        states: ca.SX,
        controls: ca.SX,
        expression: ca.SX,
        control_bounds: tuple[np.ndarray, np.ndarray],
        state_bounds: tuple[np.ndarray, np.ndarray] | None,
        state_names: Sequence[str],
        control_names: Sequence[str],
        control_points_per_dim: int = 11,
    ) -> None:
        self.state_names = tuple(state_names)
        self.control_names = tuple(control_names)
        self.expression = expression
        self._bounds = control_bounds
        self.state_bounds = state_bounds
        self.control_points_per_dim = int(control_points_per_dim)
        if not 2 <= self.control_points_per_dim <= 1000:
            raise ConfigError(f"model.params.control_points_per_dim: {control_points_per_dim!r} must be between 2 "
                              "(the bounds) and 1000 per control", field="model.params.control_points_per_dim",
                              value=control_points_per_dim)
        self._f = ca.Function("f", [states, controls], [expression])
        self._dependence = tuple(i for i in range(states.shape[0]) if ca.depends_on(expression, states[i]))
        if isinstance(self, ControlAffineDynamics):
            drift = ca.substitute(expression, controls, ca.SX.zeros(controls.shape))
            self._drift = ca.Function("f0", [states], [drift])
            self._jacobian = ca.Function("G", [states], [ca.jacobian(expression, controls)])

    @classmethod
    def from_symbols(
        cls,
        states: ca.SX,
        controls: ca.SX,
        f: ca.SX,
        control_bounds: tuple[Sequence[float], Sequence[float]],
        state_bounds: tuple[Sequence[float], Sequence[float]] | None = None,
        state_names: Sequence[str] | None = None,
        control_names: Sequence[str] | None = None,
        control_points_per_dim: int = 11,
    ) -> CasadiDynamics:
        """Build from SX column symbols ``states`` ``(n, 1)``, ``controls`` ``(m, 1)`` and ``f`` ``(n, 1)``.

        Returns an :class:`AffineCasadiDynamics` when ``df/du`` is free of ``u``,
        else a :class:`SampledCasadiDynamics`.
        """
        for what, sym in (("states", states), ("controls", controls)):
            if not isinstance(sym, ca.SX) or not sym.is_column() or not sym.is_valid_input():
                raise ConfigError(f"{what} must be a column of SX symbols (ca.SX.sym(name, k)); got {sym!r}", field=what)
        f = ca.SX(f)
        n, m = states.numel(), controls.numel()
        if f.shape != (n, 1):
            raise ConfigError(f"f must have shape ({n}, 1) to match {n} states; got {f.shape}", field="f", value=str(f))
        free = [str(v) for v in ca.symvar(f) if not ca.depends_on(ca.vertcat(states, controls), v)]
        if free:
            raise ConfigError(f"f uses symbols {free} that are neither states nor controls", field="f", value=str(f))
        lo, hi = (_bounds(b, m, f"control_bounds[{k}]") for k, b in enumerate(control_bounds))
        if not np.all(lo <= hi):
            raise ConfigError(f"control_bounds: lower {lo.tolist()} must not exceed upper {hi.tolist()}", field="control_bounds")
        sbounds = None
        if state_bounds is not None:
            sbounds = tuple(_bounds(b, n, f"state_bounds[{k}]") for k, b in enumerate(state_bounds))
        names = tuple(state_names or [str(states[i]) for i in range(n)])
        cnames = tuple(control_names or [str(controls[j]) for j in range(m)])
        affine = not ca.depends_on(ca.jacobian(f, controls), controls)
        target = AffineCasadiDynamics if affine else SampledCasadiDynamics
        return target(states, controls, f, (lo, hi), sbounds, names, cnames, control_points_per_dim)

    @classmethod
    def from_expressions(
        cls,
        states: Sequence[str],
        controls: Sequence[str],
        f: Sequence[str],
        control_lower: Sequence[float],
        control_upper: Sequence[float],
        constants: dict[str, float] | None = None,
        state_lower: Sequence[float] | None = None,
        state_upper: Sequence[float] | None = None,
        control_points_per_dim: int = 11,
    ) -> CasadiDynamics:
        """Build from names and expression strings (the config form registered as ``casadi``)."""
        field = "model.params"
        names = list(states) + list(controls) + list(constants or {})
        for name in names:
            if not isinstance(name, str) or not name.isidentifier():
                raise ConfigError(f"{field}: symbol names must be identifiers; got {name!r}", field=field, value=name)
        if len(set(names)) != len(names):
            raise ConfigError(f"{field}: states, controls and constants must have distinct names; got {names}", field=field)
        if len(f) != len(states):
            raise ConfigError(
                f"{field}.f: give one expression per state ({len(states)}: {list(states)}); got {len(f)}",
                field=f"{field}.f",
                value=list(f),
            )
        s = ca.vertcat(*(ca.SX.sym(name) for name in states))
        u = ca.vertcat(*(ca.SX.sym(name) for name in controls))
        symbols: dict[str, Any] = {name: s[i] for i, name in enumerate(states)}
        symbols.update({name: u[j] for j, name in enumerate(controls)})
        symbols.update({k: float(v) for k, v in (constants or {}).items()})
        expr = ca.vertcat(*(parse_expression(text, symbols, f"{field}.f[{i}]") for i, text in enumerate(f)))
        bounds = None if state_lower is None else (state_lower, state_upper)
        model = cls.from_symbols(s, u, expr, (control_lower, control_upper), bounds, states, controls, control_points_per_dim)
        model.source = {"f": list(f), "constants": dict(constants or {})}
        return model

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self._bounds

    def f(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        states = check_batch(states, self.state_dim, "states")
        controls = check_batch(controls, self.control_dim, "controls")
        if states.shape[0] != controls.shape[0]:
            raise ConfigError(f"states ({states.shape[0]}) and controls ({controls.shape[0]}) must have as many rows")
        return np.asarray(self._f(states.T, controls.T)).T.reshape(states.shape[0], self.state_dim)

    def state_dependence(self) -> tuple[int, ...]:
        """The states that appear in the expression (exact, from the symbolic graph)."""
        return self._dependence

    def params(self) -> dict:
        """Names, printed expressions and bounds: everything that keys the cache."""
        return {
            "states": list(self.state_names),
            "controls": list(self.control_names),
            "f": [str(self.expression[i]) for i in range(self.state_dim)],
            "control_bounds": [b.tolist() for b in self._bounds],
            "control_points_per_dim": self.control_points_per_dim,
        }

    def grid(self, shape: Sequence[int], periodic: Sequence[int] = ()) -> Grid:
        """A grid spanning the declared ``state_bounds``."""
        if self.state_bounds is None:
            raise ConfigError("this model declares no state bounds; pass state_bounds or build the Grid yourself")
        return Grid(tuple(self.state_bounds[0]), tuple(self.state_bounds[1]), tuple(shape), tuple(periodic))

    def __repr__(self) -> str:
        return f"{type(self).__name__}(states={self.state_names}, controls={self.control_names}, f={self.params()['f']})"


class AffineCasadiDynamics(CasadiDynamics, ControlAffineDynamics):
    """A CasADi model with ``f = f0(s) + G(s) u``; drift and ``G`` evaluated by CasADi."""

    def drift(self, states: np.ndarray) -> np.ndarray:
        return np.asarray(self._drift(states.T)).T.reshape(states.shape[0], self.state_dim)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        n, m, count = self.state_dim, self.control_dim, states.shape[0]
        # The implicit map concatenates the (n, m) Jacobians horizontally: (n, count * m).
        return np.asarray(self._jacobian(states.T)).reshape(n, count, m).transpose(1, 0, 2)



class SampledCasadiDynamics(CasadiDynamics, SampledControlDynamics):
    """A CasADi model that is not control-affine: optimized over a control sample."""
