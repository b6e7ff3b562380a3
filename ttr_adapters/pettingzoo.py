"""PettingZoo adapters: the TTR reward for every agent of a ParallelEnv or an AEC env.

* :class:`TTRRewardParallel`: a ``ParallelEnv`` wrapper that replaces (or shapes) each
  agent's reward with the TTR reward of its own config section; the state, the events and
  the transform are read as the gymnasium wrapper reads them, per agent.
* :func:`ttr_aec`: the same for the AEC API, as ``parallel_to_aec`` of the parallel wrapper
  (an AEC env is first turned parallel with ``aec_to_parallel``), so ``rewards`` and
  ``_cumulative_rewards`` follow PettingZoo's own bookkeeping.

**Config.** One section for all agents (an ordinary TTR env config, the ``env`` section
ignored), or per-agent sections::

    common: {model: ..., grid: ..., state: {source: info, key: state}, transform: {name: progress}}
    agents:
      car_0: {goal: {type: ball, center: [4, 4], radius: 0.4, dims: [0, 1]}}
      car_1: {goal: {type: ball, center: [-4, 4], radius: 0.4, dims: [0, 1]}}

Each agent's section is ``common`` deep-merged with its own entry; agents with equal
sections share one TTR. An agent of the env without a section is an error.

``infos[agent]`` gains ``ttr``, ``reward_original``, ``ttr/<part>`` and, when the agent's
episode ends, ``ttr_episode`` (the sums of its episode).

Example:
    >>> from ttr_tasks.multi_car import MultiCarEnv
    >>> env = TTRRewardParallel(MultiCarEnv(num_cars=2), "examples/multi_car_ttr.yaml")
    >>> obs, infos = env.reset(seed=0)
    >>> _, rewards, *_, infos = env.step({a: np.array([1.0, 0.0], np.float32) for a in env.agents})
    >>> sorted(rewards), bool(rewards["car_0"] > 0)   # both drove nearer their goals
    (['car_0', 'car_1'], True)
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import yaml
from pettingzoo.utils.conversions import aec_to_parallel, parallel_to_aec
from pettingzoo.utils.env import AECEnv, ParallelEnv
from pettingzoo.utils.wrappers import BaseParallelWrapper

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.episodes import EPISODE_KEY, EpisodeSums
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import StateExtractor
from ttr_core.config.agents import agent_configs
from ttr_core.config.schema import read_yaml
from ttr_core.errors import ConfigError

__all__ = ["TTRRewardParallel", "agent_sections", "ttr_aec"]


def agent_sections(config: str | os.PathLike | dict, agents: list[str]) -> dict[str, dict]:
    """The config section of each agent: ``common`` merged with ``agents[<name>]``, or the one shared config.

    Raises:
        ConfigError: ``agents`` names an agent the env does not have, or misses one it has.
    """
    if not isinstance(config, dict):
        config = read_yaml(config)
    if "agents" not in config:
        return {agent: dict(config) for agent in agents}
    sections = agent_configs(config)
    unknown, missing = sorted(set(sections) - set(agents)), sorted(set(agents) - set(sections))
    if unknown or missing:
        raise ConfigError(f"agents: the env's agents are {agents}; the config names unknown agents {unknown} and "
                          f"lacks {missing}. Give a section per agent, or drop 'agents' to share one config",
                          field="agents", value=sorted(sections))
    return {agent: sections[agent] for agent in agents}


class _AgentReward:
    """The TTR reward of one agent: its reward function, state extractor, event detectors and episode state."""

    def __init__(self, reward_fn: TTRRewardFunction, name: str) -> None:
        self.fn, self.name = reward_fn, name
        config, problem = reward_fn.config, reward_fn.problem
        if config.state.source not in ("obs", "info", "callable", "expression"):
            raise ConfigError(f"agents.{name}.state.source={config.state.source!r} cannot be read per agent; use "
                              "'obs', 'info', 'callable' or 'expression'", field=f"agents.{name}.state.source",
                              value=config.state.source)  # fmt: skip
        self.extract = StateExtractor(config.state, problem.model.state_dim, config.goal_conditioned)
        self.goal = EventDetector(config.goal_detection, reward_fn.goal_set, problem.grid, "goal_detection",
                                  config.strict)
        self.collision = EventDetector(config.collision_detection, problem.obstacles, problem.grid,
                                       "collision_detection", config.strict)
        self.read_state = self.extract.reader()  # a copy: prev_state never aliases the env's buffers
        self.prev_state: np.ndarray | None = None
        self.prev_ttr = 0.0
        self.sums = EpisodeSums()

    def start(self, env: Any, obs: Any, info: dict) -> None:
        self.prev_state = self.read_state(env, obs, info)
        self.prev_ttr = float(self.fn.ttr.evaluate(self.prev_state[None])[0][0])
        self.fn.start_watch.check(self.prev_state[None], [self.prev_ttr])
        self.sums.reset()

    def step(self, env: Any, obs: Any, reward: float, terminated: bool, info: dict) -> float:
        state = self.read_state(env, obs, info)
        collided = self.collision.one(env, obs, info, state, terminated)
        goal = self.goal.one(env, obs, info, state, terminated, collided)
        out = self.fn(state[None], env_reward=np.array([reward], dtype=float), terminated=np.array([terminated]),
                      reached_goal=np.array([goal]), collided=np.array([collided]), prev_states=self.prev_state[None],
                      prev_ttr=np.array([self.prev_ttr]), valid_prev=np.ones(1, dtype=bool))  # fmt: skip
        shaped = float(out.reward[0])
        parts = {name: float(value[0]) for name, value in out.parts.items()}
        info["ttr"], info["reward_original"] = parts["ttr"], float(reward)
        for name, value in parts.items():
            info[f"ttr/{name}"] = value
        self.sums.add(shaped, float(reward), parts)
        self.prev_state, self.prev_ttr = state, parts["ttr"]
        return shaped

    def end(self, info: dict) -> None:
        info[EPISODE_KEY] = self.sums.pop()
        self.goal.episode_ended()
        self.collision.episode_ended()


class TTRRewardParallel(BaseParallelWrapper):
    """Replace each agent's reward of a PettingZoo ``ParallelEnv`` with its TTR reward.

    Args:
        env: the ParallelEnv.
        config: YAML path or dict: one config for all agents, or ``common`` + ``agents``
            sections (module docstring).
        ttr: a TTR artifact, ``.npz`` path or cache key for every agent instead of solving.

    Attributes:
        rewards_fn: each agent's :class:`~ttr_adapters.batch.TTRRewardFunction`.
    """

    def __init__(self, env: ParallelEnv, config: str | os.PathLike | dict, *, ttr: Any = None) -> None:
        super().__init__(env)
        sections = agent_sections(config, list(env.possible_agents))
        shared: dict[str, TTRRewardFunction] = {}
        self.rewards_fn: dict[str, TTRRewardFunction] = {}
        for agent, section in sections.items():
            key = yaml.safe_dump(section, sort_keys=True)
            if key not in shared:
                shared[key] = TTRRewardFunction(section, ttr=ttr)
            self.rewards_fn[agent] = shared[key]
        self._agents = {agent: _AgentReward(fn, agent) for agent, fn in self.rewards_fn.items()}

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, infos = self.env.reset(seed=seed, options=options)
        for agent in obs:
            self._agents[agent].start(self.env, obs[agent], infos.get(agent, {}))
        return obs, infos

    def step(self, actions: dict) -> tuple[dict, dict, dict, dict, dict]:
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        shaped = {}
        for agent, reward in rewards.items():
            info = infos.setdefault(agent, {})
            shaped[agent] = self._agents[agent].step(self.env, obs[agent], float(reward),
                                                     bool(terminations.get(agent, False)), info)
            if terminations.get(agent, False) or truncations.get(agent, False):
                self._agents[agent].end(info)
        return obs, shaped, terminations, truncations, infos


def ttr_aec(env: AECEnv | ParallelEnv, config: str | os.PathLike | dict, *, ttr: Any = None) -> AECEnv:
    """The TTR reward on the AEC API: ``parallel_to_aec(TTRRewardParallel(env, config))``.

    An AEC ``env`` is turned parallel first (``aec_to_parallel``; it must be parallelizable).
    """
    parallel = aec_to_parallel(env) if isinstance(env, AECEnv) else env
    return parallel_to_aec(TTRRewardParallel(parallel, config, ttr=ttr))
