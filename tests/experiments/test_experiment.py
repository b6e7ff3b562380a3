"""The experiment pipeline at a CI-sized budget: CSV, resume, figures, config errors."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytest.importorskip("stable_baselines3")
pytest.importorskip("matplotlib")

from ttr_core.errors import ConfigError  # noqa: E402
from ttr_experiments import load_experiment, run_specs  # noqa: E402
from ttr_experiments.store import COLUMNS  # noqa: E402

SMOKE = "examples/experiments/smoke.yaml"


@pytest.fixture
def smoke_config(tmp_path):
    config = yaml.safe_load(open(SMOKE))
    config["output"] = str(tmp_path / "out")
    path = tmp_path / "smoke.yaml"
    path.write_text(yaml.safe_dump(config))
    return path, tmp_path / "out"


def _ttr(*args):
    return subprocess.run([sys.executable, "-m", "ttr_core.cli", *args], capture_output=True, text=True, timeout=600)


def test_smoke_experiment_writes_a_tidy_csv_resumes_and_plots(smoke_config):
    """`ttr experiment` writes one row per run and evaluation, skips done runs, and `plot` writes the figures."""
    path, out = smoke_config
    first = _ttr("experiment", str(path), "--workers", "1")
    assert first.returncode == 0, first.stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert list(rows[0]) == COLUMNS
    runs = {(r["task"], r["reward"], r["algorithm"], r["seed"]) for r in rows}
    assert runs == {("car", "ttr", "PPO", "0"), ("car", "sparse", "PPO", "0")}
    for run in runs:
        steps = [int(r["step"]) for r in rows if (r["task"], r["reward"], r["algorithm"], r["seed"]) == run]
        assert steps[0] == 0 and steps == sorted(steps) and steps[-1] >= 1024
        assert all(0.0 <= float(r["success_rate"]) <= 1.0 for r in rows)
    again = _ttr("experiment", str(path), "--workers", "1")
    assert again.returncode == 0 and "0 to run now" in again.stderr
    plot = _ttr("experiment", "plot", str(path))
    assert plot.returncode == 0, plot.stderr
    for name in ("learning_curves.png", "ttr_car.png", "visits_car_PPO.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    summary = (out / "summary.md").read_text()
    assert summary.count("| car | PPO |") == 2 and "steps to 90 %" in summary


@pytest.mark.slow
def test_an_unfinished_run_is_run_again(smoke_config):
    """After a run's .done marker is removed, `ttr experiment` runs exactly that one again."""
    path, out = smoke_config
    assert _ttr("experiment", str(path), "--workers", "1").returncode == 0
    (out / "runs" / "car__sparse__PPO__s0.done").unlink()
    rerun = _ttr("experiment", str(path), "--workers", "1")
    assert rerun.returncode == 0 and "1 to run now" in rerun.stderr


def test_grid_runs_are_the_union_of_sub_grids_without_duplicates():
    """A screening sub-grid and a full sub-grid give each run once, seed-major."""
    config = load_experiment({
        "name": "x", "total_steps": 10, "eval_every": 5, "seeds": [0, 1],
        "tasks": {"a": {"env": "batched_car", "ttr_config": "examples/car_ttr.yaml"}},
        "rewards": {"ttr": {"transform": "ttr"}, "d": {"transform": "sparse"}},
        "algorithms": {"PPO": {}},
        "grid": [{"seeds": [0]}, {"rewards": ["ttr"], "seeds": [0, 1, 2]}],
    })  # fmt: skip
    ids = [r.run_id for r in run_specs(config)]
    assert ids == ["a__ttr__PPO__s0", "a__d__PPO__s0", "a__ttr__PPO__s1", "a__ttr__PPO__s2"]


def test_unknown_names_are_config_errors():
    """A sub-grid naming an unknown reward, or an unknown algorithm, names the field and the known names."""
    base = {"name": "x", "total_steps": 10, "eval_every": 5,
            "tasks": {"a": {"env": "batched_car", "ttr_config": "examples/car_ttr.yaml"}},
            "rewards": {"ttr": {"transform": "ttr"}}, "algorithms": {"PPO": {}}}
    with pytest.raises(ConfigError, match="ttrr"):
        load_experiment({**base, "grid": [{"rewards": ["ttrr"]}]})
    with pytest.raises(ConfigError, match="PPOO"):
        load_experiment({**base, "algorithms": {"PPOO": {}}})
    with pytest.raises(ConfigError, match="total_steps"):
        load_experiment({**base, "total_steps": 0})
    with pytest.raises(ConfigError, match="statistics_for names 'ttrr'"):
        load_experiment({**base, "recipe": "ttr", "statistics_for": ["ttrr"]})
    with pytest.raises(ConfigError, match="name a recipe"):
        load_experiment({**base, "pooled_statistics": "all"})


def test_plot_without_results_is_one_clear_error(tmp_path):
    """`ttr experiment plot` before any run finished says so, with exit code 2."""
    config = yaml.safe_load(open(SMOKE))
    config["output"] = str(tmp_path / "empty")
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    result = _ttr("experiment", "plot", str(path))
    assert result.returncode == 2 and "no results yet" in result.stderr


@pytest.mark.slow
def test_ray_executor_runs_the_grid_on_a_local_ray(tmp_path):
    """`--ray local` trains the smoke grid on a local Ray instance and writes the same tidy CSV."""
    pytest.importorskip("ray")
    config = yaml.safe_load(open(SMOKE))
    config["output"] = str(tmp_path / "ray")
    path = tmp_path / "ray.yaml"
    path.write_text(yaml.safe_dump(config))
    result = _ttr("experiment", str(path), "--ray", "local")
    assert result.returncode == 0, result.stderr[-2000:]
    rows = list(csv.DictReader(open(tmp_path / "ray" / "results.csv")))
    assert {r["reward"] for r in rows} == {"ttr", "sparse"} and all(r["step"] for r in rows)


def test_a_failing_run_is_reported_and_the_others_still_run(tmp_path):
    """A run whose learner cannot be built fails alone: the other run finishes, the exit code is 2."""
    config = yaml.safe_load(open(SMOKE))
    config["output"] = str(tmp_path / "out")
    config["algorithms"]["Broken"] = {"class": "stable_baselines3:PPO", "kwargs": {"no_such_argument": 1}}
    config["grid"] = [{"algorithms": ["Broken"], "rewards": ["sparse"]}, {"algorithms": ["PPO"], "rewards": ["ttr"]}]
    config.update(total_steps=512, eval_every=512, eval_episodes=1)  # the good run only has to finish
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    result = _ttr("experiment", str(path), "--workers", "1")
    assert result.returncode == 2
    assert "car__sparse__Broken__s0" in result.stderr and "no_such_argument" in result.stderr
    assert (tmp_path / "out" / "runs" / "car__ttr__PPO__s0.done").exists()
    assert not (tmp_path / "out" / "runs" / "car__sparse__Broken__s0.done").exists()


def test_missing_ttr_config_names_the_task():
    """A task whose ttr_config file does not exist is refused at load, naming the task's field."""
    with pytest.raises(ConfigError, match="tasks.car.ttr_config"):
        load_experiment({"name": "x", "total_steps": 10, "eval_every": 5,
                         "tasks": {"car": {"env": "batched_car", "ttr_config": "nope.yaml"}},
                         "rewards": {"ttr": {"transform": "ttr"}}, "algorithms": {"PPO": {}}})


@pytest.mark.slow
def test_a_gymnasium_task_with_a_2d_ttr_trains_evaluates_by_termination_and_plots(tmp_path):
    """MountainCar from its gallery config with the env's own reward: success means termination, and plot
    writes the learning curves without the slice figures a 2-D TTR cannot have."""
    pytest.importorskip("casadi")
    config = {
        "name": "tiny", "output": str(tmp_path / "out"), "total_steps": 256, "eval_every": 256, "eval_episodes": 1,
        "log_states_every": 0,
        "tasks": {"car": {"env": "MountainCarContinuous-v0", "ttr_config": "examples/gallery/mountain_car_ttr.yaml",
                          "n_envs": 2, "success": "terminated"}},
        "rewards": {"env": {"transform": "env"}},
        "algorithms": {"PPO": {"kwargs": {"n_steps": 128, "batch_size": 64}}},
    }  # fmt: skip
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(config))
    assert _ttr("experiment", str(path), "--workers", "1").returncode == 0
    rows = list(csv.DictReader(open(tmp_path / "out" / "results.csv")))
    # an untrained policy does not reach the flag: each evaluation episode is a 999-step time-out
    assert [float(r["success_rate"]) for r in rows] == [0.0] * len(rows)
    assert all(float(r["mean_length"]) == 999 for r in rows)
    plot = _ttr("experiment", "plot", str(path))
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "out" / "learning_curves.png").exists() and not (tmp_path / "out" / "ttr_car.png").exists()


class BangBang:
    """A scripted MountainCar policy: push along the velocity (reaches the flag in about 100 steps)."""

    def predict(self, obs, deterministic=True):
        import numpy as np

        return np.where(obs[:, 1:2] >= 0, 1.0, -1.0), None


def test_evaluation_counts_success_by_termination_or_by_info_key():
    """success: terminated counts reaching MountainCar's flag; an info key the env never sets counts nothing."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv

    from ttr_experiments.evaluation import evaluate

    venv = DummyVecEnv([lambda: gym.make("MountainCarContinuous-v0")] * 3)
    by_termination = evaluate(BangBang(), venv, seed=0, success_key="terminated")
    assert by_termination.success_rate == 1.0 and by_termination.mean_length < 200
    assert evaluate(BangBang(), venv, seed=0, success_key="is_success").success_rate == 0.0


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_killing_the_experiment_ends_its_workers(smoke_config):
    """SIGTERM to `ttr experiment --workers 2` ends the pool's workers too: no orphan keeps training."""
    import os
    import signal
    import time
    from pathlib import Path

    path, _ = smoke_config
    parent = subprocess.Popen([sys.executable, "-m", "ttr_core.cli", "experiment", str(path), "--workers", "2"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def children() -> list[int]:
        found = []
        for task in Path(f"/proc/{parent.pid}/task").glob("*"):
            found += [int(p) for p in (task / "children").read_text().split()]
        return found

    deadline = time.time() + 120
    while len(children()) < 2 and time.time() < deadline:  # the two spawned workers (and the resource tracker)
        time.sleep(0.5)
    workers = children()
    assert len(workers) >= 2
    time.sleep(3)  # past the workers' initializer
    parent.send_signal(signal.SIGTERM)
    parent.wait(timeout=30)

    def alive(pid: int) -> bool:
        try:
            return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
        except FileNotFoundError:
            return False

    deadline = time.time() + 30
    while any(alive(pid) for pid in workers) and time.time() < deadline:
        time.sleep(0.5)
    left = [pid for pid in workers if alive(pid)]
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, f"workers {left} outlived the killed experiment"


def test_a_2d_ttr_has_no_slice_figure(tmp_path):
    """plot_ttr draws slices along an angle; for a 2-D TTR (MountainCar) it returns None instead of failing."""
    pytest.importorskip("casadi")
    from ttr_experiments.config import ExperimentConfig
    from ttr_experiments.maps import plot_ttr

    config = ExperimentConfig.model_validate({
        "name": "tiny", "total_steps": 1, "eval_every": 1,
        "tasks": {"car": {"env": "MountainCarContinuous-v0", "ttr_config": "examples/gallery/mountain_car_ttr.yaml"}},
        "rewards": {"env": {"transform": "env"}}, "algorithms": {"PPO": {}},
    })  # fmt: skip
    assert plot_ttr(config, "car", tmp_path / "ttr_car.png") is None
    assert not (tmp_path / "ttr_car.png").exists()


@pytest.mark.slow  # in make test-all; the default run keeps a faster test of the same capability
def test_two_runs_of_the_same_config_give_the_same_csv(tmp_path):
    """Seeded runs repeat on one machine: the same CSV (wall time aside) and the same visited states."""
    import numpy as np

    outputs = []
    for name in ("a", "b"):
        config = yaml.safe_load(open(SMOKE))
        config["output"] = str(tmp_path / name)
        config["rewards"] = {"ttr": config["rewards"]["ttr"]}
        config.update(total_steps=512, eval_every=256)
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(config))
        done = _ttr("experiment", str(path), "--workers", "1")
        assert done.returncode == 0, done.stderr
        outputs.append(tmp_path / name)
    a, b = ([{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(open(out / "results.csv"))]
            for out in outputs)
    assert a == b and len(a) >= 3
    assert len({row["mean_length"] for row in a}) > 1  # the compared numbers change as the policy learns
    (sa,), (sb,) = (list((out / "states").glob("*.npz")) for out in outputs)
    np.testing.assert_array_equal(np.load(sa)["states"], np.load(sb)["states"])


def test_a_generated_layout_trains_with_the_envs_own_ttr_and_its_stratum(tmp_path):
    """ttr_from_env: the TTR's obstacles are the generated layout's; results.csv labels the runs with its stratum."""
    from ttr_experiments.config import TaskSpec
    from ttr_experiments.envs import reward_config, task_stratum
    from ttr_tasks.car_layout import car_layout

    layout = {"generator": "cup", "seed": 3}
    task = {"env": "batched_car", "kwargs": {"layout": layout}, "ttr_config": "examples/car_trap_ttr.yaml",
            "ttr_from_env": {"shape": [41, 41, 16], "inflate": 0.17}, "n_envs": 4}
    spec = TaskSpec(**task)
    config = reward_config(spec, load_experiment(SMOKE).rewards["ttr"], 0.99)
    expected = car_layout(layout)
    assert config["grid"]["shape"] == [41, 41, 16] and config["state"]["indices"] == [0, 1, 2]
    lowers = [o["lower"] for o in config["obstacles"]][: len(expected.obstacles)]
    assert lowers == [b.bounds((0, 1), 0.17)[0] for b in expected.obstacles]
    assert task_stratum(spec) == expected.stratum
    path = tmp_path / "gen.yaml"
    path.write_text(yaml.safe_dump({"name": "gen", "output": str(tmp_path / "out"), "total_steps": 256,
                                    "eval_every": 256, "eval_episodes": 2, "tasks": {"cup3": task},
                                    "rewards": {"ttr": {"transform": "ttr"}},
                                    "algorithms": {"PPO": {"kwargs": {"n_steps": 64, "batch_size": 128, "n_epochs": 1}}}}))
    done = _ttr("experiment", str(path), "--workers", "1")
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader(open(tmp_path / "out" / "results.csv")))
    assert rows and {row["stratum"] for row in rows} == {expected.stratum}


@pytest.mark.slow  # in make test-all; the default run keeps a faster test of the same capability
def test_tuning_runs_first_on_its_own_tasks_and_sets_each_rewards_scale(tmp_path):
    """With a tuning section, every scaled reward trains at each factor on the tuning task only
    (tuning/results.csv, reward column name@factor), choice.md records the budget, and the
    evaluation grid trains on the other task alone at the chosen factor's scale."""
    config = yaml.safe_load(open(SMOKE))
    config.update(output=str(tmp_path / "out"), total_steps=512, eval_every=512)
    config["tasks"]["tune"] = dict(config["tasks"]["car"])
    config["rewards"] = {"ttr": {"transform": "ttr", "params": {"scale": 0.5}}, "sparse": {"transform": "sparse"}}
    config["tuning"] = {"tasks": ["tune"], "factors": [0.5, 2.0]}
    path = tmp_path / "tuned.yaml"
    path.write_text(yaml.safe_dump(config))
    result = _ttr("experiment", str(path), "--workers", "1")
    assert result.returncode == 0, result.stderr
    out = tmp_path / "out"
    tuning_rows = list(csv.DictReader(open(out / "tuning" / "results.csv")))
    assert {(r["task"], r["reward"], r["scale"]) for r in tuning_rows} == {("tune", "ttr@0.5", "0.25"),
                                                                            ("tune", "ttr@2", "1.0")}
    choice = (out / "tuning" / "choice.md").read_text()
    assert "2 runs per reward and algorithm (2 scale factors x 1 tuning tasks x 1 seeds" in choice
    chosen = float(choice.split("| ttr | PPO |")[1].split("|")[-2].strip().lstrip("x"))
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert {r["task"] for r in rows} == {"car"}  # the tuning task is held out
    assert {float(r["scale"]) for r in rows if r["reward"] == "ttr"} == {0.5 * chosen}


def test_choose_factors_takes_the_best_mean_auc_and_breaks_ties_towards_one():
    """The factor with the highest mean success AUC wins; equal means go to the factor nearest 1."""
    from ttr_experiments.tuning import choose_factors

    def rows(label, successes, task="t"):
        return [{"reward": label, "algorithm": "PPO", "task": task, "seed": 0, "step": 100 * i, "success_rate": s}
                for i, s in enumerate(successes)]

    data = rows("a@0.25", [0, 1, 1]) + rows("a@1", [0, 0, 1]) + rows("a@4", [0, 0, 0])
    data += rows("b@0.25", [0, 1, 1]) + rows("b@1", [0, 1, 1]) + rows("b@4", [0, 1, 1], task="u")
    assert choose_factors(data) == {("a", "PPO"): 0.25, ("b", "PPO"): 1.0}


def test_a_tuning_task_in_the_evaluation_grid_is_refused():
    """Naming a tuning task in a sub-grid is a config error: its scales were tuned there."""
    config = yaml.safe_load(open(SMOKE))
    config["tasks"]["tune"] = dict(config["tasks"]["car"])
    config["tuning"] = {"tasks": ["tune"]}
    config["grid"] = [{"tasks": ["tune", "car"]}]
    with pytest.raises(ConfigError, match=r"grid\[0\]\.tasks names 'tune', a tuning task"):
        load_experiment(config)
    config["grid"], config["tuning"] = None, {"tasks": ["nope"]}
    with pytest.raises(ConfigError, match="tuning.tasks names 'nope'"):
        load_experiment(config)


def test_the_ttr_figure_marks_the_start_area_the_env_states(tmp_path):
    """Fig. 1's start region comes from the env's start_area attribute, not from its name: a task whose env id
    names neither a car nor a quadrotor still gets it, and an env without one gets none."""
    import gymnasium as gym

    from ttr_experiments.config import TaskSpec
    from ttr_experiments.envs import task_attribute
    from ttr_tasks.quadrotor import START_LOWER, START_UPPER

    if "HoverSomewhere-v0" not in gym.registry:
        gym.register(id="HoverSomewhere-v0", entry_point="ttr_tasks.quadrotor:TTRPlanarQuadEnv")
    quad = TaskSpec(env="HoverSomewhere-v0", ttr_config="examples/quad_ttr.yaml")
    assert task_attribute(quad, "start_area") == (tuple(START_LOWER), tuple(START_UPPER))
    point = TaskSpec(env="ttr_tasks:TTRPoint-v0", ttr_config="examples/point_ttr.yaml")
    assert task_attribute(point, "start_area") is None


def test_a_generated_layouts_figures_show_its_own_obstacles_and_the_recipes_model():
    """The TTR slices and visit maps of a ttr_from_env task use the layout's obstacles (each
    generated layout its own), with the recipe's model; they used to show the ttr_config file's
    obstacles for every layout."""
    from ttr_experiments.config import ExperimentConfig
    from ttr_experiments.maps import _task_problem
    from ttr_tasks.batched_car import BatchedCarEnv

    def task(seed):
        return {"env": "batched_car", "kwargs": {"layout": {"generator": "mixed", "seed": seed}},
                "ttr_config": "examples/car_trap_ttr.yaml", "ttr_from_env": {"shape": [21, 21, 8]}}

    config = ExperimentConfig.model_validate({
        "name": "tiny", "total_steps": 1, "eval_every": 1, "recipe": "recipe",
        "tasks": {"a": task(1000), "b": task(1012)},
        "rewards": {"recipe": {"transform": "progress", "model": {"name": "diff_drive", "params": {}}}},
        "algorithms": {"PPO": {}},
    })  # fmt: skip
    seen = []
    for name, seed in (("a", 1000), ("b", 1012)):
        problem = _task_problem(config, name)
        layout = BatchedCarEnv(num_envs=1, layout={"generator": "mixed", "seed": seed}).ttr_config(shape=[21, 21, 8])
        boxes = [(list(box.lower), list(box.upper)) for box in problem.obstacles.sets]
        assert boxes == [(o["lower"], o["upper"]) for o in layout["obstacles"]]
        assert problem.grid.shape == (21, 21, 8)
        assert type(problem.model).__name__ == "DifferentialDrive"
        seen.append(boxes)
    assert seen[0] != seen[1]


@pytest.mark.parametrize("path", sorted(Path("examples/experiments").glob("*.yaml")), ids=lambda p: p.stem)
def test_every_example_experiment_loads_and_has_runs(path):
    """Each shipped experiment config validates, and its grid names at least one run."""
    from ttr_experiments.config import load_experiment, run_specs

    assert run_specs(load_experiment(path))


def test_a_ttr_figure_is_drawn_again_only_when_what_it_shows_changed(tmp_path):
    """plot_ttr records what it drew from in the PNG; a second plot leaves the file as it is, and a PNG
    drawn from something else (or not a PNG at all) is drawn again."""
    from PIL import Image

    from ttr_experiments.maps import DRAWING_KEY, plot_ttr

    config = load_experiment({**yaml.safe_load(open(SMOKE)), "output": str(tmp_path / "out")})
    path = tmp_path / "ttr_car.png"
    assert plot_ttr(config, "car", path) == path
    with Image.open(path) as image:
        key = image.text[DRAWING_KEY]
    drawn = path.stat().st_mtime_ns
    assert plot_ttr(config, "car", path) == path and path.stat().st_mtime_ns == drawn
    Image.new("RGB", (4, 4)).save(path)  # a figure without the record
    plot_ttr(config, "car", path)
    with Image.open(path) as image:
        assert image.size != (4, 4) and image.text[DRAWING_KEY] == key
    path.write_bytes(b"not a png")
    plot_ttr(config, "car", path)
    with Image.open(path) as image:
        assert image.text[DRAWING_KEY] == key
