# Search space of `artic tune ENV --algo sac` (agents/search.py): the shape of ppo.yaml beside it. A SAC step's
# cost is mostly gradient updates (configs/agents/sac.yaml: 8 envs, train_freq 8): gradient_steps sets the updates
# made every 8 vector steps (64 transitions): 1/64 to 1/16 of an update per transition, and so the steps a
# trial's wall time buys.
default:
  objective: {metric: success_rate, direction: maximize, episodes: 100}
  learning_rate: {low: 1.0e-4, high: 1.0e-3, log: true}
  batch_size: {choices: [128, 256, 512]}
  gradient_steps: {choices: [1, 2, 4]}
  learning_starts: {choices: [1000, 5000, 20000]}
  tau: {low: 0.002, high: 0.02, log: true}
  gamma: {choices: [0.98, 0.99, 0.995]}
  ent_coef: {choices: [auto, auto_0.1, auto_0.01]}
  net_arch: {choices: {small: [64, 64], medium: [128, 128], large: [256, 256]}}
ArticTrailerSteer-v0:
  # as for PPO: the off-tracking, a failed episode counted as 2 m
  objective: {metric: max_offtracking_m, direction: minimize, failure_value: 2.0}
ArticReverse-v0:
  gamma: {choices: [0.99, 0.995, 0.998]}
ArticLaneChange-v0:
  # the shipped SAC succeeds in 100 % (as PPO): score the rearward amplification, as the PPO search does
  objective: {metric: rearward_amplification, direction: minimize, failure_value: 2.5}
