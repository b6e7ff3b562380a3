"""Bad input gets one clear error naming the field and the value, never a traceback or a silent wrong solve."""

import copy

import numpy as np
import pytest
import yaml

from ttr_core.cli.main import main
from ttr_core.config.numbers import MAX_EXPRESSION_CHARS, parse_number
from ttr_core.config.schema import load_config
from ttr_core.errors import ConfigError, ProblemError, SettingsError, SolverError
from ttr_core.pipeline import TTRProblem

BASE = {"model": {"name": "dubins"}, "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
        "grid": {"lower": [-2, -2, "-pi"], "upper": [2, 2, "pi"], "shape": [21, 21, 12], "periodic": [2]}}


def _config(**changes):
    config = copy.deepcopy(BASE)
    for path, value in changes.items():
        target = config
        *parents, last = path.split("__")
        for part in parents:
            target = target.setdefault(part, {})
        target[last] = value
    return config


@pytest.mark.parametrize("text, message", [
    ("9**9**9", "too large"), ("10**400", "too large"), ("1/0", "divides by zero"), ("1e999", "not a finite"),
    ("1+" * 100_000 + "1", "characters long"), ("+".join(["1"] * 50_000), "characters long"),
    ("__import__('os')", "not a number"), ("(-8)**0.5", "not a finite real"),
])
def test_hostile_arithmetic_is_a_value_error(text, message):
    """Overflow, division by zero, huge or non-arithmetic strings raise ValueError with a reason, at once."""
    with pytest.raises(ValueError, match=message):
        parse_number(text)


def test_arithmetic_in_a_grid_field_names_the_field():
    """A bad expression in grid.upper is a ConfigError naming grid.upper.2, its value cut to 200 characters."""
    with pytest.raises(ConfigError) as info:
        load_config(_config(grid__upper=[2, 2, "1+" * 1000 + "1"]))
    assert "grid.upper.2" in str(info.value) and len(str(info.value)) < 2 * MAX_EXPRESSION_CHARS + 300


@pytest.mark.parametrize("solver, setting, value, match", [
    ("semi_lagrangian", "max_sweeps", 2.5, "valid integer"),
    ("lax_friedrichs", "max_sweeps", 2.5, "valid integer"),
    ("semi_lagrangian", "tol", "small", "valid number"),
    ("value_iteration", "tol", "1e-6x", "valid number"),
])
def test_solver_settings_are_type_checked(solver, setting, value, match):
    """A setting of the wrong type raises SettingsError naming solver.settings.<name> when the config is
    loaded (so `ttr check` reports it too), before any solve."""
    with pytest.raises(SettingsError, match=match) as info:
        TTRProblem.from_config(_config(solver={"name": solver, "settings": {setting: value}}))
    assert info.value.field == f"solver.settings.{setting}"
    assert isinstance(info.value, SolverError) and isinstance(info.value, ConfigError)


def test_numeric_strings_in_settings_and_params_are_numbers():
    """tol: '1e-3' and model params written as arithmetic ('pi/4') are read as numbers."""
    problem = TTRProblem.from_config(_config(model={"name": "dubins", "params": {"max_turn_rate": "pi/4"}},
                                             solver={"name": "semi_lagrangian", "settings": {"tol": "1e-3"}}))
    assert problem.model.max_turn_rate == pytest.approx(np.pi / 4)
    assert problem.solve().metadata["solver"]["settings"]["tol"] == 1e-3


def test_arithmetic_reaches_the_numeric_parameters_of_expression_models():
    """The CasADi model (a classmethod, not a dataclass) reads control bounds and constants such as '-pi/4' as numbers,
    and leaves its expression strings alone ('2*pi' stays an expression of f)."""
    pytest.importorskip("casadi")
    problem = TTRProblem.from_config(_config(model={"name": "casadi", "params": {
        "states": ["x", "y", "h"], "controls": ["u"], "f": ["cos(u)", "2*pi*sin(u)/k", "0"], "constants": {"k": "2*pi"},
        "control_lower": ["-pi/4"], "control_upper": ["pi/4"]}}))
    lower, upper = problem.model.control_bounds
    assert lower.tolist() == pytest.approx([-np.pi / 4]) and upper.tolist() == pytest.approx([np.pi / 4])
    f = problem.model.f(np.zeros((1, 3)), np.array([[np.pi / 4]]))
    assert f.ravel() == pytest.approx([np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0])  # 2 pi sin(u) / (2 pi)


def test_a_goal_outside_the_grid_is_blamed_on_the_goal():
    """A goal with no grid point raises a ProblemError for field goal, giving the grid's extent."""
    problem = TTRProblem.from_config(_config(goal={"type": "ball", "center": [10, 10], "radius": 0.5, "dims": [0, 1]}))
    with pytest.raises(ProblemError, match=r"goal: .*contains no grid point of the grid from \[-2.0") as info:
        problem.solve()
    assert info.value.field == "goal"


def test_obstacles_covering_the_goal_are_blamed_on_the_obstacles():
    """Obstacles over every goal point raise a ProblemError for field obstacles, not 'no grid point'."""
    problem = TTRProblem.from_config(_config(obstacles=[{"type": "ball", "center": [0, 0], "radius": 1.0,
                                                         "dims": [0, 1]}]))
    with pytest.raises(ProblemError, match="obstacles cover every grid point of the goal") as info:
        problem.solve()
    assert info.value.field == "obstacles"


@pytest.mark.parametrize("section, value", [
    ("goal", {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 7]}),
    ("obstacles", [{"type": "box", "lower": [0, 0], "upper": [1, 1], "dims": [4, 5]}]),
])
def test_set_dims_beyond_the_grid_name_the_field(section, value):
    """dims beyond the grid's dimensions are refused when the problem is built, naming <section>.dims."""
    with pytest.raises(ConfigError, match=r"dims must lie in 0..2") as info:
        TTRProblem.from_config(_config(**{section: value}))
    assert info.value.field.endswith("dims") and info.value.field.startswith(section)


@pytest.mark.parametrize("params", [{"speed": float("nan")}, {"speed": float("inf")}, {"max_turn_rate": -float("inf")}])
def test_non_finite_model_parameters_are_refused(params):
    """NaN or infinite model parameters are refused naming model.params.<name>, before anything is solved or cached."""
    with pytest.raises(ConfigError, match="is not finite") as info:
        TTRProblem.from_config(_config(model={"name": "dubins", "params": params}))
    assert info.value.field == f"model.params.{next(iter(params))}"


@pytest.mark.parametrize("expression", ["sqrt(x) + u", "log(x) + u"])
def test_a_model_that_is_not_finite_on_the_grid_is_refused(expression):
    """A CasADi model whose f is NaN or infinite somewhere on the grid is refused naming the state."""
    pytest.importorskip("casadi")
    config = {"model": {"name": "casadi", "params": {"states": ["x"], "controls": ["u"], "f": [expression],
                                                     "control_lower": [-1], "control_upper": [1]}},
              "grid": {"lower": [-1], "upper": [1], "shape": [41]},
              "goal": {"type": "ball", "center": [0.5], "radius": 0.1}}
    with pytest.raises(ProblemError, match=r"model: .* is not finite at the state") as info:
        TTRProblem.from_config(config)
    assert info.value.field == "model"


def test_a_constant_that_is_not_finite_is_refused_where_the_model_is_parsed():
    """`1e999*u` is infinite whatever u: the core's evaluator refuses it naming the expression's field."""
    pytest.importorskip("casadi")
    config = {"model": {"name": "casadi", "params": {"states": ["x"], "controls": ["u"], "f": ["1e999*u"],
                                                     "control_lower": [-1], "control_upper": [1]}},
              "grid": {"lower": [-1], "upper": [1], "shape": [41]},
              "goal": {"type": "ball", "center": [0.5], "radius": 0.1}}
    with pytest.raises(ConfigError, match=r"f\[0\]: '1e999\*u' is not a finite real number") as info:
        TTRProblem.from_config(config)
    assert info.value.field.endswith("f[0]")


def test_nested_yaml_anchors_give_a_short_error_fast(tmp_path):
    """A small YAML whose anchors expand to a huge value gives a short message (the value is cut), quickly."""
    lines = ["a0: &a0 [1, 2, 3, 4, 5, 6, 7, 8, 9]"] + [f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}]"
                                                        for i in range(1, 9)]
    text = "\n".join(lines) + "\nmodel: {name: dubins}\ngrid: *a8\ngoal: *a8\n"
    path = tmp_path / "anchors.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert len(str(info.value)) < 5000


def test_cli_reports_each_bad_config_in_one_line_with_status_2(tmp_path, capsys):
    """`ttr solve` of a config with a bad setting exits 2 with a 'ttr: error:' message naming the field."""
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_config(solver={"name": "semi_lagrangian", "settings": {"max_sweeps": 2.5}})))
    assert main(["solve", str(path), "--cache-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ttr: error: solver.settings.max_sweeps") and "Traceback" not in err
    assert not list(tmp_path.glob("*.npz"))  # nothing half-written into the cache


def test_yaml_syntax_errors_name_the_file_and_line(tmp_path, capsys):
    """A YAML syntax error is one 'ttr: error:' message with the file's name and the line, status 2."""
    path = tmp_path / "broken.yaml"
    path.write_text("model: {name: dubins\ngrid: [1, 2\n")
    assert main(["solve", str(path), "--cache-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"ttr: error: config file {path} is not valid YAML")
    assert f'in "{path}", line 1' in err and "Traceback" not in err
