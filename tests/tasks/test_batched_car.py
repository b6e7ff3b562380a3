"""The torch-batched car: the same task as TTRCar-v0, stepped as tensors."""

import math

import numpy as np
import pytest

pytest.importorskip("torch")

from ttr_core.pipeline import TTRProblem  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402
from ttr_tasks.car_layout import BODY_RADIUS, car_ttr_config  # noqa: E402


def _place(env, poses):
    env.reset(seed=0)
    env.state[:, :3] = env.torch.as_tensor(np.asarray(poses, dtype=float))
    env.state[:, 3:] = 0.0


def test_spaces_and_seeded_reset_are_reproducible():
    """Observations lie in the observation space and the same seed gives the same starts."""
    env = BatchedCarEnv(num_envs=8)
    first, _ = env.reset(seed=3)
    again, _ = env.reset(seed=3)
    other, _ = env.reset(seed=4)
    assert first.shape == (8, 13) and env.single_observation_space.contains(first[0])
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    assert np.all((first[:, 0] >= -1) & (first[:, 0] <= 1) & (first[:, 1] >= -4) & (first[:, 1] <= -3))


def test_lidar_reads_the_distance_to_the_walls():
    """At the arena's centre facing +x, the forward, left, back and right rays read the closest box or 5 m."""
    env = BatchedCarEnv(num_envs=2, lidar_range=8.0)
    _place(env, [[-4.0, -4.0, 0.0], [-4.0, -4.0, math.pi / 2]])
    ranges = env.lidar(env.state).numpy()
    # from (-4, -4): the left wall's inner face is 1 m away along -x, the bottom wall 1 m along -y
    assert ranges[0, 4] == pytest.approx(1.0)   # behind (-x)
    assert ranges[0, 6] == pytest.approx(1.0)   # right (-y)
    assert ranges[1, 2] == pytest.approx(1.0)   # heading +y: the left ray points to -x
    assert ranges[0, 0] == pytest.approx(8.0)   # ahead along y = -4: nothing within 8 m (first box at x = 2.25 is above y = -2.5)


def test_collision_and_goal_terminate_with_the_sparse_outcome():
    """Driving into a wall gives -400 and a collision; standing in S_g gives +1000 and success."""
    env = BatchedCarEnv(num_envs=2)
    _place(env, [[4.0 - 0.05, -4.0, 0.0], [4.0, 4.0, 0.75]])
    env.state[0, 0] = 5.0 - BODY_RADIUS - 0.05
    obs, reward, terminated, truncated, info = env.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert reward.tolist() == [-400.0, 1000.0]
    assert info["collision"].tolist() == [True, False] and info["is_success"].tolist() == [False, True]
    assert terminated.all() and not truncated.any()


def test_same_step_autoreset_keeps_the_real_last_observation():
    """The step that ends an episode returns a reset observation; final_obs holds the last one."""
    env = BatchedCarEnv(num_envs=1)
    _place(env, [[4.0, 4.0, 0.75]])
    obs, _, terminated, _, info = env.step(np.array([[0.0, 0.0]]))
    assert terminated[0] and info["_final_obs"][0]
    assert info["final_obs"][0, :2] == pytest.approx([4.0, 4.0], abs=1e-6)
    assert -4.0 <= obs[0, 1] <= -3.0  # back in the start area
    np.testing.assert_allclose(info["terminal_state"][0], [4.0, 4.0, 0.75], atol=1e-6)


@pytest.mark.parametrize("backend", ["numba", "torch"])
def test_a_step_leaves_the_tensors_it_returned_before_untouched(backend):
    """Each step writes new state and observation tensors: what a learner kept from the last
    step (the state, the final observation of an env that reset) does not change under it."""
    env = BatchedCarEnv(num_envs=2, backend=backend)
    env.reset(seed=0)
    _place(env, [[4.0, 4.0, 0.75], [-3.0, -3.5, 0.0]])  # env 0 in the goal: it resets this step
    state = env.state
    kept = state.clone()
    obs, _, _, _, info = env.step_tensors(np.array([[1.0, 0.5], [1.0, 0.5]]))
    assert env.state is not state and bool((state == kept).all())
    final = info["final_obs"].clone()
    env.step_tensors(np.array([[1.0, 0.5], [1.0, 0.5]]))
    assert bool((info["final_obs"] == final).all()) and obs.data_ptr() != info["final_obs"].data_ptr()


def test_time_limit_truncates():
    """An episode that neither collides nor succeeds is truncated after max_episode_steps."""
    env = BatchedCarEnv(num_envs=1, max_episode_steps=5)
    env.reset(seed=0)
    for _ in range(5):
        _, _, terminated, truncated, _ = env.step(np.array([[0.0, 0.0]]))
    assert truncated[0] and not terminated[0]


def test_lag_makes_the_speed_follow_the_command():
    """The speed rises toward the command with the first-order lag, not at once."""
    env = BatchedCarEnv(num_envs=1, lag=0.2, dt=0.1, substeps=2)
    _place(env, [[0.0, -3.5, math.pi / 2]])
    obs, *_ = env.step(np.array([[1.0, 0.0]]))
    assert 0.3 < obs[0, 3] < 0.9


@pytest.mark.parametrize("layout", ["paper", "blocked", "trap"])
def test_greedy_ttr_controller_reaches_the_goal(layout):
    """One-step greedy descent of the Dubins TTR drives >= 80 % of 16 batched cars to S_g in every layout."""
    env = BatchedCarEnv(num_envs=16, layout=layout)
    phi = TTRProblem.from_config(env.ttr_config()).solve()
    env.reset(seed=1)
    done = np.zeros(16, dtype=bool)
    success = np.zeros(16, dtype=bool)
    turns = np.linspace(-1, 1, 9)
    for _ in range(300):
        s = env.low_dim_state()
        candidates = []
        for w in turns:  # the Dubins model over one control period at full speed
            x = s.copy()
            for _ in range(5):
                x = x + 0.02 * np.stack([np.cos(x[:, 2]), np.sin(x[:, 2]), np.full(len(x), w)], 1)
            candidates.append(phi(x))
        action = np.stack([np.ones(16), turns[np.argmin(np.stack(candidates), 0)]], 1)
        _, _, terminated, truncated, info = env.step(action)
        success |= info["is_success"] & ~done
        done |= terminated | truncated
        if done.all():
            break
    assert success.mean() >= 0.8, success


def test_ttr_config_is_the_layouts():
    """The env derives the layout's TTR config (the same as the pybullet car's)."""
    assert BatchedCarEnv(num_envs=1, layout="blocked").ttr_config() == car_ttr_config("blocked")


@pytest.mark.parametrize("layout", ["paper", "trap"])
def test_numba_and_torch_backends_take_the_same_steps(layout):
    """In float64 the compiled CPU kernels and the tensor code give the same observations, rewards and resets."""
    torch = pytest.importorskip("torch")
    envs = [BatchedCarEnv(num_envs=64, layout=layout, dtype="float64", backend=b) for b in ("torch", "numba")]
    first = [env.reset(seed=7)[0] for env in envs]
    np.testing.assert_allclose(first[0], first[1], atol=1e-9)
    generator = torch.Generator().manual_seed(0)
    ends = 0
    for _ in range(150):
        actions = torch.rand((64, 2), generator=generator, dtype=torch.float64) * torch.tensor([1.2, 2.4]) - torch.tensor([0.1, 1.2])
        torch_step, numba_step = (env.step_tensors(actions) for env in envs)
        for a, b in zip(torch_step[:4], numba_step[:4], strict=True):
            np.testing.assert_allclose(a.numpy(), b.numpy(), atol=1e-9)
        for key in ("final_obs", "terminal_state", "is_success", "collision"):
            np.testing.assert_allclose(torch_step[4][key].numpy(), numba_step[4][key].numpy(), atol=1e-9)
        ends += int((torch_step[2] | torch_step[3]).sum())
    assert ends > 10  # episodes ended and restarted on both backends alike


def test_float32_default_follows_the_float64_steps():
    """The float32 default stays within 1 cm of the float64 car over 100 steps without an episode end."""
    envs = [BatchedCarEnv(num_envs=8, dtype=d) for d in ("float32", "float64")]
    for env in envs:
        _place(env, [[-4.0 + 0.5 * i, -4.0, 1.5] for i in range(8)])
    for _ in range(100):
        steps = [env.step(np.tile([0.3, 0.05], (8, 1))) for env in envs]
        assert not steps[1][2].any() and not steps[1][3].any()
    np.testing.assert_allclose(envs[0].state.numpy(), envs[1].state.numpy(), atol=1e-2)


def test_bad_backend_and_dtype_are_refused():
    """An unknown backend or dtype, or numba on a non-CPU device, raises naming the value."""
    with pytest.raises(ValueError, match="backend='jax'"):
        BatchedCarEnv(num_envs=1, backend="jax")
    with pytest.raises(ValueError, match="dtype='float16'"):
        BatchedCarEnv(num_envs=1, dtype="float16")
    with pytest.raises(ValueError, match="CPU only"):
        BatchedCarEnv(num_envs=1, backend="numba", device="meta")
