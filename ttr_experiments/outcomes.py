"""How a reward's runs end: reached the goal, crashed, or ran out of time.

``ttr experiment plot`` writes ``outcomes.md``. Per algorithm and stratum, one row per
reward, from each run's last evaluation (its final ``success_rate``, ``collision_rate`` and
``mean_length``): the mean share of evaluation episodes that reached the goal, that
collided, and that ended neither way (truncated at the time limit: ``1 - success -
collisions``). A second group of columns gives the same for the runs that failed, those whose
final success is below one half, with their mean episode length.

Success alone cannot tell a learner that drives into the obstacle from one that stays clear
of it and never arrives; the two failures call for different fixes (a collision cost against
exploration), which is why the benchmark's pages show them (issue 25: "find out why").
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from ttr_experiments.store import last_evaluations

FAILED_BELOW = 0.5
"""A run whose final success rate is below this counts as failed."""

TIMED_OUT_COLLISIONS = 0.05
"""A failed run whose final collision rate is at most this counts as timed out: it stays clear and never arrives."""


def timed_out(row: dict) -> bool:
    """Whether a run's last evaluation ``row`` ended timing out: failed (:data:`FAILED_BELOW`) with collisions at
    most :data:`TIMED_OUT_COLLISIONS`."""
    return float(row["success_rate"]) < FAILED_BELOW and float(row["collision_rate"]) <= TIMED_OUT_COLLISIONS


def final_evaluations(rows: list[dict]) -> dict[tuple[str, str], dict[str, list[dict]]]:
    """``(algorithm, stratum) -> reward -> [last row of each run]``, runs ordered by task and seed."""
    by_stratum: dict[str, list[dict]] = defaultdict(list)
    for row in rows:
        by_stratum[row.get("stratum") or "all"].append(row)
    groups: dict[tuple[str, str], dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for stratum, stratum_rows in sorted(by_stratum.items()):
        last = last_evaluations(stratum_rows)
        for task, algorithm, reward, seed in sorted(last, key=lambda k: (k[1], k[2], k[0], k[3])):
            groups[(algorithm, stratum)][reward].append(last[(task, algorithm, reward, seed)])
    return groups


def _shares(runs: list[dict]) -> tuple[float, float, float]:
    success = np.array([float(r["success_rate"]) for r in runs])
    collisions = np.array([float(r["collision_rate"]) for r in runs])
    timeouts = np.clip(1.0 - success - collisions, 0.0, 1.0)
    return float(success.mean()), float(collisions.mean()), float(timeouts.mean())


def outcomes_markdown(rows: list[dict], recipe: str | None = None) -> str:
    """The tables of the module docstring, as markdown; the recipe's row first."""
    lines = []
    for (algorithm, stratum), by_reward in sorted(final_evaluations(rows).items()):
        lines += [f"#### {algorithm}, {stratum}", "",
                  "| reward | runs | final success | collisions | timeouts | failed runs (final success < 0.5) "
                  "| their collisions | their timeouts | their episode length (steps) |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for reward in sorted(by_reward, key=lambda r: (r != recipe, r)):
            runs = by_reward[reward]
            failed = [r for r in runs if float(r["success_rate"]) < FAILED_BELOW]
            cells = [reward, str(len(runs)), *(f"{share:.2f}" for share in _shares(runs)), str(len(failed))]
            if failed:
                _, collisions, timeouts = _shares(failed)
                length = np.mean([float(r["mean_length"]) for r in failed])
                cells += [f"{collisions:.2f}", f"{timeouts:.2f}", f"{length:.0f}"]
            else:
                cells += ["-", "-", "-"]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def write_outcomes(rows: list[dict], recipe: str | None, out_dir: Path) -> Path | None:
    """``<out_dir>/outcomes.md``, or None where the rows carry no collision rate."""
    if not rows or any("collision_rate" not in row for row in rows):
        return None
    path = Path(out_dir) / "outcomes.md"
    path.write_text(outcomes_markdown(rows, recipe))
    return path
