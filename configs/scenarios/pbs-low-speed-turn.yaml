name: pbs-low-speed-turn
description: >
  PBS low-speed swept path: straight approach, 90-degree arc, straight exit at 5 km/h. PBS puts the
  outer front steered wheel on a 12.5 m radius; the driver follows the front axle centre, so the
  route radius is 12.5 m minus half the steer-axle track (2.05 m for tractor-semitrailer).
source: NZTA "Method for estimating a vehicle's low speed turning"; FHWA 41 ft turn (docs/references.md)
params:
  radius_m: 11.475      # front axle centre; outer front wheel on 12.5 m
  approach_m: 40.0
  exit_m: 40.0
  speed_kmh: 5.0
  duration_s: 75.0
route:
  - straight: {length_m: $approach_m}
  - arc: {radius_m: $radius_m, angle_deg: 90}
  - straight: {length_m: $exit_m}
