# gymnasium-robotics' PointMaze_Open-v3 with a fixed goal and start (the task's maze_map: start 'r'
# at the left end of the top row, goal 'g' at its right end): nothing lies between them. Time in
# env steps, as in point_maze_u_ttr.yaml.
state: {source: obs, key: observation, indices: [0, 1]}
goal_detection: {source: info, key: success}
collision_detection: {source: none}
model: {name: isotropic, params: {dim: 2, max_speed: 0.05}}
grid: {lower: [-3.5, -2.5], upper: [3.5, 2.5], shape: [141, 101]}
goal: {type: ball, center: [2.0, 1.0], radius: 0.1}
obstacles:
  - type: occupancy
    map: [[1, 1, 1, 1, 1, 1, 1],
          [1, 0, 0, 0, 0, 0, 1],
          [1, 0, 0, 0, 0, 0, 1],
          [1, 0, 0, 0, 0, 0, 1],
          [1, 1, 1, 1, 1, 1, 1]]
    cell_size: 1.0
    inflate: 0.1
solver: {name: semi_lagrangian}
