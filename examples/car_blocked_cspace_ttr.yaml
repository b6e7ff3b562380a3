# TTRCar-v0 (layout: blocked) with the differential-drive TTR on its exact configuration space:
# obstacles grown by the robot's radius only (no 5 cm margin) on a 161 x 161 x 48 grid, so phi jumps to its
# cap only where the robot touches an obstacle (docs/results.md).
env:
  id: ttr_tasks:TTRCar-v0
  kwargs: {layout: blocked}
state:
  source: obs
  indices: [0, 1, 2]
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform:
  name: ttr
  params: {scale: 1.0}
gamma: 0.99
model:
  name: diff_drive
  params: {max_speed: 1.0, max_turn_rate: 1.0, min_speed: 0.0}
grid:
  lower: [-5.0, -5.0, -pi]
  upper: [5.0, 5.0, pi]
  shape: [161, 161, 48]
  periodic: [2]
goal:
  type: box
  lower: [3.7, 3.7, 0.45]
  upper: [4.3, 4.3, 1.05]
obstacles:
- type: box
  lower: [-3.17, -0.42]
  upper: [0.17, 0.42]
  dims: [0, 1]
- type: box
  lower: [2.08, -2.67]
  upper: [2.92, 0.67]
  dims: [0, 1]
- type: box
  lower: [0.33, 1.83]
  upper: [1.67, 3.17]
  dims: [0, 1]
- type: box
  lower: [0.83, 0.88]
  upper: [4.97, 1.52]
  dims: [0, 1]
- type: box
  lower: [-6.0, -6.0]
  upper: [6.0, -4.83]
  dims: [0, 1]
- type: box
  lower: [-6.0, 4.83]
  upper: [6.0, 6.0]
  dims: [0, 1]
- type: box
  lower: [-6.0, -6.0]
  upper: [-4.83, 6.0]
  dims: [0, 1]
- type: box
  lower: [4.83, -6.0]
  upper: [6.0, 6.0]
  dims: [0, 1]
solver:
  name: semi_lagrangian
  settings: {tol: 0.0001}
