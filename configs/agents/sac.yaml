# SAC hyperparameters: `default:` holds what every environment shares; a section named by an env id
# overrides it key by key (env_kwargs, normalize and policy_kwargs merge). SAC is bound by gradient updates:
# with 8 environments, train_freq 8 and gradient_steps 2 (a quarter of an update per environment step) it
# ran at about 2,000 env-steps/s on this 2-core machine; its budget is max_minutes of wall time.
default:
  n_envs: 8
  timesteps: 1500000
  max_minutes: 12
  eval_freq: 25000
  eval_episodes: 32
  checkpoint_freq: 50000
  normalize: {norm_obs: true, norm_reward: false, gamma: 0.99}
  policy: MlpPolicy
  policy_kwargs: {net_arch: [128, 128]}
  learning_rate: 3.0e-4
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 2
  gamma: 0.99
  tau: 0.005
  env_kwargs: {}
ArticBrakeBend-v0:
  # see ArticReverse-v0: a step's reward is small beside SAC's initial entropy bonus
  normalize: {norm_reward: true}
  ent_coef: auto_0.1
  # 12 min without demonstrations levelled off at 55-70 % (evaluations from 0.4M steps on): the replay
  # buffer starts with 200k steps of EBS (agents/train.py add_demonstrations), the budget is 28 min
  demonstrations: {controller: ebs, steps: 200000}
  timesteps: 4000000
  max_minutes: 28
ArticTrailerSteer-v0:
  # 12 min without demonstrations: 0.345 m mean maximum off-tracking against the law's 0.030 m
  demonstrations: {controller: path-following, steps: 100000}
  timesteps: 3000000
  max_minutes: 20
ArticSplitBrake-v0:
  # 12 min without demonstrations levelled off near 60 %; EBS (48.7 %) is the best classical demonstrator
  demonstrations: {controller: ebs, steps: 100000}
  timesteps: 4000000
  max_minutes: 28
ArticLaneChange-v0: {}
ArticReverse-v0:
  gamma: 0.995
  # with the defaults (raw rewards, entropy coefficient from 1) SAC never docked in 1.5M steps: a step's
  # progress reward (about 0.08) is small beside the entropy bonus, and episodes ran to the time-out.
  # Normalised rewards and an entropy coefficient from 0.1 (still tuned automatically):
  normalize: {gamma: 0.995, norm_reward: true}
  ent_coef: auto_0.1
  # ... and still never docked in 1.1M steps (12 min): the replay buffer starts with 200k steps of the
  # reversing LQR (91 % docked), the budget is 28 min
  demonstrations: {controller: lqr, steps: 200000}
  timesteps: 4000000
  max_minutes: 28
