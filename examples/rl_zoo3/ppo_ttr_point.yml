# rl-zoo3 hyperparameters: PPO on TTRPoint-v0 with the TTR reward on the VecEnv (docs/rl-zoo3.md).
#   python -m rl_zoo3.train --algo ppo --env TTRPoint-v0 --gym-packages ttr_tasks \
#       -conf examples/rl_zoo3/ppo_ttr_point.yml -tb out/rl_zoo3_tb
# VecTTRReward sits inside VecNormalize (rl-zoo3 applies vec_env_wrapper before `normalize`),
# and TTRLoggerCallback writes ttr/ep_shaped_mean, ttr/ep_original_mean, ... to TensorBoard.
TTRPoint-v0:
  n_envs: 4
  n_timesteps: !!float 3e4
  policy: MlpPolicy
  n_steps: 128
  batch_size: 256
  learning_rate: !!float 1e-3
  normalize: "{'norm_obs': False, 'norm_reward': True}"
  vec_env_wrapper:
    - ttr_adapters.sb3.VecTTRReward:
        config: examples/point_ttr.yaml
  callback:
    - ttr_adapters.sb3.TTRLoggerCallback
