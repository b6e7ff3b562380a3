# The benchmark's outside tasks (issue 25): envs the project did not write, wrapped by YAML alone.
# Fixed before any of its runs (2026-12-22).
#
# Tasks, one stratum each, from the geometry alone:
#   maze_u       gymnasium-robotics PointMaze, the U maze with the goal and the start fixed at the
#                two ends of the U (maze_map 'g' and 'r'): the straight line runs into the wall
#                (stratum trap: following the distance gets stuck behind it).
#   maze_open    PointMaze_Open, start and goal at the two ends of one row (stratum open).
#   mountain_car MountainCarContinuous-v0: the car must back away from the flag to gain momentum
#                (stratum momentum: the distance to the flag misleads, as behind a wall).
# Each TTR comes from its config in examples/experiments/outside/ (mountain car: the gallery's),
# time in env steps, so one recipe (dt = 1 step) serves all three.
#
# Rewards: the recipe (`progress`, at most dt (1 + margin) of TTR per step, +1000 at the goal),
# the best distance shaping of the car benchmark (`distance_progress` to the centre of the same
# goal: target: goal), `sparse` (+1000 at the goal), and the env's own reward (`env`). No reward is
# tuned here: each takes its rule's scale (scale_to_goal), the same zero budget for all. The
# paper's `distance` and `ttr` are left out: their scale is per second of the car, and these envs
# have other time units (the car benchmark compares them: docs/results.md).
#
# Hypothesis, from the car benchmark's distance barrier (docs/results.md#the-distance-barrier):
# on maze_u, P(recipe > distance_progress) >= 0.75 in final success; on maze_open the recipe is not
# worse (its IQM interval overlaps or exceeds distance_progress's); on mountain_car no separation
# (in the gallery every reward reached 1.00 within 10k steps: docs/gallery.md).
#
# Five seeds, as the runs are cheap (about 30 s each here; a pipeline smoke run of 8k steps and
# one seed, whose numbers are not results, measured that).
#
#   ttr experiment examples/experiments/outside.yaml --plot    (resumable; about 15 min on 2 cores)
name: outside
pages: [docs/results.md]
recipe: recipe
total_steps: 100000
eval_every: 10000
eval_episodes: 20
log_states_every: 0
tasks:
  maze_u: {env: "gymnasium_robotics:PointMaze_UMaze-v3", stratum: trap, n_envs: 8, success: success,
           kwargs: {continuing_task: false,
                    maze_map: [[1, 1, 1, 1, 1], [1, g, 0, 0, 1], [1, 1, 1, 0, 1], [1, r, 0, 0, 1], [1, 1, 1, 1, 1]]},
           ttr_config: examples/experiments/outside/point_maze_u_ttr.yaml}
  maze_open: {env: "gymnasium_robotics:PointMaze_Open-v3", stratum: open, n_envs: 8, success: success,
              kwargs: {continuing_task: false,
                       maze_map: [[1, 1, 1, 1, 1, 1, 1], [1, r, 0, 0, 0, g, 1], [1, 0, 0, 0, 0, 0, 1],
                                  [1, 0, 0, 0, 0, 0, 1], [1, 1, 1, 1, 1, 1, 1]]},
              ttr_config: examples/experiments/outside/point_maze_open_ttr.yaml}
  mountain_car: {env: MountainCarContinuous-v0, stratum: momentum, n_envs: 8, success: terminated,
                 ttr_config: examples/gallery/mountain_car_ttr.yaml}
rewards:
  recipe: {transform: progress, params: {dt: 1.0, margin: 0.5}, scale_to_goal: true}
  distance_progress: {transform: distance_progress, params: {target: goal}, scale_to_goal: true}
  sparse: {transform: sparse}
  env: {transform: env}
algorithms:
  PPO: {kwargs: {n_steps: 256, batch_size: 256, learning_rate: 3.0e-4}}
seeds: [0, 1, 2, 3, 4]
grid:
  # the recipe against the best distance shaping first, one seed at a time, then the baselines
  - {rewards: [recipe, distance_progress], seeds: [0]}
  - {rewards: [recipe, distance_progress], seeds: [1]}
  - {rewards: [recipe, distance_progress], seeds: [2, 3, 4]}
  - {rewards: [sparse, env]}
