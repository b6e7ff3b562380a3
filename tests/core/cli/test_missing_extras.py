"""A missing optional package gives one message that names the extra to install, never a raw ImportError."""

import subprocess
import sys

import pytest

from ttr_core.extras import MissingDependencyError, install_hint, require

BLOCK = "import sys, importlib.util\nfor m in {mods!r}: sys.modules[m] = None\n" \
        "real = importlib.util.find_spec\n" \
        "importlib.util.find_spec = lambda n, *a, **k: None if n.split('.')[0] in {mods!r} else real(n, *a, **k)\n"


def _run(mods, code):
    return subprocess.run([sys.executable, "-c", BLOCK.format(mods=list(mods)) + code], capture_output=True, text=True,
                          timeout=120)


def test_require_names_the_extra():
    """require() of a missing package raises MissingDependencyError with the pip command of its extra."""
    sys.modules.pop("ttr_no_such_pkg", None)
    with pytest.raises(MissingDependencyError, match=r"'ttr_no_such_pkg' \(for a test\) is not installed"):
        require("ttr_no_such_pkg", "a test")
    assert install_hint("matplotlib.pyplot") == 'pip install "ttr-shaping[plot]"'
    assert install_hint("pybullet") == 'pip install "ttr-shaping[pybullet]"'


def test_headless_pyplot_is_on_agg_and_names_the_extra_without_matplotlib():
    """The experiment's figures draw on matplotlib's file-only backend; without matplotlib, one message names
    the extra (what an experiment's ``plot`` then prints), not a raw ImportError."""
    done = _run([], "from ttr_core.extras import headless_pyplot\nplt = headless_pyplot('a test')\n"
                    "import matplotlib\nprint(plt.__name__, matplotlib.get_backend().lower())")
    assert done.stdout.split() == ["matplotlib.pyplot", "agg"], done.stderr
    done = _run(["matplotlib"], "from ttr_core.extras import headless_pyplot\ntry:\n    headless_pyplot('the figures')\n"
                                "except ImportError as exc:\n    print(type(exc).__name__, exc)\n")
    assert done.stdout.startswith("MissingDependencyError the optional package 'matplotlib' (for the figures) is not "
                                  'installed: pip install "ttr-shaping[plot]"'), done.stderr


@pytest.mark.parametrize("mods, args, message", [
    (["casadi"], ["solve", "examples/casadi_dubins.yaml"], 'model \'casadi\' needs an optional dependency that is not '
                                                           'installed: pip install "ttr-shaping[casadi]"'),
    (["matplotlib"], ["plot", "examples/point_ttr.yaml", "-o", "{tmp}/p.png"], 'pip install "ttr-shaping[plot]"'),
])
def test_cli_commands_name_the_missing_extra(tmp_path, mods, args, message):
    """Without casadi or matplotlib the CLI exits 2 with one line naming the extra."""
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    done = _run(mods, f"from ttr_core.cli.main import main\nsys.exit(main({args!r} + ['--cache-dir', {str(tmp_path)!r}]))")
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr


def test_plugins_lists_unavailable_builtins_with_their_extra():
    """`ttr plugins` without casadi and torch lists casadi and value_iteration as unavailable, with the extras."""
    done = _run(["casadi", "torch"], "from ttr_core.cli.main import main\nsys.exit(main(['plugins']))")
    assert done.returncode == 0, done.stderr
    assert 'casadi               unavailable: pip install "ttr-shaping[casadi]"' in done.stdout
    assert 'value_iteration      unavailable: pip install "ttr-shaping[torch]"' in done.stdout


def test_a_pybullet_task_without_pybullet_names_the_extra():
    """TTRCar-v0 without pybullet raises MissingDependencyError naming ttr-shaping[pybullet]."""
    done = _run(["pybullet"], "import gymnasium as gym, ttr_tasks\n"
                              "from ttr_core.extras import MissingDependencyError\n"
                              "try:\n    gym.make('ttr_tasks:TTRCar-v0').reset()\n"
                              "except MissingDependencyError as exc:\n    print('OK', exc)\n")
    assert 'OK the optional package \'pybullet\'' in done.stdout and 'ttr-shaping[pybullet]' in done.stdout, done.stderr


def test_a_core_only_install_without_gymnasium_solves_and_lists_the_tasks(tmp_path):
    """The tasks plugin loads without gymnasium (its records name the envs by path): `ttr plugins` lists
    the tasks and `ttr solve` works."""
    done = _run(["gymnasium"], "from ttr_core.cli.main import main\nsys.exit(main(['plugins']))")
    assert done.returncode == 0, done.stderr
    assert "TTRCar-v0            ttr_tasks.car:TTRCarEnv" in done.stdout
    done = _run(["gymnasium"], "from ttr_core.cli.main import main\n"
                               f"sys.exit(main(['solve', 'examples/point_ttr.yaml', '--cache-dir', {str(tmp_path)!r}]))")
    assert done.returncode == 0, done.stderr
