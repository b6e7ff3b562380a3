# The README's main job (`make demo`): PPO on the torch-batched car's trap layout (a U-shaped
# cup in front of the goal, so the straight line to the goal leads into a dead end), once
# with the recommended TTR reward (`ttr_progress`: the env's +1000 / -400 plus the time-to-reach
# each step took off, differential-drive TTR) and once with the best distance reward of the
# paper grid (`distance_progress`: the same form with the distance to the goal). Three seeds
# each, 150k steps, two runs at a time; prints both learning curves and the summary, and
# writes out/demo/learning_curves.png. The stored run of this file is results/demo/.
name: demo
output: out/demo
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  car_trap: {env: batched_car, kwargs: {layout: trap}, ttr_config: examples/car_trap_ttr.yaml, n_envs: 32}
rewards:
  ttr_progress:
    transform: progress
    scale_to_goal: true
    model: {name: diff_drive, params: {max_speed: 1.0, min_speed: 0.0, max_turn_rate: 1.0}}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 4.0, 0.75], weights: [1, 1, 1], angle_dims: [2]}, scale_to_goal: true}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0, 1, 2]
