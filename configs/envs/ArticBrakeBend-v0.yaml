# ArticBrakeBend-v0: hard braking in a bend (seed 000 section VI; Swedish PBS braking stability in a
# turn). Ranges [low, high] are sampled uniformly per episode. gymnasium.make(..., key=value) overrides.
description: jack-knife avoidance while braking hard in a bend
params:
  vehicle: tractor-semitrailer
  dt: 0.05                      # s per step
  substeps: 10
  max_episode_steps: 400        # 20 s
  radius_m: [150.0, 400.0]      # bend radius (left or right with equal probability)
  speed_kmh: [50.0, 85.0]       # entry speed, capped so that v^2 / R <= entry_lateral_mu_fraction * mu g
  entry_lateral_mu_fraction: 0.5
  mu: [0.2, 0.9]                # road friction (not observed)
  laden_probability: 0.5        # otherwise the trailers are empty (vehicles with unladen data)
  trailer_brake_failure_probability: 0.15
  approach_m: 40.0              # straight before the bend
  brake_after_entry_m: [10.0, 50.0]   # the driver brakes this far into the bend
  brake_ramp_s: 0.3             # pedal straight to the brakes: full brake capacity after this ramp
  lane_half_width_m: 1.75       # a unit's CG or rear end further than this from the lane centre: left the lane
  jackknife_deg: 30.0           # |articulation| beyond this: jack-knife
  steer_correction_max_deg: 4.0 # action 0 scaled to this correction of the driver's steer angle
  soft_articulation_deg: 8.0    # articulation penalised beyond this
  success_speed_kmh: 5.0        # slowed below this inside the lane with no failure: success
  reward_speed: 0.2             # per m/s of speed shed in a step
  reward_lane: 0.05             # times (lane error / half width)^2 per step
  reward_articulation: 0.2      # times ((|articulation| - soft) / soft)^2 per step beyond the soft limit
  reward_success: 10.0
  reward_failure: -10.0
  driver_preview_m: 8.0
  driver_lateral_gain: 1.0
  driver_heading_gain: 1.0
  speed_gain_per_s: 3.0
