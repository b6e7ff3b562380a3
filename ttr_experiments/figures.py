"""The paper's figures from an experiment's results, and a summary table.

* ``learning_curves.png`` (Figs. 3 and 4): success rate against environment steps, one
  panel per task and algorithm, one line per reward (mean over seeds, band: min to max).
* ``ttr_<task>.png`` (Fig. 1): TTR slices at four angles with the goal and the start area.
* ``visits_<task>_<algorithm>.png`` (Fig. 5): where training went, per reward and window of
  steps: a heatmap of the visited positions and the log-density of the angle.
* ``summary.md``: steps to 90 % success and final success per (task, algorithm, reward).
* ``barriers.md``: each reward's success by the layout's distance barrier, where the tasks'
  envs report one (:mod:`ttr_experiments.barriers`).
* ``outcomes.md``: how each reward's runs end, goal, collision or time limit
  (:mod:`ttr_experiments.outcomes`).
* ``head_to_head.md``: the recipe against each reward, task by task (:mod:`ttr_experiments.head_to_head`).
* ``hypothesis.md``: where the config states a ``hypothesis``, its verdict from the unrounded estimate
  (:mod:`ttr_experiments.hypothesis`).
* ``curves.md`` and ``lengths.md``: the success rate and the mean episode length at every
  evaluation, one column per (task, algorithm, reward).
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ttr_experiments.config import ExperimentConfig
from ttr_experiments.store import last_evaluations, read_results

SUCCESS_TARGET = 0.9


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def curves(rows: list[dict], column: str = "success_rate") -> dict[tuple[str, str, str], dict[int, list[float]]]:
    """``(task, algorithm, reward) -> {step: [column per seed]}`` (the success rate by default)."""
    table: dict[tuple[str, str, str], dict[int, list[float]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        table[(row["task"], row["algorithm"], row["reward"])][row["step"]].append(row[column])
    return table


def summarize(rows: list[dict]) -> list[dict[str, Any]]:
    """Per (task, algorithm, reward): seeds, steps until the mean success first reaches 90 %
    (and for each seed, None where it never did), final mean success and final collision
    rate (at each run's last evaluation)."""
    table = curves(rows)
    last = last_evaluations(rows)
    summary = []
    for (task, algorithm, reward), by_step in sorted(table.items()):
        finals = [r for k, r in last.items() if k[:3] == (task, algorithm, reward)]
        complete = {step: v for step, v in by_step.items() if len(v) == len(finals)}
        reached = next((step for step in sorted(complete) if np.mean(complete[step]) >= SUCCESS_TARGET), None)
        per_seed = []
        for key in sorted(last):
            if key[:3] != (task, algorithm, reward):
                continue
            steps = sorted((r["step"], r["success_rate"]) for r in rows
                           if (r["task"], r["algorithm"], r["reward"], int(r["seed"])) == key)
            per_seed.append(next((step for step, rate in steps if rate >= SUCCESS_TARGET), None))
        summary.append({
            "task": task, "algorithm": algorithm, "reward": reward, "seeds": len(finals),
            "steps_to_90_per_seed": per_seed,
            "steps": max(r["step"] for r in finals),
            "steps_to_90": reached,
            "final_success": float(np.mean([r["success_rate"] for r in finals])),
            "final_collision": float(np.mean([r["collision_rate"] for r in finals])),
        })  # fmt: skip
    return summary


def summary_markdown(summary: list[dict[str, Any]]) -> str:
    """The summary as a Markdown table."""
    lines = ["| task | algorithm | reward | seeds | steps | steps to 90 % (mean curve) | each seed | final success "
             "| final collisions |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for s in summary:
        reached = f"{s['steps_to_90']:,}" if s["steps_to_90"] is not None else "not reached"
        each = ", ".join("-" if v is None else f"{v / 1000:.0f}k" for v in s.get("steps_to_90_per_seed", []))
        lines.append(f"| {s['task']} | {s['algorithm']} | {s['reward']} | {s['seeds']} | {s['steps']:,} | {reached} | "
                     f"{each} | {s['final_success']:.2f} | {s['final_collision']:.2f} |")
    return "\n".join(lines) + "\n"


def curves_markdown(rows: list[dict], column: str = "success_rate", digits: int = 2) -> str:
    """The learning curves as a Markdown table: one row per evaluation step, one column per
    (task, algorithm, reward), ``column`` (the success rate by default; ``"mean_length"``
    for the episode length) at that step, the mean over seeds."""
    table = curves(rows, column)
    keys = sorted(table)
    steps = sorted({step for by_step in table.values() for step in by_step})
    many_tasks = len({k[0] for k in keys}) > 1 or len({k[1] for k in keys}) > 1
    names = ["/".join(k) if many_tasks else k[2] for k in keys]
    lines = ["| steps | " + " | ".join(names) + " |", "| --- |" + " --- |" * len(keys)]
    for step in steps:
        cells = [f"{np.mean(table[k][step]):.{digits}f}" if step in table[k] else "" for k in keys]
        lines.append(f"| {step:,} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_learning_curves(rows: list[dict], path: Path) -> Path:
    """Success rate against steps, a panel per (task, algorithm), a line per reward."""
    plt = _pyplot()
    table = curves(rows)
    tasks = sorted({k[0] for k in table})
    algorithms = sorted({k[1] for k in table})
    rewards = sorted({k[2] for k in table})
    palette = plt.cm.tab10 if len(rewards) <= 10 else plt.cm.tab20  # tab20 pairs light and dark shades
    colors = {r: palette(i % palette.N) for i, r in enumerate(rewards)}
    fig, axes = plt.subplots(len(tasks), len(algorithms), figsize=(5 * len(algorithms), 3.6 * len(tasks)),
                             squeeze=False, sharey=True)
    for i, task in enumerate(tasks):
        for j, algorithm in enumerate(algorithms):
            ax = axes[i][j]
            if not any((task, algorithm, reward) in table for reward in rewards):
                ax.set_visible(False)  # this task was not run with this algorithm
                continue
            ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x / 1000:.0f}k"))
            for reward in rewards:
                by_step = table.get((task, algorithm, reward))
                if not by_step:
                    continue
                steps = np.array(sorted(by_step))
                values = [by_step[s] for s in steps]
                mean = np.array([np.mean(v) for v in values])
                ax.plot(steps, mean, color=colors[reward], label=f"{reward} ({len(values[0])})")
                ax.fill_between(steps, [min(v) for v in values], [max(v) for v in values], color=colors[reward],
                                alpha=0.15)
            ax.axhline(SUCCESS_TARGET, color="grey", linewidth=0.6, linestyle=":")
            ax.set_title(f"{task}, {algorithm}")
            ax.set_xlabel("environment steps")
            ax.set_ylim(-0.03, 1.03)
            if j == 0:
                ax.set_ylabel("success rate")
            ax.legend(fontsize=7, loc="upper left", title="reward (seeds)", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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
    plt = _pyplot()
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


def plot_experiment(config: ExperimentConfig, out_dir: Path) -> list[Path]:
    """Write every figure, ``summary.md`` and ``curves.md`` into ``out_dir``, and refresh the
    generated blocks of the config's ``pages``; returns the paths written."""
    out_dir = Path(out_dir)
    written = []
    if config.tuning is not None and (out_dir / "tuning" / "runs").is_dir():
        from ttr_experiments.tuning import FOLDER, write_choice

        written.append(write_choice(config, out_dir, read_results(out_dir / FOLDER)))
    rows = read_results(out_dir)
    written.append(plot_learning_curves(rows, out_dir / "learning_curves.png"))
    summary = summarize(rows)
    (out_dir / "summary.md").write_text(summary_markdown(summary))
    written.append(out_dir / "summary.md")
    (out_dir / "curves.md").write_text(curves_markdown(rows))
    (out_dir / "lengths.md").write_text(curves_markdown(rows, "mean_length", 0))
    written += [out_dir / "curves.md", out_dir / "lengths.md"]
    for task in sorted({r["task"] for r in rows}):
        ttr_figure = plot_ttr(config, task, out_dir / f"ttr_{task}.png")
        if ttr_figure is None:
            continue  # the slice and visit figures need a position pair and an angle
        written.append(ttr_figure)
        for algorithm in sorted({r["algorithm"] for r in rows if r["task"] == task}):
            rewards = sorted({r["reward"] for r in rows if r["task"] == task and r["algorithm"] == algorithm})
            path = plot_visits(out_dir, config, task, algorithm, rewards, out_dir / f"visits_{task}_{algorithm}.png")
            if path is not None:
                written.append(path)
    from ttr_experiments.barriers import write_barriers

    barriers = write_barriers(config, rows, out_dir)
    if barriers is not None:
        written.append(barriers)
    from ttr_experiments.outcomes import write_outcomes

    outcomes = write_outcomes(rows, config.recipe, out_dir)
    if outcomes is not None:
        written.append(outcomes)
    from ttr_experiments.head_to_head import write_head_to_head

    head_to_head = write_head_to_head(rows, config.recipe, out_dir)
    if head_to_head is not None:
        written.append(head_to_head)
    if config.recipe is not None:
        try:
            from ttr_experiments.statistics import write_statistics

            written += write_statistics(rows, config.recipe, out_dir, pooled=config.pooled_statistics,
                                        others=tuple(config.statistics_for))
            if config.hypothesis is not None:
                from ttr_experiments.hypothesis import write_hypothesis

                written.append(write_hypothesis(rows, config.recipe, config.hypothesis, out_dir))
        except ImportError as exc:
            print(f"statistics.md not written: it needs rliable ({exc}); pip install \"ttr-shaping[stats]\"")
    from ttr_experiments.pages import refresh_page

    for page in config.pages:
        if refresh_page(Path(page), Path(".")):
            written.append(Path(page))
    return written
