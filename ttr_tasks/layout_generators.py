"""The car layout generators: each draws the boxes of one kind of layout from a numpy generator.

:func:`ttr_tasks.layouts.generate` calls them with a seeded generator and keeps the
first draw that passes the layout check. Coordinates are the car arena's, in metres: the
start area is at the bottom middle, the goal at the top right
(:mod:`ttr_tasks.car_layout`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ttr_tasks.geometry import BoxObstacle
from ttr_tasks.geometry import floor_box as box


def _uniform(rng: np.random.Generator, low: float, high: float) -> float:
    return float(rng.uniform(low, high))


def _random_boxes(rng: np.random.Generator) -> list[BoxObstacle]:
    boxes = []
    for _ in range(int(rng.integers(2, 6))):
        w, h = _uniform(rng, 0.3, 2.5), _uniform(rng, 0.3, 2.5)
        x, y = _uniform(rng, -4.5 + w / 2, 4.5 - w / 2), _uniform(rng, -2.5, 3.5)
        boxes.append(box((x - w / 2, y - h / 2), (x + w / 2, y + h / 2)))
    return boxes


def _cup(rng: np.random.Generator) -> list[BoxObstacle]:
    """A U of three walls (0.3 m thick), opening to one of four sides, somewhere between start and goal."""
    width, depth, t = _uniform(rng, 2.0, 5.0), _uniform(rng, 1.5, 3.5), 0.3
    cx, cy = _uniform(rng, -2.5, 2.5), _uniform(rng, -0.5, 2.5)
    opening = int(rng.integers(4))  # 0: open to -y (towards the start), 1: +x, 2: +y, 3: -x
    half_w, half_d = width / 2, depth / 2
    # the cup open to -y, then turned by a quarter turn per step of `opening`
    parts = [((-half_w, half_d - t), (half_w, half_d)),               # the bottom
             ((-half_w, -half_d), (-half_w + t, half_d)),             # the left side
             ((half_w - t, -half_d), (half_w, half_d))]               # the right side
    boxes = []
    for (x0, y0), (x1, y1) in parts:
        corners = [(x0, y0), (x1, y1)]
        for _ in range(opening):
            corners = [(-y, x) for x, y in corners]
        (ax, ay), (bx, by) = corners
        boxes.append(box((cx + min(ax, bx), cy + min(ay, by)), (cx + max(ax, bx), cy + max(ay, by))))
    return boxes


def _corridor(rng: np.random.Generator) -> list[BoxObstacle]:
    """A wall across the arena with one gap, and a box to go round in the passage beyond it."""
    y, gap = _uniform(rng, -1.5, 2.0), _uniform(rng, 0.9, 1.6)
    gap_x = _uniform(rng, -4.0 + gap / 2, 4.0 - gap / 2)
    t = 0.3
    boxes = [box((-5.0, y - t / 2), (gap_x - gap / 2, y + t / 2)), box((gap_x + gap / 2, y - t / 2), (5.0, y + t / 2))]
    bx = _uniform(rng, -3.5, 3.5)
    boxes.append(box((bx - 0.4, y + 0.9), (bx + 0.4, y + 1.5)))
    return [b for b in boxes if b.half_extents[0] > 0.05]


def _maze(rng: np.random.Generator) -> list[BoxObstacle]:
    """Two or three walls across the arena at random heights, each with one opening."""
    rows = sorted(rng.uniform(-2.0, 3.0, size=int(rng.integers(2, 4))))
    boxes, t = [], 0.25
    for y in rows:
        gap, gx = _uniform(rng, 1.0, 1.8), _uniform(rng, -4.0, 4.0)
        for x0, x1 in ((-5.0, gx - gap / 2), (gx + gap / 2, 5.0)):
            if x1 - x0 > 0.1:
                boxes.append(box((x0, y - t / 2), (x1, y + t / 2)))
    return boxes


GENERATORS: dict[str, Callable[[np.random.Generator], list[BoxObstacle]]] = {
    "boxes": _random_boxes, "cup": _cup, "corridor": _corridor, "maze": _maze,
}
"""The layout generators by name; ``mixed`` picks one of them by the seed."""
