"""The PettingZoo adapters: per-agent TTR rewards on a ParallelEnv and through the AEC API."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import api_test, parallel_api_test  # noqa: E402

from ttr_adapters.episodes import EPISODE_KEY  # noqa: E402
from ttr_adapters.pettingzoo import TTRRewardParallel, agent_sections, ttr_aec  # noqa: E402
from ttr_core.errors import ConfigError  # noqa: E402
from ttr_tasks.multi_car import MultiCarEnv  # noqa: E402

CONFIG = "examples/multi_car_ttr.yaml"


@pytest.fixture(scope="module")
def wrapped():
    return TTRRewardParallel(MultiCarEnv(num_cars=2), CONFIG)


def test_wrapped_env_passes_the_parallel_api_test(wrapped):
    """pettingzoo.test.parallel_api_test accepts the TTR-wrapped multi-car env."""
    parallel_api_test(wrapped, num_cycles=200)


def test_aec_wrapper_passes_the_aec_api_test():
    """ttr_aec gives an AEC env that passes pettingzoo.test.api_test (rewards and _cumulative_rewards consistent)."""
    api_test(ttr_aec(MultiCarEnv(num_cars=2), CONFIG), num_cycles=100)


def test_each_agent_is_rewarded_by_its_own_ttr(wrapped):
    """Each agent's reward is the env's plus its progress phi_i(s) - phi_i(s'); the agents' TTRs have different goals."""
    obs, infos = wrapped.reset(seed=3)
    fn0, fn1 = wrapped.rewards_fn["car_0"], wrapped.rewards_fn["car_1"]
    assert fn0 is not fn1
    goal0 = np.array([[4.0, 4.0, 0.8]])
    assert fn0.ttr(goal0)[0] < 0.5 < fn1.ttr(goal0)[0]
    before = {a: infos[a]["state"] for a in wrapped.agents}
    _, rewards, terms, _, infos = wrapped.step({a: np.array([0.8, 0.2], np.float32) for a in wrapped.agents})
    for agent in ("car_0", "car_1"):
        fn = wrapped.rewards_fn[agent]
        expected = fn.ttr(before[agent][None])[0] - fn.ttr(infos[agent]["state"][None])[0]
        assert not terms[agent]
        assert rewards[agent] == pytest.approx(expected, abs=1e-9)
        assert infos[agent]["reward_original"] == 0.0 and infos[agent]["ttr"] == pytest.approx(
            fn.ttr(infos[agent]["state"][None])[0])


def test_a_collision_between_cars_ends_with_the_collision_reward():
    """Two cars driven into each other both collide: -400 plus their progress, and leave the agents."""
    env = TTRRewardParallel(MultiCarEnv(num_cars=2), CONFIG)
    env.reset(seed=0)
    base = env.unwrapped
    base.states["car_0"] = np.array([0.0, -2.0, 0.0])
    base.states["car_1"] = np.array([0.36, -2.0, np.pi])
    for agent in base.agents:
        env._agents[agent].start(base, None, base._info(agent))
    _, rewards, terms, _, infos = env.step({a: np.array([1.0, 0.0], np.float32) for a in base.agents})
    assert terms == {"car_0": True, "car_1": True} and infos["car_0"]["collision"]
    assert all(-420 < rewards[a] < -380 for a in rewards)
    assert env.agents == []
    assert infos["car_0"][EPISODE_KEY]["shaped"] == pytest.approx(rewards["car_0"])


def test_random_rollout_episode_sums_match_the_rewards():
    """Over a random rollout each agent's ttr_episode['shaped'] is the sum of its rewards."""
    env = TTRRewardParallel(MultiCarEnv(num_cars=2, max_cycles=40), CONFIG)
    env.reset(seed=1)
    totals = {a: 0.0 for a in env.possible_agents}
    ended = {}
    rng = np.random.default_rng(0)
    while env.agents:
        actions = {a: env.action_space(a).sample() if rng.random() < 0.5 else np.array([1.0, 0.0], np.float32)
                   for a in env.agents}
        _, rewards, terms, truncs, infos = env.step(actions)
        for agent, reward in rewards.items():
            totals[agent] += reward
            if terms[agent] or truncs[agent]:
                ended[agent] = infos[agent][EPISODE_KEY]["shaped"]
    assert set(ended) == {"car_0", "car_1"}
    for agent, total in ended.items():
        assert total == pytest.approx(totals[agent])


def test_one_shared_section_serves_every_agent():
    """A config without 'agents' is one section for all: every agent gets the same TTR function."""
    import yaml

    config = yaml.safe_load(open(CONFIG))
    shared = {**config["common"], "goal": config["agents"]["car_0"]["goal"]}
    env = TTRRewardParallel(MultiCarEnv(num_cars=2), shared)
    assert env.rewards_fn["car_0"] is env.rewards_fn["car_1"]


@pytest.mark.parametrize("agents, match", [
    ({"car_0": {}, "car_9": {}}, r"unknown agents \['car_9'\] and lacks \['car_1'\]"),
    ({"car_0": {}}, r"lacks \['car_1'\]"),
])
def test_agent_sections_must_match_the_env(agents, match):
    """An agents section naming agents the env lacks, or missing one, raises naming both lists."""
    with pytest.raises(ConfigError, match=match):
        agent_sections({"common": {}, "agents": agents}, ["car_0", "car_1"])


def test_common_is_deep_merged_into_each_agent():
    """Nested fields of common survive an agent's partial override."""
    sections = agent_sections({"common": {"model": {"name": "dubins", "params": {"speed": 1.0, "max_turn_rate": 1.0}}},
                               "agents": {"a": {"model": {"params": {"speed": 2.0}}}}}, ["a"])
    assert sections["a"]["model"] == {"name": "dubins", "params": {"speed": 2.0, "max_turn_rate": 1.0}}


def test_third_party_mpe2_env_wraps_from_a_config_file():
    """mpe2's simple_v3 (a point to a landmark) takes the TTR reward of examples/mpe_simple_ttr.yaml alone."""
    simple_v3 = pytest.importorskip("mpe2.simple_v3", reason="mpe2 is not installed (dev extra)")
    env = TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=25),
                            "examples/mpe_simple_ttr.yaml")
    obs, _ = env.reset(seed=0)
    fn = env.rewards_fn["agent_0"]
    for _ in range(3):  # the progress transform adds phi(s) - phi(s') to the env's own reward
        before = fn.ttr(obs["agent_0"][None, 2:4].astype(float))[0]
        obs, rewards, _, _, infos = env.step({"agent_0": np.array([0, 1, 0, 1, 0], np.float32)})
        after = fn.ttr(obs["agent_0"][None, 2:4].astype(float))[0]
        assert rewards["agent_0"] == pytest.approx(infos["agent_0"]["reward_original"] + before - after, abs=1e-9)
    assert before != after
    assert infos["agent_0"]["ttr"] == pytest.approx(after)
    # the TTR of the isotropic model is the distance to the landmark over the speed
    assert after == pytest.approx(max(0.0, np.linalg.norm(obs["agent_0"][2:4]) - 0.05) / 1.0, abs=0.03)
    parallel_api_test(TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=25),
                                        "examples/mpe_simple_ttr.yaml"), num_cycles=30)


def test_info_keys_follow_every_step_on_an_env_that_reuses_its_info_dicts():
    """mpe2 hands back the same info dict every step: ttr/<part> must be this step's value, not the first's."""
    simple_v3 = pytest.importorskip("mpe2.simple_v3", reason="mpe2 is not installed (dev extra)")
    env = TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=25),
                            "examples/mpe_simple_ttr.yaml")
    env.reset(seed=0)
    seen, dicts = [], set()
    for _ in range(4):
        _, rewards, _, _, infos = env.step({"agent_0": np.array([0, 1, 0, 1, 0], np.float32)})
        info = infos["agent_0"]
        dicts.add(id(info))
        assert info["ttr/ttr"] == info["ttr"] and info["ttr/progress"] == pytest.approx(
            rewards["agent_0"] - info["reward_original"])
        seen.append(info["ttr/ttr"])
    assert len(dicts) == 1  # the env did reuse its dict, so the test exercised the stale case
    assert len(set(seen)) == 4  # and the keys changed with every step


def test_state_expressions_serve_each_agent():
    """mpe2's simple_v3 with the state written as expressions gives each step the same phi as obs indices."""
    import yaml

    simple_v3 = pytest.importorskip("mpe2.simple_v3", reason="mpe2 is not installed (dev extra)")
    config = yaml.safe_load(open("examples/mpe_simple_ttr.yaml"))
    by_index = TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=25), config)
    config["state"] = {"source": "expression", "define": {"dx": "obs[2]"}, "components": ["dx", "1.0 * obs[3]"]}
    by_expression = TTRRewardParallel(simple_v3.parallel_env(continuous_actions=True, max_cycles=25), config)
    for env in (by_index, by_expression):
        env.reset(seed=0)
    for _ in range(3):
        action = {"agent_0": np.array([0, 1, 0, 1, 0], np.float32)}
        (_, r1, _, _, i1), (_, r2, _, _, i2) = by_index.step(action), by_expression.step(action)
        assert i1["agent_0"]["ttr"] == i2["agent_0"]["ttr"] and r1 == r2
