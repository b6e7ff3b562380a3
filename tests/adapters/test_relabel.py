"""Hindsight relabelling (ttr_adapters.relabel) on gymnasium-robotics' PointMaze, and SAC with HerReplayBuffer."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("gymnasium_robotics")

from ttr_adapters.gymnasium import TTRReward  # noqa: E402
from ttr_adapters.relabel import PREV_KEY, GoalRelabeller  # noqa: E402
from ttr_core.errors import ConfigError  # noqa: E402

# one TTR in the goal's frame (the maze's walls left out: relabelling needs goals anywhere), the goal
# flag from the TTR's goal set, so the wrapper's step and a relabelled step judge the goal alike
CONFIG = {
    "state": {"source": "obs", "key": "observation", "indices": [0, 1]},
    "goal_conditioned": {"goal": ["desired_goal[0]", "desired_goal[1]"]},
    "goal_detection": {"source": "ttr_goal"}, "collision_detection": {"source": "none"},
    "transform": {"name": "progress", "params": {"scale": 10.0, "goal_reward": 100.0}},
    "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 2.0}},
    "grid": {"lower": [-5, -5], "upper": [5, 5], "shape": [81, 81]},
    "goal": {"type": "ball", "center": [0, 0], "radius": 0.45},
}


def _maze(max_episode_steps=200):
    return TTRReward(gym.make("gymnasium_robotics:PointMaze_UMaze-v3", continuing_task=False,
                              max_episode_steps=max_episode_steps), CONFIG)


def _rollout(env, steps=80, seed=0):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    achieved, desired, infos, rewards = [], [], [], []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
        infos.append(info)
        rewards.append(reward)
        if terminated or truncated:
            obs, _ = env.reset()
    return np.array(achieved), np.array(desired), infos, np.array(rewards)


def test_a_stored_step_relabelled_with_its_own_goal_gets_the_reward_the_wrapper_gave_it():
    """compute_reward on a batch of stored (achieved, desired, info) equals the wrapper's rewards; one goal too."""
    env = _maze()
    achieved, desired, infos, rewards = _rollout(env)
    assert all(PREV_KEY in i for i in infos)
    relabelled = env.compute_reward(achieved, desired, infos)
    np.testing.assert_allclose(relabelled, rewards, rtol=1e-9, atol=1e-9)
    assert env.compute_reward(achieved[5], desired[5], infos[5]) == pytest.approx(rewards[5])
    assert np.ptp(rewards) > 0  # the progress term moved: the comparison covers the shaping, not only zeros


def test_relabelling_to_the_achieved_goal_pays_the_goal_reward_and_the_env_reward_follows_the_new_goal():
    env = _maze()
    achieved, _, infos, _ = _rollout(env, steps=30, seed=1)
    at_goal = env.compute_reward(achieved, achieved, infos)
    # goal_reward 100 plus a progress term of at most scale * (the step's TTR change)
    assert (at_goal > 90).all()
    far = env.compute_reward(achieved, achieved + 3.0, infos)
    assert (far < 50).all()  # not at the goal: no goal reward


def test_without_stored_infos_a_relabelled_step_has_no_shaping_and_a_warning_says_so():
    env = _maze()
    achieved, desired, _, _ = _rollout(env, steps=10)
    with pytest.warns(UserWarning, match="copy_info_dict"):
        bare = env.compute_reward(achieved, desired, [{}] * len(achieved))
    assert set(np.round(bare, 9)) <= {0.0, 1.0, 100.0, 101.0}  # the env's sparse reward and the goal reward only


def test_a_state_that_cannot_be_read_from_the_achieved_goal_is_named():
    config = {**CONFIG, "model": {"name": "isotropic", "params": {"dim": 3, "max_speed": 2.0}},
              "grid": {"lower": [-5, -5, -5], "upper": [5, 5, 5], "shape": [11, 11, 11]},
              "state": {"source": "obs", "key": "observation", "indices": [0, 1, 2]},
              "goal": {"type": "ball", "center": [0, 0, 0], "radius": 0.45}}
    env = TTRReward(gym.make("gymnasium_robotics:PointMaze_UMaze-v3", continuing_task=False), config)
    env.reset(seed=0)
    with pytest.raises(ConfigError, match="achieved_state") as info:
        env.compute_reward(np.zeros((2, 2)), np.zeros((2, 2)), [{}, {}])
    assert info.value.field == "goal_conditioned.achieved_state"


@pytest.mark.slow  # in make test-all; the relabelling itself is checked above in the default run
def test_sac_with_her_relabels_through_the_wrappers_compute_reward(monkeypatch):
    """SB3's SAC with HerReplayBuffer(copy_info_dict=True) trains on the wrapped PointMaze; every relabelled
    reward comes from the TTR (GoalRelabeller), with the previous achieved goal from the stored infos."""
    from stable_baselines3 import SAC, HerReplayBuffer

    calls = []
    original = GoalRelabeller.__call__

    def spy(self, achieved, desired, info):
        out = original(self, achieved, desired, info)
        calls.append((np.asarray(achieved).shape, sum(PREV_KEY in i for i in info)))
        return out

    monkeypatch.setattr(GoalRelabeller, "__call__", spy)
    model = SAC("MultiInputPolicy", _maze(max_episode_steps=50), replay_buffer_class=HerReplayBuffer, learning_starts=100,
                replay_buffer_kwargs={"n_sampled_goal": 4, "copy_info_dict": True}, batch_size=64,
                policy_kwargs={"net_arch": [32, 32]}, seed=0, device="cpu")
    model.learn(300)
    assert calls and all(shape[0] > 0 for shape, _ in calls)
    assert all(with_previous == shape[0] for shape, with_previous in calls)  # every relabelled step was shaped
