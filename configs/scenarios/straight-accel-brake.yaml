name: straight-accel-brake
description: >
  Seed 000 scenario 1: on a straight, accelerate for 4 s, cruise for 4 s, brake for 4 s (braking on
  the front and rear wheels of the tractor).
source: seed 000 (Bouzar Essaidi et al. 2015) section IV, figures 2-5
params:
  vehicle: car-trailer
  mu: 0.7
  initial_speed_kmh: 0.0
  speed_kmh: null
  throttle_until_s: 4.0
  throttle: 1.0
  brake_start_s: 8.0
  brake_level: 0.6
  brake_on: tractor
  length_m: 300.0
  duration_s: 12.0
route:
  - straight: {length_m: $length_m}
