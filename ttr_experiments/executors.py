"""Run the pending runs of an experiment: in this process, in a local process pool, or on Ray.

Every run is independent: a local worker gets the config and one :class:`RunSpec`, trains
and writes its own files (:mod:`ttr_experiments.store`); the parent merges ``results.csv``
after each run and shows runs done and remaining with an ETA. On Ray the runs carry the
contents of the experiment's files, share each TTR through the object store, and return
their files for the driver to write (:mod:`ttr_experiments.portable`), so the cluster's
nodes need only the installed package.

The worker processes run single-threaded (:data:`SINGLE_THREAD`); the calling process's
environment is restored when the experiment ends.
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

from ttr_experiments.config import ExperimentConfig, RunSpec, output_dir, run_specs
from ttr_experiments.store import merge, pending_runs

SINGLE_THREAD = {name: "1" for name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
"""One learner per core: no thread pools inside a worker (they only fight over the cores)."""


def _worker_init() -> None:
    os.environ.update(SINGLE_THREAD)


def _pool_worker_init(parent: int) -> None:
    """A pool worker's setup: one thread, and on Linux it ends when the ``ttr experiment``
    process does (``PR_SET_PDEATHSIG``), so a killed experiment leaves no orphan still training."""
    _worker_init()
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # 1: PR_SET_PDEATHSIG
        except (OSError, AttributeError):  # no prctl: the worker may outlive a killed parent
            return
        if os.getppid() != parent:  # the parent died before prctl took effect
            os._exit(1)


def _run(config_data: dict, spec: RunSpec, out_dir: str) -> str:
    from ttr_experiments.config import ExperimentConfig
    from ttr_experiments.training import train_run

    return str(train_run(ExperimentConfig.model_validate(config_data), spec, Path(out_dir)))


def _progress(total: int, initial: int):  # noqa: ANN202
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, desc="runs", unit="run", file=sys.stderr, dynamic_ncols=True)


def run_experiment(config: ExperimentConfig, workers: int | None = None, ray_address: str | None = None,
                   limit: int | None = None, retrain_stale: bool = False) -> Path:
    """Train every run that is not done yet, then merge ``results.csv``.

    With a ``tuning`` section the tuning runs come first (in ``<output>/tuning/``); the
    evaluation grid starts once they are all done, each tuned reward at its chosen scale
    factor (:mod:`ttr_experiments.tuning`).

    Args:
        config: the experiment.
        workers: parallel runs (default: the number of CPU cores); 1 runs in this process.
        ray_address: run on a Ray cluster (``"auto"``, ``"ray://host:10001"``, or ``"local"``
            for a local Ray instance) instead of the local pool.
        limit: run at most this many of the pending runs (the rest stay pending).
        retrain_stale: move finished runs whose recorded settings differ from the config's
            into ``<output>/superseded/`` and train them again (:mod:`ttr_experiments.records`).

    Returns:
        The experiment's output folder.

    Raises:
        ConfigError: finished runs were trained with other settings (and not ``retrain_stale``).
    """
    from ttr_experiments import tuning

    out = output_dir(config)
    out.mkdir(parents=True, exist_ok=True)
    tuning_runs, tuning_out = tuning.tuning_specs(config), out / tuning.FOLDER
    _check_stale(tuning_out, config, tuning_runs, retrain_stale)
    specs = run_specs(config)
    tuning_todo = pending_runs(tuning_out, tuning_runs)
    if not tuning_runs:
        _check_stale(out, config, specs, retrain_stale)
    elif not tuning_todo:  # the tuning is complete: the scale factors, and so the stale runs, are known now
        specs, _ = _tuned(config, out, specs, retrain_stale, print)
    total = len(tuning_runs) + len(specs)
    done = len(tuning_runs) - len(tuning_todo) + len(specs) - len(pending_runs(out, specs))
    now = total - done if limit is None else min(limit, total - done)
    print(f"experiment {config.name!r}: {total} runs ({len(tuning_runs)} of them tuning), {done} done, "
          f"{now} to run now; results in {out}", file=sys.stderr)
    bar = _progress(total, done)
    data = config.model_dump(by_alias=True)
    started, ran, failed = time.perf_counter(), 0, []
    saved = {name: os.environ.get(name) for name in SINGLE_THREAD}
    try:
        if tuning_todo:  # the evaluation runs are checked once the tuning has chosen their scale factors
            todo = tuning_todo[:limit]
            failed += _execute(config, data, todo, tuning_out, workers, ray_address, bar)
            ran += len(todo)
            if pending_runs(tuning_out, tuning_runs):
                bar.write(f"tuning: {len(pending_runs(tuning_out, tuning_runs))} runs still pending; the evaluation "
                          "grid starts when they are done", file=sys.stderr)
                specs = []
            else:
                specs, moved = _tuned(config, out, specs, retrain_stale, bar.write)
                bar.n -= moved  # counted as done above, they are pending again
                bar.refresh()
        todo = pending_runs(out, specs)[: None if limit is None else max(limit - ran, 0)]
        failed += _execute(config, data, todo, out, workers, ray_address, bar)
        ran += len(todo)
    finally:
        bar.close()
        _restore(saved)
    merge(out)
    print(f"experiment {config.name!r}: {ran - len(failed)} runs in {time.perf_counter() - started:.0f} s",
          file=sys.stderr)
    if failed:
        from ttr_core.errors import TTRError

        raise TTRError(f"{len(failed)} of {ran} runs failed (they stay pending; fix and run again):\n  "
                       + "\n  ".join(failed))
    return out


def _tuned(config: ExperimentConfig, out: Path, specs: list[RunSpec], retrain: bool,
           say: Callable[..., None]) -> tuple[list[RunSpec], int]:
    """The evaluation runs at the scale factors of the complete tuning (its choice written), after the
    stale check at those factors; returns them and how many finished runs were set aside."""
    from ttr_experiments import tuning
    from ttr_experiments.store import read_results

    merge(out / tuning.FOLDER)  # its complete runs, also those that did not run here (copied from another experiment)
    rows = read_results(out / tuning.FOLDER)
    say(f"tuning: scale factors in {tuning.write_choice(config, out, rows)}", file=sys.stderr)
    specs = tuning.with_factors(specs, tuning.choose_factors(rows))
    return specs, _check_stale(out, config, specs, retrain, say)


def _check_stale(out: Path, config: ExperimentConfig, specs: list[RunSpec], retrain: bool,
                 say: Callable[..., None] = print) -> int:
    """Refuse finished runs trained with other settings, or with ``retrain`` set them aside to train anew;
    returns how many were set aside."""
    from ttr_experiments import records

    stale = records.stale_runs(out, config, specs)
    if not stale:
        return 0
    if not retrain:
        raise records.stale_error(out, stale)
    folder = records.set_aside(out, list(stale))
    say(f"{len(stale)} runs trained with other settings moved to {folder}; they train again", file=sys.stderr)
    return len(stale)


def _restore(saved: dict[str, str | None]) -> None:
    """Put the environment variables ``saved`` back as they were (unset where they were unset)."""
    for name, value in saved.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value


def _torch_threads() -> int | None:
    """torch's intra-op thread count where torch is loaded, else None."""
    torch = sys.modules.get("torch")
    return torch.get_num_threads() if torch is not None else None


def _execute(config: ExperimentConfig, data: dict, todo: list[RunSpec], out: Path, workers: int | None,
             ray_address: str | None, bar) -> list[str]:  # noqa: ANN001
    """Run ``todo`` into ``out`` (merging ``results.csv`` after each); returns the failures, one line each."""
    failed: list[str] = []
    if not todo:
        return failed
    out.mkdir(parents=True, exist_ok=True)

    def finished(spec: RunSpec, error: BaseException | None = None) -> None:
        if error is not None:  # one broken run does not stop the others; it stays pending
            failed.append(f"{spec.run_id}: {type(error).__name__}: {error}")
            bar.write(f"run {spec.run_id} failed: {type(error).__name__}: {error}", file=sys.stderr)
            return
        merge(out)
        bar.set_postfix_str(f"last: {spec.run_id}", refresh=False)
        bar.update(1)

    if ray_address is not None:
        _run_on_ray(config, todo, out, ray_address, finished, bar)
    elif (workers or os.cpu_count() or 1) <= 1 or len(todo) <= 1:
        _worker_init()
        threads = _torch_threads()
        try:
            for spec in todo:
                try:
                    _run(data, spec, str(out))
                except Exception as exc:  # noqa: BLE001 - reported per run, then raised by the caller
                    finished(spec, exc)
                else:
                    finished(spec)
        finally:
            if threads is not None:  # training in this process set torch to one thread: the caller gets its own back
                import torch

                torch.set_num_threads(threads)
    else:
        os.environ.update(SINGLE_THREAD)  # read by the BLAS and numba of the spawned workers at import
        context = multiprocessing.get_context("spawn")
        with futures.ProcessPoolExecutor(workers or os.cpu_count(), mp_context=context,
                                         initializer=_pool_worker_init, initargs=(os.getpid(),)) as pool:
            jobs = {pool.submit(_run, data, spec, str(out)): spec for spec in todo}
            for job in futures.as_completed(jobs):
                finished(jobs[job], job.exception())
    merge(out)
    return failed


def _run_on_ray(config: ExperimentConfig, todo: list[RunSpec], out: Path, address: str, finished,
                bar) -> None:  # noqa: ANN001
    """The runs on Ray: shipped whole, each distinct TTR solved here once and shared, the files written here."""
    try:
        import ray
    except ImportError as exc:
        from ttr_core.errors import ConfigError

        raise ConfigError('--ray needs Ray: pip install "ttr-shaping[ray]"', field="--ray", value=address) from exc
    from ttr_experiments.portable import (
        portable_config,
        run_portable,
        shared_ttrs,
        ttr_key,
        write_files,
    )

    ray.init(address=address, ignore_reinit_error=True,  # "local": a new local instance, never a running cluster
             runtime_env={"env_vars": SINGLE_THREAD})
    bar.write(f"ray: {len(todo)} runs on {ray.cluster_resources().get('CPU', 0):.0f} CPUs; solving or loading "
              "each distinct TTR once on the driver", file=sys.stderr)
    keys = {pair: ttr_key(config, *pair) for pair in dict.fromkeys((spec.task, spec.reward) for spec in todo)}
    ttrs = {key: ray.put(ttr) for key, ttr in shared_ttrs(config, keys).items()}
    data = ray.put(portable_config(config))
    remote = ray.remote(num_cpus=1)(run_portable)
    pending = {remote.remote(data, spec, ttrs.get(keys[spec.task, spec.reward])): spec for spec in todo}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            spec = pending.pop(ref)
            try:
                write_files(out, ray.get(ref))
            except Exception as exc:  # noqa: BLE001 - reported per run
                finished(spec, exc)
            else:
                finished(spec)
