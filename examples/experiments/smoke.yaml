# A CI-sized experiment: the same pipeline as paper.yaml at a tiny budget.
name: smoke
total_steps: 1024
eval_every: 512
eval_episodes: 4
tasks:
  car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 8}
rewards:
  ttr: {transform: ttr}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 128, n_epochs: 2}}
seeds: [0]
