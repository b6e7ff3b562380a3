"""ttr_tasks.maze_traps: the trap tasks of gymnasium-robotics' mazes, against the mazes themselves."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
import yaml

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import gymnasium_robotics  # noqa: F401  (registers PointMaze)
    from gymnasium_robotics.envs.maze.maps import LARGE_MAZE, MEDIUM_MAZE, U_MAZE

from ttr_tasks.layout_barrier import TRAP_THRESHOLD
from ttr_tasks.maze_traps import (
    cell_centre,
    free_raster,
    maze_barrier,
    path_lengths,
    trap_pairs,
    with_pair,
)

OPEN = [[1, 1, 1, 1, 1, 1, 1], [1, 0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 0, 1],
        [1, 1, 1, 1, 1, 1, 1]]


def test_cell_centres_are_where_gymnasium_robotics_puts_them():
    env = gym.make("PointMaze_Large-v3")
    maze = env.unwrapped.maze
    for cell in [(1, 1), (3, 6), (7, 10)]:
        np.testing.assert_allclose(cell_centre(LARGE_MAZE, cell), maze.cell_rowcol_to_xy(np.array(cell)))
    env.close()


def test_the_raster_frees_open_cells_and_blocks_walls():
    free, xs, ys = free_raster(U_MAZE, inflate=0.1)
    at = lambda x, y: free[np.argmin(np.abs(ys - y)), np.argmin(np.abs(xs - x))]  # noqa: E731
    assert at(*cell_centre(U_MAZE, (1, 1))) and at(*cell_centre(U_MAZE, (3, 3)))
    assert not at(*cell_centre(U_MAZE, (2, 1))) and not at(*cell_centre(U_MAZE, (0, 2)))
    x, y = cell_centre(U_MAZE, (1, 1))
    assert not at(x, y - 0.45) and at(x, y - 0.35)  # the wall below, grown by 0.1 m


def test_path_lengths_walk_round_the_u():
    lengths = path_lengths(U_MAZE, (1, 1))
    assert lengths[(1, 1)] == 0 and lengths[(1, 3)] == 2 and lengths[(3, 1)] == 6
    assert (2, 1) not in lengths  # a wall


def test_the_u_mazes_ends_are_a_trap_and_an_open_row_is_not():
    assert maze_barrier(U_MAZE, (3, 1), (1, 1)).barrier >= TRAP_THRESHOLD
    assert maze_barrier(OPEN, (1, 1), (1, 5)).barrier == 0.0
    with pytest.raises(ValueError, match="trap pairs"):
        trap_pairs(OPEN, count=1)


def test_trap_pairs_are_the_shortest_traps_one_per_goal():
    pairs = trap_pairs(MEDIUM_MAZE, count=2)
    assert len({goal for goal, _ in pairs}) == 2
    lengths = [path_lengths(MEDIUM_MAZE, goal)[start] for goal, start in pairs]
    assert lengths == sorted(lengths)
    shorter = [(g, s) for g in path_lengths(MEDIUM_MAZE, pairs[0][0])
               for s, n in path_lengths(MEDIUM_MAZE, g).items() if 0 < n < lengths[0]]
    assert all(maze_barrier(MEDIUM_MAZE, s, g).barrier < TRAP_THRESHOLD for g, s in shorter)


def test_the_experiment_uses_the_rules_tasks():
    config = yaml.safe_load(open("examples/experiments/outside_mazes.yaml"))
    expected = {f"{name}{'ab'[k]}": with_pair(maze, goal, start)
                for name, maze in (("medium", MEDIUM_MAZE), ("large", LARGE_MAZE))
                for k, (goal, start) in enumerate(trap_pairs(maze, count=2))}
    assert {name: task["kwargs"]["maze_map"] for name, task in config["tasks"].items()} == expected
    for name, task in config["tasks"].items():
        ttr = yaml.safe_load(open(task["ttr_config"]))
        goal_cell = next((i, j) for i, row in enumerate(expected[name]) for j, c in enumerate(row) if c == "g")
        np.testing.assert_allclose(ttr["goal"]["center"], cell_centre(expected[name], goal_cell))


def test_the_gallery_snippet_prints_what_the_rule_gives():
    """docs/gallery.md's example: the first medium pair's goal centre and barrier, as its comments say."""
    import re
    from pathlib import Path

    snippet = next(block for block in re.findall(r"```python\n(.*?)```", Path("docs/gallery.md").read_text(), re.S)
                   if "maze_traps" in block)
    goal, start = trap_pairs(MEDIUM_MAZE, count=2)[0]
    centre = re.search(r"cell_centre\(MEDIUM_MAZE, goal\)\s+# (\([^)]*\))", snippet).group(1)
    assert centre == str(cell_centre(MEDIUM_MAZE, goal))
    barrier = re.search(r"\.barrier\s+# ([0-9.]+) m", snippet).group(1)
    assert barrier == f"{maze_barrier(MEDIUM_MAZE, start, goal).barrier:.2f}"
