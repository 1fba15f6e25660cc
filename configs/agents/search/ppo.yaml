# Search space of `artic tune ENV --algo ppo` (agents/search.py; Optuna over stable-baselines3 runs). A
# `default:` section and optional env sections that update it parameter by parameter (`name: null` drops
# one). A parameter: {low: a, high: b} (float; log: true for a log scale, int: true for integers),
# {choices: [a, b, ...]} or named choices {choices: {name: value, ...}} (for lists such as net_arch). Names
# are SB3 PPO arguments, its policy's (net_arch, log_std_init: policy_kwargs), env keywords (env_kwargs),
# n_envs, or prefixed policy_kwargs.X / env_kwargs.X / normalize.X. Everything not listed keeps the value of
# configs/agents/ppo.yaml (or --config). `objective:` says what a trial is scored by, on validation episodes
# from seed 70000 (docs/training.md).
default:
  objective: {metric: success_rate, direction: maximize, episodes: 100}
  learning_rate: {low: 1.0e-4, high: 1.0e-3, log: true}
  n_steps: {choices: [64, 128, 256]}
  batch_size: {choices: [512, 1024, 2048]}
  n_epochs: {low: 3, high: 10, int: true}
  gae_lambda: {low: 0.9, high: 0.99}
  clip_range: {choices: [0.1, 0.2, 0.3]}
  ent_coef: {choices: [0.0, 0.0001, 0.001, 0.01]}
  net_arch: {choices: {small: [64, 64], medium: [128, 128], large: [256, 256]}}
ArticTrailerSteer-v0:
  # success (off-tracking below 0.5 m) is 93-100 % for every PPO seed: score the off-tracking itself; an
  # episode that fails (jack-knife) counts as 2 m, worse than the unsteered trailer's mean (1.52 m)
  objective: {metric: max_offtracking_m, direction: minimize, failure_value: 2.0}
  # the observation carries the path-following law's command: explore near it (the file has -1.5)
  log_std_init: {low: -2.5, high: -0.5}
ArticLaneChange-v0:
  # every PPO seed succeeds in 100 %: score the task's own measure, the rearward amplification (the
  # path-following law 1.09); a failed episode counts as 2.5, worse than the unsteered A-triple's mean (2.07)
  objective: {metric: rearward_amplification, direction: minimize, failure_value: 2.5}
  # at 88 km/h a standard deviation of 1 folds the A-triple at once (the file has -1.5)
  log_std_init: {low: -2.5, high: -0.5}
ArticReverse-v0:
  # docking takes 300-500 steps: the discount matters (the file has 0.995)
  gamma: {choices: [0.99, 0.995, 0.998]}
