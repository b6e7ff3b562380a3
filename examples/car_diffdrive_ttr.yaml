# TTRCar-v0 with the TTR of the differential-drive model (diff_drive):
# the speed is a control in [0, 1] m/s, so the robot can turn in place and no state beside a wall is
# unreachable (the constant-speed Dubins car of the paper marks such pockets unreachable).
env: {id: 'ttr_tasks:TTRCar-v0'}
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
  params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}
grid:
  lower: [-5.0, -5.0, -pi]
  upper: [5.0, 5.0, pi]
  shape: [81, 81, 48]
  periodic: [2]
goal:
  type: box
  lower: [3.7, 3.7, 0.45]
  upper: [4.3, 4.3, 1.05]
obstacles:
- type: box
  lower: [-3.22, -0.47]
  upper: [0.22, 0.47]
  dims: [0, 1]
- type: box
  lower: [2.03, -2.72]
  upper: [2.97, 0.72]
  dims: [0, 1]
- type: box
  lower: [0.28, 1.78]
  upper: [1.72, 3.22]
  dims: [0, 1]
- type: box
  lower: [-6.0, -6.0]
  upper: [6.0, -4.78]
  dims: [0, 1]
- type: box
  lower: [-6.0, 4.78]
  upper: [6.0, 6.0]
  dims: [0, 1]
- type: box
  lower: [-6.0, -6.0]
  upper: [-4.78, 6.0]
  dims: [0, 1]
- type: box
  lower: [4.78, -6.0]
  upper: [6.0, 6.0]
  dims: [0, 1]
solver:
  name: semi_lagrangian
  settings: {tol: 0.0001}
