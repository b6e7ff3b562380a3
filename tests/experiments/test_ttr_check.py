"""The TTR check: one row per TTR that a reward reads, the solver's convergence, and phi over the start area."""

import numpy as np
import pytest
import yaml

from ttr_experiments.config import load_experiment
from ttr_experiments.ttr_check import check_markdown, check_task, main, reads_phi, ttr_groups


def experiment(tmp_path, max_sweeps=None, walls=False):
    return load_experiment(experiment_data(tmp_path, max_sweeps, walls))


def experiment_data(tmp_path, max_sweeps=None, walls=False):
    """The trap layout on a coarse grid, with the recipe (its own model), the paper's ttr, a distance and sparse."""
    ttr_config = yaml.safe_load(open("examples/car_trap_ttr.yaml"))
    ttr_config["grid"]["shape"] = [41, 41, 16]
    ttr_config["model"] = {"name": "dubins", "params": {"speed": 1.0, "max_turn_rate": 1.0}}  # the paper's
    if max_sweeps is not None:
        ttr_config["solver"] = {"name": "semi_lagrangian", "settings": {"max_sweeps": max_sweeps}}
    if walls:  # a closed ring round the start area (x in [-1, 1], y in [-4, -3]): no way out for either model
        ttr_config["obstacles"] += [{"type": "box", "lower": lower, "upper": upper, "dims": [0, 1]} for lower, upper in
                                    (([-1.8, -4.8], [1.8, -4.4]), ([-1.8, -2.6], [1.8, -2.2]),
                                     ([-1.8, -4.8], [-1.4, -2.2]), ([1.4, -4.8], [1.8, -2.2]))]
    (tmp_path / "ttr.yaml").write_text(yaml.safe_dump(ttr_config))
    return {
        "name": "check", "output": str(tmp_path / "out"), "total_steps": 256, "eval_every": 256,
        "tasks": {"trap": {"env": "batched_car", "kwargs": {"layout": "trap"}, "ttr_config": str(tmp_path / "ttr.yaml"),
                           "n_envs": 4}},
        "rewards": {"recipe": {"transform": "progress", "model": {"name": "diff_drive", "params": {"max_speed": 1.0}}},
                    "ttr": {"transform": "ttr"},
                    "distance_progress": {"transform": "distance_progress", "params": {"target": [4.0, 4.0, 0.75]}},
                    "sparse": {"transform": "sparse"}},
        "algorithms": {"PPO": {}},
    }


def test_the_rewards_that_read_phi_are_grouped_by_their_model(tmp_path):
    config = experiment(tmp_path)
    assert [reads_phi(config.rewards[name]) for name in config.rewards] == [True, True, False, False]
    assert ttr_groups(config) == {"diff_drive": ["recipe"], "": ["ttr"]}


def test_a_converged_solve_reads_a_start_phi_above_the_straight_line_bound(tmp_path):
    """Both TTRs converge on the trap layout; the start area's phi is at least the distance to the goal box at the model's
    top speed (1 m/s; the start area is y <= -3, the goal box y >= 3.7) and finite everywhere."""
    rows = check_task(experiment(tmp_path), "trap", samples=64)
    assert [(row["model"], row["rewards"]) for row in rows] == [("diff_drive", "recipe"), ("dubins", "ttr")]
    for row in rows:
        assert row["converged"] and row["start finite"] == 1.0
        assert 6.7 <= row["start phi median"] <= row["start phi p90"] <= row["cap"]
    text = check_markdown(rows)
    assert "0 of 2 solves did not converge." in text and "0 of 2 TTRs are unreachable" in text and "| trap |" in text


def test_a_start_area_walled_in_reads_no_finite_phi_though_the_rewards_read_the_cap(tmp_path):
    """Walls round the start area: the rewards' lookup reads the cap there (a finite number), the check reads
    every start state as unreachable and says so."""
    config = experiment(tmp_path, walls=True)
    rows = check_task(config, "trap", samples=32)
    assert [row["start finite"] for row in rows] == [0.0, 0.0]
    assert all(row["start phi median"] != row["start phi median"] for row in rows)  # NaN: none to take it of
    text = check_markdown(rows)
    assert "2 of 2 TTRs are unreachable from part of the start area: trap (diff_drive, 0.00 reachable), trap " \
           "(dubins, 0.00 reachable)." in text and "| - | - |" in text


def test_a_solve_stopped_at_its_cap_is_reported_unconverged(tmp_path, capsys):
    """max_sweeps=2: both solves stop at the cap; the row says no, the header names them, and the CLI writes
    ttr_check.md into the experiment's output folder."""
    rows = check_task(experiment(tmp_path, max_sweeps=2), "trap", samples=32)
    assert [row["converged"] for row in rows] == [False, False] and all(row["sweeps"] == 2 for row in rows)
    assert "2 of 2 solves did not converge: trap (diff_drive), trap (dubins)." in check_markdown(rows)
    config_path = tmp_path / "check.yaml"
    config_path.write_text(yaml.safe_dump(experiment_data(tmp_path, max_sweeps=2)))
    assert main([str(config_path), "--samples", "32"]) == 0
    assert (tmp_path / "out" / "ttr_check.md").read_text() == capsys.readouterr().out.rstrip("\n") + "\n"


def test_an_unknown_task_is_refused_naming_it(tmp_path, capsys):
    config_path = tmp_path / "check.yaml"
    config_path.write_text(yaml.safe_dump(experiment_data(tmp_path)))
    assert main([str(config_path), "--tasks", "cup4"]) == 2
    assert "--tasks: no task 'cup4'" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["benchmark"])
def test_the_stored_check_covers_every_task_of_its_experiment(name):
    """results/<name>/ttr_check.md has a row per (task, TTR) of the config, and its count line is its rows'."""
    config = load_experiment(f"examples/experiments/{name}.yaml")
    lines = open(f"results/{name}/ttr_check.md").read().splitlines()
    rows = [line.split(" | ") for line in lines if line.startswith("| ") and not line.startswith(("| task", "| ---"))]
    assert sorted({row[0].lstrip("| ") for row in rows}) == sorted(config.tasks)
    assert len(rows) == len(config.tasks) * len(ttr_groups(config))
    unconverged = sum(row[5] == "no" for row in rows)
    assert f"{unconverged} of {len(rows)} solves did not converge" in "\n".join(lines)
    unreachable = sum(float(row[6]) < 1.0 for row in rows)
    assert f"{unreachable} of {len(rows)} TTRs are unreachable from part of the start area" in "\n".join(lines)
    medians = np.array([float(row[7]) for row in rows if float(row[6]) > 0])
    caps = np.array([float(row[9].rstrip(" |")) for row in rows if float(row[6]) > 0])
    assert np.isfinite(medians).all() and (medians > 0).all()
    assert (medians <= caps + 0.05).all()  # an interpolation of node values, none above the largest (rounded)
    if name == "benchmark":  # results.md: the recipe's TTR is reachable from every start state, every solve converged
        recipe = [row for row in rows if row[3] == "recipe"]
        assert len(recipe) == len(config.tasks) and all(row[5] == "yes" and row[6] == "1.00" for row in recipe)


def test_the_results_page_quotes_the_stored_check():
    """docs/results.md's claim is the two count lines of results/benchmark/ttr_check.md, and each unconverged
    solve's start-area median beside the recipe's on the same task, as the file gives them."""
    import re

    page = open("docs/results.md").read()
    claim = " ".join(re.search(r"<!-- claim:ttr-check -->(.*?)<!-- /claim -->", page, re.S).group(1).split())
    text = open("results/benchmark/ttr_check.md").read()
    rows = [line.split(" | ") for line in text.splitlines() if line.startswith("| ") and " | " in line
            and not line.startswith(("| task", "| ---"))]
    unreachable = next(line for line in text.splitlines() if "TTRs are unreachable" in line)
    count = re.search(r"(\d+) of (\d+) solves did not converge", text)
    assert claim.startswith(unreachable.rstrip(".") + "; " + count.group(0))
    for row in rows:
        if row[5] == "no":
            task = row[0].lstrip("| ")
            recipe = next(r for r in rows if r[0] == row[0] and r[2] == "diff_drive")
            assert f"`{task}`" in claim and f"cap of {row[4]} sweeps" in claim
            assert f"phi of {row[7]} s (median), against {recipe[7]} s for the differential drive" in claim
