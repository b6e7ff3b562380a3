"""SB3 adapters: VecTTRReward over real SB3 VecEnvs, VectorEnvToSB3, and the logging callback."""

import pickle

import gymnasium as gym
import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")
pytest.importorskip("torch")

from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnvWrapper, VecNormalize  # noqa: E402

import ttr_tasks  # noqa: E402, F401
from ttr_adapters.sb3 import EPISODE_KEY, TTRLoggerCallback, VectorEnvToSB3, VecTTRReward  # noqa: E402
from ttr_core.errors import ConfigError  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402

POINT = "examples/point_ttr.yaml"


def _car_config(transform="ttr", **params):
    config = yaml.safe_load(open("examples/car_ttr.yaml"))
    config.pop("env")
    config["transform"] = {"name": transform, "params": params}
    return config


def _point_venv(n=2):
    return DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")] * n)


def test_reward_is_minus_phi_of_the_raw_observation():
    """Inside VecNormalize, the reward is -phi of the un-normalized observation's state."""
    inner = VecTTRReward(_point_venv(), POINT)
    venv = VecNormalize(inner, norm_reward=False)
    venv.reset()
    for _ in range(5):
        _, rewards, dones, infos = venv.step(np.full((2, 2), 0.3, dtype=np.float32))
        raw = venv.get_original_obs()
        phi = inner.reward_fn.ttr.evaluate(raw[:, :2])[0]
        live = ~dones
        np.testing.assert_allclose(rewards[live], -phi[live], rtol=1e-6)
        assert all(info["reward_original"] == 0.0 for info in infos)


def test_vecnormalize_inside_is_refused():
    """Wrapping a VecNormalize (the reward would read normalized observations) raises naming the fix."""
    with pytest.raises(ConfigError, match=r"VecNormalize\(VecTTRReward"):
        VecTTRReward(VecNormalize(_point_venv()), POINT)


def test_done_envs_use_the_terminal_observation():
    """For a batched car that reached the goal, the reward is +1000 from the terminal state, not the reset one."""
    env = BatchedCarEnv(num_envs=2)
    venv = VecTTRReward(VectorEnvToSB3(env), _car_config())
    venv.reset()
    env.state[0, :3] = env.torch.tensor([4.0, 4.0, 0.75])
    env.state[0, 3:] = 0.0
    _, rewards, dones, infos = venv.step(np.zeros((2, 2), dtype=np.float32))
    assert dones[0] and rewards[0] == 1000.0 and infos[0]["is_success"]
    np.testing.assert_allclose(infos[0]["terminal_observation"][:3], [4.0, 4.0, 0.75], atol=1e-5)
    assert not dones[1] and rewards[1] == pytest.approx(-infos[1]["ttr"])


def test_episode_sums_are_the_sums_of_the_step_rewards():
    """At an episode's end, info[ttr_episode] holds the sums of the shaped and original rewards of its steps."""
    venv = VecTTRReward(_point_venv(1), POINT)
    venv.reset()
    shaped = original = 0.0
    for _ in range(200):
        _, rewards, dones, infos = venv.step(np.array([[1.0, 1.0]], dtype=np.float32))
        shaped += float(rewards[0])
        original += infos[0]["reward_original"]
        if dones[0]:
            totals = infos[0][EPISODE_KEY]
            assert totals["shaped"] == pytest.approx(shaped, rel=1e-5)
            assert totals["original"] == pytest.approx(original)
            break
    else:
        pytest.fail("no episode ended")


@pytest.mark.parametrize(("transform", "params"), [
    ("potential", {"scale": 3.0}), ("progress", {"scale": 3.0}),
    ("distance_progress", {"target": [0.6, 0.6], "scale": 2.0}), ("distance_potential", {"target": [0.6, 0.6]}),
])
def test_shaping_with_previous_states_matches_the_single_env_wrapper(transform, params):
    """The same actions give the same rewards through VecTTRReward and ttr_adapters.TTRReward."""
    import ttr_adapters

    config = yaml.safe_load(open(POINT))
    config["transform"] = {"name": transform, "params": params}
    single = ttr_adapters.make(config)
    vec = VecTTRReward(DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")]), config)
    vec.seed(7)
    vec.reset()
    single.reset(seed=7)
    rng = np.random.default_rng(0)
    for _ in range(40):
        action = rng.uniform(-1, 1, size=(1, 2)).astype(np.float32)
        _, vec_reward, dones, _ = vec.step(action)
        _, single_reward, terminated, truncated, _ = single.step(action[0])
        assert float(vec_reward[0]) == pytest.approx(single_reward, rel=1e-5, abs=1e-5)
        if dones[0]:
            break


def test_pickling_drops_the_venv():
    """A pickled VecTTRReward carries no VecEnv and works again after set_venv."""
    venv = VecTTRReward(_point_venv(), POINT)
    clone = pickle.loads(pickle.dumps(venv))
    assert "venv" not in clone.__dict__
    clone.set_venv(_point_venv())
    clone.reset()
    assert clone.step(np.zeros((2, 2), dtype=np.float32))[1].shape == (2,)


def test_vector_env_to_sb3_refuses_next_step_autoreset():
    """A NEXT_STEP vector env is refused with the autoreset mode named."""
    envs = gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=2)
    with pytest.raises(ConfigError, match="SAME_STEP"):
        VectorEnvToSB3(envs)


def test_ppo_trains_on_the_batched_car_and_logs_ttr_terms(tmp_path):
    """A real PPO run on the batched car through VecNormalize(VecTTRReward(...)) logs ttr/ep_* means."""
    import csv

    from stable_baselines3.common.logger import configure

    venv = VecNormalize(VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=8)), _car_config()))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=128, n_epochs=1, device="cpu", seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(2048, callback=TTRLoggerCallback())
    rows = list(csv.DictReader(open(tmp_path / "progress.csv")))
    logged = [r for r in rows if r.get("ttr/ep_shaped_mean")]
    assert model.num_timesteps >= 2048 and logged
    assert {"ttr/ep_original_mean", "ttr/ep_ttr_mean"} <= set(logged[0])
    original, shaped = float(logged[0]["ttr/ep_original_mean"]), float(logged[0]["ttr/ep_shaped_mean"])
    assert -400.0 <= original <= 1000.0
    assert shaped < original  # -phi < 0 on every intermediate step adds to the sparse outcome


def test_dict_observations_and_their_goals_reach_the_reward_at_episode_ends():
    """A goal-conditioned Dict-obs env in DummyVecEnv: at each time-out phi is read at the real last
    observation (terminal_observation, key by key) for that episode's goal, not at the reset one."""
    from tests.adapters.goal_envs import GoalPoint
    from tests.adapters.test_goals import per_goal_config

    venv = VecTTRReward(DummyVecEnv([lambda: gym.wrappers.TimeLimit(GoalPoint(goals=[[-1, 0], [1, 0]]), 3)] * 2),
                        per_goal_config(resolution=1.0))
    venv.seed(0)
    venv.reset()
    ttrs, ends = venv.reward_fn.ttr, 0
    for _ in range(7):
        _, _, dones, infos = venv.step(np.full((2, 2), 0.5))
        for i in np.flatnonzero(dones):
            last = infos[i]["terminal_observation"]
            phi = ttrs.for_goal(np.round(last["desired_goal"]))[0](last["observation"])
            assert infos[i]["ttr"] == pytest.approx(phi, abs=1e-12)
            ends += 1
    assert ends == 4


class _PassThrough(VecEnvWrapper):
    """A VecEnv wrapper that changes nothing: VecTTRReward above it reads the per-env info dicts."""

    def reset(self):
        return self.venv.reset()

    def step_wait(self):
        return self.venv.step_wait()


def test_whole_info_columns_give_the_per_env_dicts_rewards_and_infos():
    """Directly over VectorEnvToSB3, VecTTRReward reads flags and truncations from the step's arrays; over
    any other VecEnv from the per-env dicts. Both give the same rewards, dones and info entries."""
    config = _car_config("progress", scale=100.0)
    config["state"] = {"source": "obs", "indices": [0, 1, 2]}
    direct = VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=32, max_episode_steps=20)), config)
    wrapped = VecTTRReward(_PassThrough(VectorEnvToSB3(BatchedCarEnv(num_envs=32, max_episode_steps=20))), config)
    assert direct._vector_venv and not wrapped._vector_venv
    for venv in (direct, wrapped):
        venv.seed(4)
        venv.reset()
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(45):
        actions = rng.uniform(-1, 1, (32, 2)).astype(np.float32)
        _, r_direct, d_direct, i_direct = direct.step(actions)
        _, r_wrapped, d_wrapped, i_wrapped = wrapped.step(actions)
        np.testing.assert_array_equal(r_direct, r_wrapped)
        np.testing.assert_array_equal(d_direct, d_wrapped)
        for a, b in zip(i_direct, i_wrapped, strict=True):
            assert sorted(a) == sorted(b)
            for key in a:
                assert np.array_equal(a[key], b[key]) if not isinstance(a[key], dict) else a[key] == b[key], key
        ended += int(d_direct.sum())
    assert ended > 0  # episode ends (time limits, collisions) were compared too
