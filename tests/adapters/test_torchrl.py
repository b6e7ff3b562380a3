"""The TorchRL adapter: the TTR reward as a Transform on a TorchRL GymEnv, checked with TorchRL's own tools."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from torchrl.envs import GymEnv, TransformedEnv  # noqa: E402
from torchrl.envs.utils import check_env_specs  # noqa: E402

import ttr_tasks  # noqa: E402, F401
from ttr_adapters.batch import TTRRewardFunction  # noqa: E402
from ttr_adapters.torchrl import TTRRewardTransform  # noqa: E402
from ttr_core.errors import ConfigError  # noqa: E402

POINT = {"state": {"source": "obs", "indices": [0, 1]}, "goal_detection": {"source": "ttr_goal"},
         "collision_detection": {"source": "none"}, "transform": {"name": "progress", "params": {"scale": 10.0}},
         "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
         "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [41, 41]},
         "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15}}


def _env():
    return TransformedEnv(GymEnv("ttr_tasks:TTRPoint-v0"), TTRRewardTransform(POINT))


def test_the_transformed_env_passes_check_env_specs():
    check_env_specs(_env())


def test_rewards_are_the_progress_of_phi_between_the_steps_states():
    env = _env()
    rollout = env.rollout(40, break_when_any_done=False)
    reference = TTRRewardFunction(POINT)
    before = rollout["observation"][:, :2].double().numpy()
    after = rollout["next", "observation"][:, :2].double().numpy()
    phi_before, phi_after = reference.ttr.evaluate(before)[0], reference.ttr.evaluate(after)[0]
    reached = reference.in_set("goal", after)
    expected = np.where(reached, 0.0, 10.0 * (phi_before - phi_after)) + rollout["next", "reward_original"][:, 0].numpy()
    got = rollout["next", "reward"][:, 0].double().numpy()
    np.testing.assert_allclose(got[~reached], expected[~reached], rtol=1e-5, atol=1e-5)
    assert np.ptp(got) > 0


def test_a_state_or_flag_a_tensordict_cannot_hold_is_refused():
    with pytest.raises(ConfigError, match="state.source"):
        TTRRewardTransform({**POINT, "state": {"source": "attr", "path": "state"}})
    env = TransformedEnv(GymEnv("ttr_tasks:TTRPoint-v0"),
                         TTRRewardTransform({**POINT, "goal_detection": {"source": "info", "key": "is_success"}}))
    with pytest.raises(ConfigError, match="set_info_dict_reader"):
        env.rollout(3)


def test_torchrls_ppo_loss_trains_on_the_ttr_reward():
    """A collector, GAE and ClipPPOLoss from TorchRL itself: two updates on the transformed env move the policy."""
    from tensordict.nn import NormalParamExtractor, TensorDictModule
    from torchrl.collectors import Collector
    from torchrl.modules import ProbabilisticActor, TanhNormal, ValueOperator
    from torchrl.objectives import ClipPPOLoss
    from torchrl.objectives.value import GAE

    torch.manual_seed(0)
    env = _env()
    n_obs, n_act = env.observation_spec["observation"].shape[-1], env.action_spec.shape[-1]
    net = torch.nn.Sequential(torch.nn.Linear(n_obs, 32), torch.nn.Tanh(), torch.nn.Linear(32, 2 * n_act),
                              NormalParamExtractor())
    actor = ProbabilisticActor(TensorDictModule(net, in_keys=["observation"], out_keys=["loc", "scale"]),
                               spec=env.action_spec, in_keys=["loc", "scale"], distribution_class=TanhNormal,
                               return_log_prob=True)
    value = ValueOperator(torch.nn.Sequential(torch.nn.Linear(n_obs, 32), torch.nn.Tanh(), torch.nn.Linear(32, 1)),
                          in_keys=["observation"])
    loss = ClipPPOLoss(actor, value)
    advantage = GAE(gamma=0.99, lmbda=0.95, value_network=value)
    optimizer = torch.optim.Adam(loss.parameters(), lr=3e-3)
    before = [p.detach().clone() for p in actor.parameters()]
    collector = Collector(env, actor, frames_per_batch=128, total_frames=256, auto_register_policy_transforms=False)
    rewards = []
    for batch in collector:
        advantage(batch)
        losses = loss(batch.reshape(-1))
        total = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
        optimizer.zero_grad()
        total.backward()
        optimizer.step()
        rewards.append(batch["next", "reward"])
    collector.shutdown()
    assert any(not torch.equal(a, b.detach()) for a, b in zip(before, actor.parameters(), strict=True))
    shaped = torch.cat(rewards)
    assert torch.isfinite(shaped).all() and shaped.abs().sum() > 0


def test_a_reset_in_a_walled_start_warns_once():
    """TorchRL's reset, as the other wrappers': a start where the TTR is unreachable gets one
    UnreachableStartWarning per transform, with the count; an open layout none."""
    import warnings

    from ttr_adapters.start_watch import UnreachableStartWarning

    walled = {**POINT, "obstacles": [{"type": "box", "lower": [-1.0, -0.4], "upper": [-0.3, -0.3]},
                                     {"type": "box", "lower": [-0.4, -1.0], "upper": [-0.3, -0.3]}]}
    env = TransformedEnv(GymEnv("ttr_tasks:TTRPoint-v0"), TTRRewardTransform(walled))
    with pytest.warns(UnreachableStartWarning, match=r"1 of 1 episode start\(s\) lie where the TTR is unreachable"):
        env.reset()
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnreachableStartWarning)
        env.reset()  # once per transform
        open_env = _env()
        for _ in range(3):
            open_env.reset()
    from torchrl.envs import SerialEnv

    batched = TransformedEnv(SerialEnv(2, lambda: GymEnv("ttr_tasks:TTRPoint-v0")), TTRRewardTransform(walled))
    with pytest.warns(UnreachableStartWarning, match=r"2 of 2 episode start\(s\)"):
        batched.reset()
