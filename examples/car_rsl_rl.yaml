# The TTR reward of the torch-batched car (ttr_tasks.batched_car.BatchedCarEnv) under rsl-rl:
# the Dubins-car TTR of the paper's layout, the state (x, y, theta) from the observation group
# "policy" (columns 0-2; for an ended episode from extras["final_obs"]), goal and collision
# flags from the env's extras, and the TTR progress reward (-Delta phi per step, +1000 / -400
# at the goal / a collision), the reward that learns behind walls (docs/results.md). The scale
# (100 per second of TTR) makes the progress from the start area (about 9 s) comparable
# with the +1000 at the goal, as the experiments' scale_to_goal does.
# Used by examples/rsl_rl_car.py and docs/rsl-rl.md.
model:
  name: dubins
  params: {speed: 1.0, max_turn_rate: 1.0}
grid:
  lower: [-5.0, -5.0, -pi]
  upper: [5.0, 5.0, pi]
  shape: [81, 81, 48]
  periodic: [2]
goal: {type: box, lower: [3.7, 3.7, 0.45], upper: [4.3, 4.3, 1.05]}
obstacles:
  - {type: box, lower: [-3.22, -0.47], upper: [0.22, 0.47], dims: [0, 1]}
  - {type: box, lower: [2.03, -2.72], upper: [2.97, 0.72], dims: [0, 1]}
  - {type: box, lower: [0.28, 1.78], upper: [1.72, 3.22], dims: [0, 1]}
  - {type: box, lower: [-6.0, -6.0], upper: [6.0, -4.78], dims: [0, 1]}
  - {type: box, lower: [-6.0, 4.78], upper: [6.0, 6.0], dims: [0, 1]}
  - {type: box, lower: [-6.0, -6.0], upper: [-4.78, 6.0], dims: [0, 1]}
  - {type: box, lower: [4.78, -6.0], upper: [6.0, 6.0], dims: [0, 1]}
solver: {name: semi_lagrangian, settings: {tol: 1.0e-4}}
state: {source: obs, key: policy, indices: [0, 1, 2]}
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform: {name: progress, params: {scale: 100.0}}
