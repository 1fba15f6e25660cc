# Best trial of the Optuna study ArticBrakeBend-v0_ppo (/work/main/runs/bb-ppo-search/study.db): trial 5 of 6 (4 complete, 2 pruned, 0 failed)
# objective: maximize success_rate over 100 validation episodes from seed 70000: 0.94
# each trial: seed 0, 20000000 steps or 7.0 min of training from /work/main/configs/agents/ppo.yaml; searched: learning_rate, n_steps, batch_size, n_epochs, gae_lambda, clip_range, ent_coef, net_arch
# the ArticBrakeBend-v0 section of /work/main/configs/agents/ppo.yaml with the best values: paste it into configs/agents/ppo.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget); the default: section
# is that file's, so that `artic train ArticBrakeBend-v0 --algo ppo --config best.yaml` trains with the best
# trial's settings
default:
  n_envs: 64
  timesteps: 10000000
  max_minutes: 25
  eval_freq: 250000
  eval_episodes: 64
  checkpoint_freq: 1000000
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.99}
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
  n_steps: 128
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  env_kwargs: {}
ArticBrakeBend-v0:
  timesteps: 20000000
  max_minutes: 28
  learning_rate: 0.0008116292911540509
  n_steps: 256
  batch_size: 1024
  n_epochs: 10
  gae_lambda: 0.926608077864839
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [128, 128]
