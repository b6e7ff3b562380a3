"""Tests of plugin discovery through the ``ttr`` entry-point group."""


import pytest

from ttr_core import hookspecs
from ttr_core.cli import main
from ttr_core.errors import DuplicatePluginError, PluginLoadError, UnknownPluginError
from ttr_core.registry import Registry, clear_registry_cache, get_plugin_manager

PLUGIN_SOURCE = '''
from dataclasses import dataclass
from typing import ClassVar
import numpy as np
from ttr_core import ControlAffineDynamics, hookimpl


@dataclass(frozen=True)
class Glider(ControlAffineDynamics):
    speed: float = 2.0
    state_names: ClassVar[tuple] = ("x",)
    control_names: ClassVar[tuple] = ("u",)

    @property
    def control_bounds(self):
        return np.array([-1.0]), np.array([1.0])

    def drift(self, states):
        return np.zeros_like(states)

    def control_jacobian(self, states):
        return np.full((states.shape[0], 1, 1), self.speed)


@hookimpl
def ttr_register_models():
    return {MODEL_NAME: Glider}
'''


def make_distribution(root, module, body, model_name="glider", dist="ttr-demo-plugin"):
    """Write a module and a dist-info with a ``ttr`` entry point under ``root``."""
    (root / f"{module}.py").write_text(body.replace("MODEL_NAME", repr(model_name)))
    info = root / f"{dist.replace('-', '_')}-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[{hookspecs.ENTRY_POINT_GROUP}]\n{module} = {module}\n")


@pytest.fixture
def demo_plugin(tmp_path, monkeypatch):
    site = tmp_path / "site"
    site.mkdir()
    make_distribution(site, "ttr_demo_plugin", PLUGIN_SOURCE)
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("TTR_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    clear_registry_cache()
    return site


def test_builtins_are_registered(registry):
    """The built-in Dubins model and LF solver are found by name."""
    assert registry.model("dubins").__name__ == "DubinsCar"
    assert registry.solver("lax_friedrichs").name == "lax_friedrichs"


def test_entry_point_plugin_is_discovered(demo_plugin):
    """A distribution in the ttr group is loaded and attributed to its distribution."""
    registry = Registry(get_plugin_manager())
    entry = registry.entries["model"]["glider"]
    assert entry.cls.__name__ == "Glider"
    assert entry.distribution == "ttr-demo-plugin 0.1"


def test_cli_lists_external_plugin(demo_plugin, capsys):
    """`ttr plugins` lists the external model with its distribution, and the built-ins."""
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    assert "glider" in out and "ttr-demo-plugin 0.1" in out
    assert "dubins" in out and "lax_friedrichs" in out


def test_autoload_can_be_disabled(demo_plugin, monkeypatch):
    """TTR_DISABLE_PLUGIN_AUTOLOAD skips entry-point plugins but keeps the built-ins."""
    monkeypatch.setenv("TTR_DISABLE_PLUGIN_AUTOLOAD", "1")
    registry = Registry(get_plugin_manager())
    assert "glider" not in registry.entries["model"]
    assert "dubins" in registry.entries["model"]


def test_broken_plugin_names_itself(tmp_path, monkeypatch):
    """A plugin that fails to import raises PluginLoadError naming the plugin."""
    site = tmp_path / "site"
    site.mkdir()
    make_distribution(site, "ttr_broken_plugin", "import does_not_exist_anywhere\n", dist="ttr-broken")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("TTR_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    with pytest.raises(PluginLoadError, match="'ttr_broken_plugin' from ttr-broken 0.1") as info:
        get_plugin_manager()
    assert info.value.plugin == "ttr_broken_plugin"


def test_duplicate_names_name_both_plugins(tmp_path, monkeypatch):
    """Two plugins registering the same model name raise, naming both."""
    site = tmp_path / "site"
    site.mkdir()
    make_distribution(site, "ttr_dupe_plugin", PLUGIN_SOURCE, model_name="dubins", dist="ttr-dupe")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("TTR_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    with pytest.raises(DuplicatePluginError, match="ttr_dupe_plugin.*ttr_plugins.models|ttr_plugins.models.*ttr_dupe_plugin"):
        Registry(get_plugin_manager())


def test_unknown_name_suggests_closest(registry):
    """An unknown name lists the available ones and suggests the closest."""
    with pytest.raises(UnknownPluginError, match="Did you mean 'dubins'.*Available model"):
        registry.model("dubin")


def test_misspelled_hook_is_rejected():
    """check_pending rejects a plugin whose hook name is misspelled."""
    import pluggy

    class Typo:
        @hookspecs.hookimpl
        def ttr_register_modles(self):
            return {}

    pm = get_plugin_manager(autoload=False)
    pm.register(Typo())
    with pytest.raises(pluggy.PluginValidationError):
        pm.check_pending()


def test_every_hook_is_documented():
    """Each hookspec has a docstring with a :returns: section."""
    for name in hookspecs.HOOK_KINDS:
        doc = getattr(hookspecs, name).__doc__
        assert doc and ":returns:" in doc, name
