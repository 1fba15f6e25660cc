# Every parameter of the scenario runner, with its default. A scenario file overrides these in its
# `params`; `artic simulate NAME --set KEY=VALUE` overrides both. SI units unless the name says.
params:
  vehicle: tractor-semitrailer   # built-in name (configs/vehicles/) or a YAML path
  model: yaw-roll                # dynamics model: yaw-roll (seed 001) or spatial (seed 000, 6-DOF bodies)
  mu: 0.8                        # road friction under every wheel (0.1 .. 0.9 in the seeds)
  mu_right: null                 # split-mu: friction under the right-hand wheels (null: mu)
  dt: 0.05                       # control and output step, s (20 Hz rows)
  substeps: 10                   # integrator substeps per dt
  duration_s: 20.0               # the run always lasts this long unless stop_on_event
  speed_kmh: 50.0                # driver's target speed; null: hold the speed reached after the throttle phase;
                                 # negative: reverse gear, starting at the route's end and backing along it
  initial_speed_kmh: null        # null: start at speed_kmh
  initial_articulation_deg: 0.0  # every coupling starts bent by this (psi_front - psi_rear, deg; positive: the trailer rear swung to the left)
  hold_steer_deg: null           # a number: the front steer is held at this angle instead of the driver's steering
  # reversing runs only (speed_kmh < 0): the rearmost unit's rear end starts at the route's end, the route's start is the dock
  start_offset_m: 0.0            # the rear end's start this far left of the route
  start_angle_deg: 0.0           # the rearmost unit's start heading off the route's
  reverse_steering: driver       # driver (front axle on the route) | lqr (artic_env/control/reverse.py: rear end to the route)
  stop_at_dock: false            # true: stop when the rear end comes within dock_reach_m of the route's start
  dock_reach_m: 0.3
  throttle_until_s: null         # full-throttle phase from t = 0 (seed 000 scenario 1)
  throttle: 1.0                  # fraction of the maximum drive torque during that phase
  grade_deg: 0.0                 # road grade, positive uphill
  camber_deg: 0.0                # road camber, positive falling to the right
  driver_preview_m: 0.0          # preview distance of the driver (seed 001: 0 m)
  driver_lateral_gain: 1.0       # k_e of the driver's lateral error term, 1/s
  driver_heading_gain: 1.0       # k_psi of the driver's heading term
  speed_gain_per_s: 3.0          # speed controller, (m/s^2) per (m/s)
  hold_steer_when_braking: false # true: the driver stops steering when the brakes go on
  brake_start_s: null            # pedal straight to the brakes at this time, s ...
  brake_start_m: null            # ... or when the front axle passes this distance along the route, m
  brake_level: 1.0               # fraction of every brake's capacity
  brake_ramp_s: 0.3              # time for the brakes to reach that level, s
  brake_on: all                  # all | tractor | trailers | none
  trailer_brakes: true           # false: the trailers' brakes do not work
  brake_factors: {}              # per wheel, e.g. {unit0_axle0R: 0.8} brakes that wheel 20 % less
  trailer_steering: unsteered    # unsteered | path-following (seed 001 section 5)
  trailer_steer_gain: 0.5        # path-following correction of the follow-point error, 1/m
  jackknife_deg: 60.0            # |articulation| counted as a jack-knife, deg
  stop_on_event: false           # true: stop at the first jack-knife or rollover
