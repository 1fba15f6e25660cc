# ArticLaneChange-v0: the PBS / SAE J2179 / ISO 14791 single lane change (steer-axle lateral acceleration one
# 0.4 Hz sine period of about 0.15 g at 80-88 km/h, driven closed-loop); trailer steering against rearward
# amplification and high-speed transient off-tracking.
description: trailer steering in the PBS high-speed single lane change
params:
  vehicle: a-triple
  dt: 0.05
  substeps: 10
  max_episode_steps: 300        # 15 s; the route takes about 10 s
  speed_kmh: [80.0, 88.0]
  manoeuvre_frequency_hz: 0.4   # PBS / ISO 14791: one sine period of steer-axle lateral acceleration
  path_peak_g: [0.17, 0.19]   # peak lateral acceleration of the path; the driver rounds it to 0.14-0.16 g at the steer axle
  mu: [0.5, 0.95]               # wet to dry asphalt
  laden_probability: 0.6        # else part-laden
  part_load_fraction: [0.4, 1.0]    # fraction of each semitrailer's payload when part-laden
  # tare of a semitrailer for vehicle files without `unladen` data (a-triple): 13.7 m tri-axle curtain-sider
  # or tipper about 8 t with its 3 t of axles, empty CG 1.3 m; inertias scale with mass
  unladen_semitrailer: {mass_kg: 8000.0, cg_height_m: 1.3}
  tractor_cornering_scale: [0.8, 1.15]   # factor on the tractor tyres' normalised cornering coefficient
  trailer_cornering_scale: [0.75, 1.15]  # factor on the trailer and dolly tyres' (wear, inflation, make)
  approach_m: 40.0
  exit_m: 150.0
  jackknife_deg: 30.0
  ra_limit_per_srt: 5.7         # PBS: RA <= 5.7 x SRT (g) of the rearmost roll-coupled unit
  hsto_limit_m: 0.6             # PBS level 1 high-speed transient off-tracking
  reward_offtracking: 1.0       # times the sum of squared off-tracking (m^2) per step
  reward_amplification: 50.0    # times the squared excess (in g) of the rear unit's |a_y| over the steer axle's peak so far
  reward_effort: 0.01
  reward_failure: -10.0
  driver_preview_m: 5.0
  driver_lateral_gain: 1.5
  driver_heading_gain: 1.5
  speed_gain_per_s: 3.0
