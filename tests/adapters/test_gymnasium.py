"""Tests of the gymnasium TTR wrappers on the real TTRPoint-v0 env."""

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import ttr_adapters
import ttr_tasks  # noqa: F401  (registers TTRPoint-v0)
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector, wrapper_spec
from ttr_core.errors import ConfigError, StateShapeError

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "examples" / "point_ttr.yaml"
SEED = 42


def config(**changes):
    import yaml

    cfg = yaml.safe_load(CONFIG.read_text())
    cfg.update(changes)
    return cfg


def test_unwrapped_env_passes_check_env():
    """The raw task satisfies gymnasium's env checker."""
    check_env(gym.make("ttr_tasks:TTRPoint-v0").unwrapped)


def test_reward_is_minus_ttr_at_known_state():
    """An intermediate step is rewarded -phi(s'), with phi close to distance to the goal disk."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG)
    env.reset(seed=SEED)
    env.unwrapped.state = np.array([-0.5, 0.6])
    _, reward, *_, info = env.step(np.array([0.0, 0.0]))
    assert reward == pytest.approx(-info["ttr"])
    assert info["ttr"] == pytest.approx(1.1 - 0.15, abs=0.01)
    assert info["reward_original"] == 0.0 and info["reward_shaped"] == reward


def test_goal_and_collision_terms_fire():
    """Reaching the goal gives +1000, leaving the square gives -400."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG)
    env.reset(seed=SEED)
    env.unwrapped.state = np.array([0.6, 0.4])
    _, reward, terminated, _, _ = env.step(np.array([0.0, 1.0]))
    assert terminated and reward == 1000.0
    env.reset(seed=SEED)
    env.unwrapped.state = np.array([-0.95, 0.0])
    _, reward, terminated, _, _ = env.step(np.array([-1.0, 0.0]))
    assert terminated and reward == -400.0


def test_a_step_before_reset_is_refused_before_the_env_steps():
    """The reward needs the state before the step: a step before reset() raises ResetNeeded, and the env is not
    stepped (a bare env, with no order enforcing of its own)."""
    from gymnasium.error import ResetNeeded

    from ttr_tasks.point import PointGoalEnv

    env = TTRReward(PointGoalEnv(), CONFIG)
    with pytest.raises(ResetNeeded, match=r"call reset\(\) before step\(\)"):
        env.step(np.array([0.0, 0.0]))
    env.reset(seed=SEED)
    assert env.step(np.array([0.0, 0.0]))[4]["ttr"] > 0.0


def test_spec_records_wrapper_and_rebuilds():
    """gym.make(env.spec) rebuilds the TTR wrapper from its serialisable kwargs."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG)
    names = [w.name for w in env.spec.additional_wrappers]
    assert "TTRReward" in names
    rebuilt = gym.make(env.spec)
    assert isinstance(rebuilt, TTRReward)


def test_ttr_by_cache_key_or_file_is_recorded_and_rebuilds(tmp_path):
    """ttr= a cache key or an .npz path is used, recorded in env.spec, and rebuilt by gym.make."""
    from ttr_core.pipeline import TTRProblem

    problem = TTRProblem.from_config(CONFIG)
    phi, _ = problem.solve_cached()
    saved = phi.save(tmp_path / "point.npz")
    for reference in (problem.key, str(saved)):
        env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG, ttr=reference)
        assert env.ttr.content_hash == phi.content_hash
        recorded = next(w for w in env.spec.additional_wrappers if w.name == "TTRReward")
        assert recorded.kwargs["ttr"] == reference
        rebuilt = gym.make(env.spec)
        assert rebuilt.get_wrapper_attr("ttr").content_hash == phi.content_hash


def test_unknown_ttr_reference_names_it():
    """A ttr= reference that is neither a file nor a cache key raises ConfigError naming it."""
    with pytest.raises(ConfigError, match="no-such-key"):
        TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG, ttr="no-such-key")
    with pytest.raises(ConfigError, match="missing.npz"):
        TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), CONFIG, ttr="missing.npz")


def test_wrapper_spec_through_env_spec():
    """A WrapperSpec in EnvSpec.additional_wrappers attaches the reward via gym.make."""
    spec = dataclasses.replace(gym.spec("TTRPoint-v0"), additional_wrappers=(wrapper_spec(CONFIG),))
    env = gym.make(spec)
    env.reset(seed=SEED)
    _, reward, *_, info = env.step(env.action_space.sample())
    assert "ttr" in info and reward == pytest.approx(-info["ttr"])


def test_make_from_config():
    """ttr_adapters.make builds the env named in the config and wraps it."""
    env = ttr_adapters.make(CONFIG)
    assert isinstance(env, TTRReward)


@pytest.mark.parametrize("outer", [True, False])
def test_record_episode_statistics_either_side(outer):
    """RecordEpisodeStatistics works outside and inside the wrapper."""
    base = gym.make("ttr_tasks:TTRPoint-v0")
    env = gym.wrappers.RecordEpisodeStatistics(TTRReward(base, CONFIG)) if outer else TTRReward(gym.wrappers.RecordEpisodeStatistics(base), CONFIG)
    env.reset(seed=SEED)
    total, info = 0.0, {}
    for _ in range(100):
        _, r, term, trunc, info = env.step(env.action_space.sample())
        total += r
        if term or trunc:
            break
    assert "episode" in info
    if outer:
        assert info["episode"]["r"] == pytest.approx(total)


def test_potential_shaping_telescopes():
    """With gamma = 1, the shaping over a truncated episode sums to Phi(s_T) - Phi(s_0)."""
    cfg = config(transform={"name": "potential"}, gamma=1.0)
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0", max_episode_steps=20), cfg)
    rng = np.random.default_rng(SEED)
    _, info = env.reset(seed=SEED)
    phi0, shaping = info["ttr"], 0.0
    for _ in range(20):
        _, r, term, trunc, info = env.step(0.3 * rng.uniform(-1, 1, size=2))
        shaping += r - info["reward_original"]
        if term or trunc:
            break
    assert trunc and not term
    assert shaping == pytest.approx(-info["ttr"] - (-phi0), abs=1e-9)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_vector_potential_shaping_telescopes(mode):
    """Under both autoreset modes, each sub-env's episode shaping sums to Phi(s_T) - Phi(s_0)."""
    cfg = config(transform={"name": "potential"}, gamma=1.0)
    envs = gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=3, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": mode}, max_episode_steps=7)
    envs = TTRRewardVector(envs, cfg)
    obs, _ = envs.reset(seed=SEED)
    ttr = envs.ttr
    start = ttr(obs.astype(float))
    acc = np.zeros(3)
    checked = 0
    pending_reset = np.zeros(3, dtype=bool)
    rng = np.random.default_rng(SEED)
    for _ in range(30):
        obs, r, term, trunc, info = envs.step(0.2 * rng.uniform(-1, 1, size=(3, 2)))
        shaping = r - info["reward_original"]
        done = term | trunc
        for j in range(3):
            if pending_reset[j]:  # NEXT_STEP reset step: no shaping, new episode starts here
                assert shaping[j] == 0.0
                start[j] = ttr(obs[j].astype(float))
                acc[j] = 0.0
                pending_reset[j] = False
                continue
            acc[j] += shaping[j]
            if done[j]:
                end_potential = 0.0 if term[j] else -info["ttr"][j]
                assert acc[j] == pytest.approx(end_potential + start[j], abs=1e-9)
                checked += 1
                acc[j] = 0.0
                if mode == AutoresetMode.SAME_STEP:  # obs already holds the reset observation
                    start[j] = ttr(obs[j].astype(float))
                else:
                    pending_reset[j] = True
    assert checked >= 3


def test_wrong_state_width_is_reported():
    """A state extraction of the wrong width names the shape and the fix."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), config(state={"source": "obs", "indices": [0]}))
    with pytest.raises(StateShapeError, match="state.indices"):
        env.reset(seed=SEED)


def test_bad_env_config_names_field():
    """A bad state source is a ConfigError naming the field."""
    with pytest.raises(ConfigError, match="state.source"):
        TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), config(state={"source": "pixels"}))


def test_import_is_lazy():
    """Importing ttr_adapters or ttr_core loads neither torch nor pybullet."""
    import subprocess
    import sys

    code = "import sys, ttr_core, ttr_adapters; print(any(m in sys.modules for m in ('torch', 'pybullet', 'casadi')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


class ReusedBuffer(gym.Wrapper):
    """An env that writes every observation into the same array (as some simulators do)."""

    def __init__(self, env):
        super().__init__(env)
        self.buffer = None

    def _into_buffer(self, obs):
        if self.buffer is None:
            self.buffer = np.array(obs, dtype=np.float64)  # float64: no conversion copy would hide a view
        self.buffer[...] = obs
        return self.buffer

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return self._into_buffer(obs), info

    def step(self, action):
        obs, *rest = self.env.step(action)
        return (self._into_buffer(obs), *rest)


def test_a_reused_observation_buffer_does_not_change_the_previous_state():
    """distance_progress reads the previous state a step later: it is a copy, not a view of the env's buffer."""

    config = {"state": {"source": "obs", "indices": [0, 1]}, "goal_detection": {"source": "ttr_goal"},
              "transform": {"name": "distance_progress", "params": {"target": [0.6, 0.6]}},
              "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
              "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [21, 21]},
              "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15}}  # fmt: skip
    env = TTRReward(ReusedBuffer(gym.make("ttr_tasks:TTRPoint-v0")), config)
    obs, _ = env.reset(seed=0)
    before = np.array(obs[:2], dtype=float)
    obs, _, _, _, info = env.step(np.array([1.0, 1.0], dtype=np.float32))
    after = np.array(obs[:2], dtype=float)
    expected = np.linalg.norm(before - 0.6) - np.linalg.norm(after - 0.6)
    assert info["ttr/progress"] == pytest.approx(expected) and expected != 0.0
