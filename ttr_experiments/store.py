"""Results on disk: one CSV per run, written row by row, merged into one tidy CSV.

Layout of an experiment's output folder::

    runs/<run_id>.csv     one row per evaluation (appended as it happens)
    runs/<run_id>.done    written last: the run is complete, with the settings it ran with
                          (:mod:`ttr_experiments.records`)
    states/<run_id>.npz   visited low-dimensional states, rows (step, s~...)
    results.csv           every complete run's rows (task, reward, algorithm, seed, step, ..., scale, stratum)

A run without its ``.done`` marker is incomplete; :func:`pending_runs` restarts it, so an
interrupted experiment resumes where it stopped.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core.files import replacing
from ttr_experiments.config import RunSpec
from ttr_experiments.records import marker_text

COLUMNS = ["task", "reward", "algorithm", "seed", "step", "success_rate", "collision_rate", "mean_length",
           "mean_return", "wall_s", "scale", "stratum"]


class RunWriter:
    """Appends one run's evaluation rows to ``runs/<run_id>.csv``, flushed at once."""

    def __init__(self, out_dir: Path, spec: RunSpec, extra: dict[str, Any] | None = None,
                 settings: dict[str, Any] | None = None) -> None:
        self.out_dir, self.spec, self.extra, self.settings = Path(out_dir), spec, extra or {}, settings
        (self.out_dir / "runs").mkdir(parents=True, exist_ok=True)
        self.path = self.out_dir / "runs" / f"{spec.run_id}.csv"
        self._file = open(self.path, "w", newline="")
        self._csv = csv.DictWriter(self._file, fieldnames=COLUMNS)
        self._csv.writeheader()
        self.last_step = -1

    def row(self, step: int, result: Any, wall_s: float) -> None:
        """Write the evaluation ``result`` (an :class:`~ttr_experiments.evaluation.Evaluation`) at ``step``."""
        s = self.spec
        self._csv.writerow({
            "task": s.task, "reward": s.label, "algorithm": s.algorithm, "seed": s.seed, "step": step,
            "success_rate": result.success_rate, "collision_rate": result.collision_rate,
            "mean_length": result.mean_length, "mean_return": result.mean_return, "wall_s": round(wall_s, 2),
            "scale": self.extra.get("scale", ""), "stratum": self.extra.get("stratum", ""),
        })  # fmt: skip
        self._file.flush()
        self.last_step = step

    def finish(self, states: np.ndarray) -> None:
        """Save the visited states, close the CSV and mark the run done (with its settings, when given)."""
        (self.out_dir / "states").mkdir(exist_ok=True)
        with replacing(self.out_dir / "states" / f"{self.spec.run_id}.npz") as handle:
            np.savez_compressed(handle, states=states)
        self._file.close()
        with replacing(self.out_dir / "runs" / f"{self.spec.run_id}.done", "w") as handle:
            handle.write(marker_text(self.settings) if self.settings is not None else "done\n")


def is_done(out_dir: Path, spec: RunSpec) -> bool:
    """True when the run's done marker exists."""
    return (Path(out_dir) / "runs" / f"{spec.run_id}.done").exists()


def pending_runs(out_dir: Path, specs: list[RunSpec]) -> list[RunSpec]:
    """The runs that are not done yet, in order."""
    return [spec for spec in specs if not is_done(out_dir, spec)]


def merge(out_dir: Path) -> Path:
    """Concatenate the rows of every complete run into ``results.csv`` (atomically)."""
    out_dir = Path(out_dir)
    rows = []
    for done in sorted((out_dir / "runs").glob("*.done")):
        with open(done.with_suffix(".csv"), newline="") as handle:
            rows.extend(csv.DictReader(handle))
    with replacing(out_dir / "results.csv", "w") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    return out_dir / "results.csv"


def last_evaluations(rows: list[dict[str, Any]]) -> dict[tuple[str, str, str, int], dict[str, Any]]:
    """``(task, algorithm, reward, seed) -> row`` of each run's last evaluation (its highest step)."""
    last: dict[tuple[str, str, str, int], dict[str, Any]] = {}
    for row in rows:
        key = (row["task"], row["algorithm"], row["reward"], int(row["seed"]))
        if key not in last or int(row["step"]) > int(last[key]["step"]):
            last[key] = row
    return last


def read_results(out_dir: Path) -> list[dict[str, Any]]:
    """The rows of ``results.csv`` with numbers as numbers.

    Raises:
        ConfigError: no run of the experiment has finished yet.
    """
    path = Path(out_dir) / "results.csv"
    if not path.exists() or path.stat().st_size == 0:
        from ttr_core.errors import ConfigError

        raise ConfigError(f"no results yet in {str(out_dir)!r}: run `ttr experiment CONFIG` first (each finished run "
                          "adds its rows to results.csv)", field="output", value=str(out_dir))
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        from ttr_core.errors import ConfigError

        raise ConfigError(f"no results yet in {str(out_dir)!r}: no run has finished", field="output", value=str(out_dir))
    for row in rows:
        for key in ("seed", "step"):
            row[key] = int(row[key])
        for key in ("success_rate", "collision_rate", "mean_length", "mean_return", "wall_s"):
            row[key] = float(row[key])
    return rows
