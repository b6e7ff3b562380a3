"""``compute_reward`` for hindsight relabelling: the TTR reward of any achieved and desired goals.

Hindsight experience replay (SB3's ``HerReplayBuffer``) stores transitions of a ``GoalEnv``
and later gives them other goals, asking the env for the new reward through
``env.compute_reward(achieved_goal, desired_goal, info)``, vectorized over a batch. A wrapped
goal-conditioned env answers with the TTR reward (:class:`GoalRelabeller`), not the
env's own sparse one:

* **the state** after the step is read from ``achieved_goal`` by
  ``goal_conditioned.achieved_state`` (expressions over ``achieved_goal``; by default the
  achieved goal itself, when it has the model's state dimension), then put in the relabelled
  goal's frame, or given the goal's columns (``per_goal``), as the wrapper does;
* **the goal flag** is the TTR's goal set at the relabelled goal (the env's ``info`` flag
  was for the old goal); a collision comes from ``info`` where the config reads it there
  (and ``info`` was stored), or from the TTR's obstacles;
* **the env's reward** is the inner env's own ``compute_reward`` for the new goal (0 where
  it has none);
* **the previous state**, for the transforms that use it (``progress``, ``potential``): the
  wrapper writes the step's previous achieved goal into ``info["ttr/prev_achieved_goal"]``,
  so with ``HerReplayBuffer(copy_info_dict=True)`` the relabelled step gets its progress
  towards the new goal. Without the stored info there is no previous state: the step earns
  the goal and collision terms only (no shaping), and a warning says so once.

``tests/adapters/test_relabel.py`` checks that the relabelled reward of a stored step, at its
own goal, is the reward the wrapper gave it, and trains SAC with ``HerReplayBuffer`` on
gymnasium-robotics' PointMaze with it.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from ttr_adapters.config import StateSpec
from ttr_adapters.extract import StateExtractor
from ttr_core.errors import ConfigError

PREV_KEY = "ttr/prev_achieved_goal"
"""The info key of the previous step's achieved goal (the goal-conditioned wrapper writes it)."""


class GoalRelabeller:
    """The TTR reward of ``(achieved_goal, desired_goal, info)`` batches, as ``GoalEnv.compute_reward``.

    Args:
        wrapper: a :class:`~ttr_adapters.gymnasium.TTRReward` with a ``goal_conditioned`` section.

    Raises:
        ConfigError: the config has no ``goal_conditioned`` section, or the achieved goal's width
            is not the model's state dimension and ``goal_conditioned.achieved_state`` is not given.
    """

    def __init__(self, wrapper: Any) -> None:
        config = wrapper.config
        conditioning = config.goal_conditioned
        if conditioning is None:
            raise ConfigError("compute_reward relabels goals of a goal-conditioned config; this config has no "
                              "goal_conditioned section", field="goal_conditioned", value=None)
        self.reward_fn, self.env = wrapper.reward_fn, wrapper.env
        self.state_dim = wrapper.reward_fn.problem.model.state_dim
        components = conditioning.achieved_state or [f"achieved_goal[{i}]" for i in range(self.state_dim)]
        self._default_state = conditioning.achieved_state is None
        self.extract = StateExtractor(StateSpec(source="expression", components=components), self.state_dim,
                                      conditioning)
        self._collision = config.collision_detection
        self._needs_previous = getattr(self.reward_fn.transform, "needs_previous", False)
        self._warned = False

    def _states(self, achieved: np.ndarray, desired: np.ndarray) -> np.ndarray:
        if self._default_state and achieved.shape[-1] != self.state_dim:
            raise ConfigError(
                f"compute_reward: the achieved goal has {achieved.shape[-1]} components and the TTR model's state "
                f"{self.state_dim}; say how the state is read from it with goal_conditioned.achieved_state "
                "(expressions over achieved_goal)", field="goal_conditioned.achieved_state", value=None)
        return self.extract(None, {"achieved_goal": achieved, "desired_goal": desired}, {}, batched=True)

    def __call__(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        achieved, desired = np.asarray(achieved_goal, dtype=float), np.asarray(desired_goal, dtype=float)
        single = achieved.ndim == 1
        achieved, desired = np.atleast_2d(achieved), np.atleast_2d(desired)
        n = len(achieved)
        infos = [info] * n if isinstance(info, dict) or info is None else list(info)
        infos = [i if isinstance(i, dict) else {} for i in infos]
        states = self._states(achieved, desired)
        previous = [i.get(PREV_KEY) for i in infos]
        valid = np.array([p is not None for p in previous])
        if self._needs_previous and not valid.all() and not self._warned:
            self._warned = True
            warnings.warn("compute_reward: the stored infos have no previous achieved goal, so relabelled steps earn "
                          "no shaping term; pass replay_buffer_kwargs={'copy_info_dict': True} to HerReplayBuffer",
                          stacklevel=2)
        prev_achieved = np.stack([np.asarray(p, dtype=float) if p is not None else a for p, a in zip(previous, achieved, strict=True)])
        prev_states = self._states(prev_achieved, desired)
        prev_phi = np.asarray(self.reward_fn.ttr.evaluate(prev_states)[0], dtype=float)
        reached = np.asarray(self.reward_fn.in_set("goal", states), dtype=bool)
        collided = self._collided(states, infos)
        out = self.reward_fn(states, env_reward=self._env_reward(achieved, desired, infos), terminated=reached | collided,
                             reached_goal=reached, collided=collided, prev_states=prev_states, prev_ttr=prev_phi,
                             valid_prev=valid)  # fmt: skip
        reward = np.asarray(out.reward, dtype=float)
        return float(reward[0]) if single else reward

    def _collided(self, states: np.ndarray, infos: list[dict]) -> np.ndarray:
        spec = self._collision
        if spec.source == "info":
            return np.array([bool(i.get(spec.key, False)) for i in infos])
        if spec.source == "obstacles":
            return np.asarray(self.reward_fn.in_set("obstacles", states), dtype=bool)
        return np.zeros(len(states), dtype=bool)

    def _env_reward(self, achieved: np.ndarray, desired: np.ndarray, infos: list[dict]) -> np.ndarray:
        inner = getattr(self.env.unwrapped, "compute_reward", None)
        if inner is None:
            return np.zeros(len(achieved))
        return np.broadcast_to(np.asarray(inner(achieved, desired, infos), dtype=float), (len(achieved),))
