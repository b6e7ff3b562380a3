# The distance barrier under a second learner: TRPO on the twelve trap layouts (issue 25).
#
# Why: under PPO the recipe's gain over distance_progress on layouts with a distance barrier of
# at least 0.25 m is confirmed on twelve fresh layouts (examples/experiments/trap_replication.yaml:
# P(recipe > distance_progress) = 0.76 [0.68, 0.84]). The paper claims its reward helps under
# TRPO as well; issue 25 asks whether the gain holds beyond one learner. This asks the same
# question of the same twelve layouts under sb3-contrib's TRPO, which no run has trained on them.
#
# Fixed 2026-12-24, before any of these runs. Tasks: trap_replication.yaml's twelve `trap`
# layouts (generator `mixed`, the first 12 from seed 8000 with a barrier of at least 0.25 m),
# chosen by that rule before any run, not by any result. Rewards: the benchmark's recipe and
# distance_progress, the same specs. Learner: TRPO with the paper grid's settings (32 envs,
# 64 steps a rollout, batch 256, otherwise sb3-contrib's defaults), 3 seeds, 150k steps. Fair
# tuning: each reward's scale factor is tuned under TRPO with the benchmark's budget (4 factors x
# 4 tuning layouts x 1 seed = 16 runs per reward, 100k steps, the benchmark's tuning layouts).
# Hypothesis: P(recipe > distance_progress) in success AUC over the 12 layouts >= 0.75, with the
# interval's lower bound above 0.5.
#
#   ttr experiment examples/experiments/trap_trpo.yaml --plot   (resumable; about 25 minutes on 2 cores)
name: trap_trpo
recipe: recipe
# the header's hypothesis as data (added after the runs, the same bar): `plot` writes its verdict, unrounded,
# to hypothesis.md
hypothesis: {against: distance_progress, stratum: trap, at_least: 0.75, lower_above: 0.5}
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
  trap8002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8002}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8005}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8008}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8009}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8011: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8011}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8014: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8014}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8015: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8015}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8016: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8016}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8022: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8022}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8023: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8023}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8024: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8024}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  trap8025: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 8025}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
rewards:
  recipe:
    transform: progress
    params: {dt: 0.1, margin: 0.5}
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  TRPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0, 1, 2]
tuning: {tasks: [tune502, tune504, tune500, tune501], factors: [0.2, 1.0, 5.0, 25.0], algorithms: [TRPO], seeds: [0], total_steps: 100000}
grid:
  - {algorithms: [TRPO], rewards: [recipe, distance_progress], seeds: [0, 1, 2],
     tasks: [trap8002, trap8005, trap8008, trap8009, trap8011, trap8014,
       trap8015, trap8016, trap8022, trap8023, trap8024, trap8025]}
