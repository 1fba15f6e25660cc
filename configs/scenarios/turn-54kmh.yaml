name: turn-54kmh
description: "Seed 000 scenario 2: 2 s straight at 54 km/h, then a 100 m radius turn for 8 s."
source: seed 000 (Bouzar Essaidi et al. 2015) section IV, figures 6-10
params:
  vehicle: car-trailer
  mu: 0.7
  speed_kmh: 54.0
  approach_m: 30.0      # 2 s at 15 m/s
  radius_m: 100.0
  duration_s: 10.0
route:
  - straight: {length_m: $approach_m}
  - arc: {radius_m: $radius_m, angle_deg: 120}
