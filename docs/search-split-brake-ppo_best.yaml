# Best trial of the Optuna study ArticSplitBrake-v0_ppo (/work/main/runs/sb-ppo-search/study.db): trial 1 of 6 (3 complete, 3 pruned, 0 failed)
# objective: maximize success_rate over 100 validation episodes from seed 70000: 1
# each trial: seed 0, 6000000 steps or 7.0 min of training from /work/main/configs/agents/ppo.yaml; searched: learning_rate, n_steps, batch_size, n_epochs, gae_lambda, clip_range, ent_coef, net_arch
# the ArticSplitBrake-v0 section of /work/main/configs/agents/ppo.yaml with the best values: paste it into configs/agents/ppo.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget)
ArticSplitBrake-v0:
  timesteps: 6000000
  learning_rate: 0.00035384535909065536
  n_steps: 64
  batch_size: 1024
  n_epochs: 10
  gae_lambda: 0.9867296484450926
  clip_range: 0.2
  ent_coef: 0.0001
  policy_kwargs:
    net_arch: [128, 128]
