"""Fit a model's parameters to transitions observed in an env: the engine of ``ttr fit``.

The TTR is only as good a guide as the model ``ds/dt = f(s, a; theta)`` of Eq. (approx_dyn)
is a description of the env. Its parameters ``theta`` come in two kinds, told apart by
trying them (:func:`classify`):

* **dynamics** parameters change ``f`` at fixed controls (MountainCar's ``power``, the
  pendulum's ``g``, the Dubins car's ``speed``). They are fitted by robust least squares of
  the finite-difference derivative ``(s' - s) / dt`` against ``f(s, a; theta)``, with the
  controls ``a`` either the env's actions (when they are the model's controls) or, for a
  control-affine model ``f = f0(s) + G(s) a``, the controls that explain each step best,
  ``a* = G(s)^+ (ds/dt - f0(s))``, so that only what no control can explain counts.
* **bound** parameters change the control set (speed and turn-rate limits, thrust bounds,
  a CasADi model's ``control_lower`` / ``control_upper``). The inferred controls ``a*``
  show what the env actually did; the bounds are fitted to their ``quantile`` and
  ``1 - quantile`` quantiles (the radius quantile for a ball of controls).

Example:
    >>> rng = np.random.default_rng(0)
    >>> s = rng.uniform(-1, 1, (500, 2)); a = rng.choice([-1.0, 1.0], (500, 1))   # bang-bang actions
    >>> s2 = s + 0.1 * np.stack([s[:, 1], 0.5 * a[:, 0]], 1)          # x' = v, v' = 0.5 a
    >>> fit = fit_model("double_integrator", {"max_accel": 2.0}, Transitions(s, s2, dt=0.1, actions=a))
    >>> fit.parameters[0].kind, round(fit.params["max_accel"], 3), fit.at
    ('bound', 0.5, 'start')
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from ttr_core.errors import ConfigError
from ttr_core.fit.model_params import Kind, classify, get_value, numeric_parameters, with_values
from ttr_core.fit.transitions import Transitions, inliers, robust_sigma, score
from ttr_core.pipeline import build_model
from ttr_core.problem.dynamics import ControlAffineDynamics, Dynamics


@dataclasses.dataclass(frozen=True)
class ParameterFit:
    """One fitted parameter: its path in ``model.params`` (``max_speed``, ``constants.power``,
    ``control_upper[0]``), its kind, the config's value and the fitted one (``stderr``: the
    least-squares standard error of a dynamics parameter, None for a bound)."""

    name: str
    kind: Kind
    initial: float
    value: float
    stderr: float | None = None


@dataclasses.dataclass(frozen=True)
class ModelFit:
    """The result of :func:`fit_model`.

    Attributes:
        model: the registered model name.
        params: the fitted ``model.params``, ready for a config.
        parameters: one :class:`ParameterFit` per fitted parameter.
        state_names: the model's state names ``(n,)``.
        residual_rms: RMS of ``ds/dt - f(s, a)`` per state ``(n,)`` after the fit, state units per time.
        inlier_rms: the same RMS over the explained steps alone ``(n,)``.
        explained: share of the variance of ``ds/dt`` that ``f`` explains, per state ``(n,)``.
        controls: ``"action"`` or ``"inferred"``: where the controls of the dynamics fit came from.
        at: ``"start"`` or ``"midpoint"``: where ``f`` was evaluated.
        outside: share of the explained steps whose inferred controls lie outside the fitted control set.
        samples: the number of transitions used.
        explained_share: share of the steps the fitted model explains (:func:`inliers`); the
            bounds are fitted on these alone.
        skipped: parameters left as they are, with why.
    """

    model: str
    params: dict
    parameters: tuple[ParameterFit, ...]
    state_names: tuple[str, ...]
    residual_rms: np.ndarray
    inlier_rms: np.ndarray
    explained: np.ndarray
    controls: str
    at: str
    outside: float | None
    samples: int
    explained_share: float
    skipped: tuple[str, ...] = ()


def inferred_controls(model: Dynamics, points: np.ndarray, derivatives: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For ``f = f0(s) + G(s) a``: the least-squares controls ``a* = G^+ (ds/dt - f0)`` ``(T, m)``
    and what no control explains, ``ds/dt - f(s, a*)`` ``(T, n)``."""
    if not isinstance(model, ControlAffineDynamics):
        raise ConfigError(f"ttr fit: model {type(model).__name__} is not control-affine, so the controls of each "
                          "step cannot be inferred from the states; use the env's actions (--controls action), "
                          "whose shape must then be the model's controls", field="controls", value="inferred")
    gain = model.control_jacobian(points)  # (T, n, m)
    rest = derivatives - model.drift(points)
    controls = np.einsum("tmn,tn->tm", np.linalg.pinv(gain), rest)
    return controls, rest - np.einsum("tnm,tm->tn", gain, controls)


# -- the fit ----------------------------------------------------------------------------
def _residuals(name: str, params: dict, data: Transitions, at: str, use_actions: bool) -> np.ndarray:
    """``ds/dt - f(s, a; params)`` ``(T, n)``: at the env's actions, or at the inferred controls."""
    model = build_model(name, params)
    points, derivatives = data.points(at), data.derivatives()
    if use_actions:
        return derivatives - model.f(points, data.actions)
    return inferred_controls(model, points, derivatives)[1]


def _is_ball(model: Dynamics) -> bool:
    """Controls in a Euclidean ball (``ControlAffineDynamics.control_set``), not a box."""
    return getattr(model, "control_set", "box") == "ball"


def _sign_bounds(x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each parameter keeps its sign (speeds, gains, bounds): ``[0, inf)`` from a value >= 0, else ``(-inf, 0]``."""
    return np.where(x0 >= 0, 0.0, -np.inf), np.where(x0 >= 0, np.inf, 0.0)


def _fit_dynamics(name: str, params: dict, paths: list[str], data: Transitions, at: str, use_actions: bool,
                  weights: np.ndarray) -> tuple[dict, list[float | None], float]:
    """Robust (soft-L1) least squares of the weighted residuals over the dynamics parameters."""
    from scipy.optimize import least_squares

    x0 = np.array([get_value(params, p) for p in paths])
    lower, upper = _sign_bounds(x0)

    def residual(x: np.ndarray) -> np.ndarray:
        try:
            return (_residuals(name, with_values(params, paths, x), data, at, use_actions) * weights).ravel()
        except ConfigError:  # a trial value the model refuses: far from any fit
            return np.full(data.states.size, 1e3)

    # pass 1 brings a wrong start close; pass 2 (Cauchy, at the scale of the typical residual) then all
    # but ignores the steps no parameter value explains (an env's speed clip, a bump into a wall)
    start = np.where(x0 == 0, 1e-3, x0)
    first = least_squares(residual, start, bounds=(lower, upper), loss="soft_l1", f_scale=1.0, x_scale=np.abs(start))
    sigma = robust_sigma(first.fun)
    result = least_squares(residual, first.x, bounds=(lower, upper), loss="cauchy", f_scale=2.0 * sigma,
                           x_scale=np.abs(start))
    try:
        covariance = np.linalg.inv(result.jac.T @ result.jac) * robust_sigma(result.fun) ** 2
        stderr = [float(math.sqrt(max(c, 0.0))) for c in np.diag(covariance)]
    except np.linalg.LinAlgError:
        stderr = [None] * len(paths)
    return with_values(params, paths, result.x), stderr, score(result.fun.reshape(data.states.shape))


def _fit_bounds(name: str, params: dict, paths: list[str], controls: np.ndarray, quantile: float) -> dict:
    """Least squares of the control bounds ``(m,)`` against the inferred controls' quantiles."""
    from scipy.optimize import least_squares

    model = build_model(name, params)
    if _is_ball(model):
        lo, hi = (np.asarray(b, dtype=float) for b in model.control_bounds)
        radius = float(np.quantile(np.linalg.norm(controls - (lo + hi) / 2, axis=1), 1 - quantile))
        target_lo, target_hi = (lo + hi) / 2 - radius, (lo + hi) / 2 + radius
    else:
        target_lo, target_hi = np.quantile(controls, quantile, axis=0), np.quantile(controls, 1 - quantile, axis=0)
    x0 = np.array([get_value(params, p) for p in paths])

    def residual(x: np.ndarray) -> np.ndarray:
        try:
            lo, hi = build_model(name, with_values(params, paths, x)).control_bounds
        except ConfigError:
            return np.full(2 * len(target_lo), 1e3)
        return np.concatenate([np.asarray(lo) - target_lo, np.asarray(hi) - target_hi])

    start = np.where(x0 == 0, 1e-3, x0)
    return with_values(params, paths, least_squares(residual, start, bounds=_sign_bounds(x0)).x)


def fit_model(name: str, params: dict, data: Transitions, names: Sequence[str] | None = None,
              controls: str = "auto", at: str = "auto", quantile: float = 0.01) -> ModelFit:
    """Fit the parameters of the registered model ``name`` to observed transitions.

    Args:
        name: the registered model name (``model.name`` of a config).
        params: the config's ``model.params`` (the starting values).
        data: the transitions, in the model's state coordinates.
        names: the parameter paths to fit; None fits every number that changes ``f`` or the
            control bounds.
        controls: ``"action"`` (the env's actions are the model's controls), ``"inferred"``
            (the controls that explain each step best, for control-affine models) or
            ``"auto"``: the actions where ``data`` has them in the controls' shape and a
            dynamics parameter (or a model that is not control-affine) needs them.
        at: ``"start"``, ``"midpoint"`` or ``"auto"``: whichever leaves the smaller residual.
        quantile: the fitted control bounds are the inferred controls' ``quantile`` and
            ``1 - quantile`` quantiles.

    Raises:
        ConfigError: an unknown parameter path, a bad option, or controls that cannot be had.
    """
    if controls not in ("auto", "action", "inferred") or at not in ("auto", "start", "midpoint"):
        raise ConfigError(f"ttr fit: controls={controls!r} / at={at!r}; use controls auto|action|inferred and "
                          "at auto|start|midpoint", field="controls", value=controls)
    if not 0 <= quantile < 0.5:
        raise ConfigError(f"ttr fit: quantile={quantile!r} must be in [0, 0.5)", field="quantile", value=quantile)
    full, candidates = numeric_parameters(name, params)
    unknown = [p for p in names or () if p not in candidates]
    if unknown:
        raise ConfigError(f"ttr fit: model {name!r} has no numeric parameter {unknown[0]!r}; its parameters are "
                          f"{candidates}", field="params", value=unknown[0])
    model = build_model(name, full)
    sample = data.states[np.linspace(0, len(data.states) - 1, min(len(data.states), 32)).astype(int)]
    kinds = {p: classify(name, full, p, sample) for p in (names or candidates)}
    dynamics = [p for p, k in kinds.items() if k == "dynamics"]
    bounds = [p for p, k in kinds.items() if k == "bound"]
    # auto: the env's actions where a dynamics parameter needs them and they have the controls' shape
    # (a fit of bounds alone reads what the env did, a lagging robot's actual speed, not its command)
    affine = isinstance(model, ControlAffineDynamics)
    use_actions = controls == "action" or (
        controls == "auto" and data.actions is not None and (bool(dynamics) or not affine)
        and data.actions.shape[1:] == (model.control_dim,))
    if use_actions and (data.actions is None or data.actions.shape != (len(data.states), model.control_dim)):
        shape = None if data.actions is None else data.actions.shape[1:]
        raise ConfigError(f"ttr fit: controls=action needs the env's actions to be the model's {model.control_dim} "
                          f"controls {list(model.control_names)}; the actions have shape {shape}. Use "
                          "--controls inferred", field="controls", value=controls)
    skipped = tuple(f"{p}: changes neither f nor the control bounds" for p, k in kinds.items() if k is None)
    spread = data.derivatives().std(axis=0)
    weights = 1.0 / np.where(spread > 1e-12, spread, 1.0)  # each state counts alike
    best = None
    for where in (("start", "midpoint") if at == "auto" else (at,)):
        fitted, stderr, cost = full, [None] * len(dynamics), 0.0
        if dynamics:
            fitted, stderr, cost = _fit_dynamics(name, full, dynamics, data, where, use_actions, weights)
        else:
            cost = score(_residuals(name, full, data, where, use_actions) * weights)
        if best is None or cost < best[3]:
            best = (where, fitted, stderr, cost)
    where, fitted, stderr, _ = best
    explained_steps = inliers(_residuals(name, fitted, data, where, use_actions), weights)
    inferred = None
    if bounds or isinstance(model, ControlAffineDynamics):
        try:
            inferred = inferred_controls(build_model(name, fitted), data.points(where), data.derivatives())[0]
        except ConfigError:
            if bounds:
                raise
    if bounds:  # the bounds from the steps the model explains, not from an env's clip or a bump
        fitted = _fit_bounds(name, fitted, bounds, inferred[explained_steps], quantile)
    outside = None
    if inferred is not None:
        final = build_model(name, fitted)
        lo, hi = (np.asarray(b, dtype=float) for b in final.control_bounds)
        slack = 1e-6 + 1e-3 * (hi - lo)
        if _is_ball(final):
            out = np.linalg.norm(inferred - (lo + hi) / 2, axis=1) > (hi - lo)[0] / 2 + slack[0]
        else:
            out = ((inferred < lo - slack) | (inferred > hi + slack)).any(axis=1)
        outside = float(out[explained_steps].mean())
    residual = _residuals(name, fitted, data, where, use_actions)
    derivatives = data.derivatives()
    total = ((derivatives - derivatives.mean(axis=0)) ** 2).sum(axis=0)
    explained = 1.0 - (residual**2).sum(axis=0) / np.where(total > 0, total, np.nan)
    errors = dict(zip(dynamics, stderr, strict=True))
    parameters = tuple(ParameterFit(p, kinds[p], get_value(full, p), get_value(fitted, p), errors.get(p))
                       for p in dynamics + bounds)
    return ModelFit(name, fitted, parameters, tuple(model.state_names), np.sqrt((residual**2).mean(axis=0)),
                    np.sqrt((residual[explained_steps] ** 2).mean(axis=0)), explained, "action" if use_actions else "inferred", where, outside, len(data.states),
                    float(explained_steps.mean()), skipped)
