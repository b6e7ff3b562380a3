"""SB3 adapters under every kind of learner: TRPO (sb3-contrib), DDPG/TD3/SAC replay buffers, rl-zoo3 configs."""

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from stable_baselines3 import DDPG, SAC, TD3  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize  # noqa: E402

import ttr_tasks  # noqa: E402, F401
from ttr_adapters.sb3 import TTRLoggerCallback, VecTTRReward  # noqa: E402

POINT = "examples/point_ttr.yaml"
ROOT = Path(__file__).resolve().parents[2]


def _point_venv(n=2):
    return DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")] * n)


def test_trpo_learns_a_few_thousand_steps_through_the_wrapper(tmp_path):
    """sb3-contrib's TRPO trains on VecNormalize(VecTTRReward(...)) and logs the ttr/ep_* terms."""
    sb3_contrib = pytest.importorskip("sb3_contrib")
    from stable_baselines3.common.logger import configure

    venv = VecNormalize(VecTTRReward(_point_venv(4), POINT), norm_obs=False)
    model = sb3_contrib.TRPO("MlpPolicy", venv, n_steps=128, batch_size=128, n_critic_updates=2, device="cpu", seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(2048, callback=TTRLoggerCallback())
    header = (tmp_path / "progress.csv").read_text().splitlines()[0].split(",")
    assert model.num_timesteps >= 2048 and "ttr/ep_shaped_mean" in header


@pytest.mark.parametrize("algorithm", [DDPG, pytest.param(TD3, marks=pytest.mark.slow),
                                       pytest.param(SAC, marks=pytest.mark.slow)])
def test_off_policy_replay_buffer_holds_the_shaped_reward(algorithm):
    """DDPG, TD3 and SAC store VecTTRReward's reward in their replay buffer: -phi of the next observation there."""
    venv = VecTTRReward(_point_venv(2), POINT)
    model = algorithm("MlpPolicy", venv, learning_starts=100, buffer_size=5000, train_freq=64, batch_size=64,
                      device="cpu", seed=0)
    model.learn(500)
    buffer = model.replay_buffer
    size = buffer.buffer_size if buffer.full else buffer.pos
    rewards = buffer.rewards[:size].reshape(-1)
    next_obs = buffer.next_observations[:size].reshape(-1, 2)
    dones = buffer.dones[:size].reshape(-1).astype(bool)
    phi = venv.reward_fn.ttr(next_obs.astype(float))
    ongoing = ~dones & (rewards > -399) & (rewards < 999)
    assert ongoing.sum() > 100
    np.testing.assert_allclose(rewards[ongoing], -phi[ongoing], rtol=1e-4, atol=1e-4)


@pytest.mark.parametrize("algo, hyperparams, budget", [
    ("ppo", "ppo_ttr_point.yml", []),
    pytest.param("sac", "sac_ttr_point_env_wrapper.yml", ["-params", "learning_starts:200", "train_freq:32",
                                                          "batch_size:64"], marks=pytest.mark.slow),
])
def test_rl_zoo3_trains_from_a_hyperparameter_file(tmp_path, algo, hyperparams, budget):
    """python -m rl_zoo3.train with the example hyperparameter file runs and TensorBoard gets ttr/ep_shaped_mean."""
    pytest.importorskip("rl_zoo3", reason="rl-zoo3 is not installed (dev extra)")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    command = [sys.executable, "-m", "rl_zoo3.train", "--algo", algo, "--env", "TTRPoint-v0", "--gym-packages",
               "ttr_tasks", "-conf", f"examples/rl_zoo3/{hyperparams}", "-n", "1024", "--seed", "0",
               "--log-folder", str(tmp_path / "logs"), "-tb", str(tmp_path / "tb"), "--eval-freq", "-1", *budget]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = list((tmp_path / "tb").rglob("events.out.tfevents.*"))
    assert runs
    tags = EventAccumulator(str(runs[0].parent)).Reload().Tags()["scalars"]
    assert "ttr/ep_shaped_mean" in tags and "ttr/ep_original_mean" in tags, tags
