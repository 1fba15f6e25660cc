# PPO hyperparameters (rl-baselines3-zoo style): `default:` holds what every environment shares; a section
# named by an env id overrides it key by key (env_kwargs, normalize and policy_kwargs merge). `artic train
# ENV --algo ppo` reads the default section updated by ENV's; --config points to another file of this shape.
# How each section was chosen: docs/training.md.
default:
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
  env_kwargs: {}
ArticBrakeBend-v0:
  # 10M steps (24.5 min on a loaded machine) reached 91.4 % success; the rest of the 30-minute budget goes to steps
  timesteps: 20000000
  max_minutes: 28
  # a charge for steering effort: without it the seed shipped then weaved (steer corrections of 0.9 of the
  # maximum on average, from side to side, articulation rate 6 times EBS's) and two of three seeds
  # jack-knifed more than EBS; with it and the env's failure penalty (-10) the seed shipped then ploughed
  # out on low friction, braking harder than EBS; a failure costs twice that here (validation
  # 95.3 / 95.3 / 97.7 % against 96.3 / 94.0 / 94.0 %; docs/training.md)
  env_kwargs: {reward_steer: 0.05, reward_failure: -20.0}
ArticTrailerSteer-v0:
  # periodic evaluation succeeds in 91-100 % from 0.5M steps on (seeds 0-2), but the off-tracking keeps falling:
  # seeds 0-2 at 5M steps 0.024/0.037/0.045 m, at 15M 0.020/0.028/0.035 m (the law 0.030 m; docs/training.md)
  timesteps: 15000000
  max_minutes: 28
  eval_episodes: 32
  # the observation carries the path-following law's command: explore near it rather than at std 1
  policy_kwargs: {log_std_init: -1.5}
ArticSplitBrake-v0:
  # evaluation success levels off by 3-4M steps (seed 0)
  timesteps: 6000000
ArticLaneChange-v0:
  # periodic evaluation succeeds in every episode from 0.25M steps on (seed 0)
  timesteps: 3000000
  # at 88 km/h random trailer steering of std 1 (the default) folds the A-triple at once: explore from near unsteered
  policy_kwargs: {log_std_init: -1.5}
ArticReverse-v0:
  # evaluation success levels off by 4-6M steps (seed 0)
  timesteps: 6000000
  # docking takes 15-25 s (300-500 steps): a longer horizon than braking
  gamma: 0.995
  normalize: {gamma: 0.995}
