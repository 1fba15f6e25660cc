name: a-triple
description: >
  Australian triple road train (A-triple, 115.5 t GCM, 52.7 m overall): 6x4 prime mover, tri-axle
  semitrailer, tandem converter dolly, tri-axle semitrailer, tandem dolly, tri-axle semitrailer; dual tyres on
  every non-steer axle. Layout of seed 001 figure 1 (bottom): tractor, A-trailer, dolly, A-trailer, dolly,
  A-trailer. The axles of every trailing unit (dollies and all three semitrailers) are steerable for the
  trailer-steering laws; with zero command they are ordinary fixed axles.
source: |
  Layout and steer limits: seed 001 (Miao and Zong) figure 1 (bottom) and section 5: dolly axles 33.5 deg;
  A-trailer axles 16.7, 16.7 and 23.5 deg (front to rear), on all three semitrailers; steer
  rate 30 deg/s (chosen), no Ackermann.
  Masses and axle loads: chosen to sit at the Australian general mass limits for a triple road train
  (steer 6.0 t, drive tandem 16.5 t, three tri-axles at 20 t, two dolly tandems at 16.5 t; GCM 115.5 t;
  overall length <= 53.5 m). Prime mover 10.5 t tare with 5.3 t steer / 5.2 t drive unladen (typical
  bonneted road-train 6x4), 5.2 m wheelbase to the tandem centre, tandem spread 1.37 m, fifth wheel
  0.30 m ahead of the tandem centre, front end 1.3 m ahead of the steer axle. Semitrailers 13.7 m x 2.5 m,
  kingpin 1.0 m behind the front and 9.33 m ahead of the tri-axle centre (1.37 m spread, 2.0 m rear
  overhang), drawbar hitch 0.3 m inside the rear end; laden 32.0 t (first, 12.0 t on the kingpin) and
  33.0 t (second and third, 13.0 t on the kingpin). Dollies 3.5 t, tandem of 1.37 m spread, CG 0.25 m ahead
  of the tandem centre, fifth wheel 0.10 m ahead of the tandem centre, drawbar eye 4.5 m ahead of the fifth
  wheel. The CG positions are derived from these kingpin loads; static loads come out steer 5.99 t, drive
  16.51 t, tri-axles 20.0 t, dollies 16.5 t.
  Yaw inertias: prime mover from gaprez/VehiclePlatooningwithLateralControl truck_trailer_model.m
  (I1 = 52161 kg m^2 at m1 = 9053 kg) scaled by mass; semitrailers as uniform boxes m (L^2 + W^2)/12;
  dollies from ToheedGh/Multitrailer-Vehicle-Simulation parameters.m (7080 kg m^2 at 3700 kg) scaled by
  mass. Sprung roll inertias m_s (W^2 + H^2)/12 with H = 2.6 m (semitrailers, as implied by
  tractor-semitrailer.yaml) and 0.5 m (dollies); prime mover scaled from tractor-semitrailer.yaml by sprung
  mass. Unsprung masses 0.8 t steer axle, 1.1 t per drive axle, 1.0 t per trailer or dolly axle (typical).
  Heights, roll stiffnesses, damping, brakes and tyres: as tractor-semitrailer.yaml (same classes) except:
  drive axles 1.1 MN m/rad each, dolly axles 1.45 MN m/rad each (trailer value scaled to the 8.25 t axle
  load), laden semitrailer CG 1.9 m, dolly CG 0.85 m with roll centre 0.70 m, drawbar eye 0.90 m high, dolly
  roll damping 40 kN m s/rad, drive and dolly brakes 25 kN m per side, dual trailer tyres on a 1.84 m
  dual-centre track (2.5 m wide Australian trailers). Brake capacity >= 1.4 x the locking torque mu Fz r at
  mu 0.8 on every axle. max_drive_torque_Nm: 70000 N m at the wheels (135 kN, about 1.2 m/s^2 at 115.5 t),
  close to the traction limit at mu 0.8 on the 16.5 t drive tandem (130 kN).
max_drive_torque_Nm: 70000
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
    mass_kg: 10500
    sprung_mass_kg: 7500
    yaw_inertia_kgm2: 60500
    roll_inertia_kgm2: 6250
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.1
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 40000
    front_x_m: 3.875
    rear_x_m: -4.21
    width_m: 2.5
    axles:
      - {x_m: 2.575, track_m: 2.05, tyre: steer, tyres_per_side: 1, steer_max_deg: 45, steer_rate_max_dps: 25,
         ackermann: true, brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 500000, roll_centre_height_m: 0.55}
      - {x_m: -1.94, track_m: 1.83, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 1100000, roll_centre_height_m: 0.8}
      - {x_m: -3.31, track_m: 1.83, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 1100000, roll_centre_height_m: 0.8}
  - name: semitrailer-1
    kind: semitrailer
    mass_kg: 32000
    sprung_mass_kg: 29000
    yaw_inertia_kgm2: 517200
    roll_inertia_kgm2: 31400
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.9
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 6.831
    rear_x_m: -6.869
    width_m: 2.5
    axles:
      # seed 001 section 5: A-trailer axles steer up to 16.7, 16.7 and 23.5 deg
      - {x_m: -2.129, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -3.499, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -4.869, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
  - name: dolly-1
    kind: dolly
    mass_kg: 3500
    sprung_mass_kg: 1500
    yaw_inertia_kgm2: 6700
    roll_inertia_kgm2: 810
    roll_yaw_product_kgm2: 0
    cg_height_m: 0.85
    roll_centre_height_m: 0.7
    roll_damping_Nms_per_rad: 40000
    front_x_m: 3.85
    rear_x_m: -1.65
    width_m: 2.5
    axles:
      # seed 001 section 5: dolly axles steer up to 33.5 deg
      - {x_m: 0.435, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 25000, roll_stiffness_Nm_per_rad: 1450000}
      - {x_m: -0.935, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 25000, roll_stiffness_Nm_per_rad: 1450000}
  - name: semitrailer-2
    kind: semitrailer
    mass_kg: 33000
    sprung_mass_kg: 30000
    yaw_inertia_kgm2: 533300
    roll_inertia_kgm2: 32500
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.9
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 6.655
    rear_x_m: -7.045
    width_m: 2.5
    axles:
      # seed 001 section 5: A-trailer axles steer up to 16.7, 16.7 and 23.5 deg
      - {x_m: -2.305, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -3.675, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -5.045, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
  - name: dolly-2
    kind: dolly
    mass_kg: 3500
    sprung_mass_kg: 1500
    yaw_inertia_kgm2: 6700
    roll_inertia_kgm2: 810
    roll_yaw_product_kgm2: 0
    cg_height_m: 0.85
    roll_centre_height_m: 0.7
    roll_damping_Nms_per_rad: 40000
    front_x_m: 3.85
    rear_x_m: -1.65
    width_m: 2.5
    axles:
      - {x_m: 0.435, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 25000, roll_stiffness_Nm_per_rad: 1450000}
      - {x_m: -0.935, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 25000, roll_stiffness_Nm_per_rad: 1450000}
  - name: semitrailer-3
    kind: semitrailer
    mass_kg: 33000
    sprung_mass_kg: 30000
    yaw_inertia_kgm2: 533300
    roll_inertia_kgm2: 32500
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.9
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 6.655
    rear_x_m: -7.045
    width_m: 2.5
    axles:
      - {x_m: -2.305, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -3.675, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -5.045, track_m: 1.84, tyre: trailer, tyres_per_side: 2, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
couplings:
  - {kind: fifth-wheel, front_x_m: -2.325, rear_x_m: 5.831, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
  - {kind: drawbar, front_x_m: -6.569, rear_x_m: 4.35, height_m: 0.9}
  - {kind: fifth-wheel, front_x_m: -0.15, rear_x_m: 5.655, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
  - {kind: drawbar, front_x_m: -6.745, rear_x_m: 4.35, height_m: 0.9}
  - {kind: fifth-wheel, front_x_m: -0.15, rear_x_m: 5.655, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
