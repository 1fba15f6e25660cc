# ArticTrailerSteer-v0: low-speed path following with steered trailer axles (seed 001).
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax). ``range``
# bounds every value the argument can take: for [low, high] ranges sampled per episode, both ends.
# gymnasium.make(..., key=value) overrides a default; a value outside its domain raises ValueError.
description: trailer steering for low-speed path following
params:
  vehicle: tractor-semitrailer  # any vehicle with steerable trailer or dolly axles (keyword ``vehicle``)
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 1200, range: [1, 100000], doc: truncation (60 s at the default dt)}
  routes: {default: [roundabout, pbs-turn, s-bend, random], choices: [roundabout, pbs-turn, s-bend, random],
           doc: "route kinds, drawn with equal probability"}
  speed_kmh: {default: [5.0, 15.0], range: [2.0, 30.0], unit: km/h}
  mu: {default: [0.1, 0.8], range: [0.05, 1.2], doc: "road friction (seed 001: 0.1 .. 0.8)"}
  camber_deg: {default: [-3.0, 3.0], range: [-6.0, 6.0], unit: deg, doc: positive falling to the right}
  grade_deg: {default: [-2.0, 2.0], range: [-6.0, 6.0], unit: deg,
              doc: "steeper uphill grades at mu 0.1 exceed the drive axle's grip (the vehicle stalls)"}
  approach_m: {default: 20.0, range: [5.0, 100.0], unit: m, doc: straight before the manoeuvre}
  roundabout_radius_m: {default: [11.5, 20.0], range: [8.0, 50.0], unit: m,
                        doc: "front axle centre; 11.475 puts the outer front wheel on 12.5 m"}
  roundabout_sweep_deg: {default: 450.0, range: [30.0, 720.0], unit: deg}
  pbs_radius_m: {default: 11.475, range: [8.0, 50.0], unit: m, doc: PBS 90-degree turn}
  sbend_radius_m: {default: [15.0, 40.0], range: [8.0, 100.0], unit: m}
  sbend_angle_deg: {default: [40.0, 90.0], range: [5.0, 120.0], unit: deg}
  random_radius_m: {default: [12.0, 60.0], range: [8.0, 100.0], unit: m}
  random_angle_deg: {default: [20.0, 120.0], range: [5.0, 180.0], unit: deg, doc: "each arc's, in either direction"}
  random_segments: {default: 4, range: [1, 8], doc: arcs of the random route}
  exit_m: {default: 30.0, range: [5.0, 100.0], unit: m, doc: straight after the manoeuvre}
  jackknife_deg: {default: 80.0, range: [5.0, 85.0], unit: deg, doc: "|articulation| beyond this: jack-knife"}
  success_offtracking_m: {default: 0.5, range: [0.01, 10.0], unit: m,
                          doc: "success: every trailer's |off-tracking| stayed below this"}
  reward_offtracking: {default: 1.0, range: [0.0, 1000.0], doc: per m of |off-tracking| per trailer per step}
  reward_max_offtracking: {default: 20.0, range: [0.0, 1000.0],
                           doc: "per m the episode's largest |off-tracking| grows in a step (an episode's sum: this times its maximum)"}
  reward_effort: {default: 0.01, range: [0.0, 1000.0], doc: times the mean squared action}
  reward_failure: {default: -1000.0, range: [-10000.0, 0.0],
                   doc: "worse than a completed unsteered episode on average (-530), so folding early does not pay"}
  driver_preview_m: {default: 0.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 1.0, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.0, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
  - check: "approach_m + exit_m + max(roundabout_radius_m[1] * radians(roundabout_sweep_deg), pbs_radius_m * radians(90),
      2 * sbend_radius_m[1] * radians(sbend_angle_deg[1]), random_segments * random_radius_m[1] * radians(random_angle_deg[1]))
      <= 850"
    doc: "the longest route fits the route buffer (2000 samples of 0.5 m, less 140 m of lead and tail)"
