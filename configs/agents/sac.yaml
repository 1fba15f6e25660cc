# SAC hyperparameters: `default:` holds what every environment shares; a section named by an env id
# overrides it key by key (env_kwargs, normalize and policy_kwargs merge). A step's cost is mostly gradient
# updates: with 8 environments, train_freq 8 and gradient_steps 2 (train_freq counts vector steps: one update per
# 32 transitions) it ran at about 1,200-1,900 env-steps/s on this 2-core machine; its budget is max_minutes of
# wall time (more updates per step buy fewer steps and, on ArticBrakeBend-v0, no higher score: docs/training.md).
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
  # SB3's default, written out so that a search's first trial (the file's values) uses it too
  ent_coef: auto
  env_kwargs: {}
ArticBrakeBend-v0:
  # see ArticReverse-v0: a step's reward is small beside SAC's initial entropy bonus
  normalize: {norm_reward: true}
  ent_coef: auto_0.1
  # tried (docs/training.md): the replay buffer started with 200k steps of EBS (`demonstrations: {controller:
  # ebs, steps: 200000}`) and 28 minutes: periodic evaluations 50-70 % up to 1.8M steps, no better than
  # without; not used for the shipped model. Also tried (300 validation episodes, the shipped 60.0 %):
  # target_entropy -12 (half the exploration noise; 1.5M steps in 10.5 minutes) 60.3 %; env_kwargs
  # {reward_steer: 0.05} (PPO's steering charge; 12 minutes) 50.7 %; 28 minutes with gradient_steps 32
  # (360k steps) 53.3 % and 64 (one update per transition, 183k steps) 52.7 %
ArticTrailerSteer-v0: {}
  # 12 min: 0.345 m mean maximum off-tracking against the law's 0.030 m. Tried (docs/training.md): 100k steps
  # of the path-following law as demonstrations and 20 minutes (1.3M steps): 0.660 m and 68 % on the 300
  # reported episodes, worse; not used for the shipped model
ArticSplitBrake-v0: {}
  # 12 min reached 64.7 %, its curve still rising; demonstrations (EBS, 48.7 %) not tried after they gave nothing on
  # ArticBrakeBend-v0; target_entropy -33 (less exploration noise, 12 minutes): 65.3 % on 300 validation
  # episodes against the shipped 66.7 %
ArticLaneChange-v0: {}
ArticReverse-v0:
  gamma: 0.995
  # with the defaults (raw rewards, entropy coefficient from 1) SAC never docked in 1.5M steps: a step's
  # progress reward (about 0.08) is small beside the entropy bonus, and episodes ran to the time-out.
  # Normalised rewards and an entropy coefficient from 0.1 (still tuned automatically):
  normalize: {gamma: 0.995, norm_reward: true}
  ent_coef: auto_0.1
  # ... and still never docked in 1.1M steps (12 min). Tried (docs/training.md): the replay buffer started
  # with 200k steps of the reversing LQR (`demonstrations: {controller: lqr, steps: 200000}`, 92 % docked) and
  # 28 minutes, twice: one run reached 44 % on one periodic evaluation near 1.2M steps, the other (1.1M steps
  # on a loaded machine) docked in 9 % at best; not used for the shipped model
