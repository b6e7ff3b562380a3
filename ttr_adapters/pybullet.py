"""The pybullet helpers for your own robot: a TTR state, a collision flag and lidar.

They live in :mod:`ttr_plugins.envs.pybullet_helpers`, beside the built-in pybullet tasks
that use them (the layers point down: adapters may import plugins, not the reverse); this
module is their public home for users of the adapters.

Example::

    from ttr_adapters.pybullet import body_state, in_collision
    state = body_state(client, robot)
    s_tilde = np.array([state.position[0], state.position[1], state.euler[2]])
"""

from __future__ import annotations

from ttr_plugins.envs.pybullet_helpers import (
    BodyState,
    body_state,
    in_collision,
    lidar,
    pitch_from_quaternion,
    planar_ray_directions,
)

__all__ = ["BodyState", "body_state", "in_collision", "lidar", "pitch_from_quaternion", "planar_ray_directions"]
