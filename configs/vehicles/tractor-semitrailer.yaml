name: tractor-semitrailer
description: >
  European 40 t class combination: 4x2 tractor (steer axle, dual-tyred drive axle) with a laden
  13.6 m tri-axle semitrailer; the layout of seed 001 figure 3 (eqs 18-21: 2 steer tyres, 4 drive
  tyres, 3 trailer axles).
source: |
  Geometry: CommonRoad vehicle model 4 (semi-trailer truck; tractor wheelbase 3.6 m, trailer
  wheelbase 8.1 m from kingpin to the axle-group centre, trailer 13.6 m x 2.55 m), with the fifth
  wheel moved 0.35 m ahead of the drive axle (usual on 4x2 tractors; CommonRoad puts it on the axle)
  and a tri-axle group of 1.31 m spacing centred on CommonRoad's trailer axle.
  Masses: tractor 7.8 t with 5.4 t on the steer axle unladen; trailer laden to 30 t with 9.5 t on the
  kingpin (derived so that axle loads stay near EU limits: steer ~6.5 t, drive ~11.5 t, 3 x 6.6 t).
  Yaw inertias: tractor from gaprez/VehiclePlatooningwithLateralControl truck_trailer_model.m
  (I1 = 52161 kg m^2 at m1 = 9053 kg) scaled by mass; trailer as a uniform 13.6 x 2.55 m box
  (m (L^2 + W^2)/12 = 30000 x 15.9). Heights, roll stiffnesses and damping: typical values for this
  class (laden trailer CG 1.9 m gives a static rollover threshold near 0.4 g, cf. docs/references.md).
  Tyres: cornering stiffness normalised by load (docs/references.md: about 7.4 per rad at light load,
  lower at full load): 5.5 per rad steer, 6.5 per rad drive and trailer; longitudinal 8 per unit slip.
max_drive_torque_Nm: 40000
max_drive_power_W: 330000   # engine power at the driven wheels: bounds wheel spin (T <= P / omega)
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
  - name: tractor
    kind: tractor
    mass_kg: 7800
    sprung_mass_kg: 6000
    yaw_inertia_kgm2: 44940
    roll_inertia_kgm2: 5000
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.1
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 40000
    front_x_m: 2.51
    rear_x_m: -3.39
    width_m: 2.5
    axles:
      - {x_m: 1.108, track_m: 2.05, tyre: steer, tyres_per_side: 1, steer_max_deg: 45, steer_rate_max_dps: 25,
         ackermann: true, brake_torque_max_Nm: 28000, roll_stiffness_Nm_per_rad: 500000, roll_centre_height_m: 0.55}
      - {x_m: -2.492, track_m: 1.83, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 30000,
         roll_stiffness_Nm_per_rad: 1500000, roll_centre_height_m: 0.8}
  - name: semitrailer
    kind: semitrailer
    mass_kg: 30000
    sprung_mass_kg: 27000
    yaw_inertia_kgm2: 478000
    roll_inertia_kgm2: 30000
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.9
    roll_centre_height_m: 0.75
    roll_damping_Nms_per_rad: 120000
    front_x_m: 6.785
    rear_x_m: -6.815
    width_m: 2.55
    unladen:  # tare of a 13.6 m curtain-sider (about 7.5 t), 1 t unsprung per axle; inertias of a hollow box
      mass_kg: 7500
      sprung_mass_kg: 4500
      yaw_inertia_kgm2: 125000
      roll_inertia_kgm2: 6000
      cg_height_m: 1.2
    axles:
      # steerable for the trailer-steering laws (seed 001 section 5 limits of the CVDC A-trailer axles);
      # with zero command they are ordinary fixed axles
      - {x_m: -1.255, track_m: 2.04, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -2.565, track_m: 2.04, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
      - {x_m: -3.875, track_m: 2.04, tyre: trailer, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1200000}
couplings:
  - {kind: fifth-wheel, front_x_m: -2.142, rear_x_m: 5.535, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
