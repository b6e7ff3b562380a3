"""Which reward when: the "which reward when" table of ``docs/transforms.md``, computed from stored results.

Each situation is a slice of a stored experiment (a results folder, a learner, and a
stratum or a task). For each, the table gives the reward with the highest IQM of the
success AUC (:mod:`ttr_experiments.statistics`), the runner-up, the probability that the
best improves on the runner-up with its 95 % stratified-bootstrap interval, and the
verdict: the best reward where the interval's lower bound is above 0.5, a tie otherwise, and no verdict on
fewer than :data:`MIN_SEEDS` seeds.
Run ``python -m ttr_experiments.recommendation`` to rewrite ``results/which_reward.md``
from the stored CSVs; a test checks that the stored file is what they give.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from ttr_experiments.statistics import (
    interval_estimates,
    pair_matrices,
    probability_of_improvement,
    rectangle,
    run_scores,
)
from ttr_experiments.store import read_results


@dataclass(frozen=True)
class Situation:
    """A slice of stored results.

    Attributes:
        label: what a user would recognise, for the table's first column.
        results: the experiment's output folder, relative to the repository root.
        algorithm: the learner.
        where: ``{"stratum": ...}`` or ``{"task": ...}``: the rows kept.
        rewards: the rewards compared, with the names the table shows (stored name -> shown name).
    """

    label: str
    results: str
    algorithm: str
    where: dict = field(default_factory=dict)
    rewards: dict = field(default_factory=dict)


BENCHMARK_REWARDS = {"recipe": "progress (recipe)", "distance_progress": "distance_progress",
                     "distance": "distance", "ttr": "ttr", "sparse": "sparse"}
OUTSIDE_REWARDS = {"recipe": "progress (recipe)", "distance_progress": "distance_progress", "sparse": "sparse",
                   "env": "env (the env's own)"}
FRESH_REWARDS = {"recipe": "progress (recipe)", "distance_progress": "distance_progress"}
"""The rewards of the fresh-layout experiments (goal_tied's and goal_inset's candidates, the recipe with a tied goal
reward or an inset goal, are not other transforms)."""
PAPER_REWARDS = {"ttr_progress": "progress (recipe)", "distance_progress": "distance_progress",
                 "distance_l1": "distance", "ttr": "ttr", "sparse": "sparse"}

SITUATIONS = (
    Situation("straight line to the goal free (12 generated `open` layouts)", "results/benchmark", "PPO",
              {"stratum": "open"}, BENCHMARK_REWARDS),
    Situation("straight line to the goal blocked (12 generated `blocked` layouts)", "results/benchmark", "PPO",
              {"stratum": "blocked"}, BENCHMARK_REWARDS),
    Situation("straight line to the goal free (12 generated `open` layouts)", "results/benchmark", "SAC",
              {"stratum": "open"}, BENCHMARK_REWARDS),
    Situation("straight line to the goal blocked (12 generated `blocked` layouts)", "results/benchmark", "SAC",
              {"stratum": "blocked"}, BENCHMARK_REWARDS),
    Situation("following the distance gets stuck, barrier >= 0.25 m (6 fresh `trap` layouts)", "results/benchmark",
              "PPO", {"stratum": "trap"}, BENCHMARK_REWARDS),
    Situation("straight line blocked, barrier < 0.25 m (6 fresh `no_trap` layouts)", "results/benchmark", "PPO",
              {"stratum": "no_trap"}, BENCHMARK_REWARDS),
    Situation("straight line to the goal free (6 more fresh `open` layouts)", "results/goal_tied", "PPO",
              {"stratum": "open"}, FRESH_REWARDS),
    Situation("straight line to the goal blocked (6 more fresh `blocked` layouts)", "results/goal_tied", "PPO",
              {"stratum": "blocked"}, FRESH_REWARDS),
    Situation("straight line to the goal free (a third set of 6 fresh `open` layouts)", "results/goal_inset", "PPO",
              {"stratum": "open"}, FRESH_REWARDS),
    Situation("straight line to the goal blocked (a third set of 6 fresh `blocked` layouts)", "results/goal_inset",
              "PPO", {"stratum": "blocked"}, FRESH_REWARDS),
    Situation("following the distance gets stuck, barrier >= 0.25 m (12 more fresh `trap` layouts)",
              "results/trap_replication", "PPO", {"stratum": "trap"}, FRESH_REWARDS),
    Situation("the same 12 `trap` layouts under TRPO (tuned under TRPO)", "results/trap_trpo", "TRPO",
              {"stratum": "trap"}, FRESH_REWARDS),
    Situation("a dead end on the straight line (`car_trap`)", "results/paper", "PPO", {"task": "car_trap"},
              PAPER_REWARDS),
    Situation("outside env, a wall between start and goal (PointMaze U maze)", "results/outside", "PPO",
              {"task": "maze_u"}, OUTSIDE_REWARDS),
    Situation("outside env, dead ends picked by a rule (4 PointMaze medium and large tasks)", "results/outside_mazes",
              "PPO", {"stratum": "trap"}, OUTSIDE_REWARDS),
    Situation("outside env, nothing in the way (PointMaze open maze)", "results/outside", "PPO",
              {"task": "maze_open"}, OUTSIDE_REWARDS),
    Situation("outside env, back away to gain momentum (MountainCarContinuous)", "results/outside", "PPO",
              {"task": "mountain_car"}, OUTSIDE_REWARDS),
)
"""The situations of the table, in its order."""

OUTPUT = "results/which_reward.md"
MIN_SEEDS = 2
"""The fewest seeds a verdict needs: with one run per task the stratified bootstrap has no spread."""


def situation_rows(situation: Situation, root: Path) -> list[dict]:
    """The stored rows of one situation, rewards renamed to their shown names, as one group."""
    from ttr_core.errors import ConfigError

    try:
        stored = read_results(root / situation.results)
    except ConfigError:  # no run of that experiment has finished yet
        return []
    rows = []
    for row in stored:
        if row["algorithm"] != situation.algorithm or row["reward"] not in situation.rewards:
            continue
        if any(str(row.get(key)) != str(value) for key, value in situation.where.items()):
            continue
        rows.append({**row, "reward": situation.rewards[row["reward"]], "stratum": "all"})
    return rows


def situation_line(situation: Situation, root: Path, reps: int = 2000) -> str:
    """One table row: the situation, the evidence, best and runner-up with intervals, P(best > runner-up), verdict.

    Each reward's IQM is over its own complete runs; P(best > runner-up) over the runs both have.
    """
    by_reward = next(iter(run_scores(situation_rows(situation, root), "auc").values()), {})
    own = {reward: rectangle(scores) for reward, scores in by_reward.items()}
    own = {reward: matrix for reward, matrix in own.items() if matrix is not None}
    if len(own) < 2:
        return f"| {situation.label} | no stored runs yet | | | | |"
    estimates = interval_estimates(own, reps)
    ranked = sorted(own, key=lambda r: (-estimates[r][0], r))
    best, second = ranked[0], ranked[1]
    pair = pair_matrices(by_reward, best, second)
    p, lo, hi = probability_of_improvement({best: pair[0], second: pair[1]}, best, reps)[second]
    seeds = pair[0].shape[0]
    if seeds < MIN_SEEDS:  # a stratified bootstrap of one run per task has no spread: no verdict
        verdict = f"undecided ({seeds} seed{'s' if seeds > 1 else ''} so far)"
    elif lo > 0.5:
        verdict = f"`{best.split(' ')[0]}`"
    else:
        verdict = f"either (`{best.split(' ')[0]}` or `{second.split(' ')[0]}`)"

    def cell(reward: str) -> str:
        iqm, low, high = estimates[reward]
        seeds, tasks = own[reward].shape
        return f"`{reward}` {iqm:.2f} [{low:.2f}, {high:.2f}] ({tasks} x {seeds})"

    seeds, tasks = pair[0].shape
    return (f"| {situation.label} | {situation.algorithm}, `{situation.results}` | {cell(best)} | {cell(second)} | "
            f"{p:.2f} [{lo:.2f}, {hi:.2f}] ({tasks} x {seeds}) | {verdict} |")


def which_reward_markdown(root: Path, reps: int = 2000) -> str:
    """The whole table (see the module docstring)."""
    lines = ["| situation | evidence | best: IQM success AUC [95 % CI] (tasks x seeds) | runner-up | "
             "P(best > runner-up) [95 % CI] (shared runs) | use |", "| --- | --- | --- | --- | --- | --- |"]
    lines += [situation_line(s, root, reps) for s in SITUATIONS]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Rewrite ``results/which_reward.md`` from the stored results (run from the repository root)."""
    root = Path(argv[0]) if argv else Path(".")
    path = root / OUTPUT
    path.write_text(which_reward_markdown(root))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))


MAIN_BENCHMARK = ("results/benchmark", "examples/experiments/benchmark.yaml")
"""The benchmark's results folder and its config (which says how many seeds each learner's grid plans)."""
MAIN_STRATA = (("blocked", "where the straight line to the goal is blocked"), ("open", "where it is free"))
MAIN_LEARNERS = ("PPO", "SAC")
FRESH_SETS = (("results/benchmark", "trap", True), ("results/benchmark", "no_trap", False),
              ("results/goal_tied", "blocked", True), ("results/goal_tied", "open", False),
              ("results/goal_inset", "blocked", True), ("results/goal_inset", "open", False),
              ("results/trap_replication", "trap", True))
"""The fresh layouts of the confirmations under PPO: a results folder, a stratum, and whether the stratum is one
where the TTR should help (the straight line blocked, or following the distance stuck)."""
TRPO_SET = ("results/trap_trpo", "trap")
"""The last confirmation's layouts again under TRPO."""


def headline(root: Path, reps: int = 2000) -> str:
    """The README's one sentence on the benchmark, from the stored results.

    Per stratum of the 24 layouts and per learner (:data:`MAIN_LEARNERS`), the recipe's and
    ``distance_progress``'s IQM success AUC and P(recipe > distance_progress) with its 95 %
    interval, on the runs both have ("so far" while the learner's grid has seeds to run); then the
    range of P over the fresh layouts' sets (:data:`FRESH_SETS`, split by where the TTR should
    help), the TRPO set, and the outside mazes. A part without stored runs is left out.
    """
    from ttr_experiments.config import load_experiment, run_specs

    results, config = MAIN_BENCHMARK
    planned = {}
    if (root / config).is_file():
        for spec in run_specs(load_experiment(root / config)):
            planned.setdefault(spec.algorithm, set()).add(spec.seed)
    clauses, layouts = [], 0
    for stratum, where in MAIN_STRATA:
        parts = []
        for learner in MAIN_LEARNERS:
            found = _recipe_against(Situation("", results, learner, {"stratum": stratum}, BENCHMARK_REWARDS), root,
                                    reps, ("distance_progress",))
            if found is None:
                continue
            mine, dist, (p, low, high), seeds, tasks = found["distance_progress"]
            layouts += tasks if learner == MAIN_LEARNERS[0] else 0
            so_far = " so far" if seeds < len(planned.get(learner, ())) else ""
            first = not parts and not clauses  # the sentence's first figures name what they are
            opening, against, name = (("the recipe's IQM success AUC is ", " for `distance_progress`",
                                       "P(recipe > distance)") if first else ("", "", "P"))
            parts.append(f"{opening}{mine:.2f} against {dist:.2f}{against} under {learner} ({name} = {p:.2f} "
                         f"[{low:.2f}, {high:.2f}], {seeds} seed{'s' if seeds > 1 else ''}{so_far})")
        if parts:
            clauses.append(f"{where} " + " and ".join(parts))
    if not clauses:
        return "the benchmark has no stored runs yet"
    text = f"on the benchmark's {layouts} generated car layouts, " + ", and ".join(clauses)
    return text + _fresh_clause(root, reps) + _outside_clause(root, reps)


def _fresh_clause(root: Path, reps: int) -> str:
    """The headline's clause on the confirmations' fresh layouts: the range of P(recipe > distance_progress) over
    the sets where the TTR should help and over the others, and the TRPO set."""
    helps, others, tasks, folders, seeds = [], [], set(), set(), set()
    for results, stratum, hard in FRESH_SETS:
        found = _recipe_against(Situation("", results, "PPO", {"stratum": stratum}, BENCHMARK_REWARDS), root, reps,
                                ("distance_progress",), tasks_into=tasks)
        if found is None:
            continue
        (helps if hard else others).append(found["distance_progress"][2][0])
        folders.add(results)
        seeds.add(found["distance_progress"][3])
    if not helps or not others:
        return ""
    text = (f"; on {len(tasks)} fresh layouts in {len(folders)} more sets (PPO, {min(seeds)} seeds) P(recipe > distance) "
            f"is {_span(helps)} where the straight line is blocked or following the distance gets stuck")
    trpo = _recipe_against(Situation("", TRPO_SET[0], "TRPO", {"stratum": TRPO_SET[1]}, BENCHMARK_REWARDS), root,
                           reps, ("distance_progress",))
    if trpo is not None:
        text += f" ({trpo['distance_progress'][2][0]:.2f} on the last set's stuck layouts under TRPO)"
    return text + f" and {_span(others)} elsewhere"


def _span(values: list[float]) -> str:
    low, high = min(values), max(values)
    return f"{low:.2f}" if f"{low:.2f}" == f"{high:.2f}" else f"{low:.2f} to {high:.2f}"


def _outside_clause(root: Path, reps: int) -> str:
    """The headline's clauses on the outside mazes: the U maze, then the four dead ends picked by a rule
    (each left out until its runs are stored), the recipe against the distance and sparse."""
    clauses = (("results/outside", {"task": "maze_u"}, "in PointMaze's U maze, an env the project did not write, "
                "with the wall between start and goal"),
               ("results/outside_mazes", {"stratum": "trap"}, "on four dead ends picked by a rule in its medium and "
                "large mazes"))
    text = ""
    for results, where, label in clauses:
        found = _recipe_against(Situation("", results, "PPO", where, OUTSIDE_REWARDS), root, reps,
                                ("distance_progress", "sparse"))
        if found is None:
            continue
        (mine, dist, p_dist, seeds, _), (_, sparse, p_sparse, _, _) = found["distance_progress"], found["sparse"]
        text += (f"; {label} ({seeds} seeds), the recipe's IQM success AUC is {mine:.2f} against {dist:.2f} for "
                 f"`distance_progress` (P = {p_dist[0]:.2f}) and {sparse:.2f} for `sparse` (P = {p_sparse[0]:.2f})")
    return text


def _recipe_against(situation: Situation, root: Path, reps: int, names: tuple[str, ...],
                    tasks_into: set | None = None) -> dict | None:
    """``{reward: (recipe IQM, its IQM, (P(recipe > it), low, high), seeds, tasks)}`` for each reward of ``names``
    on the runs it shares with the recipe, or None before all of them have runs in common with the recipe (the
    shared tasks' names are added to ``tasks_into``)."""
    by_reward = next(iter(run_scores(situation_rows(situation, root), "auc").values()), {})
    recipe = "progress (recipe)"
    if recipe not in by_reward or any(name not in by_reward for name in names):
        return None
    found = {}
    for name in names:
        pair = pair_matrices(by_reward, recipe, name)
        if pair is None:  # no runs in common yet
            return None
        first, second = pair
        estimates = interval_estimates({recipe: first, name: second}, reps)
        p = probability_of_improvement({recipe: first, name: second}, recipe, reps)[name]
        found[name] = (estimates[recipe][0], estimates[name][0], tuple(p), first.shape[0], first.shape[1])
    if tasks_into is not None:
        tasks_into.update(task for task, _ in by_reward[recipe])
    return found
