"""The gallery: third-party envs wrapped by a config file alone, rewarded as their TTR says."""

import numpy as np
import pytest

import ttr_adapters


def test_pendulum_wraps_from_its_yaml_and_rewards_the_progress():
    """Pendulum-v1 from examples/gallery/pendulum_ttr.yaml: reward = env reward + phi(s) - phi(s') at env.state."""
    pytest.importorskip("casadi")
    env = ttr_adapters.make("examples/gallery/pendulum_ttr.yaml")
    env.action_space.seed(0)
    env.reset(seed=0)
    phi = env.get_wrapper_attr("ttr")
    for _ in range(20):
        before = np.array(env.unwrapped.state, dtype=float)
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        after = np.array(env.unwrapped.state, dtype=float)
        assert reward == pytest.approx(info["reward_original"] + phi(before) - phi(after), abs=1e-9)
        assert info["ttr"] == pytest.approx(phi(after))
    upright, hanging = phi(np.array([0.0, 0.0])), phi(np.array([np.pi, 0.0]))
    assert upright == 0.0 and hanging > 1.0  # hanging down is the farthest from the goal


def potential_reward(env_reward: float, phi_before: float, phi_after: float, terminated: bool, scale: float,
                     gamma: float = 0.99) -> float:
    """r_env + gamma Phi(s') - Phi(s) with Phi = -scale phi, Phi(s') = 0 at termination (Ng et al.)."""
    return env_reward + gamma * (0.0 if terminated else -scale * phi_after) + scale * phi_before


def lunar_lander_state(obs: np.ndarray) -> np.ndarray:
    """(x, vx, y, vy) in metres and m/s from the normalised observation (gymnasium's lunar_lander.py)."""
    obs = obs.astype(np.float64)
    return np.array([obs[0] * 10.0, obs[2] * 5.0, obs[1] * 20.0 / 3.0, obs[3] * 7.5])


def parking_pose_in_goal_frame(obs: dict) -> np.ndarray:
    """The car's (x, y, heading) in the parking spot's frame, from positions scaled by 1/100 and (cos, sin) pairs."""
    car, spot = obs["observation"], obs["desired_goal"]
    dx, dy = 100 * (car[0] - spot[0]), 100 * (car[1] - spot[1])
    spot_heading = np.arctan2(spot[5], spot[4])
    c, s = np.cos(spot_heading), np.sin(spot_heading)
    return np.array([c * dx + s * dy, -s * dx + c * dy, np.arctan2(car[5], car[4]) - spot_heading])


def check_potential_rewards(env, state_of, phi_of, scale: float, steps: int = 15) -> None:
    """Step ``env`` with random actions: info['ttr'] is phi at the hand-extracted state, the reward the potential form."""
    env.action_space.seed(0)
    obs, info = env.reset(seed=0)
    before = phi_of(obs)
    assert info["ttr"] == pytest.approx(before, abs=1e-9)
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        after = phi_of(obs)
        assert info["ttr"] == pytest.approx(after, abs=1e-9)
        assert reward == pytest.approx(potential_reward(info["reward_original"], before, after, terminated, scale))
        if terminated or truncated:
            break
        before = after
    assert np.isfinite(before)


def test_lunar_lander_wraps_from_its_yaml_with_metres_from_the_normalised_observation():
    """LunarLanderContinuous-v3: phi at (x, vx, y, vy) in metres, env reward plus potential TTR shaping."""
    pytest.importorskip("Box2D", reason="LunarLander needs box2d (dev extra)")
    env = ttr_adapters.make("examples/gallery/lunar_lander_ttr.yaml")
    phi = env.get_wrapper_attr("ttr")
    check_potential_rewards(env, None, lambda obs: phi(lunar_lander_state(obs)), scale=10.0)
    on_pad, high_up = phi(np.zeros(4)), phi(np.array([0.0, 0.0, 9.0, 0.0]))
    assert on_pad == 0.0 and 1.0 < high_up < 3.0  # free fall 9 m, then brake at 7 m/s^2: about 1.7 s


def test_parking_wraps_from_its_yaml_in_the_spots_frame():
    """highway-env parking-v0: phi at the car's pose in the spot's frame (goal_frame, rotation), one TTR for every spot."""
    pytest.importorskip("highway_env", reason="parking-v0 needs highway-env (dev extra)")
    pytest.importorskip("casadi")
    env = ttr_adapters.make("examples/gallery/parking_ttr.yaml")
    phi = env.get_wrapper_attr("ttr")
    check_potential_rewards(env, None, lambda obs: phi(parking_pose_in_goal_frame(obs)), scale=0.1)
    spots, phis = set(), []
    for seed in range(6):  # the spot changes between episodes; the one TTR serves each, in that spot's frame
        obs, info = env.reset(seed=seed)
        spots.add(tuple(np.round(obs["desired_goal"][:2], 3)))
        assert env.get_wrapper_attr("ttr") is phi
        pose = parking_pose_in_goal_frame(obs)
        assert info["ttr"] == pytest.approx(phi(pose), abs=1e-9)
        world = 100 * np.asarray(obs["observation"][:2], float)  # the same car pose read in the world frame:
        phis.append((info["ttr"], phi(np.array([world[0], world[1], pose[2]]))))
    assert len(spots) > 1
    # the frame matters: phi in the spot's frame differs from phi of the world position in most episodes
    assert sum(abs(a - b) > 1e-3 for a, b in phis) >= len(phis) // 2


def test_point_maze_wraps_from_its_yaml_with_one_ttr_per_goal_cell():
    """PointMaze_UMaze-v3: per_goal TTRs around the maze's walls; phi at the ball's position for its goal cell."""
    pytest.importorskip("gymnasium_robotics", reason="PointMaze needs gymnasium-robotics (dev extra)")
    env = ttr_adapters.make("examples/gallery/point_maze_ttr.yaml")
    ttrs = env.get_wrapper_attr("ttr")
    check_potential_rewards(env, None, lambda obs: ttrs.for_goal(np.round(obs["desired_goal"] * 4) / 4)[0](
        obs["observation"][:2]), scale=1.0)
    phi = ttrs.for_goal(np.array([-1.0, -1.0]))[0]
    # from the top-left cell the ball goes round the U, past both corners of the inflated wall's tip (0.6, +-0.6)
    top, bottom = np.array([0.6, 0.6]), np.array([0.6, -0.6])
    around = (np.linalg.norm(top - [-1, 1]) + 1.2 + np.linalg.norm(bottom - [-1, -1]) - 0.25) / 2.0
    assert phi(np.array([-1.0, 1.0])) == pytest.approx(around, rel=0.02)  # 2.12 s; through the wall: 0.88 s


def test_stepping_down_the_point_maze_ttr_reaches_the_goal():
    """A controller that only follows phi downhill (16 directions, damped) reaches PointMaze's goal: the TTR guides round walls."""
    pytest.importorskip("gymnasium_robotics", reason="PointMaze needs gymnasium-robotics (dev extra)")
    env = ttr_adapters.make("examples/gallery/point_maze_ttr.yaml")
    ttrs = env.get_wrapper_attr("ttr")
    angles = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    directions = np.column_stack([np.cos(angles), np.sin(angles)])
    for seed in range(5):
        obs, info = env.reset(seed=seed)
        phi = ttrs.for_goal(np.round(obs["desired_goal"] * 4) / 4)[0]
        for _ in range(150):
            position, velocity = obs["observation"][:2], obs["observation"][2:]
            best = directions[np.argmin(phi(position + 0.15 * directions))]
            obs, _, terminated, truncated, info = env.step(np.clip(2.0 * best - 0.3 * velocity, -1, 1))
            if terminated or truncated:
                break
        assert info["success"], f"seed {seed}: not at the goal after following phi"
