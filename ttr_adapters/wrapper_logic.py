"""What both gymnasium wrappers share: the config, the state reader, the event detectors and the batched reward.

:class:`~ttr_adapters.gymnasium.TTRReward` (one env) and
:class:`~ttr_adapters.gymnasium_vector.TTRRewardVector` (a vector env) mix it in; rewards come
from :class:`~ttr_adapters.batch.TTRRewardFunction`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.config import EnvTTRConfig
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import StateExtractor
from ttr_adapters.state_checks import check_expression_names, check_observation_indices
from ttr_core.runtime.transform import RewardTransform


class WrapperLogic:
    """Config resolution and event detection shared by both wrappers; rewards come from
    :class:`~ttr_adapters.batch.TTRRewardFunction`."""

    def _setup(self, config: Any, ttr: Any, transform: RewardTransform | None, observation_space: Any) -> None:
        self.reward_fn = TTRRewardFunction(config, ttr=ttr, transform=transform)
        self.config: EnvTTRConfig = self.reward_fn.config
        self.problem, self.ttr, self.transform = self.reward_fn.problem, self.reward_fn.ttr, self.reward_fn.transform
        self.gamma = self.reward_fn.gamma
        problem, strict = self.problem, self.config.strict
        check_observation_indices(self.config.state, observation_space)
        check_expression_names(self.config.state, self.config.goal_conditioned, observation_space)
        self.extract = StateExtractor(self.config.state, problem.model.state_dim, self.config.goal_conditioned)
        self.detect_goal = EventDetector(self.config.goal_detection, self.reward_fn.goal_set, problem.grid,
                                         "goal_detection", strict)
        self.detect_collision = EventDetector(
            self.config.collision_detection, problem.obstacles, problem.grid, "collision_detection", strict
        )

    def _episode_ended(self) -> None:
        """Report event keys that never appeared during the first episode."""
        self.detect_goal.episode_ended()
        self.detect_collision.episode_ended()

    def _events(self, env: Any, obs: Any, info: dict, states: np.ndarray,
                terminated: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The step's ``(goal, collided)`` flags ``(N,)``; a collision is never also a goal."""
        collided = self.detect_collision(env, obs, info, states, terminated)
        return self.detect_goal(env, obs, info, states, terminated, other=collided), collided

    def _reward(self, env: Any, obs: Any, info: dict, states: np.ndarray, env_reward: np.ndarray,
                terminated: np.ndarray, prev_states: Any, prev_ttr: Any, valid_prev: Any) -> tuple[Any, Any]:
        goal, collided = self._events(env, obs, info, states, terminated)
        out = self.reward_fn(
            states, env_reward=env_reward, terminated=terminated, reached_goal=goal, collided=collided,
            prev_states=prev_states, prev_ttr=prev_ttr, valid_prev=valid_prev,
        )  # fmt: skip
        return out, out.parts["ttr"]
