"""An experiment's pictures of the state space: where the TTR is, and where training went.

* ``ttr_<task>.png`` (Fig. 1): TTR slices at four angles with the goal and the start area. Each
  PNG carries a hash of what it shows (:data:`DRAWING_KEY`), so an unchanged figure is not drawn again.
* ``visits_<task>_<algorithm>.png`` (Fig. 5): per reward and window of steps, a heatmap of the
  visited positions (obstacles outlined) and the log-density of the angle.

Both show the task's own TTR problem (:func:`_task_problem`), with the recipe's model where it names one.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core.extras import headless_pyplot
from ttr_experiments.config import ExperimentConfig


def _plot_dims(problem: Any) -> tuple[int, int, int, list[str]]:
    """The position pair (the goal's first two dims) and a third dimension to slice and histogram:
    the goal's third (the cars' heading), else the last state dimension outside the pair (the
    point-mass quadrotor's vertical speed)."""
    dims = list(problem.goal.to_dict().get("dims") or range(problem.grid.ndim))
    third = dims[2] if len(dims) > 2 else [d for d in range(problem.grid.ndim) if d not in dims[:2]][-1]
    return dims[0], dims[1], third, list(problem.model.state_names)


def _task_problem(config: ExperimentConfig, task: str) -> Any:
    """The TTR problem a task's figures show: the task's own (a generated layout's obstacles under
    ``ttr_from_env``), with the model of the experiment's recipe where it names one."""
    from ttr_core.pipeline import TTRProblem
    from ttr_experiments.envs import task_ttr_config

    data = task_ttr_config(config.tasks[task])
    recipe = config.rewards.get(config.recipe) if config.recipe else None
    if recipe is not None and recipe.model is not None:
        data["model"] = dict(recipe.model)
    return TTRProblem.from_config(data)  # it reads a whole TTR config, state and transform sections too


def plot_ttr(config: ExperimentConfig, task: str, path: Path) -> Path | None:
    """Fig. 1: TTR slices at four angles, with the goal and (for the car) the start area;
    None for a TTR of fewer than three dimensions (no angle to slice along)."""
    from ttr_core.artifact.plotting import plot_slices

    spec = config.tasks[task]
    problem = _task_problem(config, task)
    if problem.grid.ndim < 3:
        return None
    px, py, angle, _ = _plot_dims(problem)
    regions = []
    from ttr_experiments.envs import task_attribute

    start = task_attribute(spec, "start_area")  # ((lower), (upper)) in the plotted plane, where the env has one
    if start is not None:
        regions.append((list(start[0]), list(start[1]), "start"))
    goal = problem.goal.to_dict()
    if goal.get("type") == "box":
        dims = list(goal.get("dims") or range(problem.grid.ndim))
        lower, upper = goal["lower"], goal["upper"]
        regions.append(([lower[dims.index(px)], lower[dims.index(py)]], [upper[dims.index(px)], upper[dims.index(py)]],
                        "goal"))
    angles = [-math.pi / 4, 0.0, math.pi / 2, 3 * math.pi / 4] if problem.grid.upper[angle] > 3 else [-0.5, 0.0, 0.5, 0.75]
    key = _drawing_key(problem.key, regions, angles, (px, py, angle))
    if _drawn_with(Path(path), key):  # the same TTR, drawn the same way: the figure stands
        return Path(path)
    ttr, _ = problem.solve_cached()
    return plot_slices(ttr, problem, path, slice_values=angles, dims=(px, py), slice_dim=angle, regions=regions,
                       metadata={DRAWING_KEY: key})


DRAWING_KEY = "ttr-drawing"
"""The PNG text entry of a TTR figure: what it was drawn from (:func:`_drawing_key`)."""


def _drawing_key(ttr_key: str, regions: list, angles: list[float], dims: tuple[int, int, int]) -> str:
    """A hash of everything a TTR figure shows: the TTR's cache key, the regions, the slices, and the
    drawing code and matplotlib version (a change to either draws it again)."""
    import inspect

    import matplotlib

    from ttr_core.artifact import plotting
    from ttr_core.hashing import stable_hash

    return stable_hash({"ttr": ttr_key, "regions": regions, "angles": angles, "dims": list(dims),
                        "code": inspect.getsource(plotting) + inspect.getsource(plot_ttr),
                        "matplotlib": matplotlib.__version__}, length=64)


def _drawn_with(path: Path, key: str) -> bool:
    """Whether the PNG at ``path`` exists, reads, and was drawn from ``key``."""
    if not path.is_file():
        return False
    try:
        from PIL import Image

        with Image.open(path) as image:
            return image.text.get(DRAWING_KEY) == key
    except (OSError, ValueError, SyntaxError):  # not a PNG (or a truncated one): draw it again
        return False


def plot_visits(out_dir: Path, config: ExperimentConfig, task: str, algorithm: str, rewards: list[str],
                path: Path, windows: int = 3) -> Path | None:
    """Fig. 5: visited positions (heatmaps) and angle log-densities, per reward and step window."""
    plt = headless_pyplot("the visit maps")
    problem = _task_problem(config, task)
    px, py, angle, names = _plot_dims(problem)
    seed = min(config.seeds)
    data = {}
    for reward in rewards:
        file = out_dir / "states" / f"{task}__{reward}__{algorithm}__s{seed}.npz"
        if file.exists():
            data[reward] = np.load(file)["states"]
    if not data:
        return None
    grid = problem.grid
    extent = [[grid.lower[px], grid.upper[px]], [grid.lower[py], grid.upper[py]]]
    X, Y, blocked = _obstacle_mask(problem, px, py)
    fig, axes = plt.subplots(2 * len(data), windows, figsize=(3.4 * windows, 5.2 * len(data)), squeeze=False)
    for r, (reward, states) in enumerate(data.items()):
        edges = np.linspace(0, states[:, 0].max() + 1, windows + 1)
        for w in range(windows):
            part = states[(states[:, 0] >= edges[w]) & (states[:, 0] < edges[w + 1])]
            ax = axes[2 * r][w]
            ax.hist(part[:, 1 + angle], bins=60, density=True, log=True, color="tab:blue")
            ax.set_title(f"{reward}: steps {edges[w]:,.0f}-{edges[w + 1]:,.0f}", fontsize=8)
            ax.set_xlabel(names[angle], fontsize=8)
            ax = axes[2 * r + 1][w]
            ax.hist2d(part[:, 1 + px], part[:, 1 + py], bins=60, range=extent, cmap="magma", cmin=1)
            if blocked is not None:
                ax.contour(X, Y, blocked, levels=[0.5], colors="tab:cyan", linewidths=0.8)
            ax.set_xlabel(names[px], fontsize=8)
            ax.set_ylabel(names[py], fontsize=8)
            ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _obstacle_mask(problem: Any, px: int, py: int, points: int = 200) -> tuple[Any, Any, Any]:
    """The TTR obstacles on the ``(px, py)`` plane (other dims at the grid's centre), as a 0/1 image."""
    grid = problem.grid
    xs = np.linspace(grid.lower[px], grid.upper[px], points)
    ys = np.linspace(grid.lower[py], grid.upper[py], points)
    X, Y = np.meshgrid(xs, ys)
    if problem.obstacles is None:
        return X, Y, None
    states = np.tile((np.asarray(grid.lower) + np.asarray(grid.upper)) / 2, (X.size, 1))
    states[:, px], states[:, py] = X.ravel(), Y.ravel()
    return X, Y, problem.obstacles.contains(grid.wrap(states), grid).reshape(X.shape).astype(float)
