"""Fair tuning: every reward gets the same budget for its scale, spent on tasks held out of the grid.

An experiment config with a ``tuning`` section (:class:`~ttr_experiments.config.TuningSpec`)
first trains each tuned reward at every scale factor of ``factors`` (multiplying the
scale that ``scale_to_goal`` or ``params.scale`` gives) on the tuning tasks, for each
algorithm and tuning seed: ``len(factors) x len(tasks) x len(seeds)`` runs per reward and
algorithm, the same for all. Those runs go to ``<output>/tuning/`` (their reward column
reads ``name@factor``). The factor with the highest mean success AUC over the tuning
runs (ties: the factor nearest 1) is the reward's scale factor in the evaluation grid,
which never trains on a tuning task. ``<output>/tuning/choice.md`` records the budget,
each factor's mean AUC and the choice.

Example::

    tuning: {tasks: [tune0, tune1], factors: [0.25, 1, 4], seeds: [0], total_steps: 100000}
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path
from typing import Any

from ttr_experiments.config import ExperimentConfig, RunSpec, TuningSpec
from ttr_experiments.statistics import success_auc

FOLDER = "tuning"
"""The tuning runs' folder inside the experiment's output."""


def tuned_rewards(config: ExperimentConfig) -> list[str]:
    """The rewards the tuning covers: its ``rewards``, or every reward that has a scale."""
    tuning = config.tuning
    if tuning is None:
        return []
    if tuning.rewards is not None:
        return list(tuning.rewards)
    return [name for name, reward in config.rewards.items() if has_scale(reward)]


def has_scale(reward: Any) -> bool:
    """Whether a reward has a scale to tune: ``scale_to_goal`` or a ``scale`` parameter."""
    return bool(reward.scale_to_goal or "scale" in reward.params)


def tuning_specs(config: ExperimentConfig) -> list[RunSpec]:
    """Every tuning run: reward x factor x algorithm x task x seed, seed-major."""
    tuning: TuningSpec | None = config.tuning
    if tuning is None:
        return []
    steps = tuning.total_steps or config.total_steps
    return [RunSpec(task, reward, algorithm, seed, steps, scale_factor=float(factor), tuning=True)
            for seed in tuning.seeds for task in tuning.tasks
            for algorithm in tuning.algorithms or list(config.algorithms)
            for reward in tuned_rewards(config) for factor in tuning.factors]


def split_label(label: str) -> tuple[str, float]:
    """``"name@0.25" -> ("name", 0.25)``: a tuning run's reward column."""
    name, _, factor = label.rpartition("@")
    return name, float(factor)


def factor_scores(rows: list[dict]) -> dict[tuple[str, str], dict[float, list[float]]]:
    """``(reward, algorithm) -> {factor: [success AUC of each tuning run]}`` from the tuning rows."""
    runs: dict[tuple, list[tuple[int, float]]] = defaultdict(list)
    for row in rows:
        runs[(row["reward"], row["algorithm"], row["task"], row["seed"])].append((row["step"], row["success_rate"]))
    scores: dict[tuple[str, str], dict[float, list[float]]] = defaultdict(lambda: defaultdict(list))
    for (label, algorithm, _task, _seed), points in runs.items():
        name, factor = split_label(label)
        scores[(name, algorithm)][factor].append(success_auc(sorted(points)))
    return scores


def choose_factors(rows: list[dict]) -> dict[tuple[str, str], float]:
    """``(reward, algorithm) -> factor``: the highest mean AUC, ties going to the factor nearest 1."""
    choice = {}
    for key, by_factor in factor_scores(rows).items():
        choice[key] = max(by_factor, key=lambda f: (round(sum(by_factor[f]) / len(by_factor[f]), 9), -abs(math.log(f))))
    return choice


def choice_markdown(config: ExperimentConfig, rows: list[dict]) -> str:
    """The tuning budget, each factor's mean success AUC and the chosen factor, as markdown."""
    tuning = config.tuning
    scores, choice = factor_scores(rows), choose_factors(rows)
    factors = sorted(float(f) for f in tuning.factors)
    budget = len(tuning.factors) * len(tuning.tasks) * len(tuning.seeds)
    lines = [f"Tuning budget: {budget} runs per reward and algorithm ({len(tuning.factors)} scale factors x "
             f"{len(tuning.tasks)} tuning tasks x {len(tuning.seeds)} seeds, "
             f"{tuning.total_steps or config.total_steps:,} steps each), on {', '.join(tuning.tasks)}.", "",
             "| reward | algorithm | " + " | ".join(f"x{f:g}" for f in factors) + " | chosen |",
             "| --- | --- | " + " | ".join("---" for _ in factors) + " | --- |"]
    for (reward, algorithm) in sorted(scores):
        cells = []
        for f in factors:
            values = scores[(reward, algorithm)].get(f)
            cells.append(f"{sum(values) / len(values):.2f} ({len(values)})" if values else "-")
        lines.append(f"| {reward} | {algorithm} | " + " | ".join(cells) + f" | x{choice[(reward, algorithm)]:g} |")
    return "\n".join(lines) + "\n"


def write_choice(config: ExperimentConfig, out_dir: Path, rows: list[dict]) -> Path:
    """Write ``<out_dir>/tuning/choice.md``; returns its path."""
    path = Path(out_dir) / FOLDER / "choice.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("# Tuning\n\nMean success AUC of each scale factor (runs), and the factor the evaluation "
                    "grid uses.\n\n" + choice_markdown(config, rows))
    return path


def with_factors(specs: list[RunSpec], choice: dict[tuple[str, str], float]) -> list[RunSpec]:
    """The evaluation runs with each tuned reward's chosen scale factor."""
    return [RunSpec(s.task, s.reward, s.algorithm, s.seed, s.total_steps,
                    scale_factor=choice.get((s.reward, s.algorithm), s.scale_factor)) for s in specs]
