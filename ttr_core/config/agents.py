"""Per-agent configs: a ``common`` section merged into each of ``agents``' sections.

A multi-agent config (PettingZoo, :mod:`ttr_adapters.pettingzoo`) gives what the agents
share once and each agent's differences beside it::

    common: {model: ..., grid: ..., state: ...}
    agents:
      car_0: {goal: {type: ball, center: [3, 3], radius: 0.4, dims: [0, 1]}}
      car_1: {goal: {type: ball, center: [-3, 3], radius: 0.4, dims: [0, 1]}}

:func:`agent_configs` returns each agent's whole config (``common`` deep-merged with its
section: nested mappings key by key, lists replaced). ``ttr check`` and ``ttr solve`` use it to
report every agent's TTR; the PettingZoo wrapper to build each agent's reward.

Example:
    >>> agent_configs({"common": {"grid": {"shape": [5, 5]}, "goal": 1}, "agents": {"a": {"goal": 2}}})
    {'a': {'grid': {'shape': [5, 5]}, 'goal': 2}}
"""

from __future__ import annotations

import copy
from typing import Any

from ttr_core.errors import ConfigError


def merge(base: dict, override: dict) -> dict:
    """``base`` with ``override`` merged in, nested dicts key by key (lists replaced); neither is changed."""
    merged = copy.deepcopy(base)
    for key, value in override.items():
        merged[key] = merge(merged[key], value) if isinstance(value, dict) and isinstance(merged.get(key), dict) \
            else copy.deepcopy(value)
    return merged


def is_per_agent(config: Any) -> bool:
    """True for a config in the ``common`` / ``agents`` form."""
    return isinstance(config, dict) and "agents" in config


def agent_configs(config: dict) -> dict[str, dict]:
    """Each agent's config, ``{name: common merged with agents[name]}``, in the config's order.

    Raises:
        ConfigError: ``agents`` is not a mapping of names to sections, or ``common`` is not a mapping.
    """
    per_agent = config.get("agents") or {}
    if not isinstance(per_agent, dict) or not all(isinstance(v, (dict, type(None))) for v in per_agent.values()):
        raise ConfigError("agents must map each agent's name to its config section", field="agents",
                          value=type(per_agent).__name__)
    common = config.get("common") or {}
    if not isinstance(common, dict):
        raise ConfigError("common must be a mapping: the sections every agent shares", field="common",
                          value=type(common).__name__)
    return {str(name): merge(common, section or {}) for name, section in per_agent.items()}
