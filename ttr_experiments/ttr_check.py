"""Each task's TTR as its rewards read it: did the solve converge, and what phi the start area reads.

A reward that reads phi (the recipe's ``progress``, the paper's ``ttr``) is only as good as
the TTR behind it. The check solves each distinct TTR of an experiment's tasks afresh (the
task's own model, and each reward's ``model:``), records whether the solver converged
(:class:`~ttr_core.errors.NotConvergedWarning`), and reads phi at start states drawn as the
runs draw them (:func:`~ttr_experiments.envs.start_states`): the share with a finite phi,
their median and 90th percentile. A start-area phi far above what crossing the arena takes
(about 20 s for the cars at 1 m/s) is a TTR that sees no way through at the model's turning
radius and leaks a value through the grid's interpolation instead, a solve that does not
converge: the paper's ``ttr`` reward then pays hundreds a step for standing anywhere.

Run:
    python -m ttr_experiments.ttr_check examples/experiments/benchmark.yaml [--tasks T ...]

writes ``ttr_check.md`` into the experiment's output directory and prints it.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

from ttr_core.errors import NotConvergedWarning
from ttr_experiments.config import ExperimentConfig, RewardSpec, load_experiment, output_dir

COLUMNS = ("task", "stratum", "model", "rewards", "sweeps", "converged", "start finite", "start phi median",
           "start phi p90", "cap")


def reads_phi(reward: RewardSpec) -> bool:
    """Whether the reward's transform reads the TTR (not a distance or the sparse reward)."""
    from ttr_core.plugins.registry import get_registry

    entry = get_registry().entries["transform"].get(reward.transform)
    return reward.transform != "sparse" and not hasattr(getattr(entry, "cls", None), "distance")


def ttr_groups(config: ExperimentConfig) -> dict[str, list[str]]:
    """``model name (and goal inset) -> the rewards reading phi of that TTR`` (the task's own model keyed ``""``)."""
    groups: dict[str, list[str]] = {}
    for name, reward in config.rewards.items():
        if reads_phi(reward):
            key = (reward.model["name"] if reward.model else "") + (
                f", goal inset {reward.goal_inset}" if reward.goal_inset is not None else "")
            groups.setdefault(key, []).append(name)
    return groups


def check_task(config: ExperimentConfig, task: str, samples: int = 256) -> list[dict]:
    """One row per TTR of ``task`` that some reward reads (:data:`COLUMNS`)."""
    from ttr_adapters.batch import TTRRewardFunction
    from ttr_core.pipeline import TTRProblem
    from ttr_experiments.envs import reward_config, start_states, task_stratum

    spec, rows = config.tasks[task], []
    for rewards in ttr_groups(config).values():
        reward = config.rewards[rewards[0]]
        data = reward_config(spec, reward, config.gamma)
        problem = TTRProblem.from_config(data)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", NotConvergedWarning)
            ttr = problem.solve()
        function = TTRRewardFunction(data, ttr=ttr)
        # unreachable nodes read +inf here, not the cap the rewards read: a start state with an unreachable
        # corner has no finite phi (ttr_core.artifact.ttr: the cap is the largest finite value)
        phi = ttr.with_policy(unreachable_value=np.inf).evaluate(start_states(spec, function, samples))[0]
        finite = phi[np.isfinite(phi)]
        rows.append({"task": task, "stratum": task_stratum(spec), "model": data["model"]["name"],
                     "rewards": ", ".join(rewards), "sweeps": ttr.metadata["solve_stats"].get("sweeps"),
                     "converged": not any(issubclass(w.category, NotConvergedWarning) for w in caught),
                     "start finite": float(np.isfinite(phi).mean()),
                     "start phi median": float(np.median(finite)) if finite.size else float("nan"),
                     "start phi p90": float(np.percentile(finite, 90)) if finite.size else float("nan"),
                     "cap": float(ttr.cap)})
    return rows


def check_markdown(rows: list[dict]) -> str:
    """``ttr_check.md``: two count lines (start areas with unreachable states, unconverged solves) and the table."""
    unreachable = [f"{row['task']} ({row['model']}, {row['start finite']:.2f} reachable)" for row in rows
                   if row["start finite"] < 1.0]
    unconverged = [f"{row['task']} ({row['model']})" for row in rows if not row["converged"]]
    lines = ["# TTR check", "",
             "Each task's TTR as the rewards that read phi see it, solved afresh: the solver's sweeps, whether it "
             "converged, and phi at start states drawn as the runs draw them (`python -m ttr_experiments.ttr_check`): "
             "the share whose grid corners are all reachable (start finite), their median and 90th percentile, and "
             "the cap, the value the rewards read where the TTR is unreachable (the largest finite phi).", "",
             f"{len(unreachable)} of {len(rows)} TTRs are unreachable from part of the start area"
             + (f": {', '.join(unreachable)}." if unreachable else "."), "",
             f"{len(unconverged)} of {len(rows)} solves did not converge"
             + (f": {', '.join(unconverged)}." if unconverged else "."), "",
             "| " + " | ".join(COLUMNS) + " |", "| " + " | ".join("---" for _ in COLUMNS) + " |"]
    for row in rows:
        lines.append(f"| {row['task']} | {row['stratum']} | {row['model']} | {row['rewards']} | {row['sweeps']} | "
                     f"{'yes' if row['converged'] else 'no'} | {row['start finite']:.2f} | "
                     f"{_value(row['start phi median'])} | {_value(row['start phi p90'])} | {row['cap']:.1f} |")
    return "\n".join(lines + [""])


def _value(value: float) -> str:
    return "-" if value != value else f"{value:.1f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m ttr_experiments.ttr_check", description=__doc__.split("\n")[0])
    parser.add_argument("config", help="an experiment config (YAML)")
    parser.add_argument("--tasks", nargs="*", help="only these tasks (default: every task of the config)")
    parser.add_argument("--samples", type=int, default=256, help="start states per task (default: 256)")
    args = parser.parse_args(argv)
    config = load_experiment(args.config)
    tasks = args.tasks or list(config.tasks)
    unknown = [task for task in tasks if task not in config.tasks]
    if unknown:
        print(f"--tasks: no task {unknown[0]!r} in {args.config}; it has {', '.join(config.tasks)}", file=sys.stderr)
        return 2
    rows = []
    for k, task in enumerate(tasks, 1):
        rows += check_task(config, task, args.samples)
        print(f"  {task}: {k}/{len(tasks)}", file=sys.stderr)
    text = check_markdown(rows)
    path = Path(output_dir(config)) / "ttr_check.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    print(text)
    print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
