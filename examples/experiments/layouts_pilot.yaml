# A pilot beyond the trap: PPO on eight generated car layouts (generator `mixed`), four
# `open` (the straight line to the goal is free) and four `blocked`, taken as the first four
# seeds of each stratum before any run. The recipe (`ttr_progress`) against the best
# distance shaping of the paper grid (`distance_progress`) and the sparse reward, with the
# same scale rule for both potentials (scale x mean start potential = the goal reward) and
# no other tuning. Two seeds each. Each task takes its TTR from the env (ttr_from_env); the
# state and events come from examples/car_trap_ttr.yaml.
#   ttr experiment examples/experiments/layouts_pilot.yaml --plot     (about 20 min on 2 cores)
name: layouts_pilot
pages: [docs/results.md]
recipe: ttr_progress
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  mixed3: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed5: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 5}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed13: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 13}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed16: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 16}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed0: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 0}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed1: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed2: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 2}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  mixed4: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 4}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
rewards:
  ttr_progress:
    transform: progress
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0, 1]
