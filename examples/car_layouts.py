"""Draw generated car layouts, with the start area, the goal and each layout's stratum.

A layout is data (``ttr_tasks.layouts``): a list of boxes, or a generator and a seed,
which both car envs take as ``layout=``. This script draws two seeds of each generator into
``docs/images/car_layouts.png`` (the picture on docs/tasks/car.md).

Run: python examples/car_layouts.py [--output docs/images/car_layouts.png] [--seeds 0 1]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from ttr_tasks.car_layout import (  # noqa: E402
    ARENA,
    GOAL_LOWER,
    GOAL_UPPER,
    START_LOWER,
    START_UPPER,
    car_layout,
)
from ttr_tasks.layouts import GENERATORS  # noqa: E402


def draw(output: str | Path = "docs/images/car_layouts.png", seeds: tuple[int, ...] = (0, 1)) -> list[dict]:
    """Draw ``seeds`` of every generator; returns each layout's generator, seed, stratum and box count."""
    generators = sorted(GENERATORS)
    fig, axes = plt.subplots(len(seeds), len(generators), figsize=(3 * len(generators), 3 * len(seeds)),
                             squeeze=False)
    drawn = []
    (x0, y0), (x1, y1) = ARENA
    for row, seed in enumerate(seeds):
        for col, generator in enumerate(generators):
            layout = car_layout({"generator": generator, "seed": seed})
            ax = axes[row][col]
            ax.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, linewidth=2))
            for b in layout.obstacles:
                (bx0, by0), (bx1, by1) = b.bounds((0, 1))
                ax.add_patch(patches.Rectangle((bx0, by0), bx1 - bx0, by1 - by0, color="dimgray"))
            ax.add_patch(patches.Rectangle(START_LOWER, START_UPPER[0] - START_LOWER[0], START_UPPER[1] - START_LOWER[1],
                                           color="tab:blue", alpha=0.4))
            ax.add_patch(patches.Rectangle(GOAL_LOWER[:2], GOAL_UPPER[0] - GOAL_LOWER[0], GOAL_UPPER[1] - GOAL_LOWER[1],
                                           color="tab:green", alpha=0.7))
            ax.plot([0, 4], [-3.5, 4], color="tab:red", linestyle=":", linewidth=1)  # the straight line of the stratum
            ax.set_xlim(x0 - 0.3, x1 + 0.3)
            ax.set_ylim(y0 - 0.3, y1 + 0.3)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{generator}, seed {seed}: {layout.stratum}", fontsize=9)
            drawn.append({"generator": generator, "seed": seed, "stratum": layout.stratum,
                          "boxes": len(layout.obstacles)})
    fig.tight_layout()
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=90)
    plt.close(fig)
    return drawn


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="docs/images/car_layouts.png")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    args = parser.parse_args()
    for item in draw(args.output, tuple(args.seeds)):
        print(item)
