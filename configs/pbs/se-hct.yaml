# The Swedish performance-based standards proposal for high-capacity transport (HCT), as far as the model can run
# it. Sources of the numbers:
#   [REF]   /work/shared/REFERENCES.md, "Swedish PBS proposal" (braking stability in a turn from 80 km/h entering a
#           curve of about 200 m inner radius on mu ~ 0.35, largest lateral deviation about 4 m; high-speed
#           transient off-tracking < 0.8 m and rearward amplification < 2.4 on yaw rate in an ISO 14791 single lane
#           change at 80 km/h and 2 m/s^2; tracking on a straight path < 0.4 m with 5 degrees crossfall, mu 0.35);
#   [LC]    configs/envs/ArticLaneChange-v0.yaml (this project's closed-loop single lane change);
#   [MODEL] a choice of this implementation, not from the proposal.
# The proposal has one requirement per measure, not levels: it is written as L1 here ("meets"); FAIL otherwise.
scheme: se-hct
name: Swedish HCT performance-based standards proposal (one requirement per measure)
rounding: {}
measures:
  rearward_amplification_yaw_rate:
    unit: "-"
    sense: max
    limits: {L1: 2.4}                 # [REF]
  high_speed_transient_offtracking_m:
    unit: m
    sense: max
    limits: {L1: 0.8}                 # [REF]
  tracking_deviation_m:
    unit: m
    sense: max
    limits: {L1: 0.4}                 # [REF]
  braking_in_a_turn_deviation_m:
    unit: m
    sense: max
    limits: {L1: 4.0}                 # [REF] "about 4 m"
tyre_section_width_m: 0.295           # [MODEL] as au-pbs.yaml
dual_spacing_m: 0.32                  # [MODEL]
unladen_semitrailer: {mass_kg: 8000.0, cg_height_m: 1.3}   # [LC]
model: yaw-roll
dt: 0.05
substeps: 10
manoeuvres:
  lane_change:                        # [REF] ISO 14791 single lane change at 80 km/h, 2 m/s^2 at the steer axle
    speed_kmh: 80.0
    frequency_hz: 0.4                 # [MODEL] as the PBS lane change (ISO 14791 allows a range)
    path_peak_g: 0.245                # [LC] the driver rounds the path's peak by about 17 %: ~0.20 g (2 m/s^2) at the steer axle
    approach_m: 40.0
    exit_m: 150.0
    mu: 0.8
    driver: {preview_m: 5.0, lateral_gain: 1.5, heading_gain: 1.5, speed_gain_per_s: 3.0}   # [LC]
  straight:                           # [REF] straight path, 5 degrees crossfall (8.75 %), mu 0.35
    speed_kmh: 80.0                   # [MODEL]
    length_m: 500.0                   # [MODEL] long enough to settle
    crossfall_pct: 8.75
    settle_m: 200.0
    disturbance_steer_rms_deg: 0.0    # no disturbance: the steady offset on the crossfall
    disturbance_band_hz: [0.1, 1.0]
    disturbance_seed: 13
    mu: 0.35
    driver: {preview_m: 10.0, lateral_gain: 0.5, heading_gain: 1.0, speed_gain_per_s: 3.0}
  brake_turn:                         # [REF] brake from 80 km/h to standstill entering a ~200 m curve on mu 0.35
    speed_kmh: 80.0
    radius_m: 201.75                  # [MODEL] lane centre of a 3.5 m lane with a 200 m inner edge
    approach_m: 50.0
    decel_g: 0.30                     # [MODEL] service braking near the friction limit, load-proportional (EBS/ABS stand-in)
    mu: 0.35
    driver: {preview_m: 10.0, lateral_gain: 1.0, heading_gain: 1.0, speed_gain_per_s: 3.0}
