"""State expressions: arithmetic on observations, whitelisted, one env or N envs alike."""

import math

import gymnasium as gym
import numpy as np
import pytest

import ttr_adapters
from ttr_adapters.config import StateSpec, load_env_config
from ttr_adapters.expressions import compile_expression, wrap_angle
from ttr_adapters.extract import StateExtractor
from ttr_adapters.state_checks import check_expression_names
from ttr_core.errors import ConfigError

POINT = {
    "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
    "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [21, 21]},
    "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15},
}


def test_scale_offset_and_angle_match_numpy():
    """Scaling, offsets and atan2 of a (cos, sin) pair give numpy's values."""
    obs = {"observation": np.array([0.26, -0.14, 0.0, 0.0, math.cos(2.5), math.sin(2.5)])}
    spec = StateSpec(source="expression", define={"h": "atan2(observation[5], observation[4])"},
                     components=["100*observation[0] + 3", "-100*observation[-5]", "h", "wrap_angle(h + pi)"])
    state = StateExtractor(spec, 4)(None, obs, {})
    assert state == pytest.approx([29.0, 14.0, 2.5, 2.5 - math.pi])


def test_batched_observations_give_each_row_its_own_state():
    """An (N, k) Dict observation gives (N, n) states, row i equal to the single-env state of row i."""
    rng = np.random.default_rng(0)
    batch = {"observation": rng.normal(size=(5, 6)), "desired_goal": rng.normal(size=(5, 6))}
    spec = StateSpec(source="expression", components=["2*(observation[0] - desired_goal[0])", "hypot(observation[1], 3)",
                                                      "1.5"])
    extract = StateExtractor(spec, 3)
    states = extract(None, batch, {}, batched=True)
    assert states.shape == (5, 3)
    for i in range(5):
        row = extract(None, {k: v[i] for k, v in batch.items()}, {})
        assert np.array_equal(states[i], row)


def test_info_and_env_attributes_are_names():
    """info['key'] reads the step's info and env.state reads the unwrapped env's attribute."""
    env = gym.make("Pendulum-v1")
    env.reset(seed=0)
    spec = StateSpec(source="expression", components=["env.state[0]", "info['speed'] * 2"])
    state = StateExtractor(spec, 2)(env, np.zeros(3), {"speed": 0.25})
    assert state == pytest.approx([env.unwrapped.state[0], 0.5])


@pytest.mark.parametrize("text, what", [
    ("__import__('os').system('true')", "__import__"),
    ("obs.__class__", "Attribute"),
    ("env._np_random", "Attribute"),
    ("(lambda: 1)()", "Call"),
    ("lambda: 1", "Lambda"),
    ("[x for x in obs]", "ListComp"),
    ("obs[0:2]", "subscript"),
    ("open('f')", "'open'"),
    ("cos", "without a call"),
])  # fmt: skip
def test_anything_outside_the_whitelist_is_refused_naming_the_field(text, what):
    """No construct outside the whitelist is compiled; the error names the field and the construct."""
    with pytest.raises(ConfigError, match=r"state\.components\[1\].*" + what.replace("(", r"\(")) as info:
        compile_expression(text, "state.components[1]")
    assert info.value.field == "state.components[1]"


def test_config_errors_name_their_field():
    """Syntax errors, components without source: expression, and a define that shadows obs each name the field."""
    base = {**POINT, "state": {"source": "expression", "components": ["obs[0]", "obs[1"]}}
    with pytest.raises(ConfigError, match=r"state\.components\[1\].*not a valid expression"):
        load_env_config(base)
    with pytest.raises(ConfigError, match="state.components needs state.source: expression"):
        load_env_config({**POINT, "state": {"source": "obs", "components": ["obs[0]"]}})
    with pytest.raises(ConfigError, match="'obs' cannot be defined"):
        load_env_config({**POINT, "state": {"source": "expression", "define": {"obs": "1"}, "components": ["1", "2"]}})


def test_an_unknown_name_is_caught_when_the_env_is_wrapped():
    """A misspelt Dict key fails at wrap time, naming the field and the names there are."""
    space = gym.spaces.Dict({"observation": gym.spaces.Box(-1, 1, (4,)), "desired_goal": gym.spaces.Box(-1, 1, (2,))})
    spec = StateSpec(source="expression", define={"gx": "desired_goal[0]"}, components=["observation[0] - gx",
                                                                                        "desird_goal[1]"])
    with pytest.raises(ConfigError, match=r"state\.components\[1\]: unknown name 'desird_goal'.*desired_goal") as info:
        check_expression_names(spec, None, space)
    assert info.value.field == "state.components[1]"
    check_expression_names(spec.model_copy(update={"components": ["observation[0] - gx", "desired_goal[1]"]}), None,
                           space)


def test_wrapped_env_reward_uses_the_expression_state():
    """TTRPoint-v0 wrapped with state expressions: info['ttr'] is phi at (obs[0], obs[1])."""
    env = ttr_adapters.make({**POINT, "env": {"id": "ttr_tasks:TTRPoint-v0"},
                             "state": {"source": "expression", "components": ["obs[0]", "1 * obs[1] + 0"]},
                             "goal_detection": {"source": "ttr_goal"}})  # fmt: skip
    env.reset(seed=0)
    obs, _, _, _, info = env.step(env.action_space.sample())
    assert info["ttr"] == pytest.approx(env.get_wrapper_attr("ttr")(obs[:2].astype(float)))


def test_wrap_angle_is_in_minus_pi_to_pi():
    """wrap_angle maps every angle into [-pi, pi) and keeps it modulo 2 pi."""
    angles = np.linspace(-20, 20, 1001)
    wrapped = wrap_angle(angles)
    assert np.all((wrapped >= -math.pi) & (wrapped < math.pi))
    assert np.allclose(np.cos(wrapped), np.cos(angles)) and np.allclose(np.sin(wrapped), np.sin(angles))


def test_where_and_comparisons_select_element_wise_for_one_env_and_a_vector():
    from ttr_adapters.expressions import compile_expression

    fn = compile_expression("where(obs[0] >= 0, obs[1], -obs[1])", "state.components[0]")
    assert float(fn({"obs": np.array([1.0, 2.0])})) == 2.0
    np.testing.assert_array_equal(fn({"obs": np.array([[1.0, 2.0], [-1.0, 2.0], [0.0, 3.0]])}), [2.0, -2.0, 3.0])


def test_the_offset_to_the_nearest_of_three_landmarks_is_one_expression():
    """pick(argmin(distances), offsets) gives each row the offset of its nearest landmark (first on ties)."""
    from ttr_adapters.expressions import compile_expression

    d = "hypot(obs[0], obs[1]), hypot(obs[2], obs[3]), hypot(obs[4], obs[5])"
    dx = compile_expression(f"pick(argmin({d}), obs[0], obs[2], obs[4])", "state.components[0]")
    dy = compile_expression(f"pick(argmin({d}), obs[1], obs[3], obs[5])", "state.components[1]")
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(200, 6))
    nearest = np.argmin(np.hypot(obs[:, 0::2], obs[:, 1::2]), axis=1)
    np.testing.assert_array_equal(dx({"obs": obs}), obs[np.arange(200), 2 * nearest])
    np.testing.assert_array_equal(dy({"obs": obs}), obs[np.arange(200), 2 * nearest + 1])
    one = obs[7]
    assert float(dx({"obs": one})) == one[2 * nearest[7]]


@pytest.mark.parametrize("text, match", [
    ("obs[0] / 0", "divides by zero"), ("obs[0] / (2 - 2)", "divides by zero"),
    ("argmin(obs[0])", "2 or more"), ("pick(0, obs[0])", "3 or more"), ("where(obs[0] > 0, 1)", "3 arguments"),
    ("obs[0] == 1", "Compare"), ("0 < obs[0] < 1", "Compare"),
])
def test_selection_mistakes_are_refused_when_the_config_loads(text, match):
    from ttr_adapters.expressions import compile_expression

    with pytest.raises(ConfigError, match=match):
        compile_expression(text, "state.components[0]")
