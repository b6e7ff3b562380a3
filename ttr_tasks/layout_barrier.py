"""How deep a trap the distance to the goal sets in a layout: its *distance barrier*, from the geometry alone.

A learner rewarded by the distance to the goal is pulled straight at it. Where a box is in
the way, following the distance down (sliding along the box while that still helps) ends at
a local minimum of the distance, short of the goal. To get out, the robot must first drive
away, up the distance, by at least

    barrier = min over free paths p from the minimum to the goal of max_t d(p(t))  -  d(minimum),

``d`` the straight-line distance to the goal's centre. It is 0 where following the distance
reaches the goal (every ``open`` layout, and some ``blocked`` ones: a small box the descent
slides round), a few tenths of a metre behind a box near the goal, and metres in a cup or
a maze. The TTR differs from the distance's guidance exactly where this is large, so it is
the layout property to stratify by when asking where the TTR reward helps
(``docs/results.md``).

Computed on the free-space raster of :func:`~ttr_tasks.layouts.check_layout` (5 cm cells,
the arena and boxes grown by the robot's radius): a discrete steepest descent over the
8 neighbours, then the lowest level at which the minimum and the goal are connected
(bisection on the level, a flood fill per level).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ttr_tasks.car_layout import CAR_SITE
from ttr_tasks.geometry import BoxObstacle
from ttr_tasks.layouts import RASTER, Site, free_raster, generate, region_mask

_NEIGHBOURS = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


@dataclass(frozen=True)
class DistanceBarrier:
    """Where following the distance gets stuck, and how far up it must climb.

    Attributes:
        barrier: the climb (m); 0 where the descent reaches the goal.
        stuck_at: ``(x, y)`` of the local minimum the descent ends at (the goal's cell where it arrives).
        stuck_distance: the distance to the goal's centre there (m).
    """

    barrier: float
    stuck_at: tuple[float, float]
    stuck_distance: float


def distance_barrier(obstacles: Sequence[BoxObstacle], site: Site) -> DistanceBarrier:
    """The distance barrier of a layout, from the start area's centre (see the module docstring)."""
    free, xs, ys = free_raster(obstacles, site)
    goal = region_mask(xs, ys, site.goal_lower, site.goal_upper) & free
    return raster_barrier(free, xs, ys, site.start_center, goal, site.goal_center)


def raster_barrier(free: np.ndarray, xs: np.ndarray, ys: np.ndarray, start: tuple[float, float],
                   goal: np.ndarray, goal_center: tuple[float, float]) -> DistanceBarrier:
    """The distance barrier on a free-space raster (any map: a car layout, a maze).

    Args:
        free: ``(len(ys), len(xs))`` bool, the cells the robot's centre may occupy.
        xs, ys: the raster's cell centres along x and y (``RASTER`` apart).
        start: ``(x, y)`` the descent starts from (its nearest free cell).
        goal: ``(len(ys), len(xs))`` bool, the goal's free cells.
        goal_center: ``(x, y)`` the distance is measured to.
    """
    X, Y = np.meshgrid(xs, ys)
    distance = np.hypot(X - goal_center[0], Y - goal_center[1])
    i, j = _nearest_free(free, X, Y, start)
    while not goal[i, j]:  # steepest descent over the 8 neighbours, sliding along boxes
        best = (distance[i, j], i, j)
        for di, dj in _NEIGHBOURS:
            a, b = i + di, j + dj
            if 0 <= a < free.shape[0] and 0 <= b < free.shape[1] and free[a, b] and distance[a, b] < best[0]:
                best = (distance[a, b], a, b)
        if best[1:] == (i, j):
            break
        i, j = best[1], best[2]
    here = float(distance[i, j])
    stuck = (float(xs[j]), float(ys[i]))
    if goal[i, j]:
        return DistanceBarrier(0.0, stuck, here)
    low, high = here, float(distance[free].max())
    while high - low > RASTER / 4:  # the lowest level at which the minimum reaches the goal
        level = (low + high) / 2
        labels, _ = ndimage.label(free & (distance <= level), structure=np.ones((3, 3)))
        if labels[i, j] and (labels[goal] == labels[i, j]).any():
            high = level
        else:
            low = level
    return DistanceBarrier(high - here, stuck, here)


def _nearest_free(free: np.ndarray, X: np.ndarray, Y: np.ndarray, point: tuple[float, float]) -> tuple[int, int]:
    """The free raster cell nearest ``point`` (``X``, ``Y``: the raster's coordinates), as ``(row, column)``."""
    gap = np.where(free, np.hypot(X - point[0], Y - point[1]), np.inf)
    row, column = np.unravel_index(int(np.argmin(gap)), gap.shape)
    return int(row), int(column)


TRAP_THRESHOLD = 0.25
"""A layout with a distance barrier of at least this (m) is a ``trap``: five raster cells, well
above the raster's own noise (a box the descent slides round reads 0.00-0.01 m)."""


def confirmation_layouts(generator: str = "mixed", first_seed: int = 3000, count: int = 6,
                         site: Site | None = None) -> dict[str, list[int]]:
    """The seeds of a barrier-stratified task set, fixed by seed order alone (no run is seen).

    Returns ``{"trap": [...], "no_trap": [...]}``: from ``first_seed`` on, the first ``count``
    layouts with a barrier of at least :data:`TRAP_THRESHOLD`, and the first ``count``
    ``blocked`` layouts (the straight line to the goal crosses a box) with a smaller one.
    """
    site = site or CAR_SITE
    chosen: dict[str, list[int]] = {"trap": [], "no_trap": []}
    seed = first_seed
    while min(len(seeds) for seeds in chosen.values()) < count:
        layout = generate(generator, seed, site)
        trap = distance_barrier(layout.obstacles, site).barrier >= TRAP_THRESHOLD
        group = "trap" if trap else ("no_trap" if layout.stratum == "blocked" else None)
        if group is not None and len(chosen[group]) < count:
            chosen[group].append(seed)
        seed += 1
    return chosen
