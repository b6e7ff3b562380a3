# A pilot for the benchmark's off-policy learner (issue 25), on two of its tuning layouts
# (never evaluated): does SAC learn the car at all within the benchmark's budget?
# Why: with the benchmark's first SAC setting (8 envs, SB3's default of one gradient step per
# vector step: one update per 8 env steps), its first 10 complete runs (open1007, open1011,
# open1015, blocked1000, blocked1001; the recipe and distance_progress, seed 0) all ended at
# 0.00 success (results/benchmark/sac_first_setting/). This pilot takes as many gradient
# steps as env steps (gradient_steps: -1), the setting SAC is usually run with; the recipe and
# distance_progress at their plain scale.
#   ttr experiment examples/experiments/sac_pilot.yaml --workers 2
name: sac_pilot
recipe: recipe
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  tune500: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 500}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  tune501: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 501}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
rewards:
  recipe:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
  distance: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2], scale: 1.0}}
  ttr: {transform: ttr, params: {scale: 1.0}}
  sparse: {transform: sparse}
algorithms:
  SAC: {n_envs: 8, kwargs: {learning_starts: 1000, gradient_steps: -1, policy_kwargs: {net_arch: [64, 64]}}}
seeds: [0]
grid:
  - {rewards: [recipe, distance_progress]}
