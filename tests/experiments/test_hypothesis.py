"""A confirmation's verdict (ttr_experiments.hypothesis): from the unrounded estimate, stored, and its config checked."""

from pathlib import Path

import pytest
import yaml

from ttr_experiments.config import ExperimentConfig, HypothesisSpec
from ttr_experiments.hypothesis import hypothesis_markdown, hypothesis_verdict
from ttr_experiments.store import read_results

ROOT = Path(__file__).resolve().parents[2]
CONFIRMATIONS = ("trap_trpo", "trap_replication")
STORED = (*CONFIRMATIONS, "benchmark", "goal_tied", "goal_reward", "goal_inset")
"""Every experiment whose config states its hypothesis: each verdict as docs/results.md reports it."""
VERDICTS = {"trap_trpo": "not met", "trap_replication": "met", "benchmark": "not met", "goal_tied": "not met",
            "goal_reward": "not met", "goal_inset": "not met"}


def _config(name):
    return ExperimentConfig.model_validate(yaml.safe_load((ROOT / "examples" / "experiments" / f"{name}.yaml").read_text()))


@pytest.mark.parametrize("name", STORED)
def test_the_stored_verdict_is_what_the_csv_gives(name, monkeypatch):
    """results/<name>/hypothesis.md is hypothesis_markdown() of the stored runs and the config's hypothesis, and its
    verdict is the one the results page reports for that test."""
    monkeypatch.chdir(ROOT)  # the config's ttr_config paths are relative to the repository
    config = _config(name)
    stored = (ROOT / "results" / name / "hypothesis.md").read_text()
    assert stored == hypothesis_markdown(read_results(ROOT / "results" / name), config.recipe, config.hypothesis)
    assert stored.rstrip().endswith(f"| {VERDICTS[name]} |")


def test_a_probability_that_rounds_to_the_bar_does_not_reach_it(monkeypatch):
    """TRPO on the twelve traps: statistics.md prints P = 0.75, the unrounded 0.7454 is below the bar of 0.75,
    so the hypothesis is not met, while the lower bound is above 0.5; PPO's 0.7593 meets it."""
    monkeypatch.chdir(ROOT)
    trpo, ppo = (hypothesis_verdict(read_results(ROOT / "results" / name), "recipe", _config(name).hypothesis)
                 for name in CONFIRMATIONS)
    assert "| distance_progress | 12 x 3 | 0.01 [0.00, 0.05] | 1.00 [1.00, 1.00] | 0.75 [0.63, 0.85] |" in (
        ROOT / "results" / "trap_trpo" / "statistics.md").read_text()
    assert round(trpo["probability"], 2) == 0.75 and trpo["probability"] < 0.75 and trpo["lower"] > 0.5
    assert not trpo["met"] and (trpo["tasks"], trpo["seeds"], trpo["algorithm"]) == (12, 3, "TRPO")
    assert ppo["met"] and ppo["probability"] >= 0.75 and ppo["algorithm"] == "PPO"


def test_every_task_as_one_stratum_and_no_runs_yet():
    """stratum left out: the hypothesis is about every task pooled; an algorithm with no runs gives no verdict."""
    rows = read_results(ROOT / "results" / "trap_replication")
    pooled = hypothesis_verdict(rows, "recipe", HypothesisSpec(against="distance_progress"))
    assert pooled["stratum"] == "all" and pooled["tasks"] == 12  # the trap layouts are all of its tasks
    assert hypothesis_verdict(rows, "recipe", HypothesisSpec(against="distance_progress", algorithm="SAC")) is None
    assert "No runs of both rewards yet." in hypothesis_markdown(rows, "recipe",
                                                                 HypothesisSpec(against="distance_progress",
                                                                                algorithm="SAC"), reps=10)


@pytest.mark.parametrize(("change", "message"), [
    ({"hypothesis": {"against": "ttr"}}, r"hypothesis.against: 'ttr' is not another reward of rewards"),
    ({"hypothesis": {"against": "recipe"}}, r"hypothesis.against: 'recipe' is not another reward"),
    ({"hypothesis": {"against": "distance_progress", "at_least": 0.4}}, r"at_least"),
    ({"recipe": None}, r"hypothesis: it is about the recipe; name a recipe"),
    ({"algorithms": {"PPO": {}, "TRPO": {}}}, r"hypothesis.algorithm: the config has 2 algorithms"),
])  # fmt: skip
def test_a_wrong_hypothesis_is_refused_naming_the_field(change, message, monkeypatch):
    monkeypatch.chdir(ROOT)
    raw = yaml.safe_load((ROOT / "examples" / "experiments" / "trap_trpo.yaml").read_text())
    raw.update(change)
    if "algorithms" in change:
        raw.pop("tuning")
        raw["grid"] = None
    with pytest.raises(ValueError, match=message):
        ExperimentConfig.model_validate(raw)


def test_the_results_page_quotes_the_trpo_confirmation_from_its_files():
    """docs/results.md's TRPO bullet: the tuning's choices, the unrounded P and its verdict, the IQMs and final
    successes, the head-to-head counts and the layouts where a seed of the recipe never succeeded are the
    stored files'."""
    from collections import defaultdict

    from ttr_experiments.head_to_head import COLUMNS, head_to_head_rows

    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    bullet = text.split("- **Under TRPO, on the same twelve layouts, ", 1)[1].split("<!-- generated", 1)[0]
    rows = read_results(ROOT / "results" / "trap_trpo")
    verdict = hypothesis_verdict(rows, "recipe", HypothesisSpec(against="distance_progress", stratum="trap"))
    assert (f"P(recipe > distance) = {verdict['probability']:.4f} [{verdict['lower']:.4f}, {verdict['upper']:.4f}]"
            in bullet)
    assert bullet.startswith("just short of the bar**") and "**not met** as fixed" in bullet and not verdict["met"]
    assert f"and {0.75 - verdict['probability']:.3f} short of the bar" in bullet
    choice = (ROOT / "results" / "trap_trpo" / "tuning" / "choice.md").read_text()
    assert "| distance_progress | TRPO | 0.01 (4) | 0.32 (4) | 0.52 (4) | 0.52 (4) | x25 |" in choice
    assert "| recipe | TRPO | 0.14 (4) | 0.37 (4) | 0.69 (4) | 0.63 (4) | x5 |" in choice
    assert "chose x5 for the recipe (mean success AUC 0.69 on the tuning layouts) and x25 for `distance_progress` (0.52)" in bullet
    statistics = (ROOT / "results" / "trap_trpo" / "statistics.md").read_text()
    assert "| recipe | 12 x 3 | 0.41 [0.29, 0.51] | 0.64 [0.56, 0.75] | - | - | 0.99 [0.78, 1.00] | - |" in statistics
    assert "0.75 [0.63, 0.85] | 12 x 3 | 0.03 [0.00, 0.18] |" in statistics
    assert "the IQM success AUC is 0.41 [0.29, 0.51] against 0.01 [0.00, 0.05], the final success 0.99 against 0.03" in bullet
    row = dict(zip(COLUMNS, head_to_head_rows(rows, "recipe")[("TRPO", "trap")][0], strict=True))
    assert (row["reward"], row["recipe's AUC higher"], row["level"], row["lower"]) == ("distance_progress", "11", "1", "0")
    assert row["neither ever succeeded"] == "`trap8022`" and row["the other learned, the recipe did not"] == "-"
    assert len(row["recipe learned, the other did not"].split(", ")) == 7 and "it learned 7 that the distance did not" in bullet
    best = defaultdict(float)
    for r in rows:
        key = (r["task"], r["reward"], r["seed"])
        best[key] = max(best[key], float(r["success_rate"]))
    failed = sorted({task for (task, reward, _), value in best.items() if reward == "recipe" and value == 0})
    assert "on six layouts at least one of the recipe's three seeds never succeeded (" + ", ".join(
        f"`{t}`" for t in failed) + "; on `trap8022` none did)" in bullet and len(failed) == 6
    assert {s for t, w, s in best if (t, w) == ("trap8022", "recipe")} == {0, 1, 2}
    assert all(best[("trap8022", "recipe", seed)] == 0 for seed in (0, 1, 2))
