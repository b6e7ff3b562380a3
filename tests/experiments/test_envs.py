"""The experiment's env stack: rescaled actions and the scale_to_goal rule."""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from ttr_experiments.config import RewardSpec, TaskSpec  # noqa: E402
from ttr_experiments.envs import VecRescaleAction, base_vec_env, start_potential  # noqa: E402

CAR = TaskSpec(env="batched_car", ttr_config="examples/car_ttr.yaml", n_envs=4)


def test_rescaled_actions_cover_the_env_box():
    """-1, 0 and +1 map to the low end, the middle and the high end of the env's action box."""
    venv = base_vec_env(CAR, 3)
    assert isinstance(venv, VecRescaleAction)
    assert venv.action_space.low.tolist() == [-1.0, -1.0] and venv.action_space.high.tolist() == [1.0, 1.0]
    venv.reset()
    sent = []
    inner_step = venv.venv.step_async
    venv.venv.step_async = lambda actions: (sent.append(np.array(actions)), inner_step(actions))
    venv.step(np.array([[-1.0, -1.0], [0.0, 0.0], [1.0, 1.0]], dtype=np.float32))
    np.testing.assert_allclose(sent[0], [[0.0, -1.0], [0.5, 0.0], [1.0, 1.0]])


def test_start_potential_is_the_mean_distance_over_start_states():
    """For a distance transform, the start potential is the mean distance of seeded start states to the target."""
    reward = RewardSpec(transform="distance", params={"target": [4.0, 4.0, 0.75], "weights": [1, 1, 0]})
    value = start_potential(CAR, reward, 0.99, samples=64)
    venv = base_vec_env(CAR, 32)
    states = []
    for k in range(2):
        venv.seed(12_345 + 32 * k)
        states.append(venv.reset()[:, :2])
    expected = np.mean(np.hypot(*(np.concatenate(states) - [4.0, 4.0]).T))
    assert value == pytest.approx(expected, rel=1e-5)
    assert 7.0 < value < 9.5  # start area (|x| <= 1, -4 <= y <= -3) to (4, 4)


def test_a_goal_inset_shrinks_the_ttrs_goal_box_and_nothing_else():
    """goal_inset: the TTR's goal box loses the inset on each side of each axis; the env, its events and the rest
    of the TTR config are the recipe's. phi is then 0 only inside the inset box and positive on the env's goal rim."""
    from ttr_adapters.batch import TTRRewardFunction
    from ttr_experiments.envs import reward_config

    task = TaskSpec(env="batched_car", kwargs={"layout": {"generator": "mixed", "seed": 502}},
                    ttr_config="examples/car_trap_ttr.yaml", ttr_from_env={"shape": [61, 61, 48], "inflate": 0.17})
    model = {"name": "diff_drive", "params": {"max_speed": 1.0, "min_speed": 0.0, "max_turn_rate": 1.0}}
    plain = reward_config(task, RewardSpec(transform="progress", model=model), 0.99)
    inset = reward_config(task, RewardSpec(transform="progress", model=model, goal_inset=[0.1, 0.1, 0.15]), 0.99)
    assert plain["goal"]["lower"] == [3.7, 3.7, 0.45] and plain["goal"]["upper"] == [4.3, 4.3, 1.05]
    np.testing.assert_allclose(inset["goal"]["lower"], [3.8, 3.8, 0.6])
    np.testing.assert_allclose(inset["goal"]["upper"], [4.2, 4.2, 0.9])
    assert {k: v for k, v in inset.items() if k != "goal"} == {k: v for k, v in plain.items() if k != "goal"}
    ttr = TTRRewardFunction(inset).ttr
    phi = ttr.evaluate(np.array([[4.0, 4.0, 0.75], [4.0, 4.0, 1.04], [4.28, 4.0, 0.75]]))[0]
    assert phi[0] < 0.02 and (phi[1:] > 0.05).all()  # the env's goal rim is short of the TTR's goal
    assert phi[1] == pytest.approx(1.04 - 0.9, abs=0.06)  # a turn in place at 1 rad/s, to the grid's accuracy


@pytest.mark.parametrize(("goal", "inset", "match"), [
    ({"type": "ball", "center": [0, 0], "radius": 1}, [0.1, 0.1], "not a box"),
    ({"type": "box", "lower": [0, 0], "upper": [1, 1]}, [0.1], "one inset per axis"),
    ({"type": "box", "lower": [0, 0], "upper": [1, 1]}, [0.5, 0.1], "leaves nothing of the goal box"),
])
def test_a_goal_inset_that_cannot_apply_is_refused_naming_it(goal, inset, match):
    from ttr_core.errors import ConfigError
    from ttr_experiments.envs import inset_goal

    with pytest.raises(ConfigError, match=match) as caught:
        inset_goal(goal, inset)
    assert caught.value.field == "goal_inset" and caught.value.value == inset


def test_a_goal_inset_reads_config_arithmetic_in_the_box():
    from ttr_experiments.envs import inset_goal

    shrunk = inset_goal({"type": "box", "lower": [0, "-pi/4"], "upper": [1, "pi/4"]}, [0.25, 0.1])
    np.testing.assert_allclose(shrunk["lower"], [0.25, -np.pi / 4 + 0.1])
    np.testing.assert_allclose(shrunk["upper"], [0.75, np.pi / 4 - 0.1])


def test_a_negative_goal_inset_is_refused_by_the_schema():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="goal_inset"):
        RewardSpec(transform="progress", goal_inset=[-0.1, 0.1, 0.1])
