# Australian Performance-Based Standards (NHVR PBS scheme): limits per level and the manoeuvres that
# `artic pbs` runs. Every number has its source next to it:
#   [NTC]  National Transport Commission, "Performance Based Standards Scheme - The Standards and Vehicle
#          Assessment Rules" (2008, as amended; administered by the NHVR), the limits of each standard;
#   [REF]  /work/shared/REFERENCES.md, "Standard manoeuvres and limits" (the values as used by a public
#          TruckSim post-processing script, the Wits pbs-assess tool; they agree with [NTC]);
#   [NZTA] NZTA, "Method for estimating a vehicle's low speed turning" (the 90-degree, 12.5 m turn);
#   [ISO]  ISO 14791 (single lane change, pulse steer) as [NTC] uses them;
#   [LC]   configs/envs/ArticLaneChange-v0.yaml (this project's PBS lane change, same definitions);
#   [MODEL] a choice of this implementation, stated as such (not from the standard).
# Levels: L1 general access ... L4 road trains. "min" limits: the value must be at least the limit; "max": at
# most. A measure with `limits: null` is reported for information and does not enter the overall level.
scheme: au-pbs
name: Australian Performance-Based Standards (NHVR), levels 1-4
rounding:   # [REF]: PBS rounds RA up to 0.01, yaw damping down to 0.01, swept path up to 0.1 m, SRT down to 0.01 g
  low_speed_swept_path_m: {step: 0.1, direction: up}
  rearward_amplification: {step: 0.01, direction: up}
  yaw_damping_ratio: {step: 0.01, direction: down}
  static_rollover_threshold_g: {step: 0.01, direction: down}
measures:
  low_speed_swept_path_m:
    unit: m
    sense: max
    limits: {L1: 7.4, L2: 8.7, L3: 10.6, L4: 13.7}          # [NTC] [REF]
  frontal_swing_m:
    unit: m
    sense: max
    limits: {L1: 0.7, L2: 0.7, L3: 0.7, L4: 0.7}            # [NTC] [REF] prime mover, all levels
  tail_swing_m:
    unit: m
    sense: max
    limits: {L1: 0.30, L2: 0.35, L3: 0.35, L4: 0.50}        # [NTC] [REF]
  steer_tyre_friction_demand_pct:
    unit: "%"
    sense: max
    limits: {L1: 80, L2: 80, L3: 80, L4: 80}                # [NTC] [REF] of the peak friction available
  static_rollover_threshold_g:
    unit: g
    sense: min
    limits: {L1: 0.35, L2: 0.35, L3: 0.35, L4: 0.35}        # [NTC] [REF] (0.40 for road tankers and buses)
  rearward_amplification:
    unit: "-"
    sense: max
    limits_per_srt: 5.7                                     # [NTC] [REF] RA <= 5.7 x SRT (g) of the rearmost roll-coupled unit
  high_speed_transient_offtracking_m:
    unit: m
    sense: max
    limits: {L1: 0.6, L2: 0.8, L3: 1.0, L4: 1.2}            # [NTC] [REF]
  yaw_damping_ratio:
    unit: "-"
    sense: min
    limits: {L1: 0.15, L2: 0.15, L3: 0.15, L4: 0.15}        # [NTC] [REF]
  high_speed_steady_offtracking_m:
    unit: m
    sense: max
    limits: null   # [MODEL] not a standard of the current [NTC] rules: reported for information only
  tracking_ability_m:
    unit: m
    sense: max
    limits: {L1: 2.9, L2: 3.0, L3: 3.1, L4: 3.3}            # [NTC] [REF]
  startability_pct:
    unit: "%"
    sense: min
    limits: {L1: 15, L2: 12, L3: 10, L4: 5}                 # [NTC] [REF] grade
  gradeability_pct:
    unit: "%"
    sense: min
    limits: {L1: 20, L2: 15, L3: 12, L4: 10}                # [NTC] [REF] gradeability A (maintain motion)
  gradeability_speed_kmh:
    unit: km/h
    sense: min
    limits: {L1: 80, L2: 70, L3: 70, L4: 60}                # [NTC] [REF] gradeability B: speed on a 1 % grade
  acceleration_capability_s:
    unit: s
    sense: max
    limits: {L1: 20, L2: 23, L3: 26, L4: 29}                # [NTC] [REF] time to travel 100 m from rest
# Tyre and load data the vehicle files do not hold
tyre_section_width_m: 0.295     # [MODEL] 295/80R22.5 (the usual steer and dual tyre): outer tyre edges for the swept paths
dual_spacing_m: 0.32            # [MODEL] centre-to-centre of a dual pair (the spacing artic describe draws)
unladen_semitrailer: {mass_kg: 8000.0, cg_height_m: 1.3}   # [LC] tare for vehicle files without `unladen` data
model: yaw-roll
dt: 0.05                        # [MODEL] control and output step, s (the scenario runner's)
substeps: 10
manoeuvres:
  low_speed_turn:               # [NZTA] [NTC]: 90-degree turn, outer steer tyre's outer edge on 12.5 m, <= 5 km/h
    outer_steer_tyre_radius_m: 12.5
    angle_deg: 90.0
    speed_kmh: 5.0
    approach_m: 10.0            # [MODEL] the vehicle starts straight and in line
    exit_lengths: 2.0           # [MODEL] exit straight in vehicle lengths: the rear units settle on the exit
    mu: 0.8                     # [NTC] steer-tyre friction demand is assessed against a peak friction of 0.8
    driver: {preview_m: 0.0, lateral_gain: 1.0, heading_gain: 1.0, speed_gain_per_s: 3.0}
  rollover:                     # [MODEL] slowly increasing steady turn (ramp steer at constant speed): the lateral
    speed_kmh: 60.0             # acceleration of the rearmost roll-coupled unit when all its wheels of one side
    steer_rate_deg_s: 0.5       # (steer axles excluded) have lifted; a tilt table is not simulated
    max_steer_deg: 12.0
    mu: 1.2                     # [MODEL] high friction so that the tyres hold until the wheels lift (a tilt table has no sliding)
    lift_ltr: 0.98              # [MODEL] lift-off: load transfer ratio of the group's non-steer wheels; the model's load
                                # sharing leaves a tri-axle's front axle 1-2 % of its load when the others have lifted
  lane_change:                  # [NTC] [ISO] [LC] single lane change at 88 km/h, one 0.4 Hz sine of ~0.15 g at the steer axle
    speed_kmh: 88.0
    frequency_hz: 0.4
    path_peak_g: 0.18           # [LC] the driver rounds the path's 0.18 g to about 0.15 g at the steer axle
    approach_m: 40.0
    exit_m: 150.0
    mu: 0.8
    driver: {preview_m: 5.0, lateral_gain: 1.5, heading_gain: 1.5, speed_gain_per_s: 3.0}   # [LC]
  pulse_steer:                  # [NTC] [REF]: pulse steer at 100 km/h, steer-axle peak about 0.2 g; yaw-rate decay
    speed_kmh: 100.0
    pulse_deg: 3.0              # [MODEL] road-wheel steer peak of the half-sine pulse (gives about 0.2 g at the steer axle)
    pulse_s: 0.5                # [MODEL] pulse duration
    settle_s: 1.0               # straight running before the pulse
    record_s: 10.0              # after the pulse
    min_peak_fraction: 0.05     # [REF] yaw-rate peaks below 5 % of the first are ignored
    mu: 0.8
  steady_turn:                  # [MODEL] high-speed steady off-tracking: 100 km/h on a 393 m radius (0.2 g)
    speed_kmh: 100.0
    radius_m: 393.0
    angle_deg: 60.0
    approach_m: 50.0
    measure_last_fraction: 0.3  # mean over the last 30 % of the arc
    mu: 0.8
    driver: {preview_m: 10.0, lateral_gain: 1.0, heading_gain: 1.0, speed_gain_per_s: 3.0}
  straight:                     # [NTC] tracking ability on a straight path at 100 km/h with 3 % crossfall; the standard's
    speed_kmh: 100.0            # measured road-roughness profile is not in the model: a band-limited steer disturbance
    length_m: 1000.0            # of the driver stands in for it ([MODEL], seeded, values below)
    crossfall_pct: 3.0
    settle_m: 200.0             # the first 200 m are not measured
    disturbance_steer_rms_deg: 0.05
    disturbance_band_hz: [0.1, 1.0]
    disturbance_seed: 13
    mu: 0.8
    driver: {preview_m: 10.0, lateral_gain: 0.5, heading_gain: 1.0, speed_gain_per_s: 3.0}
  powertrain:                   # [NTC]: startability, gradeability (A: maintain motion; B: speed on 1 %), 100 m from rest
    mu: 0.8                     # [MODEL] traction limit for starting and climbing
    acceleration_distance_m: 100.0
    acceleration_max_s: 60.0
