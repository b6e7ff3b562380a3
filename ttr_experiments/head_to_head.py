"""The recipe against each other reward, layout by layout: where it is ahead, where it learned alone.

``ttr experiment plot`` writes ``head_to_head.md`` where the config names a recipe. Per
algorithm and stratum, one row for each other reward, over the tasks where both rewards have
runs on a common seed (each task's scores are means over those seeds):

* how many tasks have the recipe's success AUC (:func:`~ttr_experiments.statistics.success_auc`)
  higher, level (equal to two decimals, as the tables print them) or lower;
* the tasks the recipe learned and the other did not: a mean final success of at least one
  half against below it (the threshold of ``outcomes.md``), and the reverse;
* the tasks where neither reward succeeded in any evaluation episode of any run.

The statistics (``statistics.md``) say how sure a difference is; this table says where it
comes from, and it grows with a grid that runs one seed at a time, with no prose to rewrite.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from ttr_experiments.outcomes import FAILED_BELOW
from ttr_experiments.statistics import run_scores

COLUMNS = ("reward", "tasks (seeds)", "recipe's AUC higher", "level", "lower", "recipe learned, the other did not",
           "the other learned, the recipe did not", "neither ever succeeded")


def _best(rows: list[dict]) -> dict[tuple, float]:
    """``(algorithm, reward, task, seed) -> the run's highest success rate``."""
    best: dict[tuple, float] = defaultdict(float)
    for row in rows:
        key = (row["algorithm"], row["reward"], row["task"], row["seed"])
        best[key] = max(best[key], float(row["success_rate"]))
    return best


def _names(tasks: list[str]) -> str:
    return ", ".join(f"`{task}`" for task in tasks) if tasks else "-"


def head_to_head_rows(rows: list[dict], recipe: str) -> dict[tuple[str, str], list[list[str]]]:
    """``(algorithm, stratum) -> table rows`` (:data:`COLUMNS`), one per reward other than ``recipe``."""
    auc, final, best = run_scores(rows, "auc"), run_scores(rows, "final"), _best(rows)
    tables = {}
    for (algorithm, stratum), by_reward in sorted(auc.items()):
        if recipe not in by_reward:
            continue
        table = []
        for other in sorted(r for r in by_reward if r != recipe):
            common = defaultdict(list)  # task -> the seeds both rewards ran
            for task, seed in sorted(set(by_reward[recipe]) & set(by_reward[other])):
                common[task].append(seed)
            if not common:
                continue
            counts, learned, lost, neither = [0, 0, 0], [], [], []
            for task, seeds in sorted(common.items()):
                mine, theirs = (round(float(np.mean([by_reward[r][(task, s)] for s in seeds])), 2)
                                for r in (recipe, other))
                counts[0 if mine > theirs else 1 if mine == theirs else 2] += 1
                mine_final, their_final = (float(np.mean([final[(algorithm, stratum)][r][(task, s)] for s in seeds]))
                                           for r in (recipe, other))
                if mine_final >= FAILED_BELOW > their_final:
                    learned.append(task)
                elif their_final >= FAILED_BELOW > mine_final:
                    lost.append(task)
                if all(best[(algorithm, r, task, s)] == 0.0 for r in (recipe, other) for s in seeds):
                    neither.append(task)
            seeds = sorted({len(s) for s in common.values()})
            table.append([other, f"{len(common)} ({'-'.join(map(str, seeds))})", *map(str, counts), _names(learned),
                          _names(lost), _names(neither)])
        if table:
            tables[(algorithm, stratum)] = table
    return tables


def head_to_head_markdown(rows: list[dict], recipe: str) -> str:
    """The tables of the module docstring, as markdown."""
    lines = []
    for (algorithm, stratum), table in head_to_head_rows(rows, recipe).items():
        lines += [f"#### {algorithm}, {stratum}: {recipe} against each reward, task by task", "",
                  "| " + " | ".join(COLUMNS) + " |", "| " + " | ".join("---" for _ in COLUMNS) + " |",
                  *("| " + " | ".join(row) + " |" for row in table), ""]
    return "\n".join(lines)


def write_head_to_head(rows: list[dict], recipe: str | None, out_dir: Path) -> Path | None:
    """``<out_dir>/head_to_head.md``, or None where the config names no recipe or no reward meets it."""
    if recipe is None or not head_to_head_rows(rows, recipe):
        return None
    path = Path(out_dir) / "head_to_head.md"
    path.write_text(head_to_head_markdown(rows, recipe))
    return path
