name: reverse-straight
description: >
  Reversing in a straight line with the steering held straight, from a small initial articulation (issue 14):
  the open-loop instability of reversing. Backwards the articulation grows towards a jack-knife at about the
  kinematic rate exp(|v| t / L2) (L2: kingpin to the trailer axles); with a positive speed_kmh the same start
  straightens out (forward the articulation decays at that rate). The vehicle starts at the end of the route
  and backs along it.
source: >
  Kinematic trailer yaw rate, REFERENCES.md "Kinematics" (c = 0: CommonRoad's kinematic single-track with
  trailer); checked in tests/test_reverse.py
params:
  vehicle: tractor-semitrailer
  model: yaw-roll
  mu: 0.8
  speed_kmh: -5.4                # 1.5 m/s backwards
  initial_articulation_deg: 2.0
  hold_steer_deg: 0.0            # steer held straight (null: the driver follows the route with the front axle)
  jackknife_deg: 60.0
  duration_s: 20.0
  length_m: 60.0
route:
  - straight: {length_m: $length_m}
