# Issue 25's outside tasks, second set: four trap tasks in gymnasium-robotics' medium and large
# PointMazes, wrapped by YAML alone. Fixed before any of its runs (2026-12-23), after the U maze's
# result (examples/experiments/outside.yaml), to test whether that result holds beyond the one maze.
#
# Tasks, picked by a rule from the maze alone (ttr_tasks.maze_traps.trap_pairs; print them with
# `python -m ttr_tasks.maze_traps`, and tests/tasks/test_maze_traps.py checks that these maps are
# what the rule gives): in each maze, among the start and goal cells whose distance barrier is at
# least 0.25 m (following the distance down ends in a dead end; the car benchmark's `trap`
# threshold), the two with the shortest way through the maze, one per goal cell. All four are
# 4 moves through the maze, with barriers of 0.53-0.65 m (the U maze's pair: 0.64 m).
# The TTR of each: examples/experiments/outside/point_maze_<task>_ttr.yaml, as for the U maze.
#
# Rewards and learner as in outside.yaml: the recipe, distance_progress (target: goal), sparse;
# PPO, 100k steps, 5 seeds, no tuning (scale_to_goal for each). The env's own reward is left out:
# in the U maze it was the same reward as sparse (+1 at the goal, and the runs were identical).
#
# Hypothesis, from the U maze: on these four tasks together, P(recipe > distance_progress) >= 0.75
# in final success, with the interval's lower bound above 0.5; against sparse, no prediction.
#
#   ttr experiment examples/experiments/outside_mazes.yaml --plot    (resumable; about 30 min on 2 cores)
name: outside_mazes
pages: [docs/results.md]
recipe: recipe
total_steps: 100000
eval_every: 10000
eval_episodes: 20
log_states_every: 0
tasks:
  mediuma: {env: "gymnasium_robotics:PointMaze_Medium-v3", stratum: trap, n_envs: 8, success: success,
            kwargs: {continuing_task: false,
                     maze_map: [[1, 1, 1, 1, 1, 1, 1, 1], [1, 0, 0, 1, 1, 0, 0, 1], [1, 0, 0, 1, r, 0, 0, 1],
                                [1, 1, 0, 0, 0, 1, 1, 1], [1, 0, 0, 1, 0, 0, g, 1], [1, 0, 1, 0, 0, 1, 0, 1],
                                [1, 0, 0, 0, 1, 0, 0, 1], [1, 1, 1, 1, 1, 1, 1, 1]]},
            ttr_config: examples/experiments/outside/point_maze_mediuma_ttr.yaml}
  mediumb: {env: "gymnasium_robotics:PointMaze_Medium-v3", stratum: trap, n_envs: 8, success: success,
            kwargs: {continuing_task: false,
                     maze_map: [[1, 1, 1, 1, 1, 1, 1, 1], [1, 0, g, 1, 1, 0, 0, 1], [1, 0, 0, 1, 0, 0, 0, 1],
                                [1, 1, 0, 0, r, 1, 1, 1], [1, 0, 0, 1, 0, 0, 0, 1], [1, 0, 1, 0, 0, 1, 0, 1],
                                [1, 0, 0, 0, 1, 0, 0, 1], [1, 1, 1, 1, 1, 1, 1, 1]]},
            ttr_config: examples/experiments/outside/point_maze_mediumb_ttr.yaml}
  largea: {env: "gymnasium_robotics:PointMaze_Large-v3", stratum: trap, n_envs: 8, success: success,
           kwargs: {continuing_task: false,
                    maze_map: [[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1], [1, 0, 0, 0, 0, 1, 0, 0, r, 0, 0, 1],
                               [1, 0, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1], [1, 0, 0, 0, 0, 0, g, 1, 0, 0, 0, 1],
                               [1, 0, 1, 1, 1, 1, 0, 1, 1, 1, 0, 1], [1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 1],
                               [1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 1], [1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
                               [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]]},
           ttr_config: examples/experiments/outside/point_maze_largea_ttr.yaml}
  largeb: {env: "gymnasium_robotics:PointMaze_Large-v3", stratum: trap, n_envs: 8, success: success,
           kwargs: {continuing_task: false,
                    maze_map: [[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1], [1, 0, 0, 0, g, 1, 0, 0, 0, 0, 0, 1],
                               [1, 0, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1], [1, 0, 0, 0, 0, 0, r, 1, 0, 0, 0, 1],
                               [1, 0, 1, 1, 1, 1, 0, 1, 1, 1, 0, 1], [1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 1],
                               [1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 1], [1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
                               [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]]},
           ttr_config: examples/experiments/outside/point_maze_largeb_ttr.yaml}
rewards:
  recipe: {transform: progress, params: {dt: 1.0, margin: 0.5}, scale_to_goal: true}
  distance_progress: {transform: distance_progress, params: {target: goal}, scale_to_goal: true}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 256, batch_size: 256, learning_rate: 3.0e-4}}
seeds: [0, 1, 2, 3, 4]
grid:
  # the recipe against the best distance shaping first, one seed at a time, then sparse
  - {rewards: [recipe, distance_progress], seeds: [0]}
  - {rewards: [recipe, distance_progress], seeds: [1]}
  - {rewards: [recipe, distance_progress], seeds: [2, 3, 4]}
  - {rewards: [sparse]}
