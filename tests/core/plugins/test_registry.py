"""Tests of plugin discovery through the ``ttr`` entry-point group."""


import zlib

import pytest

from ttr_core.cli.main import main
from ttr_core.errors import DuplicatePluginError, PluginLoadError, PluginWarning, UnknownPluginError
from ttr_core.plugins import hookspecs
from ttr_core.plugins.registry import Registry, clear_registry_cache, get_plugin_manager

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


@pytest.fixture
def site(tmp_path, monkeypatch):
    """A site folder on sys.path for hand-made distributions, with autoload on and a fresh registry."""
    root = tmp_path / "site"
    root.mkdir()
    monkeypatch.syspath_prepend(str(root))
    monkeypatch.delenv("TTR_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    monkeypatch.delenv("TTR_STRICT_PLUGINS", raising=False)
    clear_registry_cache()
    yield root
    clear_registry_cache()


def test_broken_plugin_is_skipped_with_a_warning_naming_it(site):
    """A plugin that fails to import is skipped with one PluginWarning naming it; the built-ins still load."""
    make_distribution(site, "ttr_broken_plugin", "import does_not_exist_anywhere\n", dist="ttr-broken")
    with pytest.warns(PluginWarning, match="'ttr_broken_plugin' from ttr-broken 0.1.*does_not_exist_anywhere"):
        registry = Registry(get_plugin_manager())
    assert registry.model("dubins").__name__ == "DubinsCar"


def test_strict_mode_makes_a_broken_plugin_an_error(site, monkeypatch):
    """With TTR_STRICT_PLUGINS=1 the import failure raises PluginLoadError naming the plugin."""
    make_distribution(site, "ttr_broken_plugin", "import does_not_exist_anywhere\n", dist="ttr-broken")
    monkeypatch.setenv("TTR_STRICT_PLUGINS", "1")
    with pytest.raises(PluginLoadError, match="'ttr_broken_plugin' from ttr-broken 0.1") as info:
        get_plugin_manager()
    assert info.value.plugin == "ttr_broken_plugin"


def test_duplicate_name_skips_the_third_party_plugin_naming_both(site, monkeypatch):
    """A plugin that re-registers 'dubins' is skipped with a warning naming both; strict mode raises."""
    make_distribution(site, "ttr_dupe_plugin", PLUGIN_SOURCE, model_name="dubins", dist="ttr-dupe")
    with pytest.warns(PluginWarning, match="ttr_plugins.models.*ttr_dupe_plugin"):
        registry = Registry(get_plugin_manager())
    assert registry.entries["model"]["dubins"].plugin == "ttr_plugins.models"
    monkeypatch.setenv("TTR_STRICT_PLUGINS", "1")
    with pytest.raises(DuplicatePluginError, match="ttr_plugins.models.*ttr_dupe_plugin"):
        Registry(get_plugin_manager())


@pytest.mark.parametrize(("body", "message"), [
    ("def ttr_register_models():\n    return {'weird_int': 42}\n", "'weird_int' -> 42 is not a Dynamics subclass"),
    ("def ttr_register_models():\n    return [1]\n", "must return a dict"),
    ("def ttr_register_models():\n    raise KeyError('boom')\n", "a hook raised KeyError"),
    ("def ttr_register_transforms():\n    return {'t': int}\n", "not a subclass of ttr_core.runtime.transform.RewardTransform"),
    ("from ttr_core.problem.dynamics import Dynamics\ndef ttr_register_models():\n    return {'abstract': Dynamics}\n",
     "is abstract"),
    ("def ttr_register_modles():\n    return {}\n", "unknown hook 'ttr_register_modles'"),
])
def test_invalid_hook_results_are_skipped_naming_the_plugin(site, monkeypatch, body, message):
    """A hook result that is not {name: class of the right base}, a raising hook and a misspelt hook name
    are each reported naming the plugin, at registration; the rest of the registry works."""
    module = f"ttr_odd_plugin_{zlib.crc32(body.encode())}"  # a fresh module name: sys.modules keeps the last one
    make_distribution(site, module, "from ttr_core import hookimpl\n" + body.replace("def ", "@hookimpl\ndef "),
                      dist="ttr-odd")
    with pytest.warns(PluginWarning, match=module) as record:
        registry = Registry(get_plugin_manager())
    plugin_warnings = [str(w.message) for w in record if issubclass(w.category, PluginWarning)]
    assert len(plugin_warnings) == 1 and message in plugin_warnings[0]  # other warnings (GC of files) may interleave
    assert registry.model("dubins") and registry.solver("semi_lagrangian")
    assert main(["plugins"]) == 0
    monkeypatch.setenv("TTR_STRICT_PLUGINS", "1")
    with pytest.raises(PluginLoadError, match=module):
        Registry(get_plugin_manager())


def test_distributions_come_from_pluggy(demo_plugin):
    """The registry reads each plugin's distribution from pluggy's record, built-ins as ttr-shaping."""
    pm = get_plugin_manager()
    assert [pm.get_name(p) for p, _ in pm.list_plugin_distributions()] == ["ttr_demo_plugin"]
    registry = Registry(pm)
    assert registry.entries["model"]["dubins"].distribution.startswith("ttr-shaping ")
    assert registry.entries["model"]["glider"].distribution == "ttr-demo-plugin 0.1"


def test_adapters_extend_the_config_schema(registry):
    """ttr_adapters hands its env-wrapping schema to the core through the ttr_config_schema hook."""
    from ttr_adapters.config import EnvTTRConfig

    assert registry.config_schema() is EnvTTRConfig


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
