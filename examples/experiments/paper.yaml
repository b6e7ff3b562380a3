# The paper's experiments (Figs. 3-5), sized for a 2-core machine:
#   ttr experiment examples/experiments/paper.yaml      (hours; run it again to resume)
#   ttr experiment plot examples/experiments/paper.yaml (figures and summary.md)
#
# Tasks: the torch-batched car on the paper's layout, on a layout with a wall across the
# straight line to the goal and on one with a U-shaped cup in front of the goal (300k steps),
# and the pybullet planar quadrotor, also with a slab across its straight line (quad_blocked). Rewards: the paper's three
# (sparse, distance with lambda in {0, 0.1, 1, 10}, TTR at scale 1 with the paper's Dubins
# model), and the progress form (transforms.md) of TTR and of the distance, scaled by one
# rule (scale x mean start potential = the goal reward), with the TTR of the
# differential-drive model that can turn in place as the robot can. Actions are rescaled to
# [-1, 1]; VecNormalize normalizes observations and rewards, outside the reward wrapper.
#
# The sub-grids run in order: what the comparison rests on first, then the lambda
# screening, then more seeds. docs/results.md reports what this produced.
name: paper
pages: [docs/results.md]     # `ttr experiment plot` refreshes the summary table there
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 32}
  car_blocked: {env: batched_car, kwargs: {layout: blocked}, ttr_config: examples/car_blocked_ttr.yaml, n_envs: 32}
  quad: {env: "ttr_tasks:TTRPlanarQuad-v0", ttr_config: examples/quad_ttr.yaml, n_envs: 8}
  # beyond the paper: a slab across the straight line, which the decomposed TTR cannot see
  quad_blocked: {env: "ttr_tasks:TTRPlanarQuad-v0", kwargs: {layout: blocked}, ttr_config: examples/quad_ttr.yaml, n_envs: 8}
  # the same envs with the differential-drive TTR on the exact configuration space, 161 x 161 x 48
  car_cspace: {env: batched_car, ttr_config: examples/car_cspace_ttr.yaml, n_envs: 32}
  car_blocked_cspace: {env: batched_car, kwargs: {layout: blocked}, ttr_config: examples/car_blocked_cspace_ttr.yaml, n_envs: 32}
  # beyond the paper: a U-shaped cup in front of the goal, a deep local optimum for the distance
  car_trap: {env: batched_car, kwargs: {layout: trap}, ttr_config: examples/car_trap_ttr.yaml, n_envs: 32}
rewards:
  sparse: {transform: sparse}
  distance_l0: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 0], angle_dims: [2]}}
  distance_l0.1: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 0.1], angle_dims: [2]}}
  distance_l1: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}}
  distance_l10: {transform: distance, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 10], angle_dims: [2]}}
  ttr: {transform: ttr}
  ttr_progress:
    transform: progress
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
  # ablations: the paper's Dubins model with the progress form; discounted potential shaping
  ttr_dubins_progress: {transform: progress, scale_to_goal: true}
  ttr_potential:
    transform: potential
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  # the quadrotor's distance is on (x, z, psi), dims 0, 2, 4 of its TTR state
  quad_distance_l0: {transform: distance, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 0], angle_dims: [2]}}
  quad_distance_l10: {transform: distance, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 10], angle_dims: [2]}}
  quad_ttr_progress: {transform: progress, scale_to_goal: true}
  quad_distance_progress: {transform: distance_progress, params: {target: [4.0, 9.0, 0.75], dims: [0, 2, 4], weights: [1, 1, 10], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
  TRPO: {kwargs: {n_steps: 64, batch_size: 256}}
  DDPG: {n_envs: 8, kwargs: {learning_starts: 1000, action_noise_std: 0.1, policy_kwargs: {net_arch: [64, 64]}}}
seeds: [0, 1, 2]
grid:
  - {tasks: [car, car_blocked], algorithms: [PPO], rewards: [sparse, distance_l1, ttr, ttr_progress, distance_progress], seeds: [0]}
  - {tasks: [car, car_blocked], algorithms: [TRPO], rewards: [sparse, distance_l1, ttr, ttr_progress, distance_progress], seeds: [0]}
  - {tasks: [car_cspace, car_blocked_cspace], algorithms: [PPO], rewards: [ttr_progress], seeds: [0, 1, 2]}
  - {tasks: [quad], algorithms: [PPO], rewards: [sparse, quad_distance_l10, ttr, quad_ttr_progress, quad_distance_progress], seeds: [0]}
  - {tasks: [quad], algorithms: [PPO], rewards: [quad_ttr_progress, quad_distance_progress], seeds: [1]}
  - {tasks: [car_cspace], algorithms: [DDPG, TRPO], rewards: [ttr_progress], seeds: [0]}
  - {tasks: [car], algorithms: [DDPG], rewards: [distance_progress], seeds: [0]}
  - {tasks: [car, car_blocked], algorithms: [PPO], rewards: [sparse, distance_l1, ttr, ttr_progress, distance_progress], seeds: [1, 2]}
  - {tasks: [car_trap], algorithms: [PPO], rewards: [ttr_progress, distance_progress, distance_l1, ttr, ttr_potential, sparse], seeds: [0, 1, 2], total_steps: 300000}
  - {tasks: [car_trap], algorithms: [TRPO], rewards: [ttr_progress, distance_progress, distance_l1, sparse], seeds: [0], total_steps: 300000}
  - {tasks: [quad_blocked], algorithms: [PPO], rewards: [quad_ttr_progress, quad_distance_progress, ttr, sparse], seeds: [0]}
  - {tasks: [car_blocked_cspace], algorithms: [TRPO], rewards: [ttr_progress], seeds: [0]}
  - {tasks: [car, car_blocked], algorithms: [PPO], rewards: [distance_l0, distance_l0.1, distance_l10, ttr_dubins_progress, ttr_potential], seeds: [0]}
  - {tasks: [car, car_blocked], algorithms: [DDPG], rewards: [sparse, distance_l1, ttr, ttr_progress, distance_progress], seeds: [0]}
  - {tasks: [car, car_blocked], algorithms: [TRPO, DDPG], rewards: [sparse, distance_l1, ttr, ttr_progress, distance_progress], seeds: [1, 2]}
  - {tasks: [quad], algorithms: [PPO], rewards: [quad_distance_l0], seeds: [0]}
