# The Dubins car declared as CasADi expression strings instead of a Python class.
model:
  name: casadi
  params:
    states: [x, y, theta]
    controls: [omega]
    f: ["v*cos(theta)", "v*sin(theta)", "omega"]
    constants: {v: 1.0}
    control_lower: [-1]
    control_upper: [1]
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
  name: lax_friedrichs
  settings: {order: 1, tol: 1.0e-4}
