# Wrap gymnasium's MountainCarContinuous-v0 by config, with its dynamics declared in CasADi.
# Per step the env does v += 0.0015 u - 0.0025 cos(3 p), p += v: read as an ODE with
# time in steps, dp/dt = v, dv/dt = 0.0015 u - 0.0025 cos(3 p), |u| <= 1.
env: {id: MountainCarContinuous-v0}
state: {source: obs, indices: [0, 1]}
goal_detection: {source: terminated}          # the env terminates exactly at its goal
collision_detection: {source: none}
transform:
  name: ttr
  params: {scale: 0.01, goal_reward: 100.0}    # phi is in steps; the env pays +100 at the goal
gamma: 0.99
model:
  name: casadi
  params:
    states: [position, velocity]
    controls: [force]
    f: ["velocity", "power*force - 0.0025*cos(3*position)"]
    constants: {power: 0.0015}
    control_lower: [-1]
    control_upper: [1]
grid:
  lower: [-1.2, -0.07]
  upper: [0.6, 0.07]
  shape: [121, 121]
goal: {type: box, lower: [0.45, 0.0], upper: [0.6, 0.07]}
solver: {name: semi_lagrangian, settings: {tol: 1.0e-6}}
