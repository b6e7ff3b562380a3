"""rliable statistics of an experiment's results (ttr_experiments.statistics)."""

import numpy as np
import pytest

pytest.importorskip("rliable")

from ttr_experiments.statistics import (  # noqa: E402
    improvement_probability,
    iqm,
    score_distribution,
    score_matrices,
    statistics_markdown,
    steps_to_target,
    success_auc,
    write_statistics,
)


def curve(reach: int | None, budget: int = 100, every: int = 10):
    """A run that jumps from 0 to 1 success at step ``reach`` (never for None)."""
    return [(s, 1.0 if reach is not None and s >= reach else 0.0) for s in range(0, budget + 1, every)]


def rows_of(runs):
    """``{(reward, task, seed): points}`` as results.csv rows (PPO, stratum from the task's name)."""
    rows = []
    for (reward, task, seed), points in runs.items():
        for step, success in points:
            rows.append({"task": task, "reward": reward, "algorithm": "PPO", "seed": seed, "step": step,
                         "success_rate": success, "stratum": task.split("_")[0]})
    return rows


def test_auc_and_steps_to_target_have_closed_forms():
    assert success_auc(curve(None)) == 0.0
    assert success_auc([(0, 0.0), (100, 1.0)]) == pytest.approx(0.5)  # a ramp: half the area
    assert success_auc(curve(50)) == pytest.approx(0.5 + 0.05)  # the jump's trapezoid adds half a step
    assert steps_to_target(curve(30)) == pytest.approx(0.3) and steps_to_target(curve(None)) == 1.0


def test_matrices_compare_rewards_on_the_same_runs_only():
    runs = {("a", "open_1", s): curve(20) for s in range(3)} | {("b", "open_1", s): curve(60) for s in range(2)}
    matrices = score_matrices(rows_of(runs))
    assert set(matrices) == {("PPO", "open")}
    assert {r: m.shape for r, m in matrices[("PPO", "open")].items()} == {"a": (2, 1), "b": (2, 1)}


@pytest.mark.slow  # in make test-all; the default run keeps a faster test of the same capability
def test_a_reward_that_learns_sooner_everywhere_is_separated_with_its_interval():
    """Recipe reaches 90 % at 20-40 % of the budget on 6 tasks x 3 seeds, the other at 60-80 % or never."""
    rng = np.random.default_rng(0)
    runs = {}
    for task in [f"blocked_{i}" for i in range(6)]:
        for seed in range(3):
            runs[("recipe", task, seed)] = curve(int(rng.integers(2, 5)) * 10)
            runs[("distance", task, seed)] = curve(None if rng.random() < 0.5 else int(rng.integers(6, 9)) * 10)
            runs[("same", task, seed)] = runs[("recipe", task, seed)]
    text = statistics_markdown(rows_of(runs), "recipe", reps=300)
    line = next(row for row in text.splitlines() if row.startswith("| distance |"))
    p, interval = line.split("|")[5].split("[")
    low = float(interval.split(",")[0])
    assert float(p) == 1.0 and low > 0.5  # every recipe run beats every distance run
    same = next(row for row in text.splitlines() if row.startswith("| same |"))
    assert same.split("|")[5].strip().startswith("0.50")  # identical runs: a coin toss
    assert "### PPO, blocked (6 tasks)" in text and "| distance | 6 x 3 |" in text


def test_a_partial_experiment_compares_each_pair_on_the_runs_it_shares():
    """The recipe has 4 tasks x 2 seeds, another reward only 2 tasks x 1 seed: each row shows its own runs
    and P(recipe > reward) is computed on the 2 x 1 they share."""
    runs = {("recipe", f"open_{i}", s): curve(20) for i in range(4) for s in range(2)}
    runs |= {("late", f"open_{i}", 0): curve(None) for i in range(2)}
    text = statistics_markdown(rows_of(runs), "recipe", reps=200)
    late = next(row for row in text.splitlines() if row.startswith("| late |"))
    assert late.split("|")[2].strip() == "2 x 1" and late.split("|")[6].strip() == "2 x 1"
    assert late.split("|")[5].strip().startswith("1.00")
    assert next(row for row in text.splitlines() if row.startswith("| recipe |")).split("|")[2].strip() == "4 x 2"


def test_plot_writes_the_statistics_and_the_profiles(tmp_path):
    runs = {(r, f"open_{i}", s): curve(reach) for r, reach in (("recipe", 20), ("other", 70))
            for i in range(3) for s in range(3)}
    written = write_statistics(rows_of(runs), "recipe", tmp_path, reps=200)
    assert [p.name for p in written] == ["statistics.md", "performance_profiles.png"]
    assert (tmp_path / "performance_profiles.png").read_bytes()[:4] == b"\x89PNG"


def test_final_success_separates_what_the_auc_does_not_and_the_reverse():
    """A reward that ends at full success late loses on the AUC and ties on final success; one that never
    learns loses on both. The last two columns are the final success's IQM and P(recipe > reward)."""
    runs = {}
    for task in ("trap_1", "trap_2"):
        for seed in range(3):
            runs[("recipe", task, seed)] = curve(20)
            runs[("late", task, seed)] = curve(80)
            runs[("never", task, seed)] = curve(None)
    text = statistics_markdown(rows_of(runs), "recipe", reps=200)
    header = next(row for row in text.splitlines() if row.startswith("| reward |")).split("|")
    assert header[7].strip() == "IQM final success [95 % CI]"
    assert header[8].strip() == "P(recipe > reward), final success [95 % CI]"
    late = next(row for row in text.splitlines() if row.startswith("| late |")).split("|")
    never = next(row for row in text.splitlines() if row.startswith("| never |")).split("|")
    assert late[5].strip().startswith("1.00") and late[8].strip().startswith("0.50")
    assert late[7].strip().startswith("1.00") and never[7].strip().startswith("0.00")
    assert never[5].strip().startswith("1.00") and never[8].strip().startswith("1.00")


def test_the_improvement_probability_is_rliables_to_the_bit():
    """The vectorized Mann-Whitney form equals rliable's per-task SciPy loop exactly: with ties, equal
    columns (0.5), unequal run counts, and NaN (left to rliable)."""
    from rliable import metrics

    rng = np.random.default_rng(0)
    for _ in range(200):
        runs_x, runs_y, tasks = rng.integers(1, 6), rng.integers(1, 6), rng.integers(1, 8)
        x = rng.integers(0, 4, size=(runs_x, tasks)) / 3  # few values: many ties
        y = rng.integers(0, 4, size=(runs_y, tasks)) / 3
        if runs_x == runs_y and rng.random() < 0.3:
            y[:, 0] = x[:, 0]  # rliable's array_equal shortcut
        assert improvement_probability(x, y) == metrics.probability_of_improvement(x, y)
    x = rng.random((3, 4))
    assert improvement_probability(x, x) == 0.5
    assert improvement_probability(np.ones((3, 2)), np.zeros((3, 2))) == 1.0
    with_nan = x.copy()
    with_nan[0, 0] = np.nan
    assert np.isnan(improvement_probability(with_nan, x)) == np.isnan(metrics.probability_of_improvement(with_nan, x))


def test_the_iqm_is_rliables_to_the_bit():
    """The IQM without SciPy's dispatch equals rliable's aggregate_iqm exactly, for any shape and for ints."""
    from rliable import metrics

    rng = np.random.default_rng(1)
    for _ in range(200):
        scores = rng.random((rng.integers(1, 6), rng.integers(1, 9)))
        assert iqm(scores) == metrics.aggregate_iqm(scores)
    assert iqm(np.arange(8).reshape(2, 4)) == metrics.aggregate_iqm(np.arange(8).reshape(2, 4)) == 3.5


def test_the_score_distribution_is_rliables_to_the_bit():
    """The performance profile's share of runs above each threshold equals rliable's score_distributions."""
    from rliable import library

    rng = np.random.default_rng(2)
    thresholds = np.linspace(0.0, 1.0, 41)
    for _ in range(50):
        scores = np.round(rng.random((rng.integers(1, 6), rng.integers(1, 9))), 1)  # ties at the thresholds
        assert np.array_equal(score_distribution(scores, thresholds), library.score_distributions(scores, thresholds))


def test_a_pooled_label_and_other_rewards_add_their_own_statistics_files(tmp_path):
    """With ``pooled``, statistics_pooled.md holds one section over both strata's tasks (6 tasks), after its header,
    while statistics.md keeps a section per stratum (3 tasks each)."""
    from ttr_experiments.statistics import POOLED_HEADER

    runs = {(r, f"{stratum}_{i}", s): curve(reach) for r, reach in (("recipe", 20), ("other", 70))
            for stratum in ("open", "blocked") for i in range(3) for s in range(3)}
    written = write_statistics(rows_of(runs), "recipe", tmp_path, reps=200, pooled="all 6 layouts", others=("other",))
    assert [p.name for p in written] == ["statistics.md", "statistics_other.md", "statistics_pooled.md",
                                         "performance_profiles.png"]
    pooled = (tmp_path / "statistics_pooled.md").read_text()
    assert pooled.startswith(POOLED_HEADER)
    assert "### PPO, all 6 layouts (6 tasks)" in pooled and "### PPO, open" not in pooled
    assert "| other | 6 x 3 |" in pooled
    per_stratum = (tmp_path / "statistics.md").read_text()
    assert "### PPO, open (3 tasks)" in per_stratum and "### PPO, blocked (3 tasks)" in per_stratum
    other = (tmp_path / "statistics_other.md").read_text()  # the other reward's view: P(other > recipe), below 0.5
    assert "| P(other > reward) [95 % CI] |" in other
    recipe_row = next(row for row in other.splitlines() if row.startswith("| recipe |")).split("|")
    assert float(recipe_row[5].split()[0]) < 0.5
