# gymnasium-robotics' PointMaze_UMaze-v3 with a fixed goal and start (the task's maze_map puts the
# goal 'g' in the top-left cell, the start 'r' in the bottom-left one): the straight line from the
# start to the goal runs into the U's wall. Time is in env steps (0.01 s each), so the recipe's
# bound dt = 1 step serves every task of examples/experiments/outside.yaml; the model is a point
# at up to 0.05 m per step (the env's 5 m/s velocity limit). The env adds up to 0.25 m of noise
# to the goal, and succeeds within 0.45 m of it: the TTR's goal disk of 0.1 m round the cell
# centre lies inside every success region. The walls stop the ball; they do not end episodes.
state: {source: obs, key: observation, indices: [0, 1]}
goal_detection: {source: info, key: success}
collision_detection: {source: none}
model: {name: isotropic, params: {dim: 2, max_speed: 0.05}}
grid: {lower: [-2.5, -2.5], upper: [2.5, 2.5], shape: [101, 101]}
goal: {type: ball, center: [-1.0, 1.0], radius: 0.1}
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
