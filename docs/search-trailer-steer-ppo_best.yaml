# Best trial of the Optuna study ArticTrailerSteer-v0_ppo (/work/main/runs/ts-ppo-search/study.db): trial 6 of 10 (10 complete, 0 pruned, 0 failed)
# objective: minimize max_offtracking_m (failed episodes count as 2.0) over 100 validation episodes from seed 70000: 0.0752064
# each trial: seed 0, 5000000 steps or 4.0 min of training from /work/main/configs/agents/ppo.yaml; searched: learning_rate, n_steps, batch_size, n_epochs, gae_lambda, clip_range, ent_coef, net_arch, log_std_init
# the ArticTrailerSteer-v0 section of /work/main/configs/agents/ppo.yaml with the best values: paste it into configs/agents/ppo.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget); the default: section
# is that file's, so that `artic train ArticTrailerSteer-v0 --algo ppo --config best.yaml` trains with the best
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
ArticTrailerSteer-v0:
  # budget updated by hand when configs/agents/ppo.yaml went from 5M steps to 15M within 28 minutes
  timesteps: 15000000
  max_minutes: 28
  eval_episodes: 32
  policy_kwargs:
    log_std_init: -0.9001636282972458
    net_arch: [128, 128]
  learning_rate: 0.00011993230955344122
  n_steps: 128
  batch_size: 512
  n_epochs: 9
  gae_lambda: 0.9622741197655748
  clip_range: 0.2
  ent_coef: 0.0
