# TTRPlanarQuad-v0, layout "slab", with a TTR that has the pitch: a 5-D point mass
# (x, v_x, z, v_z, psi) pushed along its body axis by a total thrust a (per unit mass, up to
# the two rotors' 29.4 m/s^2) and turned by a pitch rate w (at most 3 rad/s), so it must tilt
# before it moves sideways, as the quadrotor must. The goal is the env's S_g with its pitch
# band (0.45 <= psi <= 1.05); the obstacles, drag and velocity axes are those of
# examples/quad_slab_pointmass_ttr.yaml. The pitch rate stands in for the quadrotor's
# torque-driven pitch dynamics (it reaches high rates within a few steps).
# Not trained yet: its semi-Lagrangian solve does not converge (docs/results.md, the quadrotor
# behind a slab). On this grid it was stopped after 1,250 sweeps (10 minutes on 2 cores). Why,
# measured on a 13x9x21x9x9 grid (tol 1e-3; python with TTRProblem.from_config on this file,
# the grid replaced): 112,104 of its 130,734 free cells end unreachable (their taint, the share
# of their interpolated paths that end in never-reached cells, is above 0.5), and some 60,000
# of them still fall every sweep, by about 50 in phi (5e-5 in taint times the cap 1e6) after
# 200 sweeps. Before the fix those falls were reported as first reaches (a change of 1e6). Two
# shortcuts converge and were rejected: a taint change weighed by the largest time (176
# sweeps; the car_blocked TTR then differs from a tol-1e-9 solve by up to 0.55 s, against
# 0.0095 s), and a candidate of taint above 0.5 refused (106 sweeps; 15,465 reachable cells
# against 19,116). Without the obstacles the coarse grid converges in 66 sweeps; with the
# pitch rate fixed at 0, in 17. With the fix, on this grid (`ttr solve` on this file, 2,000
# sweeps, 622 s on 2 cores beside a running benchmark): the largest change is 1-10 s per sweep
# at the cap, 2,720,627 of the 3,850,925 cells are unreachable, and the start area (x = 3,
# z = 3, at rest, level) reads 89.26 s of a 90.83 s maximum: the time of its few paths that
# avoid never-reached cells, not a way through the gap. It was not trained on.
env:
  id: ttr_tasks:TTRPlanarQuad-v0
  kwargs: {layout: slab}
state:
  source: obs
  indices: [0, 1, 2, 3, 4]
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform:
  name: progress
  params: {scale: 100.0}
gamma: 0.99
model:
  name: casadi
  params:
    states: [x, vx, z, vz, psi]
    controls: [a, w]
    f: [vx, a*sin(psi) - c*vx, vz, a*cos(psi) - g - c*vz, w]
    constants: {c: 0.2, g: 9.81}
    control_lower: [0.0, -3.0]
    control_upper: [29.4, 3.0]
grid:
  lower: [0.0, -8.0, 0.0, -8.0, -1.5]
  upper: [6.0, 8.0, 11.0, 8.0, 1.5]
  shape: [25, 17, 41, 17, 13]
goal:
  type: box
  lower: [3.5, 8.5, 0.45]
  upper: [4.5, 9.5, 1.05]
  dims: [0, 2, 4]
obstacles:
- type: box
  lower: [-1.0, -1.0]
  upper: [7.0, 0.35]
  dims: [0, 2]
- type: box
  lower: [-1.0, 10.65]
  upper: [7.0, 12.0]
  dims: [0, 2]
- type: box
  lower: [-1.0, -1.0]
  upper: [0.35, 12.0]
  dims: [0, 2]
- type: box
  lower: [5.65, -1.0]
  upper: [7.0, 12.0]
  dims: [0, 2]
- type: box
  lower: [0.15, 5.15]
  upper: [2.35, 6.85]
  dims: [0, 2]
- type: box
  lower: [4.65, 3.65]
  upper: [6.35, 5.35]
  dims: [0, 2]
- type: box
  lower: [1.65, 6.45]
  upper: [4.75, 7.55]
  dims: [0, 2]
solver:
  name: semi_lagrangian
  settings: {tol: 0.001, control_samples: 2, max_sweeps: 2000}
