"""Shared fixtures: an isolated cache directory and a fresh plugin manager per test."""

from __future__ import annotations

import pytest

from ttr_core.registry import Registry, clear_registry_cache, get_plugin_manager

SEED = 42


@pytest.fixture(autouse=True)
def isolated_cache(tmp_path, monkeypatch):
    """Every test gets its own TTR cache folder."""
    monkeypatch.setenv("TTR_CACHE_DIR", str(tmp_path / "cache"))
    yield tmp_path / "cache"
    clear_registry_cache()


@pytest.fixture
def registry() -> Registry:
    """A registry built from a fresh plugin manager."""
    return Registry(get_plugin_manager())
