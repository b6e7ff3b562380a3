# Solve with: ttr solve examples/plugin_package/unicycle.yaml
model:
  name: unicycle            # provided by the ttr-unicycle plugin
  params: {max_accel: 0.5, max_turn_rate: 1.0}
grid:
  lower: [-3, -3, 0, 0]
  upper: [3, 3, 2*pi, 1]
  shape: [21, 21, 12, 6]
  periodic: [2]
goal: {type: ball, center: [0, 0], radius: 0.5, dims: [0, 1]}
solver:
  name: value_iteration
  settings: {tol: 1.0e-3}
