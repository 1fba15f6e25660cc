# ArticBrakeBend-v0: hard braking in a bend (seed 000 section VI; Swedish PBS braking stability in a
# turn). Ranges [low, high] are sampled uniformly per episode. gymnasium.make(..., key=value) overrides.
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax).
description: jack-knife avoidance while braking hard in a bend
params:
  vehicle: tractor-semitrailer
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 400, range: [1, 100000], doc: truncation (20 s at the default dt)}
  radius_m: {default: [150.0, 400.0], range: [30.0, 2000.0], unit: m, doc: "bend radius (left or right with equal probability)"}
  speed_kmh: {default: [60.0, 90.0], range: [10.0, 120.0], unit: km/h,
              doc: "entry speed, capped so that v^2 / R <= f mu g, f drawn from entry_lateral_mu_fraction"}
  entry_lateral_mu_fraction: {default: [0.5, 0.8], range: [0.05, 1.0], doc: share of the friction used laterally at entry}
  mu: {default: [0.2, 0.9], range: [0.05, 1.2], doc: road friction (not observed)}
  # braking as fleets brake: capacity per axle fixed by the vehicle data (sized for the laden vehicle),
  # not by the load, scaled per episode by these factors (uniform in [low, high]); defects are far more
  # frequent here than on the road (the task samples the vehicles that get into trouble)
  load_fractions: {default: [0.0, 0.5, 1.0], range: [0.0, 1.0],
                   doc: "payload fraction of the trailers (empty, part-laden, laden), drawn with load_probabilities"}
  load_probabilities: {default: [0.4, 0.2, 0.4], range: [0.0, 1.0], doc: "one per load fraction, summing to 1"}
  steer_brake_factor: {default: [0.0, 0.7], range: [0.0, 2.0], doc: "steer-axle brakes: limited (limiting valves) or disconnected"}
  drive_brake_factor: {default: [0.9, 1.4], range: [0.0, 2.0], doc: "drive-axle bias: tractor brakes set up above their share"}
  trailer_brake_factor: {default: [0.7, 1.2], range: [0.0, 2.0], doc: each trailing unit's brakes when they work normally}
  trailer_brake_weak_probability: {default: 0.2, range: [0.0, 1.0], doc: "per trailing unit: weak (out-of-adjustment, glazed) brakes"}
  trailer_brake_weak_factor: {default: [0.1, 0.5], range: [0.0, 2.0], doc: weak brakes at this fraction of their capacity}
  trailer_brake_failure_probability: {default: 0.1, range: [0.0, 1.0], doc: "per trailing unit: no brakes at all (disconnected line)"}
  tractor_abs_probability: {default: 0.3, range: [0.0, 1.0], doc: "the tractor's ABS works (otherwise none or failed)"}
  trailer_abs_probability: {default: 0.3, range: [0.0, 1.0], doc: "per trailing unit: its ABS works"}
  abs_slip_target: {default: -0.15, range: [-0.9, -0.01], doc: a working ABS releases an axle whose most-slipping wheel passes this}
  abs_gain: {default: 2.0, range: [0.01, 50.0], doc: per step and unit of slip error (brake multiplier 0..1)}
  approach_m: {default: 40.0, range: [5.0, 150.0], unit: m, doc: straight before the bend}
  brake_after_entry_m: {default: [10.0, 50.0], range: [0.0, 300.0], unit: m, doc: the driver brakes this far into the bend}
  brake_ramp_s: {default: 0.3, range: [0.01, 2.0], unit: s, doc: "pedal straight to the brakes: full capacity after this ramp"}
  lane_half_width_m: {default: 1.75, range: [0.5, 5.0], unit: m,
                      doc: normalises the lateral-error observation and the lane reward (not a failure)}
  max_lateral_deviation_m: {default: 4.0, range: [0.5, 20.0], unit: m,
                            doc: "Swedish PBS braking in a turn: any unit's CG or rear end further from the lane centre has left the road"}
  jackknife_deg: {default: 15.0, range: [2.0, 85.0], unit: deg,
                  doc: "|articulation| beyond this: jack-knife or trailer swing (whichever unit yawed away)"}
  locked_slip: {default: -0.5, range: [-0.95, -0.05], doc: an axle group whose mean wheel slip is below this is locked (sliding)}
  steer_correction_max_deg: {default: 4.0, range: [0.0, 30.0], unit: deg, doc: "action 0 scaled to this correction of the driver's steer angle"}
  soft_articulation_deg: {default: 8.0, range: [0.5, 60.0], unit: deg, doc: articulation penalised beyond this}
  success_speed_kmh: {default: 5.0, range: [0.5, 50.0], unit: km/h, doc: "slowed below this inside the lane with no failure: success"}
  reward_speed: {default: 0.2, range: [0.0, 1000.0], doc: per m/s of speed shed in a step}
  reward_lane: {default: 0.05, range: [0.0, 1000.0], doc: times (lane error / half width)^2 per step}
  reward_time: {default: 0.02, range: [0.0, 1000.0], doc: per step while braking (shorter stops are better)}
  reward_articulation: {default: 0.2, range: [0.0, 1000.0], doc: "times ((|articulation| - soft) / soft)^2 per step beyond the soft limit"}
  reward_success: {default: 10.0, range: [0.0, 10000.0]}
  reward_failure: {default: -10.0, range: [-10000.0, 0.0]}
  reward_steer: {default: 0.0, range: [0.0, 1000.0], doc: "times (steer correction / its maximum)^2 per step: the steering effort"}
  driver_preview_m: {default: 8.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 1.0, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.0, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
  - check: approach_m + 420 <= 600
    doc: "the longest route (the arc is at most 420 m) fits the route buffer (1600 samples of 0.5 m, less 180 m of lead and tail)"
  - check: len(load_fractions) == len(load_probabilities) and abs(sum(load_probabilities) - 1) <= 1e-6
    doc: one probability per load fraction, summing to 1
  - check: trailer_brake_weak_probability + trailer_brake_failure_probability <= 1
    doc: a trailing unit's brakes are normal, weak or failed
