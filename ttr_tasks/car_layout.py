"""The geometry of the paper's car task, shared by the pybullet and the torch-batched car.

Three layouts:

* ``"paper"``: the walled 10 m x 10 m arena with the three boxes between the start area
  (bottom middle) and the goal ``S_g`` (top right), as in ``TTRCar-v0`` since 0.2.
* ``"blocked"``: the same plus one wall across the straight line from the start to the goal
  (x from 1.0 to 4.8 at y = 1.2), so that a reward that only measures the distance to the
  goal has a local optimum in front of the wall: the setting the TTR reward is meant for.
* ``"trap"``: no boxes, but a U-shaped cup open towards the start area with ``S_g`` behind
  its bottom (a wall x from -2.5 to the arena's right wall at y = 2.0, and a wall down its
  left end to y = -1.65). Driving at the goal leads into the cup, 2.4 m from ``S_g``; the
  way out and around starts 9 m from it. A distance reward has a deep local optimum here,
  the TTR has none.

Any other layout is data: a list of boxes, or a generator and a seed
(:mod:`ttr_tasks.layouts`, :func:`car_layout`).

Nothing here imports pybullet or torch.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ttr_tasks.geometry import BoxObstacle
from ttr_tasks.layouts import Layout, Site, resolve_layout

ARENA = ((-5.0, -5.0), (5.0, 5.0))
"""``((x0, y0), (x1, y1))``: the inside of the arena's walls."""
GOAL_LOWER, GOAL_UPPER = (3.7, 3.7, 0.45), (4.3, 4.3, 1.05)
"""The goal region ``S_g`` on ``(x, y, theta)``: G = (4, 4, 0.75) within 0.3 m and 0.3 rad."""
START_LOWER, START_UPPER = (-1.0, -4.0), (1.0, -3.0)
"""The start area on ``(x, y)``; the start heading is uniform in ``[-pi, pi)``."""
BODY_RADIUS = 0.17
"""The robot's disk radius (m), about a TurtleBot 2."""
WALL_THICKNESS, WALL_HEIGHT = 0.2, 0.5

PAPER_OBSTACLES = (
    BoxObstacle((-1.5, 0.0, 0.25), (1.5, 0.25, 0.25)),
    BoxObstacle((2.5, -1.0, 0.25), (0.25, 1.5, 0.25)),
    BoxObstacle((1.0, 2.5, 0.25), (0.5, 0.5, 0.25)),
)
BLOCKING_WALL = BoxObstacle((2.9, 1.2, 0.25), (1.9, 0.15, 0.25))
"""x in [1.0, 4.8], y in [1.05, 1.35]: closes the straight line from the start area to S_g."""

TRAP_OBSTACLES = (
    BoxObstacle((1.25, 2.0, 0.25), (3.75, 0.15, 0.25)),
    BoxObstacle((-2.35, 0.25, 0.25), (0.15, 1.9, 0.25)),
)
"""The cup: x in [-2.5, 5.0] at y in [1.85, 2.15], and x in [-2.5, -2.2] for y in [-1.65, 2.15]."""

LAYOUTS: dict[str, tuple[BoxObstacle, ...]] = {
    "paper": PAPER_OBSTACLES,
    "blocked": PAPER_OBSTACLES + (BLOCKING_WALL,),
    "trap": TRAP_OBSTACLES,
}


CAR_SITE = Site(ARENA, BODY_RADIUS, START_LOWER, START_UPPER, GOAL_LOWER[:2], GOAL_UPPER[:2])
"""What a car layout must leave alone: the arena, the robot's radius, the start area and ``S_g``."""


def car_layout(layout: Any) -> Layout:
    """The car layout of a name, a list of boxes, ``{boxes: [...]}`` or ``{generator: NAME, seed: N}``
    (:mod:`ttr_tasks.layouts`), checked, with its stratum; a :class:`Layout` as it is.

    Raises:
        ConfigError: naming the field and the value (a ``ValueError``).
    """
    return resolve_layout(layout, LAYOUTS, CAR_SITE)


def layout_obstacles(layout: Any) -> tuple[BoxObstacle, ...]:
    """The obstacles (walls not included) of a car layout; see :func:`car_layout`.

    Raises:
        ConfigError: naming the layout and what is wrong with it (a ``ValueError``).
    """
    return car_layout(layout).obstacles


def car_ttr_config(layout: Any = "paper", shape: Sequence[int] = (81, 81, 48), speed: float = 1.0,
                   max_turn_rate: float = 1.0, inflate: float | None = None, model: str = "dubins") -> dict:
    """A TTR config dict (model, grid, goal, obstacles, solver) for a car layout.

    ``model`` is ``"dubins"`` (the paper's constant-speed car, Eq. 3d_car) or
    ``"diff_drive"`` (speed in ``[0, speed]``: it can turn in place, as the robot can).

    Obstacles and walls are grown by the robot's radius (plus 5 cm) so the Dubins car's
    point state stays clear of them.
    """
    grow = BODY_RADIUS + 0.05 if inflate is None else inflate
    obstacles = []
    for box in layout_obstacles(layout):
        lower, upper = box.bounds((0, 1), grow)
        obstacles.append({"type": "box", "lower": lower, "upper": upper, "dims": [0, 1]})
    (x0, y0), (x1, y1) = ARENA
    for lower, upper in (([x0 - 1, y0 - 1], [x1 + 1, y0 + grow]), ([x0 - 1, y1 - grow], [x1 + 1, y1 + 1]),
                         ([x0 - 1, y0 - 1], [x0 + grow, y1 + 1]), ([x1 - grow, y0 - 1], [x1 + 1, y1 + 1])):
        obstacles.append({"type": "box", "lower": lower, "upper": upper, "dims": [0, 1]})
    return {
        "model": {"name": "dubins", "params": {"speed": speed, "max_turn_rate": max_turn_rate}} if model == "dubins"
        else {"name": model, "params": {"max_speed": speed, "max_turn_rate": max_turn_rate}},
        "grid": {"lower": [x0, y0, -math.pi], "upper": [x1, y1, math.pi], "shape": list(shape), "periodic": [2]},
        "goal": {"type": "box", "lower": list(GOAL_LOWER), "upper": list(GOAL_UPPER)},
        "obstacles": obstacles,
        "solver": {"name": "semi_lagrangian", "settings": {"tol": 1.0e-4}},
    }
