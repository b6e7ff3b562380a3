# The paper's planar quadrotor, Eq. (6d_quad), decomposed into the overlapping
# subsystems (x, v_x, psi, omega) and (z, v_z, psi, omega), combined by max.
# Goal: S_g = {3.5 <= x <= 4.5, 8.5 <= z <= 9.5, 0.45 <= psi <= 1.05}.
model:
  name: planar_quadrotor
  decomposition: default
grid:
  lower: [0, -3, 0, -3, -pi/2, -6]
  upper: [5, 3, 10, 3, pi/2, 6]
  shape: [21, 13, 21, 13, 21, 13]
goal:
  type: box
  lower: [3.5, 8.5, 0.45]
  upper: [4.5, 9.5, 1.05]
  dims: [0, 2, 4]
solver:
  name: semi_lagrangian        # stiff rotational dynamics (l / I_yy = 16.7): see docs/solvers.md
  settings: {tol: 1.0e-3, control_samples: 2}   # bang-bang thrust corners
