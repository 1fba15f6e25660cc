env_id: ArticBrakeBend-v0
algo: ppo
seed: 0
timesteps: 19262464
max_minutes: 28
run:
  n_envs: 64
  timesteps: 19262464
  max_minutes: 28
  eval_freq: 250000
  eval_episodes: 64
  checkpoint_freq: 1000000
  normalize:
    norm_obs: true
    norm_reward: true
    gamma: 0.99
  env_kwargs:
    reward_steer: 0.05
    reward_failure: -20
hyperparameters:
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
  n_steps: 128
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
shipped_from: bb-fail20/s0/model.zip
