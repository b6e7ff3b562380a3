"""The paper's figures from an experiment's results, and a summary table.

* ``learning_curves.png`` (Figs. 3 and 4): success rate against environment steps, one
  panel per task and algorithm, one line per reward (mean over seeds, band: min to max).
* ``ttr_<task>.png`` (Fig. 1) and ``visits_<task>_<algorithm>.png`` (Fig. 5): the TTR slices and
  where training went (:mod:`ttr_experiments.maps`).
* ``summary.md``: steps to 90 % success and final success per (task, algorithm, reward).
* ``barriers.md``: each reward's success by the layout's distance barrier, where the tasks'
  envs report one (:mod:`ttr_experiments.barriers`).
* ``outcomes.md``: how each reward's runs end, goal, collision or time limit
  (:mod:`ttr_experiments.outcomes`).
* ``head_to_head.md``: the recipe against each reward, task by task (:mod:`ttr_experiments.head_to_head`).
* ``hypothesis.md``: where the config states a ``hypothesis``, its verdict from the unrounded estimate
  (:mod:`ttr_experiments.hypothesis`).
* ``curves.md`` and ``lengths.md``: the success rate and the mean episode length at every
  evaluation, one column per (task, algorithm, reward).
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core.extras import headless_pyplot
from ttr_experiments.config import ExperimentConfig
from ttr_experiments.maps import plot_ttr, plot_visits
from ttr_experiments.store import last_evaluations, read_results

SUCCESS_TARGET = 0.9


def curves(rows: list[dict], column: str = "success_rate") -> dict[tuple[str, str, str], dict[int, list[float]]]:
    """``(task, algorithm, reward) -> {step: [column per seed]}`` (the success rate by default)."""
    table: dict[tuple[str, str, str], dict[int, list[float]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        table[(row["task"], row["algorithm"], row["reward"])][row["step"]].append(row[column])
    return table


def summarize(rows: list[dict]) -> list[dict[str, Any]]:
    """Per (task, algorithm, reward): seeds, steps until the mean success first reaches 90 %
    (and for each seed, None where it never did), final mean success and final collision
    rate (at each run's last evaluation)."""
    table = curves(rows)
    last = last_evaluations(rows)
    summary = []
    for (task, algorithm, reward), by_step in sorted(table.items()):
        finals = [r for k, r in last.items() if k[:3] == (task, algorithm, reward)]
        complete = {step: v for step, v in by_step.items() if len(v) == len(finals)}
        reached = next((step for step in sorted(complete) if np.mean(complete[step]) >= SUCCESS_TARGET), None)
        per_seed = []
        for key in sorted(last):
            if key[:3] != (task, algorithm, reward):
                continue
            steps = sorted((r["step"], r["success_rate"]) for r in rows
                           if (r["task"], r["algorithm"], r["reward"], int(r["seed"])) == key)
            per_seed.append(next((step for step, rate in steps if rate >= SUCCESS_TARGET), None))
        summary.append({
            "task": task, "algorithm": algorithm, "reward": reward, "seeds": len(finals),
            "steps_to_90_per_seed": per_seed,
            "steps": max(r["step"] for r in finals),
            "steps_to_90": reached,
            "final_success": float(np.mean([r["success_rate"] for r in finals])),
            "final_collision": float(np.mean([r["collision_rate"] for r in finals])),
        })  # fmt: skip
    return summary


def summary_markdown(summary: list[dict[str, Any]]) -> str:
    """The summary as a Markdown table."""
    lines = ["| task | algorithm | reward | seeds | steps | steps to 90 % (mean curve) | each seed | final success "
             "| final collisions |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for s in summary:
        reached = f"{s['steps_to_90']:,}" if s["steps_to_90"] is not None else "not reached"
        each = ", ".join("-" if v is None else f"{v / 1000:.0f}k" for v in s.get("steps_to_90_per_seed", []))
        lines.append(f"| {s['task']} | {s['algorithm']} | {s['reward']} | {s['seeds']} | {s['steps']:,} | {reached} | "
                     f"{each} | {s['final_success']:.2f} | {s['final_collision']:.2f} |")
    return "\n".join(lines) + "\n"


def curves_markdown(rows: list[dict], column: str = "success_rate", digits: int = 2) -> str:
    """The learning curves as a Markdown table: one row per evaluation step, one column per
    (task, algorithm, reward), ``column`` (the success rate by default; ``"mean_length"``
    for the episode length) at that step, the mean over seeds."""
    table = curves(rows, column)
    keys = sorted(table)
    steps = sorted({step for by_step in table.values() for step in by_step})
    many_tasks = len({k[0] for k in keys}) > 1 or len({k[1] for k in keys}) > 1
    names = ["/".join(k) if many_tasks else k[2] for k in keys]
    lines = ["| steps | " + " | ".join(names) + " |", "| --- |" + " --- |" * len(keys)]
    for step in steps:
        cells = [f"{np.mean(table[k][step]):.{digits}f}" if step in table[k] else "" for k in keys]
        lines.append(f"| {step:,} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_learning_curves(rows: list[dict], path: Path) -> Path:
    """Success rate against steps, a panel per (task, algorithm), a line per reward."""
    plt = headless_pyplot("the experiment's figures")
    table = curves(rows)
    tasks = sorted({k[0] for k in table})
    algorithms = sorted({k[1] for k in table})
    rewards = sorted({k[2] for k in table})
    palette = plt.cm.tab10 if len(rewards) <= 10 else plt.cm.tab20  # tab20 pairs light and dark shades
    colors = {r: palette(i % palette.N) for i, r in enumerate(rewards)}
    fig, axes = plt.subplots(len(tasks), len(algorithms), figsize=(5 * len(algorithms), 3.6 * len(tasks)),
                             squeeze=False, sharey=True)
    for i, task in enumerate(tasks):
        for j, algorithm in enumerate(algorithms):
            ax = axes[i][j]
            if not any((task, algorithm, reward) in table for reward in rewards):
                ax.set_visible(False)  # this task was not run with this algorithm
                continue
            ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x / 1000:.0f}k"))
            for reward in rewards:
                by_step = table.get((task, algorithm, reward))
                if not by_step:
                    continue
                steps = np.array(sorted(by_step))
                values = [by_step[s] for s in steps]
                mean = np.array([np.mean(v) for v in values])
                ax.plot(steps, mean, color=colors[reward], label=f"{reward} ({len(values[0])})")
                ax.fill_between(steps, [min(v) for v in values], [max(v) for v in values], color=colors[reward],
                                alpha=0.15)
            ax.axhline(SUCCESS_TARGET, color="grey", linewidth=0.6, linestyle=":")
            ax.set_title(f"{task}, {algorithm}")
            ax.set_xlabel("environment steps")
            ax.set_ylim(-0.03, 1.03)
            if j == 0:
                ax.set_ylabel("success rate")
            ax.legend(fontsize=7, loc="upper left", title="reward (seeds)", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_experiment(config: ExperimentConfig, out_dir: Path) -> list[Path]:
    """Write every figure, ``summary.md`` and ``curves.md`` into ``out_dir``, and refresh the
    generated blocks of the config's ``pages``; returns the paths written."""
    out_dir = Path(out_dir)
    written = []
    if config.tuning is not None and (out_dir / "tuning" / "runs").is_dir():
        from ttr_experiments.tuning import FOLDER, write_choice

        written.append(write_choice(config, out_dir, read_results(out_dir / FOLDER)))
    rows = read_results(out_dir)
    written.append(plot_learning_curves(rows, out_dir / "learning_curves.png"))
    summary = summarize(rows)
    (out_dir / "summary.md").write_text(summary_markdown(summary))
    written.append(out_dir / "summary.md")
    (out_dir / "curves.md").write_text(curves_markdown(rows))
    (out_dir / "lengths.md").write_text(curves_markdown(rows, "mean_length", 0))
    written += [out_dir / "curves.md", out_dir / "lengths.md"]
    for task in sorted({r["task"] for r in rows}):
        ttr_figure = plot_ttr(config, task, out_dir / f"ttr_{task}.png")
        if ttr_figure is None:
            continue  # the slice and visit figures need a position pair and an angle
        written.append(ttr_figure)
        for algorithm in sorted({r["algorithm"] for r in rows if r["task"] == task}):
            rewards = sorted({r["reward"] for r in rows if r["task"] == task and r["algorithm"] == algorithm})
            path = plot_visits(out_dir, config, task, algorithm, rewards, out_dir / f"visits_{task}_{algorithm}.png")
            if path is not None:
                written.append(path)
    from ttr_experiments.barriers import write_barriers

    barriers = write_barriers(config, rows, out_dir)
    if barriers is not None:
        written.append(barriers)
    from ttr_experiments.outcomes import write_outcomes

    outcomes = write_outcomes(rows, config.recipe, out_dir)
    if outcomes is not None:
        written.append(outcomes)
    from ttr_experiments.head_to_head import write_head_to_head

    head_to_head = write_head_to_head(rows, config.recipe, out_dir)
    if head_to_head is not None:
        written.append(head_to_head)
    if config.recipe is not None:
        try:
            from ttr_experiments.statistics import write_statistics

            written += write_statistics(rows, config.recipe, out_dir, pooled=config.pooled_statistics,
                                        others=tuple(config.statistics_for))
            if config.hypothesis is not None:
                from ttr_experiments.hypothesis import write_hypothesis

                written.append(write_hypothesis(rows, config.recipe, config.hypothesis, out_dir))
        except ImportError as exc:
            print(f"statistics.md not written: it needs rliable ({exc}); pip install \"ttr-shaping[stats]\"")
    from ttr_experiments.pages import refresh_page

    for page in config.pages:
        if refresh_page(Path(page), Path(".")):
            written.append(Path(page))
    return written
