env_id: ArticReverse-v0
algo: ppo
seed: 0
timesteps: 13861120
max_minutes: 28.0
run:
  n_envs: 64
  timesteps: 13861120
  max_minutes: 25
  eval_freq: 250000
  eval_episodes: 64
  checkpoint_freq: 1000000
  normalize:
    norm_obs: true
    norm_reward: true
    gamma: 0.995
  env_kwargs:
    vehicle: b-double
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
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
shipped_from: ArticReverse-v0-b-double_ppo_s0_more/model.zip
