"""The paper's two tasks as pybullet gymnasium envs: API, physics, geometry and a TTR controller."""

import numpy as np
import pytest

pytest.importorskip("pybullet")
import gymnasium as gym  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

import ttr_tasks  # noqa: E402,F401
from ttr_core.pipeline import TTRProblem  # noqa: E402

IDS = ["ttr_tasks:TTRCar-v0", "ttr_tasks:TTRPlanarQuad-v0"]


@pytest.fixture(scope="module")
def car():
    env = gym.make(IDS[0])
    yield env
    env.close()


@pytest.fixture(scope="module")
def quad():
    env = gym.make(IDS[1])
    yield env
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes(env_id):
    """gymnasium's env checker passes on the unwrapped env, rendering included."""
    env = gym.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_seeded_episodes_are_reproducible(env_id):
    """The same seed and actions give the same observations."""
    runs = []
    for _ in range(2):
        env = gym.make(env_id)
        obs, _ = env.reset(seed=5)
        env.action_space.seed(3)
        trace = [obs]
        for _ in range(15):
            trace.append(env.step(env.action_space.sample())[0])
        runs.append(np.array(trace))
        env.close()
    np.testing.assert_array_equal(runs[0], runs[1])


@pytest.mark.parametrize("env_id", IDS)
def test_render_shows_the_goal(env_id):
    """rgb_array renders an image in which the green goal marker is visible."""
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    env.close()
    assert image.shape == (320, 320, 3) and image.dtype == np.uint8
    green = (image[..., 1] > 100) & (image[..., 0] < 80) & (image[..., 2] < 80)
    assert green.sum() > 50


def test_car_lidar_reads_the_wall_distance(car):
    """At (4, -4) facing east, the forward and the rightward rays read the 1 m to the walls; backwards is open."""
    base = car.unwrapped
    car.reset(seed=0)
    c = base._world.client
    c.resetBasePositionAndOrientation(base.robot, [4.0, -4.0, 0.065], c.getQuaternionFromEuler([0, 0, 0]))
    obs = base._observation()
    assert obs[5] == pytest.approx(1.0, abs=0.02)  # d1 along the heading: the wall's face is at x = 5
    assert obs[9] > 2.0  # d5 points backwards, towards open floor
    assert obs[11] == pytest.approx(1.0, abs=0.02)  # d7 at 270 degrees: the south wall at y = -5


def test_car_tracks_commands_and_collides_with_walls(car):
    """A forward command moves the robot at about that speed; driving into a wall terminates with -400."""
    base = car.unwrapped
    car.reset(seed=0)
    c = base._world.client
    c.resetBasePositionAndOrientation(base.robot, [0.0, -3.5, 0.065], c.getQuaternionFromEuler([0, 0, -np.pi / 2]))
    for _ in range(10):
        obs, reward, terminated, _, info = car.step(np.array([0.8, 0.0], dtype=np.float32))
    assert obs[3] == pytest.approx(0.8, abs=0.1)  # forward speed
    for _ in range(30):
        obs, reward, terminated, _, info = car.step(np.array([1.0, 0.0], dtype=np.float32))
        if terminated:
            break
    assert terminated and info["collision"] and reward == -400.0


def test_car_goal_region_terminates_with_success(car):
    """A robot placed in S_g with the goal heading terminates with +1000."""
    base = car.unwrapped
    car.reset(seed=0)
    c = base._world.client
    c.resetBasePositionAndOrientation(base.robot, [4.0, 4.0, 0.065], c.getQuaternionFromEuler([0, 0, 0.75]))
    _, reward, terminated, _, info = car.step(np.array([0.0, 0.0], dtype=np.float32))
    assert terminated and info["is_success"] and reward == 1000.0


@pytest.mark.parametrize(("layout", "collides"), [("paper", False), ("blocked", True), ("slab", True)])
def test_quad_blocked_layout_closes_the_straight_line(layout, collides):
    """Hovering at (4, 7), on the straight line from the start to S_g, collides only with a slab."""
    env = gym.make(IDS[1], layout=layout)
    env.reset(seed=0)
    base = env.unwrapped
    base._state = np.array([4.0, 0.0, 7.0, 0.0, 0.0, 0.0])
    base._set_state(base._state)
    hover = base.model.mass * base.model.gravity / 2
    _, reward, terminated, _, info = env.step(np.array([hover, hover], dtype=np.float32))
    env.close()
    assert info["collision"] is collides and terminated is collides
    assert reward == (-400.0 if collides else 0.0)


def test_quad_unknown_layout_names_the_valid_ones():
    """A misspelt quadrotor layout raises naming the valid ones."""
    with pytest.raises(ValueError, match="blocked"):
        gym.make(IDS[1], layout="blokced")


def test_quad_hover_thrust_holds_altitude_and_torque_sign(quad):
    """Level hover thrust keeps z; T1 > T2 pitches up (omega > 0), as in Eq. (6d_quad)."""
    base = quad.unwrapped
    quad.reset(seed=0)
    base._state = np.array([3.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    base._set_state(base._state)
    hover = base.model.mass * base.model.gravity / 2
    for _ in range(10):
        obs, *_ = quad.step(np.array([hover, hover], dtype=np.float32))
    assert obs[2] == pytest.approx(3.0, abs=0.02) and abs(obs[0] - 3.0) < 0.01
    obs, *_ = quad.step(np.array([hover + 1.0, hover - 1.0], dtype=np.float32))
    assert obs[5] > 0  # omega
    assert obs[5] == pytest.approx(base.model.arm_length * 2.0 / base.model.inertia * 0.05, rel=0.1)


@pytest.mark.parametrize(("env_id", "path"), [(IDS[0], "examples/car_ttr.yaml"), (IDS[1], "examples/quad_ttr.yaml")])
def test_example_config_matches_the_env_geometry(env_id, path):
    """The shipped example config solves the same TTR problem the env derives from its own geometry."""
    env = gym.make(env_id)
    derived = TTRProblem.from_config(env.unwrapped.ttr_config())
    shipped = TTRProblem.from_config(path)
    env.close()
    assert derived.grid.shape == shipped.grid.shape
    np.testing.assert_allclose(derived.grid.lower, shipped.grid.lower, atol=1e-5)
    np.testing.assert_allclose(derived.grid.upper, shipped.grid.upper, atol=1e-5)
    assert derived.goal.to_dict() == shipped.goal.to_dict()
    assert (derived.obstacles is None) == (shipped.obstacles is None)
    if derived.obstacles is not None:
        d, s = derived.obstacles.to_dict(), shipped.obstacles.to_dict()
        assert len(d["sets"]) == len(s["sets"])
        for a, b in zip(d["sets"], s["sets"], strict=True):
            np.testing.assert_allclose(a["lower"], b["lower"], atol=1e-5)
            np.testing.assert_allclose(a["upper"], b["upper"], atol=1e-5)


def _greedy_success(env, phi, candidates, predict, seeds, max_steps):
    base = env.unwrapped
    successes = 0
    for seed in seeds:
        env.reset(seed=seed)
        for _ in range(max_steps):
            s = base.low_dim_state()
            action = min(candidates, key=lambda u: phi(predict(s, u)))
            _, _, terminated, truncated, info = env.step(np.asarray(action, dtype=np.float32))
            if terminated or truncated:
                break
        successes += bool(info["is_success"])
    return successes / len(seeds)


def test_ttr_controller_reaches_the_car_goal_in_most_episodes(car):
    """Greedy one-step descent of the Dubins TTR drives the pybullet car to S_g in >= 80 % of 10 seeds."""
    phi = TTRProblem.from_config(car.unwrapped.ttr_config()).solve()

    def predict(s, u):  # the Dubins model over one control period at full speed
        x = s.copy()
        for _ in range(5):
            x = x + 0.02 * np.array([np.cos(x[2]), np.sin(x[2]), u[1]])
        return x

    candidates = [np.array([1.0, w]) for w in np.linspace(-1, 1, 9)]
    rate = _greedy_success(car, phi, candidates, predict, range(10), 250)
    print(f"car TTR-controller success rate: {rate:.2f}")
    assert rate >= 0.8


@pytest.mark.slow  # in make test-all; the default run keeps a faster test of the same capability
def test_ttr_controller_reaches_the_quad_goal_where_distance_descent_never_does(quad):
    """Greedy descent of the decomposed quadrotor TTR over thrust pairs reaches S_g in at least 30 % of 20 seeds
    (measured: 40 %), and the same controller descending the distance to the goal's centre, with or without a
    speed penalty, in none: the TTR carries the dynamics (brake before the goal) that the distance lacks."""
    base = quad.unwrapped
    phi = TTRProblem.from_config(base.ttr_config()).solve()
    model, top = base.model, base.model.max_thrust

    def predict(s, u):
        for _ in range(10):
            s = s + 0.005 * model.f(s[None], u[None])[0]
        return s

    candidates = [np.array([a, b]) for a in (0, top / 2, top) for b in (0, top / 2, top)]
    rate = _greedy_success(quad, phi, candidates, predict, range(20), 120)
    goal = (np.asarray(base.goal_lower) + np.asarray(base.goal_upper)) / 2  # (x, z, psi)
    distance = [lambda s: float(np.hypot(s[0] - goal[0], s[2] - goal[1])),
                lambda s: float(np.hypot(s[0] - goal[0], s[2] - goal[1]) + 0.5 * np.hypot(s[1], s[3]))]
    baseline = max(_greedy_success(quad, d, candidates, predict, range(20), 120) for d in distance)
    print(f"quadrotor greedy success: TTR {rate:.2f}, distance {baseline:.2f}")
    assert rate >= 0.3
    assert rate >= baseline + 0.3
