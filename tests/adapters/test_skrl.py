"""The skrl adapter: the batched car with the TTR reward under skrl's own PPO agent and trainer."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("skrl")

from skrl.agents.torch.ppo import PPO  # noqa: E402
from skrl.memories.torch import RandomMemory  # noqa: E402
from skrl.models.torch import DeterministicMixin, GaussianMixin, Model  # noqa: E402
from skrl.trainers.torch import SequentialTrainer  # noqa: E402

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl  # noqa: E402
from ttr_adapters.skrl import SkrlTTREnv  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402

CONFIG = "examples/car_rsl_rl.yaml"


class Policy(GaussianMixin, Model):
    def __init__(self, observation_space, action_space, device):
        Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
        GaussianMixin.__init__(self, clip_actions=True)
        self.net = torch.nn.Sequential(torch.nn.Linear(self.num_observations, 32), torch.nn.Tanh(),
                                       torch.nn.Linear(32, self.num_actions))
        self.log_std = torch.nn.Parameter(torch.zeros(self.num_actions))

    def compute(self, inputs, role=""):
        return self.net(inputs["observations"]), {"log_std": self.log_std}


class Value(DeterministicMixin, Model):
    def __init__(self, observation_space, action_space, device):
        Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
        DeterministicMixin.__init__(self)
        self.net = torch.nn.Sequential(torch.nn.Linear(self.num_observations, 32), torch.nn.Tanh(),
                                       torch.nn.Linear(32, 1))

    def compute(self, inputs, role=""):
        return self.net(inputs["observations"]), {}


def test_steps_return_skrls_shapes_and_the_rsl_rl_adapters_rewards():
    """(N, k) observations, (N, 1) rewards and flags; the same rewards as RslRlTTRReward on the same env."""
    skrl_env = SkrlTTREnv(BatchedCarEnv(num_envs=16, max_episode_steps=10), CONFIG, seed=1)
    reference = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=16, max_episode_steps=10), seed=1), CONFIG)
    obs, _ = skrl_env.reset()
    assert obs.shape == (16, 13) and skrl_env.observation_space.shape == (13,) and skrl_env.action_space.shape == (2,)
    rng = torch.Generator().manual_seed(0)
    ended = 0
    for _ in range(25):
        actions = torch.rand((16, 2), generator=rng) * 2 - 1
        obs, reward, terminated, truncated, info = skrl_env.step(actions.clone())
        _, expected, dones, extras = reference.step(actions.clone())
        assert reward.shape == terminated.shape == truncated.shape == (16, 1)
        torch.testing.assert_close(reward[:, 0], expected)
        assert torch.equal(terminated[:, 0] | truncated[:, 0], dones.bool())
        assert torch.equal(truncated[:, 0], extras["time_outs"].bool())
        ended += int(dones.sum())
    assert ended > 0 and "ttr" in info


def test_skrls_ppo_trains_on_the_ttr_reward():
    """skrl's PPO with its SequentialTrainer runs two updates on the wrapped car; the policy's parameters move
    and the rewards it collected are the TTR reward (finite, not the env's zeros)."""
    torch.manual_seed(0)
    env = SkrlTTREnv(BatchedCarEnv(num_envs=64, max_episode_steps=50), CONFIG, seed=0)
    models = {"policy": Policy(env.observation_space, env.action_space, env.device),
              "value": Value(env.observation_space, env.action_space, env.device)}
    memory = RandomMemory(memory_size=16, num_envs=env.num_envs, device=env.device)
    agent = PPO(models=models, memory=memory, observation_space=env.observation_space,
                action_space=env.action_space, device=env.device,
                cfg={"rollouts": 16, "learning_epochs": 2, "mini_batches": 2, "experiment": {"write_interval": 0,
                                                                                            "checkpoint_interval": 0}})
    before = [p.detach().clone() for p in models["policy"].parameters()]
    # the test closes the env itself: skrl's exit hook would log to pytest's closed capture stream
    SequentialTrainer(env=env, agents=agent, cfg={"timesteps": 32, "headless": True, "disable_progressbar": True,
                                                  "close_environment_at_exit": False}).train()
    env.close()
    moved = any(not torch.equal(a, b.detach()) for a, b in zip(before, models["policy"].parameters(), strict=True))
    assert moved
    rewards = memory.get_tensor_by_name("rewards")
    assert torch.isfinite(rewards).all() and rewards.abs().sum() > 0
    assert np.isfinite(float(rewards.mean()))
