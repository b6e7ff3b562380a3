"""The public API: each package's __all__ resolves, holds what plugin authors need, and docs/api.md lists it."""

import importlib
from pathlib import Path

import pytest

PACKAGES = ["ttr_core", "ttr_plugins", "ttr_tasks", "ttr_adapters", "ttr_experiments"]


@pytest.mark.parametrize("package", PACKAGES)
def test_every_public_name_resolves(package):
    """Every name in __all__ is an attribute of the package."""
    module = importlib.import_module(package)
    missing = [name for name in module.__all__ if getattr(module, name, None) is None]
    assert not missing


def test_core_exports_what_a_transform_author_needs_and_no_internals():
    """ttr_core exports Transition and TransitionBatch, but not the plugin manager or progress records."""
    import ttr_core

    assert {"Transition", "TransitionBatch", "RewardTransform", "load_ttr", "TTRArtifact"} <= set(ttr_core.__all__)
    assert not {"get_plugin_manager", "SolveProgress"} & set(ttr_core.__all__)


@pytest.mark.parametrize("package", PACKAGES)
def test_api_page_lists_every_public_name(package):
    """docs/api.md names every public name of every package, in that package's section."""
    text = (Path(__file__).parents[1] / "docs" / "api.md").read_text()
    section = text.split(f"## `{package}`")[1].split("\n## ")[0]
    module = importlib.import_module(package)
    assert [name for name in module.__all__ if f"`{name}`" not in section] == []
