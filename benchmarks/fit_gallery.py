"""``ttr fit`` on the gallery's envs: recovered parameters, and greedy descent with the fitted phi.

Each env's config starts from wrong parameter values; the fit (4000 held random steps, seed 0,
the defaults of ``ttr fit``) is compared with the env's true values. Then a one-step greedy
controller follows phi down, with the hand-written config's phi, the fitted one and the wrong
starting guess's, on the same starts:

* MountainCar: the env's own update as the lookahead, 20 starts;
* the batched car (paper layout): the model's own update over one control period, 64 cars.

PointMaze is fitted too, from the gallery config's guess, with no true value to compare.

Stores ``results/bench/fit_gallery.json`` (tables ``params`` and ``greedy``, on ``docs/fit.md``).

Run: python benchmarks/fit_gallery.py [--no-save]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import record
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.references import mountain_car_greedy_steps, with_model_params  # noqa: E402
from ttr_adapters.fit import collect_transitions, model_snippet  # noqa: E402
from ttr_core.fit.model_fit import fit_model  # noqa: E402
from ttr_core.pipeline import TTRProblem  # noqa: E402

CAR = {
    "env": {"id": "ttr_tasks.batched_car:BatchedCarEnv", "kwargs": {"num_envs": 64}},
    "state": {"source": "obs", "indices": [0, 1, 2]},
    "goal_detection": {"source": "info", "key": "is_success"},
    "collision_detection": {"source": "info", "key": "collision"},
    "model": {"name": "diff_drive", "params": {"max_speed": 1.0, "max_turn_rate": 1.0}},
}


def car_config(**params: float) -> dict:
    from ttr_tasks.batched_car import BatchedCarEnv

    layout = BatchedCarEnv(num_envs=1).ttr_config()  # the paper layout's grid, goal and obstacles
    config = {**layout, **CAR, "model": {"name": "diff_drive", "params": params}}
    config["grid"] = {**config["grid"], "shape": [81, 81, 48]}
    return config


CASES = [  # env, config file or dict, the wrong start, the true values, --dt
    ("MountainCarContinuous-v0", "examples/gallery/mountain_car_ttr.yaml", {"constants.power": 0.003},
     {"constants.power": 0.0015, "control_lower[0]": -1.0, "control_upper[0]": 1.0}, 1.0),
    ("Pendulum-v1", "examples/gallery/pendulum_ttr.yaml", {"constants.g": 5.0},
     {"constants.g": 10.0, "control_lower[0]": -2.0, "control_upper[0]": 2.0}, None),
    ("BatchedCarEnv", None, {"max_speed": 0.6, "max_turn_rate": 1.5},
     {"max_speed": 1.0, "min_speed": 0.0, "max_turn_rate": 1.0}, None),
    # no true value: the config's 2 m/s was a guess; the ball's velocity is clipped at 5 m/s per axis
    ("PointMaze_UMaze-v3", "examples/gallery/point_maze_ttr.yaml", {}, {}, None),
]


def mountain_car_greedy(phi, seeds: range) -> tuple[float, float]:
    steps = [mountain_car_greedy_steps(phi, seed) for seed in seeds]
    reached = [s for s in steps if s is not None]
    return len(reached) / len(seeds), float(np.mean(reached)) if reached else float("nan")


def car_greedy(phi, params: dict, cars: int = 64) -> tuple[float, float]:
    from ttr_tasks.batched_car import BatchedCarEnv

    env = BatchedCarEnv(num_envs=cars)
    env.reset(seed=1)
    done, success, steps = np.zeros(cars, bool), np.zeros(cars, bool), np.zeros(cars)
    speeds = np.array([params.get("min_speed", 0.0), params["max_speed"]])
    turns = np.linspace(-params["max_turn_rate"], params["max_turn_rate"], 9)
    options = np.array([(v, w) for v in speeds for w in turns])
    for t in range(400):
        s = env.low_dim_state()
        values = []
        for v, w in options:  # the model's own update over one control period (5 Euler steps)
            x = s.copy()
            for _ in range(5):
                x = x + 0.02 * np.stack([v * np.cos(x[:, 2]), v * np.sin(x[:, 2]), np.full(len(x), w)], 1)
            values.append(phi(x))
        _, _, terminated, truncated, info = env.step(options[np.argmin(np.stack(values), 0)])
        success |= info["is_success"] & ~done
        steps[~done] = t + 1
        done |= terminated | truncated
        if done.all():
            break
    return float(success.mean()), float(steps[success].mean()) if success.any() else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    record.add_arguments(parser, "fit_gallery")
    args = parser.parse_args()
    param_rows, greedy_rows, figures = [], [], {}
    for env_name, source, start, truth, dt in CASES:
        base = yaml.safe_load(open(source)) if source else car_config(max_speed=1.0, max_turn_rate=1.0)
        wrong = with_model_params(base, **start)
        began = time.perf_counter()
        data, used = collect_transitions(wrong, steps=4000, seed=0, dt=dt)
        fit = fit_model(wrong["model"]["name"], wrong["model"]["params"], data)
        seconds = time.perf_counter() - began
        print(f"{env_name}: fit in {seconds:.1f} s, {fit.controls} controls, f at {fit.at}, "
              f"{fit.explained_share:.1%} of the steps explained")
        for p in fit.parameters:
            true = truth.get(p.name)
            error = "-" if true is None else (f"{abs(p.value - true):.2g}" if true == 0 else
                                              f"{abs(p.value / true - 1):.2%}")
            print(f"  {p.name}: start {p.initial:.4g}, fitted {p.value:.4g}, true {true}, error {error}")
            param_rows.append([env_name, p.name, p.kind, f"{p.initial:.4g}", f"{p.value:.4g}",
                               "-" if true is None else f"{true:g}", error, f"{fit.explained_share:.1%}"])
        figures[env_name] = {"params": {p.name: p.value for p in fit.parameters}, "seconds": seconds,
                             "explained_share": fit.explained_share, "dt_from": used["dt_from"]}
        if env_name in ("Pendulum-v1", "PointMaze_UMaze-v3"):
            continue  # no goal the greedy controller reaches in an episode without swinging up
        fitted = {**wrong, **model_snippet(fit, wrong)}
        for label, config in (("hand-written", base), ("fitted", fitted), ("wrong start", wrong)):
            phi = TTRProblem.from_config(config).solve()
            if env_name == "BatchedCarEnv":
                rate, mean_steps = car_greedy(phi, config["model"]["params"])
                starts = "64 cars"
            else:
                rate, mean_steps = mountain_car_greedy(phi, range(20))
                starts = "20 starts"
            print(f"  greedy descent, {label} phi: {rate:.0%} of {starts} reach the goal, {mean_steps:.1f} steps")
            greedy_rows.append([env_name, label, starts, f"{rate:.0%}", f"{mean_steps:.1f}"])
            figures[env_name][f"greedy_{label}"] = {"success": rate, "steps": mean_steps}
    record.save(args, "fit_gallery", figures, {
        "params": record.table(["env", "parameter", "kind", "start", "fitted", "true", "error", "steps explained"],
                               param_rows),
        "greedy": record.table(["env", "phi from", "starts", "reach the goal", "mean steps"], greedy_rows),
    })


if __name__ == "__main__":
    main()
