"""Time of the benchmark's statistics with rliable's own metric functions against the project's, quiet and busy.

``ttr experiment plot`` computes every table of ``statistics.md`` with rliable's stratified
bootstrap, which evaluates the IQM and the probability of improvement once per draw.
rliable's ``aggregate_iqm`` calls SciPy's ``trim_mean`` and its
``probability_of_improvement`` one ``mannwhitneyu`` per task; the project's
:func:`~ttr_experiments.statistics.iqm` and
:func:`~ttr_experiments.statistics.improvement_probability` give the same numbers to the bit
without those calls. This benchmark builds ``statistics.md`` from the stored
``results/benchmark/results.csv`` both ways, checks the two texts are equal, and reports each
way's wall and CPU time and their ratio, on a quiet machine and with ``--load`` CPU-bound
processes of its own (the same load as ``benchmarks/wrapper_overhead.py``).

Stores the figures in ``results/bench/plot_statistics.json`` (:mod:`record`).

Run: python benchmarks/plot_statistics.py [--reps 400] [--load 2] [--no-save]
"""

from __future__ import annotations

import argparse
import sys
import time
from contextlib import contextmanager, nullcontext
from pathlib import Path

import numpy as np
import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from wrapper_overhead import Load  # noqa: E402

from ttr_experiments import statistics  # noqa: E402
from ttr_experiments.store import read_results  # noqa: E402

RESULTS = Path(__file__).resolve().parents[1] / "results" / "benchmark"


@contextmanager
def rliable_metrics():
    """statistics.py with rliable's own ``aggregate_iqm`` and ``probability_of_improvement`` (the baseline)."""
    from rliable import metrics

    saved = statistics._iqm, statistics.improvement_probability
    statistics._iqm = lambda scores: np.array([metrics.aggregate_iqm(scores)])
    statistics.improvement_probability = metrics.probability_of_improvement
    try:
        yield
    finally:
        statistics._iqm, statistics.improvement_probability = saved


def timed(rows: list[dict], reps: int, baseline: bool) -> tuple[str, float, float]:
    """``(statistics.md text, wall s, CPU s)`` of one build of the tables."""
    with rliable_metrics() if baseline else nullcontext():
        wall, cpu = time.perf_counter(), time.process_time()
        text = statistics.statistics_markdown(rows, "recipe", reps)
        return text, time.perf_counter() - wall, time.process_time() - cpu


def measure(rows: list[dict], reps: int) -> dict:
    """Both ways once each; raises if their tables differ."""
    ours, wall, cpu = timed(rows, reps, baseline=False)
    theirs, base_wall, base_cpu = timed(rows, reps, baseline=True)
    if ours != theirs:
        raise SystemExit("the project's metrics gave other tables than rliable's")
    return {"rliable": {"wall_s": base_wall, "cpu_s": base_cpu}, "ttr_experiments": {"wall_s": wall, "cpu_s": cpu},
            "speedup_wall": base_wall / wall, "speedup_cpu": base_cpu / cpu, "tables_equal": True}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--reps", type=int, default=400, help="bootstrap draws per interval (plot uses 2,000)")
    parser.add_argument("--load", type=int, default=2, help="background CPU-bound processes for the busy run")
    record.add_arguments(parser, "plot_statistics")
    args = parser.parse_args()
    rows = read_results(RESULTS)
    runs = len({(r["task"], r["reward"], r["algorithm"], r["seed"]) for r in rows})
    figures = {"runs": runs, "reps": args.reps}
    for baseline in (False, True):  # imports and first calls (rliable, arch, SciPy) out of the timings
        timed(rows[:200], 10, baseline)
    for label, load in (("quiet", nullcontext()), ("busy", Load(args.load))):
        with load:
            figures[label] = found = measure(rows, args.reps)
        print(f"{label}: statistics.md of {runs} runs, {args.reps} draws per interval: rliable "
              f"{found['rliable']['wall_s']:.1f} s wall ({found['rliable']['cpu_s']:.1f} s CPU), ttr_experiments "
              f"{found['ttr_experiments']['wall_s']:.1f} s ({found['ttr_experiments']['cpu_s']:.1f} s CPU): "
              f"{found['speedup_wall']:.1f}x wall, {found['speedup_cpu']:.1f}x CPU; the tables equal")
    rows_out = [[label, f"{figures[label]['rliable']['wall_s']:.1f}", f"{figures[label]['rliable']['cpu_s']:.1f}",
                 f"{figures[label]['ttr_experiments']['wall_s']:.1f}", f"{figures[label]['ttr_experiments']['cpu_s']:.1f}",
                 f"{figures[label]['speedup_wall']:.1f}x", f"{figures[label]['speedup_cpu']:.1f}x"]
                for label in ("quiet", "busy")]
    columns = ["machine", "rliable wall s", "rliable CPU s", "ours wall s", "ours CPU s", "speed-up wall", "speed-up CPU"]
    record.save(args, "plot_statistics", figures, {"statistics": record.table(columns, rows_out)})


if __name__ == "__main__":
    main()
