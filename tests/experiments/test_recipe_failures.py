"""examples/experiments/recipe_failures.py: the diagnosis of the recipe's timed-out runs, and its pilot."""

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "results" / "recipe_failures"


@pytest.fixture(scope="module")
def study(monkeypatch_module):
    spec = importlib.util.spec_from_file_location("recipe_failures", ROOT / "examples" / "experiments" / "recipe_failures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(ROOT)  # the study reads and writes paths relative to the repository root
        yield patch


def _diagnosed():
    rows = [line.strip("| \n").split(" | ") for line in (OUT / "diagnosis.md").read_text().splitlines()[2:]]
    return [(row[0], int(row[2]), row[1]) for row in rows]


def test_the_diagnosed_runs_are_every_timed_out_recipe_run_of_the_benchmark(study):
    """The rule (final success < 0.5, collisions <= 0.05) applied to the stored benchmark gives the table's runs."""
    assert _diagnosed() == study.timed_out_runs() and len(_diagnosed()) >= 5


def test_each_rerun_reproduces_its_stored_benchmark_run():
    """Training is deterministic on the CPU: every evaluation of a rerun equals the stored run's, so the
    diagnosis's states are those of the runs the benchmark counted."""
    for task, seed, _ in _diagnosed():
        name = f"{task}__recipe__PPO__s{seed}.csv"
        rerun = list(csv.DictReader(open(OUT / "reruns" / "runs" / name)))
        stored = list(csv.DictReader(open(ROOT / "results" / "benchmark" / "runs" / name)))
        columns = ("step", "success_rate", "collision_rate", "mean_length")
        assert [[r[c] for c in columns] for r in rerun] == [[r[c] for c in columns] for r in stored], name


def test_the_diagnosis_table_is_what_its_stored_states_give(study):
    near_goal = dict(np.load(OUT / "near_goal.npz"))
    text = study.diagnosis_markdown(_diagnosed(), OUT / "reruns", near_goal)
    assert (OUT / "diagnosis.md").read_text() == text
    for task, seed, _ in _diagnosed():  # the stored states are what the table says: all within 1 m of the goal
        near = near_goal[f"{task}__recipe__PPO__s{seed}__near"]
        assert near.shape[1] == 3 and (np.hypot(near[:, 0] - 4, near[:, 1] - 4) < 1.0).all()


def test_the_pilot_trained_on_tuning_layouts_only(study):
    """Exploratory runs must not touch an evaluated layout: every task of the pilot is a tuning task."""
    config = study.experiment()
    tasks = {row["task"] for row in csv.DictReader(open(OUT / "results.csv"))}
    assert tasks == set(study.PILOT_TASKS) and tasks <= set(config.tuning.tasks)
    rewards = {row["reward"] for row in csv.DictReader(open(OUT / "results.csv"))}
    assert rewards == {"recipe", *study.VARIANTS}


def _sac_rows():
    lines = (OUT / "diagnosis_sac.md").read_text().splitlines()[2:]
    return [line.strip("| \n").split(" | ") for line in lines]


def test_the_sac_diagnosis_holds_timed_out_recipe_runs_each_with_its_distance_twin(study):
    """Every SAC recipe row is a run the rule (final < 0.5, collisions <= 0.05) calls timed out, in the rule's
    order, and the next row is ``distance_progress`` on the same layout and seed."""
    rows = _sac_rows()
    assert len(rows) >= 6 and len(rows) % 2 == 0
    recipe, twins = rows[0::2], rows[1::2]
    diagnosed = [(r[0], int(r[2]), r[1]) for r in recipe]
    rule = study.timed_out_runs("SAC")
    assert all(r[3] == "recipe" for r in recipe) and all(t[3] == "distance_progress" for t in twins)
    assert [(t[0], t[2]) for t in twins] == [(r[0], r[2]) for r in recipe]
    assert set(diagnosed) <= set(rule) and diagnosed == [run for run in rule if run in diagnosed]


def test_the_sac_diagnosis_table_is_what_its_stored_states_give(study):
    near_goal = dict(np.load(OUT / "near_goal_sac.npz"))
    assert (OUT / "diagnosis_sac.md").read_text() == study.sac_diagnosis_markdown(near_goal)
    for key, near in near_goal.items():  # the stored states are what the columns read: all within 2 m
        if key.endswith("__near"):
            assert near.shape[1] == 3 and (np.hypot(near[:, 0] - 4, near[:, 1] - 4) < study.SAC_NEAR_M).all()
    stored = {f"{r[0]}__{r[3]}__SAC__s{r[2]}": float(r[4]) for r in _sac_rows()}
    for run_id, final in stored.items():  # the final success column is the stored run's last evaluation
        rows = list(csv.DictReader(open(ROOT / "results" / "benchmark" / "runs" / f"{run_id}.csv")))
        assert final == round(float(rows[-1]["success_rate"]), 2)


def test_the_inset_headings_table_is_what_its_stored_states_give_for_every_run_of_the_grid(study):
    """results/goal_inset/arrival_headings.md is arrival_headings_markdown() of in_box.npz, which holds every run of
    goal_inset's evaluation grid (12 layouts x 3 rewards x 3 seeds), each box state inside the position box."""
    stored = dict(np.load(ROOT / "results" / "goal_inset" / "in_box.npz"))
    assert (ROOT / "results" / "goal_inset" / "arrival_headings.md").read_text() == study.arrival_headings_markdown(stored)
    runs = {p.stem for p in (ROOT / "results" / "goal_inset" / "runs").glob("*.done")}
    assert {key.rsplit("__", 1)[0] for key in stored} == runs and len(runs) == 108
    for key, value in stored.items():
        if key.endswith("__box"):
            assert ((value[:, :2] >= study.GOAL_LOWER[:2]) & (value[:, :2] <= study.GOAL_UPPER[:2])).all()
        if key.endswith("__near"):
            assert 0 <= int(value) <= int(stored[key.replace("__near", "__late")])


def test_failure_seeds_trains_on_the_layouts_of_the_timed_out_runs_with_fresh_seeds_and_the_benchmarks_specs(study):
    """examples/experiments/failure_seeds.yaml: its evaluated layouts are those of the rule's runs (chosen by the rule
    alone, in its order), its seeds are none of the benchmark's, and each task and the recipe are the benchmark's."""
    import yaml

    from ttr_experiments.config import load_experiment

    config = load_experiment(ROOT / "examples" / "experiments" / "failure_seeds.yaml")
    benchmark = load_experiment(ROOT / "examples" / "experiments" / "benchmark.yaml")
    (grid,) = yaml.safe_load((ROOT / "examples" / "experiments" / "failure_seeds.yaml").read_text())["grid"]
    assert grid["tasks"] == list(dict.fromkeys(task for task, _, _ in study.timed_out_runs()))
    assert not set(grid["seeds"]) & set(benchmark.seeds) and len(grid["seeds"]) >= 3
    for task in [*grid["tasks"], *config.tuning.tasks]:
        assert config.tasks[task] == benchmark.tasks[task], task
    assert config.rewards["recipe"] == benchmark.rewards["recipe"]
    assert config.tuning == benchmark.tuning

