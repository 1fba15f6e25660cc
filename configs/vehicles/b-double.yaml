name: b-double
description: >
  Australian 26 m B-double at general mass limits (62.5 t GCM, 25.4 m overall): 6x4 prime mover, tri-axle
  B-trailer (lead trailer carrying a fifth wheel over its axle group) and tri-axle semitrailer, dual tyres on
  every non-steer axle. Layout of seed 001 figure 1 (middle): tractor, B-trailer, A-trailer. The B-trailer
  axles and the rear trailer axles are steerable for the trailer-steering laws; with zero command they are
  ordinary fixed axles.
source: |
  Layout and steer limits: seed 001 (Miao and Zong) figure 1 (middle) and section 5: B-trailer axles 33.5 deg;
  the rear unit of a B-double is an A-trailer in seed 001 (section 3.3: "the A-trailers on all three vehicle
  combinations"), so its axles get the A-trailer limits 16.7, 16.7, 23.5 deg (as in tractor-semitrailer.yaml).
  Steer rate 30 deg/s for trailer axles (chosen), no Ackermann.
  Masses and axle loads: chosen to sit at the Australian general mass limits for a B-double (steer 6.0 t,
  drive tandem 16.5 t, tri-axle 20 t, tri-axle 20 t; GCM 62.5 t; overall length <= 26 m). Prime mover 9.0 t
  tare with 5.3 t steer / 3.7 t drive unladen (typical cab-over 6x4), wheelbase 4.6 m to the tandem centre,
  tandem spread 1.37 m, fifth wheel 0.30 m ahead of the tandem centre. Lead trailer laden 24.5 t, kingpin
  8.0 m ahead of its tri-axle centre, its fifth wheel over the group centre; rear trailer laden 29.0 t,
  12.6 m long, kingpin 1.0 m behind its front and 8.8 m ahead of its tri-axle centre. The CG positions are
  derived from the target loads (kingpin 13.5 t on the prime mover, 9.0 t on the lead trailer's fifth
  wheel): static loads come out steer 6.18 t, drive 16.32 t, lead tri 20.0 t, rear tri 20.0 t.
  Yaw inertias: prime mover from gaprez/VehiclePlatooningwithLateralControl truck_trailer_model.m
  (I1 = 52161 kg m^2 at m1 = 9053 kg) scaled by mass; trailers as uniform boxes m (L^2 + W^2)/12
  (lead 11.19 x 2.5 m, rear 12.6 x 2.5 m). Roll inertias of the trailers' sprung masses m_s (W^2 + H^2)/12
  with H = 2.6 m (the value implied by tractor-semitrailer.yaml). Unsprung masses 0.8 t steer axle,
  1.1 t per drive axle, 1.0 t per trailer axle (typical).
  Heights, roll stiffnesses, damping, brakes and tyres: as tractor-semitrailer.yaml (same prime-mover and
  trailer classes) except: drive axles 1.1 MN m/rad each (two axles share the load one axle carries there),
  drive brakes 25 kN m per side, laden CG 1.8 m (lead) and 1.9 m (rear), B-coupling fifth wheel 1.25 m high,
  dual trailer tyres on a 1.84 m dual-centre track (Australian practice, 2.5 m wide trailers).
  Brake capacity >= 1.4 x the locking torque mu Fz r at mu 0.8 on every axle.
  max_drive_torque_Nm: 60000 N m at the wheels (115 kN, about 1.9 m/s^2 at 62.5 t), just below the
  traction limit at mu 0.8 on the 16.3 t drive tandem (128 kN).
max_drive_torque_Nm: 60000
max_drive_power_W: 450000   # engine power at the driven wheels: bounds wheel spin (T <= P / omega)
tyre_model: brush
tyres:
  steer:
    radius_m: 0.52
    wheel_inertia_kgm2: 12.0
    cornering_coeff_per_rad: 5.5
    longitudinal_coeff: 8.0
  drive:
    radius_m: 0.52
    wheel_inertia_kgm2: 12.0
    cornering_coeff_per_rad: 6.5
    longitudinal_coeff: 8.0
  trailer:
    radius_m: 0.53
    wheel_inertia_kgm2: 14.0
    cornering_coeff_per_rad: 6.5
    longitudinal_coeff: 8.0
units:
  - name: prime-mover
    kind: tractor
    mass_kg: 9000
    sprung_mass_kg: 6000
    yaw_inertia_kgm2: 51860
    roll_inertia_kgm2: 5000
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.1
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 40000
    front_x_m: 3.391
    rear_x_m: -4.294
    width_m: 2.5
    axles:
      - {x_m: 1.891, track_m: 2.05, tyre: steer, tyres_per_side: 1, steer_max_deg: 45, steer_rate_max_dps: 25,
         ackermann: true, brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 500000, roll_centre_height_m: 0.55}
      - {x_m: -2.024, track_m: 1.83, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 1100000, roll_centre_height_m: 0.8}
      - {x_m: -3.394, track_m: 1.83, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 1100000, roll_centre_height_m: 0.8}
  - name: lead-trailer
    kind: b-trailer
    mass_kg: 24500
    sprung_mass_kg: 21500
    yaw_inertia_kgm2: 268400
    roll_inertia_kgm2: 23300
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.8
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 4.592
    rear_x_m: -6.6
    width_m: 2.5
    axles:
      # seed 001 section 5: B-trailer axles steer up to 33.5 deg
      - {x_m: -3.038, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -4.408, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -5.778, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
  - name: rear-trailer
    kind: semitrailer
    mass_kg: 29000
    sprung_mass_kg: 26000
    yaw_inertia_kgm2: 398800
    roll_inertia_kgm2: 28200
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.9
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 7.069
    rear_x_m: -5.531
    width_m: 2.5
    axles:
      # seed 001 section 5: A-trailer axles steer up to 16.7, 16.7 and 23.5 deg
      - {x_m: -1.361, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -2.731, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -4.101, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
couplings:
  - {kind: fifth-wheel, front_x_m: -2.409, rear_x_m: 3.592, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
  - {kind: fifth-wheel, front_x_m: -4.408, rear_x_m: 6.069, height_m: 1.25, roll_stiffness_Nm_per_rad: 8000000}
