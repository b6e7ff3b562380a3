"""A sweep on a real two-node Ray cluster whose worker node shares no files with the driver.

The head node has no CPUs, so every run goes to the second node. That node is started in a
mount namespace where the driver's folder (the experiment YAML, the TTR config it names,
the output folder and the driver's TTR cache) is an empty tmpfs: the workers can neither
read the configs nor write the results by path. The results must still arrive, equal to the
local executor's, and the worker node must not have solved a TTR (the driver shares it).
"""

import csv
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml

ray = pytest.importorskip("ray")

from ttr_experiments import load_experiment, run_specs  # noqa: E402
from ttr_experiments.portable import portable_config, run_portable, write_files  # noqa: E402

SMOKE = "examples/experiments/smoke.yaml"
ROOT = Path(__file__).resolve().parents[2]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _driver_folder(tmp_path: Path) -> Path:
    """The experiment in a folder of its own, with a copy of the TTR config it names, by a relative path."""
    driver = tmp_path / "driver"
    driver.mkdir()
    shutil.copy(ROOT / "examples/car_ttr.yaml", driver / "car_ttr.yaml")
    config = yaml.safe_load(open(ROOT / SMOKE))
    config["tasks"]["car"]["ttr_config"] = "car_ttr.yaml"
    config["output"] = "out"
    config.update(total_steps=512, eval_every=256)
    (driver / "sweep.yaml").write_text(yaml.safe_dump(config))
    return driver


def _rows(path: Path) -> list[dict]:
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(open(path))]


def test_portable_runs_carry_their_files_and_return_their_results(tmp_path, monkeypatch):
    """Smoke of the cluster path without a cluster: the shipped config has the TTR config inline and no driver
    paths; a run trained from it in another folder returns files that, written by the driver, equal a local run's.
    The local run (in this process) leaves the caller's thread settings as they were."""
    driver = _driver_folder(tmp_path)
    monkeypatch.chdir(driver)
    config = load_experiment("sweep.yaml")
    data = portable_config(config)
    assert isinstance(data["tasks"]["car"]["ttr_config"], dict) and "output" not in data
    spec = run_specs(config)[0]
    monkeypatch.chdir(tmp_path)  # the worker's folder: the driver's relative paths do not resolve here
    files = run_portable(data, spec)
    assert sorted(files) == sorted([f"runs/{spec.run_id}.csv", f"runs/{spec.run_id}.done",
                                    f"states/{spec.run_id}.npz"])
    write_files(tmp_path / "shipped", files)
    with pytest.raises(ValueError, match="outside the output folder"):
        write_files(tmp_path / "shipped", {"../escape.csv": b""})
    monkeypatch.chdir(driver)
    import torch

    from ttr_experiments.executors import SINGLE_THREAD, run_experiment

    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    monkeypatch.delenv("NUMBA_NUM_THREADS", raising=False)
    before, threads = {name: os.environ.get(name) for name in SINGLE_THREAD}, torch.get_num_threads()
    local = run_experiment(config, workers=1, limit=1)
    # the caller's process is left as it was: thread variables and torch's thread count
    assert {name: os.environ.get(name) for name in SINGLE_THREAD} == before and torch.get_num_threads() == threads
    assert _rows(tmp_path / "shipped" / "runs" / f"{spec.run_id}.csv") == _rows(local / "runs" / f"{spec.run_id}.csv")


@pytest.mark.slow
@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("unshare") is None,
                    reason="hiding the driver's folder from the worker node needs root and unshare (CI runs as root)")
def test_a_sweep_on_a_two_node_cluster_whose_worker_cannot_see_the_driver(tmp_path):
    """ray start --head (0 CPUs) and ray start --address (2 CPUs, the driver's folder hidden), both from other
    folders, token authentication on: the sweep's results.csv on the driver equals the local executor's."""
    driver = _driver_folder(tmp_path)
    home, head_dir, node_dir, worker_cache = (tmp_path / n for n in ("home", "head", "node", "worker-cache"))
    for folder in (home, head_dir, node_dir, worker_cache):
        folder.mkdir()
    env = {**os.environ, "HOME": str(home), "RAY_USAGE_STATS_ENABLED": "0", "TTR_CACHE_DIR": str(driver / "cache"),
           "PYTHONPATH": str(ROOT)}
    port = _free_port()
    ray_temp = tempfile.mkdtemp(prefix="ttr-ray-", dir="/tmp")  # Ray's socket paths must stay under 108 bytes
    ray_bin = str(Path(sys.executable).with_name("ray"))
    run = lambda args, **kw: subprocess.run(args, env=env, capture_output=True, text=True, timeout=240, **kw)  # noqa: E731
    token = run([ray_bin, "get-auth-token", "--generate"], cwd=head_dir)
    assert token.returncode == 0, token.stderr[-2000:]
    try:
        head = run([ray_bin, "start", "--head", "--num-cpus=0", f"--port={port}", "--node-ip-address=127.0.0.1",
                    "--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={ray_temp}"], cwd=head_dir)
        assert head.returncode == 0, head.stderr[-3000:]
        hide = (f"mount -t tmpfs none {driver} && exec {ray_bin} start --address=127.0.0.1:{port} --num-cpus=2 "
                "--node-ip-address=127.0.0.1 --disable-usage-stats")
        node = subprocess.run(["unshare", "--mount", "--propagation", "private", "sh", "-c", hide], cwd=node_dir,
                              env={**env, "TTR_CACHE_DIR": str(worker_cache)}, capture_output=True, text=True,
                              timeout=240)
        assert node.returncode == 0, node.stderr[-3000:]
        probe = run([sys.executable, "-c", (
            f"import os, ray; ray.init(address='127.0.0.1:{port}'); "
            "f = ray.remote(num_cpus=1)(lambda p: (os.path.exists(p), os.getcwd())); "
            f"print(ray.get(f.remote({str(driver / 'sweep.yaml')!r})))")], cwd=head_dir)
        assert probe.returncode == 0, probe.stderr[-3000:]
        assert "(False," in probe.stdout, f"a worker sees the driver's folder: {probe.stdout}"
        sweep = run([sys.executable, "-m", "ttr_core.cli", "experiment", "sweep.yaml", "--ray", f"127.0.0.1:{port}"],
                    cwd=driver)
        assert sweep.returncode == 0, sweep.stderr[-4000:]
        assert "ray: 2 runs on 2 CPUs" in sweep.stderr
    finally:  # this cluster's processes only (`ray stop` would also stop another test's local Ray)
        for signal_name in ("-TERM", "-KILL"):
            subprocess.run(["pkill", signal_name, "-f", ray_temp], capture_output=True)
            time.sleep(1.0)
        shutil.rmtree(ray_temp, ignore_errors=True)
    assert not any(worker_cache.iterdir()), "the worker node solved a TTR the driver should have shared"
    ray_rows = _rows(driver / "out" / "results.csv")
    config = yaml.safe_load(open(driver / "sweep.yaml"))
    config["output"] = "local"
    (driver / "local.yaml").write_text(yaml.safe_dump(config))
    local = run([sys.executable, "-m", "ttr_core.cli", "experiment", "local.yaml", "--workers", "1"], cwd=driver)
    assert local.returncode == 0, local.stderr[-3000:]
    assert ray_rows == _rows(driver / "local" / "results.csv") and len(ray_rows) >= 4
