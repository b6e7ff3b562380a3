"""Where the TTR reward helps, by layout geometry: each task's distance barrier beside each reward's success.

``ttr experiment plot`` writes ``barriers.md`` where a task's env reports a
``distance_barrier`` (the car envs, :mod:`ttr_tasks.layout_barrier`: how far a robot that
follows the distance to the goal must climb back up to get out of where that leaves it).
Per algorithm, one row per such task: its stratum, its barrier, and each reward's mean
success AUC (:func:`~ttr_experiments.statistics.success_auc`) over its runs, with their
count. Below, for the recipe against each other reward, Spearman's rank correlation of the
barrier with the recipe's AUC minus the other's, over the tasks both have, and its
two-sided p-value (scipy's t approximation).

The barrier is a property of the geometry alone, known before any run, so it can define a
stratum chosen in advance (the benchmark's ``trap`` and ``no_trap``); a correlation found on
tasks already run is exploratory, and the statistics of a fresh stratified set confirm it
or not (``statistics.md``).
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from ttr_experiments.config import ExperimentConfig
from ttr_experiments.statistics import run_scores


def task_barriers(config: ExperimentConfig, tasks: set[str]) -> dict[str, float]:
    """``task -> distance barrier (m)`` for the tasks whose env reports one."""
    from ttr_experiments.envs import task_attribute

    found = {}
    for task in sorted(tasks):
        if task in config.tasks:
            barrier = task_attribute(config.tasks[task], "distance_barrier")
            if barrier is not None:
                found[task] = float(barrier)
    return found


def barriers_markdown(rows: list[dict], recipe: str, barriers: dict[str, float]) -> str:
    """The tables of the module docstring, as markdown."""
    from scipy import stats

    aucs: dict[str, dict[str, dict[str, list[float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    strata: dict[str, str] = {}
    for (algorithm, stratum), by_reward in run_scores(rows, "auc").items():
        for reward, scores in by_reward.items():
            for (task, _seed), score in scores.items():
                if task in barriers:
                    aucs[algorithm][task][reward].append(score)
                    strata[task] = stratum
    lines = []
    for algorithm in sorted(aucs):
        by_task = aucs[algorithm]
        rewards = sorted({r for task in by_task.values() for r in task}, key=lambda r: (r != recipe, r))
        lines += [f"#### {algorithm}: mean success AUC (runs) of each reward, by the layout's distance barrier", "",
                  "| task | stratum | barrier (m) | " + " | ".join(rewards) + " |",
                  "| --- | --- | --- | " + " | ".join("---" for _ in rewards) + " |"]
        order = sorted(by_task, key=lambda t: (barriers[t], t))
        for task in order:
            cells = [f"{np.mean(by_task[task][r]):.2f} ({len(by_task[task][r])})" if by_task[task].get(r) else "-"
                     for r in rewards]
            lines.append(f"| {task} | {strata[task]} | {barriers[task]:.2f} | " + " | ".join(cells) + " |")
        lines.append("")
        for other in rewards[1:] if rewards and rewards[0] == recipe else []:
            shared = [t for t in order if by_task[t].get(recipe) and by_task[t].get(other)]
            if len(shared) < 3:
                continue
            gain = [np.mean(by_task[t][recipe]) - np.mean(by_task[t][other]) for t in shared]
            rho, p = stats.spearmanr([barriers[t] for t in shared], gain)
            lines.append(f"- barrier against {recipe} minus {other}, {len(shared)} tasks: Spearman rho = "
                         f"{rho:.2f} (p = {p:.3f})")
        lines.append("")
    return "\n".join(lines)


def write_barriers(config: ExperimentConfig, rows: list[dict], out_dir: Path) -> Path | None:
    """``<out_dir>/barriers.md``, or None where no task reports a barrier or the config names no recipe."""
    barriers = task_barriers(config, {row["task"] for row in rows})
    if not barriers or config.recipe is None:
        return None
    path = Path(out_dir) / "barriers.md"
    path.write_text(barriers_markdown(rows, config.recipe, barriers))
    return path
