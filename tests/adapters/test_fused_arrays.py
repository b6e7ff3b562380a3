"""The compiled step of the numpy vector wrappers (ttr_adapters.fused_arrays) against their general paths.

Each test steps the same env twice with the same actions, once through the compiled step and once through the
general path (``TTRRewardFunction``, the reference), and compares every reward, info entry and episode total:
SB3's ``VecTTRReward`` on the batched car (every built-in transform) and on a ``DummyVecEnv`` (terminal
observations, time limits), and gymnasium's ``TTRRewardVector`` under both autoreset modes.
"""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

import ttr_tasks  # noqa: F401
from ttr_adapters.episodes import EPISODE_KEY
from ttr_adapters.fused_arrays import FusedArrays
from ttr_adapters.gymnasium_vector import TTRRewardVector
from ttr_adapters.sb3 import VectorEnvToSB3, VecTTRReward
from ttr_tasks.batched_car import BatchedCarEnv

from .fused_cases import TRANSFORMS, car_config

POINT = "examples/point_ttr.yaml"
SB3_STATE = {"source": "obs", "indices": [0, 1, 2]}


def _sb3_pair(config, make_venv):
    fused = VecTTRReward(make_venv(), config)
    general = VecTTRReward(make_venv(), config, ttr=fused.reward_fn.ttr)
    general._fused = None
    return fused, general


def _close(a, b, what, tol=1e-9):
    np.testing.assert_allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=tol, atol=tol,
                               err_msg=what)


def _run_sb3(fused, general, steps=30, seed=0):
    """Step both SB3 wrappers alike; every reward, info value and episode total must agree."""
    assert isinstance(fused._fused, FusedArrays), "the compiled step does not apply to this config"
    fused.seed(seed), general.seed(seed)
    fused.reset(), general.reset()
    rng, ended = np.random.default_rng(seed), 0
    for step in range(steps):
        actions = rng.uniform(-1, 1, (fused.num_envs, *fused.action_space.shape)).astype(np.float32)
        _, r_fused, d_fused, i_fused = fused.step(actions)
        _, r_general, d_general, i_general = general.step(actions)
        np.testing.assert_array_equal(d_fused, d_general)
        assert r_fused.dtype == r_general.dtype == np.float32
        _close(r_fused, r_general, f"rewards, step {step}")
        for env, (a, b) in enumerate(zip(i_fused, i_general, strict=True)):
            assert list(a) == list(b), f"info keys of env {env}, step {step}"
            for key in b:
                if key.startswith("ttr") or key == "reward_original":
                    if key == EPISODE_KEY:
                        assert list(a[key]) == list(b[key])
                        # the general path sums SB3's float32 rewards, the kernel the float64 ones
                        _close(list(a[key].values()), list(b[key].values()), f"episode totals, env {env}", 1e-5)
                        ended += 1
                    else:
                        _close(a[key], b[key], f"info[{key!r}], env {env}, step {step}")
    assert ended > 0, "no episode ended in the rollout: the totals were not compared"


@pytest.mark.parametrize("transform", sorted(TRANSFORMS))
def test_sb3_every_builtin_transform_gives_the_general_paths_rewards_infos_and_totals(transform):
    """32 batched cars (episodes of 12 steps, collisions), 30 random steps, each built-in transform."""
    config = car_config(transform, state=SB3_STATE)
    _run_sb3(*_sb3_pair(config, lambda: VectorEnvToSB3(BatchedCarEnv(num_envs=32, max_episode_steps=12))))


@pytest.mark.parametrize("events", ["info", "sets"])
def test_sb3_terminal_observations_of_a_dummy_vec_env(events):
    """A DummyVecEnv of the 2-D point (TimeLimit 9: terminal observations and truncations every few steps), events
    from the info keys or from the TTR's own goal set."""
    changes = {"transform": {"name": "progress", "params": {"scale": 10.0, "dt": 0.05}}}
    if events == "sets":
        changes |= {"goal_detection": {"source": "ttr_goal"}, "collision_detection": {"source": "none"}}
    import yaml

    config = yaml.safe_load(open(POINT)) | changes
    pair = _sb3_pair(config, lambda: DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0", max_episode_steps=9)] * 6))
    _run_sb3(*pair, steps=40)


@pytest.mark.filterwarnings("ignore::ttr_adapters.grid_watch.OutsideGridWarning")
def test_sb3_a_nan_state_takes_the_general_path_and_its_error():
    """A NaN state stops the kernel before it writes; the general path then raises, naming the env."""
    from ttr_adapters.nan_policy import RuntimeStateError

    venv = VectorEnvToSB3(BatchedCarEnv(num_envs=4))
    wrapped = VecTTRReward(venv, car_config("progress", state=SB3_STATE))
    wrapped.reset()
    before = wrapped._fused.prev_states.copy()
    venv.env.state[2, 0] = float("nan")
    with pytest.raises(RuntimeStateError, match="env 2"):
        wrapped.step(np.zeros((4, 2), dtype=np.float32))
    np.testing.assert_array_equal(wrapped._fused.prev_states, before)


def test_the_compiled_step_applies_only_where_it_can_run():
    """state.nan: warn keeps the general path (it must count the NaN states), with the compiled step off."""
    warn = car_config("progress", state={**SB3_STATE, "nan": "warn"})
    assert VecTTRReward(VectorEnvToSB3(BatchedCarEnv(num_envs=2)), warn)._fused is None
    assert TTRRewardVector(BatchedCarEnv(num_envs=2), warn)._fused is None
    assert isinstance(TTRRewardVector(BatchedCarEnv(num_envs=2), car_config("progress", state=SB3_STATE))._fused,
                      FusedArrays)


def _run_vector(fused, general, steps, seed=0):
    """Step both gymnasium vector wrappers alike; every reward and info array must agree."""
    assert isinstance(fused._fused, FusedArrays), "the compiled step does not apply to this config"
    fused.reset(seed=seed), general.reset(seed=seed)
    rng, ended = np.random.default_rng(seed), 0
    for step in range(steps):
        actions = rng.uniform(-1, 1, fused.action_space.shape).astype(np.float32)
        _, r_fused, t_fused, u_fused, i_fused = fused.step(actions)
        _, r_general, t_general, u_general, i_general = general.step(actions)
        np.testing.assert_array_equal(t_fused | u_fused, t_general | u_general)
        _close(r_fused, r_general, f"rewards, step {step}")
        ours = sorted(k for k in i_fused if k.startswith(("ttr", "reward", "_ttr")))
        assert ours == sorted(k for k in i_general if k.startswith(("ttr", "reward", "_ttr"))), f"keys, step {step}"
        for key in ours:
            if key == EPISODE_KEY:
                assert list(i_fused[key]) == list(i_general[key])
                for name in i_general[key]:
                    _close(i_fused[key][name], i_general[key][name], f"totals {name!r}, step {step}")
                ended += 1
            else:
                _close(i_fused[key], i_general[key], f"info[{key!r}], step {step}")
    assert ended > 0, "no episode ended in the rollout: the totals were not compared"


@pytest.mark.parametrize("transform", ["progress", "ttr", "distance_progress", "sparse"])
def test_vector_same_step_autoreset_batched_car(transform):
    """The batched car is a SAME_STEP vector env: the last states come from final_obs."""
    config = car_config(transform, state=SB3_STATE)
    fused = TTRRewardVector(BatchedCarEnv(num_envs=16, max_episode_steps=10), config)
    general = TTRRewardVector(BatchedCarEnv(num_envs=16, max_episode_steps=10), config, ttr=fused.ttr)
    general._fused = None
    _run_vector(fused, general, steps=25)


@pytest.mark.parametrize("transform", ["progress", "potential"])
def test_vector_next_step_autoreset_point(transform):
    """gym.make_vec's NEXT_STEP autoreset: the step after an episode's end only resets its env (the env's reward,
    zero parts, no sums), on the 2-D point TTR."""
    import yaml

    config = yaml.safe_load(open(POINT)) | {"transform": {"name": transform, "params": {"scale": 10.0}}}

    def make():
        return gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=5, vectorization_mode="sync", max_episode_steps=7)

    fused = TTRRewardVector(make(), config)
    general = TTRRewardVector(make(), config, ttr=fused.ttr)
    general._fused = None
    assert fused.autoreset_mode == gym.vector.AutoresetMode.NEXT_STEP
    _run_vector(fused, general, steps=30)
