# gymnasium's Pendulum-v1 wrapped by config alone (docs/gallery.md). The env observes
# (cos theta, sin theta, theta_dot); the TTR state (theta, theta_dot) is the unwrapped env's
# `state` attribute. Its dynamics (gymnasium's pendulum.py, g = 10, m = l = 1) in CasADi:
# theta' = theta_dot, theta_dot' = 15 sin(theta) + 3 u, |u| <= 2, in seconds. The goal is
# upright and nearly still; the env never terminates, so the progress transform adds the
# time-to-upright the step took off to the env's own reward.
env: {id: Pendulum-v1}
state: {source: attr, path: state}
goal_detection: {source: ttr_goal}
collision_detection: {source: none}
transform: {name: progress, params: {scale: 1.0}}
model:
  name: casadi
  params:
    states: [theta, theta_dot]
    controls: [torque]
    f: ["theta_dot", "1.5*g*sin(theta) + 3*torque"]
    constants: {g: 10.0}
    control_lower: [-2]
    control_upper: [2]
grid: {lower: [-pi, -8.0], upper: [pi, 8.0], shape: [121, 121], periodic: [0]}
goal: {type: box, lower: [-0.15, -0.6], upper: [0.15, 0.6]}
solver: {name: semi_lagrangian}
