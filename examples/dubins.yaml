# The paper's simple-car task: Dubins car of Eq. (3d_car) to the goal region
# S_g = {3.7 <= x <= 4.3, 3.7 <= y <= 4.3, 0.45 <= theta <= 1.05}.
model:
  name: dubins
  params: {speed: 1.0, max_turn_rate: 1.0}
grid:
  lower: [-5, -5, -pi]
  upper: [5, 5, pi]
  shape: [61, 61, 36]
  periodic: [2]
goal:
  type: box
  lower: [3.7, 3.7, 0.45]
  upper: [4.3, 4.3, 1.05]
solver:
  name: semi_lagrangian       # the paper used lax_friedrichs; this is faster and more accurate (docs/solvers.md)
  settings: {tol: 1.0e-4}
