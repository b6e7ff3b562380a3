# A goal reward that grows with the scale: a confirmation on fresh layouts (issue 25).
#
# Why (results/recipe_failures/diagnosis.md, docs/results.md "Why the recipe's learners time
# out"): 9 of the recipe's 10 timed-out benchmark runs reach the goal's position box and miss
# its heading. At the tuned x25 the progress over an episode is about 25 times the goal's
# +1000, so the last turn into the goal pays little. A pilot on the four tuning layouts only
# (examples/experiments/recipe_failures.py pilot) gave the recipe with a goal reward of 25,000
# (`recipe_goal`) full final success in all 12 runs, the recipe in 11 of 12.
#
# Fixed before any of these runs. Tasks: generator `mixed` from seed 6000 on, the first 6
# layouts with a distance barrier of at least 0.25 m (`trap`) and the first 6 blocked ones with
# less (`no_trap`) (ttr_tasks.layout_barrier.confirmation_layouts(first_seed=6000)), none
# seen by any run before. Rewards: `recipe_goal` (the candidate, the config's `recipe:` so the
# statistics give P(candidate > each other)), the benchmark's recipe (`recipe`) and
# `distance_progress`, each tuned with the benchmark's budget (4 factors x 4 tuning layouts;
# the runs of the two already tuned are the benchmark's, copied: the same specs). PPO, 3 seeds,
# 150k steps. Hypothesis: over the 12 layouts, P(recipe_goal > recipe) in success AUC is
# above one half with the interval's lower bound above 0.5. If so, the candidate replaces the
# recipe in the benchmark's next full run; if not, the recipe stays.
#
#   ttr experiment examples/experiments/goal_reward.yaml --plot   (resumable; ~35 min on 2 cores)
name: goal_reward
recipe: recipe_goal
# the header's hypothesis as data (added after the runs, the same bar): `plot` writes its verdict, unrounded,
# to hypothesis.md
hypothesis: {against: recipe, at_least: 0.5, lower_above: 0.5}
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
  trap6001: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6001}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6000: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6000}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap6005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6005}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6003: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6003}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap6007: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6007}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6004}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap6008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6008}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6006: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6006}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap6009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6009}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6015: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6015}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap6011: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6011}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap6020: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 6020}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
rewards:
  recipe_goal:
    transform: progress
    params: {dt: 0.1, margin: 0.5, goal_reward: 25000.0}
    scale_to_goal: true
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
  - {algorithms: [PPO], rewards: [recipe_goal, recipe, distance_progress], seeds: [0, 1, 2],
     tasks: [trap6001, notrap6000, trap6005, notrap6003, trap6007, notrap6004, trap6008, notrap6006, trap6009, notrap6015, trap6011, notrap6020]}
