# The README's main job (`make demo`): PPO on the torch-batched car (the paper's car task),
# once with the TTR reward (Eq. approx_r) and once with the sparse reward, one seed each,
# 150k steps; prints both success rates and writes out/demo/learning_curves.png.
name: demo
output: out/demo
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 32}
rewards:
  ttr: {transform: ttr}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0]
