"""The batched reward function on numpy arrays and on torch tensors."""

import numpy as np
import pytest

from ttr_adapters.batch import TTRRewardFunction

CONFIG = "examples/point_ttr.yaml"


@pytest.fixture(scope="module")
def reward_fn():
    return TTRRewardFunction(CONFIG)


def test_numpy_rewards_follow_eq_approx_r(reward_fn):
    """Intermediate states get -phi, goal states +1000, obstacle-free configs never collide."""
    states = np.array([[0.0, 0.0], [0.6, 0.6], [-0.5, 0.2]])
    out = reward_fn(states, env_reward=np.zeros(3), terminated=np.zeros(3, bool))
    phi = reward_fn.ttr(states)
    assert out.reward[1] == 1000.0
    np.testing.assert_allclose(out.reward[[0, 2]], -phi[[0, 2]])
    np.testing.assert_allclose(out.parts["ttr"], phi)


def test_collision_flag_overrides_goal(reward_fn):
    """A transition flagged as collided gets -400 even inside the goal."""
    out = reward_fn(np.array([[0.6, 0.6]]), env_reward=np.zeros(1), terminated=np.ones(1, bool),
                    collided=np.ones(1, bool))
    assert out.reward.tolist() == [-400.0]


@pytest.mark.parametrize("transform", ["ttr", "sparse", "potential", "distance"])
def test_torch_matches_numpy(transform):
    """Every transform gives the numpy result on torch tensors, and returns tensors on the input's device."""
    torch = pytest.importorskip("torch")
    params = {"distance": {"target": [0.6, 0.6]}}.get(transform, {})
    import yaml

    from ttr_core.config.schema import load_config  # noqa: F401  (config loading is shared with the wrappers)

    config = yaml.safe_load(open(CONFIG))
    config["transform"] = {"name": transform, "params": params}
    reward_fn = TTRRewardFunction(config)
    rng = np.random.default_rng(0)
    states = rng.uniform(-1, 1, size=(64, 2))
    states[:5] = [0.6, 0.6]
    prev = rng.uniform(-1, 1, size=(64, 2))
    kwargs = dict(env_reward=rng.normal(size=64), terminated=rng.random(64) < 0.2, valid_prev=rng.random(64) < 0.9)
    ref = reward_fn(states, prev_ttr=reward_fn.ttr(prev), **kwargs)
    tensor_kwargs = {k: torch.as_tensor(v) for k, v in kwargs.items()}
    out = reward_fn(torch.as_tensor(states), prev_ttr=reward_fn.ttr.evaluate(torch.as_tensor(prev))[0], **tensor_kwargs)
    assert isinstance(out.reward, torch.Tensor) and out.reward.device == torch.device("cpu")
    np.testing.assert_allclose(out.reward.numpy(), ref.reward, atol=1e-9)
    for name, part in ref.parts.items():
        np.testing.assert_allclose(out.parts[name].numpy(), part, atol=1e-9)


def test_torch_float32_stays_float32(reward_fn):
    """float32 tensors in give float32 rewards (no silent upcast on the device)."""
    torch = pytest.importorskip("torch")
    states = torch.zeros((4, 2), dtype=torch.float32)
    out = reward_fn(states, env_reward=torch.zeros(4), terminated=torch.zeros(4, dtype=torch.bool))
    assert out.reward.dtype == torch.float32


def test_a_config_without_a_transform_gets_the_recipe_and_ttr_check_says_so(tmp_path):
    """No ``transform`` section: the recommended ``progress`` (phi(s) - phi(s'), 0 on the first step,
    -400 on a collision), and ``ttr check`` names it as the default; a named transform is not called one."""
    import subprocess
    import sys

    import yaml

    from ttr_plugins.transforms.shaping import TTRProgressReward

    config = yaml.safe_load(open(CONFIG))
    del config["transform"]
    fn = TTRRewardFunction(config)
    assert type(fn.transform) is TTRProgressReward
    states, prev = np.array([[0.0, 0.0]]), np.array([[-0.5, -0.5]])
    out = fn(states, env_reward=np.zeros(1), terminated=np.zeros(1, bool), prev_states=prev,
             prev_ttr=fn.ttr(prev), valid_prev=np.ones(1, bool))
    np.testing.assert_allclose(out.reward, fn.ttr(prev) - fn.ttr(states))
    path = tmp_path / "no_transform.yaml"
    path.write_text(yaml.safe_dump(config))
    lines = {}
    for name, source in (("default", path), ("named", CONFIG)):
        run = subprocess.run([sys.executable, "-m", "ttr_core.cli", "check", str(source)], capture_output=True,
                             text=True, timeout=120)
        assert run.returncode == 0, run.stderr
        lines[name] = next(line for line in run.stdout.splitlines() if "reward:" in line)
    assert lines["default"].strip() == "reward: progress {} (the default: the config names no transform)"
    assert lines["named"].strip() == "reward: ttr {'scale': 1.0}"
