# The TTR's goal inside the env's: a confirmation on fresh layouts (issue 25).
#
# Why (docs/results.md "Why the recipe's learners time out", PPO and SAC): the recipe's learners
# that time out reach the goal and miss its heading: 0.77 to 1.00 of the PPO runs' states in the
# goal's position box head above the window [0.45, 1.05] rad, and the SAC runs that fail on open
# layouts stay within 2 m of the goal with their headings above it. The straight way from the
# start area to the goal runs at about the window's upper edge, and the TTR, 0 on the whole goal
# box, leads a learner to the box's edge: the path that is optimal for the model grazes the
# window, and a learner that follows it with any error arrives just outside. The candidate
# `recipe_inset` is the recipe whose TTR goal is the env's goal shrunk by 0.1 m on each side in x
# and y and 0.15 rad in heading (`goal_inset: [0.1, 0.1, 0.15]`: the box [3.8, 4.2]^2 x [0.6, 0.9]),
# so that the TTR leads into the window's interior; the env's success test (its own goal box) and
# everything else of the recipe are unchanged.
#
# Fixed 2026-12-24, before any of these runs. Tasks: generator `mixed` from seed 9000 on, the first
# 6 `open` and the first 6 `blocked` layouts by seed order
# (ttr_tasks.layouts.stratified_layouts("mixed", 9000, 6, CAR_SITE)), none seen by any run before,
# listed open and blocked in turn. Rewards: `recipe_inset` (the candidate, the config's `recipe:`, so
# the statistics give P(candidate > each other)), the benchmark's recipe (`recipe`) and
# `distance_progress`, each tuned with the benchmark's budget on its four tuning layouts (4 factors
# x 4 layouts x 1 seed at 100k steps; the runs of the two already tuned are the benchmark's, copied:
# the same specs). PPO, 3 seeds, 150k steps.
# Hypothesis: over the 12 layouts (statistics_pooled.md), P(recipe_inset > recipe) in success AUC is
# at least one half with its interval's lower bound above 0.5 (hypothesis.md). If so, the candidate
# replaces the recipe as the documented default and in the benchmark's next full run; if not, the
# recipe stays. Reported either way, not decisive: the same per stratum, against distance_progress,
# and how the runs end (outcomes.md: the candidate should time out less).
#
#   ttr experiment examples/experiments/goal_inset.yaml --plot   (resumable; about 35 minutes on 2 cores)
name: goal_inset
recipe: recipe_inset
hypothesis: {against: recipe, at_least: 0.5, lower_above: 0.5}
pooled_statistics: all 12 layouts
statistics_for: [recipe]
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
  open9000: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9000}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9003: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9003}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open9001: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9001}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9004}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open9002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9002}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9005}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open9009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9009}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9006: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9006}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open9010: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9010}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9007: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9007}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open9014: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9014}}, ttr_config: examples/car_trap_ttr.yaml,
             ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked9008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 9008}}, ttr_config: examples/car_trap_ttr.yaml,
                ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
rewards:
  recipe_inset:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
    goal_inset: [0.1, 0.1, 0.15]
  recipe:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0, 1, 2]
tuning: {tasks: [tune502, tune504, tune500, tune501], factors: [0.2, 1.0, 5.0, 25.0], algorithms: [PPO], seeds: [0], total_steps: 100000}
grid:
  - {algorithms: [PPO], rewards: [recipe_inset, recipe, distance_progress], seeds: [0, 1, 2],
     tasks: [open9000, blocked9003, open9001, blocked9004, open9002, blocked9005,
       open9009, blocked9006, open9010, blocked9007, open9014, blocked9008]}
