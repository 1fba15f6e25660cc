# PPO on the spatial model (seed 000's 6-DOF dynamics): the same hyperparameters as ppo.yaml, with
# env_kwargs selecting the model. `artic train ArticBrakeBend-v0 --config configs/agents/ppo_spatial.yaml`
ArticBrakeBend-v0:
  n_envs: 64
  timesteps: 10000000
  max_minutes: 25
  eval_freq: 250000
  eval_episodes: 64
  checkpoint_freq: 1000000
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.99}
  policy: MlpPolicy
  policy_kwargs: {net_arch: [128, 128]}
  n_steps: 128
  batch_size: 1024
  n_epochs: 5
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  env_kwargs: {model: spatial}
