# Best trial of the Optuna study ArticLaneChange-v0_ppo (/work/main/runs/lc-ppo-search/study.db): trial 4 of 5 (5 complete, 0 pruned, 0 failed)
# objective: minimize rearward_amplification (failed episodes count as 2.5) over 100 validation episodes from seed 70000: 0.781594
# each trial: seed 0, 3000000 steps or 3.0 min of training from /work/main/configs/agents/ppo.yaml; searched: learning_rate, n_steps, batch_size, n_epochs, gae_lambda, clip_range, ent_coef, net_arch, log_std_init
# the ArticLaneChange-v0 section of /work/main/configs/agents/ppo.yaml with the best values: paste it into configs/agents/ppo.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget); the default: section
# is that file's, so that `artic train ArticLaneChange-v0 --algo ppo --config best.yaml` trains with the best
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
ArticLaneChange-v0:
  timesteps: 3000000
  policy_kwargs:
    log_std_init: -1.4402129755586093
    net_arch: [128, 128]
  learning_rate: 0.00048061182455591794
  n_steps: 128
  batch_size: 512
  n_epochs: 6
  gae_lambda: 0.9370829924007185
  clip_range: 0.2
  ent_coef: 0.0
