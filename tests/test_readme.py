"""The README's `ttr solve` transcript is what the command prints (times and paths aside)."""

import re
from pathlib import Path

import pytest

from ttr_core.cli.main import main

ROOT = Path(__file__).resolve().parents[1]


def _normalize(text):
    return [re.sub(r"in \d+\.\d+ s: \S+", "in <time> s: <path>", line) for line in text.strip().splitlines()]


def test_readme_transcript_is_the_real_output(tmp_path, capsys, monkeypatch):
    """Two `ttr solve examples/dubins.yaml` runs print the README's lines: the solve, then the cache hit."""
    monkeypatch.chdir(ROOT)
    readme = (ROOT / "README.md").read_text()
    block = readme.split("```console\n", 1)[1].split("```", 1)[0]
    runs = [part for part in block.split("$ ttr solve examples/dubins.yaml\n") if part.strip()]
    assert len(runs) == 2
    for expected in runs:
        assert main(["solve", "examples/dubins.yaml", "--cache-dir", str(tmp_path)]) == 0
        assert _normalize(capsys.readouterr().out) == _normalize(expected)


def test_changelog_uses_the_four_sections_in_order():
    """Every release in CHANGELOG.md has Breaking changes, New features, Bug fixes, Deprecations, in that order."""
    text = (ROOT / "CHANGELOG.md").read_text()
    releases = re.split(r"^## ", text, flags=re.M)[1:]
    assert releases
    for release in releases:
        sections = re.findall(r"^### (.+)$", release, flags=re.M)
        assert sections == ["Breaking changes", "New features", "Bug fixes", "Deprecations"], release.splitlines()[0]


def _claim(readme: str, name: str) -> str:
    text = readme.split(f"<!-- claim:{name} -->", 1)[1].split("<!-- /claim -->", 1)[0]
    return " ".join(text.split())


def test_readme_claims_are_what_the_stored_results_give():
    """The README's 'where it helps / where it does not' sentences, rebuilt from results/paper/results.csv."""
    from ttr_experiments.figures import summarize
    from ttr_experiments.store import read_results

    rows = read_results(ROOT / "results" / "paper")
    summary = {(s["task"], s["algorithm"], s["reward"]): s for s in summarize(rows)}
    trap = {r: summary[("car_trap", "PPO", r)] for r in ("ttr_progress", "distance_progress", "ttr")}
    last = {}
    for row in rows:
        if (row["task"], row["algorithm"], row["reward"]) == ("car_trap", "PPO", "ttr_progress"):
            if row["seed"] not in last or row["step"] > last[row["seed"]]["step"]:
                last[row["seed"]] = row
    assert all(r["seeds"] == 3 for r in trap.values())
    every = "in every seed" if all(r["success_rate"] == trap["ttr_progress"]["final_success"] for r in last.values()) \
        else "on average"
    steps = trap["ttr_progress"]["steps"] // 1000 * 1000 // 100_000 * 100
    expected = (f"behind a U-shaped dead end (`car_trap`, {steps}k steps) `ttr_progress` ends at "
                f"{trap['ttr_progress']['final_success']:.2f} success {every}, while `distance_progress` ends at "
                f"{trap['distance_progress']['final_success']:.2f} and the paper's `ttr` form at "
                f"{trap['ttr']['final_success']:.2f} success with {trap['ttr']['final_collision']:.2f} collisions")
    readme = (ROOT / "README.md").read_text()
    assert _claim(readme, "trap") == expected
    car = {r: summary[("car", "PPO", r)] for r in ("ttr_progress", "distance_progress")}
    wall = {r: summary[("car_blocked", "PPO", r)] for r in ("ttr_progress", "distance_progress")}
    expected = (f"on the paper's open layout `distance_progress` reaches 90 % success at "
                f"{car['distance_progress']['steps_to_90']:,} steps and `ttr_progress` at "
                f"{car['ttr_progress']['steps_to_90']:,}, and behind a single wall with a gap `distance_progress` "
                f"ends at {wall['distance_progress']['final_success']:.2f} against "
                f"{wall['ttr_progress']['final_success']:.2f}")
    assert _claim(readme, "open") == expected


def test_readme_benchmark_sentence_names_the_stored_seeds_and_layouts():
    """The fast check (the bootstrap is in make test-all): the sentence's layout count and each learner's seeds
    are the CSV's, with "so far" exactly while the config plans more seeds for that learner."""
    from ttr_experiments.config import load_experiment, run_specs
    from ttr_experiments.recommendation import MAIN_BENCHMARK, MAIN_LEARNERS
    from ttr_experiments.statistics import pair_matrices, run_scores
    from ttr_experiments.store import read_results

    claim = _claim((ROOT / "README.md").read_text(), "benchmark")
    results, config = MAIN_BENCHMARK
    by_group = run_scores(read_results(ROOT / results), "auc")
    planned = {}
    for spec in run_specs(load_experiment(ROOT / config)):
        planned.setdefault(spec.algorithm, set()).add(spec.seed)
    layouts = sum(pair_matrices(by_group[("PPO", s)], "recipe", "distance_progress")[0].shape[1]
                  for s in ("open", "blocked"))
    assert claim.startswith(f"on the benchmark's {layouts} generated car layouts, ")
    for learner in MAIN_LEARNERS:
        for stratum in ("blocked", "open"):
            seeds = pair_matrices(by_group[(learner, stratum)], "recipe", "distance_progress")[0].shape[0]
            so_far = " so far" if seeds < len(planned[learner]) else ""
            assert re.search(rf"under {learner} \((P\(recipe > distance\)|P) = [0-9.]+ \[[0-9.]+, [0-9.]+\], "
                             rf"{seeds} seeds{so_far}\)", claim), (learner, stratum)


def _which_reward_rows():
    """results/which_reward.md's rows as ``(situation, learner, results, P, low, high, use)``."""
    rows = []
    for line in (ROOT / "results" / "which_reward.md").read_text().splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        learner, results = re.fullmatch(r"(\w+), `(.+)`", cells[1]).groups()
        p, low, high = map(float, re.match(r"([0-9.]+) \[([0-9.]+), ([0-9.]+)\]", cells[4]).groups())
        rows.append((cells[0], learner, results, p, low, high, cells[5]))
    return rows


def test_readme_reading_of_the_benchmark_is_what_the_table_gives():
    """The prose after the README's benchmark sentence, against results/which_reward.md (itself checked against
    the CSVs): the recipe separated (lower bound above 0.5) on every car set where the straight line is blocked
    or the distance gets stuck, under each learner; P >= 0.75 on exactly two of the five PPO ones; a tie on every
    other generated set; separated from sparse on the four dead ends, not in the U maze."""
    from ttr_experiments.config import load_experiment, run_specs
    from ttr_experiments.recommendation import FRESH_SETS, MAIN_BENCHMARK
    from ttr_experiments.statistics import pair_matrices, run_scores
    from ttr_experiments.store import read_results

    planned = {s.seed for s in run_specs(load_experiment(ROOT / MAIN_BENCHMARK[1])) if s.algorithm == "SAC"}
    sac = run_scores(read_results(ROOT / MAIN_BENCHMARK[0]), "auc")[("SAC", "blocked")]
    so_far = "so far " if pair_matrices(sac, "recipe", "distance_progress")[0].shape[0] < len(planned) else ""
    text = " ".join((ROOT / "README.md").read_text().split())
    assert ("separated from the distance, the interval's lower bound above 0.5, on each such set of car layouts under "
            f"PPO, under TRPO and {so_far}under SAC; its probability reaches the 0.75 fixed as the goal on two of the "
            "five PPO sets") in text
    assert "ties elsewhere on the generated layouts" in text
    generated = {MAIN_BENCHMARK[0], *(results for results, _, _ in FRESH_SETS), "results/trap_trpo"}
    hard = [row for row in _which_reward_rows() if row[2] in generated
            and ("blocked (" in row[0] or "gets stuck" in row[0] or "`trap`" in row[0])]
    others = [row for row in _which_reward_rows() if row[2] in generated and row not in hard]
    assert {row[1] for row in hard} == {"PPO", "TRPO", "SAC"} and len(hard) == 7 and len(others) == 5
    assert all(row[4] > 0.5 and row[6] == "`progress`" for row in hard), hard
    assert sum(row[3] >= 0.75 for row in hard if row[1] == "PPO") == 2
    assert len([row for row in hard if row[1] == "PPO"]) == 5
    assert all(row[4] <= 0.5 and row[6].startswith("either") for row in others), others
    from ttr_experiments.recommendation import OUTSIDE_REWARDS, Situation, _recipe_against

    u_maze = _recipe_against(Situation("", "results/outside", "PPO", {"task": "maze_u"}, OUTSIDE_REWARDS), ROOT, 2000,
                             ("sparse",))
    dead_ends = _recipe_against(Situation("", "results/outside_mazes", "PPO", {"stratum": "trap"}, OUTSIDE_REWARDS),
                                ROOT, 2000, ("distance_progress", "sparse"))
    assert "is not separated from a sparse reward in the U maze" in text and u_maze["sparse"][2][1] <= 0.5
    assert "picked by a rule before any run, it is separated from both" in text
    assert all(found[2][1] > 0.5 for found in dead_ends.values())


@pytest.mark.slow
def test_readme_benchmark_sentence_is_what_the_stored_benchmark_gives():
    """The README's one sentence on the generated-layout benchmark, rebuilt from results/benchmark/results.csv."""
    from ttr_experiments.recommendation import headline

    assert _claim((ROOT / "README.md").read_text(), "benchmark") == " ".join(headline(ROOT).split())


def test_readme_benchmark_sentence_names_the_outside_maze_runs(tmp_path):
    """The sentence's maze clauses count the stored seeds of results/outside (the U maze) and
    results/outside_mazes (the four dead ends); with no stored runs they are left out."""
    from ttr_experiments.recommendation import _outside_clause
    from ttr_experiments.statistics import rectangle, run_scores
    from ttr_experiments.store import read_results

    rows = [row for row in read_results(ROOT / "results" / "outside") if row["task"] == "maze_u"]
    seeds = rectangle(run_scores(rows, "auc")[("PPO", "trap")]["recipe"]).shape[0]
    assert f"in PointMaze's U maze, an env the project did not write, with the wall between start and goal ({seeds} " \
           "seeds)" in _claim((ROOT / "README.md").read_text(), "benchmark")
    rows = read_results(ROOT / "results" / "outside_mazes")
    seeds = rectangle(run_scores(rows, "auc")[("PPO", "trap")]["recipe"]).shape[0]
    assert f"on four dead ends picked by a rule in its medium and large mazes ({seeds} seeds)" \
           in _claim((ROOT / "README.md").read_text(), "benchmark")
    assert _outside_clause(tmp_path, reps=50) == ""


def test_readme_quotes_the_trpo_verdict_unrounded():
    """The README's reading of the TRPO confirmation: its probability to four decimals and its verdict (not met)
    are results/trap_trpo's, through the same code as hypothesis.md."""
    from ttr_experiments.config import HypothesisSpec
    from ttr_experiments.hypothesis import hypothesis_verdict
    from ttr_experiments.store import read_results

    verdict = hypothesis_verdict(read_results(ROOT / "results" / "trap_trpo"), "recipe",
                                 HypothesisSpec(against="distance_progress", stratum="trap"))
    text = " ".join((ROOT / "README.md").read_text().split())
    assert f"and under TRPO it is {verdict['probability']:.4f} unrounded, just short)" in text
    assert not verdict["met"] and verdict["lower"] > 0.5 and verdict["probability"] > 0.74
