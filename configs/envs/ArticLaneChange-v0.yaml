# ArticLaneChange-v0: the PBS / SAE J2179 / ISO 14791 single lane change (steer-axle lateral acceleration one
# 0.4 Hz sine period of about 0.15 g at 80-88 km/h, driven closed-loop); trailer steering against rearward
# amplification and high-speed transient off-tracking.
# Each argument: its default and its domain (artic_env/envs/base.py explains the syntax).
description: trailer steering in the PBS high-speed single lane change
params:
  vehicle: a-triple
  dt: {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
  substeps: {default: 10, range: [1, 100], doc: integration steps per step (see constraints)}
  max_episode_steps: {default: 300, range: [1, 100000], doc: "truncation (15 s at the default dt; the route takes about 10 s)"}
  speed_kmh: {default: [80.0, 88.0], range: [30.0, 120.0], unit: km/h}
  manoeuvre_frequency_hz: {default: 0.4, range: [0.1, 1.5], unit: Hz,
                           doc: "PBS / ISO 14791: one sine period of steer-axle lateral acceleration"}
  path_peak_g: {default: [0.17, 0.19], range: [0.02, 0.6], unit: g,
                doc: "peak lateral acceleration of the path; the driver rounds it to 0.14-0.16 g at the steer axle"}
  mu: {default: [0.5, 0.95], range: [0.05, 1.2], doc: wet to dry asphalt}
  laden_probability: {default: 0.6, range: [0.0, 1.0], doc: else part-laden}
  part_load_fraction: {default: [0.4, 1.0], range: [0.0, 1.0], doc: "fraction of each semitrailer's payload when part-laden"}
  # tare of a semitrailer for vehicle files without `unladen` data (a-triple): 13.7 m tri-axle curtain-sider
  # or tipper about 8 t with its 3 t of axles, empty CG 1.3 m; inertias scale with mass
  unladen_semitrailer_mass_kg: {default: 8000.0, range: [3000.0, 20000.0], unit: kg}
  unladen_semitrailer_cg_height_m: {default: 1.3, range: [0.6, 2.5], unit: m}
  tractor_cornering_scale: {default: [0.8, 1.15], range: [0.3, 2.0], doc: "factor on the tractor tyres' normalised cornering coefficient"}
  trailer_cornering_scale: {default: [0.75, 1.15], range: [0.3, 2.0], doc: "factor on the trailer and dolly tyres' (wear, inflation, make)"}
  approach_m: {default: 40.0, range: [5.0, 150.0], unit: m}
  exit_m: {default: 150.0, range: [20.0, 400.0], unit: m}
  jackknife_deg: {default: 30.0, range: [5.0, 85.0], unit: deg}
  ra_limit_per_srt: {default: 5.7, range: [0.5, 20.0], doc: "PBS: RA <= 5.7 x SRT (g) of the rearmost roll-coupled unit"}
  hsto_limit_m: {default: 0.6, range: [0.05, 5.0], unit: m, doc: PBS level 1 high-speed transient off-tracking}
  reward_offtracking: {default: 1.0, range: [0.0, 1000.0], doc: times the sum of squared off-tracking (m^2) per step}
  reward_amplification: {default: 50.0, range: [0.0, 10000.0],
                         doc: "times the squared excess (in g) of the rear unit's |a_y| over the steer axle's peak so far"}
  reward_effort: {default: 0.01, range: [0.0, 1000.0]}
  reward_failure: {default: -300.0, range: [-10000.0, 0.0],
                   doc: "worse than any completed episode at the default severity (unsteered: -25 to -209), so ending early never pays"}
  driver_preview_m: {default: 5.0, range: [0.0, 30.0], unit: m}
  driver_lateral_gain: {default: 1.5, range: [0.0, 5.0]}
  driver_heading_gain: {default: 1.5, range: [0.0, 5.0]}
  speed_gain_per_s: {default: 3.0, range: [0.1, 20.0], unit: 1/s}
constraints:
  - check: dt / substeps <= 0.01
    doc: the integration step of the dynamics, s
  - check: approach_m + exit_m + 4 * max(61, speed_kmh[1] / 3.6 / manoeuvre_frequency_hz) <= 710
    doc: "the longest route fits the route buffer (1800 samples of 0.5 m less 180 m of lead and tail; the lane change, of length u / f (61 m in the route built before the first reset), is sampled 4 times as densely)"
