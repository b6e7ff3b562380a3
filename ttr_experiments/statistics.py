"""Statistics that can separate rewards: IQMs with stratified-bootstrap intervals, the probability
of improvement and performance profiles, with rliable (Agarwal et al., NeurIPS 2021).

A score matrix holds one number per run: rows are seeds, columns are tasks. For each group
(an algorithm, and a stratum where the results have one) and each reward:

* **success AUC**: the mean success rate over the run's evaluations, the area under the
  learning curve normalized by the budget, in ``[0, 1]`` (higher is better);
* **steps to 90 %**: the first evaluation step with success >= 0.9 as a fraction of the
  run's budget, 1 where it never got there (lower is better).

``statistics_markdown`` gives, per group, the IQM of both with 95 % stratified-bootstrap
intervals, and the probability that the ``recipe`` reward improves on every other reward
(its AUC against theirs; an interval whose lower bound is above 0.5 separates them).
``plot_performance_profiles`` draws the success-AUC profiles. ``ttr experiment plot``
writes both when the experiment config names a ``recipe``.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core.extras import headless_pyplot

SUCCESS_TARGET = 0.9


def _runs(rows: list[dict]) -> dict[tuple, list[tuple[int, float]]]:
    """``(group, reward, task, seed) -> [(step, success)]`` sorted by step; group = (algorithm, stratum)."""
    runs: dict[tuple, list[tuple[int, float]]] = defaultdict(list)
    for row in rows:
        group = (row["algorithm"], row.get("stratum") or "all")
        runs[(group, row["reward"], row["task"], row["seed"])].append((row["step"], row["success_rate"]))
    return {key: sorted(points) for key, points in runs.items()}


def success_auc(points: list[tuple[int, float]]) -> float:
    """The area under the success curve ``[(step, success)]``, normalized by its last step (trapezoids)."""
    steps = np.array([p[0] for p in points], float)
    success = np.array([p[1] for p in points], float)
    if len(steps) < 2 or steps[-1] <= steps[0]:
        return float(success.mean())
    area = float(np.sum((success[1:] + success[:-1]) / 2 * np.diff(steps)))
    return area / (steps[-1] - steps[0])


def steps_to_target(points: list[tuple[int, float]]) -> float:
    """The first step with success >= 0.9 as a fraction of the last step; 1 where it never reached it."""
    last = points[-1][0]
    first = next((step for step, success in points if success >= SUCCESS_TARGET), None)
    return 1.0 if first is None or last <= 0 else first / last


def final_success(points: list[tuple[int, float]]) -> float:
    """The success rate at the last evaluation."""
    return float(points[-1][1])


METRICS = {"auc": success_auc, "steps": steps_to_target, "final": final_success}
"""The per-run scores :func:`run_scores` knows, by name."""


def run_scores(rows: list[dict], metric: str) -> dict[tuple[str, str], dict[str, dict[tuple[str, int], float]]]:
    """``group -> reward -> {(task, seed): score}`` of every run; ``metric`` a name of :data:`METRICS`."""
    measure = METRICS[metric]
    found: dict[tuple[str, str], dict[str, dict[tuple[str, int], float]]] = defaultdict(lambda: defaultdict(dict))
    for (group, reward, task, seed), points in _runs(rows).items():
        found[group][reward][(task, seed)] = measure(points)
    return found


def rectangle(scores: dict[tuple[str, int], float]) -> np.ndarray | None:
    """The ``(seeds, tasks)`` matrix of the tasks and seeds that form a complete rectangle: every task with
    the seeds all of them have, or, where no seed is common to all, the tasks of the most frequent seed."""
    tasks = sorted({task for task, _ in scores})
    all_seeds = sorted({seed for _, seed in scores})
    seeds = [s for s in all_seeds if all((t, s) in scores for t in tasks)]
    if not seeds and all_seeds:
        common = max(all_seeds, key=lambda s: (sum((t, s) in scores for t in tasks), -s))
        tasks = [t for t in tasks if (t, common) in scores]
        seeds = [s for s in all_seeds if all((t, s) in scores for t in tasks)]
    if not tasks or not seeds:
        return None
    return np.array([[scores[(t, s)] for t in tasks] for s in seeds])


def score_matrices(rows: list[dict], metric: str = "auc") -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """``(algorithm, stratum) -> reward -> (seeds, tasks)`` scores, ``metric`` a name of :data:`METRICS`.

    Only the tasks and seeds that every reward of a group has enter its matrices, so the
    rewards are compared on the same runs (:func:`pair_matrices` compares two on what they share).
    """
    matrices = {}
    for group, by_reward in run_scores(rows, metric).items():
        common = set.intersection(*(set(scores) for scores in by_reward.values()))
        shared = {reward: {key: scores[key] for key in common} for reward, scores in by_reward.items()}
        grids = {reward: rectangle(scores) for reward, scores in shared.items()}
        if all(grid is not None for grid in grids.values()):
            matrices[group] = grids
    return matrices


def pair_matrices(by_reward: dict[str, dict[tuple[str, int], float]], a: str, b: str) -> tuple | None:
    """The ``(seeds, tasks)`` matrices of rewards ``a`` and ``b`` on the runs both have, or None."""
    common = set(by_reward[a]) & set(by_reward[b])
    first = rectangle({key: by_reward[a][key] for key in common})
    if first is None:
        return None
    return first, rectangle({key: by_reward[b][key] for key in common})


def iqm(scores: np.ndarray) -> float:
    """``rliable.metrics.aggregate_iqm`` (SciPy's 25 % ``trim_mean`` over all entries), to the bit: the same
    partition and mean, without SciPy's per-call dispatch (the bootstrap calls it ``reps`` times per group)."""
    flat = np.ravel(scores)
    if flat.size == 0:
        return np.nan
    low = int(0.25 * flat.size)
    high = flat.size - low
    trimmed = np.partition(flat, (low, high - 1))[low:high]
    return np.mean(trimmed if np.issubdtype(trimmed.dtype, np.floating) else trimmed.astype(np.float64))


def _iqm(scores: np.ndarray) -> np.ndarray:
    return np.array([iqm(scores)])


def interval_estimates(matrices: dict[str, np.ndarray], reps: int = 2000, seed: int = 0) -> dict[str, tuple]:
    """Per reward: ``(IQM, lower, upper)`` with a 95 % stratified-bootstrap interval (over tasks)."""
    from rliable import library as rly

    np.random.seed(seed)  # rliable's bootstrap draws from numpy's global generator
    point, interval = rly.get_interval_estimates(matrices, _iqm, reps=reps)
    bounds = {r: np.ravel(interval[r]) for r in matrices}
    return {r: (float(np.ravel(point[r])[0]), float(bounds[r][0]), float(bounds[r][1])) for r in matrices}


def improvement_probability(scores_x: np.ndarray, scores_y: np.ndarray) -> float:
    """``rliable.metrics.probability_of_improvement`` of ``(runs_x, tasks)`` over ``(runs_y, tasks)``, to the bit,
    without a SciPy call per task: per task the Mann-Whitney U statistic (the pairs with ``x > y`` plus
    half the ties, exact in floats) over ``runs_x runs_y``, averaged over tasks. The bootstrap calls it
    ``reps`` times per pair; rliable's loop of ``mannwhitneyu`` calls took most of ``ttr experiment plot``."""
    if np.isnan(scores_x).any() or np.isnan(scores_y).any():  # SciPy's NaN policy decides
        from rliable import metrics

        return metrics.probability_of_improvement(scores_x, scores_y)
    x, y = scores_x[:, None, :], scores_y[None, :, :]
    u = np.count_nonzero(x > y, axis=(0, 1)) + 0.5 * np.count_nonzero(x == y, axis=(0, 1))
    return np.mean(u / (scores_x.shape[0] * scores_y.shape[0]))


def probability_of_improvement(matrices: dict[str, np.ndarray], recipe: str, reps: int = 2000,
                               seed: int = 0) -> dict[str, tuple[float, float, float]]:
    """P(recipe > other) with its 95 % interval, per other reward (higher scores are better)."""
    from rliable import library as rly

    pairs = {other: (matrices[recipe], matrices[other]) for other in matrices if other != recipe}
    if not pairs:
        return {}
    np.random.seed(seed)
    point, interval = rly.get_interval_estimates(pairs, improvement_probability, reps=reps)
    bounds = {o: np.ravel(interval[o]) for o in pairs}
    return {o: (float(np.ravel(point[o])[0]), float(bounds[o][0]), float(bounds[o][1])) for o in pairs}


def statistics_markdown(rows: list[dict], recipe: str, reps: int = 2000) -> str:
    """The tables of IQMs and probabilities of improvement, one section per group.

    Each reward's IQMs are over its own complete runs (tasks x seeds, shown); the probability
    that the recipe improves on a reward is over the runs both have (shown), so a partial
    experiment compares what it has.
    """
    auc, steps, final = run_scores(rows, "auc"), run_scores(rows, "steps"), run_scores(rows, "final")
    lines = []
    for group in sorted(auc):
        algorithm, stratum = group
        by_reward = auc[group]
        own = {reward: rectangle(scores) for reward, scores in by_reward.items()}
        own = {r: m for r, m in own.items() if m is not None}
        tasks = len({task for scores in by_reward.values() for task, _ in scores})
        lines += [f"### {algorithm}, {stratum} ({tasks} tasks)", "",
                  "| reward | runs (tasks x seeds) | IQM success AUC [95 % CI] | IQM steps to 90 %, fraction of the "
                  f"budget [95 % CI] | P({recipe} > reward) [95 % CI] | on (tasks x seeds) | IQM final success "
                  f"[95 % CI] | P({recipe} > reward), final success [95 % CI] |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        estimates = interval_estimates(own, reps)
        step_estimates = interval_estimates({r: rectangle(steps[group][r]) for r in own}, reps)
        final_estimates = interval_estimates({r: rectangle(final[group][r]) for r in own}, reps)
        for reward in sorted(own):
            p_text, on, p_final = "-", "-", "-"
            if recipe in by_reward and reward != recipe:
                pair = pair_matrices(by_reward, recipe, reward)
                if pair is not None:
                    p_text, on = _improvement(pair, recipe, reward, reps), f"{pair[0].shape[1]} x {pair[0].shape[0]}"
                    p_final = _improvement(pair_matrices(final[group], recipe, reward), recipe, reward, reps)
            shape = own[reward].shape
            lines.append(f"| {reward} | {shape[1]} x {shape[0]} | {_estimate(estimates[reward])} | "
                         f"{_estimate(step_estimates[reward])} | {p_text} | {on} | "
                         f"{_estimate(final_estimates[reward])} | {p_final} |")
        lines.append("")
    return "\n".join(lines)


def _estimate(value: tuple[float, float, float]) -> str:
    """``point [lower, upper]``, two decimals."""
    return f"{value[0]:.2f} [{value[1]:.2f}, {value[2]:.2f}]"


def _improvement(pair: tuple[np.ndarray, np.ndarray], recipe: str, reward: str, reps: int) -> str:
    """P(recipe > reward) [95 % CI] of a pair of ``(seeds, tasks)`` matrices, as text."""
    return _estimate(probability_of_improvement({recipe: pair[0], reward: pair[1]}, recipe, reps)[reward])


def score_distribution(scores: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """``rliable.library.score_distributions``, to the bit: the share of ``scores`` (any shape) above each
    threshold, ``(T,)``, in one comparison instead of a vectorized Python call per threshold."""
    return np.mean(np.ravel(scores)[None, :] > np.asarray(thresholds)[:, None], axis=1)


def plot_performance_profiles(rows: list[dict], path: Path, reps: int = 2000) -> Path | None:
    """The success-AUC performance profiles (fraction of runs above each threshold), a panel per group,
    each reward over its own complete runs."""
    from rliable import library as rly

    matrices = {}
    for group, by_reward in run_scores(rows, "auc").items():  # each reward on its own complete runs
        own = {reward: rectangle(scores) for reward, scores in by_reward.items()}
        if any(m is not None for m in own.values()):
            matrices[group] = {reward: m for reward, m in own.items() if m is not None}
    if not matrices:
        return None
    plt = headless_pyplot("the performance profiles")
    thresholds = np.linspace(0.0, 1.0, 41)
    fig, axes = plt.subplots(1, len(matrices), figsize=(4.5 * len(matrices), 3.4), squeeze=False)
    for ax, group in zip(axes[0], sorted(matrices), strict=True):
        np.random.seed(0)
        profiles, intervals = rly.create_performance_profile(matrices[group], thresholds, reps=reps,
                                                             custom_profile_func=score_distribution)
        for reward in sorted(profiles):
            line = ax.plot(thresholds, profiles[reward], label=reward)[0]
            ax.fill_between(thresholds, intervals[reward][0], intervals[reward][1], color=line.get_color(), alpha=0.15)
        ax.set_title(", ".join(group), fontsize=9)
        ax.set_xlabel("success AUC threshold")
        ax.set_ylabel("fraction of runs above")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


POOLED_HEADER = "<!-- the strata pooled: statistics_markdown of every task as one stratum -->\n"
"""The first line of ``statistics_pooled.md`` (the tests read the table after it)."""


def write_statistics(rows: list[dict], recipe: str, out_dir: Path, reps: int = 2000,
                     pooled: str | None = None, others: tuple[str, ...] = ()) -> list[Any]:
    """``statistics.md`` and ``performance_profiles.png`` in ``out_dir``; with a ``pooled`` label,
    ``statistics_pooled.md`` (every task as the one stratum ``pooled``); for each reward of ``others``,
    ``statistics_<reward>.md`` (its probability of improvement instead of the recipe's). Returns the paths written."""
    out_dir = Path(out_dir)
    (out_dir / "statistics.md").write_text(statistics_markdown(rows, recipe, reps))
    written = [out_dir / "statistics.md"]
    for other in others:
        path = out_dir / f"statistics_{other}.md"
        path.write_text(statistics_markdown(rows, other, reps))
        written.append(path)
    if pooled is not None:
        pooled_rows = [dict(row, stratum=pooled) for row in rows]
        (out_dir / "statistics_pooled.md").write_text(POOLED_HEADER + statistics_markdown(pooled_rows, recipe, reps))
        written.append(out_dir / "statistics_pooled.md")
    figure = plot_performance_profiles(rows, out_dir / "performance_profiles.png", reps)
    return written + ([figure] if figure else [])
