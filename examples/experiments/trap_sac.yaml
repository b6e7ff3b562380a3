# The distance barrier under the off-policy learner: SAC on the twelve trap layouts (after issue 25).
#
# Why: under PPO the recipe's gain over distance_progress on layouts with a distance barrier of
# at least 0.25 m is confirmed on twelve fresh layouts (trap_replication.yaml: P(recipe >
# distance_progress) = 0.76 [0.68, 0.84]), and under TRPO it is separated (trap_trpo.yaml:
# 0.7454). Under SAC the benchmark's 24 layouts gave both rewards near-zero success where the
# straight line is blocked (P = 0.60 [0.52, 0.69]) and a tie where it is free; no SAC run has
# trained on a layout with a distance barrier picked by the barrier rule.
#
# Fixed 2026-12-25, before any of these runs. Tasks: trap_replication.yaml's twelve `trap`
# layouts (generator `mixed`, the first 12 from seed 8000 with a barrier of at least 0.25 m),
# chosen by that rule before any run, not by any result. Rewards: the benchmark's recipe and
# distance_progress, the same specs. Learner: the benchmark's SAC (8 envs, a gradient step per
# env step, learning starts at 1,000 steps, a 64 x 64 net), 150k steps, 3 seeds, one seed at a
# time over all twelve layouts. Scales: both rewards at x1, as in the benchmark's SAC grid (equal,
# not tuned: a SAC tuning costs 32 runs of about 15 minutes). Hypothesis: P(recipe >
# distance_progress) in success AUC over the 12 layouts >= 0.75, with the interval's lower bound
# above 0.5.
#
#   ttr experiment examples/experiments/trap_sac.yaml --plot   (resumable; about 8 hours on 2 cores)
name: trap_sac
recipe: recipe
hypothesis: {against: distance_progress, stratum: trap, algorithm: SAC, at_least: 0.75, lower_above: 0.5}
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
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
  SAC: {n_envs: 8, kwargs: {learning_starts: 1000, gradient_steps: -1, policy_kwargs: {net_arch: [64, 64]}}}
seeds: [0, 1, 2]
grid:
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [0], tasks: &traps [trap8002, trap8005, trap8008,
       trap8009, trap8011, trap8014, trap8015, trap8016, trap8022, trap8023, trap8024, trap8025]}
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [1], tasks: *traps}
  - {algorithms: [SAC], rewards: [recipe, distance_progress], seeds: [2], tasks: *traps}
