"""Plugins outside the registry hooks are isolated like the hooks (issue 30, class 12): a plugin's CLI
command, config schema or import that fails never breaks another command, and strict mode is one line."""

import os
import subprocess
import sys

import pytest

from tests.core.plugins.test_registry import make_distribution

HOOK = "from ttr_core import hookimpl\n"

PLUGINS = {
    "exit at import": "import sys\nsys.exit(3)\n",
    "raising CLI hook": HOOK + "@hookimpl\ndef ttr_add_cli_commands(subparsers):\n    raise RuntimeError('boom')\n",
    "CLI hook taking 'solve'": HOOK + ("@hookimpl\ndef ttr_add_cli_commands(subparsers):\n"
                                       "    subparsers.add_parser('extra_ok')\n    subparsers.add_parser('solve')\n"),
    "factory without __qualname__": HOOK + ("import functools\nfrom ttr_plugins.models.dubins import DubinsCar\n"
                                            "@hookimpl\ndef ttr_register_models():\n"
                                            "    return {'fast_car': functools.partial(DubinsCar, speed=2.0)}\n"),
    "schema with extra='allow'": HOOK + ("from pydantic import ConfigDict\nfrom ttr_core.config.schema import TTRConfig\n"
                                         "class Loose(TTRConfig):\n    model_config = ConfigDict(extra='allow')\n"
                                         "@hookimpl\ndef ttr_config_schema():\n    return Loose\n"),
    "schema validator raising": HOOK + ("from pydantic import model_validator\nfrom ttr_core.config.schema import TTRConfig\n"
                                        "class Picky(TTRConfig):\n    @model_validator(mode='after')\n"
                                        "    def _boom(self):\n        raise RuntimeError('validator boom')\n"
                                        "@hookimpl\ndef ttr_config_schema():\n    return Picky\n"),
}


def ttr(site, *args, strict=False):
    env = {k: v for k, v in os.environ.items() if k not in ("TTR_DISABLE_PLUGIN_AUTOLOAD", "TTR_STRICT_PLUGINS")}
    env["PYTHONPATH"] = os.pathsep.join([str(site), os.getcwd()])
    if strict:
        env["TTR_STRICT_PLUGINS"] = "1"
    return subprocess.run([sys.executable, "-m", "ttr_core.cli", *args], capture_output=True, text=True, env=env,
                          timeout=120)


@pytest.fixture
def config(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("model: {name: isotropic, params: {dim: 2}}\ngrid: {lower: [-1, -1], upper: [1, 1], "
                    "shape: [11, 11]}\ngoal: {type: ball, center: [0, 0], radius: 0.25}\n")
    return path


def install(site, names):
    """The named probe plugins as distributions in ``site``; returns their module names."""
    modules = {}
    for name in names:
        module = "ttr_probe_" + "".join(c if c.isalnum() else "_" for c in name)
        make_distribution(site, module, PLUGINS[name], dist=f"ttr-probe-{len(modules)}")
        modules[name] = module
    return modules


def test_broken_plugins_leave_every_command_working(tmp_path, config):
    """With five broken or odd plugins installed at once, `ttr --version`, `ttr plugins` and `ttr check`
    work; each skipped plugin is named in a warning, nothing a failed CLI hook added stays, the factory
    without __qualname__ is listed, and an unknown config key is still refused (the loose schema is skipped)."""
    site = tmp_path / "site"
    site.mkdir()
    modules = install(site, [n for n in PLUGINS if n != "schema validator raising"])
    version = ttr(site, "--version")
    assert version.returncode == 0 and version.stdout.startswith("ttr-shaping"), version.stderr[-600:]
    plugins = ttr(site, "plugins")
    assert plugins.returncode == 0 and "Traceback" not in plugins.stderr, plugins.stderr[-600:]
    assert "fast_car" in plugins.stdout
    for name in ("exit at import", "raising CLI hook", "CLI hook taking 'solve'", "schema with extra='allow'"):
        assert modules[name] in plugins.stderr, name
    check = ttr(site, "check", str(config))
    assert check.returncode == 0, check.stderr[-600:]
    typo = tmp_path / "typo.yaml"
    typo.write_text(config.read_text() + "colour: red\n")
    refused = ttr(site, "check", str(typo))
    assert refused.returncode == 2 and "colour" in refused.stderr
    assert "extra_ok" not in ttr(site, "--help").stdout  # nothing half-added stays


def test_a_schema_validator_that_raises_is_one_line(tmp_path, config):
    """A plugin schema whose validator raises RuntimeError: `ttr check` exits 2 with one line naming it."""
    site = tmp_path / "site"
    site.mkdir()
    install(site, ["schema validator raising"])
    check = ttr(site, "check", str(config))
    assert check.returncode == 2 and "Traceback" not in check.stderr
    assert "the config validator ttr_probe_schema_validator_raising.Picky._boom raised RuntimeError: validator boom" \
        in check.stderr


def test_strict_mode_is_one_line_not_a_traceback(tmp_path):
    """TTR_STRICT_PLUGINS=1 with a broken plugin: exit 2 and one `ttr: error:` line naming it (was exit 1)."""
    site = tmp_path / "site"
    site.mkdir()
    make_distribution(site, "ttr_probe_strict", "import does_not_exist_anywhere\n", dist="ttr-probe")
    run = ttr(site, "plugins", strict=True)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.strip().startswith("ttr: error:") and "ttr_probe_strict" in run.stderr
