"""The benchmarks' stored JSON (benchmarks/record.py) and the prose figures quoted from it."""

import importlib.util
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _record_module():
    spec = importlib.util.spec_from_file_location("bench_record", ROOT / "benchmarks" / "record.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_stored_command_leaves_out_the_output_path_in_both_spellings():
    without = _record_module()._without_output
    assert without(["--load", "2", "--output", "/tmp/x.json", "--torch"]) == ["--load", "2", "--torch"]
    assert without(["--output=/tmp/x.json", "--steps", "5"]) == ["--steps", "5"]
    assert without(["--load", "2"]) == ["--load", "2"]


def test_the_rsl_rl_page_quotes_the_before_and_after_runs_from_their_files():
    """The figures docs/rsl-rl.md gives for the batched car's clone fix are the stored runs' rates at 4,096 envs."""
    text = (ROOT / "docs" / "rsl-rl.md").read_text()
    paragraph = text.split("Under load the overhead is noisy", 1)[1].split("\n\n", 1)[0]
    quoted = {int(n.replace(",", "")) for n in re.findall(r"\d{1,3}(?:,\d{3})+", paragraph)}

    def rates(name, table):
        data = json.loads((ROOT / "results" / "bench" / name).read_text())
        row = next(r for r in data["figures"][table] if r["envs"] == 4096)
        return {round(row["rates"]["bare (numba)"]), round(row["rates"]["rsl-rl VecEnv"])}

    before = rates("batched_env_7ec77a5.json", "busy")
    after = rates("batched_env_f66d923.json", "busy")
    quiet = {round(json.loads((ROOT / "results" / "bench" / name).read_text())["figures"]["quiet"][2]["rates"]
                   ["bare (numba)"]) for name in ("batched_env_7ec77a5.json", "batched_env_f66d923.json")}
    assert {1024, 4096} | before | after | quiet == quoted
    assert min(after) > max(before)  # the fix's claim: faster under load
    busy = json.loads((ROOT / "results" / "bench" / "batched_env_f66d923.json").read_text())["figures"]["busy"]
    overhead = next(r["overhead_percent"] for r in busy if r["envs"] == 4096)
    quiet_overhead = next(r["overhead_percent"] for r in json.loads((ROOT / "results" / "bench" / "batched_env_f66d923.json")
                          .read_text())["figures"]["quiet"] if r["envs"] == 4096)
    assert f"it read {overhead:.1f} % busy and {quiet_overhead:.1f} % quiet" in paragraph
    speedups = [a / b for a, b in zip(sorted(after, reverse=True), sorted(before, reverse=True), strict=True)]
    assert f"about {speedups[0]:.1f}x and {speedups[1]:.1f}x" in paragraph  # bare, then the rsl-rl VecEnv


def _batched(name):
    return json.loads((ROOT / "results" / "bench" / name).read_text())["figures"]


def test_the_rsl_rl_page_quotes_the_compiled_calls_before_and_after_from_their_files():
    """The rewards per step and the overheads docs/rsl-rl.md gives for the one-call kernel are the quiet rows of the
    run at the commit before (batched_env_ca3bc2f.json) and of the run right after (batched_env_c3b08f8.json)."""
    text = " ".join((ROOT / "docs" / "rsl-rl.md").read_text().split())
    paragraph = text.split("On 2026-12-24 the lookup moved into the transform's kernel", 1)[1].split("Under load", 1)[0]

    def quiet(name, envs):
        return next(r for r in _batched(name)["quiet"] if r["envs"] == envs)

    (b1, b4), (a1, a4) = ((quiet(name, 1024), quiet(name, 4096)) for name in ("batched_env_ca3bc2f.json",
                                                                             "batched_env_c3b08f8.json"))
    reward = [round(r["reward_split_us"]["reward"]) for r in (b1, b4, a1, a4)]
    assert (f"reward of {reward[0]} us a step at 1,024 envs and {reward[1]} us at 4,096, against {reward[2]} and "
            f"{reward[3]} us after") in paragraph
    overheads = [f"{r['overhead_percent']:.1f} %" for r in (b1, b4, a1, a4)]
    assert (f"overheads of {overheads[0]} and {overheads[1]} against {overheads[2]} and {overheads[3]}") in paragraph
    saved = [1 - a["reward_split_us"]["reward"] / b["reward_split_us"]["reward"] for a, b in ((a1, b1), (a4, b4))]
    assert all(0.05 < share < 0.15 for share in saved), saved  # "about a tenth of the reward's time"


def test_the_rsl_rl_page_quotes_the_sb3_ratios_of_the_stored_runs():
    """VecTTRReward keeps more than half the SB3 VecEnv's throughput at 1,024 envs in the current run, quiet and
    busy, and the range quoted for 4,096 envs under load is the stored runs' range."""
    text = " ".join((ROOT / "docs" / "rsl-rl.md").read_text().split())
    current = _batched("batched_env.json")
    assert all(r["ratios"]["sb3 throughput ratio"] > 0.5 for table in ("quiet", "busy") for r in current[table]
               if r["envs"] == 1024)
    runs = sorted((ROOT / "results" / "bench").glob("batched_env*.json"))
    busy = [next(r for r in _batched(p.name)["busy"] if r["envs"] == 4096)["ratios"]["sb3 throughput ratio"]
            for p in runs]
    number = {2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}[len(runs)]
    assert f"read from {min(busy):.2f}x to {max(busy):.2f}x in the {number} stored runs" in text


def test_the_experiments_page_quotes_the_statistics_benchmark_from_its_file():
    """The run count, draws, times and speed-ups docs/experiments.md gives are results/bench/plot_statistics.json's."""
    text = (ROOT / "docs" / "experiments.md").read_text()
    paragraph = text.split("Each interval takes 2,000 bootstrap draws.", 1)[1].split("\n\n", 1)[0]
    paragraph = " ".join(paragraph.split())
    figures = json.loads((ROOT / "results" / "bench" / "plot_statistics.json").read_text())["figures"]
    quiet, busy = figures["quiet"], figures["busy"]
    assert quiet["tables_equal"] and busy["tables_equal"]
    assert (f"On the benchmark's {figures['runs']} evaluation runs, at {figures['reps']} draws per interval, the "
            f"tables take {quiet['ttr_experiments']['wall_s']:.1f} s against {quiet['rliable']['wall_s']:.1f} s with "
            f"rliable's functions ({quiet['speedup_wall']:.1f}x; {busy['speedup_wall']:.1f}x on a busy machine)"
            ) in paragraph


def test_the_solvers_page_quotes_the_ball_control_benchmark_from_its_file():
    """The 4-D speed-ups and errors docs/solvers.md gives for the ball sample's default are ball_controls.json's, and
    the stored default rows are what control_points gives now."""
    from ttr_core.problem.dynamics import control_points
    from ttr_plugins.models.simple import Isotropic

    text = " ".join((ROOT / "docs" / "solvers.md").read_text().split())
    figures = json.loads((ROOT / "results" / "bench" / "ball_controls.json").read_text())["figures"]
    quiet = {(r["dim"], r["points"]): r for r in figures["quiet"]}
    new, old = quiet[(4, 7)], quiet[(4, 11)]
    assert new["default"] and not old["default"] and old["directions"] == 13_857
    assert (f"In 4-D the default solves {figures['speedup_quiet']['4-D']:.1f}x faster than the old one quiet and "
            f"{figures['speedup_busy']['4-D']:.1f}x busy (wall time), for a mean error of "
            f"{100 * new['mean_rel_error']:.2f} % of the mean TTR against {100 * old['mean_rel_error']:.2f} %") in text
    assert "a 4-D ball had 13,857 sampled controls" in text
    changelog = " ".join((ROOT / "CHANGELOG.md").read_text().split())
    assert (f"13,857 sampled controls before, {new['directions']:,} now; `semi_lagrangian` "
            f"{figures['speedup_quiet']['4-D']:.1f}x faster in 4-D for {100 * new['mean_rel_error']:.2f} % against "
            f"{100 * old['mean_rel_error']:.2f} % mean error") in changelog
    for row in figures["quiet"]:
        assert row["default"] == (row["points"] == control_points(Isotropic(dim=row["dim"], max_speed=1.0), None))


def test_the_sb3_page_quotes_what_the_compiled_step_cuts_from_the_stored_run():
    """What VecTTRReward and TTRRewardVector add to a step of the VecEnv they wrap, with the compiled step and with
    the general path, at 1,024 envs quiet: docs/sb3.md's figures are batched_env.json's ratios."""
    text = " ".join((ROOT / "docs" / "sb3.md").read_text().split())
    ratios = next(r for r in _batched("batched_env.json")["quiet"] if r["envs"] == 1024)["ratios"]
    added = {name: 1 / ratios[f"{name} throughput ratio"] - 1 for name in ("sb3", "sb3 general path", "gymnasium",
                                                                          "gymnasium general path")}
    assert (f"from {added['sb3 general path']:.2f} to {added['sb3']:.2f} of that step, and what `TTRRewardVector` adds "
            f"from {added['gymnasium general path']:.2f} to {added['gymnasium']:.2f}") in text
    assert added["sb3"] < added["sb3 general path"] and added["gymnasium"] < added["gymnasium general path"]


def test_the_gymnasium_page_quotes_the_one_env_goal_and_the_vector_figure_from_their_files():
    """docs/gymnasium.md's ratios over the floor (issue 27's goal, not met) now and at 21a93e1, before the transforms'
    step functions, its worst cells, and the TTRRewardVector figure before and after its compiled step are
    wrapper_overhead.json's, wrapper_overhead_21a93e1.json's and wrapper_overhead_111be32.json's."""
    import statistics

    text = " ".join((ROOT / "docs" / "gymnasium.md").read_text().split())
    bench = ROOT / "results" / "bench"
    now = json.loads((bench / "wrapper_overhead.json").read_text())["figures"]
    step_functions = json.loads((bench / "wrapper_overhead_21a93e1.json").read_text())
    before = json.loads((bench / "wrapper_overhead_111be32.json").read_text())["figures"]
    assert step_functions["commit"] == "21a93e1"
    quiet, busy = now["floor_ratios"]["quiet"], now["floor_ratios"]["busy (2)"]
    assert (f"`progress`) reads {quiet['obs, info, progress']:.2f}x quiet and {busy['obs, info, progress']:.2f}x busy, "
            f"and the median cell {quiet['median cell']:.2f}x and {busy['median cell']:.2f}x") in text
    assert quiet["obs, info, progress"] > 1.5 and busy["obs, info, progress"] > 1.5  # "not met"
    old_quiet, old_busy = (step_functions["figures"]["floor_ratios"][k] for k in ("quiet", "busy (2)"))
    assert (f"read {old_quiet['obs, info, progress']:.2f}x and {old_busy['obs, info, progress']:.2f}x for the default "
            f"cell, and {old_quiet['median cell']:.2f}x and {old_busy['median cell']:.2f}x for the median cell") in text
    for run in ("quiet", "load 2"):  # the worst cells: the three distance transforms, then ttr_goal events
        rows = now["cells"][run]
        worst = sorted((row for row in rows if row[0] != "floor"), key=lambda row: -row[6])[:3]
        assert {row[2] for row in worst} <= {"distance", "distance_potential", "distance_progress", "ttr"}
        assert all(row[2].startswith("distance") or row[1] == "ttr_goal" for row in worst)
        assert all(round(row[6], 1) in (2.2, 2.3, 2.4) for row in worst)  # "about 2.3x"
        assert 0.9 < next(row[6] for row in rows if row[0] == "floor") < 1.15  # the floor's own ratio: "about 1.0"
    after, earlier = (statistics.median(f["vector"]["overhead_us"]) for f in (now, before))
    assert f"costs {after:.1f} us per env step beyond the raw one with its compiled step, against {earlier:.1f} us" in text


def test_the_rsl_rl_page_quotes_the_overhead_ranges_of_the_stored_runs():
    """The busy range at 4,096 envs and the quiet range at 1,024 and 4,096 that docs/rsl-rl.md gives are those of the
    stored batched_env runs; the last run's busy figure is the highest."""
    text = " ".join((ROOT / "docs" / "rsl-rl.md").read_text().split())
    runs = {p.name: _batched(p.name) for p in sorted((ROOT / "results" / "bench").glob("batched_env*.json"))}
    busy = {name: next(r for r in f["busy"] if r["envs"] == 4096)["overhead_percent"] for name, f in runs.items()}
    quiet = [r["overhead_percent"] for f in runs.values() for r in f["quiet"] if r["envs"] in (1024, 4096)]
    number = {4: "four", 5: "five", 6: "six"}[len(runs)]
    assert (f"the {number} stored runs (`results/bench/batched_env*.json`) read from {min(busy.values()):.1f} % to "
            f"{max(busy.values()):.1f} %, the one before the last (`batched_env_a376232.json`) the highest") in text
    assert busy["batched_env_a376232.json"] == max(busy.values())  # "the one before the last"
    assert f"stays between {min(quiet):.1f} % and {max(quiet):.1f} %" in text
    assert f"it read {busy['batched_env_f66d923.json']:.1f} % busy and" in text


def test_the_rsl_rl_page_quotes_the_lookup_floor_from_its_file():
    """The cost of fresh states over cached ones by grid size and the env step's cost to the compiled call that
    docs/rsl-rl.md gives are those of results/bench/lookup_floor.json, and they say what the prose reads."""
    text = " ".join((ROOT / "docs" / "rsl-rl.md").read_text().split())
    figures = json.loads((ROOT / "results" / "bench" / "lookup_floor.json").read_text())["figures"]
    sizes = figures["quiet"]["by_grid_size"]
    assert sizes[0]["mb"] < 0.1 and sizes[-1]["mb"] > 64  # from L1 to beyond a 32 MB last-level cache
    car = next(row for row in sizes if row["shape"] == [81, 81, 48])
    misses = {name: row["ns_per_state"] / row["ns_per_state_cached"] for name, row in (("car", car), ("big", sizes[-1]))}
    assert (f"fresh states cost {misses['car']:.2f}x the cached ones in the car's grid of {car['mb']:.2f} MB and "
            f"{misses['big']:.2f}x in the 88 MB grid") in text
    assert misses["car"] < 1.25 < misses["big"]  # "a small part ... most of one"
    ratios = [loop["after_step_us"] / loop["replayed_us"] for f in figures.values() for loop in f["in_step_loop"].values()]
    assert f"costs the call from {min(ratios):.2f}x to {max(ratios):.2f}x" in text


def test_the_division_baseline_is_the_same_lookup():
    """benchmarks/division_lookup.py, the baseline lookup_floor.py times the kernel against, gives the kernel's values
    (within rounding) and the same outside flags, NaN and beyond-the-grid states included; the stored run's speed-up
    is the one CHANGELOG.md quotes."""
    import sys

    import numpy as np

    from ttr_core import Grid
    from ttr_core.artifact.interpolate import grid_arrays
    from ttr_core.artifact.multilinear import serial3

    spec = importlib.util.spec_from_file_location("division_lookup", ROOT / "benchmarks" / "division_lookup.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("division_lookup", module)  # numba's disk cache looks its module up by name
    spec.loader.exec_module(module)
    grid = Grid((-5.0, -5.0, -np.pi), (5.0, 5.0, np.pi), (21, 17, 12), periodic=(2,))
    rng = np.random.default_rng(3)
    values = rng.uniform(0.0, 10.0, grid.size)
    states = rng.uniform(np.array(grid.lower) - 2.0, np.array(grid.upper) + 2.0, size=(3000, 3))
    states[::97, 1] = np.nan
    states[::89, 2] = 1e300
    results = []
    for kernel in (serial3, module.divided3):
        out, outside = np.empty(len(states)), np.empty(len(states), dtype=bool)
        kernel(values, *grid_arrays(grid), states, out, outside)
        results.append((out, outside))
    (new, new_outside), (old, old_outside) = results
    assert np.array_equal(new_outside, old_outside) and new_outside.any() and not new_outside.all()
    assert np.array_equal(np.isnan(new), np.isnan(old)) and np.isnan(new).any()
    np.testing.assert_allclose(new[~np.isnan(new)], old[~np.isnan(old)], rtol=0, atol=1e-12)
    figures = json.loads((ROOT / "results" / "bench" / "lookup_floor.json").read_text())["figures"]
    quiet, busy = (figures[label]["against_division"]["speedup"] for label in ("quiet", "busy (2)"))
    assert quiet > 1.0 and busy > 1.0
    changelog = " ".join((ROOT / "CHANGELOG.md").read_text().split())
    assert f"{quiet:.2f}x faster quiet and {busy:.2f}x busy on fresh random states of the car's" in changelog


def test_the_rsl_rl_page_quotes_the_division_speedup_and_the_lookups_share_of_the_goal():
    """docs/rsl-rl.md's figures for the inverse spacing: the speed-ups are lookup_floor.json's, and the reward, the
    compiled call, the env step and the lookup's share of the goal's budget (a tenth of the env step) are the quiet
    1,024-env figures of batched_env.json and lookup_floor.json."""
    text = " ".join((ROOT / "docs" / "rsl-rl.md").read_text().split())
    figures = json.loads((ROOT / "results" / "bench" / "lookup_floor.json").read_text())["figures"]
    quiet, busy = (figures[label]["against_division"] for label in ("quiet", "busy (2)"))
    assert f"The product is {quiet['speedup']:.2f}x faster quiet and {busy['speedup']:.2f}x busy" in text
    split = next(r for r in _batched("batched_env.json")["quiet"] if r["envs"] == 1024)["reward_split_us"]
    lookup, budget = quiet["ns_per_state"] * 1024 / 1000, split["env step"] / 10
    assert (f"the reward takes {split['reward']:.0f} us of a {split['env step']:.0f} us env step at 1,024 envs, the "
            f"compiled call {split['kernel']:.0f} us of it") in text
    assert f"about {lookup:.0f} us, nearly three quarters of the goal's {budget:.0f} us by itself" in text
    assert 0.65 < lookup / budget < 0.75
