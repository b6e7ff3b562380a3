# Pilot: PPO on the torch-batched car, both layouts, one seed, the paper's rewards and the
# potential-based forms of TTR and distance (scale_to_goal).
name: pilot
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 32}
  car_blocked: {env: batched_car, kwargs: {layout: blocked}, ttr_config: examples/car_blocked_ttr.yaml, n_envs: 32}
rewards:
  ttr: {transform: ttr}
  ttr_potential: {transform: potential, scale_to_goal: true}
  distance_l1: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}}
  distance_potential_l1: {transform: distance_potential, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0]
