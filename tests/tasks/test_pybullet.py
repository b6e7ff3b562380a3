"""ttr_tasks.pybullet: state, collision and lidar helpers against hand-placed pybullet bodies."""

import numpy as np
import pytest

pybullet = pytest.importorskip("pybullet")
from pybullet_utils.bullet_client import BulletClient  # noqa: E402

from ttr_tasks.pybullet import (  # noqa: E402
    body_state,
    in_collision,
    lidar,
    pitch_from_quaternion,
    planar_ray_directions,
)


@pytest.fixture()
def client():
    c = BulletClient(connection_mode=pybullet.DIRECT)
    yield c
    c.disconnect()


def box(c, center, half, mass=0.0):
    return c.createMultiBody(mass, c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half), -1, center)


@pytest.mark.parametrize("angle", np.linspace(-np.pi + 1e-6, np.pi, 13))
def test_pitch_from_quaternion_covers_the_full_circle(client, angle):
    """A pure rotation about +y by any angle in (-pi, pi] is read back exactly (not folded to +-pi/2)."""
    assert pitch_from_quaternion(client.getQuaternionFromEuler([0, angle, 0])) == pytest.approx(angle, abs=1e-9)


def test_body_state_reads_pose_and_velocities(client):
    """Position, yaw and world-frame velocities come back as set."""
    body = box(client, [1, 2, 3], [0.1, 0.1, 0.1], mass=1.0)
    client.resetBasePositionAndOrientation(body, [1, 2, 3], client.getQuaternionFromEuler([0, 0, 0.7]))
    client.resetBaseVelocity(body, [0.5, -0.25, 0], [0, 0, 1.5])
    state = body_state(client, body)
    np.testing.assert_allclose(state.position, [1, 2, 3], atol=1e-9)
    assert state.euler[2] == pytest.approx(0.7)
    np.testing.assert_allclose(state.linear_velocity, [0.5, -0.25, 0], atol=1e-9)
    np.testing.assert_allclose(state.angular_velocity, [0, 0, 1.5], atol=1e-9)


def test_lidar_measures_from_the_origin_and_ignores_the_robot(client):
    """Rays start outside the robot, so they report the wall 2 m away, and max range where nothing is hit."""
    box(client, [0, 0, 0], [0.3, 0.3, 0.3])  # the robot, around the rays' origin
    box(client, [2.5, 0, 0], [0.5, 3, 1])  # face at x = 2
    rays = planar_ray_directions(4)
    ranges = lidar(client, [0, 0, 0], rays, min_range=0.4, max_range=6.0)
    assert ranges[0] == pytest.approx(2.0, abs=1e-6)
    np.testing.assert_allclose(ranges[1:], 6.0)


def test_planar_ray_directions_are_unit_and_in_plane():
    """Rays are unit vectors in the chosen plane, the first along the heading."""
    xy = planar_ray_directions(8, "xy", heading=0.3)
    xz = planar_ray_directions(8, "xz", heading=0.3)
    np.testing.assert_allclose(np.linalg.norm(xy, axis=1), 1.0)
    assert np.all(xy[:, 2] == 0) and np.all(xz[:, 1] == 0)
    np.testing.assert_allclose(xy[0], [np.cos(0.3), np.sin(0.3), 0])
    np.testing.assert_allclose(xz[0], [np.cos(0.3), 0, -np.sin(0.3)])
    with pytest.raises(ValueError, match="plane"):
        planar_ray_directions(8, "yz")


def test_in_collision_sees_contacts_with_the_listed_bodies_only(client):
    """Overlapping bodies collide; a listed body that is not touched does not count."""
    a = box(client, [0, 0, 0], [0.5, 0.5, 0.5], mass=1.0)
    b = box(client, [0.8, 0, 0], [0.5, 0.5, 0.5])
    far = box(client, [10, 0, 0], [0.5, 0.5, 0.5])
    client.performCollisionDetection()
    assert in_collision(client, a)
    assert in_collision(client, a, others=[b])
    assert not in_collision(client, a, others=[far])
