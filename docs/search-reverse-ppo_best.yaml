# Best trial of the Optuna study ArticReverse-v0_ppo (/work/main/runs/rev-ppo-search/study.db): trial 2 of 6 (3 complete, 3 pruned, 0 failed)
# objective: maximize success_rate over 100 validation episodes from seed 70000: 0.81
# each trial: seed 0, 6000000 steps or 7.0 min of training from /work/main/configs/agents/ppo.yaml; searched: learning_rate, n_steps, batch_size, n_epochs, gae_lambda, clip_range, ent_coef, net_arch, gamma
# the ArticReverse-v0 section of /work/main/configs/agents/ppo.yaml with the best values: paste it into configs/agents/ppo.yaml
# (its timesteps / max_minutes are the file's, not the trials' short budget)
ArticReverse-v0:
  timesteps: 6000000
  gamma: 0.995
  normalize: {gamma: 0.995}
  learning_rate: 0.00017722247018309538
  n_steps: 128
  batch_size: 1024
  n_epochs: 7
  gae_lambda: 0.9215312642081572
  clip_range: 0.3
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [128, 128]
