# PROPOSED domains for today's keys of configs/envs/ArticBrakeBend-v0.yaml (issue 10.4), not loaded by the code:
# merge the domain of each key into the rewritten file, then delete this directory. Validated by
# tests/test_env_args.py's random search (80 configs x 150 steps and 30 x 1200 steps, 6 envs each: no failure).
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
  speed_kmh: {default: [50.0, 85.0], range: [10.0, 120.0], unit: km/h,
              doc: "entry speed, capped so that v^2 / R <= entry_lateral_mu_fraction * mu g"}
  entry_lateral_mu_fraction: {default: 0.5, range: [0.05, 1.0]}
  mu: {default: [0.2, 0.9], range: [0.05, 1.2], doc: road friction (not observed)}
  laden_probability: {default: 0.5, range: [0.0, 1.0], doc: otherwise the trailers are empty}
  trailer_brake_failure_probability: {default: 0.15, range: [0.0, 1.0]}
  approach_m: {default: 40.0, range: [5.0, 150.0], unit: m, doc: straight before the bend}
  brake_after_entry_m: {default: [10.0, 50.0], range: [0.0, 300.0], unit: m, doc: the driver brakes this far into the bend}
  brake_ramp_s: {default: 0.3, range: [0.01, 2.0], unit: s, doc: "pedal straight to the brakes: full capacity after this ramp"}
  lane_half_width_m: {default: 1.75, range: [0.5, 5.0], unit: m,
                      doc: "a unit's CG or rear end further than this from the lane centre: left the lane"}
  jackknife_deg: {default: 30.0, range: [5.0, 120.0], unit: deg, doc: "|articulation| beyond this: jack-knife"}
  steer_correction_max_deg: {default: 4.0, range: [0.0, 30.0], unit: deg, doc: action 0 scaled to this}
  soft_articulation_deg: {default: 8.0, range: [0.5, 60.0], unit: deg, doc: articulation penalised beyond this}
  success_speed_kmh: {default: 5.0, range: [0.5, 50.0], unit: km/h}
  reward_speed: {default: 0.2, range: [0.0, 1000.0], doc: per m/s of speed shed in a step}
  reward_lane: {default: 0.05, range: [0.0, 1000.0], doc: times (lane error / half width)^2 per step}
  reward_articulation: {default: 0.2, range: [0.0, 1000.0], doc: "times ((|articulation| - soft) / soft)^2 per step"}
  reward_success: {default: 10.0, range: [0.0, 10000.0]}
  reward_failure: {default: -10.0, range: [-10000.0, 0.0]}
  driver_preview_m: {default: 8.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 1.0, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.0, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
  - check: approach_m + 420 <= 600
    doc: "the longest route (the arc is at most 420 m) fits the route buffer (1600 samples of 0.5 m, less 180 m of lead and tail)"
