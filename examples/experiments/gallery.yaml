# Gallery comparisons (docs/gallery.md): two third-party envs, each wrapped by its gallery
# config, trained with the env's own reward, the TTR reward and potential-based TTR shaping.
#   ttr experiment examples/experiments/gallery.yaml      (resumable; about 1.5 h on 2 cores)
#   ttr experiment examples/experiments/gallery.yaml --limit 9   (the MountainCar runs only)
# Results go to results/gallery; `ttr experiment plot` refreshes docs/gallery.md's tables.
# MountainCarContinuous-v0 (PPO): the env pays +100 at the flag and -0.1 u^2 per step, so an
#   agent that never finds the flag learns to stand still. phi is in env steps.
# PointMaze_UMaze-v3 (SAC): the env pays 1 at the goal and 0 elsewhere; the goal moves every
#   episode and the TTR is solved per goal cell (per_goal).
name: gallery
output: results/gallery
pages: [docs/gallery.md]
total_steps: 100000
eval_every: 10000
eval_episodes: 10
log_states_every: 0
tasks:
  mountain_car: {env: MountainCarContinuous-v0, ttr_config: examples/gallery/mountain_car_ttr.yaml, n_envs: 4,
                 success: terminated}
  point_maze: {env: "gymnasium_robotics:PointMaze_UMaze-v3", kwargs: {continuing_task: false},
               ttr_config: examples/gallery/point_maze_ttr.yaml, n_envs: 4, success: success}
rewards:
  env: {transform: env}
  car_ttr: {transform: ttr, params: {scale: 0.01, goal_reward: 100.0}}      # -phi/100 per step, +100 at the flag
  car_potential: {transform: potential, params: {scale: 0.1}}              # env + 0.1 (phi(s) - gamma phi(s'))
  # phi is in seconds and changes by about 0.02 a step: scales that make it count against the goal's reward
  maze_ttr: {transform: ttr, params: {scale: 1.0, goal_reward: 10.0}}       # -phi per step, +10 at the goal
  maze_potential: {transform: potential, params: {scale: 10.0}}            # env + 10 (phi(s) - gamma phi(s'))
algorithms:
  PPO: {kwargs: {n_steps: 512, batch_size: 256, learning_rate: 3.0e-4}}
  SAC: {kwargs: {learning_starts: 1000, buffer_size: 100000}}          # 4 envs: one gradient step per 4 env steps
  SAC_1env: {class: "stable_baselines3:SAC", n_envs: 1, kwargs: {learning_starts: 1000, buffer_size: 100000}}
seeds: [0, 1, 2]
grid:
  - {tasks: [mountain_car], rewards: [env, car_ttr, car_potential], algorithms: [PPO]}
  - {tasks: [point_maze], rewards: [env], algorithms: [SAC], seeds: [0, 1], total_steps: 30000}
  - {tasks: [point_maze], rewards: [env, maze_ttr, maze_potential], algorithms: [SAC_1env], seeds: [0],
     total_steps: 30000}                                               # about 25 min per run here
