# rl-zoo3 hyperparameters: SAC on TTRPoint-v0 with the gymnasium wrapper on each env (docs/rl-zoo3.md).
#   python -m rl_zoo3.train --algo sac --env TTRPoint-v0 --gym-packages ttr_tasks \
#       -conf examples/rl_zoo3/sac_ttr_point_env_wrapper.yml -tb out/rl_zoo3_tb
# rl-zoo3 puts Monitor under env_wrapper, so rollout/ep_rew_mean is the env's own return;
# TTRLoggerCallback logs the shaped one (ttr/ep_shaped_mean) beside it.
TTRPoint-v0:
  n_timesteps: !!float 2e4
  policy: MlpPolicy
  learning_starts: 500
  env_wrapper:
    - ttr_adapters.gymnasium.TTRReward:
        config: examples/point_ttr.yaml
  callback:
    - ttr_adapters.sb3.TTRLoggerCallback
