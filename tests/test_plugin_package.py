"""The example third-party plugin package installs and solves through the CLI."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "examples" / "plugin_package"


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """Build the example's wheel and install it into a private target directory."""
    pytest.importorskip("torch")
    tmp = tmp_path_factory.mktemp("plugin")
    wheels, target = tmp / "wheels", tmp / "site"
    build = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(wheels), str(PACKAGE)]
    subprocess.run(build, check=True, capture_output=True, text=True)
    (wheel,) = wheels.glob("ttr_unicycle-*.whl")
    install = [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)]
    subprocess.run(install, check=True, capture_output=True, text=True)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(target), str(ROOT)]), TTR_CACHE_DIR=str(tmp / "cache"))
    env.pop("TTR_DISABLE_PLUGIN_AUTOLOAD", None)
    return env, tmp


def ttr(env, *args):
    return subprocess.run([sys.executable, "-m", "ttr_core.cli", *args], env=env, capture_output=True, text=True)


def test_installed_plugin_is_listed_with_its_distribution(installed):
    """After pip install, `ttr plugins` lists the unicycle model and names the ttr-unicycle distribution."""
    env, _ = installed
    out = ttr(env, "plugins")
    assert out.returncode == 0, out.stderr
    line = next(row for row in out.stdout.splitlines() if "unicycle" in row)
    assert "ttr_unicycle.Unicycle" in line and "ttr-unicycle" in line


def test_installed_plugin_solves_through_the_cli(installed):
    """`ttr solve` with the plugin's config solves, caches, and the artifact records the plugin's model."""
    env, tmp = installed
    out = ttr(env, "solve", str(PACKAGE / "unicycle.yaml"), "--output", str(tmp / "unicycle.npz"))
    assert out.returncode == 0, out.stderr
    from ttr_core.artifact.load import load_ttr

    phi = load_ttr(tmp / "unicycle.npz")
    assert phi.metadata["model"]["class"] == "ttr_unicycle.Unicycle"
    assert phi.grid.shape == (21, 21, 12, 6)
    import numpy as np

    near, far = phi(np.array([[1.0, 0.0, np.pi, 1.0], [2.5, 0.0, 0.0, 0.0]]))
    assert 0 < near < far < 50
    again = ttr(env, "solve", str(PACKAGE / "unicycle.yaml"))
    assert again.returncode == 0, again.stderr
    first_line = again.stdout.splitlines()[0]
    assert first_line.startswith("loaded from cache in ") and first_line.endswith(".npz")  # not "solved in"


def test_without_the_plugin_the_name_is_unknown():
    """Without the package installed, the config's model name fails with the unknown-plugin error."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = ttr(env, "solve", str(PACKAGE / "unicycle.yaml"))
    assert out.returncode != 0
    assert "unicycle" in out.stderr and "model" in out.stderr
    assert "Traceback" not in out.stderr
