# ArticTrailerSteer-v0: low-speed path following with steered trailer axles (seed 001).
description: trailer steering for low-speed path following
params:
  vehicle: tractor-semitrailer
  dt: 0.05
  substeps: 10
  max_episode_steps: 1200       # 60 s
  routes: [roundabout, pbs-turn, s-bend, random]   # drawn with equal probability
  speed_kmh: [5.0, 15.0]
  mu: [0.1, 0.8]                # seed 001: 0.1 .. 0.8
  camber_deg: [-3.0, 3.0]       # positive falling to the right
  grade_deg: [-2.0, 2.0]        # steeper uphill grades at mu 0.1 exceed the drive axle's grip
  approach_m: 20.0
  roundabout_radius_m: [11.5, 20.0]   # front axle centre; 11.475 puts the outer front wheel on 12.5 m
  roundabout_sweep_deg: 450.0
  pbs_radius_m: 11.475
  sbend_radius_m: [15.0, 40.0]
  sbend_angle_deg: [40.0, 90.0]
  random_radius_m: [12.0, 60.0]
  random_angle_deg: [20.0, 120.0]
  random_segments: 4
  exit_m: 30.0
  jackknife_deg: 80.0
  success_offtracking_m: 0.5    # success: every trailer's |off-tracking| stayed below this
  reward_offtracking: 1.0       # per m of |off-tracking| per trailer per step
  reward_effort: 0.01           # times the mean squared action
  reward_failure: -10.0
  driver_preview_m: 0.0
  driver_lateral_gain: 1.0
  driver_heading_gain: 1.0
  speed_gain_per_s: 3.0
