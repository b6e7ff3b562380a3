# The paper's planar quadrotor task: TTRPlanarQuad-v0 (pybullet) with the TTR reward of the
# decomposed 6-D quadrotor (Eq. 6d_quad). The geometry is what env.unwrapped.ttr_config() derives
# (tests check they agree). The decomposed TTR cannot see the obstacles (each couples x and z).
env: {id: 'ttr_tasks:TTRPlanarQuad-v0'}
state:
  source: obs
  indices: [0, 1, 2, 3, 4, 5]
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform:
  name: ttr
  params: {scale: 1.0}
gamma: 0.99
model:
  name: planar_quadrotor
  params: {mass: 1.25, gravity: 9.81, drag_translational: 0.25, drag_rotational: 0.02255, inertia: 0.03, arm_length: 0.5,
    min_thrust: 0.0, max_thrust: 18.39}
  decomposition: default
grid:
  lower: [0.0, -3.0, 0.0, -3.0, -pi/2, -6.0]
  upper: [6.0, 3.0, 11.0, 3.0, pi/2, 6.0]
  shape: [21, 13, 21, 13, 21, 13]
goal:
  type: box
  lower: [3.5, 8.5, 0.45]
  upper: [4.5, 9.5, 1.05]
  dims: [0, 2, 4]
solver:
  name: semi_lagrangian
  settings: {tol: 0.001, control_samples: 2}
