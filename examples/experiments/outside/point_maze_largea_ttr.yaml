# gymnasium-robotics' PointMaze_Large-v3 with a fixed goal and start picked by ttr_tasks.maze_traps.trap_pairs
# (pair 1 of large: goal cell (3, 6), start cell (1, 8), 4 moves through the maze,
# a distance barrier of 0.64 m). As point_maze_u_ttr.yaml: time in env steps, a point at up to
# 0.05 m per step, the goal a 0.1 m disk round the goal cell's centre, the walls grown by 0.1 m.
state: {source: obs, key: observation, indices: [0, 1]}
goal_detection: {source: info, key: success}
collision_detection: {source: none}
model: {name: isotropic, params: {dim: 2, max_speed: 0.05}}
grid: {lower: [-6.0, -4.5], upper: [6.0, 4.5], shape: [241, 181]}
goal: {type: ball, center: [0.5, 1.0], radius: 0.1}
obstacles:
  - type: occupancy
    map: [[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1],
          [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1],
          [1, 0, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1],
          [1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1],
          [1, 0, 1, 1, 1, 1, 0, 1, 1, 1, 0, 1],
          [1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 1],
          [1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 1],
          [1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
          [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]]
    cell_size: 1.0
    inflate: 0.1
solver: {name: semi_lagrangian}
