# The sparse baseline of examples/car_rsl_rl.yaml: the same env, state and events, with the
# env's +1000 / -400 alone (transform: sparse). docs/rsl-rl.md compares the two.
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
transform: {name: sparse}
