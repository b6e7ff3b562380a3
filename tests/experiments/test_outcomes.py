"""outcomes.md: how each reward's runs end (goal, collision, time limit), from their last evaluations."""

from pathlib import Path

import pytest

from ttr_experiments.outcomes import outcomes_markdown, timed_out, write_outcomes
from ttr_experiments.store import read_results

ROOT = Path(__file__).resolve().parents[2]


def _run(task, reward, seed, final, stratum="blocked"):
    """A run of two evaluations; only the last (``final``: success, collisions, length) counts."""
    first = {"success_rate": 0.9, "collision_rate": 0.1, "mean_length": 1.0}
    last = dict(zip(("success_rate", "collision_rate", "mean_length"), final, strict=True))
    return [{"task": task, "reward": reward, "algorithm": "PPO", "seed": seed, "step": step, "stratum": stratum,
             **values} for step, values in ((0, first), (1000, last))]


def _row(text, stratum, reward):
    section = text.split(f"#### PPO, {stratum}\n", 1)[1].split("####", 1)[0]
    line = next(line for line in section.splitlines() if line.startswith(f"| {reward} |"))
    return [cell.strip() for cell in line.strip("| ").split(" | ")]


def test_the_last_evaluation_of_each_run_splits_into_goal_collision_and_time_limit():
    """Two runs of a reward that crash or park: the shares are the means of their last evaluations; the
    timeouts are what is neither; the failed-runs columns cover only the runs under one half success."""
    rows = (_run("a", "recipe", 0, (1.0, 0.0, 100.0)) + _run("b", "recipe", 0, (0.0, 0.2, 380.0))
            + _run("a", "distance", 0, (0.2, 0.8, 60.0)) + _run("b", "distance", 0, (0.0, 1.0, 40.0))
            + _run("a", "distance", 0, (1.0, 0.0, 90.0), stratum="open"))
    text = outcomes_markdown(rows, recipe="recipe")
    # recipe: success (1 + 0) / 2, collisions (0 + 0.2) / 2, timeouts (0 + 0.8) / 2; failed: run b alone
    assert _row(text, "blocked", "recipe") == ["recipe", "2", "0.50", "0.10", "0.40", "1", "0.20", "0.80", "380"]
    assert _row(text, "blocked", "distance") == ["distance", "2", "0.10", "0.90", "0.00", "2", "0.90", "0.00", "50"]
    assert _row(text, "open", "distance") == ["distance", "1", "1.00", "0.00", "0.00", "0", "-", "-", "-"]
    blocked = text.split("#### PPO, blocked\n", 1)[1].split("####", 1)[0]
    assert blocked.index("| recipe |") < blocked.index("| distance |")  # the recipe first


def test_rows_without_collision_rates_write_no_file(tmp_path):
    rows = _run("a", "recipe", 0, (1.0, 0.0, 100.0))
    for row in rows:
        del row["collision_rate"]
    assert write_outcomes(rows, "recipe", tmp_path) is None and not (tmp_path / "outcomes.md").exists()


@pytest.mark.parametrize("name", [p.parent.name for p in sorted((ROOT / "results").glob("*/outcomes.md"))])
def test_stored_outcomes_equal_what_the_csv_gives(name):
    """results/<name>/outcomes.md is outcomes_markdown() of its results.csv; the recipe is its first row's reward."""
    text = (ROOT / "results" / name / "outcomes.md").read_text()
    first = next(line for line in text.splitlines() if line.startswith("| ") and not line.startswith(("| reward", "| ---")))
    assert text == outcomes_markdown(read_results(ROOT / "results" / name), first.split(" | ")[0][2:])


@pytest.mark.parametrize(("success", "collisions", "expected"), [
    (0.0, 0.0, True), (0.45, 0.05, True),    # failed and clear of the obstacles: timed out
    (0.45, 0.1, False), (0.0, 1.0, False),  # failed by crashing
    (0.5, 0.0, False), (1.0, 0.0, False),   # not failed (FAILED_BELOW is exclusive)
])
def test_a_run_times_out_when_it_fails_and_stays_clear(success, collisions, expected):
    assert timed_out({"success_rate": str(success), "collision_rate": collisions}) is expected
