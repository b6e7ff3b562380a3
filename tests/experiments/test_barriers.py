"""barriers.md: each reward's success by the layout's distance barrier."""

import pytest

from ttr_experiments.barriers import barriers_markdown, task_barriers


def _rows(task, reward, seed, successes, stratum="blocked"):
    return [{"task": task, "reward": reward, "algorithm": "PPO", "seed": seed, "step": 1000 * k,
             "success_rate": s, "stratum": stratum} for k, s in enumerate(successes)]


def test_rows_are_ordered_by_barrier_and_the_correlation_follows_the_gain():
    """Four tasks whose recipe gain grows with the barrier: rho = 1; the AUCs are the runs' means."""
    rows, barriers = [], {}
    for i, task in enumerate(["d", "c", "b", "a"]):  # barriers 0, 1, 2, 3
        barriers[task] = float(i)
        for seed in (0, 1):
            rows += _rows(task, "recipe", seed, [0.0, 0.2 * i + 0.1 * seed])
            rows += _rows(task, "distance", seed, [0.0, 0.1])
    text = barriers_markdown(rows, "recipe", barriers)
    lines = [line for line in text.splitlines() if line.startswith("| ") and line[2] in "abcd"]
    assert [line.split(" | ")[0][2:] for line in lines] == ["d", "c", "b", "a"]
    # task a: recipe AUCs (0 + 0.6) / 2 = 0.30 and (0 + 0.7) / 2 = 0.35, mean 0.325 -> "0.33 (2)" or "0.32 (2)"
    cells = [cell.strip() for cell in lines[-1].strip("| ").split(" | ")]
    assert cells[:3] == ["a", "blocked", "3.00"]
    assert cells[3] in ("0.33 (2)", "0.32 (2)") and cells[4] == "0.05 (2)"
    assert "recipe minus distance, 4 tasks: Spearman rho = 1.00" in text


def test_tasks_without_a_barrier_are_left_out():
    """An env that reports no distance barrier (the point task) gives no row, and no file."""
    from ttr_experiments.config import ExperimentConfig

    config = ExperimentConfig.model_validate({
        "name": "tiny", "total_steps": 1, "eval_every": 1, "recipe": "r",
        "tasks": {"car": {"env": "batched_car", "kwargs": {"layout": "trap"}, "ttr_config": "examples/car_ttr.yaml"},
                  "point": {"env": "ttr_tasks:TTRPoint-v0", "ttr_config": "examples/point_ttr.yaml"}},
        "rewards": {"r": {"transform": "progress"}}, "algorithms": {"PPO": {}},
    })  # fmt: skip
    found = task_barriers(config, {"car", "point"})
    assert set(found) == {"car"} and found["car"] == pytest.approx(6.5, abs=0.2)
