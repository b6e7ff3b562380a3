"""Experiments: train RL agents with TTR, distance and sparse rewards and compare them.

The ``ttr experiment`` command runs a grid of task x reward x algorithm x seed from one
YAML file (:mod:`ttr_experiments.config`), resumably (:mod:`ttr_experiments.store`), in a
local process pool or on Ray (:mod:`ttr_experiments.executors`), and draws the paper's
figures (:mod:`ttr_experiments.figures`). Nothing heavy is imported until used.
"""

from __future__ import annotations

from ttr_experiments.config import ExperimentConfig, RunSpec, load_experiment, run_specs

__all__ = ["ExperimentConfig", "RunSpec", "load_experiment", "run_experiment", "run_specs", "plot_experiment"]


def run_experiment(*args, **kwargs):  # noqa: ANN002, ANN003, ANN201
    """See :func:`ttr_experiments.executors.run_experiment`."""
    from ttr_experiments.executors import run_experiment as run

    return run(*args, **kwargs)


def plot_experiment(*args, **kwargs):  # noqa: ANN002, ANN003, ANN201
    """See :func:`ttr_experiments.figures.plot_experiment`."""
    from ttr_experiments.figures import plot_experiment as plot

    return plot(*args, **kwargs)
