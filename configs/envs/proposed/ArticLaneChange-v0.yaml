# PROPOSED domains for today's keys of configs/envs/ArticLaneChange-v0.yaml (issue 10.4), not loaded by the code:
# merge the domain of each key into the rewritten file, then delete this directory. Validated by
# tests/test_env_args.py's random search (80 configs x 150 steps and 30 x 1200 steps, 6 envs each: no failure).
# ArticLaneChange-v0: ISO 14791 single lane change at about 80 km/h; trailer steering against
# rearward amplification and high-speed transient off-tracking.
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax).
description: trailer steering in a high-speed single lane change
params:
  vehicle: a-double
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 300, range: [1, 100000], doc: truncation (15 s at the default dt)}
  speed_kmh: {default: [75.0, 85.0], range: [30.0, 120.0], unit: km/h}
  mu: {default: [0.5, 0.9], range: [0.05, 1.2]}
  lane_offset_m: {default: [3.0, 3.7], range: [0.5, 8.0], unit: m, doc: lateral shift of the lane change}
  lateral_accel: {default: [1.5, 2.5], range: [0.2, 6.0], unit: m/s^2, doc: "peak of the path; sets the lane-change length"}
  approach_m: {default: 40.0, range: [5.0, 150.0], unit: m}
  exit_m: {default: 200.0, range: [20.0, 400.0], unit: m}
  jackknife_deg: {default: 30.0, range: [5.0, 120.0], unit: deg}
  reward_offtracking: {default: 1.0, range: [0.0, 1000.0], doc: times the sum of squared off-tracking (m^2) per step}
  reward_amplification: {default: 0.5, range: [0.0, 1000.0]}
  reward_effort: {default: 0.01, range: [0.0, 1000.0]}
  reward_failure: {default: -10.0, range: [-10000.0, 0.0]}
  driver_preview_m: {default: 15.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 0.5, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.0, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
  - check: approach_m + exit_m + 4 * pi * speed_kmh[1] / 3.6 * sqrt(lane_offset_m[1] / (2 * lateral_accel[0])) <= 710
    doc: "the longest route fits the route buffer (1800 samples of 0.5 m less 180 m of lead and tail; the lane change, of length pi u sqrt(offset / (2 a_y)), is sampled 4 times as densely)"
