# ArticSplitBrake-v0: emergency braking on a straight with brake imbalance and/or split friction (seed 000 V).
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax). ``range``
# bounds every value the argument can take: for [low, high] ranges sampled per episode, both ends.
# gymnasium.make(..., key=value) overrides a default; a value outside its domain raises ValueError.
description: straight-line emergency braking with unbalanced brakes or split friction
params:
  vehicle: tractor-semitrailer  # keyword ``vehicle``
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 400, range: [1, 100000], doc: truncation (20 s at the default dt)}
  speed_kmh: {default: [60.0, 100.0], range: [10.0, 120.0], unit: km/h}
  mu: {default: [0.5, 0.9], range: [0.05, 1.2], doc: friction of the high side (and of both sides without split)}
  split_mu_probability: {default: 0.5, range: [0.0, 1.0]}
  mu_low: {default: [0.15, 0.4], range: [0.05, 1.2], doc: friction of the low side when split}
  imbalance: {default: [0.0, 0.3], range: [0.0, 1.0], doc: one random wheel of the tractor brakes this fraction less}
  brake_at_m: {default: [20.0, 40.0], range: [0.0, 200.0], unit: m, doc: the front axle's distance when braking starts}
  brake_level: {default: 1.0, range: [0.05, 1.0], doc: "pedal: fraction of every brake's capacity"}
  brake_ramp_s: {default: 0.3, range: [0.01, 2.0], unit: s, doc: pedal rise time to brake_level}
  lane_half_width_m: {default: 1.75, range: [0.5, 5.0], unit: m,
                      doc: "a unit's CG or rear end further than this from the lane centre: left the lane"}
  jackknife_deg: {default: 30.0, range: [5.0, 85.0], unit: deg, doc: "|articulation| beyond this: jack-knife"}
  steer_correction_max_deg: {default: 4.0, range: [0.0, 30.0], unit: deg, doc: action 0 scaled to this}
  success_speed_kmh: {default: 5.0, range: [0.5, 50.0], unit: km/h, doc: "stopped: below this inside the lane"}
  reward_speed: {default: 0.2, range: [0.0, 1000.0], doc: per m/s of speed shed in a step}
  reward_lane: {default: 0.2, range: [0.0, 1000.0], doc: times (lane error / half width)^2 per step}
  reward_time: {default: 0.02, range: [0.0, 1000.0], doc: per step while braking (shorter stops are better)}
  reward_success: {default: 10.0, range: [0.0, 10000.0]}
  reward_failure: {default: -10.0, range: [-10000.0, 0.0]}
  driver_preview_m: {default: 10.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 1.0, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.0, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
