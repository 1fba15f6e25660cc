name: brake-bend
description: >
  Seed 000 section VI: braking on a bend. The combination takes a 100 m radius bend at 15 m/s and
  the driver brakes hard in the bend, on all axles or on the tractor only. Tractor-only braking locks
  the tractor's wheels and the trailer pushes the tractor round until the two form a large angle
  (the seed: 90 degrees).
source: seed 000 (Bouzar Essaidi et al. 2015) section VI, figures 13-14
params:
  vehicle: car-trailer
  mu: 0.7
  radius_m: 100.0
  approach_m: 20.0
  speed_kmh: 54.0
  brake_start_m: 80.0   # 60 m into the bend
  brake_level: 1.0
  brake_ramp_s: 0.2
  brake_on: all
  duration_s: 10.0
route:
  - straight: {length_m: $approach_m}
  - arc: {radius_m: $radius_m, angle_deg: 180}
