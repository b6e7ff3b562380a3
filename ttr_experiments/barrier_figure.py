"""Where the TTR reward helps, over every stored set of generated car layouts: one figure and its table.

Each experiment's ``barriers.md`` (:mod:`ttr_experiments.barriers`) gives, per layout, its
distance barrier and each reward's mean success AUC under PPO. This module collects the
layouts of the sets in :data:`SETS`, takes the recipe's AUC minus ``distance_progress``'s on
each, and writes ``results/barrier_gain.md`` (the points, and Spearman's rank correlation over
all of them: a description of runs already made, not a test) and ``results/barrier_gain.png``
(gain against barrier, one marker per set). The PNG carries the hash of the table it draws
(:data:`POINTS_KEY`), so a test can tie the figure to the stored tables.

Run ``python -m ttr_experiments.barrier_figure`` from the repository root after any of the
sets' ``ttr experiment plot``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np

from ttr_core.extras import headless_pyplot

SETS = (
    ("results/benchmark", "benchmark (24 layouts and the first confirmation's 12)"),
    ("results/goal_tied", "goal_tied (12 fresh layouts)"),
    ("results/trap_replication", "trap_replication (12 fresh traps)"),
    ("results/goal_inset", "goal_inset (12 fresh layouts)"),
)
"""The results folders drawn, with their legend labels."""

OUTPUT = "results/barrier_gain"
POINTS_KEY = "ttr-barrier-points"
"""The PNG text entry that holds the hash of the table the figure draws."""
TRAP_THRESHOLD_M = 0.25


def ppo_points(barriers_md: str, recipe: str = "recipe", other: str = "distance_progress") -> list[tuple]:
    """``(task, barrier, recipe AUC, other AUC)`` of each row of a ``barriers.md``'s PPO table."""
    section = barriers_md.split("#### PPO:", 1)
    if len(section) < 2:
        return []
    lines = [line for line in section[1].split("####", 1)[0].splitlines() if line.startswith("|")]
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    points = []
    for line in lines[2:]:
        cells = dict(zip(header, (cell.strip() for cell in line.strip("|").split("|")), strict=True))
        if cells.get(recipe, "-") == "-" or cells.get(other, "-") == "-":
            continue
        auc = {name: float(re.match(r"[\d.]+", cells[name]).group()) for name in (recipe, other)}
        points.append((cells["task"], float(cells["barrier (m)"]), auc[recipe], auc[other]))
    return points


def points_markdown(root: Path) -> str:
    """The table of every set's layouts (set, task, barrier, the two AUCs, the gain) and the correlation."""
    from scipy import stats

    lines = ["| set | task | barrier (m) | recipe | distance_progress | gain |", "| --- | --- | --- | --- | --- | --- |"]
    barriers, gains = [], []
    for folder, _ in SETS:
        path = root / folder / "barriers.md"
        if not path.is_file():
            continue
        for task, barrier, mine, theirs in ppo_points(path.read_text()):
            lines.append(f"| {Path(folder).name} | {task} | {barrier:.2f} | {mine:.2f} | {theirs:.2f} | "
                         f"{mine - theirs:+.2f} |")
            barriers.append(barrier)
            gains.append(mine - theirs)
    rho, p = stats.spearmanr(barriers, gains)
    trap = [g for b, g in zip(barriers, gains, strict=True) if b >= TRAP_THRESHOLD_M]
    rest = [g for b, g in zip(barriers, gains, strict=True) if b < TRAP_THRESHOLD_M]
    lines += ["", f"- {len(gains)} layouts under PPO: barrier against the gain (recipe minus distance_progress, "
              f"mean success AUC), Spearman rho = {rho:.2f} (p = {p:.3g})",
              f"- barrier >= {TRAP_THRESHOLD_M} m: {len(trap)} layouts, mean gain {np.mean(trap):+.2f}, the recipe "
              f"ahead on {sum(g > 0.05 for g in trap)}, behind on {sum(g < -0.05 for g in trap)}",
              f"- barrier < {TRAP_THRESHOLD_M} m: {len(rest)} layouts, mean gain {np.mean(rest):+.2f}, the recipe "
              f"ahead on {sum(g > 0.05 for g in rest)}, behind on {sum(g < -0.05 for g in rest)}", ""]
    return "\n".join(lines)


def plot_points(root: Path, table: str, path: Path) -> Path:
    """The gain against the barrier, one marker per set, with the table's hash in the PNG."""
    from ttr_core.hashing import stable_hash

    plt = headless_pyplot("the barrier figure")

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for (folder, label), marker in zip(SETS, ("o", "s", "^", "D"), strict=True):
        file = root / folder / "barriers.md"
        points = ppo_points(file.read_text()) if file.is_file() else []
        if points:
            ax.scatter([p[1] for p in points], [p[2] - p[3] for p in points], marker=marker, label=label, alpha=0.75)
    ax.axhline(0.0, color="grey", lw=0.8)
    ax.axvline(TRAP_THRESHOLD_M, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("distance barrier of the layout (m)")
    ax.set_ylabel("success AUC: recipe minus distance_progress")
    ax.set_title(f"PPO, {sum(len(c.get_offsets()) for c in ax.collections)} generated car layouts")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=100, metadata={POINTS_KEY: stable_hash(table, length=64)})
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """Write ``results/barrier_gain.md`` and ``.png`` from the stored ``barriers.md`` files."""
    root = Path(argv[0]) if argv else Path(".")
    table = points_markdown(root)
    (root / f"{OUTPUT}.md").write_text(table)
    plot_points(root, table, root / f"{OUTPUT}.png")
    print(f"wrote {root / OUTPUT}.md and .png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
