# gymnasium-robotics' PointMaze_UMaze-v3 wrapped by config alone (docs/gallery.md). A
# goal-conditioned env whose walls stay put while the goal moves, so the TTR cannot be one
# function in the goal's frame: per_goal solves one TTR per goal, rounded to 0.25 m (the goal
# is a cell centre plus noise of +-0.25: 9 goals per cell), caching each. The TTR's goal is a
# disk of 0.25 m round the rounded goal, so a state where phi = 0 lies within
# 0.25 + 0.18 < 0.45 m of the real goal, the env's success distance. (With resolution 1
# and the success disk itself, phi = 0 up to 0.8 m from the goal: no guidance inside.) The walls
# come from the env's maze map (gymnasium_robotics.envs.maze.maps.U_MAZE), inflated by
# the ball's radius. The model is a point that moves at up to 2 m/s in any direction.
env: {id: "gymnasium_robotics:PointMaze_UMaze-v3", kwargs: {continuing_task: false}}
state: {source: obs, key: observation, indices: [0, 1]}
goal_conditioned:
  goal: ["desired_goal[0]", "desired_goal[1]"]
  mode: per_goal
  resolution: 0.25
goal_detection: {source: info, key: success}
collision_detection: {source: none}      # the walls stop the ball; they do not end the episode
transform: {name: potential, params: {scale: 1.0}}
model: {name: isotropic, params: {dim: 2, max_speed: 2.0}}
grid: {lower: [-2.5, -2.5], upper: [2.5, 2.5], shape: [101, 101]}
goal: {type: ball, center: [0, 0], radius: 0.25}   # round each rounded goal; success is the env's (0.45)
obstacles:
  - type: occupancy
    map: [[1, 1, 1, 1, 1],
          [1, 0, 0, 0, 1],
          [1, 1, 1, 0, 1],
          [1, 0, 0, 0, 1],
          [1, 1, 1, 1, 1]]
    cell_size: 1.0
    inflate: 0.1
solver: {name: semi_lagrangian}
