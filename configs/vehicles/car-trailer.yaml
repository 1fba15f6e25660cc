name: car-trailer
description: >
  Car-like robot towing a two-axle trailer on a ball hitch: the tractor/trailer of seed 000 (Bouzar
  Essaidi et al.), Table I, with its linear tyre model. Front-wheel drive, Ackermann front steering,
  brakes on all wheels.
source: |
  Seed 000 Table I ("geometrical and inertial parameters of the tractor/trailer"), used as printed:
  tractor mass 950 kg, Ixx 1072, Iyy 1342, Izz 1342 kg m^2 (Iyy is used by the spatial model), CG height 0.50 m,
  tracks 1.41 m, CG to front axle 1.04 m, CG to rear axle 1.50 m; trailer mass 1270 kg, Ixx 1933,
  Iyy 2417, Izz 2417 kg m^2, CG height 0.40 m, tracks 1.48 m, axles 0.50 m ahead of and behind its CG; wheel radius
  0.25 m; friction 0.70 (pass mu = 0.7 to build_params); hinge at x = -2.66 m on the tractor and
  x = +5.0 m on the trailer; per-wheel suspension (spatial model, seed 000 eqs 13-14) stiffness
  9.97 / 6.79 kN/m (tractor front / rear), 16.529 / 16.088 kN/m (trailer front / rear) and damping
  897.28 / 611.01 N s/m, 1652 / 1608 N s/m; camber 0. The extracted table prints inertia units as
  "Kg/m": read as kg m^2. Seed 000 neglects unsprung masses (sprung mass = total mass) and has no
  anti-roll bar; its body sits on its springs, so the roll centre is at ground level (0.0 m).
  Derived from Table I: axle roll stiffness k T^2 / 2 with k the per-wheel suspension stiffness and T
  the track (tractor front 9.97 kN/m -> 9911 N m/rad, rear 6.79 kN/m -> 6750 N m/rad; trailer 16.529 and
  16.088 kN/m -> 18102 and 17620 N m/rad); unit roll damping likewise b T^2 / 2 summed over the axles
  (tractor 897.28 + 611.01 N s/m -> 1499 N m s/rad; trailer 1652 + 1608 N s/m -> 3570 N m s/rad).
  Hinge height: Table I puts the hinge 0.3 m below the tractor CG (0.20 m above ground) but level with
  the trailer CG (0.40 m); a spherical joint is one point, so both cannot hold at the static ride
  height: the mean, 0.30 m, is used. Spring free lengths are not given: the spatial model chooses them
  so that the static loads below hold at the Table I CG heights (the vehicle starts in equilibrium). With the trailer CG midway between its axles
  the static hitch load is zero, as in Table I.
  Chosen (the seed gives none of these): passenger-car tyre coefficients, cornering 17 per rad and
  longitudinal 18 per unit slip (normalised by load; about 40 kN/rad at the 2.3 kN wheel load); wheel
  spin inertia 0.7 kg m^2 (wheel and tyre of 0.25 m radius); traction on the tractor only (seed 000:
  "Traction is always reserved for the tractor"), front-wheel drive, because the front axle carries
  59 % of the tractor's weight (561 kg of 950 kg); front steering with Ackermann geometry (seed 000 eq 5),
  35 deg, 40 deg/s. Brakes on all wheels (seed 000), each >= 1.45 x the torque that locks its wheel at
  mu 0.7: mu Fz r with Fz the side load including the tractor's pitch transfer at 0.7 g deceleration
  (front 346 kg -> 594 N m, so 900; rear 195 kg static -> 334 N m, so 500; trailer 318 kg -> 545 N m,
  so 800). max_drive_torque_Nm 1400 N m (5.6 kN at r = 0.25 m: 2.5 m/s^2 for the 2220 kg combination;
  at mu 0.7 traction on the front axle caps it near 1.7 m/s^2). Body extents: tractor 0.80 m front
  overhang, rear bumper 0.21 m ahead of the hinge, 1.70 m wide (4.29 m car); trailer box 4.4 m long
  centred on its CG (a uniform 4.4 x 1.9 m box has about Table I's Izz) and 1.90 m wide, on a 2.8 m
  drawbar.
max_drive_torque_Nm: 1400
max_drive_power_W: 60000   # engine power at the driven wheels: bounds wheel spin (T <= P / omega)
tyre_model: linear
tyres:
  car:
    radius_m: 0.25
    wheel_inertia_kgm2: 0.7
    cornering_coeff_per_rad: 17.0
    longitudinal_coeff: 18.0
units:
  - name: tractor
    kind: car
    mass_kg: 950
    sprung_mass_kg: 950
    yaw_inertia_kgm2: 1342
    roll_inertia_kgm2: 1072
    roll_yaw_product_kgm2: 0
    pitch_inertia_kgm2: 1342
    cg_height_m: 0.5
    roll_centre_height_m: 0.0
    roll_damping_Nms_per_rad: 1499
    front_x_m: 1.84
    rear_x_m: -2.45
    width_m: 1.7
    axles:
      - {x_m: 1.04, track_m: 1.41, tyre: car, steer_max_deg: 35, steer_rate_max_dps: 40, ackermann: true,
         driven: true, brake_torque_max_Nm: 900, roll_stiffness_Nm_per_rad: 9911,
         spring_N_per_m: 9970, damper_Ns_per_m: 897.28}
      - {x_m: -1.50, track_m: 1.41, tyre: car, brake_torque_max_Nm: 500, roll_stiffness_Nm_per_rad: 6750,
         spring_N_per_m: 6790, damper_Ns_per_m: 611.01}
  - name: trailer
    kind: trailer
    mass_kg: 1270
    sprung_mass_kg: 1270
    yaw_inertia_kgm2: 2417
    roll_inertia_kgm2: 1933
    roll_yaw_product_kgm2: 0
    pitch_inertia_kgm2: 2417
    cg_height_m: 0.4
    roll_centre_height_m: 0.0
    roll_damping_Nms_per_rad: 3570
    front_x_m: 2.2
    rear_x_m: -2.2
    width_m: 1.9
    axles:
      - {x_m: 0.5, track_m: 1.48, tyre: car, brake_torque_max_Nm: 800, roll_stiffness_Nm_per_rad: 18102,
         spring_N_per_m: 16529, damper_Ns_per_m: 1652}
      - {x_m: -0.5, track_m: 1.48, tyre: car, brake_torque_max_Nm: 800, roll_stiffness_Nm_per_rad: 17620,
         spring_N_per_m: 16088, damper_Ns_per_m: 1608}
couplings:
  - {kind: ball, front_x_m: -2.66, rear_x_m: 5.0, height_m: 0.3}
