"""Tests of config validation, the problem cache and the CLI solve path."""

import numpy as np
import pytest

from ttr_core.artifact.cache import CacheCorruptedWarning, TTRCache
from ttr_core.cli.main import main
from ttr_core.config.schema import load_config
from ttr_core.errors import ConfigError, UnknownPluginError
from ttr_core.pipeline import TTRProblem

CONFIG = {
    "model": {"name": "dubins", "params": {"speed": 1.0}},
    "grid": {"lower": [-2, -2, 0], "upper": [2, 2, "2*pi"], "shape": [11, 11, 8], "periodic": [2]},
    "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
    "solver": {"name": "lax_friedrichs", "settings": {"tol": 1e-4}},
}


def with_field(path, value):
    import copy

    cfg = copy.deepcopy(CONFIG)
    node = cfg
    *parents, last = path
    for p in parents:
        node = node[p]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return cfg


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("grid", "shape"), "big", "grid.shape"),
        (("grid", "shape"), [11, 1, 8], "grid"),
        (("grid", "upper"), [2, -3, 6], "grid"),
        (("model",), KeyError, "model"),
        (("goal", "radius"), -1.0, "goal.ball.radius"),
        (("grid", "lower"), [-2, -2, "pie"], "grid.lower.2"),
        (("solver", "colour"), "red", "solver.colour"),
    ],
)
def test_bad_config_names_field_and_value(path, value, field):
    """Each malformed field raises one ConfigError naming the field path."""
    with pytest.raises(ConfigError) as info:
        load_config(with_field(path, value))
    assert info.value.field == field
    assert field in str(info.value)


def test_bad_grid_message_names_values():
    """A grid with one point says which dimension and how many points."""
    with pytest.raises(ConfigError, match=r"shape\[1\]=1"):
        load_config(with_field(("grid", "shape"), [11, 1, 8]))


def test_unknown_model_plugin():
    """An unknown model name raises UnknownPluginError with a suggestion."""
    with pytest.raises(UnknownPluginError, match="dubins"):
        TTRProblem.from_config(with_field(("model", "name"), "dubbins"))


def test_unknown_model_parameter():
    """An unknown model parameter is named with the valid ones."""
    with pytest.raises(ConfigError, match="model.params.wheelbase.*max_turn_rate"):
        TTRProblem.from_config(with_field(("model", "params"), {"wheelbase": 2}))


def test_wrong_parameter_type():
    """A parameter of the wrong type names the parameter."""
    with pytest.raises(ConfigError, match="speed"):
        TTRProblem.from_config(with_field(("model", "params"), {"speed": "fast"}))


def test_unknown_solver_setting():
    """An unknown solver setting names the valid settings, when the config is loaded."""
    with pytest.raises(ConfigError, match="'sweeps'.*max_sweeps"):
        TTRProblem.from_config(with_field(("solver", "settings"), {"sweeps": 3}))


def test_cache_round_trip(isolated_cache):
    """The second solve loads the stored artifact, equal to the first."""
    problem = TTRProblem.from_config(CONFIG)
    first, hit1 = problem.solve_cached()
    second, hit2 = problem.solve_cached()
    assert (hit1, hit2) == (False, True)
    np.testing.assert_array_equal(first.values, second.values)
    assert list(isolated_cache.glob("*.npz")) == [TTRCache().path(problem.key)]


def test_cache_key_changes_with_parameters():
    """A different model parameter gives a different key."""
    a = TTRProblem.from_config(CONFIG).key
    b = TTRProblem.from_config(with_field(("model", "params"), {"speed": 2.0})).key
    assert a != b


def test_corrupted_cache_entry_is_recomputed(isolated_cache):
    """A truncated cache file warns, is recomputed, and is replaced by a valid one."""
    problem = TTRProblem.from_config(CONFIG)
    good, _ = problem.solve_cached()
    path = TTRCache().path(problem.key)
    path.write_bytes(path.read_bytes()[:200])
    with pytest.warns(CacheCorruptedWarning):
        again, hit = problem.solve_cached()
    assert not hit
    np.testing.assert_array_equal(again.values, good.values)
    assert TTRCache().get(problem.key) is not None


def test_failed_solve_leaves_no_file(isolated_cache):
    """A solve that raises part way (here, from its progress callback after 3 sweeps) writes nothing into the cache."""
    problem = TTRProblem.from_config(CONFIG)  # a valid config: the failure comes from inside the solve
    sweeps = []

    def fail_after_three(*args, **kwargs):
        sweeps.append(args)
        if len(sweeps) == 3:
            raise RuntimeError("the solve was interrupted")

    with pytest.raises(RuntimeError, match="interrupted"):
        problem.solve_cached(progress=fail_after_three)
    assert len(sweeps) == 3  # the solve itself ran and was stopped mid-way
    assert not isolated_cache.exists() or not any(isolated_cache.iterdir())
    _, hit = problem.solve_cached()  # and the next call solves it from scratch
    assert not hit and len(list(isolated_cache.glob("*.npz"))) == 1


def test_cli_solve_then_load(tmp_path, capsys):
    """`ttr solve` solves once, then reports a cache load."""
    import yaml

    cfg = tmp_path / "car.yaml"
    cfg.write_text(yaml.safe_dump(CONFIG))
    assert main(["solve", str(cfg)]) == 0
    assert "solved in" in capsys.readouterr().out
    assert main(["solve", str(cfg)]) == 0
    assert "loaded from cache" in capsys.readouterr().out


def test_cli_reports_config_errors(tmp_path, capsys):
    """The CLI turns a config error into one message and exit code 2."""
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("model: {name: dubins}\ngrid: {lower: [0], upper: [1], shape: [1]}\ngoal: {type: ball, center: [0], radius: 1}\n")
    assert main(["solve", str(cfg)]) == 2
    assert "grid" in capsys.readouterr().err


def test_cli_plot_writes_png(tmp_path):
    """`ttr plot` writes a PNG file."""
    pytest.importorskip("matplotlib")
    import yaml

    cfg = tmp_path / "car.yaml"
    cfg.write_text(yaml.safe_dump(CONFIG))
    out = tmp_path / "slices.png"
    assert main(["plot", str(cfg), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_config_without_solver_gets_semi_lagrangian():
    """The default solver is semi_lagrangian, as docs/solvers.md says (not the slower lax_friedrichs)."""
    from ttr_core.pipeline import TTRProblem

    config = {"model": {"name": "dubins"}, "grid": {"lower": [-1, -1, "-pi"], "upper": [1, 1, "pi"],
              "shape": [11, 11, 8], "periodic": [2]}, "goal": {"type": "ball", "center": [0, 0], "radius": 0.3, "dims": [0, 1]}}
    assert TTRProblem.from_config(config).solver == "semi_lagrangian"
