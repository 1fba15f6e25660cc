# ArticReverse-v0: back the trailer's rear to a loading dock between two walls.
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax).
description: reversing a combination into a loading bay and docking the trailer's rear
params:
  vehicle: tractor-semitrailer
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 600, range: [1, 100000], doc: truncation (30 s at the default dt)}
  mu: {default: [0.5, 0.9], range: [0.05, 1.2], doc: road friction (not observed)}
  # start pose of the rearmost unit's rear centre in the dock frame (dock face x = 0, bay centreline y = 0)
  start_distance_m: {default: [16.0, 24.0], range: [2.0, 60.0], unit: m, doc: rear end's distance from the dock face}
  start_lateral_m: {default: [-2.0, 2.0], range: [-10.0, 10.0], unit: m, doc: rear end's offset from the bay centreline}
  start_heading_deg: {default: [-12.0, 12.0], range: [-60.0, 60.0], unit: deg, doc: "rearmost unit's heading off the centreline"}
  start_articulation_deg: {default: [-8.0, 8.0], range: [-40.0, 40.0], unit: deg, doc: "every coupling, independently"}
  # the bay
  bay_half_width_m: {default: 3.5, range: [1.5, 20.0], unit: m}
  wall_length_m: {default: 20.0, range: [0.0, 100.0], unit: m}
  # docking: ends when the rear centre comes within dock_reach_m of the dock face
  dock_reach_m: {default: 0.3, range: [0.01, 5.0], unit: m}
  dock_tolerance_m: {default: 0.3, range: [0.01, 5.0], unit: m, doc: lateral}
  dock_heading_tolerance_deg: {default: 3.0, range: [0.1, 45.0], unit: deg}
  success_speed_kmh: {default: 6.0, range: [0.5, 30.0], unit: km/h}
  jackknife_deg: {default: 45.0, range: [5.0, 85.0], unit: deg}
  # action scaling
  steer_max_deg: {default: 30.0, range: [1.0, 45.0], unit: deg, doc: action 0 scaled to this front steer angle}
  reverse_speed_kmh: {default: -5.4, range: [-20.0, -0.5], unit: km/h, doc: target speed at zero action}
  speed_span_kmh: {default: 7.2, range: [0.0, 30.0], unit: km/h, doc: "action 1 in [-1, 1] adds this times a"}
  # rewards
  reward_progress: {default: 1.0, range: [0.0, 1000.0], doc: per metre of approach to the dock point}
  reward_time: {default: 0.01, range: [0.0, 1000.0]}
  reward_success: {default: 10.0, range: [0.0, 10000.0]}
  reward_failure: {default: -10.0, range: [-10000.0, 0.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
