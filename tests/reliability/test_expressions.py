"""State expressions (issue 30, class 11; issue 29's goal index): what can fail at run time is refused
when the config loads, or at the first reset with one ConfigError naming the field; never a bare
exception at every step, and an expression never calls the env."""

import gymnasium as gym
import numpy as np
import pytest
import yaml

import ttr_tasks  # noqa: F401 (registers TTRPoint-v0)
from ttr_adapters.config import load_env_config
from ttr_adapters.gymnasium import TTRReward
from ttr_core.errors import ConfigError

POINT = "examples/point_ttr.yaml"


def config(components, define=None):
    data = yaml.safe_load(open(POINT))
    data["state"] = {"source": "expression", "components": components, **({"define": define} if define else {})}
    return data


@pytest.mark.parametrize(("components", "message"), [
    (["obs[0] + 1/0", "obs[1]"], "divides by zero"),
    (["obs[0] * 9**9**9", "obs[1]"], "too large a number"),
    (["obs[0] + 1e999", "obs[1]"], "is not a finite real number"),
    (["atan2(obs[0])", "obs[1]"], "atan2() takes 2 arguments"),
    (["sin(obs[0], obs[1])", "obs[1]"], "sin() takes 1 argument"),
    ([" + ".join(["obs[0]"] * 20000), "obs[1]"], "characters long; at most"),
])
def test_what_would_fail_at_every_step_is_refused_when_the_config_loads(components, message):
    """Constant parts are computed once at load time; arities are checked; huge expressions refused."""
    with pytest.raises(ConfigError, match="state.components") as caught:
        load_env_config(config(components))
    assert message in str(caught.value)


@pytest.mark.parametrize(("components", "message"), [
    (["info['no_such_key']", "obs[1]"], "reads the key 'no_such_key' that this env's step does not have"),
    (["obs['a']", "obs[1]"], "cannot be read from this env's step"),
    (["obs[0]", "env.close"], "env.close is a method"),
    (["obs[0]", "env.reset"], "env.reset is a method"),
])
def test_what_the_env_lacks_is_one_error_at_the_first_reset(components, message):
    """A missing info key, a key on a Box observation, or a method: ConfigError naming the field at reset,
    and the env is never closed or reset by the expression."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), config(components))
    with pytest.raises(ConfigError, match=r"state\.components\[[01]\]") as caught:
        env.reset(seed=0)
    assert message in str(caught.value)


def test_a_goal_index_beyond_the_observation_names_the_goal_field():
    """goal_conditioned.goal with desired_goal[3] of a 3-vector: a ConfigError naming the field, not IndexError."""
    from ttr_adapters.config import GoalConditionSpec, StateSpec
    from ttr_adapters.extract import StateExtractor

    spec = StateSpec(source="expression", components=["observation[0]", "observation[1]"])
    goal = GoalConditionSpec(mode="per_goal", goal=["desired_goal[0]", "desired_goal[3]"])
    extractor = StateExtractor(spec, 2, goal)
    obs = {"observation": np.zeros(3), "desired_goal": np.zeros(3)}
    with pytest.raises(ConfigError, match=r"goal_conditioned\.goal\[1\]: 'desired_goal\[3\]' cannot be read"):
        extractor(None, obs, {})


def test_valid_expressions_still_read_the_same_state():
    """Folding constants does not change a value: 2*pi + obs[0] and sin(pi/2)*obs[1]."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), config(["obs[0] + 2*pi - tau", "sin(pi/2) * obs[1]"]))
    obs, info = env.reset(seed=0)
    assert info["ttr"] == pytest.approx(env.get_wrapper_attr("ttr")(np.asarray(obs[:2], dtype=float)))
