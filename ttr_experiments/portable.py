"""Runs that carry everything they need: for workers that share no files with the driver (a Ray cluster).

A local worker reads the experiment's files by path and writes its results into the output
folder. A node of a cluster may see neither. So the driver

1. inlines every file the experiment names (each task's ``ttr_config``), and drops what
   only the driver uses (``pages``, ``output``): :func:`portable_config`;
2. solves (or loads from its cache) each distinct TTR once, for the workers to share
   (:func:`shared_ttrs`, keyed by the content hash of the TTR problem);
3. runs :func:`run_portable` on the worker, which trains into a folder of the worker's
   own and returns the run's files as bytes; the driver alone writes them
   (:func:`write_files`).

``tests/experiments/test_ray_cluster.py`` runs a sweep this way on a two-node Ray cluster
whose worker node cannot see the driver's folder.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from ttr_experiments.config import ExperimentConfig, RunSpec

DRIVER_ONLY = ("pages", "output")
"""Top-level fields a worker never reads (and cannot check: they name the driver's files)."""


def portable_config(config: ExperimentConfig) -> dict:
    """The experiment as data with the contents of its files in place of their paths."""
    from ttr_core.config.yaml_reader import read_yaml

    data = config.model_dump(mode="json", exclude_none=True)
    for field in DRIVER_ONLY:
        data.pop(field, None)
    for task in data["tasks"].values():
        if isinstance(task["ttr_config"], str):
            task["ttr_config"] = read_yaml(Path(task["ttr_config"]))
    return data


def ttr_key(config: ExperimentConfig, task_name: str, reward_name: str) -> str | None:
    """The content hash of the TTR problem of a task and reward, or None where it cannot be pinned
    (one TTR per goal)."""
    from ttr_core.pipeline import TTRProblem
    from ttr_experiments.envs import reward_config

    task, reward = config.tasks[task_name], config.rewards[reward_name]
    problem_config = reward_config(task, reward, config.gamma)
    if problem_config.get("goal_conditioned", {}).get("mode") == "per_goal":
        return None
    return TTRProblem.from_config(problem_config).key


def shared_ttrs(config: ExperimentConfig, keys: dict[tuple[str, str], str | None]) -> dict[str, Any]:
    """Each distinct TTR of the ``(task, reward)`` pairs of ``keys`` (their :func:`ttr_key`), solved or loaded
    once here: ``{content hash: artifact}``."""
    from ttr_adapters.batch import TTRRewardFunction
    from ttr_experiments.envs import reward_config

    found: dict[str, Any] = {}
    for (task_name, reward_name), key in keys.items():
        if key is not None and key not in found:
            task, reward = config.tasks[task_name], config.rewards[reward_name]
            found[key] = TTRRewardFunction(reward_config(task, reward, config.gamma)).ttr
    return found


def run_portable(config_data: dict, spec: RunSpec, ttr: Any = None) -> dict[str, bytes]:
    """Train one run in a folder of this process's own; its files, ``{path relative to the output: bytes}``."""
    from ttr_experiments.training import train_run

    config = ExperimentConfig.model_validate(config_data)
    with tempfile.TemporaryDirectory(prefix="ttr-run-") as folder:
        root = Path(folder)
        train_run(config, spec, root, ttr=ttr)
        return {str(path.relative_to(root)): path.read_bytes() for path in sorted(root.rglob("*")) if path.is_file()}


def write_files(out: Path, files: dict[str, bytes]) -> None:
    """Write a run's files into the output folder, each through a temporary file (no half-written file),
    the done marker last (a run counts as done only once its results are in place)."""
    out = out.resolve()
    for name in sorted(files, key=lambda n: n.endswith(".done")):
        target = (out / name).resolve()
        if out not in target.parents:
            raise ValueError(f"a run returned the file {name!r}, outside the output folder")
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = target.with_name(target.name + ".partial")
        partial.write_bytes(files[name])
        partial.replace(target)
