"""The reading of ``examples/experiments/failure_seeds.yaml``, and one check it raised.

``reading`` applies the config's pre-registered reading (fixed in its header before any run) to
its runs: per reward the runs that ended timing out (:func:`ttr_experiments.outcomes.timed_out`)
on the recipe's failure layouts with fresh seeds, and per candidate P(candidate > recipe) in
success AUC and whether it is promising. ``results/failure_seeds/reading.md``.

``scale-check``, post hoc and exploratory, asks what the reading could not: on ``trap3004`` the
goal inset ended at 1.00 in its three seeds where the recipe ended at 0.00, but the two ran at
different scales (the tuning chose x5 for the inset, x25 for the recipe). It trains the same
three seeds with the scales swapped, the recipe at the inset's factor and the inset at the
recipe's, and writes ``results/failure_seeds/scale_check/scale_check.md``: each arm's final
success per seed and mean success AUC, the grid's two arms beside them. Read, fixed before its
runs (2026-12-25): a run succeeds when its final success is at least one half. The scale explains
the difference if the recipe at x5 succeeds in at least 2 of the 3 seeds and the inset at x25
fails in at least 2; the inset does if the recipe at x5 fails in at least 2 and the inset at x25
succeeds in at least 2; anything else leaves it open. One layout, chosen after its result: a
lead for a test of its own, never evidence for the recipe.

``scale-failures``, exploratory, follows the check to every failure layout: the recipe at the
inset's factor, x5 (``recipe_x5``), on the grid's 7 layouts and 3 seeds, against the grid's recipe
at x25, read as the config's candidates were (:func:`reading_markdown`): promising if it times out
in at most half as many runs as the recipe, rounded down, and P(recipe_x5 > recipe) in success AUC
is at least 0.5. Fixed before its runs (2026-12-25); of its 21 runs the 3 on ``trap3004`` are the
check's, already seen. Promising would call for a confirmation on fresh layouts; nothing changes the
recipe from this alone. ``results/failure_seeds/recipe_x5/reading.md``.

    python examples/experiments/failure_seeds.py reading          # seconds: results/failure_seeds only
    python examples/experiments/failure_seeds.py scale-check      # 6 PPO runs, about 10 minutes on 2 cores
    python examples/experiments/failure_seeds.py scale-failures   # 18 more, about 15 minutes
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

CONFIG = Path("examples/experiments/failure_seeds.yaml")
OUT = Path("results/failure_seeds")
CHECK = OUT / "scale_check"
CHECK_TASK = "trap3004"
"""The one layout where the inset and the recipe parted (every seed of one against every seed of the other)."""
SWEEP = OUT / "recipe_x5"
SMALL = "recipe_x5"
"""The recipe at the inset's tuned factor, as ``scale-failures`` names it."""


def reading_markdown(rows: list[dict], recipe: str, candidates: list[str]) -> str:
    """The pre-registered reading of evaluation ``rows``: per reward its runs, its timed-out runs (``task sSEED``),
    and per candidate P(candidate > recipe) in success AUC over all runs (rliable's point estimate) and whether
    it is promising: at most half the recipe's timeouts, rounded down, and that probability at least 0.5. None
    is judged when the recipe timed out fewer than 3 times."""
    from ttr_experiments.outcomes import final_evaluations, timed_out
    from ttr_experiments.statistics import improvement_probability, pair_matrices, run_scores

    finals: dict[str, list[dict]] = {}
    for by_reward in final_evaluations(rows).values():
        for reward, runs in by_reward.items():
            finals.setdefault(reward, []).extend(runs)
    (scores,) = run_scores([dict(r, stratum="pooled") for r in rows], "auc").values()
    stuck = {reward: sorted((r["task"], int(r["seed"])) for r in runs if timed_out(r)) for reward, runs in finals.items()}
    recurs = len(stuck[recipe]) >= 3
    lines = [f"{recipe}: {len(stuck[recipe])} of {len(finals[recipe])} runs timed out; "
             + ("the failures recur, the candidates are judged" if recurs else
                "fewer than 3: the benchmark's were a seed's luck, no candidate is judged"), "",
             "| reward | runs | timed out | their runs | P(reward > recipe), success AUC | promising |",
             "| --- | --- | --- | --- | --- | --- |"]
    for reward in sorted(finals):
        probability, verdict = "-", "-"
        if reward in candidates:
            p = improvement_probability(*pair_matrices(scores, reward, recipe))
            probability = f"{p:.2f}"
            if recurs:
                verdict = "yes" if len(stuck[reward]) <= len(stuck[recipe]) // 2 and p >= 0.5 else "no"
        runs = ", ".join(f"{task} s{seed}" for task, seed in stuck[reward]) or "-"
        lines.append(f"| {reward} | {len(finals[reward])} | {len(stuck[reward])} | {runs} | {probability} | {verdict} |")
    return "\n".join(lines) + "\n"


def reading() -> None:
    from ttr_experiments.config import load_experiment
    from ttr_experiments.store import read_results

    config = load_experiment(CONFIG)
    (OUT / "reading.md").write_text(reading_markdown(read_results(OUT), config.recipe, list(config.statistics_for)))
    print(f"wrote {OUT / 'reading.md'}")


def tuned_factors() -> dict[str, float]:
    """The factor each reward's tuning chose under PPO (what ``tuning/choice.md`` shows), by reward."""
    from ttr_experiments.store import read_results
    from ttr_experiments.tuning import choose_factors

    return {reward: factor for (reward, algorithm), factor in choose_factors(read_results(OUT / "tuning")).items()
            if algorithm == "PPO"}


def swapped_arms() -> list[tuple[str, float]]:
    """``(reward, factor)`` of the check: the recipe at the inset's tuned factor, the inset at the recipe's."""
    factors = tuned_factors()
    return [("recipe", factors["recipe_inset"]), ("recipe_inset", factors["recipe"])]


def _train(job: tuple[str, str, float, int, str]) -> str:
    from ttr_experiments.config import RunSpec, load_experiment
    from ttr_experiments.training import train_run

    task, reward, factor, seed, out = job
    spec = RunSpec(task=task, reward=reward, algorithm="PPO", seed=seed, total_steps=150_000, scale_factor=factor)
    if not (Path(out) / "runs" / f"{spec.run_id}.done").exists():
        train_run(load_experiment(CONFIG), spec, Path(out))
    return spec.run_id


def _train_all(jobs: list[tuple[str, str, float, int, str]]) -> None:
    with ProcessPoolExecutor(2) as pool:
        for run_id in pool.map(_train, jobs):
            print("done", run_id, flush=True)


def check_markdown(arms: list[tuple[str, float, str, list[dict]]]) -> str:
    """Per arm ``(reward, factor, where, rows)``: its final success per seed and its mean success AUC on the
    check's layout."""
    from ttr_experiments.statistics import run_scores
    from ttr_experiments.store import last_evaluations

    lines = ["| reward | factor | trained in | final success per seed | mean success AUC |", "| --- | --- | --- | --- | --- |"]
    for reward, factor, where, rows in arms:
        rows = [r for r in rows if r["task"] == CHECK_TASK and r["reward"] == reward]
        last = last_evaluations(rows)
        finals = [f"{float(last[key]['success_rate']):.2f}" for key in sorted(last, key=lambda key: key[3])]
        (scores,) = run_scores([dict(r, stratum="one") for r in rows], "auc").values()
        auc = sum(scores[reward].values()) / len(scores[reward])
        lines.append(f"| {reward} | x{factor:g} | {where} | {', '.join(finals)} | {auc:.2f} |")
    return "\n".join(lines) + "\n"


def scale_check() -> None:
    from ttr_experiments.config import load_experiment
    from ttr_experiments.store import merge, read_results

    (grid,) = load_experiment(CONFIG).grid
    swapped = swapped_arms()
    _train_all([(CHECK_TASK, reward, factor, seed, str(CHECK)) for reward, factor in swapped for seed in grid.seeds])
    merge(CHECK)
    tuned, grid_rows, check_rows = tuned_factors(), read_results(OUT), read_results(CHECK)
    arms = [(reward, tuned[reward], "the grid (its tuned factor)", grid_rows) for reward, _ in swapped]
    arms += [(reward, factor, "swapped", check_rows) for reward, factor in swapped]
    text = check_markdown(arms)
    (CHECK / "scale_check.md").write_text(text)
    print(text, f"wrote {CHECK / 'scale_check.md'}", sep="\n")


def small_scale_rows(grid_rows: list[dict], sweep_rows: list[dict]) -> list[dict]:
    """The grid's recipe rows and the sweep's, those renamed :data:`SMALL`: what ``scale-failures`` reads."""
    return [r for r in grid_rows if r["reward"] == "recipe"] + [dict(r, reward=SMALL) for r in sweep_rows]


def scale_failures() -> None:
    import shutil

    from ttr_experiments.config import load_experiment
    from ttr_experiments.store import merge, read_results

    (grid,) = load_experiment(CONFIG).grid
    factor = dict(swapped_arms())["recipe"]
    (SWEEP / "runs").mkdir(parents=True, exist_ok=True)
    for done in (CHECK / "runs").glob(f"{CHECK_TASK}__recipe__PPO__s*.done"):  # the check's runs, the same specs
        for suffix in (".csv", ".done"):
            shutil.copyfile(done.with_suffix(suffix), SWEEP / "runs" / done.with_suffix(suffix).name)
    _train_all([(task, "recipe", factor, seed, str(SWEEP)) for task in grid.tasks for seed in grid.seeds])
    merge(SWEEP)
    text = reading_markdown(small_scale_rows(read_results(OUT), read_results(SWEEP)), "recipe", [SMALL])
    (SWEEP / "reading.md").write_text(text)
    print(text, f"wrote {SWEEP / 'reading.md'}", sep="\n")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    steps = {"reading": reading, "scale-check": scale_check, "scale-failures": scale_failures}
    parser.add_argument("step", choices=list(steps))
    steps[parser.parse_args().step]()
