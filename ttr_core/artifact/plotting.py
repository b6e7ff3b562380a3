"""2-D slices of a TTR function as a matplotlib figure (the paper's Fig. 1)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ttr_core.extras import require


def plot_slices(
    ttr: Any,
    problem: Any,
    path: str | Path,
    slice_values: list[float],
    dims: tuple[int, int] = (0, 1),
    resolution: int = 200,
    slice_dim: int | None = None,
    regions: list[tuple[list[float], list[float], str]] | None = None,
    metadata: dict[str, str] | None = None,
) -> Path:
    """Write a PNG with one panel per value of the remaining dimension.

    The other dimensions beyond ``dims`` and the sliced one are held at the grid's
    centre. The goal's region is outlined in each panel.

    Args:
        ttr: a TTR artifact (grid or decomposed).
        problem: the :class:`~ttr_core.pipeline.TTRProblem` it solves.
        path: PNG file to write.
        slice_values: values of the sliced dimension, one panel each.
        dims: the two plotted state dimensions.
        resolution: points per axis of each panel.
        slice_dim: the sliced dimension (default: the first one not in ``dims``).
        regions: extra rectangles ``(lower, upper, label)`` on ``dims`` to outline in every
            panel (a start area, say).
        metadata: text entries for the PNG (matplotlib's ``savefig`` metadata).
    """
    matplotlib = require("matplotlib", "plotting a TTR")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = problem.grid
    n = grid.ndim
    names = problem.model.state_names
    sliced = slice_dim if slice_dim is not None else next((d for d in range(n) if d not in dims), None)
    base = (np.asarray(grid.lower) + np.asarray(grid.upper)) / 2
    xs = np.linspace(grid.lower[dims[0]], grid.upper[dims[0]], resolution)
    ys = np.linspace(grid.lower[dims[1]], grid.upper[dims[1]], resolution)
    X, Y = np.meshgrid(xs, ys)
    panels = slice_values if sliced is not None else [None]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), squeeze=False)
    for ax, value in zip(axes[0], panels, strict=True):
        states = np.tile(base, (X.size, 1))
        states[:, dims[0]], states[:, dims[1]] = X.ravel(), Y.ravel()
        if sliced is not None:
            states[:, sliced] = value
        phi = np.asarray(ttr(states)).reshape(X.shape)
        mesh = ax.pcolormesh(X, Y, phi, shading="auto", cmap="viridis")
        ax.contour(X, Y, phi, levels=12, colors="white", linewidths=0.5)
        inside = problem.goal.contains(grid.wrap(states), grid).reshape(X.shape)
        ax.contour(X, Y, inside.astype(float), levels=[0.5], colors="red", linewidths=1.5)
        if problem.obstacles is not None:
            blocked = problem.obstacles.contains(grid.wrap(states), grid).reshape(X.shape)
            ax.contourf(X, Y, blocked.astype(float), levels=[0.5, 1.5], colors="black", alpha=0.6)
        for lower, upper, label in regions or []:
            ax.add_patch(plt.Rectangle((lower[0], lower[1]), upper[0] - lower[0], upper[1] - lower[1], fill=False,
                                       edgecolor="white", linestyle="--", linewidth=1.5))
            ax.annotate(label, (lower[0], upper[1]), color="white", fontsize=8, va="bottom")
        ax.set_xlabel(names[dims[0]])
        ax.set_ylabel(names[dims[1]])
        if sliced is not None:
            ax.set_title(f"{names[sliced]} = {value:.3g}")
        ax.set_aspect("equal" if grid.spacing[dims[0]] == grid.spacing[dims[1]] else "auto")
        fig.colorbar(mesh, ax=ax, label="time to reach")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, metadata=metadata)
    plt.close(fig)
    return path
