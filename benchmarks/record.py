"""Where a benchmark keeps what it printed: ``results/bench/<name>.json``.

Each benchmark prints its figures and its baseline, and also writes them here, so that the
docs' tables are generated from a stored file (``<!-- generated from
results/bench/<name>.json#<table> -->`` blocks, :mod:`ttr_experiments.pages`) and a test
ties each table to its file. The file holds:

* ``command``: how to run the benchmark again, ``date`` (UTC) and ``commit``;
* ``machine``: CPU count, platform, Python, numpy, numba and torch versions;
* ``figures``: every number the benchmark measured, by name;
* ``tables``: the tables the docs show, ``{name: {"columns": [...], "rows": [[...], ...]}}``.

A benchmark run with ``--no-save`` writes nothing; ``--output PATH`` writes elsewhere.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def add_arguments(parser: argparse.ArgumentParser, name: str) -> None:
    """The ``--output`` and ``--no-save`` options every benchmark takes."""
    parser.add_argument("--output", default=str(ROOT / "results" / "bench" / f"{name}.json"),
                        help=f"where to store the figures (default: results/bench/{name}.json)")
    parser.add_argument("--no-save", action="store_true", help="print only; store nothing")


def machine() -> dict[str, Any]:
    """What ran the benchmark."""
    import numba
    import numpy

    info = {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
            "numpy": numpy.__version__, "numba": numba.__version__}
    if "torch" in sys.modules:
        info["torch"] = sys.modules["torch"].__version__
    return info


def _commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    except OSError:
        return ""
    return out.stdout.strip()


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as JSON numbers and lists."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"cannot store {type(value).__name__} in a benchmark's JSON")


def table(columns: list[str], rows: list[list[Any]]) -> dict[str, list]:
    """A table entry: ``columns`` and ``rows`` of already formatted cells."""
    return {"columns": list(columns), "rows": [list(row) for row in rows]}


def _without_output(argv: list[str]) -> list[str]:
    """The command line less ``--output PATH`` or ``--output=PATH`` (where a run stores its figures is not part of it)."""
    kept, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg == "--output":
            skip = True
        elif not arg.startswith("--output="):
            kept.append(arg)
    return kept


def save(args: argparse.Namespace, name: str, figures: dict[str, Any], tables: dict[str, dict]) -> Path | None:
    """Write the benchmark's figures and tables to ``args.output`` (atomically) unless ``--no-save``."""
    if args.no_save:
        return None
    argv = " ".join(_without_output(sys.argv[1:]))
    data = {
        "benchmark": name,
        "command": f"python benchmarks/{name}.py {argv}".strip(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": _commit(),
        "machine": machine(),
        "figures": figures,
        "tables": tables,
    }
    from ttr_core.files import atomic_write_text

    path = atomic_write_text(args.output, json.dumps(data, indent=1, default=_plain) + "\n")
    print(f"stored in {path}")
    return path
