# Where the recipe fails: its failure layouts again, with fresh seeds (issue 25). EXPLORATORY.
#
# Why: the recipe's PPO runs in the benchmark that ended timing out (final success below one
# half, collisions at most 0.05: `recipe_failures.timed_out_runs()`, 10 runs on 7 layouts) reach
# the goal and miss its heading (docs/results.md "Why the recipe's learners time out"). Three
# candidates aim at that miss: two were tested on fresh layouts where the recipe did not fail, so
# those tests could not show a fix (goal_tied.yaml, goal_inset.yaml: not confirmed), and one is new.
#
#   recipe_inset      the recipe with the TTR goal shrunk inside the env's (goal_inset.yaml's candidate)
#   recipe_tied       the recipe with the goal reward multiplied by the tuned factor (goal_tied.yaml's)
#   recipe_slow_turn  the recipe with a TTR model that turns at 0.5 rad/s, half the car's 1 rad/s, so
#                     that the TTR prices a heading error twice as high and the learner turns earlier
#                     (new; tuned here with the benchmark's budget)
#
# Fixed 2026-12-24, before any of these runs. Tasks: the 7 layouts of those 10 runs, by the rule
# alone (a test checks the list): blocked1002, blocked1006, blocked1008, blocked1012, notrap3002,
# notrap3005, trap3004. Seeds 3, 4, 5 (the benchmark used 0-2). Rewards: the recipe, the three
# candidates and distance_progress, each at the factor its tuning chose on the benchmark's four
# tuning layouts (4 factors x 4 layouts x 1 seed at 100k steps; runs already made with the same
# specs are copied from benchmark, goal_inset and goal_tied). PPO, 150k steps.
# The layouts are chosen for the recipe's failures, so this config is a diagnosis, not a test of
# the recipe against the others; nothing changes the recipe on its evidence alone. Read, fixed now
# (outcomes.md, statistics_pooled.md and the candidates' views, statistics_<name>.md):
#   1. Do the failures recur? The recipe's timed-out runs (the rule above) out of its 21. Fewer
#      than 3: the benchmark's were a seed's luck on these layouts, and no candidate is judged here.
#   2. A candidate is promising if it times out in at most half as many runs as the recipe
#      (rounded down) and its P(candidate > recipe) in success AUC over the 21 runs is at least 0.5.
#      A promising candidate gets a confirmation of its own on fresh layouts; none does otherwise.
#
#   ttr experiment examples/experiments/failure_seeds.yaml --plot   (resumable; about 25 minutes on 2 cores)
name: failure_seeds
recipe: recipe
pooled_statistics: the 7 failure layouts
statistics_for: [recipe_inset, recipe_tied, recipe_slow_turn]
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  tune502: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 502}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  tune504: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 504}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  tune500: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 500}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  tune501: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 501}}, ttr_config: examples/car_trap_ttr.yaml,
           ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1002}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1006: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1006}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1008}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1012: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1012}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  notrap3002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3002}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  notrap3005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3005}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3004}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
rewards:
  recipe:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  recipe_inset:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
    goal_inset: [0.1, 0.1, 0.15]
  recipe_tied:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    scale_goal_reward: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  recipe_slow_turn:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 0.5}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [3, 4, 5]
tuning: {tasks: [tune502, tune504, tune500, tune501], factors: [0.2, 1.0, 5.0, 25.0], algorithms: [PPO], seeds: [0], total_steps: 100000}
grid:
  - {algorithms: [PPO], rewards: [recipe, recipe_inset, recipe_tied, recipe_slow_turn, distance_progress], seeds: [3, 4, 5],
     tasks: [blocked1002, blocked1006, blocked1008, blocked1012, notrap3002, notrap3005, trap3004]}
