"""The rsl-rl adapters: the TTR reward on an rsl-rl VecEnv, with the real OnPolicyRunner."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("rsl_rl")

from ttr_adapters.batch import TTRRewardFunction  # noqa: E402
from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl  # noqa: E402
from ttr_core.errors import ConfigError  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402
from ttr_tasks.car_layout import BODY_RADIUS  # noqa: E402

CONFIG = "examples/car_rsl_rl.yaml"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _car(n=4, **kwargs):
    return TensorEnvToRslRl(BatchedCarEnv(num_envs=n, dtype="float64", **kwargs), seed=0)


def _place(venv, poses):
    env = venv.env
    env.state[:, :3] = torch.as_tensor(np.asarray(poses, dtype=float))
    env.state[:, 3:] = 0.0
    venv._obs = venv._group(env._observation(env.state))


def test_vec_env_attributes_are_forwarded_and_episode_length_is_settable():
    """num_envs, num_actions, max_episode_length, device and cfg pass through; episode_length_buf writes reach the env."""
    base = _car(6, max_episode_steps=50)
    env = RslRlTTRReward(base, CONFIG)
    assert (env.num_envs, env.num_actions, env.max_episode_length) == (6, 2, 50)
    assert env.device == base.device and env.cfg == base.cfg
    env.episode_length_buf = torch.arange(6) * 7
    assert base.env.episode_length.tolist() == [0, 7, 14, 21, 28, 35]
    assert env.get_observations()["policy"].shape == (6, 13)


def test_reward_is_the_batched_reward_of_the_states_and_time_outs_pass_through():
    """Each step's reward equals TTRRewardFunction's at the states after the step; time_outs are the env's truncations."""
    base = _car(8, max_episode_steps=3)
    env = RslRlTTRReward(base, CONFIG)
    reference = TTRRewardFunction(CONFIG, ttr=env.reward_fn.ttr)
    prev = env.get_observations()["policy"][:, :3].double().numpy()
    prev_phi = reference.ttr.evaluate(prev)[0]
    for _ in range(3):
        obs, rewards, dones, extras = env.step(torch.tensor([[1.0, 0.5]]).repeat(8, 1))
        states = extras["final_obs"]["policy"][:, :3].double().numpy()
        out = reference(states, env_reward=np.zeros(8), terminated=(dones.bool() & ~extras["time_outs"]).numpy(),
                        reached_goal=extras["is_success"].numpy(), collided=extras["collision"].numpy(),
                        prev_states=prev, prev_ttr=prev_phi, valid_prev=np.ones(8, bool))
        np.testing.assert_allclose(rewards.numpy(), out.reward, rtol=1e-5, atol=1e-4)
        prev = obs["policy"][:, :3].double().numpy()
        prev_phi = reference.ttr.evaluate(prev)[0]
    assert extras["time_outs"].all() and dones.all()  # the third step hits the time limit


def test_an_episode_end_reads_the_final_state_not_the_reset_one():
    """A collision step is rewarded -400 plus the progress to the state that collided, not to the reset state."""
    base = _car(2)
    env = RslRlTTRReward(base, CONFIG)
    _place(base, [[5.0 - BODY_RADIUS - 0.02, -4.0, 0.0], [-4.0, -4.0, math.pi / 2]])
    env._prev_states = env._read(base.get_observations())
    env._prev_ttr = env._phi(env._prev_states)
    before = env._prev_ttr.clone()
    obs, rewards, dones, extras = env.step(torch.tensor([[1.0, 0.0], [0.0, 0.0]], dtype=torch.float64))
    assert dones.tolist() == [1, 0] and bool(extras["collision"][0])
    final_phi = env._phi(extras["final_obs"]["policy"][:1, :3])
    assert rewards[0].item() == pytest.approx(-400.0 + (before[0] - final_phi[0]).item(), abs=1e-3)
    assert rewards[1].item() == pytest.approx(0.0, abs=1e-4)


def test_episode_sums_are_logged_under_ttr_keys():
    """At episode ends, extras['log']['/ttr/ep_shaped'] holds each ended episode's sum of the returned rewards."""
    base = _car(4, max_episode_steps=5)
    env = RslRlTTRReward(base, CONFIG)
    total = torch.zeros(4)
    for _ in range(5):
        _, rewards, dones, extras = env.step(torch.tensor([[0.3, 0.1]]).repeat(4, 1))
        total += rewards
    assert dones.all()
    log = extras["log"]
    torch.testing.assert_close(log["/ttr/ep_shaped"], total, rtol=1e-5, atol=1e-3)
    assert {"/ttr/ep_original", "/ttr/ep_ttr", "/ttr/ep_progress", "/env/success_rate"} <= set(log)


class _NoFinal(TensorEnvToRslRl):
    """An rsl-rl env that, like many, gives no observation of the state before the reset."""

    def step(self, actions):
        obs, rewards, dones, extras = super().step(actions)
        extras.pop("final_obs")
        extras.pop("terminal_state")
        return obs, rewards, dones, extras


def test_missing_terminal_state_is_an_error_unless_previous_is_chosen():
    """Without final_obs or terminal_state an episode end raises; missing_terminal='previous' uses the prior state."""
    env = RslRlTTRReward(_NoFinal(BatchedCarEnv(num_envs=2, max_episode_steps=1), seed=0), CONFIG)
    with pytest.raises(ConfigError, match="final_obs.*terminal_state"):
        env.step(torch.zeros(2, 2))
    env = RslRlTTRReward(_NoFinal(BatchedCarEnv(num_envs=2, max_episode_steps=1), seed=0), CONFIG,
                         missing_terminal="previous")
    _, rewards, dones, _ = env.step(torch.zeros(2, 2))
    assert dones.all() and torch.isfinite(rewards).all()
    with pytest.raises(ConfigError, match="missing_terminal"):
        RslRlTTRReward(_car(2), CONFIG, missing_terminal="guess")


@pytest.mark.parametrize("state, match", [
    ({"source": "obs", "key": "camera", "indices": [0, 1, 2]}, "not an observation group"),
    ({"source": "obs", "key": "policy", "indices": [0, 1, 20]}, "do not fit"),
    ({"source": "attr", "path": "state"}, "cannot be read from an rsl-rl VecEnv"),
    ({"source": "obs", "key": "policy", "indices": [0, 1, 2], "goal": True}, "goal_conditioned is not read"),
])
def test_a_state_the_env_cannot_give_is_refused_at_construction(state, match):
    """A wrong observation group, out-of-range indices or an attr source raise a ConfigError naming the field."""
    import yaml

    config = yaml.safe_load(open(CONFIG))
    if state.pop("goal", False):
        config["goal_conditioned"] = {"goal": ["0", "0"]}
    config["state"] = state
    with pytest.raises(ConfigError, match=match):
        RslRlTTRReward(_car(2), config)


def test_terminal_state_from_extras_serves_as_the_state_source():
    """state {source: info, key: terminal_state} reads the env's post-step states, and the rewards are the
    progress transform of those states' phi."""
    import yaml

    config = yaml.safe_load(open(CONFIG))
    config["state"] = {"source": "info", "key": "terminal_state"}
    env = RslRlTTRReward(_car(3), config)
    _, first, _, before = env.step(torch.ones(3, 2))
    _, rewards, dones, extras = env.step(torch.ones(3, 2))
    phi = env.reward_fn.ttr.evaluate(extras["terminal_state"].numpy())[0]
    np.testing.assert_allclose(extras["ttr"].numpy(), phi, rtol=1e-5)
    assert torch.isfinite(first).all() and torch.isfinite(rewards).all()
    assert not dones.any() and not extras["collision"].any()
    # the progress transform of examples/car_rsl_rl.yaml: r_env + scale (phi(s) - phi(s')), on the states read
    scale = config["transform"]["params"]["scale"]
    expected = extras["reward_original"] + scale * (before["ttr"] - extras["ttr"])
    torch.testing.assert_close(rewards, expected.to(rewards.dtype), rtol=1e-5, atol=1e-4)  # float32 rewards
    assert (rewards > 0).all()  # full speed ahead from the start area gains time-to-reach in these three envs


def test_on_policy_runner_trains_and_tensorboard_shows_the_ttr_terms(tmp_path):
    """rsl-rl's OnPolicyRunner runs 2 PPO iterations through the wrapper; TensorBoard has /ttr/ep_shaped."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    sys.path.insert(0, str(EXAMPLES))
    try:
        import rsl_rl_car
    finally:
        sys.path.remove(str(EXAMPLES))
    runner = rsl_rl_car.main(envs=64, iterations=2, log_dir=str(tmp_path), steps_per_env=40)
    assert runner.current_learning_iteration == 1
    events = EventAccumulator(str(tmp_path)).Reload()
    tags = events.Tags()["scalars"]
    assert any(tag.endswith("/ttr/ep_shaped") for tag in tags), tags
    assert any(tag.endswith("/ttr/ep_original") for tag in tags)
    assert list(tmp_path.glob("model_*.pt"))


def test_a_tensor_env_missing_requirements_gets_one_error_naming_each_and_its_use():
    """An env with only step_tensors and num_envs: one ConfigError names all five missing attributes."""
    from ttr_adapters.rsl_rl_vecenv import REQUIREMENTS, TensorEnv, check_tensor_env

    class Half:
        num_envs = 4

        def step_tensors(self, actions):
            return None

    with pytest.raises(ConfigError) as info:
        TensorEnvToRslRl(Half())
    missing = ["single_action_space", "max_episode_steps", "device", "episode_length", "reset_tensors"]
    assert info.value.field == "env" and info.value.value == missing
    for name in missing:
        assert name in str(info.value) and REQUIREMENTS[name].split(" (")[0] in str(info.value)
    assert isinstance(BatchedCarEnv(num_envs=2), TensorEnv)
    check_tensor_env(BatchedCarEnv(num_envs=2))  # the project's own tensor env has everything


def test_a_step_without_final_obs_is_named_at_the_first_step():
    class NoFinal(BatchedCarEnv):
        def step_tensors(self, actions):
            obs, reward, terminated, truncated, info = super().step_tensors(actions)
            info.pop("final_obs")
            return obs, reward, terminated, truncated, info

    env = TensorEnvToRslRl(NoFinal(num_envs=2))
    with pytest.raises(ConfigError, match="final_obs"):
        env.step(torch.zeros(2, 2))
