name: circle
description: Steady circular driving; the vehicle settles onto the circle (ISO 14792 style when radius_m = 100).
source: docs/references.md (kinematic off-tracking formula; ISO 14792 steady-state circular test)
params:
  radius_m: 50.0        # radius of the front axle centre's path
  sweep_deg: 1080.0     # how far round the circle the route goes
  approach_m: 30.0
  speed_kmh: 10.0
  duration_s: 90.0
route:
  - straight: {length_m: $approach_m}
  - arc: {radius_m: $radius_m, angle_deg: $sweep_deg}
