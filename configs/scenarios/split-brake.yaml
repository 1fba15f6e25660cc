name: split-brake
description: >
  Seed 000 section V: unbalanced braking on a straight at 90 km/h; the front right wheel of the
  tractor brakes 20 % less than the front left. With the trailer's brakes working the trailer
  drifts; without them the seed reports a skid and a lateral deviation of up to 10 m over 100 m.
  The driver holds the steering wheel straight once braking starts.
source: seed 000 (Bouzar Essaidi et al. 2015) section V, figures 11-12
params:
  vehicle: car-trailer
  mu: 0.7
  speed_kmh: 90.0
  length_m: 400.0
  brake_start_s: 1.0
  brake_level: 0.7
  brake_ramp_s: 0.2
  brake_factors: {unit0_axle0R: 0.8}
  trailer_brakes: true
  hold_steer_when_braking: true
  duration_s: 8.0
route:
  - straight: {length_m: $length_m}
