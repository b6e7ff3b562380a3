"""Shared fixtures: an isolated cache directory and a fresh plugin manager per test; and the
no-silent-skip rule.

With ``TTR_NO_SKIPS=1`` (``make test`` and CI set it) a skipped test or module fails the
run: an install without an extra the suite needs must not pass untested. The one kind of
skip it allows is a test marked ``gpu`` on a machine without a CUDA device.
"""

from __future__ import annotations

import os

import pytest

from ttr_core.plugins.registry import Registry, clear_registry_cache, get_plugin_manager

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


_SKIPPED: list[str] = []


def _allowed(report) -> bool:
    return "gpu" in getattr(report, "keywords", {})


_GPU_SKIPPED: list[str] = []


def _record_skip(report) -> None:
    if report.skipped and not getattr(report, "wasxfail", None) and _allowed(report):
        _GPU_SKIPPED.append(report.nodeid)
    if report.skipped and not getattr(report, "wasxfail", None) and not _allowed(report):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        _SKIPPED.append(f"{report.nodeid}: {reason}")


def pytest_runtest_logreport(report):
    _record_skip(report)


def pytest_collectreport(report):
    _record_skip(report)


def pytest_sessionfinish(session, exitstatus):
    if os.environ.get("TTR_NO_SKIPS") == "1" and _SKIPPED and exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    if _GPU_SKIPPED:
        terminalreporter.line(f"note: {len(set(_GPU_SKIPPED))} GPU tests skipped, no CUDA device here (they run on a "
                              "GPU machine: pytest -m gpu tests/gpu)")
    if os.environ.get("TTR_NO_SKIPS") == "1" and _SKIPPED:
        terminalreporter.section("skipped tests fail this run (TTR_NO_SKIPS=1)", red=True)
        for line in _SKIPPED:
            terminalreporter.line(line)
        terminalreporter.line("Install every extra the suite needs (pip install -e \".[all]\", as `make test` does) "
                              "or unset TTR_NO_SKIPS to allow skips.")
