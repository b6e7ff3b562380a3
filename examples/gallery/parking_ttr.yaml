# highway-env's parking-v0 wrapped by config alone (docs/gallery.md). A goal-conditioned env:
# every episode draws a new parking spot into obs["desired_goal"]. Positions are observed
# scaled by 1/100 and headings as (cos, sin) pairs; the state expressions undo both, and
# goal_conditioned takes the pose into the spot's frame, so one TTR serves every spot.
# The approximate model is a kinematic car that may reverse (x' = u cos h, y' = u sin h,
# h' = u tan(steer) / 5): its dynamics do not change when the pose is moved or turned
# about the goal, which the wrapper checks.
env: {id: "highway_env:parking-v0"}
state:
  source: expression
  components:
    - 100 * observation[0]
    - 100 * observation[1]
    - atan2(observation[5], observation[4])
goal_conditioned:
  goal:
    - 100 * desired_goal[0]
    - 100 * desired_goal[1]
    - atan2(desired_goal[5], desired_goal[4])
  mode: goal_frame
  rotation: [0, 1, 2]          # (x, y, heading) rotated into the spot's frame
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: crashed}
transform: {name: potential, params: {scale: 0.1}}
model:
  name: casadi
  params:
    states: [x, y, heading]
    controls: [speed, steer]
    f: ["speed*cos(heading)", "speed*sin(heading)", "speed*tan(steer)/5"]
    control_lower: [-5, -pi/4]
    control_upper: [5, pi/4]
    control_points_per_dim: 5
grid: {lower: [-50, -50, -pi], upper: [50, 50, pi], shape: [51, 51, 36], periodic: [2]}
goal: {type: box, lower: [-1.5, -1.5, -0.4], upper: [1.5, 1.5, 0.4]}
solver: {name: semi_lagrangian}
