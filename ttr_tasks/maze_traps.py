"""Trap tasks in gymnasium-robotics' mazes, picked from the maze alone, before any run.

A PointMaze task is a maze map with a start cell ``r`` and a goal cell ``g``. Which pairs
make the distance to the goal mislead is a property of the geometry: the pair's *distance
barrier* (:mod:`ttr_tasks.layout_barrier`), how far up the distance a ball must climb after
following it down into a dead end. This module picks trap tasks by one fixed rule,
:func:`trap_pairs`: among the pairs whose barrier is at least
:data:`~ttr_tasks.layout_barrier.TRAP_THRESHOLD`, the ones with the shortest way through the
maze (the easiest traps, so that a learner can get there in a short run), one per goal cell,
ties broken in row-major order of the start and then the goal cell.

Coordinates follow gymnasium-robotics: row 0 is the top (largest y), the map is centred on the
origin, cells are ``cell_size`` wide (``maze_size_scaling``); the ball's centre keeps
``inflate`` (its radius) from every wall, and the env counts the goal reached within
``success_radius`` of its cell's centre.

Run ``python -m ttr_tasks.maze_traps`` to print the pairs of the built-in medium and large
mazes (what ``examples/experiments/outside_mazes.yaml`` uses).

Example:
    >>> from gymnasium_robotics.envs.maze.maps import U_MAZE
    >>> trap_pairs(U_MAZE, count=1)
    [((3, 1), (1, 2))]
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np

from ttr_tasks.layout_barrier import TRAP_THRESHOLD, DistanceBarrier, raster_barrier
from ttr_tasks.layouts import RASTER

Cell = tuple[int, int]
"""``(row, column)`` of a maze cell."""


def is_free(maze_map: Sequence[Sequence[Any]], cell: Cell) -> bool:
    """Whether ``cell`` is not a wall (``0``, ``"g"``, ``"r"`` and ``"c"`` are free; ``1`` is a wall)."""
    value = maze_map[cell[0]][cell[1]]
    return not (value == 1 and not isinstance(value, bool))


def cell_centre(maze_map: Sequence[Sequence[Any]], cell: Cell, cell_size: float = 1.0) -> tuple[float, float]:
    """``(x, y)`` of a cell's centre, as gymnasium-robotics places it."""
    height, width = len(maze_map), len(maze_map[0])
    return ((cell[1] + 0.5 - width / 2) * cell_size, (height / 2 - cell[0] - 0.5) * cell_size)


def free_raster(maze_map: Sequence[Sequence[Any]], inflate: float = 0.1,
                cell_size: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cells (``RASTER`` m) the ball's centre may occupy: ``(free (ny, nx) bool, xs, ys)``, with ``ys``
    ascending (row 0 of ``free`` is the bottom)."""
    height, width = len(maze_map), len(maze_map[0])
    xs = np.arange(-width * cell_size / 2 + RASTER / 2, width * cell_size / 2, RASTER)
    ys = np.arange(-height * cell_size / 2 + RASTER / 2, height * cell_size / 2, RASTER)
    X, Y = np.meshgrid(xs, ys)
    free = np.ones(X.shape, dtype=bool)
    for i in range(height):
        for j in range(width):
            if not is_free(maze_map, (i, j)):
                x, y = cell_centre(maze_map, (i, j), cell_size)
                half = cell_size / 2 + inflate
                free &= ~((np.abs(X - x) <= half) & (np.abs(Y - y) <= half))
    return free, xs, ys


def maze_barrier(maze_map: Sequence[Sequence[Any]], start: Cell, goal: Cell, inflate: float = 0.1,
                 success_radius: float = 0.45, cell_size: float = 1.0) -> DistanceBarrier:
    """The distance barrier from ``start``'s centre to ``goal``'s (the goal: its disk of ``success_radius``)."""
    free, xs, ys = free_raster(maze_map, inflate, cell_size)
    centre = cell_centre(maze_map, goal, cell_size)
    X, Y = np.meshgrid(xs, ys)
    goal_mask = free & (np.hypot(X - centre[0], Y - centre[1]) <= success_radius)
    return raster_barrier(free, xs, ys, cell_centre(maze_map, start, cell_size), goal_mask, centre)


def path_lengths(maze_map: Sequence[Sequence[Any]], goal: Cell) -> dict[Cell, int]:
    """Moves between 4-neighbour free cells from every free cell to ``goal`` (breadth-first)."""
    lengths, queue = {goal: 0}, deque([goal])
    while queue:
        i, j = queue.popleft()
        for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
            if 0 <= a < len(maze_map) and 0 <= b < len(maze_map[0]) and is_free(maze_map, (a, b)) \
                    and (a, b) not in lengths:
                lengths[(a, b)] = lengths[(i, j)] + 1
                queue.append((a, b))
    return lengths


def trap_pairs(maze_map: Sequence[Sequence[Any]], count: int, min_barrier: float = TRAP_THRESHOLD,
               **barrier_kwargs: float) -> list[tuple[Cell, Cell]]:
    """``count`` ``(goal, start)`` cell pairs by the module's rule: a barrier of at least ``min_barrier``,
    the shortest way through the maze first, one pair per goal cell, ties in row-major order.

    Raises:
        ValueError: the maze has fewer than ``count`` such pairs.
    """
    cells = [(i, j) for i in range(len(maze_map)) for j in range(len(maze_map[0])) if is_free(maze_map, (i, j))]
    candidates = []
    for goal in cells:
        lengths = path_lengths(maze_map, goal)
        for start in cells:
            if start != goal and start in lengths:
                candidates.append((lengths[start], start, goal))
    chosen: list[tuple[Cell, Cell]] = []
    for _, start, goal in sorted(candidates):
        if any(goal == g for g, _ in chosen):
            continue
        if maze_barrier(maze_map, start, goal, **barrier_kwargs).barrier >= min_barrier:
            chosen.append((goal, start))
            if len(chosen) == count:
                return chosen
    raise ValueError(f"the maze has {len(chosen)} trap pairs with a barrier of at least {min_barrier} m, "
                     f"not {count}; lower count or min_barrier")


def with_pair(maze_map: Sequence[Sequence[Any]], goal: Cell, start: Cell) -> list[list[Any]]:
    """A copy of ``maze_map`` with ``"g"`` in the goal cell and ``"r"`` in the start cell (PointMaze's fixed task)."""
    marked = [list(row) for row in maze_map]
    marked[goal[0]][goal[1]], marked[start[0]][start[1]] = "g", "r"
    return marked


def main() -> None:
    """Print the trap pairs of the built-in medium and large mazes, two each, with their barriers."""
    from gymnasium_robotics.envs.maze.maps import LARGE_MAZE, MEDIUM_MAZE

    for name, maze in (("medium", MEDIUM_MAZE), ("large", LARGE_MAZE)):
        for goal, start in trap_pairs(maze, count=2):
            barrier = maze_barrier(maze, start, goal)
            print(f"{name}: goal {goal} at {cell_centre(maze, goal)}, start {start} at {cell_centre(maze, start)}, "
                  f"{path_lengths(maze, goal)[start]} moves, barrier {barrier.barrier:.2f} m")


if __name__ == "__main__":
    main()
