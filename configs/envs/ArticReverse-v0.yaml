# ArticReverse-v0: back the trailer's rear to a loading dock between two walls (issue 14).
description: reversing a combination into a loading bay and docking the trailer's rear
params:
  vehicle: tractor-semitrailer
  dt: 0.05
  substeps: 10
  max_episode_steps: 600         # 30 s
  mu: [0.5, 0.9]
  # start pose of the rearmost unit's rear centre in the dock frame (dock face x = 0, bay centreline y = 0)
  start_distance_m: [16.0, 24.0]
  start_lateral_m: [-1.0, 1.0]
  start_heading_deg: [-5.0, 5.0]   # rearmost unit's heading off the centreline
  start_articulation_deg: [-4.0, 4.0]  # every coupling, independently
  # the bay
  bay_half_width_m: 3.5
  wall_length_m: 20.0
  # docking: ends when the rear centre comes within dock_reach_m of the dock face
  dock_reach_m: 0.3
  dock_tolerance_m: 0.3            # lateral
  dock_heading_tolerance_deg: 3.0
  success_speed_kmh: 6.0
  jackknife_deg: 45.0
  # action scaling
  steer_max_deg: 30.0
  reverse_speed_kmh: -5.4          # target speed at zero action
  speed_span_kmh: 7.2              # action 1 in [-1, 1] adds this times a
  # rewards
  reward_progress: 1.0             # per metre of approach to the dock point
  reward_time: 0.01
  reward_success: 10.0
  reward_failure: -10.0
  speed_gain_per_s: 3.0
