# The 5-D car of Eq. (5d_car) on the paper's car goal S_g, with speed in [0, 1] m/s
# and turn rate in [-1, 1] rad/s (the grid's bounds are the state bounds).
model:
  name: car5d
  params: {max_linear_accel: 1.0, max_angular_accel: 2.0}
grid:
  lower: [-5, -5, -pi, 0, -1]
  upper: [5, 5, pi, 1, 1]
  shape: [31, 31, 16, 5, 5]
  periodic: [2]
goal:
  type: box
  lower: [3.7, 3.7, 0.45]
  upper: [4.3, 4.3, 1.05]
  dims: [0, 1, 2]
solver:
  name: semi_lagrangian        # Lax-Friedrichs sweeping converges too slowly in 5-D (see docs/solvers.md)
  settings: {tol: 1.0e-3, control_samples: 2}
