"""Every published table equals what its stored data give (ttr_experiments.pages)."""

import csv
import json
import re
from pathlib import Path

import pytest

from ttr_experiments.figures import curves_markdown, summarize, summary_markdown
from ttr_experiments.pages import blocks, main, pages, refresh_page, render, stale_blocks
from ttr_experiments.store import read_results

ROOT = Path(__file__).resolve().parents[2]
RESULT_DIRS = sorted(p.parent for p in (ROOT / "results").glob("*/results.csv"))
SUPERSEDED_DIRS = sorted(p.parent for p in (ROOT / "results").glob("*/superseded/*/results.csv"))
"""Runs set aside by ``--retrain-stale`` that the pages still quote (with their statistics and barriers)."""


@pytest.mark.parametrize("out_dir", RESULT_DIRS, ids=lambda p: p.name)
def test_stored_summary_equals_what_the_csv_gives(out_dir):
    """results/<name>/summary.md (and curves.md where stored) is summarize() of results.csv, to the character."""
    rows = read_results(out_dir)
    assert (out_dir / "summary.md").read_text() == summary_markdown(summarize(rows))
    if (out_dir / "curves.md").exists():
        assert (out_dir / "curves.md").read_text() == curves_markdown(rows)
    if (out_dir / "lengths.md").exists():
        assert (out_dir / "lengths.md").read_text() == curves_markdown(rows, "mean_length", 0)


def test_every_csv_group_is_in_the_summary_with_all_its_seeds():
    """No (task, algorithm, reward) of results/paper/results.csv is missing from the page, and each shows every seed."""
    rows = read_results(ROOT / "results" / "paper")
    seeds = {}
    for row in rows:
        seeds.setdefault((row["task"], row["algorithm"], row["reward"]), set()).add(row["seed"])
    page = (ROOT / "docs" / "results.md").read_text()
    for (task, algorithm, reward), group in seeds.items():
        assert f"| {task} | {algorithm} | {reward} | {len(group)} |" in page, (task, algorithm, reward)


def test_no_page_holds_a_stale_generated_block():
    """Every generated block of the README and docs/ equals its source (refresh: python -m ttr_experiments.pages)."""
    found = {page.name: stale_blocks(page, ROOT) for page in pages(ROOT)}
    assert not {name: stale for name, stale in found.items() if stale}
    assert sum(len(blocks(page.read_text())) for page in pages(ROOT)) >= 3  # README, results, solvers at least


def _page(tmp_path, body="old\n"):
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "table.md").write_text("| a |\n| --- |\n| 1 |\n")
    page = tmp_path / "page.md"
    page.write_text(f"intro\n<!-- generated from results/table.md -->\n{body}<!-- end generated -->\noutro\n")
    return page


def test_refresh_rewrites_only_the_block_and_then_nothing_is_stale(tmp_path):
    page = _page(tmp_path)
    assert stale_blocks(page, tmp_path) == ["results/table.md"]
    assert refresh_page(page, tmp_path) is True
    assert page.read_text() == ("intro\n<!-- generated from results/table.md -->\n| a |\n| --- |\n| 1 |\n"
                                "<!-- end generated -->\noutro\n")
    assert stale_blocks(page, tmp_path) == []
    assert refresh_page(page, tmp_path) is False


def test_check_mode_exits_1_on_a_stale_page_and_writes_nothing(tmp_path, capsys):
    page = _page(tmp_path)
    (tmp_path / "docs").mkdir()
    moved = tmp_path / "docs" / "page.md"
    page.rename(moved)
    before = moved.read_text()
    assert main(["--check", str(tmp_path)]) == 1
    assert "stale" in capsys.readouterr().err
    assert moved.read_text() == before
    assert main([str(tmp_path)]) == 0 and main(["--check", str(tmp_path)]) == 0


def test_json_source_renders_its_table_command_and_date(tmp_path):
    data = {"command": "python benchmarks/x.py", "date": "2026-12-18",
            "table": {"columns": ["case", "time"], "rows": [["a", "1.0 s"]]},
            "tables": {"other": {"columns": ["k"], "rows": [[2]]}}}
    (tmp_path / "x.json").write_text(json.dumps(data))
    text = render("x.json", tmp_path)
    assert text.startswith("| case | time |\n| --- | --- |\n| a | 1.0 s |\n")
    assert "`python benchmarks/x.py`" in text and "2026-12-18" in text
    assert render("x.json#other", tmp_path).startswith("| k |\n| --- |\n| 2 |\n")
    with pytest.raises(ValueError, match="tables.missing"):
        render("x.json#missing", tmp_path)


def test_bad_blocks_are_one_clear_error(tmp_path):
    with pytest.raises(ValueError, match="no file"):
        render("results/none.md", tmp_path)
    with pytest.raises(ValueError, match="has no '<!-- end generated -->' line"):
        blocks("<!-- generated from a.md -->\ntext\n", "p.md")


def test_results_page_compute_times_are_the_csv_medians():
    """docs/results.md's run times are the medians of results/paper/results.csv's wall_s (last evaluation of each run)."""
    import re
    from statistics import median

    rows = read_results(ROOT / "results" / "paper")
    last = {}
    for row in rows:
        key = (row["task"], row["reward"], row["algorithm"], row["seed"])
        if key not in last or row["step"] > last[key]["step"]:
            last[key] = row

    def wall(algorithm, env):
        return round(median(r["wall_s"] for (task, _, algo, _), r in last.items()
                            if algo == algorithm and task.startswith(env) and r["step"] < 200_000))

    page = (ROOT / "docs" / "results.md").read_text()
    claim = re.search(r"<!-- claim:compute -->(.*?)<!-- /claim -->", page).group(1)
    assert claim == (f"PPO on the batched car {wall('PPO', 'car')} s, TRPO {wall('TRPO', 'car')} s, "
                     f"DDPG {wall('DDPG', 'car')} s, PPO on the pybullet quadrotor {wall('PPO', 'quad')} s")


def test_docs_result_figures_are_the_stored_ones():
    """docs/images/results/*.png are byte copies of results/paper's figures, docs/images/benchmark/*.png of
    results/benchmark's, docs/images/quad_slab/*.png of results/quad_slab's, docs/images/trap_trpo/*.png of
    results/trap_trpo's, docs/images/failure_seeds/*.png of results/failure_seeds' (`ttr experiment plot`, then copy)."""
    for folder, source, least in (("results", "paper", 5), ("benchmark", "benchmark", 2), ("quad_slab", "quad_slab", 2),
                                  ("trap_trpo", "trap_trpo", 1), ("failure_seeds", "failure_seeds", 1)):
        figures = sorted((ROOT / "docs" / "images" / folder).glob("*.png"))
        assert len(figures) >= least
        for figure in figures:
            assert figure.read_bytes() == (ROOT / "results" / source / figure.name).read_bytes(), figure.name


def test_markers_inside_fenced_code_are_examples_not_blocks():
    text = "```markdown\n<!-- generated from a.md -->\n| x |\n<!-- end generated -->\n```\n"
    assert blocks(text) == []
    assert len(blocks(text + "<!-- generated from b.md -->\n<!-- end generated -->\n")) == 1


NUMBER = re.compile(r"(?<![\w.])-?\d[\d,]*(?:\.\d+)?k?(?![\w])")
DERIVED = {
    60.0: "degrees of pitch at which the quadrotor's 1 m body fits a 0.5 m gap (finding 9, geometry)",
    6.5: "the top of the quadrotor's first box: its centre z = 6.0 plus its half height 0.5 (finding 9)",
    2000.0: "phi / (1 - gamma) for phi = 20 s and gamma = 0.99 (finding 1, arithmetic)",
    500.0: "max_sweeps of the semi_lagrangian solver, the limit the dropped quad_slab variants' solves hit",
    767.0: "the sweeps the pitch-aware point mass's solve took (its solve_stats; the runs' cached TTR)",
    12.0: "degrees of tilt whose g tan(pitch) is about 2 m/s^2 (arithmetic: 9.81 tan 12 deg = 2.09)",
}
"""Numbers on docs/results.md that are derived in the text itself, each with its derivation."""


def _numbers(text: str) -> set[float]:
    found = set()
    for token in NUMBER.findall(text):
        token = token.rstrip(",")
        value = float(token.rstrip("k").replace(",", "")) * (1000 if token.endswith("k") else 1)
        found.add(round(value, 6))
    return found


@pytest.mark.parametrize("out_dir", [d for d in SUPERSEDED_DIRS if (d / "barriers.md").exists()], ids=lambda p: p.name)
def test_superseded_barriers_equal_what_their_csv_gives(out_dir):
    """A superseded folder's barriers.md is barriers_markdown() of its own results.csv, with the barriers of the
    benchmark's current barriers.md (a layout's barrier is geometry: it does not change with a reward's scale)."""
    from ttr_experiments.barriers import barriers_markdown

    current = (out_dir.parent.parent / "barriers.md").read_text()
    barriers = {m.group(1): float(m.group(2)) for m in re.finditer(r"^\| (\w+) \| \w+ \| ([\d.]+) \|", current, re.M)}
    header, table = (out_dir / "barriers.md").read_text().split("\n", 1)
    assert header.startswith("<!--") and table == barriers_markdown(read_results(out_dir), "recipe", barriers)


def test_every_number_on_the_results_page_comes_from_a_stored_file():
    """Outside its generated tables, each number of docs/results.md is in the stored results (tables, CSVs,
    per-run values), in the configs and task definitions the experiments ran, in a figure another test ties
    to its data (the run times, the diff-drive page), or derived in the text (DERIVED)."""
    text = (ROOT / "docs" / "results.md").read_text()
    for block in reversed(blocks(text)):
        text = text[:block.start] + text[block.end:]
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    stored = set()
    for name in ("paper", "pilot", "paper-progress-v1", "layouts_pilot", "benchmark", "benchmark/tuning", "quad_slab",
                 "sac_pilot", "outside", "outside_mazes", "benchmark/superseded/20261224T011633Z", "recipe_failures", "goal_reward", "goal_reward/tuning", "goal_tied", "goal_tied/tuning", "goal_inset", "goal_inset/tuning", "failure_seeds", "failure_seeds/tuning", "failure_seeds/scale_check", "failure_seeds/recipe_x5", "trap_replication", "trap_trpo", "trap_trpo/tuning"):
        for path in (ROOT / "results" / name).glob("*.md"):
            stored |= _numbers(path.read_text())
        for path in (ROOT / "results" / name).rglob("*.csv"):
            for row in csv.DictReader(open(path)):
                for key in ("step", "success_rate", "collision_rate", "mean_length"):
                    stored |= {round(float(row[key]), 6), round(round(float(row[key]), 2), 6)}
    stored |= _numbers((ROOT / "results" / "which_reward.md").read_text())
    stored |= _numbers((ROOT / "results" / "barrier_gain.md").read_text())
    for source in ("examples/experiments/paper.yaml", "examples/experiments/pilot.yaml", "examples/car_ttr.yaml",
                   "examples/experiments/benchmark.yaml", "examples/experiments/layouts_pilot.yaml",
                   "examples/experiments/outside.yaml", "examples/experiments/outside_mazes.yaml",
                   "examples/car_blocked_ttr.yaml", "examples/car_cspace_ttr.yaml", "examples/car_blocked_cspace_ttr.yaml",
                   "examples/car_trap_ttr.yaml", "examples/quad_ttr.yaml", "ttr_tasks/car_layout.py",
                   "ttr_tasks/quadrotor.py", "ttr_tasks/batched_car.py", "ttr_experiments/config.py",
                   "examples/experiments/quad_slab.yaml", "examples/experiments/recipe_failures.py", "examples/experiments/goal_reward.yaml", "examples/experiments/goal_tied.yaml", "examples/experiments/goal_inset.yaml",
                   "examples/experiments/failure_seeds.yaml", "examples/experiments/trap_replication.yaml", "examples/experiments/trap_trpo.yaml",
                   "examples/experiments/trap_sac.yaml",
                   "examples/quad_slab_pointmass_ttr.yaml",
                   "examples/quad_slab_pointmass_narrow_ttr.yaml", "examples/quad_slab_pointmass_pitch_ttr.yaml",
                   "examples/quad_slab_pitch5_ttr.yaml", "examples/experiments/sac_pilot.yaml"):
        stored |= _numbers((ROOT / source).read_text())
    claims = re.findall(r"<!-- claim:\S+ -->(.*?)<!-- /claim -->", (ROOT / "docs" / "models" / "diff-drive.md").read_text())
    claims += re.findall(r"<!-- claim:\S+ -->(.*?)<!-- /claim -->", (ROOT / "docs" / "results.md").read_text())
    for claim in claims:  # tied to their data by test_results_page_compute_times_are_the_csv_medians and the
        stored |= _numbers(claim)  # diff-drive page's own test
    assert sorted(_numbers(text) - stored - set(DERIVED)) == []


@pytest.mark.parametrize("out_dir", [d for d in RESULT_DIRS + SUPERSEDED_DIRS if (d / "statistics.md").exists()],
                         ids=lambda p: p.name)
def test_stored_statistics_list_the_csvs_rewards_and_runs(out_dir):
    """The fast check (the bootstrap itself is in make test-all): every group of results.csv is a section of
    statistics.md, with each reward's complete runs (tasks x seeds) as the CSV gives them."""
    from ttr_experiments.statistics import rectangle, run_scores

    text = (out_dir / "statistics.md").read_text()
    for (algorithm, stratum), by_reward in run_scores(read_results(out_dir), "auc").items():
        section = text.split(f"### {algorithm}, {stratum} (", 1)[1].split("###", 1)[0]
        for reward, scores in by_reward.items():
            seeds, tasks = rectangle(scores).shape
            assert f"| {reward} | {tasks} x {seeds} |" in section, (stratum, reward)


@pytest.mark.slow
@pytest.mark.parametrize("out_dir", [d for d in RESULT_DIRS if (d / "statistics_pooled.md").exists()],
                         ids=lambda p: p.name)
def test_stored_pooled_statistics_equal_what_the_csv_gives(out_dir):
    """results/<name>/statistics_pooled.md (a confirmation's measure) is statistics_markdown() of the evaluation
    rows with every task in the one stratum its section names, after a comment line, to the character."""
    from ttr_experiments.statistics import statistics_markdown

    header, table = (out_dir / "statistics_pooled.md").read_text().split("\n", 1)
    label = re.search(r"^### \S+, (.+) \(\d+ tasks\)$", table, re.M).group(1)
    recipe = re.search(r"\| P\((\S+) > reward\)", table).group(1)
    rows = [dict(r, stratum=label) for r in read_results(out_dir)]
    assert header.startswith("<!--") and table == statistics_markdown(rows, recipe)


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(p for d in RESULT_DIRS for p in d.glob("statistics_*.md")
                                        if p.name != "statistics_pooled.md"), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_stored_statistics_of_other_rewards_equal_what_the_csv_gives(path):
    """results/<name>/statistics_<reward>.md (statistics_for) is statistics_markdown() with that reward's
    probability of improvement, to the character."""
    from ttr_experiments.statistics import statistics_markdown

    reward = path.stem.removeprefix("statistics_")
    assert path.read_text() == statistics_markdown(read_results(path.parent), reward)


@pytest.mark.slow
@pytest.mark.parametrize("out_dir", [d for d in RESULT_DIRS + SUPERSEDED_DIRS if (d / "statistics.md").exists()],
                         ids=lambda p: p.name)
def test_stored_statistics_equal_what_the_csv_gives(out_dir):
    """results/<name>/statistics.md is statistics_markdown() of results.csv (same bootstrap seed), to the character."""
    from ttr_experiments.statistics import statistics_markdown

    text = (out_dir / "statistics.md").read_text()
    recipe = re.search(r"\| P\((\S+) > reward\)", text).group(1)
    assert text == statistics_markdown(read_results(out_dir), recipe)


@pytest.mark.slow
def test_which_reward_table_is_what_the_stored_results_give():
    """results/which_reward.md (the table of docs/transforms.md) is which_reward_markdown() of the stored CSVs."""
    from ttr_experiments.recommendation import OUTPUT, which_reward_markdown

    assert (ROOT / OUTPUT).read_text() == which_reward_markdown(ROOT)
    assert f"<!-- generated from {OUTPUT} -->" in (ROOT / "docs" / "transforms.md").read_text()


def test_which_reward_table_names_each_situations_runs():
    """The fast check of results/which_reward.md: each situation's row names the stored runs of its two best
    rewards (tasks x seeds) and sits in docs/transforms.md's generated block."""
    from ttr_experiments.recommendation import OUTPUT, SITUATIONS, situation_rows
    from ttr_experiments.statistics import rectangle, run_scores

    table = (ROOT / OUTPUT).read_text()
    assert f"<!-- generated from {OUTPUT} -->" in (ROOT / "docs" / "transforms.md").read_text()
    for situation in SITUATIONS:
        row = next(line for line in table.splitlines()
                   if line.startswith(f"| {situation.label} | {situation.algorithm}, `{situation.results}` |"))
        by_reward = next(iter(run_scores(situation_rows(situation, ROOT), "auc").values()))
        shown = re.findall(r"`([^`]+)` [0-9.]+ \[[0-9.]+, [0-9.]+\] \((\d+) x (\d+)\)", row)
        assert len(shown) == 2
        for reward, tasks, seeds in shown:
            assert rectangle(by_reward[reward]).shape == (int(seeds), int(tasks)), (situation.label, reward)


@pytest.mark.parametrize("out_dir", [d for d in RESULT_DIRS if (d / "tuning" / "choice.md").exists()],
                         ids=lambda p: p.name)
def test_stored_tuning_choice_is_what_the_tuning_csv_gives(out_dir):
    """tuning/choice.md is choice_markdown() of tuning/results.csv, and every evaluation run of a reward with
    a fixed scale trains at the chosen factor times that scale."""
    from ttr_experiments import load_experiment
    from ttr_experiments.tuning import choice_markdown, choose_factors

    config = load_experiment(ROOT / "examples" / "experiments" / f"{out_dir.name}.yaml")
    rows = read_results(out_dir / "tuning")
    assert (out_dir / "tuning" / "choice.md").read_text().endswith(choice_markdown(config, rows))
    choice = choose_factors(rows)
    checked, scales = 0, {}
    for row in read_results(out_dir):
        reward = config.rewards[row["reward"]]
        if (row["reward"], row["algorithm"]) in choice and not reward.scale_to_goal:
            assert float(row["scale"]) == pytest.approx(choice[(row["reward"], row["algorithm"])] * reward.params["scale"])
            checked += 1
        elif reward.scale_to_goal:  # goal_reward / phi(start) times the factor: one scale per task, every seed
            assert scales.setdefault((row["task"], row["reward"], row["algorithm"]), row["scale"]) == row["scale"]
    assert checked > 0 or all(config.rewards[name].scale_to_goal for name, _ in choice)


def test_the_sac_runs_train_at_the_plain_scale_the_page_says():
    """docs/results.md says both rewards train at x1 under SAC: every stored SAC run's marker records it, and
    the tuning's choice names no SAC row."""
    markers = sorted((ROOT / "results" / "benchmark" / "runs").glob("*__SAC__*.done"))
    assert markers
    assert {json.loads(m.read_text())["settings"]["scale_factor"] for m in markers} == {1.0}
    assert "| SAC |" not in (ROOT / "results" / "benchmark" / "tuning" / "choice.md").read_text()
    assert "under SAC both rewards train at x1" in " ".join((ROOT / "docs" / "results.md").read_text().split())


def _number_word(n: int) -> str:
    """``n`` (1-144) in words, as the prose writes counts: "twenty-three", "one hundred and four"."""
    units = ["", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve",
             "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"]
    tens = ["", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"]
    if n >= 100:
        rest = n % 100
        return "one hundred" + (f" and {_number_word(rest)}" if rest else "")
    if n < 20:
        return units[n]
    return tens[n // 10] + (f"-{units[n % 10]}" if n % 10 else "")


def test_the_sac_prose_quotes_the_stored_runs():
    """The SAC bullet of docs/results.md: its run and layout counts, the layouts in the grid's order, the task-by-task
    counts and lists (head_to_head.md's, summed over the strata), the barriers and the run time are what the stored
    runs give."""
    import yaml

    from ttr_experiments.config import load_experiment, run_specs
    from ttr_experiments.outcomes import FAILED_BELOW
    from ttr_experiments.store import last_evaluations

    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    bullet = text.split("- The SAC grid's ", 1)[1].split("carry the SAC rows", 1)[0]
    rows = [r for r in read_results(ROOT / "results" / "benchmark") if r["algorithm"] == "SAC"]
    runs = {(r["task"], r["reward"], r["seed"]) for r in rows}
    words = {n: _number_word(n) for n in range(1, 145)}
    tasks = {t for t, _, _ in runs}
    config = yaml.safe_load((ROOT / "examples" / "experiments" / "benchmark.yaml").read_text())
    order = next(entry["tasks"] for entry in config["grid"] if entry["algorithms"] == ["SAC"])
    seeds = sorted({int(s) for _, _, s in runs})
    by_seed = {seed: {t for t, _, s in runs if int(s) == seed} for seed in seeds}
    assert seeds == list(range(len(seeds)))
    for seed in seeds:  # seed-major: each seed on the first layouts of the grid's order, nothing skipped
        assert set(order[: len(by_seed[seed])]) == by_seed[seed]
        assert seed == seeds[-1] or by_seed[seed] == tasks  # a seed starts when the one before has every layout
    assert all(len({r for t, r, s in runs if (t, int(s)) == key}) == 2 for key in {(t, int(s)) for t, _, s in runs})

    def listed(names):
        return ", ".join(f"`{t}`" for t in names)

    if len(seeds) == 1:
        start = f"seed 0 on the first {words[len(tasks)]} layouts of its order ({listed(order[: len(tasks)])})."
        verdict = f"{words[len(tasks)].capitalize()} layouts and one seed are no verdict"
    elif len(by_seed[seeds[-1]]) == len(tasks):  # every seed on every layout so far
        complete = ", ".join(str(seed) for seed in seeds[:-1]) + f" and {seeds[-1]}"
        start = f"seeds {complete} on all {words[len(tasks)]} layouts of its order ({listed(order[: len(tasks)])})."
        planned = {s.seed for s in run_specs(load_experiment(ROOT / "examples" / "experiments" / "benchmark.yaml"))
                   if s.algorithm == "SAC"}
        verdict = (f"the grid the config plans, {words[len(seeds)]} seeds on each layout, is complete"
                   if len(seeds) == len(planned) else
                   f"{words[len(tasks)].capitalize()} layouts and {words[len(seeds)]} seeds are no verdict")
    else:
        last = len(by_seed[seeds[-1]])
        complete = " and ".join(str(seed) for seed in seeds[:-1])
        first = "the first of them" if last == 1 else f"the first {words[last]} of them"
        start = (f"seed{'s' if len(seeds) > 2 else ''} {complete} on all {words[len(tasks)]} layouts of its order "
                 f"({listed(order[: len(tasks)])}), and seed {seeds[-1]} on {first} ({listed(order[:last])}).")
        verdict = (f"{words[len(tasks)].capitalize()} layouts, {words[last]} of them with seed {seeds[-1]} as well, "
                   "are no verdict")
    first = "" if "is complete" in verdict else "first "  # "the grid's first N runs" while it has runs to go
    assert bullet.startswith(f"{first}{words[len(runs)]} runs: {start}")
    assert verdict in bullet
    by_stratum = [_head_to_head("SAC", stratum) for stratum in ("blocked", "open")]
    higher, level, lower = (sum(int(row[column]) for row in by_stratum)
                            for column in ("recipe's AUC higher", "level", "lower"))
    assert (f"the recipe's success AUC is above the distance's on {words[higher]} of the {words[len(tasks)]}, level "
            f"on {words[level]} and below on {words[lower]}") in bullet

    def names(column):
        return [name.strip("`") for row in by_stratum for name in row[column].split(", ") if name != "-"]

    learned, lost, neither = (names(c) for c in ("recipe learned, the other did not",
                                                 "the other learned, the recipe did not", "neither ever succeeded"))
    def listing(tasks):
        return ", ".join(f"`{t}`" for t in sorted(tasks, key=order.index))

    assert (f"The recipe learned {words[len(learned)]} layouts that the distance did not ({listing(learned)}), "
            + (f"and the distance {words[len(lost)]} that the recipe did not ({listing(lost)})" if lost
               else "and the distance none that the recipe did not")) in bullet
    barriers = (ROOT / "results" / "benchmark" / "barriers.md").read_text().split("#### SAC", 1)[1]
    barrier = {t: re.search(rf"\| {t} \| \w+ \| ([\d.]+) \|", barriers).group(1) for t in neither}
    with_barrier = sorted((t for t in neither if float(barrier[t]) > 0), key=lambda t: -float(barrier[t]))
    without = [t for t in neither if float(barrier[t]) == 0]
    assert f"On {words[len(neither)]} layouts neither ever succeeded" in bullet
    assert (", ".join(f"`{t}`" for t in with_barrier[:-1]) + f" and `{with_barrier[-1]}`, with distance barriers of "
            + ", ".join(barrier[t] for t in with_barrier[:-1]) + f" and {barrier[with_barrier[-1]]} m") in bullet
    assert without == ["blocked1006"]
    assert "`blocked1006`, with none, which under PPO each progress form learned in one seed of three" in bullet
    ppo = last_evaluations([r for r in read_results(ROOT / "results" / "benchmark")
                            if r["algorithm"] == "PPO" and r["task"] == "blocked1006"])
    for reward in ("recipe", "distance_progress"):
        finals = [float(r["success_rate"]) for (_, _, w, _), r in ppo.items() if w == reward]
        assert len(finals) == 3 and sum(f >= FAILED_BELOW for f in finals) == 1, (reward, finals)
    last = {}
    for r in rows:
        key = (r["task"], r["reward"])
        last[key] = max(last.get(key, 0.0), r["wall_s"])
    assert int(re.search(r"of about (\d+) minutes each", bullet).group(1)) == round(min(last.values()) / 60)


def test_the_experiments_page_counts_the_benchmarks_ttr_figures():
    """docs/experiments.md names the number of TTR figures a benchmark re-plot keeps; each records what it was drawn from."""
    from PIL import Image

    from ttr_experiments.maps import DRAWING_KEY

    figures = sorted((ROOT / "results" / "benchmark").glob("ttr_*.png"))
    text = " ".join((ROOT / "docs" / "experiments.md").read_text().split())
    assert f"drawing the benchmark's {len(figures)} TTR figures" in text
    for figure in figures:
        with Image.open(figure) as image:
            assert len(image.text[DRAWING_KEY]) == 64


@pytest.mark.parametrize(("start", "end", "sources"), [
    ("### Why the recipe's learners time out", "### A goal reward that grows",
     ["results/recipe_failures/diagnosis.md", "results/recipe_failures/diagnosis_sac.md", "results/recipe_failures/summary.md",
      "examples/car_trap_ttr.yaml", "examples/experiments/benchmark.yaml"]),
    ("### A goal reward that grows with the scale: not confirmed", "### A goal reward tied to the tuned scale",
     ["results/goal_reward/statistics_pooled.md", "results/goal_reward/statistics.md",
      "results/goal_reward/tuning/choice.md", "examples/experiments/goal_reward.yaml",
      "examples/experiments/benchmark.yaml"]),
    ("### A TTR goal inside the env's: not confirmed", "### Where the recipe fails",
     ["results/goal_inset/statistics_pooled.md", "results/goal_inset/statistics.md",
      "results/goal_inset/statistics_recipe.md", "results/goal_inset/head_to_head.md",
      "results/goal_inset/hypothesis.md", "results/goal_inset/outcomes.md", "results/goal_inset/tuning/choice.md",
      "results/goal_inset/barriers.md", "results/goal_inset/results.csv", "results/goal_inset/arrival_headings.md",
      "examples/experiments/goal_inset.yaml"]),
    ("### Where the recipe fails: fresh seeds on its failure layouts (exploratory)", "\n## ",
     ["results/failure_seeds/reading.md", "results/failure_seeds/statistics_pooled.md",
      "results/failure_seeds/scale_check/scale_check.md", "examples/experiments/failure_seeds.py",
      "results/failure_seeds/recipe_x5/reading.md", "results/benchmark/tuning/choice.md",
      "results/failure_seeds/outcomes.md", "results/failure_seeds/tuning/choice.md", "results/failure_seeds/results.csv",
      "results/recipe_failures/diagnosis.md", "examples/experiments/failure_seeds.yaml"]),
    ("### A goal reward tied to the tuned scale: not confirmed either", "### A TTR goal inside the env's",
     ["results/goal_tied/statistics_pooled.md", "results/goal_tied/statistics.md",
      "results/goal_tied/statistics_recipe.md", "results/goal_tied/head_to_head.md",
      "results/goal_tied/tuning/choice.md", "results/goal_tied/barriers.md", "results/goal_tied/summary.md",
      "results/benchmark/barriers.md", "results/recipe_failures/summary.md", "examples/experiments/goal_tied.yaml"]),
])  # fmt: skip
def test_the_prose_numbers_of_the_diagnosis_and_the_goal_reward_sections_are_in_their_files(start, end, sources):
    """Every number the prose of these two results.md sections quotes (outside the generated tables)
    appears in the stored results or the config it names: a number that drifts from its file fails."""
    text = (ROOT / "docs" / "results.md").read_text().split(start, 1)[1].split(end, 1)[0]
    prose = re.sub(r"<!-- generated from.*?<!-- end generated -->", "", text, flags=re.S)
    backing = " ".join((ROOT / source).read_text() for source in sources)
    numbers = set(re.findall(r"\d[\d,]*\.\d+|\d+(?:,\d{3})*", prose))
    assert numbers
    assert sorted(n for n in numbers if n not in backing and n.replace(",", "") not in backing) == []


def _head_to_head(algorithm, stratum, other="distance_progress"):
    """The benchmark's head_to_head row of the recipe against ``other``, as a dict of its columns."""
    from ttr_experiments.head_to_head import COLUMNS, head_to_head_rows

    table = head_to_head_rows(read_results(ROOT / "results" / "benchmark"), "recipe")[(algorithm, stratum)]
    return dict(zip(COLUMNS, next(row for row in table if row[0] == other), strict=True))


def test_the_task_by_task_prose_quotes_the_head_to_head_table():
    """The paragraph under the benchmark's task-by-task table: PPO's counts and lists are head_to_head.md's."""
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    paragraph = text.split("Under PPO this shows where the pooled numbers come from.", 1)[1].split("###", 1)[0]
    words = {0: "none", 1: "one", 2: "2", 3: "three", 4: "four", 5: "five"}
    blocked, opened = _head_to_head("PPO", "blocked"), _head_to_head("PPO", "open")
    tasks, higher = int(blocked["tasks (seeds)"].split()[0]), "recipe's AUC higher"
    assert f"above `distance_progress`'s on {blocked[higher]} of the {tasks} layouts and below it on {blocked['lower']}" \
        in paragraph
    learned = blocked["recipe learned, the other did not"].count("`") // 2
    assert f"the recipe learned {words[learned]} layouts the distance did not" in paragraph
    assert blocked["the other learned, the recipe did not"] == "-" and "the distance none that the recipe" in paragraph
    assert (f"the distance's AUC is the higher on {opened['lower']} of the {opened['tasks (seeds)'].split()[0]} layouts "
            f"and the recipe's on {opened[higher]}") in paragraph
    assert opened["recipe learned, the other did not"] == opened["the other learned, the recipe did not"] == "-"


def test_the_which_reward_prose_quotes_the_fresh_rows_and_their_barriers():
    """docs/transforms.md's reading of the fresh sets: goal_tied's blocked P(best > runner-up) from which_reward.md
    and how many of its blocked layouts have a distance barrier above a metre (results/goal_tied/barriers.md), and
    trap_replication's P with the verdict its hypothesis (P >= 0.75, lower bound above 0.5) gives."""
    table = (ROOT / "results" / "which_reward.md").read_text()
    row = next(line for line in table.splitlines() if "6 more fresh `blocked` layouts" in line)
    p = re.search(r"\| ([0-9.]+) \[[0-9.]+, [0-9.]+\] \(6 x 3\) \|", row).group(1)
    barriers = [float(b) for b in re.findall(r"^\| blocked\d+ \| blocked \| ([0-9.]+) \|",
                                             (ROOT / "results" / "goal_tied" / "barriers.md").read_text(), re.M)]
    words = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}
    text = " ".join((ROOT / "docs" / "transforms.md").read_text().split())
    assert len(barriers) == 6
    assert (f"at {p} on six more fresh `blocked` layouts, {words[sum(b > 1.0 for b in barriers)]} of them with a "
            "barrier above a metre") in text
    row = next(line for line in table.splitlines() if "12 more fresh `trap` layouts" in line)
    p = re.search(r"\| ([0-9.]+) \[([0-9.]+), [0-9.]+\] \(12 x 3\) \|", row)
    verdict = "which passed" if float(p.group(1)) >= 0.75 and float(p.group(2)) > 0.5 else "which failed"
    assert f"at {p.group(1)} on twelve more fresh `trap` layouts (a second confirmation, {verdict})" in text
    from ttr_experiments.config import HypothesisSpec
    from ttr_experiments.hypothesis import hypothesis_verdict

    row = next(line for line in table.splitlines() if "the same 12 `trap` layouts under TRPO" in line)
    best, runner_up = re.findall(r"` ([0-9.]+) \[[0-9.]+, [0-9.]+\] \(12 x 3\)", row)
    trpo = hypothesis_verdict(read_results(ROOT / "results" / "trap_trpo"), "recipe",
                              HypothesisSpec(against="distance_progress", stratum="trap"))
    assert (f"a larger gap in IQM success AUC ({best} against {runner_up}) and a probability of "
            f"{trpo['probability']:.4f}, just short of the 0.75 fixed for that test") in text and not trpo["met"]
    ppo = next(line for line in table.splitlines() if "12 more fresh `trap` layouts" in line)
    ppo_best, ppo_runner_up = re.findall(r"` ([0-9.]+) \[[0-9.]+, [0-9.]+\] \(12 x 3\)", ppo)
    assert float(best) - float(runner_up) > float(ppo_best) - float(ppo_runner_up)  # "a larger gap"


def test_the_which_reward_prose_quotes_the_sac_rows():
    """docs/transforms.md's SAC sentence: the IQMs of the SAC `blocked` row of results/which_reward.md, the recipe
    separated there (lower bound above 0.5) and a tie on `open`; "so far" while the SAC grid has seeds to run."""
    from ttr_experiments.config import load_experiment, run_specs

    rows = {}
    for line in (ROOT / "results" / "which_reward.md").read_text().splitlines():
        if "| SAC, `results/benchmark` |" in line:
            stratum = "blocked" if "`blocked` layouts" in line else "open"
            rows[stratum] = line
    blocked = re.search(r"`progress \(recipe\)` ([0-9.]+) .*?`distance_progress` ([0-9.]+) .*?\| ([0-9.]+) \[([0-9.]+),",
                        rows["blocked"])
    recipe, distance, _, low = blocked.groups()
    assert float(low) > 0.5 and float(recipe) < 0.1 and "either" in rows["open"].rsplit("|", 2)[1]  # "rarely"
    text = " ".join((ROOT / "docs" / "transforms.md").read_text().split())
    seeds = int(re.search(r"\((\d+) x (\d+)\) \| `progress` \|$", rows["blocked"]).group(2))
    planned = {s.seed for s in run_specs(load_experiment(ROOT / "examples/experiments/benchmark.yaml"))
               if s.algorithm == "SAC"}
    so_far = " so far" if seeds < len(planned) else ""
    assert (f"on the benchmark's 24 layouts{so_far} (its rows above), the recipe is separated on the `blocked` ones "
            f"but both rewards rarely learn them (IQM success AUC {recipe} against {distance})") in text
