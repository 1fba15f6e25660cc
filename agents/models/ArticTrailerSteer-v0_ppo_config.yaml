env_id: ArticTrailerSteer-v0
algo: ppo
seed: 1
timesteps: 15007744
max_minutes: 28.0
run:
  n_envs: 64
  timesteps: 15007744
  max_minutes: 28.0
  eval_freq: 250000
  eval_episodes: 32
  checkpoint_freq: 1000000
  normalize:
    norm_obs: true
    norm_reward: true
    gamma: 0.99
  env_kwargs: {}
hyperparameters:
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
    log_std_init: -1.5
  n_steps: 128
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
shipped_from: ts15m_s1/model.zip
