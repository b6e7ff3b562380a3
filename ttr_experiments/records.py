"""What a finished run records about itself, so that a resumed experiment never mixes settings.

A run's ``.done`` marker (:mod:`ttr_experiments.store`) holds the settings its results depend
on (:func:`run_settings`): the task, reward and algorithm entries as the config gave them (a
task's ``ttr_config`` file by its contents), the seed, the step budget, the tuned scale factor
and the evaluation settings. When the config is edited after some runs finished (a reward's
parameter, ``total_steps``, or a tuning whose choice moves to another scale factor), the runs
that no longer match are *stale*: :func:`stale_runs` names them with what changed, and
``ttr experiment`` refuses to go on, or with ``--retrain-stale`` moves them into
``<output>/superseded/<time>/`` (:func:`set_aside`; nothing is deleted) and trains them again.

Markers written before this record existed hold only ``done``; they are taken as they are.

Example:
    >>> recorded = {"seed": 0, "reward": {"transform": "progress", "params": {"margin": 0.5}}}
    >>> current = {"seed": 0, "reward": {"transform": "progress", "params": {"margin": 1.0}}}
    >>> changed_settings(recorded, current)
    ['reward.params.margin: 0.5 -> 1.0']
"""

from __future__ import annotations

import functools
import json
import shutil
import time
from pathlib import Path
from typing import Any

from ttr_core.errors import ConfigError
from ttr_experiments.config import ExperimentConfig, RunSpec

TASK_LABELS = ("stratum",)
"""Task fields that only label a run's rows: changing them does not make a run stale."""

EVALUATION = ("eval_every", "eval_episodes", "eval_seed", "normalize", "gamma")
"""The experiment-level settings every run's learning curve depends on."""


def run_settings(config: ExperimentConfig, spec: RunSpec) -> dict[str, Any]:
    """The settings one run's results depend on, as JSON data (defaults left out, so a field
    added to the config schema later does not make old runs stale)."""
    task = config.tasks[spec.task].model_dump(mode="json", exclude_defaults=True, exclude=set(TASK_LABELS))
    if isinstance(task.get("ttr_config"), str):  # by content: a driver's path and a worker's inlined copy agree
        path = Path(task["ttr_config"])
        task["ttr_config"] = json.loads(_file_contents(str(path.resolve()), path.stat().st_mtime_ns))
    return {
        "task": task,
        "reward": config.rewards[spec.reward].model_dump(mode="json", exclude_defaults=True),
        "algorithm": config.algorithms[spec.algorithm].model_dump(mode="json", exclude_defaults=True, by_alias=True),
        "seed": spec.seed, "total_steps": spec.total_steps, "scale_factor": spec.scale_factor,
        **{name: getattr(config, name) for name in EVALUATION},
    }  # fmt: skip


@functools.lru_cache(maxsize=64)
def _file_contents(path: str, mtime_ns: int) -> str:
    """A YAML file's data as JSON text, read once per version of the file (a resume checks every run of a
    grid against its task's ``ttr_config``; most share one file)."""
    from ttr_core.config.yaml_reader import read_yaml

    return json.dumps(read_yaml(Path(path)))


def marker_text(settings: dict[str, Any]) -> str:
    """The ``.done`` marker's contents: the run's settings as JSON."""
    return json.dumps({"done": True, "settings": settings}, sort_keys=True, indent=1) + "\n"


def read_marker(path: Path) -> dict[str, Any] | None:
    """The settings a ``.done`` marker records; None for a marker from before the record.

    Raises:
        ConfigError: the marker is neither (a corrupted file), naming it and how to fix it.
    """
    text = Path(path).read_text()
    if text.strip() == "done":
        return None
    try:
        data = json.loads(text)
        settings = data["settings"]
        if not isinstance(settings, dict):
            raise TypeError(type(settings).__name__)
    except (ValueError, KeyError, TypeError) as error:
        raise ConfigError(f"{path}: not a run's done marker ({error}); delete it to train the run again",
                          field="done marker", value=str(path)) from None
    return settings


def changed_settings(recorded: Any, current: Any, prefix: str = "") -> list[str]:
    """Each setting that differs, as ``"path: old -> new"`` (``missing`` where one side lacks it)."""
    if isinstance(recorded, dict) and isinstance(current, dict):
        changes = []
        for key in sorted(set(recorded) | set(current), key=str):
            path = f"{prefix}.{key}" if prefix else str(key)
            if key not in recorded or key not in current:
                old, new = recorded.get(key, "missing"), current.get(key, "missing")
                changes.append(f"{path}: {_short(old)} -> {_short(new)}")
            else:
                changes += changed_settings(recorded[key], current[key], path)
        return changes
    return [] if recorded == current else [f"{prefix}: {_short(recorded)} -> {_short(current)}"]


def _short(value: Any) -> str:
    text = value if isinstance(value, str) and value == "missing" else json.dumps(value, sort_keys=True)
    return text if len(text) <= 60 else text[:57] + "..."


def stale_runs(out_dir: Path, config: ExperimentConfig, specs: list[RunSpec]) -> dict[str, list[str]]:
    """``{run id: changes}`` for each finished run of ``specs`` whose recorded settings differ from the config's."""
    stale = {}
    for spec in specs:
        marker = Path(out_dir) / "runs" / f"{spec.run_id}.done"
        if not marker.exists():
            continue
        recorded = read_marker(marker)
        if recorded is not None:
            changes = changed_settings(recorded, run_settings(config, spec))
            if changes:
                stale[spec.run_id] = changes
    return stale


def stale_error(out_dir: Path, stale: dict[str, list[str]]) -> ConfigError:
    """One error naming the stale runs (the first five) and what changed, and the two ways on."""
    lines = [f"  {run_id}: {'; '.join(changes[:3])}{' ...' if len(changes) > 3 else ''}"
             for run_id, changes in list(stale.items())[:5]]
    more = f"\n  ... and {len(stale) - 5} more" if len(stale) > 5 else ""
    return ConfigError(f"{len(stale)} finished runs in {Path(out_dir) / 'runs'} were trained with other settings "
                       f"than the config gives now (recorded -> config):\n" + "\n".join(lines) + more +
                       "\nRestore the config, or run again with --retrain-stale to move them into "
                       f"{Path(out_dir) / 'superseded'}/ and train them anew.",
                       field="runs", value=sorted(stale))  # fmt: skip


def set_aside(out_dir: Path, run_ids: list[str]) -> Path:
    """Move the runs' files (csv, done marker, states) into ``<out_dir>/superseded/<UTC time>/``; returns it."""
    out_dir = Path(out_dir)
    target = out_dir / "superseded" / time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    for run_id in run_ids:
        for source in (out_dir / "runs" / f"{run_id}.done", out_dir / "runs" / f"{run_id}.csv",
                       out_dir / "states" / f"{run_id}.npz"):
            if source.exists():
                destination = target / source.parent.name / source.name
                destination.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(source, destination)  # the marker first: a half-moved run is simply pending
    return target
