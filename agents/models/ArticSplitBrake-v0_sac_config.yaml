env_id: ArticSplitBrake-v0
algo: sac
seed: 0
timesteps: 1034824
max_minutes: 12
run:
  n_envs: 8
  timesteps: 1034824
  max_minutes: 12
  eval_freq: 25000
  eval_episodes: 32
  checkpoint_freq: 50000
  normalize:
    norm_obs: true
    norm_reward: false
    gamma: 0.99
  env_kwargs: {}
hyperparameters:
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 2
  gamma: 0.99
  tau: 0.005
shipped_from: ArticSplitBrake-v0_sac_s0/model.zip
