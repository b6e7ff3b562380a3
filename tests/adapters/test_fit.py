"""`ttr fit` on real envs: the gallery's MountainCar and Pendulum constants and the batched car's limits come
back from random rollouts, started from wrong values; the fitted phi guides a greedy controller as well."""

import numpy as np
import pytest
import yaml

from tests import references
from ttr_adapters.fit import collect_transitions, model_snippet
from ttr_core.cli.main import main
from ttr_core.errors import ConfigError
from ttr_core.fit.model_fit import fit_model

MOUNTAIN_CAR = "examples/gallery/mountain_car_ttr.yaml"
PENDULUM = "examples/gallery/pendulum_ttr.yaml"


def with_model_params(path, **params):
    return references.with_model_params(yaml.safe_load(open(path)), **params)


def fit(config, **kwargs):
    data, used = collect_transitions(config, steps=kwargs.pop("steps", 3000), seed=0, dt=kwargs.pop("dt", None))
    return fit_model(config["model"]["name"], config["model"]["params"], data, **kwargs), used


def test_mountain_car_power_within_half_a_percent():
    """From power 0.003 (twice the env's) to gymnasium's 0.0015; the force bounds +-1 from the steps."""
    result, used = fit(with_model_params(MOUNTAIN_CAR, **{"constants.power": 0.003}), dt=1.0)
    assert used["dt_from"] == "--dt" and result.controls == "action"
    assert result.params["constants"]["power"] == pytest.approx(0.0015, rel=5e-3)
    assert result.params["control_lower"][0] == pytest.approx(-1.0, rel=1e-2)
    assert result.params["control_upper"][0] == pytest.approx(1.0, rel=1e-2)


def test_pendulum_gravity_within_half_a_percent():
    """From g = 5 to gymnasium's 10, with dt = 0.05 read from the env; the speed clip at 8 rad/s is
    what the model lacks, so not every step is explained."""
    result, used = fit(with_model_params(PENDULUM, **{"constants.g": 5.0}))
    assert used["dt"] == 0.05 and used["dt_from"] == "PendulumEnv.dt"
    assert result.params["constants"]["g"] == pytest.approx(10.0, rel=5e-3)
    assert result.params["control_upper"][0] == pytest.approx(2.0, rel=1e-2)
    assert 0.8 < result.explained_share < 1.0


def car_config(max_speed=0.6, max_turn_rate=1.5):
    return {
        "env": {"id": "ttr_tasks.batched_car:BatchedCarEnv", "kwargs": {"num_envs": 32}},
        "state": {"source": "obs", "indices": [0, 1, 2]},
        "goal_detection": {"source": "info", "key": "is_success"},
        "collision_detection": {"source": "info", "key": "collision"},
        "model": {"name": "diff_drive", "params": {"max_speed": max_speed, "max_turn_rate": max_turn_rate}},
        "grid": {"lower": [-5, -5, "-pi"], "upper": [5, 5, "pi"], "shape": [61, 61, 36], "periodic": [2]},
        "goal": {"type": "box", "lower": [3.7, 3.7, 0.45], "upper": [4.3, 4.3, 1.05]},
    }


def test_batched_car_speed_and_turn_rate_within_one_percent():
    """The env lags its commands (first-order, 0.1 s), so the limits are read from what the car did
    (inferred controls, held actions), not from the commands: 1.0 m/s, 1.0 rad/s, min speed 0."""
    result, used = fit(car_config())
    assert used["dt_from"] == "BatchedCarEnv.dt" and result.controls == "inferred"
    assert result.params["max_speed"] == pytest.approx(1.0, rel=1e-2)
    assert result.params["max_turn_rate"] == pytest.approx(1.0, rel=1e-2)
    assert 0.0 <= result.params["min_speed"] < 0.02


@pytest.fixture(scope="module")
def mountain_car_phis():
    """The hand-written config's TTR and the one fitted from power 0.003."""
    from ttr_core.pipeline import TTRProblem

    start = with_model_params(MOUNTAIN_CAR, **{"constants.power": 0.003})
    result, _ = fit(start, dt=1.0)
    fitted = {**start, **model_snippet(result, start)}
    return {name: TTRProblem.from_config(cfg).solve() for name, cfg in
            (("hand-written", yaml.safe_load(open(MOUNTAIN_CAR))), ("fitted", fitted))}


def test_the_fitted_phi_guides_greedy_descent_as_well_as_the_hand_written_one(mountain_car_phis):
    """Both reach the goal from every start, in the same number of steps (+-2)."""
    for seed in range(4):
        hand, fitted = (references.mountain_car_greedy_steps(mountain_car_phis[k], seed, 399) for k in ("hand-written", "fitted"))
        assert hand is not None and fitted is not None
        assert abs(hand - fitted) <= 2, (seed, hand, fitted)


def test_cli_prints_the_fit_and_writes_the_fitted_config(tmp_path, capsys):
    source = tmp_path / "pendulum.yaml"
    source.write_text(yaml.safe_dump(with_model_params(PENDULUM, **{"constants.g": 7.0})))
    before = source.read_text()
    out = tmp_path / "fitted.yaml"
    assert main(["fit", str(source), "--steps", "2000", "--params", "constants.g", "--write", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "dt = 0.05 (PendulumEnv.dt)" in printed and "| constants.g | dynamics | 7 |" in printed
    snippet = yaml.safe_load(printed.split("# the fitted model section, for the config:")[1].split("\nwrote ")[0])
    assert snippet["model"]["params"]["constants"]["g"] == pytest.approx(10.0, rel=5e-3)
    written = yaml.safe_load(out.read_text())
    assert written["model"] == snippet["model"] and written["env"] == {"id": "Pendulum-v1"}
    assert written["model"]["params"]["control_upper"] == [2.0]  # not fitted: --params named g alone
    assert source.read_text() == before


def test_without_a_dt_the_error_says_to_give_one(capsys):
    with pytest.raises(ConfigError, match="give --dt"):
        collect_transitions(MOUNTAIN_CAR, steps=100)
    assert main(["fit", MOUNTAIN_CAR, "--steps", "100"]) == 2
    assert "give --dt" in capsys.readouterr().err


def test_a_config_without_env_is_refused():
    config = yaml.safe_load(open(MOUNTAIN_CAR))
    del config["env"]
    with pytest.raises(ConfigError, match="no 'env' section"):
        collect_transitions(config, steps=100, dt=1.0)


class PointMassTensorEnv:
    """An outside tensor env, written from docs/rsl-rl.md alone: a 2-D point mass, a = 2.5 * action,
    |action| <= 1 per axis, dt 0.05 s, SAME_STEP autoreset after 100 steps or leaving the 4 m square."""

    def __init__(self, num_envs=16, accel=2.5):
        import gymnasium as gym
        import torch

        self.num_envs, self.accel, self.dt, self.max_episode_steps, self.device = num_envs, accel, 0.05, 100, "cpu"
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.state = torch.zeros(num_envs, 4)
        self.episode_length = torch.zeros(num_envs, dtype=torch.long)
        self.generator = torch.Generator().manual_seed(0)

    def _reset(self, which):
        import torch

        self.state[which] = torch.cat([torch.rand(int(which.sum()), 2, generator=self.generator) * 2 - 1,
                                       torch.zeros(int(which.sum()), 2)], 1)
        self.episode_length[which] = 0

    def reset_tensors(self, seed=None):
        import torch

        if seed is not None:
            self.generator.manual_seed(seed)
        self._reset(torch.ones(self.num_envs, dtype=torch.bool))
        return self.state.clone()

    def step_tensors(self, actions):
        import torch

        a = self.accel * actions.clamp(-1, 1)
        self.state[:, 2:] += self.dt * a          # semi-implicit Euler
        self.state[:, :2] += self.dt * self.state[:, 2:]
        self.episode_length += 1
        terminated = (self.state[:, :2].abs() > 2).any(1)
        truncated = (self.episode_length >= self.max_episode_steps) & ~terminated
        final = self.state.clone()
        self._reset(terminated | truncated)
        return self.state.clone(), torch.zeros(self.num_envs), terminated, truncated, {"final_obs": final}


def test_a_tensor_env_for_rsl_rl_gets_its_acceleration_fitted():
    """The review's outside task without a hand-measured parameter: a CasADi point mass with a wrong
    accel 1.0 fitted on a tensor env (numpy actions become tensors, the observation group as state.key)."""
    config = {
        "state": {"source": "obs", "key": "policy", "indices": [0, 1, 2, 3]},
        "model": {"name": "casadi", "params": {
            "states": ["x", "y", "vx", "vy"], "controls": ["ax", "ay"],
            "f": ["vx", "vy", "accel*ax", "accel*ay"], "constants": {"accel": 1.0},
            "control_lower": [-1, -1], "control_upper": [1, 1]}},
        "grid": {"lower": [-2, -2, -3, -3], "upper": [2, 2, 3, 3], "shape": [11, 11, 11, 11]},
        "goal": {"type": "ball", "center": [0, 0], "radius": 0.3, "dims": [0, 1]},
    }
    data, used = collect_transitions(config, steps=3000, env=PointMassTensorEnv())
    assert used["dt"] == 0.05 and used["dt_from"] == "PointMassTensorEnv.dt"
    result = fit_model("casadi", config["model"]["params"], data, names=["constants.accel"])
    assert result.controls == "action"
    assert result.params["constants"]["accel"] == pytest.approx(2.5, rel=1e-3)


ENV_FACTS = {
    8.0: "gymnasium's Pendulum-v1 clips its speed at max_speed = 8 rad/s",
    5.0: "gymnasium-robotics' PointMaze clips the ball's velocity at 5 m/s per axis",
}
"""Numbers docs/fit.md quotes from the envs' own code, each with where it stands."""


def test_the_fit_page_quotes_only_stored_numbers():
    """Outside its generated tables and code examples, each number of docs/fit.md is in
    results/bench/fit_gallery.json, in the code and configs it describes (defaults, tolerances), or an env fact."""
    import re
    from pathlib import Path

    from tests.experiments.test_pages import _numbers
    from ttr_experiments.pages import blocks

    root = Path(__file__).resolve().parents[2]
    text = (root / "docs" / "fit.md").read_text()
    for block in reversed(blocks(text)):
        text = text[:block.start] + text[block.end:]
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    stored = _numbers((root / "results" / "bench" / "fit_gallery.json").read_text())
    for source in ("ttr_adapters/fit.py", "ttr_core/fit/model_fit.py", "ttr_core/fit/transitions.py",
                   "benchmarks/fit_gallery.py", "tests/adapters/test_fit.py", "examples/gallery/point_maze_ttr.yaml"):
        stored |= _numbers((root / source).read_text())
    assert sorted(_numbers(text) - stored - set(ENV_FACTS)) == []
