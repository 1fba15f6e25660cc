# Published PBS results of combinations like the built-in vehicles (issue 13, point 3): the built-in vehicles'
# measures compared with published assessments. Not a scheme (`--scheme` does not take it): read by
# artic_env/pbs_published.py, checked by tests/test_pbs_published.py, tabulated in docs/pbs-published.md.
#
# Only values read in full in their source are here, each with its source and where in it. Sources that
# could only be seen in part (their opening page) are listed under `not_used` with what was visible.
#
# How a comparison works (artic_env/pbs_published.py):
# - a fleet is n published vehicles of one class; its band for a measure is [min - d, max + d] with
#   d = max((max - min) / (n - 1), step): (max - min) / (n - 1) is the unbiased estimate of how far a uniform
#   population reaches beyond the extremes of n draws from it (a handful of assessments does not show the
#   whole fleet), and `step` is the source's reporting resolution (a smaller difference cannot be seen);
# - our raw value is rounded as the source rounds (`measures:` below) before it is compared;
# - the result is `agrees` (inside the band), `above` or `below`. Each comparison states the result it
#   expects and, for a disagreement, its cause (our vehicle data, our manoeuvre, the model, or a genuine
#   difference between the vehicles); the test checks that every stated result still holds, so a change of
#   the model that moves a measure across a band edge fails until the doc and this file are updated.

sources:
  wits-baselines:
    title: "getBaselineResults.m: stored PBS assessment results of South African baseline combinations"
    authors: "pbs-assess, the University of the Witwatersrand's PBS post-processor for TruckSim runs (MATLAB);
      repository fwk20-eng/pbs-assess_2018_matlab-2018-frank"
    year: "2017-2021 (the file's change log: first code 2017-05-15, last entry 2021-06-30)"
    url: https://github.com/fwk20-eng/pbs-assess_2018_matlab-2018-frank/blob/3a8c1d53aa8f93c1fc2d872d2f26739e46b1be2c/getBaselineResults.m
    read: in full, at commit 3a8c1d53aa8f93c1fc2d872d2f26739e46b1be2c (15849 characters)
    what: >
      The PBS results (all standards, laden and unladen) of the prescriptive South African combinations that
      PBS designs are compared against, one `case` per baseline; the comments name the assessment each comes
      from (CSIR and Wits PBS assessment reports of TruckSim models, e.g. "20191024-CSIR-PBS Assessment-Afrit
      8 Axle B-Double Bottom Dumper with Volvo FH 64 T3HA 520 6x4"). Masses from the case names: 49 t (and one
      38 t) tractor-semitrailers, 56 t B-doubles. Fields used: SRTt (static rollover threshold, tilt table, g),
      RA, HSTO (m), YDC (yaw damping), LSSP (m), TS (tail swing, m), FS (frontal swing, m), STFD (%), TASP
      (tracking ability, m), all laden.
    rounding: >
      As printed in PBS reports, rounded by computeRoundedResults.m of the same repository (commit
      3c007bfa2330f4b2acde5d7eae24efcea0cfde24, read in full): SRT and YDC down to 0.01, RA up to 0.01, HSTO up
      to 0.1 m, LSSP up to 0.1 m, TS up to 0.01 m, FS up to 0.05 m, STFD up to 1 %, TASP up to 0.05 m.
  nhvr-access:
    title: "Road and bridge access (Performance-Based Standards)"
    authors: National Heavy Vehicle Regulator (NHVR), Australia
    year: "web page, as stored (no date shown)"
    url: https://www.nhvr.gov.au/road-access/performance-based-standards/road-and-bridge-access
    read: "the opening of the page (mass limits, length limits per level, start of bridge access)"
    what: >
      "The PBS road network has been classified into four levels: Level 1: Similar to General access;
      Level 2: Similar to B-double routes; Level 3: Similar to Double (Type I) road train routes; Level 4:
      Similar to Triple (Type II) road train routes", with recommended overall lengths per level, class A /
      class B networks: L1 <= 20 m (general access), L2 <= 26 / 30 m, L3 <= 36.5 / 42 m, L4 <= 53.5 / 60 m.
  tmr-qld:
    title: "Performance based standards"
    authors: Department of Transport and Main Roads (TMR), Queensland
    year: "web page, as stored (no date shown)"
    url: http://www.tmr.qld.gov.au/Business-industry/Heavy-vehicles/Performance-based-standards.aspx
    read: "the opening of the page, to the start of its Table one"
    what: >
      "Table one: Performance Based Standards class A performance levels, maximum vehicle lengths and
      applicable routes": Level 1, 20 m, general access; Level 2A, 26 m, equivalent prescriptive access
      "25 m B-double routes"; Level 3A, 36.5 m, "Road train (type 1) routes" (the Level 4A row is cut off in
      the stored copy).

# our measure: the source's field and the source's rounding (applied to our value before comparing)
measures:
  static_rollover_threshold_g: {key: SRTt, step: 0.01, direction: down}
  rearward_amplification: {key: RA, step: 0.01, direction: up}
  high_speed_transient_offtracking_m: {key: HSTO, step: 0.1, direction: up}
  yaw_damping_ratio: {key: YDC, step: 0.01, direction: down}
  low_speed_swept_path_m: {key: LSSP, step: 0.1, direction: up}
  tail_swing_m: {key: TS, step: 0.01, direction: up}
  frontal_swing_m: {key: FS, step: 0.05, direction: up}
  steer_tyre_friction_demand_pct: {key: STFD, step: 1.0, direction: up}
  tracking_ability_m: {key: TASP, step: 0.05, direction: up}

fleets:
  za-tractor-semitrailer:
    source: wits-baselines
    description: >
      South African prescriptive tractor-semitrailers (one prime mover, one semitrailer; 49 t, one 38 t):
      tankers, a container carrier, a liquid-metal carrier, a tandem-axle semitrailer
    where: getBaselineResults.m, the cases named below (every tractor-semitrailer case but the car carrier)
    excluded:
      "Car-carrier Semi-trailer": "a car-carrier body (its own class: long overhangs, light load)"
    vehicles:
      "49 tonne semi fuel tanker":                         # the file notes "Below values are old"
        {SRTt: 0.28, RA: 0.93, HSTO: 0.4, YDC: 0.36, LSSP: 7.0, TS: 0.03, FS: 0.3, STFD: 31, TASP: 2.65}
      "49 tonne semi fuel tanker (2021 GRW)":
        {SRTt: 0.32, RA: 1.02, HSTO: 0.4, YDC: 0.46, LSSP: 7.0, TS: 0.05, FS: 0.35, STFD: 38, TASP: 2.65}
      "49 tonne semi LPG tanker (2021 Tank Clinic)":
        {SRTt: 0.26, RA: 1.02, HSTO: 0.5, YDC: 0.38, LSSP: 7.0, TS: 0.04, FS: 0.40, STFD: 24, TASP: 2.70}
      "49 tonne semi tanker (2021 CA Muller)":
        {SRTt: 0.32, RA: 1.03, HSTO: 0.5, YDC: 0.43, LSSP: 7.0, TS: 0.03, FS: 0.35, STFD: 26, TASP: 2.75}
      "38 tonne Hendred semi LMT liquid metal transporter":
        {SRTt: 0.45, RA: 1.32, HSTO: 0.4, YDC: 0.43, LSSP: 6.7, TS: 0.01, FS: 0.4, STFD: 27, TASP: 3.1}
      "2-Axle Semi-Trailer":
        {SRTt: 0.3, RA: 1.16, HSTO: 0.3, YDC: 0.48, LSSP: 7.2, TS: 0.07, FS: 0.6, STFD: 29, TASP: 2.7}
      "49 tonne Afrit semi container carrier":
        {SRTt: 0.28, RA: 1.30, HSTO: 0.4, YDC: 0.5, LSSP: 7.0, TS: 0.11, FS: 0.35, STFD: 30, TASP: 2.80}
  za-b-double:
    source: wits-baselines
    description: >
      South African prescriptive B-doubles (56 t): side tippers, tautliners, a skeletal, a belly dumper;
      the prime movers named in the comments are 6x4 (Volvo FH 64T, Mercedes-Benz Actros 3352 / 3358)
    where: getBaselineResults.m, the cases named below (every B-double case but the car carrier)
    excluded:
      "B-double Car-carrier": "a car-carrier body; the file notes: This may be due for an update"
    vehicles:
      "AfritBDoubleSkeletal56tonne":
        {SRTt: 0.29, RA: 1.27, HSTO: 0.6, YDC: 0.3, LSSP: 7.2, TS: 0.08, FS: 0.35, STFD: 30, TASP: 2.8}
      "AfritBDoubleTautliner56tonne":
        {SRTt: 0.29, RA: 1.21, HSTO: 0.5, YDC: 0.3, LSSP: 7.6, TS: 0.02, FS: 0.35, STFD: 29, TASP: 2.75}
      "Afrit B-double side tipper":
        {SRTt: 0.29, RA: 1.07, HSTO: 0.6, YDC: 0.30, LSSP: 7.7, TS: 0.02, FS: 0.35, STFD: 29, TASP: 3.0}
      "Afrit B-double tautliner":
        {SRTt: 0.28, RA: 0.83, HSTO: 0.6, YDC: 0.28, LSSP: 7.8, TS: 0.01, FS: 0.35, STFD: 33, TASP: 2.75}
      "Afrit B-double side tipper (CSIR)":
        {SRTt: 0.38, RA: 0.90, HSTO: 0.6, YDC: 0.29, LSSP: 7.6, TS: 0.02, FS: 0.4, STFD: 27, TASP: 2.9}
      "Alutip B-double side tipper":
        {SRTt: 0.27, RA: 0.96, HSTO: 0.6, YDC: 0.31, LSSP: 7.6, TS: 0.01, FS: 0.35, STFD: 30, TASP: 2.85}
      "CIMC B-double side tipper":
        {SRTt: 0.29, RA: 0.90, HSTO: 0.6, YDC: 0.36, LSSP: 7.8, TS: 0.04, FS: 0.3, STFD: 31, TASP: 3.0}
      "Leader Bdouble tipper":
        {SRTt: 0.30, RA: 1.06, HSTO: 0.5, YDC: 0.3, LSSP: 7.5, TS: 0.01, FS: 0.35, STFD: 30, TASP: 2.80}
      "Transpec Bdouble belly dumper 56 tonne":
        {SRTt: 0.41, RA: 0.95, HSTO: 0.5, YDC: 0.22, LSSP: 8.1, TS: 0.01, FS: 0.4, STFD: 26, TASP: 2.87}

# causes: vehicle (our vehicle data differ from the fleet's in a stated way), manoeuvre (our manoeuvre departs
# from the standard's), model (a simplification of the yaw-roll model), genuine (the combinations differ).
comparisons:
  - vehicle: tractor-semitrailer
    fleet: za-tractor-semitrailer
    load: laden
    expect:
      static_rollover_threshold_g:
        result: above
        cause: model, vehicle
        why: >
          Our ramp-steer SRT is 0.540 g (reported 0.53), 13 % below the rigid-body value of the same data (0.62 g:
          the tyres' static loads over the half tracks against the masses at their CG heights), but it hardly
          moves with the suspension: halving every semitrailer axle's and the fifth wheel's roll stiffness lowers
          it to 0.533 g (the yaw-roll model has linear roll springs, no suspension lash, no tyre vertical or
          lateral compliance). The CG height is the strong lever: +0.3 m on the semitrailer gives 0.471 g, inside
          the band. The fleet is tankers and a container carrier whose CG heights the file does not give; ours is
          a van laden to a 1.9 m CG. SRT by ramp steer here, by tilt table in the fleet (the rules allow both).
      rearward_amplification:
        result: agrees
        note: at the low edge (0.92 against the band's 0.865); without the old fuel tanker's 0.93 the band would start at 0.96
      high_speed_transient_offtracking_m: {result: agrees}
      yaw_damping_ratio: {result: agrees}
      low_speed_swept_path_m:
        result: below
        cause: genuine
        why: >
          Ours is the European 40 t combination (17.0 m; 4x2 tractor of 3.6 m wheelbase, semitrailer 8.1 m
          from kingpin to axle-group centre, CommonRoad geometry); the swept path grows with the sum of the
          squared wheelbases. The South African 49 t combinations are longer (their dimensions are not in the
          file). Our card's level (L1) is the one the NHVR gives a general-access semitrailer (levels below).
      tail_swing_m:
        result: above
        cause: genuine
        why: >
          Tail swing grows with the rear overhang behind the axle group: ours is the 13.6 m European van's
          (4.25 m behind the group centre, 2.9 m behind the last axle); tankers and container carriers end
          close behind their axles. Still within level 1 (0.25 m against 0.30 m).
      frontal_swing_m: {result: agrees}
      steer_tyre_friction_demand_pct:
        result: below
        cause: genuine
        why: >
          Our tractor is a 4x2 (one drive axle); a tandem drive resists the tractor's yaw in the turn and the
          steer tyres must overcome it. Our 6x4 B-double (27 %) lies inside its fleet's 25-34 % band.
      tracking_ability_m:
        result: agrees
        note: our manoeuvre replaces the standard's road profile with a seeded steer disturbance (pbs.py)
  - vehicle: b-double
    fleet: za-b-double
    load: laden
    expect:
      static_rollover_threshold_g:
        result: above
        cause: model, vehicle
        why: >
          As for the tractor-semitrailer: 0.524 g against the rigid-body 0.58 g, little sensitivity to the
          suspension (halving the trailers' axle and fifth-wheel roll stiffnesses: 0.513 g), and our laden CG
          heights (1.8 / 1.9 m) against loaded tippers and tautliners: +0.3 m on both trailers gives 0.451 g.
      rearward_amplification:
        result: below
        cause: vehicle
        why: >
          Ours is the Australian 26 m B-double (25.4 m; trailers 8.0 and 8.8 m from kingpin to axle-group
          centre); the South African fleet are 56 t B-doubles under a shorter length limit, and longer
          trailer wheelbases lower RA. Not a tyre effect: trailer tyres of 5.0 instead of 6.5 per rad leave RA
          at 0.76. The rear trailer alone peaks at 1.02 of the steer axle; the mass x CG-height weighting with
          the lead trailer (the standard's, for the roll-coupled pair) brings it to 0.75.
      high_speed_transient_offtracking_m:
        result: agrees
        note: at the low edge (0.33 m, reported 0.4 m, against the band's 0.4 m)
      yaw_damping_ratio:
        result: above
        cause: vehicle
        why: >
          Sensitive to our typical (not measured) tyre data: trailer tyres of 5.0 instead of 6.5 per rad give
          0.33, inside the band.
      low_speed_swept_path_m:
        result: above
        cause: genuine
        why: >
          Ours is 25.4 m long (Australian B-double network, 26 m) against the shorter South African B-doubles.
          Our card's level, L2, is the NHVR's for B-doubles (levels below).
      tail_swing_m: {result: agrees}
      frontal_swing_m:
        result: above
        cause: vehicle
        why: >
          Frontal swing grows about as f (2 L + f) / (2 R) with front overhang f and wheelbase L: our prime
          mover's 4.6 m wheelbase and 1.5 m overhang give 0.64 m (limit 0.7 m). The fleet's prime movers are
          not dimensioned in the file.
      steer_tyre_friction_demand_pct: {result: agrees}
      tracking_ability_m:
        result: agrees
        note: at the low edge; our manoeuvre replaces the standard's road profile with a seeded steer disturbance

# The level a class of vehicle gets on the NHVR's network: a prescriptive B-double performs at level 2, a double
# (type I) road train at level 3, a triple (type II) at level 4 ([nhvr-access], [tmr-qld]). Our vehicle's
# network level: the lowest level reached over the level-graded standards that set it and that we compute as the
# standard defines them (tracking ability is left out: our straight-path disturbance is a substitute).
network_level_measures: [low_speed_swept_path_m, tail_swing_m, high_speed_transient_offtracking_m]
levels:
  - vehicle: tractor-semitrailer
    class: general-access combination (<= 20 m)
    level: L1
    source: nhvr-access
    where: "'Level 1: Similar to General access', L <= 20 m"
    result: agrees
  - vehicle: b-double
    class: B-double (B-double routes, <= 26 m)
    level: L2
    source: nhvr-access
    where: "'Level 2: Similar to B-double routes', L <= 26 m (class A); [tmr-qld] Table one: Level 2A, 26 m, 25 m B-double routes"
    result: agrees
  - vehicle: a-double
    class: Australian double (type I) road train (<= 36.5 m)
    level: L3
    source: nhvr-access
    where: "'Level 3: Similar to Double (Type I) road train routes', L <= 36.5 m (class A); [tmr-qld] Level 3A, 36.5 m"
    result: better
    cause: genuine
    why: >
      Ours is the Swedish A-double of Ghandriz et al. (32.05 m): semitrailers of 7.7 and 7.9 m from kingpin to
      axle centre and a short dolly; its swept path (8.2 m) meets level 2, its HSTO (0.15 m) level 1. By
      length alone (over 30 m) it would run on level-3 networks.
  - vehicle: a-triple
    class: Australian triple (type II) road train (<= 53.5 m)
    level: L4
    source: nhvr-access
    where: "'Level 4: Similar to Triple (Type II) road train routes', L <= 53.5 m (class A)"
    result: agrees

# Sources found but not read in full here: no number of theirs is used.
not_used:
  - "'Performance characteristics of the Australian heavy vehicle fleet' (NRTC, 2002), the fleet study behind the
    PBS levels: not found in the stored material. J. Edgar, H. Prem, F. Calvert, 'Applying performance standards
    to the Australian heavy vehicle fleet', 7th Int. Symp. on Heavy Vehicle Weights and Dimensions, Delft (2002),
    https://studylib.net/doc/11380623/ : abstract and introduction only (25 proposed standards tested against
    the fleet, 15 selected); no table visible"
  - "Austroads, 'PBS Level 3 and 4 Standards Review', AP-R483-15 (2015),
    https://austroads.com.au/publications/freight/ap-r483-15 : summary and contents only (section 2.1.2
    'Assessment of existing heavy vehicle fleet' not visible)"
  - "K. Kural, I. Besselink, J. Pauwelussen, H. Nijmeijer, 'Assessment of Dutch longer and heavier vehicles with
    a performance based approach and its applicability to Europe', HVTT12 (2012),
    https://studylib.net/doc/11380247/ : abstract only"
  - "J. Aurell, T. Wadman, 'Vehicle combinations based on the modular concept', NVF report 1/2007,
    https://ru.scribd.com/document/14593087/Ems : title, summary and contents only"
  - "S. Kharrazi, J. Aurell, M. Sadeghi Kati, B. Jacobson, N. Frojd, T. Asp: a paper presenting the project
    'Performance Based Standards for High Capacity Transports in Sweden' (started November 2013),
    https://studylib.net/doc/11380143/ : abstract and introduction only; M. Sadeghi Kati, 'Definitions of
    performance based characteristics for long heavy vehicle combinations', Chalmers (2013),
    https://www.scribd.com/document/366870066/176464 : title page and nomenclature only"
  - "H. Prem, A. Lambert, 'Dynamic stability of double B-double road trains', 7th Int. Symp. HVWD (2002),
    https://studylib.net/doc/11380632/ : abstract only (no numbers)"
  - "fwk20-eng/pbs-assess getBaselineResults.m, case '2-axle-semi-and-2-axle-pup' (56 t, a tractor, a
    semitrailer and a drawbar 'pup' trailer: an A-double-like combination; RA 2.93, HSTO 1.0 m, YDC 0.09,
    SRTt 0.28): read, but a single vehicle, not one like our A-double, and the file marks it 'Should check and
    redo'; quoted in docs/pbs-published.md for context only"
