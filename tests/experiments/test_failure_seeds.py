"""examples/experiments/failure_seeds.py: the pre-registered reading of failure_seeds.yaml, and its scale check."""

import importlib.util
from pathlib import Path

import pytest

from ttr_experiments.store import read_results

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def reading():
    spec = importlib.util.spec_from_file_location("failure_seeds", ROOT / "examples" / "experiments" / "failure_seeds.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(ROOT)  # the script reads paths relative to the repository root
        yield module


def test_the_failure_seeds_reading_is_what_its_results_give(reading):
    """results/failure_seeds/reading.md is reading_markdown() of the stored evaluation rows, with the config's
    recipe and candidates, over the full grid (7 layouts x 3 seeds per reward)."""
    from ttr_experiments.config import load_experiment

    config = load_experiment(ROOT / "examples" / "experiments" / "failure_seeds.yaml")
    rows = read_results(ROOT / "results" / "failure_seeds")
    text = (ROOT / "results" / "failure_seeds" / "reading.md").read_text()
    assert text == reading.reading_markdown(rows, config.recipe, list(config.statistics_for))
    for reward in config.rewards:
        assert f"| {reward} | 21 |" in text, reward


def _final_rows(reward, finals, task="t"):
    """Evaluation rows of one reward: per seed a first evaluation at 0 and a last one ``(success, collisions)``."""
    rows = []
    for seed, (success, collisions) in enumerate(finals):
        for step, (s, c) in ((0, (0.0, 0.0)), (1000, (success, collisions))):
            rows.append({"algorithm": "PPO", "stratum": "x", "task": task, "reward": reward, "seed": seed, "step": step,
                         "success_rate": s, "collision_rate": c, "mean_length": 10.0, "wall_s": 1.0})
    return rows


def test_the_failure_seeds_reading_applies_the_preregistered_rule(reading):
    """Timed out is final success below one half with collisions at most 0.05; a candidate is promising with at most half
    the recipe's timeouts (rounded down) and P(candidate > recipe) >= 0.5; none is judged under 3 recipe timeouts."""
    stuck, solved, crashed = (0.0, 0.0), (1.0, 0.0), (0.0, 0.5)
    rows = (_final_rows("recipe", [stuck] * 5 + [solved]) + _final_rows("good", [stuck] * 2 + [solved] * 4)
            + _final_rows("crashes", [crashed] * 6) + _final_rows("slow", [stuck] * 3 + [solved] * 3))
    verdict, *table = reading.reading_markdown(rows, "recipe", ["good", "crashes", "slow"]).splitlines()
    assert verdict.startswith("recipe: 5 of 6 runs timed out; the failures recur")
    lines = {line.split(" | ")[0].strip("| "): line for line in table}
    assert lines["recipe"] == "| recipe | 6 | 5 | t s0, t s1, t s2, t s3, t s4 | - | - |"
    assert lines["good"].endswith("| 2 | t s0, t s1 | 0.75 | yes |")  # (20 wins + 14 ties / 2) / 36 pairs
    assert lines["crashes"].endswith("| 0 | - | 0.42 | no |")  # no timeouts, but (30 ties / 2) / 36 in AUC
    assert lines["slow"].endswith("| 3 | t s0, t s1, t s2 | 0.67 | no |")  # (15 + 18 / 2) / 36, but 3 > 5 // 2
    lucky = _final_rows("recipe", [stuck] * 2 + [solved] * 4) + _final_rows("good", [solved] * 6)
    text = reading.reading_markdown(lucky, "recipe", ["good"])
    assert "fewer than 3: the benchmark's were a seed's luck" in text and text.rstrip().endswith("| - |")


def test_the_scale_check_swaps_the_factors_the_tunings_chose(reading):
    """The check runs the recipe at the inset's tuned factor and the inset at the recipe's, as tuning/choice.md gives
    them (x25 and x5: the check is only a check if they differ)."""
    factors = reading.tuned_factors()
    assert set(factors) == {r["reward"] for r in read_results(ROOT / "results" / "failure_seeds")}
    assert reading.swapped_arms() == [("recipe", factors["recipe_inset"]), ("recipe_inset", factors["recipe"])]
    assert factors["recipe"] != factors["recipe_inset"]


def test_the_stored_scale_check_is_what_its_runs_give(reading):
    """results/failure_seeds/scale_check/scale_check.md is check_markdown() of the grid's two arms at their tuned
    factors and of the check's runs at the swapped ones, each with the grid's three seeds."""
    out = ROOT / "results" / "failure_seeds"
    check_rows = read_results(out / "scale_check")
    swapped = reading.swapped_arms()
    tuned = reading.tuned_factors()
    arms = [(reward, tuned[reward], "the grid (its tuned factor)", read_results(out)) for reward, _ in swapped]
    arms += [(reward, factor, "swapped", check_rows) for reward, factor in swapped]
    text = (out / "scale_check" / "scale_check.md").read_text()
    assert text == reading.check_markdown(arms)
    assert {(r["reward"], int(r["seed"])) for r in check_rows} == {(w, s) for w, _ in swapped for s in (3, 4, 5)}
    for line in text.splitlines()[2:]:
        assert len(line.split(" | ")[3].split(", ")) == 3, line
    grid_scale = {(r["reward"], int(r["seed"])): float(r["scale"]) for r in read_results(out) if r["task"] == "trap3004"}
    for row in check_rows:  # the same reward at the other factor: its scale times the factors' ratio
        ratio = dict(swapped)[row["reward"]] / tuned[row["reward"]]
        assert float(row["scale"]) == pytest.approx(grid_scale[(row["reward"], int(row["seed"]))] * ratio, rel=0.02)


def test_the_stored_small_scale_reading_is_what_its_runs_give(reading):
    """results/failure_seeds/recipe_x5/reading.md is reading_markdown() of the grid's recipe and the recipe at the
    inset's factor (its scale a fifth of the grid's run by run) on every grid layout and seed."""
    out = ROOT / "results" / "failure_seeds"
    sweep = read_results(out / "recipe_x5")
    rows = reading.small_scale_rows(read_results(out), sweep)
    assert (out / "recipe_x5" / "reading.md").read_text() == reading.reading_markdown(rows, "recipe", [reading.SMALL])
    grid = {(r["task"], int(r["seed"])): float(r["scale"]) for r in rows if r["reward"] == "recipe"}
    assert {(r["task"], int(r["seed"])) for r in sweep} == set(grid) and len(grid) == 21
    ratio = dict(reading.swapped_arms())["recipe"] / reading.tuned_factors()["recipe"]
    for row in sweep:
        assert float(row["scale"]) == pytest.approx(grid[(row["task"], int(row["seed"]))] * ratio, rel=0.02)
