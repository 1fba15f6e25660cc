name: roundabout-450
description: >
  Seed 001 validation manoeuvre: a 450-degree roundabout at 10 km/h on a flat, high-friction road,
  with unsteered or path-following trailer steering. The seed reports a steady path error of the
  trailer's rear end of 2.6 m unsteered and 0.13 m with path-following steering (CVDC test vehicle).
source: seed 001 (Miao and Zong 2017) section 8 and figure 5; UK standard roundabout radii from Odhams, Roebuck and Cebon (docs/references.md)
params:
  radius_m: 11.475      # front axle centre; the outer front wheel on the 12.5 m outer radius of a UK standard roundabout
  sweep_deg: 450.0
  approach_m: 30.0
  exit_m: 30.0
  speed_kmh: 10.0
  mu: 0.8
  duration_s: 60.0
  trailer_steering: unsteered
route:
  - straight: {length_m: $approach_m}
  - arc: {radius_m: $radius_m, angle_deg: $sweep_deg}
  - straight: {length_m: $exit_m}
