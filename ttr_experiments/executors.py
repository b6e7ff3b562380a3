"""Run the pending runs of an experiment: in this process, in a local process pool, or on Ray.

Every run is independent: a worker gets the config and one :class:`RunSpec`, trains and
writes its own files (:mod:`ttr_experiments.store`); the parent merges ``results.csv``
after each run and shows runs done and remaining with an ETA.
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
import os
import sys
import time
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
                   limit: int | None = None) -> Path:
    """Train every run that is not done yet, then merge ``results.csv``.

    Args:
        config: the experiment.
        workers: parallel runs (default: the number of CPU cores); 1 runs in this process.
        ray_address: run on a Ray cluster (``"auto"``, ``"ray://host:10001"``, or ``"local"``
            for a local Ray instance) instead of the local pool.
        limit: run at most this many of the pending runs (the rest stay pending).

    Returns:
        The experiment's output folder.
    """
    out = output_dir(config)
    out.mkdir(parents=True, exist_ok=True)
    specs = run_specs(config)
    todo = pending_runs(out, specs)[:limit]
    print(f"experiment {config.name!r}: {len(specs)} runs, {len(specs) - len(pending_runs(out, specs))} done, "
          f"{len(todo)} to run now; results in {out}", file=sys.stderr)
    bar = _progress(len(specs), len(specs) - len(pending_runs(out, specs)))
    data = config.model_dump(by_alias=True)
    started = time.perf_counter()

    failed: list[str] = []

    def finished(spec: RunSpec, error: BaseException | None = None) -> None:
        if error is not None:  # one broken run does not stop the others; it stays pending
            failed.append(f"{spec.run_id}: {type(error).__name__}: {error}")
            bar.write(f"run {spec.run_id} failed: {type(error).__name__}: {error}", file=sys.stderr)
            return
        merge(out)
        bar.set_postfix_str(f"last: {spec.run_id}", refresh=False)
        bar.update(1)

    try:
        if ray_address is not None:
            _run_on_ray(data, todo, out, ray_address, finished)
        elif (workers or os.cpu_count() or 1) <= 1 or len(todo) <= 1:
            _worker_init()
            for spec in todo:
                try:
                    _run(data, spec, str(out))
                except Exception as exc:  # noqa: BLE001 - reported per run, then raised below
                    finished(spec, exc)
                else:
                    finished(spec)
        else:
            os.environ.update(SINGLE_THREAD)  # read by the BLAS and numba of the spawned workers at import
            context = multiprocessing.get_context("spawn")
            with futures.ProcessPoolExecutor(workers or os.cpu_count(), mp_context=context,
                                             initializer=_pool_worker_init, initargs=(os.getpid(),)) as pool:
                jobs = {pool.submit(_run, data, spec, str(out)): spec for spec in todo}
                for job in futures.as_completed(jobs):
                    finished(jobs[job], job.exception())
    finally:
        bar.close()
    merge(out)
    print(f"experiment {config.name!r}: {len(todo) - len(failed)} runs in {time.perf_counter() - started:.0f} s",
          file=sys.stderr)
    if failed:
        from ttr_core.errors import TTRError

        raise TTRError(f"{len(failed)} of {len(todo)} runs failed (they stay pending; fix and run again):\n  "
                       + "\n  ".join(failed))
    return out


def _run_on_ray(data: dict, todo: list[RunSpec], out: Path, address: str, finished) -> None:  # noqa: ANN001
    try:
        import ray
    except ImportError as exc:
        from ttr_core.errors import ConfigError

        raise ConfigError('--ray needs Ray: pip install "ttr-shaping[ray]"', field="--ray", value=address) from exc
    ray.init(address=None if address == "local" else address, ignore_reinit_error=True,
             runtime_env={"env_vars": SINGLE_THREAD})
    remote = ray.remote(num_cpus=1)(_run)
    pending = {remote.remote(data, spec, str(out.resolve())): spec for spec in todo}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            spec = pending.pop(ref)
            try:
                ray.get(ref)
            except Exception as exc:  # noqa: BLE001 - reported per run
                finished(spec, exc)
            else:
                finished(spec)
