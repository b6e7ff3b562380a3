# The benchmark of issue 25: does the TTR reward help beyond the layout built to show it?
#
# Tasks, chosen before any run by seed order alone (listed open and blocked in turn, so a
# partial run covers both strata): generator `mixed`, from seed 1000 on, the
# first 12 `open` layouts (the straight line from the start area's centre to the goal is free)
# and the first 12 `blocked` ones, none of them seen by the pilot (seeds 0-16) or the tuning.
# Tuning tasks: the first two of each stratum from seed 500 on. Each task takes its TTR from
# the env (ttr_from_env); state and events come from examples/car_trap_ttr.yaml.
#
# Rewards: the recipe (`recipe`: TTR progress of the differential-drive model, at most
# dt (1 + margin) of TTR per step, the env's +1000 / -400), the best distance shaping of the
# paper grid (`distance_progress`), the paper's `distance` and `ttr`, and `sparse`. Every
# scaled reward gets the same tuning budget for its scale (tuning: 4 factors x 4 layouts x
# 1 seed = 16 runs per reward and algorithm, at 100k steps) and trains at the factor with
# the best mean success AUC there (results/benchmark/tuning/choice.md).
#
# The distance barrier, a confirmation (added 2026-12-22, before any of its runs). On the 24
# layouts above, the recipe beat distance_progress where following the distance gets stuck
# behind boxes and must climb back up by a margin (the layout's distance barrier,
# ttr_tasks/layout_barrier.py), and tied or lost where it slides round them (an exploratory
# finding: docs/results.md). Hypothesis, fixed before these runs: on fresh layouts with a
# barrier of at least 0.25 m (stratum `trap`), P(recipe > distance_progress) >= 0.75 with the
# interval's lower bound above 0.5; on `blocked` layouts with a barrier below 0.25 m (stratum
# `no_trap`), no such separation. Tasks: generator `mixed` from seed 3000 on, the first 6 of
# each (ttr_tasks.layout_barrier.confirmation_layouts), the same tuned scale factors.
#
# The tuning's edge (added 2026-12-24, before any of its runs). Both progress forms chose the
# largest of the three factors (x5), so their best scale may lie beyond the range tried. Every
# scaled reward gets a fourth factor, x25 (4 more runs each: the budget stays equal). Rule,
# fixed now: where a reward's choice moves, all of its PPO evaluation runs train again at the
# new factor (`--retrain-stale`; the x5 runs are kept in results/benchmark/superseded/), and
# the pages report the new choice; where it stays, x5 was the best of the four.
#
#   ttr experiment examples/experiments/benchmark.yaml --plot   (resumable; hours on 2 cores)
name: benchmark
pages: [docs/results.md]
recipe: recipe
# the header's hypothesis as data (added after the runs, the same bar): `plot` writes its verdict, unrounded,
# to hypothesis.md
hypothesis: {against: distance_progress, stratum: trap, algorithm: PPO, at_least: 0.75, lower_above: 0.5}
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
  open1007: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1007}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1000: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1000}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1011: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1011}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1001: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1001}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1015: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1015}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1002}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1019: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1019}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1003: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1003}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1020: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1020}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1004}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1024: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1024}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1005}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1026: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1026}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1006: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1006}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1029: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1029}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1008: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1008}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1031: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1031}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1009}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1032: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1032}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1010: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1010}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1041: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1041}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1012: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1012}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  open1045: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1045}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  blocked1013: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 1013}}, ttr_config: examples/car_trap_ttr.yaml,
               ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32}
  trap3000: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3000}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3002: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3002}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3004: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3004}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3005: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3005}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3007: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3007}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3012: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3012}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3009: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3009}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3020: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3020}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3010: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3010}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3024: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3024}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
  trap3011: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3011}}, ttr_config: examples/car_trap_ttr.yaml,
            ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: trap}
  notrap3027: {env: batched_car, kwargs: {layout: {generator: mixed, seed: 3027}}, ttr_config: examples/car_trap_ttr.yaml,
              ttr_from_env: {shape: [121, 121, 48], inflate: 0.17}, n_envs: 32, stratum: no_trap}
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
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
  # as many gradient steps as env steps: with one per vector step (one per 8 env steps) SAC
  # learned nothing in its first 10 runs (results/benchmark/sac_first_setting/,
  # examples/experiments/sac_pilot.yaml)
  SAC: {n_envs: 8, kwargs: {learning_starts: 1000, gradient_steps: -1, policy_kwargs: {net_arch: [64, 64]}}}
seeds: [0, 1, 2]
tuning: {tasks: [tune502, tune504, tune500, tune501], factors: [0.2, 1.0, 5.0, 25.0], algorithms: [PPO], seeds: [0], total_steps: 100000}
grid:
  # the recipe against the best distance shaping first, on every layout, one seed at a time,
  # to 3 seeds; then the paper's rewards and sparse
  - {algorithms: [PPO], rewards: [recipe, distance_progress], seeds: [0],
     tasks: &layouts [open1007, blocked1000, open1011, blocked1001, open1015, blocked1002, open1019,
       blocked1003, open1020, blocked1004, open1024, blocked1005, open1026, blocked1006, open1029,
       blocked1008, open1031, blocked1009, open1032, blocked1010, open1041, blocked1012, open1045,
       blocked1013]}
  - {algorithms: [PPO], rewards: [recipe, distance_progress], seeds: [1], tasks: *layouts}
  - {algorithms: [PPO], rewards: [recipe, distance_progress], seeds: [2], tasks: *layouts}
  - {algorithms: [PPO], rewards: [distance, ttr, sparse], seeds: [0], tasks: *layouts}
  - {algorithms: [PPO], rewards: [distance, ttr, sparse], seeds: [1, 2], tasks: *layouts}
  # the confirmation of the distance barrier (see the header): fresh layouts, the recipe against
  # the best distance shaping, 3 seeds, the scale factors tuned above
  - {algorithms: [PPO], rewards: [recipe, distance_progress], seeds: [0, 1, 2],
     tasks: [trap3000, notrap3002, trap3004, notrap3005, trap3007, notrap3012, trap3009, notrap3020, trap3010, notrap3024, trap3011, notrap3027]}
  # the off-policy learner, in the same order: the recipe against the best distance shaping,
  # one seed at a time. The paper's rewards and sparse are not run under SAC (dropped
  # 2026-12-22, before any of those runs): 216 runs of about 15 min each, for rewards the
  # recipe beats under PPO with P >= 0.84 in every stratum; issue 25's off-policy goal
  # compares the recipe with the best distance shaping only.
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [0], tasks: *layouts}
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [1], tasks: *layouts}
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [2], tasks: *layouts}
