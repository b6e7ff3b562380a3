"""A confirmation's verdict: its hypothesis about the recipe, tested on the stored runs, unrounded.

A confirmation fixes its hypothesis in its config's header before any run (``P(recipe >
distance_progress) >= 0.75`` in success AUC, with the 95 % interval's lower bound above 0.5);
``hypothesis:`` states it as data (:class:`~ttr_experiments.config.HypothesisSpec`), and
``ttr experiment plot`` writes ``hypothesis.md``: the estimate and its interval to four
decimals, each condition, and the verdict. The verdict reads the unrounded estimate: the
two-decimal tables of ``statistics.md`` print a probability of 0.7454 as 0.75, which does
not reach a bar of 0.75.

The probability is :func:`~ttr_experiments.statistics.probability_of_improvement` over the
runs both rewards have (the same numbers as ``statistics.md``'s, before rounding).
"""

from __future__ import annotations

from pathlib import Path

from ttr_experiments.config import HypothesisSpec
from ttr_experiments.statistics import pair_matrices, probability_of_improvement, run_scores

COLUMNS = ("learner", "stratum", "runs (tasks x seeds)", "P(recipe > against)", "95 % CI", "P at least",
           "lower bound above", "verdict")


def hypothesis_verdict(rows: list[dict], recipe: str, spec: HypothesisSpec, reps: int = 2000) -> dict | None:
    """The estimate, its interval and the verdict of ``spec`` on ``rows``, or None before both rewards have runs.

    Returns:
        ``{"algorithm", "stratum", "tasks", "seeds", "probability", "lower", "upper", "met"}``, the
        numbers unrounded.
    """
    kept = [row for row in rows if spec.algorithm in (None, row["algorithm"])]
    if spec.stratum is None:  # every task as the one stratum
        kept = [dict(row, stratum="all") for row in kept]
    scores = run_scores(kept, "auc")
    algorithms = sorted({algorithm for algorithm, _ in scores})
    group = (spec.algorithm or (algorithms[0] if len(algorithms) == 1 else None), spec.stratum or "all")
    by_reward = scores.get(group, {})
    if recipe not in by_reward or spec.against not in by_reward:
        return None
    pair = pair_matrices(by_reward, recipe, spec.against)
    if pair is None:
        return None
    point, lower, upper = probability_of_improvement({recipe: pair[0], spec.against: pair[1]}, recipe,
                                                     reps)[spec.against]
    return {"algorithm": group[0], "stratum": group[1], "tasks": pair[0].shape[1], "seeds": pair[0].shape[0],
            "probability": point, "lower": lower, "upper": upper,
            "met": point >= spec.at_least and lower > spec.lower_above}


def hypothesis_markdown(rows: list[dict], recipe: str, spec: HypothesisSpec, reps: int = 2000) -> str:
    """``hypothesis.md``: the hypothesis in words, then a table of one row (:data:`COLUMNS`)."""
    verdict = hypothesis_verdict(rows, recipe, spec, reps)
    where = f"stratum `{spec.stratum}`" if spec.stratum else "every task"
    lines = ["# Hypothesis", "",
             f"P({recipe} > {spec.against}) in success AUC, on {where}, at least {spec.at_least:g}, with the "
             f"95 % interval's lower bound above {spec.lower_above:g} (the verdict reads the unrounded estimate).", ""]
    if verdict is None:
        return "\n".join(lines + ["No runs of both rewards yet.", ""])
    lines += ["| " + " | ".join(COLUMNS).replace("recipe", recipe).replace("against", spec.against) + " |",
              "| " + " | ".join("---" for _ in COLUMNS) + " |",
              f"| {verdict['algorithm']} | {verdict['stratum']} | {verdict['tasks']} x {verdict['seeds']} | "
              f"{verdict['probability']:.4f} | [{verdict['lower']:.4f}, {verdict['upper']:.4f}] | "
              f"{'yes' if verdict['probability'] >= spec.at_least else 'no'} ({spec.at_least:g}) | "
              f"{'yes' if verdict['lower'] > spec.lower_above else 'no'} ({spec.lower_above:g}) | "
              f"{'met' if verdict['met'] else 'not met'} |", ""]
    return "\n".join(lines)


def write_hypothesis(rows: list[dict], recipe: str, spec: HypothesisSpec, out_dir: Path, reps: int = 2000) -> Path:
    """``hypothesis.md`` in ``out_dir``; returns its path."""
    path = Path(out_dir) / "hypothesis.md"
    path.write_text(hypothesis_markdown(rows, recipe, spec, reps))
    return path
