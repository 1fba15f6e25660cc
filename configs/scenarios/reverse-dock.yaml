name: reverse-dock
description: >
  Reversing to a loading dock (issue 14): the rearmost unit's rear end starts length_m out from the
  dock, start_offset_m to the left of the dock's centreline and the rearmost unit heading start_angle_deg off
  it (the offset and angle to the dock), and backs to the dock steered by the LQR reversing law (artic_env/control/reverse.py; set
  reverse_steering=driver to see the plain driver jack-knife or miss). The run stops at the dock; the summary
  gives the rear end's final lateral and heading error (ArticReverse-v0 counts 0.3 m and 3 deg as docked).
source: issue 14; kinematic reversing model of REFERENCES.md "Kinematics"
params:
  vehicle: tractor-semitrailer
  model: yaw-roll
  mu: 0.8
  speed_kmh: -5.4
  length_m: 20.0                 # distance of the rear end's start from the dock
  start_offset_m: 1.0            # offset to the dock: the rear end starts this far left of the dock's centreline
  start_angle_deg: 4.0           # angle to the dock: the rearmost unit's start heading off the centreline
  initial_articulation_deg: 0.0
  reverse_steering: lqr
  stop_at_dock: true
  jackknife_deg: 45.0
  duration_s: 40.0
route:
  - straight: {length_m: $length_m}
