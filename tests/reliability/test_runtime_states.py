"""States with no value (issue 30, class 2): NaN observations, or an infinite angle, never give a NaN
reward silently. By default one RuntimeStateError names the source, the env and the step; with
``state.nan: warn`` the state is read as the previous one, the rewards stay finite (also under
VecNormalize) and ``info["ttr/nan_states"]`` counts them."""

import gymnasium as gym
import numpy as np
import pytest
import yaml

import ttr_tasks  # noqa: F401 (registers TTRPoint-v0)
from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector
from ttr_adapters.nan_policy import RuntimeStateError, RuntimeStateWarning

POINT = "examples/point_ttr.yaml"
BAD_STEP = 3


class NaNAt(gym.ObservationWrapper):
    """Observations become NaN at step ``at`` of each episode (and only there)."""

    def __init__(self, env, at=BAD_STEP):
        super().__init__(env)
        self.at, self.t = at, 0

    def reset(self, **kwargs):
        self.t = 0
        return super().reset(**kwargs)

    def step(self, action):
        self.t += 1
        return super().step(action)

    def observation(self, obs):
        return np.full_like(obs, np.nan) if self.t == self.at else obs


def config(transform="progress", nan=None):
    data = yaml.safe_load(open(POINT))
    data["transform"] = {"name": transform}
    if nan is not None:
        data["state"] = {**data.get("state", {}), "nan": nan}
    return data


def make_env(**kwargs):
    return TTRReward(NaNAt(gym.make("ttr_tasks:TTRPoint-v0")), config(**kwargs))


def test_a_nan_observation_raises_one_error_naming_source_env_and_step():
    env = make_env()
    env.reset(seed=0)
    with pytest.raises(RuntimeStateError, match=r"state \(source 'obs'\): env 0 gave a state with no value at step"):
        for _ in range(BAD_STEP):
            env.step(env.action_space.sample())


@pytest.mark.parametrize("transform", ["progress", "potential", "ttr", "distance_progress"])
def test_warn_reads_the_bad_state_as_the_previous_one_and_counts_it(transform):
    """Every reward stays finite; the bad step's phi is the previous step's; the count shows in info."""
    params = {"distance_progress": {"target": [0.6, 0.6]}}.get(transform)
    data = config(transform, nan="warn")
    if params:
        data["transform"]["params"] = params
    env = TTRReward(NaNAt(gym.make("ttr_tasks:TTRPoint-v0")), data)
    env.reset(seed=0)
    infos, rewards = [], []
    with pytest.warns(RuntimeStateWarning, match="1 state"):
        for _ in range(BAD_STEP + 2):
            _, reward, *_, info = env.step(env.action_space.sample())
            rewards.append(reward)
            infos.append(info)
    assert np.isfinite(rewards).all()
    assert infos[BAD_STEP - 1]["ttr"] == infos[BAD_STEP - 2]["ttr"]  # the previous state's phi
    assert [i["ttr/nan_states"] for i in infos] == [0, 0, 1, 1, 1]
    if transform in ("progress", "potential", "distance_progress"):
        assert infos[BAD_STEP - 1].get("ttr/progress", infos[BAD_STEP - 1].get("ttr/shaping")) == pytest.approx(0, abs=0.02)


def test_vector_and_sb3_wrappers_raise_or_stay_finite_under_vecnormalize():
    """The batched path (gymnasium vector, SB3 VecEnv + VecNormalize): the same policy."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from ttr_adapters.sb3 import VecTTRReward

    def factory():
        return NaNAt(gym.make("ttr_tasks:TTRPoint-v0"))

    vector = TTRRewardVector(gym.vector.SyncVectorEnv([factory, factory]), config())
    vector.reset(seed=0)
    with pytest.raises(RuntimeStateError, match="env 0 gave a state with no value"):
        for _ in range(BAD_STEP):
            vector.step(vector.action_space.sample())
    venv = VecNormalize(VecTTRReward(DummyVecEnv([factory, factory]), config(nan="warn")))
    venv.reset()
    with pytest.warns(RuntimeStateWarning):
        rewards = [venv.step(np.array([venv.action_space.sample() for _ in range(2)]))[1] for _ in range(3 * BAD_STEP)]
    assert np.isfinite(rewards).all()


def test_an_infinite_angle_has_no_value_and_is_refused_in_the_batch_path():
    """A heading of inf on a periodic axis (no cell) raises, naming the row; finite rows pass."""
    fn = TTRRewardFunction("examples/car_ttr.yaml")
    states = np.array([[1.0, 1.0, 0.5], [1.0, 1.0, np.inf]])
    with pytest.raises(RuntimeStateError, match="env 1 gave a state with no value"):
        fn(states, env_reward=np.zeros(2), terminated=np.zeros(2, bool))
    fine = fn(states[:1], env_reward=np.zeros(1), terminated=np.zeros(1, bool))
    assert np.isfinite(fine.reward).all()


def test_torch_batches_follow_the_same_policy():
    torch = pytest.importorskip("torch")
    data = config(nan="warn")
    fn = TTRRewardFunction(data)
    prev = torch.tensor([[0.1, 0.1], [0.2, -0.3]], dtype=torch.float64)
    states = torch.tensor([[0.0, 0.0], [float("nan"), 0.0]], dtype=torch.float64)
    with pytest.warns(RuntimeStateWarning):
        out = fn(states, env_reward=torch.zeros(2), terminated=torch.zeros(2, dtype=torch.bool), prev_states=prev,
                 prev_ttr=fn.ttr.evaluate(prev)[0], valid_prev=torch.ones(2, dtype=torch.bool))
    assert torch.isfinite(out.reward).all() and out.reward[1] == 0.0
    assert out.parts["nan_states"].tolist() == [0, 1]
