# A goal reward tied to the tuned scale: a confirmation on fresh layouts (issue 25).
#
# Why (docs/results.md "A goal reward that grows with the scale: not confirmed"): 9 of the
# recipe's 10 timed-out benchmark runs reach the goal's position box and miss its heading; at
# the tuned x25 the progress of an episode is about 25 times the goal's +1000, so the last turn
# pays little. The pilot's fix (goal reward 25,000 at the recipe's x25: the goal pays what the
# progress of a mean episode pays) gave full final success on the four tuning layouts, but the
# confirmation of examples/experiments/goal_reward.yaml tuned that candidate's scale too, chose
# x25 again, and so tested a goal-to-progress ratio of 1 to 25 once more. Here the tuned factor
# multiplies the goal reward as well (`scale_goal_reward: true`), so every factor keeps the
# pilot's ratio of 1 (the goal pays 1000 x factor, a mean episode's progress as much), and the
# tuning can move only the collision's -400 against the rest.
#
# Fixed 2026-12-24, before any of these runs. Tasks: generator `mixed` from seed 7000 on, the
# first 6 `open` and the first 6 `blocked` layouts by seed order
# (ttr_tasks.layouts.stratified_layouts("mixed", 7000, 6, CAR_SITE)), none seen by any run
# before, listed open and blocked in turn. Rewards: `recipe_tied` (the candidate, the config's
# `recipe:`, so the statistics give P(candidate > each other)), the benchmark's recipe
# (`recipe`) and `distance_progress`, each tuned with the benchmark's budget on its four tuning
# layouts (4 factors x 4 layouts x 1 seed at 100k steps; the runs of the two already tuned are
# the benchmark's, copied: the same specs). PPO, 3 seeds, 150k steps.
# Hypothesis: over the 12 layouts (statistics_pooled.md), P(recipe_tied > recipe) in success
# AUC is above one half with its interval's lower bound above 0.5. If so, the candidate
# replaces the recipe as the documented default and in the benchmark's next full run; if not,
# the recipe stays. Reported either way, not decisive: the same per stratum, and against
# distance_progress.
#
#   ttr experiment examples/experiments/goal_tied.yaml --plot   (resumable; about 25 minutes on 2 cores)
name: goal_tied
recipe: recipe_tied
# the header's hypothesis as data (added after the runs, the same bar): `plot` writes its verdict, unrounded,
# to hypothesis.md
hypothesis: {against: recipe, at_least: 0.5, lower_above: 0.5}
pooled_statistics: all 12 layouts
# added after the runs, a view and not a hypothesis: the incumbent recipe's P(recipe > each other)
# on these fresh layouts (statistics_recipe.md)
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
  open7000: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7000}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7002}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open7001: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7001}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7003: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7003}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open7004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7004}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7006: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7006}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open7005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7005}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7008}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open7007: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7007}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7012: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7012}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open7009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7009}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked7013: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 7013}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
rewards:
  recipe_tied:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    scale_goal_reward: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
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
  - {algorithms: [PPO], rewards: [recipe_tied, recipe, distance_progress], seeds: [0, 1, 2],
     tasks: [open7000, blocked7002, open7001, blocked7003, open7004, blocked7006,
       open7005, blocked7008, open7007, blocked7012, open7009, blocked7013]}
