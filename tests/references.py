"""Closed-form TTR references used by the solver tests and benchmarks."""

from __future__ import annotations

import numpy as np


def isotropic_ttr(states: np.ndarray, center: np.ndarray, radius: float, speed: float = 1.0) -> np.ndarray:
    """Time for ``ds/dt = u, |u| <= speed`` to reach the ball ``|s - center| <= radius``."""
    return np.maximum(np.linalg.norm(states - center, axis=1) - radius, 0.0) / speed


def double_integrator_ttr(states: np.ndarray) -> np.ndarray:
    """Minimum time of ``x'' = u, |u| <= 1`` to the origin (bang-bang with one switch)."""
    x, v = states[:, 0], states[:, 1]
    switch = x + 0.5 * v * np.abs(v)
    above = v + 2.0 * np.sqrt(np.maximum(x + 0.5 * v**2, 0.0))
    below = -v + 2.0 * np.sqrt(np.maximum(-x + 0.5 * v**2, 0.0))
    return np.where(switch > 0, above, np.where(switch < 0, below, np.abs(v)))


def dubins_disk_ttr(states: np.ndarray, radius: float, speed: float = 1.0, max_turn_rate: float = 1.0) -> np.ndarray:
    """Exact time for a Dubins car to reach the disk ``x^2 + y^2 <= radius^2`` (free heading).

    Valid where the origin lies outside both turning circles by more than ``radius``
    (e.g. states more than ``2 rho + radius`` from the origin): the optimal path is
    then a turn (left or right) until the heading points at the origin, followed by
    a straight segment that stops on the disk. For a turning circle of centre ``c``
    and radius ``rho``, the straight segment leaves the circle tangentially, has
    length ``L = sqrt(|c|^2 - rho^2)``, and points at the origin when the heading is
    ``psi = beta +- atan2(rho, L)``, where ``beta`` is the direction from ``c`` to
    the origin (``+`` for a left turn, ``-`` for a right turn). The arc spans
    ``(psi - theta) mod 2 pi`` (left) or ``(theta - psi) mod 2 pi`` (right).
    """
    rho = speed / max_turn_rate
    x, y, theta = states[:, 0], states[:, 1], states[:, 2]
    best = np.full(len(x), np.inf)
    for side in (+1, -1):  # +1: left (counter-clockwise), -1: right
        cx = x - side * rho * np.sin(theta)
        cy = y + side * rho * np.cos(theta)
        dist = np.hypot(cx, cy)
        tangent = np.sqrt(np.maximum(dist**2 - rho**2, 0.0))
        beta = np.arctan2(-cy, -cx)
        psi = beta + side * np.arctan2(rho, tangent)
        arc = np.mod(side * (psi - theta), 2 * np.pi)
        arc = np.where(arc > 2 * np.pi - 1e-9, 0.0, arc)  # heading already points at the origin
        best = np.minimum(best, (rho * arc + tangent - radius) / speed)
    return best


def turn_in_place_ttr(states: np.ndarray, radius: float, speed: float = 1.0, max_turn_rate: float = 1.0) -> np.ndarray:
    """A wrong model's time to the same disk: turn in place until facing the origin, then drive straight.

    The tests use it as a decoy: a solver of the wrong dynamics would be about as close to
    :func:`dubins_disk_ttr` as this is (13.6 % mean relative difference on the tests' annulus),
    so a check against the exact reference must demand clearly less than that.
    """
    bearing = np.arctan2(-states[:, 1], -states[:, 0])
    turn = np.abs((bearing - states[:, 2] + np.pi) % (2 * np.pi) - np.pi)
    return turn / max_turn_rate + (np.hypot(states[:, 0], states[:, 1]) - radius) / speed


def dubins_errors(solve, shapes) -> list[tuple[np.ndarray, np.ndarray]]:
    """``solve(grid)`` on the Dubins disk problem at each ``(n, n_theta)`` of ``shapes``.

    Returns:
        Per shape, ``(phi - exact) / exact`` and ``(decoy - exact) / exact`` on the annulus
        ``2.5 < |(x, y)|`` within ``[-3.5, 3.5]^2``, where :func:`dubins_disk_ttr` is exact.
    """
    from ttr_core.problem.grid import Grid

    found = []
    for n, n_theta in shapes:
        grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (n, n, n_theta), periodic=(2,))
        s = grid.states()
        mask = (np.abs(s[:, 0]) <= 3.5) & (np.abs(s[:, 1]) <= 3.5) & (np.hypot(s[:, 0], s[:, 1]) > 2.5)
        exact = dubins_disk_ttr(s[mask], 0.5)
        values = solve(grid).values.ravel()[mask]
        found.append(((values - exact) / exact, (turn_in_place_ttr(s[mask], 0.5) - exact) / exact))
    return found


WALL_LOWER, WALL_UPPER, WALL_GOAL_RADIUS = (0.4, -0.5), (0.6, 0.5), 0.2
"""The solver tests' wall: a box between the goal disk at the origin and the cells behind it."""


def wall_detour_ttr(points: np.ndarray) -> np.ndarray:
    """Isotropic time (speed 1) from points behind the test wall (x >= 0.8, |y| <= 0.3) to the goal
    disk: around the wall's nearer corner, along its face, then straight to the disk."""
    (x0, _), (x1, y1) = WALL_LOWER, WALL_UPPER
    face = x1 - x0
    to_goal = np.hypot(x0, y1) - WALL_GOAL_RADIUS
    return np.minimum.reduce(
        [np.linalg.norm(points - [x1, sign * y1], axis=1) + face + to_goal for sign in (1, -1)]
    )


def double_integrator_band_fraction(values: np.ndarray, states: np.ndarray, radius: float, band: float = 0.2) -> float:
    """Share of test cells (0.3 < |s|, |x|, |v| < 0.6) whose TTR to the ball of ``radius`` lies in
    ``[T - max_ball T - band, T + band]``, T the one-switch time to the origin.

    Reaching the ball takes no longer than reaching the origin, and at least T(s) - max over the
    ball of T (go to the ball, then on to the origin); ``band`` allows first-order smearing of
    the switching curve.
    """
    exact = double_integrator_ttr(states)
    angles = np.linspace(0, 2 * np.pi, 721)
    slack = double_integrator_ttr(radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)).max()
    mask = (np.linalg.norm(states, axis=1) > 0.3) & (np.abs(states[:, 1]) < 0.6) & (np.abs(states[:, 0]) < 0.6)
    got = values[mask]
    return float(((got >= exact[mask] - slack - band) & (got <= exact[mask] + band)).mean())


def mountain_car_greedy_steps(phi, seed: int, max_steps: int = 999) -> int | None:
    """Steps for one-step greedy descent of ``phi`` on gymnasium's MountainCarContinuous-v0 to reach the
    flag, the env's own update (v += 0.0015 u - 0.0025 cos 3p, clipped) as the lookahead; None if the
    episode ends first. The reference controller of tests/adapters/test_fit.py and benchmarks/fit_gallery.py."""
    import gymnasium as gym

    env = gym.make("MountainCarContinuous-v0")
    env.reset(seed=seed)
    for step in range(1, max_steps + 1):
        p, v = env.unwrapped.state
        options = []
        for u in (-1.0, 1.0):
            v2 = np.clip(v + 0.0015 * u - 0.0025 * np.cos(3 * p), -0.07, 0.07)
            options.append((float(phi(np.array([np.clip(p + v2, -1.2, 0.6), v2]))), u))
        _, _, terminated, truncated, _ = env.step(np.array([min(options)[1]], dtype=np.float32))
        if terminated:
            return step
        if truncated:
            return None
    return None


def with_model_params(config: dict, **params: float) -> dict:
    """A copy of an env config with ``model.params`` entries replaced, by dotted path (``constants.power=0.003``)."""
    import copy

    config = copy.deepcopy(config)
    for key, value in params.items():
        *parents, last = key.split(".")
        target = config["model"]["params"]
        for part in parents:
            target = target[part]
        target[last] = value
    return config
