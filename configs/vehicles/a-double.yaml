name: a-double
description: >
  Swedish/European A-double (about 60 t, 32 m): 6x4 tractor, tri-axle semitrailer, converter dolly on a
  drawbar, tri-axle semitrailer; the 4-unit 6-axle vehicle of Ghandriz et al. (IEEE Access 2020). The
  axles of both semitrailers and of the dolly are steerable for the trailer-steering laws (seed 001: every
  trailing unit); with zero command they are ordinary fixed axles.
source: |
  Published (repository ToheedGh/Multitrailer-Vehicle-Simulation, file parameters.m, the parameter set of
  T. Ghandriz, B. Jacobson, P. Nilsson, L. Laine, N. Frojd, "Computationally efficient nonlinear one- and
  two-track models for multitrailer road vehicles", IEEE Access 2020): unit masses m = 10250 / 22000 /
  3700 / 24300 kg; yaw inertias J = 0.467116 / 1.629069 / 0.070802 / 3.089547 x 10^5 kg m^2; axle positions
  xA (tractor 1.4992 / -2.5858, semitrailer -2.5687, dolly 0.5499 / -1.4501, semitrailer -2.4778 m from
  each CG); coupling positions xC (tractor rear -2.2008, semitrailer front 5.1313 / rear -5.3187, dolly
  front 3.8999 / rear -0.4001, semitrailer front 5.4222 m); wheels per axle nW (2, 8 / 6 / 2, 2 / 6);
  CG heights h = 0.63 / 1.82 / - / 1.36 m; track widths tW (2.09, 2.09 / 2.05 / 2.05, 2.05 / 2.10 m); axle
  roll stiffnesses crollA (0.468136, 0.939976 / 4.398107 / 1.468055, 1.468055 / 4.409051 MN m/rad); roll
  centre heights hRCA 1.04 m on both semitrailers; unit lengths len and CG-to-rear cog2R of its
  animation block (semitrailers 12 / 6.17 m and 13.6 / 6.78 m, tractor rear 4.0 m, dolly front
  4 - 0.95 = 3.05 m); tyre cornering coefficients CCy0 (5.33168 per rad steer wheels, 12.38360 per rad
  other wheels: the slope per unit load of its magic-formula tyre at the 25 kN nominal wheel load).
  Derived: single-track "axles" split into real axles centred on the published positions: tractor rear
  (8 wheels) into a dual-tyred tandem of 1.37 m spread, each semitrailer's 6 wheels into a single-tyred
  tri-axle of 1.31 m spread (as tractor-semitrailer.yaml); the lumped roll stiffness divided equally
  (0.470 MN m/rad per drive axle, 1.466 and 1.470 MN m/rad per semitrailer axle). The two dolly axles
  share their load equally (explicit group; parameters.m gives them equal static loads Fz0A). Static loads
  then follow from masses and positions: steer 7.18 t, drive tandem 10.41 t, semitrailer 1 tri 14.66 t,
  dolly 11.32 t, semitrailer 2 tri 16.68 t. (parameters.m's static loads Fz0A sum to 591 kN, i.e. the
  60.25 t of its masses, but they disagree with the axle and coupling positions of the same file, so
  the loads here are derived from the geometry instead.) Its per-wheel linear cornering stiffnesses C are fitted values
  (1.5 MN/rad on one dolly wheel) and are not used.
  Chosen where parameters.m has nothing, or where it conflicts with this schema: tractor front end 1.4 m
  ahead of the steer axle (the animation length would put the front end behind it); dolly rear end 0.55 m
  behind its rear axle (-2.0 m; the animation's -0.95 m is ahead of that axle); body widths 2.5 / 2.55 m;
  tractor roll centre 0.55 m (parameters.m's 0.826 / 1.660 m lie above its 0.63 m CG, which the
  yaw-roll model does not allow); dolly CG 0.80 m and roll centre 0.70 m (parameters.m gives the dolly
  h = 0, i.e. no load transfer, and 1.04 m roll centres); fifth-wheel heights 1.15 m, drawbar eye 0.90 m,
  fifth-wheel roll stiffness 8 MN m/rad, sprung masses (unsprung 0.8 t steer, 1.1 t per drive axle,
  1.0 t per trailer or dolly axle), sprung roll inertias m_s (W^2 + H^2)/12 with H = 2.6 m (trailers) and
  0.5 m (dolly), roll damping, tyre radii, wheel inertias, longitudinal slip stiffness 8 and brakes: as
  tractor-semitrailer.yaml. Trailer steer limits from seed 001 section 5 (dolly axles 33.5 deg; A-trailer
  axles of both semitrailers 16.7, 16.7, 23.5 deg), rate 30 deg/s, no Ackermann. max_drive_torque_Nm
  60000 N m (115 kN, about 1.9 m/s^2 at 60 t; traction-limited to about 82 kN at mu 0.8 on the 10.4 t
  drive tandem).
max_drive_torque_Nm: 60000
max_drive_power_W: 400000   # engine power at the driven wheels: bounds wheel spin (T <= P / omega)
tyre_model: brush
tyres:
  steer:
    radius_m: 0.52
    wheel_inertia_kgm2: 12.0
    cornering_coeff_per_rad: 5.33
    longitudinal_coeff: 8.0
  drive:
    radius_m: 0.52
    wheel_inertia_kgm2: 12.0
    cornering_coeff_per_rad: 12.38
    longitudinal_coeff: 8.0
  trailer:
    radius_m: 0.53
    wheel_inertia_kgm2: 14.0
    cornering_coeff_per_rad: 12.38
    longitudinal_coeff: 8.0
units:
  - name: tractor
    kind: tractor
    mass_kg: 10250
    sprung_mass_kg: 7250
    yaw_inertia_kgm2: 46712
    roll_inertia_kgm2: 6040
    roll_yaw_product_kgm2: 0
    cg_height_m: 0.63
    roll_centre_height_m: 0.55
    roll_damping_Nms_per_rad: 40000
    front_x_m: 2.9
    rear_x_m: -4.0
    width_m: 2.5
    axles:
      - {x_m: 1.4992, track_m: 2.09, tyre: steer, tyres_per_side: 1, steer_max_deg: 45, steer_rate_max_dps: 25,
         ackermann: true, brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 468136}
      - {x_m: -1.9008, track_m: 2.09, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 469988}
      - {x_m: -3.2708, track_m: 2.09, tyre: drive, tyres_per_side: 2, driven: true, brake_torque_max_Nm: 25000,
         roll_stiffness_Nm_per_rad: 469988}
  - name: semitrailer-1
    kind: semitrailer
    mass_kg: 22000
    sprung_mass_kg: 19000
    yaw_inertia_kgm2: 162907
    roll_inertia_kgm2: 21000
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.82
    roll_centre_height_m: 1.04
    roll_damping_Nms_per_rad: 120000
    front_x_m: 5.83
    rear_x_m: -6.17
    width_m: 2.55
    axles:
      # seed 001 section 5: A-trailer axles steer up to 16.7, 16.7 and 23.5 deg
      - {x_m: -1.2587, track_m: 2.05, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1466036}
      - {x_m: -2.5687, track_m: 2.05, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1466036}
      - {x_m: -3.8787, track_m: 2.05, tyre: trailer, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1466036}
  - name: dolly
    kind: dolly
    mass_kg: 3700
    sprung_mass_kg: 1700
    yaw_inertia_kgm2: 7080
    roll_inertia_kgm2: 960
    roll_yaw_product_kgm2: 0
    cg_height_m: 0.8
    roll_centre_height_m: 0.7
    roll_damping_Nms_per_rad: 40000
    front_x_m: 3.05
    rear_x_m: -2.0
    width_m: 2.55
    axles:
      # seed 001 section 5: dolly axles steer up to 33.5 deg
      - {x_m: 0.5499, track_m: 2.05, tyre: trailer, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1468055, group: dolly}
      - {x_m: -1.4501, track_m: 2.05, tyre: trailer, steer_max_deg: 33.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1468055, group: dolly}
  - name: semitrailer-2
    kind: semitrailer
    mass_kg: 24300
    sprung_mass_kg: 21300
    yaw_inertia_kgm2: 308955
    roll_inertia_kgm2: 23500
    roll_yaw_product_kgm2: 0
    cg_height_m: 1.36
    roll_centre_height_m: 1.04
    roll_damping_Nms_per_rad: 120000
    front_x_m: 6.82
    rear_x_m: -6.78
    width_m: 2.55
    axles:
      # seed 001 section 5: A-trailer axles steer up to 16.7, 16.7 and 23.5 deg
      - {x_m: -1.1678, track_m: 2.10, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1469684}
      - {x_m: -2.4778, track_m: 2.10, tyre: trailer, steer_max_deg: 16.7, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1469684}
      - {x_m: -3.7878, track_m: 2.10, tyre: trailer, steer_max_deg: 23.5, steer_rate_max_dps: 30,
         brake_torque_max_Nm: 20000, roll_stiffness_Nm_per_rad: 1469684}
couplings:
  - {kind: fifth-wheel, front_x_m: -2.2008, rear_x_m: 5.1313, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
  - {kind: drawbar, front_x_m: -5.3187, rear_x_m: 3.8999, height_m: 0.9}
  - {kind: fifth-wheel, front_x_m: -0.4001, rear_x_m: 5.4222, height_m: 1.15, roll_stiffness_Nm_per_rad: 8000000}
