# ArticBrakeBend-v0: hard braking in a bend (seed 000 section VI; Swedish PBS braking stability in a
# turn). Ranges [low, high] are sampled uniformly per episode. gymnasium.make(..., key=value) overrides.
description: jack-knife avoidance while braking hard in a bend
params:
  vehicle: tractor-semitrailer
  dt: 0.05                      # s per step
  substeps: 10
  max_episode_steps: 400        # 20 s
  radius_m: [150.0, 400.0]      # bend radius (left or right with equal probability)
  speed_kmh: [60.0, 90.0]       # entry speed, capped so that v^2 / R <= f mu g, f drawn from ...
  entry_lateral_mu_fraction: [0.5, 0.8]  # ... this range
  mu: [0.2, 0.9]                # road friction (not observed)
  # braking as fleets brake: capacity per axle fixed by the vehicle data (sized for the laden vehicle),
  # not by the load, scaled per episode by these factors (uniform in [low, high]); defects are far more
  # frequent here than on the road (the task samples the vehicles that get into trouble)
  load_fractions: [0.0, 0.5, 1.0]          # payload fraction of the trailers (empty, part-laden, laden) ...
  load_probabilities: [0.4, 0.2, 0.4]      # ... drawn with these probabilities
  steer_brake_factor: [0.0, 0.7]           # steer-axle brakes: limited (limiting valves) or disconnected
  drive_brake_factor: [0.9, 1.4]           # drive-axle bias: tractor brakes set up above their share
  trailer_brake_factor: [0.7, 1.2]         # each trailing unit's brakes when they work normally
  trailer_brake_weak_probability: 0.2      # per trailing unit: weak (out-of-adjustment, glazed) brakes ...
  trailer_brake_weak_factor: [0.1, 0.5]    # ... at this fraction of their capacity
  trailer_brake_failure_probability: 0.1   # per trailing unit: no brakes at all (disconnected line)
  tractor_abs_probability: 0.3             # the tractor's ABS works (otherwise none or failed)
  trailer_abs_probability: 0.3             # per trailing unit: its ABS works
  abs_slip_target: -0.15                   # a working ABS releases an axle whose most-slipping wheel passes this
  abs_gain: 2.0                            # per step and unit of slip error (brake multiplier 0..1)
  approach_m: 40.0              # straight before the bend
  brake_after_entry_m: [10.0, 50.0]   # the driver brakes this far into the bend
  brake_ramp_s: 0.3             # pedal straight to the brakes: full brake capacity after this ramp
  lane_half_width_m: 1.75       # normalises the lateral-error observation and the lane reward (not a failure)
  max_lateral_deviation_m: 4.0  # Swedish PBS braking in a turn: any unit's CG or rear end further from the lane
                                # centre than this has left the road
  jackknife_deg: 15.0           # |articulation| beyond this: jack-knife or trailer swing (whichever unit yawed away)
  locked_slip: -0.5             # an axle group whose mean wheel slip is below this is locked (sliding)
  steer_correction_max_deg: 4.0 # action 0 scaled to this correction of the driver's steer angle
  soft_articulation_deg: 8.0    # articulation penalised beyond this
  success_speed_kmh: 5.0        # slowed below this inside the lane with no failure: success
  reward_speed: 0.2             # per m/s of speed shed in a step
  reward_lane: 0.05             # times (lane error / half width)^2 per step
  reward_time: 0.02             # per step while braking (shorter stops are better)
  reward_articulation: 0.2      # times ((|articulation| - soft) / soft)^2 per step beyond the soft limit
  reward_success: 10.0
  reward_failure: -10.0
  driver_preview_m: 8.0
  driver_lateral_gain: 1.0
  driver_heading_gain: 1.0
  speed_gain_per_s: 3.0
