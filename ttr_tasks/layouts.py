"""Car layouts as data: a user's boxes, or a seeded generator; checked, and given a stratum.

A layout is the set of boxes inside a task's arena; the arena's walls, the start area and
the goal stay fixed (a :class:`Site`; the car task's is ``CAR_SITE`` in
:mod:`ttr_tasks.car_layout`). Both car envs
(``TTRCar-v0`` and ``BatchedCarEnv``) take, as ``layout``:

* a name: ``"paper"``, ``"blocked"`` or ``"trap"``;
* a list of boxes, each ``{lower: [x, y], upper: [x, y]}`` (metres, on the floor), or a
  mapping ``{boxes: [...]}``, as YAML gives them;
* a generator and a seed, ``{generator: NAME, seed: N}``, with ``NAME`` one of
  :data:`GENERATORS`: ``boxes`` (random boxes), ``cup`` (a U-shaped cup of random size and
  orientation), ``corridor`` (two walls with a gap, and a box in the passage),
  ``maze`` (a small grid of walls with random openings) or ``mixed`` (one of the four, by
  the seed).

Every layout is checked (:func:`check_layout`): no box may cover the start area or the
goal, and a disk of the robot's radius must be able to drive from every point of the start
area to the goal (a flood fill of the free space on a 5 cm raster; the robot turns in
place, so a connected free space is a finite time-to-reach). A user's layout that fails is
refused with one line naming the box; a generator draws again (its attempts are part of
the seed, so a seed always gives the same layout).

:func:`stratum` says whether the straight segment from the start area's centre to the
goal's centre is free (``"open"``) or crosses a box (``"blocked"``): ``paper`` is open,
``blocked`` and ``trap`` are blocked.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import ndimage

from ttr_core.errors import ConfigError
from ttr_tasks.geometry import BoxObstacle, floor_box
from ttr_tasks.layout_generators import GENERATORS

RASTER = 0.05
"""Cell size (m) of the free-space raster of :func:`check_layout`."""
MAX_ATTEMPTS = 200


@dataclass(frozen=True)
class Site:
    """What a layout must leave alone, on ``(x, y)``.

    Attributes:
        arena: ``((x0, y0), (x1, y1))``, the inside of the walls.
        body_radius: the robot's disk radius (m).
        start_lower, start_upper: the start area's corners.
        goal_lower, goal_upper: the goal region's corners.
    """

    arena: tuple[tuple[float, float], tuple[float, float]]
    body_radius: float
    start_lower: tuple[float, float]
    start_upper: tuple[float, float]
    goal_lower: tuple[float, float]
    goal_upper: tuple[float, float]

    @property
    def start_center(self) -> tuple[float, float]:
        return ((self.start_lower[0] + self.start_upper[0]) / 2, (self.start_lower[1] + self.start_upper[1]) / 2)

    @property
    def goal_center(self) -> tuple[float, float]:
        return ((self.goal_lower[0] + self.goal_upper[0]) / 2, (self.goal_lower[1] + self.goal_upper[1]) / 2)


@dataclass(frozen=True)
class Layout:
    """A checked layout.

    Attributes:
        name: where it came from (a name, ``"boxes"``, or ``"<generator>:<seed>"``).
        obstacles: its boxes.
        stratum: ``"open"`` or ``"blocked"`` (:func:`stratum`).
    """

    name: str
    obstacles: tuple[BoxObstacle, ...]
    stratum: str


def _segment_hits(b: BoxObstacle, a: Sequence[float], c: Sequence[float], grow: float) -> bool:
    """Whether the segment ``a``-``c`` crosses the box grown by ``grow`` (slab test)."""
    lower, upper = b.bounds((0, 1), grow)
    t0, t1 = 0.0, 1.0
    for d in range(2):
        delta = c[d] - a[d]
        if abs(delta) < 1e-12:
            if not lower[d] <= a[d] <= upper[d]:
                return False
            continue
        ta, tb = sorted(((lower[d] - a[d]) / delta, (upper[d] - a[d]) / delta))
        t0, t1 = max(t0, ta), min(t1, tb)
        if t0 > t1:
            return False
    return True


def stratum(obstacles: Sequence[BoxObstacle], site: Site) -> str:
    """``"open"`` if the straight segment from the start area's centre to the goal's centre misses
    every box, else ``"blocked"`` (the boxes as they are, not grown by the robot's radius: the
    question is whether driving straight at the goal runs into a box)."""
    hit = any(_segment_hits(b, site.start_center, site.goal_center, 0.0) for b in obstacles)
    return "blocked" if hit else "open"


def free_raster(obstacles: Sequence[BoxObstacle], site: Site) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Free cells of the arena for the robot's centre: ``(free (ny, nx) bool, xs, ys)``."""
    (ax0, ay0), (ax1, ay1) = site.arena
    r = site.body_radius
    xs = np.arange(ax0 + RASTER / 2, ax1, RASTER)
    ys = np.arange(ay0 + RASTER / 2, ay1, RASTER)
    X, Y = np.meshgrid(xs, ys)
    free = (X > ax0 + r) & (X < ax1 - r) & (Y > ay0 + r) & (Y < ay1 - r)
    for b in obstacles:
        (x0, y0), (x1, y1) = b.bounds((0, 1), r)
        free &= ~((X >= x0) & (X <= x1) & (Y >= y0) & (Y <= y1))
    return free, xs, ys


def region_mask(xs: np.ndarray, ys: np.ndarray, lower: Sequence[float], upper: Sequence[float]) -> np.ndarray:
    """The raster cells ``(len(ys), len(xs))`` inside the box ``lower``-``upper``."""
    X, Y = np.meshgrid(xs, ys)
    return (X >= lower[0]) & (X <= upper[0]) & (Y >= lower[1]) & (Y <= upper[1])


def layout_problem(obstacles: Sequence[BoxObstacle], site: Site) -> tuple[int, str] | None:
    """What makes a layout unusable, or None: ``(index of the box to blame, why)``.

    The box to blame is the first that covers the start area or the goal, or, when the goal
    cannot be reached from all of the start area, the first box whose addition cut it off.
    """
    for i, b in enumerate(obstacles):
        for name, (lower, upper) in (("the start area", (site.start_lower, site.start_upper)),
                                     ("the goal", (site.goal_lower, site.goal_upper))):
            (x0, y0), (x1, y1) = b.bounds((0, 1), site.body_radius)
            if x0 < upper[0] and x1 > lower[0] and y0 < upper[1] and y1 > lower[1]:
                return i, f"it covers {name} (within the robot's radius, {site.body_radius} m)"
    if _connected(obstacles, site):
        return None
    for i in range(len(obstacles)):
        if not _connected(obstacles[: i + 1], site):
            return i, "with it the robot cannot drive from every point of the start area to the goal"
    return len(obstacles) - 1, "the robot cannot drive from the start area to the goal"


def _connected(obstacles: Sequence[BoxObstacle], site: Site) -> bool:
    free, xs, ys = free_raster(obstacles, site)
    labels, _ = ndimage.label(free)
    start = region_mask(xs, ys, site.start_lower, site.start_upper)
    goal = region_mask(xs, ys, site.goal_lower, site.goal_upper)
    start_labels = np.unique(labels[start])
    if (start_labels == 0).any() or len(start_labels) != 1:
        return False
    return bool((labels[goal] == start_labels[0]).any())


def check_layout(obstacles: Sequence[BoxObstacle], site: Site, field: str = "layout") -> None:
    """Refuse a layout that covers the start area or the goal or leaves no way through.

    Raises:
        ConfigError: one line naming the box (``layout.boxes[i]``) and what is wrong.
    """
    problem = layout_problem(obstacles, site)
    if problem is not None:
        i, why = problem
        lower, upper = obstacles[i].bounds((0, 1))
        raise ConfigError(f"{field}.boxes[{i}] (lower {[round(v, 3) for v in lower]}, upper "
                          f"{[round(v, 3) for v in upper]}): {why}; move or shrink it",
                          field=f"{field}.boxes[{i}]", value={"lower": lower, "upper": upper})


def generate(generator: str, seed: int, site: Site) -> Layout:
    """The layout of ``generator`` for ``seed``: the first of its draws that :func:`check_layout` accepts.

    Raises:
        ConfigError: an unknown generator, a seed that is not an integer, or no usable draw.
    """
    names = sorted([*GENERATORS, "mixed"])
    if generator not in names:
        raise ConfigError(f"layout.generator: {generator!r} is not a layout generator; choose one of {names}",
                          field="layout.generator", value=generator)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError(f"layout.seed: {seed!r} must be a non-negative integer", field="layout.seed", value=seed)
    rng = np.random.default_rng([int(seed), names.index(generator)])
    for _ in range(MAX_ATTEMPTS):
        kind = sorted(GENERATORS)[int(rng.integers(len(GENERATORS)))] if generator == "mixed" else generator
        obstacles = tuple(GENERATORS[kind](rng))
        if layout_problem(obstacles, site) is None:
            return Layout(f"{generator}:{seed}", obstacles, stratum(obstacles, site))
    raise ConfigError(f"layout: generator {generator!r} found no usable layout for seed {seed} in {MAX_ATTEMPTS} "
                      "draws; try another seed", field="layout.seed", value=seed)


def stratified_layouts(generator: str, first_seed: int, count: int, site: Site) -> dict[str, list[int]]:
    """The seeds of a task set fixed by seed order alone, before any run: from ``first_seed`` on, the
    first ``count`` ``open`` layouts of ``generator`` and the first ``count`` ``blocked`` ones.

    Returns:
        ``{"open": [...], "blocked": [...]}``, each in seed order.
    """
    chosen: dict[str, list[int]] = {"open": [], "blocked": []}
    seed = first_seed
    while min(len(seeds) for seeds in chosen.values()) < count:
        seeds = chosen[generate(generator, seed, site).stratum]
        if len(seeds) < count:
            seeds.append(seed)
        seed += 1
    return chosen


def _user_boxes(items: Any, site: Site, field: str) -> tuple[BoxObstacle, ...]:
    if not isinstance(items, (list, tuple)):
        raise ConfigError(f"{field}.boxes: a list of {{lower: [x, y], upper: [x, y]}}; got {type(items).__name__}",
                          field=f"{field}.boxes", value=items)
    boxes = []
    (ax0, ay0), (ax1, ay1) = site.arena
    for i, item in enumerate(items):
        where = f"{field}.boxes[{i}]"
        if not isinstance(item, dict) or set(item) != {"lower", "upper"}:
            raise ConfigError(f"{where}: give exactly 'lower: [x, y]' and 'upper: [x, y]'; got {item!r}",
                              field=where, value=item)
        try:
            lower, upper = (tuple(float(v) for v in item[k]) for k in ("lower", "upper"))
        except (TypeError, ValueError):
            raise ConfigError(f"{where}: lower and upper must be two numbers each; got {item!r}",
                              field=where, value=item) from None
        if len(lower) != 2 or len(upper) != 2 or not all(map(math.isfinite, lower + upper)):
            raise ConfigError(f"{where}: lower and upper must be two finite numbers each; got {item!r}",
                              field=where, value=item)
        if not (lower[0] < upper[0] and lower[1] < upper[1]):
            raise ConfigError(f"{where}: lower {list(lower)} must be below upper {list(upper)} on x and y",
                              field=where, value=item)
        if lower[0] >= ax1 or upper[0] <= ax0 or lower[1] >= ay1 or upper[1] <= ay0:
            raise ConfigError(f"{where}: the box {list(lower)}-{list(upper)} lies outside the arena {list(site.arena)}",
                              field=where, value=item)
        boxes.append(floor_box(lower, upper))
    check_layout(boxes, site, field)
    return tuple(boxes)


def resolve_layout(spec: Any, named: dict[str, tuple[BoxObstacle, ...]], site: Site, field: str = "layout") -> Layout:
    """A :class:`Layout` from a name, a list of boxes, ``{boxes: [...]}`` or ``{generator, seed}``
    (a :class:`Layout` is returned as it is: it was checked when it was made).

    Raises:
        ConfigError: naming the field, the value and the fix.
    """
    if isinstance(spec, Layout):
        return spec
    if isinstance(spec, str):
        if spec not in named:
            raise ConfigError(f"{field}={spec!r} is not a car layout; choose one of {sorted(named)}, give boxes "
                              f"({{boxes: [{{lower: [x, y], upper: [x, y]}}]}}) or a generator "
                              f"({{generator: NAME, seed: N}}, NAME in {sorted([*GENERATORS, 'mixed'])})",
                              field=field, value=spec)
        return Layout(spec, named[spec], stratum(named[spec], site))
    if isinstance(spec, (list, tuple)):
        obstacles = _user_boxes(list(spec), site, field)
        return Layout("boxes", obstacles, stratum(obstacles, site))
    if isinstance(spec, dict) and set(spec) == {"boxes"}:
        obstacles = _user_boxes(spec["boxes"], site, field)
        return Layout("boxes", obstacles, stratum(obstacles, site))
    if isinstance(spec, dict) and set(spec) == {"generator", "seed"}:
        return generate(spec["generator"], spec["seed"], site)
    raise ConfigError(f"{field}: give a name, {{boxes: [...]}} or {{generator: NAME, seed: N}}; got {spec!r}",
                      field=field, value=spec)
