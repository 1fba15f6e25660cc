# Best trial of the Optuna study ArticLaneChange-v0_sac (/work/main/runs/lane-change-sac-search/study.db): trial 0 of 5 (5 complete, 0 pruned, 0 failed)
# objective: minimize rearward_amplification (failed episodes count as 2.5) over 100 validation episodes from seed 70000: 1.39806
# each trial: seed 0, 300000 steps or 8.0 min of training from /work/main/configs/agents/sac.yaml; searched: learning_rate, batch_size, gradient_steps, learning_starts, tau, gamma, ent_coef, net_arch
# the ArticLaneChange-v0 section of /work/main/configs/agents/sac.yaml with the best values: paste it into configs/agents/sac.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget); the default: section
# is that file's, so that `artic train ArticLaneChange-v0 --algo sac --config best.yaml` trains with the best
# trial's settings
default:
  n_envs: 8
  timesteps: 1500000
  max_minutes: 12
  eval_freq: 25000
  eval_episodes: 32
  checkpoint_freq: 50000
  normalize: {norm_obs: true, norm_reward: false, gamma: 0.99}
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 2
  gamma: 0.99
  tau: 0.005
  ent_coef: auto
  env_kwargs: {}
ArticLaneChange-v0:
  learning_rate: 0.0003
  batch_size: 256
  gradient_steps: 2
  learning_starts: 5000
  tau: 0.005
  gamma: 0.99
  ent_coef: auto
  policy_kwargs:
    net_arch: [128, 128]
  normalize: {gamma: 0.99}
