# ArticSplitBrake-v0: emergency braking on a straight with brake imbalance and/or split friction (seed 000 V).
description: straight-line emergency braking with unbalanced brakes or split friction
params:
  vehicle: tractor-semitrailer
  dt: 0.05
  substeps: 10
  max_episode_steps: 400
  speed_kmh: [60.0, 100.0]
  mu: [0.5, 0.9]                # friction of the high side (and of both sides without split)
  split_mu_probability: 0.5
  mu_low: [0.15, 0.4]           # friction of the low side when split
  imbalance: [0.0, 0.3]         # one random wheel of the tractor brakes this fraction less
  brake_at_m: [20.0, 40.0]
  brake_level: 1.0              # pedal: fraction of every brake's capacity
  brake_ramp_s: 0.3
  lane_half_width_m: 1.75
  jackknife_deg: 30.0
  steer_correction_max_deg: 4.0
  success_speed_kmh: 5.0
  reward_speed: 0.2
  reward_lane: 0.2
  reward_time: 0.02             # per step while braking (shorter stops are better)
  reward_success: 10.0
  reward_failure: -10.0
  driver_preview_m: 10.0
  driver_lateral_gain: 1.0
  driver_heading_gain: 1.0
  speed_gain_per_s: 3.0
