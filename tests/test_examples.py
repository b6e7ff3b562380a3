"""The runnable examples run and do what their docstrings say."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_own_pybullet_robot_gets_ttr_rewards(monkeypatch):
    """The own-robot example rewards every step with -phi, which rises as it heads for the goal."""
    pytest.importorskip("pybullet")
    monkeypatch.chdir(ROOT)
    rewards = load("own_pybullet_robot").main(steps=60)
    assert len(rewards) == 60 and np.all(np.isfinite(rewards))
    assert all(-30 < r < 0 for r in rewards)
    assert rewards[-1] > rewards[0] + 1.0


def test_pettingzoo_multi_car_example_drives_both_cars_home(monkeypatch):
    """The PettingZoo example's greedy TTR controller brings both cars to their own goals; the sums add up."""
    pytest.importorskip("pettingzoo")
    monkeypatch.chdir(ROOT)
    totals = load("pettingzoo_multi_car").main(seed=0)
    assert set(totals) == {"car_0", "car_1"}
    for sums in totals.values():
        assert sums["success"] == 1.0 and sums["original"] == 1000.0
        assert sums["shaped"] == pytest.approx(sums["original"] + sums["progress"])
        assert 5.0 < sums["progress"] < 12.0  # the TTR from the start, in seconds


def test_wrap_by_config_example_rewards_match_phi(monkeypatch):
    """Tutorial 2: three envs wrapped by YAML alone report info['ttr'] equal to phi of the extracted state."""
    pytest.importorskip("casadi")
    monkeypatch.chdir(ROOT)
    gaps = load("wrap_by_config").main()
    assert len(gaps) >= 2 and all(gap < 1e-9 for gap in gaps.values())


def test_casadi_from_python_matches_the_builtin_dubins():
    """Tutorial 4: the CasADi-declared Dubins car's TTR equals the built-in DubinsCar's on the grid."""
    pytest.importorskip("casadi")
    assert load("casadi_from_python").main(shape=(21, 21, 12)) < 1e-9


def test_decomposition_example_is_a_lower_bound_with_the_closed_forms():
    """Tutorial 5: the split TTR is the Chebyshev distance, below the full (Euclidean) TTR, ~1/sqrt 2 on a diagonal."""
    result = load("decomposition_lower_bound").main()
    assert result["full vs Euclidean (mean abs error, s)"] < 0.02
    assert result["decomposed vs Chebyshev (mean abs error, s)"] < 0.01
    assert result["decomposed - full (max, s; <= 0 is a lower bound)"] < 0.02
    assert abs(result["decomposed / full on the diagonal"] - 2**-0.5) < 0.03
    page = (ROOT / "docs" / "tutorials" / "decomposition.md").read_text()  # the tutorial's table is this run
    assert f"mean error {result['full vs Euclidean (mean abs error, s)']:.3f} s" in page
    assert f"mean error {result['decomposed vs Chebyshev (mean abs error, s)']:.3f} s" in page
    assert f"| {result['decomposed / full on the diagonal']:.3f} |" in page


def test_choose_solver_example_reports_every_solver_and_the_errors_shrink():
    """Tutorial 6: each solver's error against |s| - 0.2 shrinks from the coarse to the fine grid, and the
    tutorial's table holds exactly the errors the example computes."""
    rows = load("choose_solver").main(shapes=(41, 81))
    by_solver = {}
    for solver, shape, _, mean, _ in rows:
        by_solver.setdefault(solver, {})[shape] = mean
    assert set(by_solver) == {"semi_lagrangian", "lax_friedrichs", "value_iteration"}
    for errors in by_solver.values():
        assert errors[81] < errors[41] < 0.1
    page = (ROOT / "docs" / "tutorials" / "solvers-and-grids.md").read_text()
    for solver, shape, _, mean, worst in rows:
        assert f"| {solver} | {shape} x {shape} | {mean:.4f} | {worst:.4f} |" in page, (solver, shape)


def test_sb3_script_example_trains_and_logs_ttr_terms(monkeypatch):
    """Tutorial 3: the plain SB3 script trains PPO through VecNormalize(VecTTRReward(...)) for a rollout."""
    pytest.importorskip("stable_baselines3")
    monkeypatch.chdir(ROOT)
    from ttr_adapters.sb3 import VecTTRReward

    model = load("sb3_ppo_car").main(steps=2048, envs=8)
    assert model.num_timesteps >= 2048
    assert isinstance(model.get_env().venv, VecTTRReward)  # VecNormalize outside the reward, as it must be
    rewards = model.rollout_buffer.rewards  # normalized shaped rewards: not the sparse reward's zeros
    assert np.count_nonzero(rewards) > 0.5 * rewards.size


def test_landing_page_example_runs_and_its_figure_is_the_stored_demo(monkeypatch):
    """docs/index.md's first example runs as written (with a shorter budget), and its picture is results/demo's."""
    monkeypatch.chdir(ROOT)
    page = (ROOT / "docs" / "index.md").read_text()
    code = page.split("```python\n", 1)[1].split("```", 1)[0]
    assert "PPO(\"MlpPolicy\", env).learn(20_000)" in code
    namespace = {}
    exec(compile(code.replace("learn(20_000)", "learn(256)"), "docs/index.md", "exec"), namespace)
    assert namespace["env"].get_wrapper_attr("ttr") is not None
    picture = (ROOT / "docs" / "images" / "demo_learning_curves.png").read_bytes()
    assert picture == (ROOT / "results" / "demo" / "learning_curves.png").read_bytes()


def test_car_layouts_example_draws_every_generator_with_its_stratum(tmp_path):
    """docs/tasks/car.md's picture: two seeds of each generator, titled with the stratum car_layout gives."""
    from ttr_tasks.car_layout import car_layout

    drawn = load("car_layouts").draw(tmp_path / "layouts.png", seeds=(0, 1))
    assert len(drawn) == 8 and (tmp_path / "layouts.png").read_bytes()[:4] == b"\x89PNG"
    for item in drawn:
        assert item["stratum"] == car_layout({"generator": item["generator"], "seed": item["seed"]}).stratum
