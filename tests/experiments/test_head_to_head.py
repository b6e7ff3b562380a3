"""head_to_head.md: the recipe against each reward, task by task."""

from pathlib import Path

import pytest

from ttr_experiments.head_to_head import (
    COLUMNS,
    head_to_head_markdown,
    head_to_head_rows,
    write_head_to_head,
)
from ttr_experiments.store import read_results

ROOT = Path(__file__).resolve().parents[2]


def _run(task, reward, seed, curve, algorithm="SAC", stratum="blocked"):
    """A run with success ``curve`` at steps 0, 1000, 2000, ..."""
    return [{"task": task, "reward": reward, "algorithm": algorithm, "seed": seed, "step": 1000 * i, "stratum": stratum,
             "success_rate": success} for i, success in enumerate(curve)]


def test_counts_and_lists_come_from_each_tasks_common_seeds():
    """Task a: the recipe learns and the distance does not; b: the distance ahead and the only one to learn;
    c: the recipe ahead, neither learned; d: neither ever succeeds; e: only the recipe ran (not compared); f: the
    recipe's seed 1 has no distance partner, so only seed 0 counts there (the distance ahead; it peaked at 0.5)."""
    rows = (_run("a", "recipe", 0, [0.0, 1.0, 1.0]) + _run("a", "distance", 0, [0.0, 0.2, 0.0])
            + _run("b", "recipe", 0, [0.0, 0.0, 0.2]) + _run("b", "distance", 0, [0.0, 1.0, 1.0])
            + _run("c", "recipe", 0, [0.0, 1.0, 0.0]) + _run("c", "distance", 0, [1.0, 0.0, 0.0])
            + _run("d", "recipe", 0, [0.0, 0.0, 0.0]) + _run("d", "distance", 0, [0.0, 0.0, 0.0])
            + _run("e", "recipe", 0, [1.0, 1.0, 1.0])
            + _run("f", "recipe", 0, [0.0, 0.0, 0.0]) + _run("f", "recipe", 1, [1.0, 1.0, 1.0])
            + _run("f", "distance", 0, [0.0, 0.5, 0.0]))
    (row,) = head_to_head_rows(rows, "recipe")[("SAC", "blocked")]
    cells = dict(zip(COLUMNS, row, strict=True))
    assert cells["reward"] == "distance" and cells["tasks (seeds)"] == "5 (1)"
    # trapezoid AUCs: a 0.75 vs 0.10, b 0.05 vs 0.75, c 0.50 vs 0.25, d 0 vs 0 (level), f 0 vs 0.25
    assert (cells["recipe's AUC higher"], cells["level"], cells["lower"]) == ("2", "1", "2")
    assert cells["recipe learned, the other did not"] == "`a`"
    assert cells["the other learned, the recipe did not"] == "`b`"
    assert cells["neither ever succeeded"] == "`d`"


def test_the_markdown_has_one_table_per_algorithm_and_stratum_and_none_without_a_recipe(tmp_path):
    rows = (_run("a", "recipe", 0, [0.0, 1.0]) + _run("a", "distance", 0, [0.0, 0.0])
            + _run("o", "recipe", 0, [1.0, 1.0], "PPO", "open") + _run("o", "distance", 0, [1.0, 1.0], "PPO", "open"))
    text = head_to_head_markdown(rows, "recipe")
    assert text.index("#### PPO, open: recipe") < text.index("#### SAC, blocked: recipe")
    assert "| distance | 1 (1) | 0 | 1 | 0 | - | - | - |" in text  # PPO open: level, both learned
    assert write_head_to_head(rows, None, tmp_path) is None
    assert write_head_to_head(_run("a", "recipe", 0, [1.0]), "recipe", tmp_path) is None  # no other reward
    assert write_head_to_head(rows, "recipe", tmp_path).read_text() == text


@pytest.mark.parametrize("name", [p.parent.name for p in sorted((ROOT / "results").glob("*/head_to_head.md"))])
def test_stored_tables_equal_what_the_csv_gives(name):
    """results/<name>/head_to_head.md is head_to_head_markdown() of its results.csv (the recipe named in its titles)."""
    text = (ROOT / "results" / name / "head_to_head.md").read_text()
    recipe = text.split(": ", 1)[1].split(" against", 1)[0]
    assert text == head_to_head_markdown(read_results(ROOT / "results" / name), recipe)
