"""ArticLaneChange-v0: the PBS / SAE J2179 / ISO 14791 single lane change at 80-88 km/h: trailer steering against
rearward amplification and high-speed transient off-tracking.

## Description
The manoeuvre of the standards: at 80 to 88 km/h the steer axle's lateral acceleration is one period of a
0.4 Hz sine of about 0.15 g (``manoeuvre_frequency_hz``), to the left or the right. It is driven
**closed-loop**: the route is the path whose lateral acceleration at the episode's speed u is that sine,
y(x) = d (tau - sin tau) / (2 pi), tau = 2 pi x / L, L = u / f, d = a / (2 pi f^2) (a lateral shift of about
1.7 m), and the driver (front-axle preview steering, ``driver_*``) follows it with the steer axle. Closed loop
rather than an open-loop sine steer because (i) the steer-axle lateral acceleration, the denominator of
rearward amplification, is then set by the path whatever the randomised tyres and loads do to the tractor's
steering response (an open-loop steer amplitude would have to be re-tuned per episode to give 0.15 g), and
(ii) the tractor ends on a straight path beside the first, so the rear units' overshoot beyond the steer
axle's final lateral position (the transient off-tracking) is defined. The driver rounds the path a little,
so the path is drawn with a peak of 0.17-0.19 g (``path_peak_g``) and the steer axle's measured peak is
0.14-0.16 g (5-95 %); its first lobe lasts 1.25 s, half a 0.4 Hz period, and the return lobe, while the
driver settles onto the new line, is about 75 % as large and slower.

Multi-articulated combinations amplify this motion towards the rear: at 0.4 Hz the A-triple's rearmost
dolly and semitrailer swing about twice as hard as the steer axle and overshoot its path by about 1.1 m.
The agent steers the steerable trailer and dolly axles to keep the rear units calm and on the path.
Default vehicle ``a-triple``; every combination with steerable trailer axles by keyword (``vehicle=...``).
Randomised per episode: speed, direction, path peak, road friction (``mu``), the semitrailers' payload (laden
with ``laden_probability``, else a ``part_load_fraction`` of it; vehicle files without ``unladen`` data get
the ``unladen_semitrailer_*`` tare) and the cornering stiffness of the tractor's and the trailers' tyres
(``tractor_cornering_scale``, ``trailer_cornering_scale``: factors on the vehicle file's normalised cornering
coefficients for wear, inflation and make). The trailers' cornering stiffness matters most: a lower one
raises both rearward amplification and off-tracking.

## Measures (PBS)
- Rearward amplification RA: peak |lateral acceleration| of the rearmost roll-coupled unit over the peak
  |lateral acceleration| of the steer axle. The rearmost roll-coupled unit is the last unit together with the
  trailers ahead of it joined by roll-stiff couplings (fifth wheels, B-links), the prime mover excluded (its
  steer axle is the reference): the dolly and last semitrailer of an A-double or A-triple, both trailers of a
  B-double, the semitrailer of a tractor-semitrailer. Its lateral acceleration is the mean of its units' CG
  lateral accelerations weighted by sprung mass x CG height. The steer axle's is the tractor's CG lateral
  acceleration plus x_steer x yaw acceleration (each sample is taken at the middle of a step: mean of the CG
  accelerations at its two ends, yaw acceleration from the change of yaw rate).
- High-speed transient off-tracking HSTO: the largest overshoot of the last axle's lateral position beyond the
  steer axle's final lateral position (the route runs along +x, so lateral is y), measured in the direction
  of the lane change; 0 if the last axle never passes it.
- Static rollover threshold SRT of the rearmost roll-coupled unit (with the prime mover when the unit rests
  on its fifth wheel, as a semitrailer does), estimated from the episode's vehicle data: the lateral
  acceleration at which its tyres' restoring moment sum(F_z T/2) is used up by the overturning moment
  a_y sum(m h) of its sprung and unsprung masses plus the lateral shift of its sprung masses rolling on their
  suspensions, g m_s h_s phi with phi = a_y m_s h_s / (K - m_s g h_s) (K the roll stiffness of its axles,
  h_s the sprung CG height above the roll centre). Tyre vertical compliance and lash are not in the model or
  the estimate: it gives 0.53 g for the laden A-triple's last dolly and semitrailer (0.53-0.65 g over the
  randomised loads), against 0.35-0.45 g typical of real laden semitrailers. In a slow ramp steer in the model
  the load transfer ratio of the group's tyres extrapolates to 1 at 0.533 g (tested); the semitrailer's own
  wheels alone would lift near 0.50 g.
## Action space
``Box(-1, 1, (n_steered_axles,))``: each steerable trailer or dolly axle's steer angle / its limit.

## Observation space
``Box(-10, 10, (n,), float32)``; U units, C couplings, S steerable trailer and dolly axles. Blocks in this
order (``task.obs_slices[name]`` is where a block sits, ``task.obs_value(obs, name)`` undoes its scale). The
route look-ahead starts from the returned state's own route projection.

n = 3U + 2C + S + 4 (default vehicle ``a-triple``: 45):

| entries | block | observation | normalisation |
|---|---|---|---|
| 1 | ``speed`` | tractor speed | / 25 m/s |
| U | ``yaw_rate`` | yaw rate of each unit | / 0.5 rad/s |
| U | ``lateral_acceleration`` | CG lateral acceleration of each unit | / g |
| C | ``articulation`` | articulation angle of each coupling | / 0.5 rad |
| C | ``articulation_rate`` | articulation rate of each coupling | / 0.5 rad/s |
| U - 1 | ``offtracking`` | off-tracking of each trailing unit's rear end from the fifth-wheel path (inside +) | / 1 m |
| S | ``trailer_steer`` | steer angle of each steered trailer axle | / its limit |
| 4 | ``route_ahead`` | the route's lateral offset 0, 10, 20, 40 m ahead of the driver's preview point, relative to the tractor's front axle in its heading frame (left +) | / 4 m |

## Rewards
Per step: - ``reward_offtracking`` x sum of squared off-tracking of the trailing units' rear ends from the
fifth-wheel path (m^2) - ``reward_amplification`` x (max(0, |a_y| of the rearmost roll-coupled unit - peak
|a_y| of the steer axle so far) / g)^2 - ``reward_effort`` x the mean squared trailer steer angle (relative to
its limit); ``reward_failure`` on jack-knife or rollover.

## Episode end
Terminates on jack-knife (``jackknife_deg``) or rollover (all wheels of one side of a unit lifted), or when
the front axle reaches the end of the route (``approach_m`` + one manoeuvre length + ``exit_m``, about 10 s);
truncated after ``max_episode_steps``. ``info`` carries, at every step, the running
``rearward_amplification`` (before the manoeuvre it divides by at least 0.02 g), ``hsto_m``,
``steer_axle_peak_g``, ``srt_g`` (the estimate above) and ``ra_limit`` (``ra_limit_per_srt`` x SRT); at the
episode's end (``final_info``) they are its results. The class attribute ``episode_metrics`` names the two the
evaluation reports. ``is_success`` follows PBS level 1: no jack-knife or rollover, RA <= 5.7 x SRT of the
rearmost roll-coupled unit and HSTO <= 0.6 m (``hsto_limit_m``). PBS rather than the Swedish proposal
(yaw-rate RA < 2.4, HSTO < 0.8 m) because RA is measured here as PBS does, on lateral acceleration, and its
limit then follows the rear unit's rollover threshold, which is what amplification endangers. With the model's
high thresholds (RA limit 3.0-3.7 for the A-triple) the unsteered A-triple fails on HSTO (about 1.1 m), not on
RA (about 2.1); the reward's amplification term still asks for less. ``info['failure']`` says what failed:
``jackknife`` or ``rollover`` (the episode ends), or at the end of the route ``hsto`` (HSTO over its limit) or
``amplification`` (RA over its limit, HSTO within); ``none`` otherwise.

## Arguments
``gymnasium.make("ArticLaneChange-v0", vehicle="a-triple", model="yaw-roll", render_mode=None, **overrides)``;
``model="spatial"`` runs seed 000's 6-DOF model; every key of ``configs/envs/ArticLaneChange-v0.yaml`` can be
overridden. A vehicle without steerable trailer axles (``car-trailer``) is refused.

## Version history
- v0, issue 10: the observation, reward and info describe the state the step returned (the route projection of
  the driver's preview point, and with it the route look-ahead and the end-of-route test, lagged one step
  before; episodes now end one step earlier); layout and sizes unchanged, so models trained before still load.
- v0, issue 12: ``reward_failure`` -300 (was -10): the unsteered A-triple's completed episodes return -25 to -209,
  so a jack-knife at -10 paid better than driving on and PPO learned to fold within a second; a harder
  manoeuvre (e.g. ``path_peak_g=[0.25, 0.35]``) needs a larger penalty still (unsteered returns reach -1,160).
- v0: first release (cosine lane change of 1.5-2.5 m/s^2 path acceleration, A-double default). Revised, id
  kept: the PBS single lane change at 0.4 Hz and 0.15 g, A-triple default with randomised payload and tyres,
  PBS rearward amplification and HSTO as success criteria (``info['max_offtracking_m']`` is still the largest
  off-tracking from the fifth-wheel path).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import dynamics as dyn
from ..dynamics.params import G, Params, build_params
from ..roads import Route
from ..vehicles import Unladen
from .base import ArticTask
from .frame import Frame, ObsBlock
from .shells import ArticEnv, ArticVectorEnv

_TAIL_M = 100.0
_LEAD_M = 80.0
_DS = 0.5
ROUTE_AHEAD_M = np.array([0.0, 10.0, 20.0, 40.0])  # observed route offset this far ahead of the preview point


@dataclass(frozen=True)
class LaneChangeFrame(Frame):
    route_offset_ahead: np.ndarray  # (N, 4) the route ROUTE_AHEAD_M ahead of the preview point, lateral to the
    # tractor's heading from its front axle centre (left +), m


def pbs_lane_change_route(approach_m: float, length_m: float, offset_m: float, exit_m: float,
                          ds: float = _DS) -> Route:
    """Straight approach, the single lane change whose lateral acceleration at constant speed u is one sine
    period (``length_m`` = u / f; lateral shift ``offset_m`` = a / (2 pi f^2), signed, positive left), straight
    exit. Built as a straight route whose samples in and after the manoeuvre are shifted sideways."""
    r = Route([{"straight": {"length_m": approach_m}}, {"straight": {"length_m": length_m}},
               {"straight": {"length_m": exit_m}}], ds=ds, tail_m=_TAIL_M, lead_m=_LEAD_M)
    x = r.xy[:, 0]
    # densify the manoeuvre so the polyline follows the curve closely (4 samples per ds)
    inside = (x > approach_m) & (x < approach_m + length_m)
    extra = np.linspace(approach_m, approach_m + length_m, int(math.ceil(4 * length_m / ds)) + 1)
    x = np.union1d(x[~inside], extra)
    tau = np.clip((x - approach_m) / length_m, 0.0, 1.0) * 2.0 * math.pi
    y = offset_m * (tau - np.sin(tau)) / (2.0 * math.pi)
    dy = offset_m / length_m * (1.0 - np.cos(tau))
    ddy = offset_m * 2.0 * math.pi / length_m ** 2 * np.sin(tau)
    r.xy = np.stack([x, y], axis=1)
    r.heading = np.arctan(dy)
    r.curvature = ddy / (1.0 + dy ** 2) ** 1.5
    d = np.hypot(*np.diff(r.xy, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(d)])
    r.s = s - s[np.searchsorted(x, 0.0)]
    r.length = float(r.s[-1] - _TAIL_M)
    r.end_xy = r.xy[np.searchsorted(r.s, r.length)]
    r.segments = [("straight", {"length_m": approach_m}), ("pbs-lane-change", {"length_m": length_m,
                                                                                "offset_m": offset_m}),
                  ("straight", {"length_m": exit_m})]
    return r


def rearmost_roll_coupled_units(params: Params) -> list[int]:
    """The last unit and the trailers ahead of it joined to it by roll-stiff couplings, prime mover excluded."""
    units = [params.n_units - 1]
    while units[0] > 1 and params.coupling_field("kroll")[0, units[0] - 1] > 0:
        units.insert(0, units[0] - 1)
    return units


def static_rollover_threshold(params: Params, units: list[int], i: int = 0) -> float:
    """Estimated static rollover threshold (g) of the roll-coupled ``units`` of environment ``i`` (see the
    module docstring: restoring moment of the tyres' static loads over the half tracks against the overturning
    moment of the masses, with the sprung masses' roll on the axles' roll stiffness)."""
    fz = dyn.static_loads(params)[i]  # (A, 2)
    axles = [a for a in range(params.n_axles) if params.axle_unit[a] in units]
    restoring = float(sum(fz[a].sum() * params.axle_field("ht")[i, a] for a in axles))
    m, ms = params.unit_field("m")[i, units], params.unit_field("ms")[i, units]
    h, hs = params.unit_field("h")[i, units], params.unit_field("hs")[i, units]
    m_unsprung = m - ms
    r_wheel = np.array([np.mean([params.axle_field("r")[i, a] for a in axles if params.axle_unit[a] == k]) for k in units])
    mh = float((ms * h).sum() + (m_unsprung * r_wheel).sum())
    msh = float((ms * hs).sum())
    K = float(sum(params.axle_field("kroll")[i, a] for a in axles)) - G * msh
    if K <= 0:
        return 0.0
    return restoring / (mh + G * msh ** 2 / K) / G


# failure kinds (info['failure']): index 0 is "none"; "hsto" and "amplification" are judged at the end of the
# route (HSTO beyond hsto_limit_m; else rearward amplification beyond ra_limit_per_srt x SRT)
LANE_CHANGE_FAILURES = ("none", "jackknife", "rollover", "hsto", "amplification")
LANE_CHANGE_FAILURE_NAMES = np.array(LANE_CHANGE_FAILURES, dtype=object)


class LaneChangeTask(ArticTask):
    env_id = "ArticLaneChange-v0"
    route_capacity = 1800
    requires_steerable_trailer_axles = True
    episode_metrics = ("rearward_amplification", "hsto_m")
    failure_kinds = LANE_CHANGE_FAILURES[1:]
    frame_cls = LaneChangeFrame
    observation_blocks = (
        ObsBlock("speed", "1", "speed", 25.0, "m/s", "tractor speed"),
        ObsBlock("yaw_rate", "U", "yaw_rate", 0.5, "rad/s", "yaw rate of each unit"),
        ObsBlock("lateral_acceleration", "U", "lateral_acceleration", G, "m/s^2",
                 "CG lateral acceleration of each unit", scale_text="/ g"),
        ObsBlock("articulation", "C", "articulation", 0.5, "rad", "articulation angle of each coupling"),
        ObsBlock("articulation_rate", "C", "articulation_rate", 0.5, "rad/s", "articulation rate of each coupling"),
        ObsBlock("offtracking", "U - 1", "offtracking", 1.0, "m",
                 "off-tracking of each trailing unit's rear end from the fifth-wheel path (inside +)", scale_text="/ 1 m"),
        ObsBlock("trailer_steer", "S", "trailer_steer", "limits", "rad",
                 "steer angle of each steered trailer axle", scale_text="/ its limit"),
        ObsBlock("route_ahead", "4", "route_offset_ahead", 4.0, "m",
                 "the route's lateral offset 0, 10, 20, 40 m ahead of the driver's preview point, relative to "
                 "the tractor's front axle in its heading frame (left +)"),
    )

    def setup(self):
        c = self.cfg
        self.limits = self.params.axle_field("smax")[:, self.trailer_steer_axles]
        self.rrcu = rearmost_roll_coupled_units(self.params)
        # for the rollover threshold the prime mover joins when the group rests on its fifth wheel (a
        # semitrailer's kingpin load and roll moment go to the tractor's axles)
        self.srt_units = ([0] if self.rrcu[0] == 1 and self.params.coupling_field("kroll")[0, 0] > 0 else []) + self.rrcu
        self.steer_x = self.params.axle_field("x")[0, self.steer_axles_tractor[0]]
        self.last_axle = self.A - 1
        self.peak = np.zeros((self.N, 2))  # steer axle, rearmost roll-coupled unit
        self.failed = np.zeros(self.N, bool)
        self.y_last_max = np.zeros(self.N)  # largest lateral position of the last axle, in the lane change's direction
        self.srt = np.zeros(self.N)
        self.weights = np.zeros((self.N, len(self.rrcu)))
        self.last_steer_axle_ay = np.zeros(self.N)
        self._srt_cache: dict = {}
        self._tare = {"mass_kg": c["unladen_semitrailer_mass_kg"], "cg_height_m": c["unladen_semitrailer_cg_height_m"]}

    @property
    def action_size(self):
        return len(self.trailer_steer_axles)

    def default_route(self):
        c = self.cfg
        return pbs_lane_change_route(c["approach_m"], 61.0, 1.4, c["exit_m"])

    # -- episode sampling --------------------------------------------------------------------
    def sample_episode(self, rng):
        c = self.cfg
        u = rng.uniform(*c["speed_kmh"]) / 3.6
        f = float(c["manoeuvre_frequency_hz"])
        a = rng.uniform(*c["path_peak_g"]) * G
        side = rng.choice([-1.0, 1.0])
        load = 1.0 if rng.random() < c["laden_probability"] else rng.uniform(*c["part_load_fraction"])
        return {"speed": u, "mu": rng.uniform(*c["mu"]), "offset": side * a / (2.0 * math.pi * f * f),
                "length": u / f, "load": round(load, 2),
                "ca_tractor": rng.uniform(*c["tractor_cornering_scale"]),
                "ca_trailer": rng.uniform(*c["trailer_cornering_scale"])}

    def make_route(self, ep):
        c = self.cfg
        return pbs_lane_change_route(c["approach_m"], float(ep["length"]), float(ep["offset"]), c["exit_m"])

    def _loaded_vehicle(self, load: float):
        """The vehicle with its semitrailers at ``load`` of their payload; units without ``unladen`` data in the
        vehicle file get the YAML's ``unladen_semitrailer_mass_kg`` and ``unladen_semitrailer_cg_height_m`` tare (semitrailers only)."""
        v = self.vehicle
        units = []
        for u in v.units:
            if u.unladen is None and u.kind == "semitrailer":
                t = self._tare
                u = dataclasses.replace(u, unladen=Unladen(
                    mass_kg=t["mass_kg"], sprung_mass_kg=t["mass_kg"] - (u.mass_kg - u.sprung_mass_kg),
                    yaw_inertia_kgm2=u.yaw_inertia_kgm2 * t["mass_kg"] / u.mass_kg,
                    roll_inertia_kgm2=u.roll_inertia_kgm2 * t["mass_kg"] / u.mass_kg, cg_height_m=t["cg_height_m"]))
            units.append(u)
        return dataclasses.replace(v, units=tuple(units)).with_load(load)

    def build_variant(self, load):
        base = build_params(self._loaded_vehicle(load), 1, model=self.model)
        self._srt_cache[load] = static_rollover_threshold(base, self.srt_units)
        return base

    def on_reset(self, idx):
        for i in idx:
            tractor = self.params.axle_unit == 0
            scale = np.where(tractor, self.ep["ca_tractor"][i], self.ep["ca_trailer"][i])
            self.params.axle_field("ca")[i, :] *= scale  # the row was just assigned from the cached variant
            self.srt[i] = self._srt_cache[round(float(self.ep["load"][i]), 3)]
        ms_h = self.params.unit_field("ms")[:, self.rrcu] * self.params.unit_field("h")[:, self.rrcu]
        self.weights[idx] = (ms_h / ms_h.sum(axis=1, keepdims=True))[idx]
        self.peak[idx] = 0.0
        self.failed[idx] = False
        self.y_last_max[idx] = -np.inf

    def reset_info(self, i):
        out = super().reset_info(i)
        out.update({"load": float(self.ep["load"][i]), "srt_g": float(self.srt[i]),
                    "path_peak_g": abs(float(self.ep["offset"][i])) * 2.0 * math.pi
                    * self.cfg["manoeuvre_frequency_hz"] ** 2 / G})
        return out

    # -- stepping ----------------------------------------------------------------------------
    def frame_fields(self, base, prev, reset):
        st, proj = base["state"], base["preview"]
        ahead = np.stack([self.routes.at(proj.s + d)[0] for d in ROUTE_AHEAD_M], axis=1)
        c, s = np.cos(st.yaw[:, 0]), np.sin(st.yaw[:, 0])
        rel = ahead - base["geo"]["axle"][:, 0][:, None, :]
        return {"route_offset_ahead": -s[:, None] * rel[..., 0] + c[:, None] * rel[..., 1]}

    def apply_action(self, a):
        drive, brake = self.driver.speed(self.state, self.ep["speed"])
        inputs = dyn.Inputs(np.zeros((self.N, self.A)), drive, brake)
        inputs.steer[:, self.steer_axles_tractor] = self.frame.driver_steer[:, None]
        inputs.steer[:, self.trailer_steer_axles] = a * self.limits
        return inputs

    def lateral_accelerations(self, prev, frame):
        """(steer axle, rearmost roll-coupled unit) lateral accelerations at the middle of the step from frame
        ``prev`` to ``frame``, m/s^2."""
        ay_mid = 0.5 * (frame.lateral_acceleration + prev.lateral_acceleration)
        a_steer = ay_mid[:, 0] + self.steer_x * (frame.yaw_rate[:, 0] - prev.yaw_rate[:, 0]) / self.dt
        a_rear = (self.weights * ay_mid[:, self.rrcu]).sum(axis=1)
        return a_steer, a_rear

    def evaluate(self, prev, frame, info):
        c = self.cfg
        a_steer, a_rear = self.lateral_accelerations(prev, frame)
        self.last_steer_axle_ay = a_steer
        self.peak[:, 1] = np.maximum(self.peak[:, 1], np.abs(a_rear))
        excess = np.maximum(np.abs(a_rear) - np.maximum(self.peak[:, 0], np.abs(a_steer)), 0.0) / G
        self.peak[:, 0] = np.maximum(self.peak[:, 0], np.abs(a_steer))
        side = np.sign(self.ep["offset"])
        axle_y = frame.geo["axle"][..., 1]
        self.y_last_max = np.maximum(self.y_last_max, side * axle_y[:, self.last_axle])
        hsto = np.maximum(self.y_last_max - side * axle_y[:, 0], 0.0)
        fail = frame.jackknife | frame.rollover.any(axis=1)
        self.failed |= fail
        steer = frame.trailer_steer / self.limits
        reward = (-c["reward_offtracking"] * (frame.offtracking ** 2).sum(axis=1)
                  - c["reward_amplification"] * excess ** 2
                  - c["reward_effort"] * np.mean(np.square(steer), axis=-1)
                  + np.where(fail, c["reward_failure"], 0.0))
        ra = self.peak[:, 1] / np.maximum(self.peak[:, 0], 0.02 * G)  # floored: meaningful before the manoeuvre
        ra_limit = c["ra_limit_per_srt"] * self.srt
        info["rearward_amplification"] = ra
        info["hsto_m"] = hsto
        info["steer_axle_peak_g"] = self.peak[:, 0] / G
        info["srt_g"] = self.srt.copy()
        info["ra_limit"] = ra_limit
        done = frame.front_s >= self.routes.length
        success = ~self.failed & (ra <= ra_limit) & (hsto <= c["hsto_limit_m"])
        # what failed: a jack-knife or rollover ends the episode; at the end of the route, a pass/fail criterion
        kind = np.zeros(self.N, np.int64)
        end = done & ~success & ~fail
        kind[end & (ra > ra_limit)] = LANE_CHANGE_FAILURES.index("amplification")
        kind[end & (hsto > c["hsto_limit_m"])] = LANE_CHANGE_FAILURES.index("hsto")
        kind[frame.rollover.any(axis=1)] = LANE_CHANGE_FAILURES.index("rollover")
        kind[frame.jackknife] = LANE_CHANGE_FAILURES.index("jackknife")
        info["failure"] = LANE_CHANGE_FAILURE_NAMES[kind]
        return reward, fail | done, success


class ArticLaneChangeEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = LaneChangeTask


class ArticLaneChangeVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = LaneChangeTask
