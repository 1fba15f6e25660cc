# ArticLaneChange-v0: ISO 14791 single lane change at about 80 km/h; trailer steering against
# rearward amplification and high-speed transient off-tracking.
description: trailer steering in a high-speed single lane change
params:
  vehicle: a-double
  dt: 0.05
  substeps: 10
  max_episode_steps: 300        # 15 s
  speed_kmh: [75.0, 85.0]
  mu: [0.5, 0.9]
  lane_offset_m: [3.0, 3.7]
  lateral_accel: [1.5, 2.5]     # m/s^2 peak of the path; sets the lane-change length
  approach_m: 40.0
  exit_m: 200.0
  jackknife_deg: 30.0
  reward_offtracking: 1.0       # times the sum of squared off-tracking (m^2) per step
  reward_amplification: 0.5     # times the squared excess of the rearmost unit's |a_y| over the tractor's peak so far (per g^2)
  reward_effort: 0.01
  reward_failure: -10.0
  driver_preview_m: 15.0
  driver_lateral_gain: 0.5
  driver_heading_gain: 1.0
  speed_gain_per_s: 3.0
