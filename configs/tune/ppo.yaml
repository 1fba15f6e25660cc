# Search space of `artic tune ENV --algo ppo`: the shape of configs/agents/ppo.yaml (a `default:` section,
# env sections override it key by key), each value a sampler: {uniform: [low, high]}, {loguniform: [low, high]},
# {randint: [low, high]} (high excluded), {choice: [a, b, ...]} or {grid: [a, b, ...]} (every value, times
# --samples). Names are those of configs/agents/ppo.yaml; the keys not listed keep that file's values.
default:
  learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
  gae_lambda: {uniform: [0.9, 0.98]}
  clip_range: {choice: [0.1, 0.2, 0.3]}
  n_epochs: {choice: [3, 5, 10]}
  ent_coef: {choice: [0.0, 0.001, 0.01]}
ArticReverse-v0:
  # docking is a long horizon: sweep the discount around the file's 0.995
  gamma: {choice: [0.99, 0.995, 0.998]}
