# The paper's experiments (Figs. 3-5), sized for a 2-core machine: `ttr experiment examples/experiments/paper.yaml`.
#
# Tasks: the torch-batched car (the paper's car task, and a layout with a wall across the
# straight line to the goal) and the pybullet planar quadrotor. Rewards: the paper's three
# (sparse, distance with lambda in {0, 0.1, 1, 10}, TTR at scale 1), and potential-based
# shaping with TTR and with the distance (scaled by the same rule: scale x mean start
# potential = the goal reward). Actions are rescaled to [-1, 1]; observations and rewards
# are normalized by VecNormalize, outside the reward wrapper.
#
# Budget: every cell with seed 0 first (the lambda screening), then seeds 1 and 2 for the
# rewards that matter; see docs/results.md for what this produced.
name: paper
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 32}
  car_blocked: {env: batched_car, kwargs: {layout: blocked}, ttr_config: examples/car_blocked_ttr.yaml, n_envs: 32}
  quad: {env: "ttr_plugins.envs:TTRPlanarQuad-v0", ttr_config: examples/quad_ttr.yaml, n_envs: 8}
rewards:
  sparse: {transform: sparse}
  distance_l0: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 0], angle_dims: [2]}}
  distance_l0.1: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 0.1], angle_dims: [2]}}
  distance_l1: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}}
  distance_l10: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 10], angle_dims: [2]}}
  ttr: {transform: ttr}
  ttr_potential: {transform: potential, scale_to_goal: true}
  distance_potential: {transform: distance_potential, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
  # the quadrotor's distance is on (x, z, psi), dims 0, 2, 4 of its TTR state
  quad_distance_l0: {transform: distance, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 0], angle_dims: [2]}}
  quad_distance_l10: {transform: distance, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 10], angle_dims: [2]}}
  quad_distance_potential: {transform: distance_potential, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 10], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
  TRPO: {kwargs: {n_steps: 64, batch_size: 256}}
  DDPG: {n_envs: 8, kwargs: {learning_starts: 1000, action_noise_std: 0.1}}
seeds: [0, 1, 2]
grid:
  # seed 0: every reward (lambda screening) on both car layouts under the three algorithms
  - {tasks: [car, car_blocked], rewards: [sparse, distance_l0, distance_l0.1, distance_l1, distance_l10, ttr, ttr_potential, distance_potential], seeds: [0]}
  # the quadrotor under PPO: the paper's rewards with its best distance (lambda = 10) and lambda = 0
  - {tasks: [quad], algorithms: [PPO], rewards: [sparse, quad_distance_l0, quad_distance_l10, ttr, ttr_potential, quad_distance_potential], seeds: [0]}
  # more seeds for the rewards the comparison rests on
  - {tasks: [car, car_blocked], rewards: [sparse, distance_l1, ttr, ttr_potential, distance_potential], seeds: [1, 2]}
