"""ArticBrakeBend-v0: jack-knife avoidance while braking hard in a bend.

## Description
A combination (default ``tractor-semitrailer``) drives into a bend and, at a random point in it, the
driver stands on the brakes: the pedal goes straight to the full capacity of every brake within
``brake_ramp_s`` (seed 000 section VI; the Swedish PBS "braking stability in a turn", which brakes from
80 km/h entering a bend of about 200 m radius and allows about 4 m of lateral deviation). Radius (150 to
400 m), entry speed (60 to 90 km/h, capped so that the bend uses at most a fraction drawn from 50 to 80 %
of the road friction laterally) and road friction (0.2 to 0.9) are randomised, and so are the brakes, in
the ways a fleet's differ (with defects far more frequent than at a roadside check: the task is about the
vehicles that get into trouble):

- each axle's brake capacity is its vehicle data's (sized for the laden vehicle) times a per-episode
  factor, not proportional to the load: trailers are empty, part-laden or laden (``load_fractions``),
  so an empty trailer's brakes lock early;
- steer-axle brakes limited or disconnected (``steer_brake_factor`` from 0), drive-axle bias
  (``drive_brake_factor`` up to 1.4);
- each trailing unit's brakes normal, weak (``trailer_brake_weak_probability``) or failed
  (``trailer_brake_failure_probability``);
- a working ABS only on some units (``tractor_abs_probability``, ``trailer_abs_probability``): on a unit
  without one the plain driver locks the wheels; a working ABS releases an axle whose most-slipping wheel
  passes ``abs_slip_target``.

Locking the drive axle jack-knifes the combination, locking the trailer axles swings the trailer,
locking the steer axle ploughs it off the road. The agent is a stability controller on top of whatever
ABS works: it corrects the driver's steering and modulates the brakes of each axle group.

## Action space
``Box(-1, 1, (U + 2,))`` for U units (4 for the tractor-semitrailer):

| index | meaning | scaling |
|---|---|---|
| 0 | steer correction added to the driver's front steer angle | x ``steer_correction_max_deg`` |
| 1 | brake modulation, tractor steer axle(s) | brake = demand x clip(1 + a, 0, 1) |
| 2 | brake modulation, tractor drive axle(s) | as above |
| 3 ... | brake modulation, the axles of each trailing unit | as above |

Zero action is the plain driver (no assistance beyond the vehicle's own ABS, where it works). Finite
out-of-range actions are clipped; NaN or infinite actions raise ValueError.

## Observation space
``Box(-10, 10, (n,), float32)``, on-board signals only (no road friction, no brake factors); G = U + 1 brake
groups (the tractor's steer axles, its other axles, each trailing unit). Blocks in this order
(``task.obs_slices[name]`` is where a block sits, ``task.obs_value(obs, name)`` undoes its scale). Every block
describes the state just returned: the lane and heading errors and the curvature look-ahead come from that
state's route projection, and the driver's brake level and steer command are those he derives from it (the
next step applies them, with the agent's action).

n = U + 2C + G + 12 (default vehicle ``tractor-semitrailer``: 19):

| entries | block | observation | normalisation |
|---|---|---|---|
| 1 | ``speed`` | tractor longitudinal speed | / 25 m/s |
| 1 | ``lateral_speed`` | tractor lateral speed | / 2 m/s |
| U | ``yaw_rate`` | yaw rate of each unit | / 0.5 rad/s |
| C | ``articulation`` | articulation angle of each coupling | / 0.5 rad |
| C | ``articulation_rate`` | articulation rate of each coupling | / 0.5 rad/s |
| G | ``group_slip`` | mean wheel slip of each brake group, (omega R - u) / max(u, 0.5 m/s): -1 locked | as is, clipped to +-1.5 |
| 1 | ``lane_error`` | lateral error of the driver's preview point from the lane centre (left +) | / ``lane_half_width_m`` |
| 1 | ``heading_error`` | route heading at the preview point minus the tractor's yaw | / 0.2 rad |
| 4 | ``curvature_ahead`` | route curvature 0, 10, 20, 40 m ahead of the driver's preview point | x 100 m |
| 1 | ``brake_demand`` | the driver's brake level (0..1) from this state | as is |
| 1 | ``driver_steer`` | the driver's front steer command from this state | / 0.2 rad |
| 2 | ``acceleration`` | tractor longitudinal and lateral acceleration | / g |

## Rewards
Per step: ``reward_speed`` x speed shed (m/s), minus ``reward_lane`` x (lane error / half width)^2,
minus ``reward_articulation`` x ((|articulation| - soft) / soft)^2 beyond ``soft_articulation_deg``,
minus ``reward_time`` per step while braking (the speed shed adds up to the same whatever the stopping
distance; this term makes shorter stops worth more), minus ``reward_steer`` x (steer correction / its maximum)^2
(the steering effort; 0 by default, set for training in ``configs/agents/ppo.yaml``: without it PPO learned to
weave, full corrections from side to side); ``reward_success`` on success, ``reward_failure`` on failure (-10;
PPO trains with -20, ``configs/agents/ppo.yaml``).

## Starting state
In line on the straight approach at the entry speed, ``approach_m`` before the bend.

## Episode end
Success: the tractor below ``success_speed_kmh`` (its CG speed, forward and sideways) after braking, with no failure. Failure terminates the
episode; ``info['failure']`` says what happened. Two signals tell a jack-knife from a trailer swing:
which unit's axles are sliding (an axle group is locked when its mean wheel slip is below
``locked_slip``) and which unit's heading has left the route's heading at its own position
(``info['yaw_departure_deg']``, the integral of the unit's yaw rate minus the path's). For the coupling
that folds most, with its *front* unit (the tractor for the first coupling) and its *rear* unit:

- ``jackknife``: the front unit rotates into the one behind it. Either |articulation| beyond
  ``jackknife_deg`` (15 degrees: the steady articulation of these bends is below 4 degrees; the bodies
  meet near 90) with the front unit's rear axles (the tractor's drive group) locked and the rear unit's
  not; or any unit's CG or rear end beyond ``max_lateral_deviation_m`` while the articulation is still
  below the limit, with the tractor's rear sliding out the same way under a steer axle that still grips
  and the front unit's heading departing more.
- ``trailer_swing``: the rear unit swings out: articulation beyond ``jackknife_deg`` with its axle
  group locked and the front unit's rear axles not; or off the road (as above) with the rear unit's
  axles sliding, the front unit's rear axles not, and the rear unit's heading departing more (a swinging
  trailer's rear end reaches the road edge before the articulation reaches 15 degrees, because it drags
  the tractor round with it).
- at the articulation limit with both or neither group locked, the unit whose heading departed more is
  the one that rotated (front: ``jackknife``, rear: ``trailer_swing``). On seeds 0-999 with the plain
  driver the drive group was locked in every jack-knife and the trailer group in 99 % of the trailer
  swings; the rotating unit's heading had departed 12-17 degrees from the route on average, the other's
  about 3. The spin went either way round (not always into the bend), so the sign of the articulation
  relative to the bend is not used.
- ``plough_out``: any unit's CG or rear end further than ``max_lateral_deviation_m`` (4 m, the Swedish
  PBS limit) from the lane centre with the articulation below ``jackknife_deg`` and no single unit
  rotating away as above: the steer axle locked (it ploughs straight on), every axle locked (it slides
  off as a whole) or too fast for the bend.
- ``rollover``: every wheel of one side of a unit has lifted (``artic_env.metrics.rollover_flags``),
  whatever else happened.

Truncated after ``max_episode_steps`` (400, 20 s). ``info['is_success']``, ``info['failure']`` (none,
jackknife, trailer_swing, plough_out, rollover), ``info['yaw_departure_deg']`` (U,),
``info['lateral_deviation_m']`` and ``info['max_lateral_deviation_m']`` (largest over the units and
over the episode so far), ``info['stop_distance_m']`` (at success, from where the driver braked; -1 before),
``info['brake_level']`` (the driver's level applied during the step).
``reset`` returns the episode's parameters in its info (speed, mu, load fraction, radius, brake factors,
working ABS per unit).

## Arguments
``gymnasium.make("ArticBrakeBend-v0", vehicle="tractor-semitrailer", model="yaw-roll", render_mode=None,
**overrides)``; ``model="spatial"`` runs seed 000's 6-DOF model; every key of
``configs/envs/ArticBrakeBend-v0.yaml`` can be overridden, e.g. ``mu=[0.3, 0.3]``,
``load_fractions=[1.0], load_probabilities=[1.0]``, ``tractor_abs_probability=1.0``.

## Version history
- v0, issue 10: the observation, reward and info describe the state the step returned (the route projection of
  the driver's preview point, and with it the lane and heading errors, the curvature look-ahead, the driver's
  brake level and steer command and the stop distance, lagged one step before); layout and sizes unchanged, so
  models trained before still load.
- v0 (issue 9): the episode no longer ends at the first lane exit (1.75 m, before any articulation
  could grow: the plain driver never jack-knifed and EBS succeeded in 98-99 %) but at the Swedish PBS
  4 m deviation; failures are classified as jackknife / trailer_swing / plough_out / rollover by
  locked axle groups and yaw departure (``left_lane`` is no longer reported here); ``jackknife_deg`` 30 -> 15; braking randomised as fleets
  brake (per-axle capacity factors, part loads, weak or failed trailer brakes, ABS only on some units;
  ``laden_probability`` replaced by ``load_fractions`` / ``load_probabilities``); entry speed 60-90 km/h
  at 50-80 % lateral friction use; the reward gains ``reward_time`` per braking step. The observation
  and action layouts are unchanged (shipped models load, but were trained on the first release and no
  longer match the task).
- v0 (first release).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import dynamics as dyn
from ..dynamics.common import wrap_angle, wrap_angle_fast
from ..dynamics.params import G
from ..roads import Route
from .base import FAILURE_NAMES, FAILURES, ArticTask
from .frame import BRAKING_MOTION_BLOCKS, LANE_BLOCKS, Frame, ObsBlock
from .kernels import DEG, npclip, npmax, npmin, speed_control
from .shells import ArticEnv, ArticVectorEnv

CURVATURE_AHEAD_M = np.array([0.0, 10.0, 20.0, 40.0])  # observed curvature this far ahead of the preview point
JACKKNIFE, TRAILER_SWING, PLOUGH_OUT, ROLLOVER = (FAILURES.index(k) for k in
                                                  ("jackknife", "trailer_swing", "plough_out", "rollover"))


def brake_groups(task) -> list[np.ndarray]:
    """Axle masks: tractor steerable axles, tractor other axles, then each trailing unit."""
    p = task.params
    steer = np.array([p.axle_unit[a] == 0 and a in task.steer_axles_tractor for a in range(task.A)])
    drive = np.array([p.axle_unit[a] == 0 and a not in task.steer_axles_tractor for a in range(task.A)])
    groups = [steer, drive] + [p.axle_unit == i for i in range(1, task.U)]
    return groups


@dataclass(frozen=True)
class BrakeBendFrame(Frame):
    group_slip: np.ndarray  # (N, G) mean wheel slip of each brake group
    curvature_ahead: np.ndarray  # (N, 4) route curvature CURVATURE_AHEAD_M ahead of the preview point, 1/m
    brake_t0: np.ndarray  # (N,) time the driver started braking, s (NaN before)
    pedal: np.ndarray  # (N,) the driver's brake level from this state (applied in the next step), 0..1
    lateral_deviation: np.ndarray  # (N,) largest |offset from the lane centre| of the units' CGs and rear ends, m
    yaw_departure: np.ndarray  # (N, U) each unit's yaw minus the route heading nearest its CG, wrapped, rad

    @property
    def braking(self) -> np.ndarray:
        return ~np.isnan(self.brake_t0)


class BrakeBendTask(ArticTask):
    env_id = "ArticBrakeBend-v0"
    route_capacity = 1600
    # what agents/evaluate.py reports: the failure kinds of info['failure'], and final-info keys averaged over
    # episodes (stop_distance_m is reported separately, over successful stops)
    failure_kinds = ("jackknife", "trailer_swing", "plough_out", "rollover")
    episode_metrics = ("max_lateral_deviation_m",)
    frame_unit_lane_errors = True  # lateral deviation / lane exits of every unit
    frame_curvature_ahead = (tuple(CURVATURE_AHEAD_M), False)  # ahead of the preview point
    frame_cls = BrakeBendFrame
    observation_blocks = BRAKING_MOTION_BLOCKS + (
        ObsBlock("group_slip", "G", "group_slip", 1.0, "", "mean wheel slip of each brake group, (omega R - u) / "
                 "max(u, 0.5 m/s): -1 locked", clip=1.5),
    ) + LANE_BLOCKS + (
        ObsBlock("curvature_ahead", "4", "curvature_ahead", 1.0, "1/m",
                 "route curvature 0, 10, 20, 40 m ahead of the driver's preview point", gain=100.0),
        ObsBlock("brake_demand", "1", "pedal", 1.0, "", "the driver's brake level (0..1) from this state"),
        ObsBlock("driver_steer", "1", "driver_steer", 0.2, "rad",
                 "the driver's front steer command from this state"),
        ObsBlock("acceleration", "2", "tractor_acceleration", G, "m/s^2",
                 "tractor longitudinal and lateral acceleration", scale_text="/ g"),
    )

    def setup(self):
        c = self.cfg
        loads, probs = np.asarray(c["load_fractions"], float), np.asarray(c["load_probabilities"], float)
        if loads.ndim != 1 or loads.shape != probs.shape or loads.size == 0 or (loads < 0).any() or (loads > 1).any() \
                or (probs < 0).any() or not math.isclose(probs.sum(), 1.0, abs_tol=1e-6):
            raise ValueError(f"{self.env_id}: load_fractions (each 0..1) and load_probabilities (summing to 1) "
                             f"must be lists of one length, got {c['load_fractions']!r} and {c['load_probabilities']!r}")
        for k in ("trailer_brake_weak_probability", "trailer_brake_failure_probability", "tractor_abs_probability",
                  "trailer_abs_probability"):
            if not 0.0 <= c[k] <= 1.0:
                raise ValueError(f"{self.env_id}: {k} must be within 0..1, got {c[k]!r}")
        if c["trailer_brake_weak_probability"] + c["trailer_brake_failure_probability"] > 1.0:
            raise ValueError(f"{self.env_id}: trailer_brake_weak_probability + trailer_brake_failure_probability "
                             "must not exceed 1")
        for k in ("steer_brake_factor", "drive_brake_factor", "trailer_brake_factor", "trailer_brake_weak_factor"):
            if c[k][0] < 0.0:
                raise ValueError(f"{self.env_id}: {k} must not be negative, got {c[k]!r}")
        for k, lo, hi in (("locked_slip", -1.0, 0.0), ("abs_slip_target", -1.0, 0.0)):
            if not lo < c[k] < hi:
                raise ValueError(f"{self.env_id}: {k} must be within {lo}..{hi} (a braking wheel slip), got {c[k]!r}")
        if c["abs_gain"] <= 0.0 or c["max_lateral_deviation_m"] <= 0.0:
            raise ValueError(f"{self.env_id}: abs_gain and max_lateral_deviation_m must be positive")
        if not 0.0 < c["jackknife_deg"] < 90.0:
            raise ValueError(f"{self.env_id}: jackknife_deg must be within 0..90, got {c['jackknife_deg']!r}")
        self._loads, self._load_p = loads, probs / probs.sum()
        self.groups = brake_groups(self)
        self.G = len(self.groups)
        self.group_of_axle = np.zeros(self.A, np.int64)
        for g, m in enumerate(self.groups):
            self.group_of_axle[m] = g
        self.failure = np.zeros(self.N, np.int64)
        self.abs_m = np.ones((self.N, self.A))  # the vehicle's own ABS: brake multiplier per axle
        self.abs_axle = np.zeros((self.N, self.A), bool)  # axles with working ABS in this episode
        self.max_dev = np.zeros(self.N)

    @property
    def action_size(self):
        return 1 + self.G

    def dims(self):
        return {**super().dims(), "G": self.G}

    def default_route(self):
        return Route([{"straight": {"length_m": 40.0}}, {"arc": {"radius_m": 200.0, "angle_deg": 90.0}}],
                     ds=0.5, tail_m=100.0, lead_m=80.0)

    def sample_episode(self, rng):
        c = self.cfg
        R = rng.uniform(*c["radius_m"])
        side = rng.choice([-1.0, 1.0])
        mu = rng.uniform(*c["mu"])
        v_cap = math.sqrt(rng.uniform(*c["entry_lateral_mu_fraction"]) * mu * G * R)
        speed = min(rng.uniform(*c["speed_kmh"]) / 3.6, v_cap)
        load = float(self._loads[rng.choice(self._loads.size, p=self._load_p)])
        T = self.U - 1
        trailer = rng.uniform(*c["trailer_brake_factor"], size=T)
        u = rng.random(T)
        weak = u < c["trailer_brake_weak_probability"]
        failed = (u >= c["trailer_brake_weak_probability"]) & \
            (u < c["trailer_brake_weak_probability"] + c["trailer_brake_failure_probability"])
        trailer = np.where(weak, rng.uniform(*c["trailer_brake_weak_factor"], size=T), trailer)
        trailer = np.where(failed, 0.0, trailer)
        abs_units = np.concatenate([[rng.random() < c["tractor_abs_probability"]],
                                    rng.random(T) < c["trailer_abs_probability"]]).astype(float)
        return {"radius": R, "side": side, "mu": mu, "speed": speed, "load": load,
                "steer_brake": rng.uniform(*c["steer_brake_factor"]),
                "drive_brake": rng.uniform(*c["drive_brake_factor"]),
                "trailer_brake": trailer, "abs": abs_units,
                "brake_at_m": c["approach_m"] + rng.uniform(*c["brake_after_entry_m"])}

    def make_route(self, ep):
        R = float(ep["radius"])
        ang = min(math.degrees(420.0 / R), 170.0) * float(ep["side"])
        return Route([{"straight": {"length_m": self.cfg["approach_m"]}}, {"arc": {"radius_m": R, "angle_deg": ang}}],
                     ds=0.5, tail_m=100.0, lead_m=80.0)

    def brake_factors(self, idx) -> np.ndarray:
        """Each axle's brake capacity relative to its vehicle data (len(idx), A) for this episode."""
        p, ep = self.params, self.ep
        f = np.ones((len(idx), self.A))
        unit = p.axle_unit
        f[:, self.groups[0]] = ep["steer_brake"][idx, None]
        f[:, self.groups[1]] = ep["drive_brake"][idx, None]
        for a in range(self.A):
            if unit[a] >= 1:
                f[:, a] = ep["trailer_brake"][idx, unit[a] - 1]
        return f

    def on_reset(self, idx):
        self.failure[idx] = 0
        self.max_dev[idx] = 0.0
        # brake capacity per axle: the vehicle data's (sized for the laden vehicle) times the episode's factors;
        # reset_envs has just copied the unscaled row in, so this does not accumulate
        self.params.axle_field("tbmax")[idx, :] *= self.brake_factors(idx)
        self.abs_m[idx] = 1.0
        self.abs_axle[idx] = self.ep["abs"][idx][:, self.params.axle_unit] > 0.5

    def reset_info(self, i):
        ep = self.ep
        return {"speed_kmh": float(self.state.vel[i, 0, 0] * 3.6), "mu": float(ep["mu"][i]),
                "load_fraction": float(ep["load"][i]), "radius_m": float(ep["radius"][i]),
                "steer_brake_factor": float(ep["steer_brake"][i]), "drive_brake_factor": float(ep["drive_brake"][i]),
                "trailer_brake_factor": ep["trailer_brake"][i].tolist(),
                "abs": [bool(x > 0.5) for x in ep["abs"][i]]}

    def frame_fields(self, base, prev, reset):
        st = base["state"]
        slip = base["wheel_slip"].reshape(self.N, self.A, 2).mean(axis=2)  # (N, A)
        # the driver brakes from where the front axle passes brake_at_m: the pedal ramps to every brake's
        # capacity in brake_ramp_s
        t0 = np.full(self.N, np.nan) if prev is None else np.where(reset, np.nan, prev.brake_t0)
        t0 = np.where(np.isnan(t0) & (base["front_s"] >= self.ep["brake_at_m"]), st.t, t0)
        braking = ~np.isnan(t0)
        elapsed = st.t - np.where(braking, t0, 0.0)  # (the value where not braking is unused)
        seg = base["unit_route_index"][:, 0::2]  # route segments nearest the units' CGs
        return {
            "group_slip": np.stack([slip[:, m].mean(axis=1) for m in self.groups], axis=1),
            "curvature_ahead": self.routes.curvature_at(base["preview"].s[:, None] + CURVATURE_AHEAD_M[None, :],
                                                        base["preview"].index),
            "brake_t0": t0,
            "pedal": np.where(braking, np.clip(elapsed / self.cfg["brake_ramp_s"], 0, 1), 0.0),
            "lateral_deviation": np.abs(base["unit_lane_error"]).max(axis=1),
            "yaw_departure": wrap_angle(st.yaw - np.take_along_axis(self.routes.heading, seg, axis=1)),
        }

    def apply_action(self, a):
        st, p, c, f = self.state, self.params, self.cfg, self.frame
        steer = np.zeros((self.N, self.A))
        steer[:, self.steer_axles_tractor] = (f.driver_steer + a[:, 0] * math.radians(c["steer_correction_max_deg"]))[:, None]
        drive, service = self.driver.speed(st, self.ep["speed"])
        mod = np.clip(1.0 + a[:, 1:], 0.0, 1.0)[:, self.group_of_axle]  # (N, A)
        # the vehicle's own ABS (where it works): releases an axle whose wheels slip beyond the target
        braking = f.braking
        slip = st.tyre[..., dyn.T_SLIP].min(axis=2)
        self.abs_m = np.where(self.abs_axle & braking[:, None],
                              np.clip(self.abs_m + c["abs_gain"] * (slip - c["abs_slip_target"]), 0.0, 1.0), 1.0)
        demand = f.pedal[:, None] * p.axle_field("tbmax")[:, :] * self.abs_m * mod
        return dyn.Inputs(steer, np.where(braking, 0.0, drive), np.where(braking[:, None, None], demand[:, :, None], service))

    def classify(self, frame: BrakeBendFrame) -> np.ndarray:
        """Failure code per environment (index into FAILURES), 0 while none; see the module docstring."""
        c = self.cfg
        fail = np.zeros(self.N, np.int64)
        off_road = frame.lateral_deviation > c["max_lateral_deviation_m"]
        if self.C:
            art = np.abs(frame.articulation)
            over = art.max(axis=1) > math.radians(c["jackknife_deg"])
            j = art.argmax(axis=1)  # the coupling that folds most
            dep = np.abs(frame.yaw_departure)
            rows = np.arange(self.N)
            # the axle groups that carry coupling j's two units: the front unit's rear axles (the tractor's
            # drive group for j = 0, else the unit's group) and the rear unit's
            locked = frame.group_slip < c["locked_slip"]
            front_g = np.where(j == 0, 1, j + 1)
            front_slides, rear_slides = locked[rows, front_g], locked[rows, j + 2]
            front_turns = dep[rows, j] >= dep[rows, j + 1]  # the front unit's heading left the route's more
            front_leads = np.where(front_slides != rear_slides, front_slides, front_turns)
            fail[over] = np.where(front_leads[over], JACKKNIFE, TRAILER_SWING)
            # off the road before the articulation limit: a unit rotating away on its own sliding axles took
            # it there (the tractor's rear sliding out under a steer axle that still grips: jack-knife; the
            # trailer's axles sliding under a tractor that still holds: trailer swing); otherwise it ploughed
            exit_ = off_road & ~over
            steer_grips = (j > 0) | ~locked[:, 0]
            fail[exit_] = PLOUGH_OUT
            fail[exit_ & front_slides & ~rear_slides & front_turns & steer_grips] = JACKKNIFE
            fail[exit_ & rear_slides & ~front_slides & ~front_turns] = TRAILER_SWING
        else:
            fail[off_road] = PLOUGH_OUT
        fail[frame.rollover.any(axis=1)] = ROLLOVER
        return fail

    def evaluate(self, prev, frame, info):
        c = self.cfg
        half = c["lane_half_width_m"]
        self.max_dev = np.maximum(self.max_dev, frame.lateral_deviation)
        fail = self.classify(frame)
        braking = prev.braking  # the driver braked during this step
        success = braking & (np.hypot(frame.speed, frame.lateral_speed) * 3.6 < c["success_speed_kmh"]) & (fail == 0)
        du = np.maximum(prev.speed - frame.speed, 0.0)
        art = np.abs(info["articulation_deg"]).max(axis=1) if self.C else np.zeros(self.N)
        soft = c["soft_articulation_deg"]
        reward = (c["reward_speed"] * du - c["reward_lane"] * (frame.lane_error / half) ** 2
                  - np.where(braking, c["reward_time"], 0.0)
                  - c["reward_articulation"] * (np.maximum(art - soft, 0.0) / soft) ** 2
                  + np.where(success, c["reward_success"], 0.0) + np.where(fail > 0, c["reward_failure"], 0.0))
        if c["reward_steer"]:
            reward = reward - c["reward_steer"] * self.action[:, 0] ** 2  # the step's clipped action (step)
        info["failure"] = FAILURE_NAMES[fail]
        info["brake_level"] = prev.pedal.copy()  # applied during this step
        info["yaw_departure_deg"] = np.degrees(frame.yaw_departure)
        info["lateral_deviation_m"] = frame.lateral_deviation.copy()
        info["max_lateral_deviation_m"] = self.max_dev.copy()
        info["stop_distance_m"] = np.where(success, frame.front_s - self.ep["brake_at_m"], -1.0)  # -1 until stopped
        return reward, (fail > 0) | success, success


    # -- compiled twins of frame_fields, apply_action and evaluate (same numbers; see kernels.py) ------------
    def setup_compiled(self):
        c = self.cfg
        self._group_size = np.array([m.sum() for m in self.groups], float)
        self._steer_axle_mask = np.isin(np.arange(self.A), self.steer_axles_tractor)
        self._eval_cfg = np.array([c["lane_half_width_m"], c["success_speed_kmh"], c["soft_articulation_deg"],
                                   c["reward_speed"], c["reward_lane"], c["reward_time"], c["reward_articulation"],
                                   c["reward_success"], c["reward_failure"], c["max_lateral_deviation_m"],
                                   math.radians(c["jackknife_deg"]), c["locked_slip"]])

    def frame_fields_compiled(self, base, prev, reset, rows, partial):
        N, U = self.N, self.U
        keep = (lambda name, shape: getattr(prev, name).copy()) if partial else (lambda name, shape: np.empty(shape))
        out = {"group_slip": keep("group_slip", (N, self.G)), "curvature_ahead": base.pop("curvature_ahead"),
               "brake_t0": keep("brake_t0", N), "pedal": keep("pedal", N),
               "lateral_deviation": keep("lateral_deviation", N), "yaw_departure": keep("yaw_departure", (N, U))}
        st = base["state"]
        _frame_fields_rows(rows, reset, prev is not None, prev.brake_t0 if prev is not None else st.t, st.t,
                           base["front_s"], self.ep["brake_at_m"], float(self.cfg["brake_ramp_s"]), base["wheel_slip"],
                           self.group_of_axle, self._group_size, base["unit_lane_error"], base["unit_route_index"],
                           st.yaw, self.routes.heading, out["group_slip"], out["brake_t0"], out["pedal"],
                           out["lateral_deviation"], out["yaw_departure"])
        return out

    def apply_action_compiled(self, a):
        st, p, c, f, d = self.state, self.params, self.cfg, self.frame, self.driver
        N, A = self.N, self.A
        steer, drive, brake = np.empty((N, A)), np.empty(N), np.empty((N, A, 2))
        speed_control(st.vel, self.ep["speed"], float(d.gains.speed_gain_per_s), float(d.gains.shift_speed),
                      d.mass, d.drive_R, d.static_fz, p.axle_field("r"), p.axle_field("tbmax"), G, drive, brake)
        _brake_inputs(a, f.driver_steer, f.brake_t0, f.pedal, math.radians(c["steer_correction_max_deg"]),
                      self._steer_axle_mask, self.group_of_axle, st.tyre[..., dyn.T_SLIP], self.abs_axle, self.abs_m,
                      float(c["abs_gain"]), float(c["abs_slip_target"]), p.axle_field("tbmax"), steer, drive, brake)
        return dyn.Inputs(steer, drive, brake)

    def evaluate_compiled(self, prev, frame, info):
        N = self.N
        reward, fail, success = np.empty(N), np.empty(N, np.int64), np.empty(N, bool)
        dep_deg, stop = np.empty((N, self.U)), np.empty(N)
        _evaluate(frame.lateral_deviation, frame.articulation, frame.yaw_departure, frame.group_slip, frame.rollover,
                  frame.speed, frame.lateral_speed, frame.lane_error, frame.front_s, prev.brake_t0, prev.speed,
                  info["articulation_deg"], self.ep["brake_at_m"], self._eval_cfg, self.max_dev, reward, fail,
                  success, dep_deg, stop)
        if self.cfg["reward_steer"]:
            reward -= self.cfg["reward_steer"] * self.action[:, 0] ** 2
        info["failure"] = FAILURE_NAMES[fail]
        info["brake_level"] = prev.pedal.copy()
        info["yaw_departure_deg"] = dep_deg
        info["lateral_deviation_m"] = frame.lateral_deviation.copy()
        info["max_lateral_deviation_m"] = self.max_dev.copy()
        info["stop_distance_m"] = stop
        return reward, (fail > 0) | success, success


@njit(cache=True, error_model="numpy")
def _frame_fields_rows(rows, reset, has_prev, prev_t0, t, front_s, brake_at, ramp, wheel_slip, group_of_axle,
                       group_size, unit_lat, unit_idx, yaw, route_heading, group_slip, t0_out, pedal, lat_dev, yaw_dep):
    """``BrakeBendTask.frame_fields`` of environments ``rows`` (the curvature ahead comes with the common frame)."""
    G = group_size.shape[0]
    A = group_of_axle.shape[0]
    U = yaw.shape[1]
    for r in range(rows.shape[0]):
        n = rows[r]
        for g in range(G):
            acc = 0.0
            first = True
            for a in range(A):
                if group_of_axle[a] == g:
                    m = (wheel_slip[n, 2 * a] + wheel_slip[n, 2 * a + 1]) / 2.0
                    acc = m if first else acc + m
                    first = False
            group_slip[n, g] = acc / group_size[g]
        t0 = np.nan if (not has_prev or reset[n]) else prev_t0[n]
        if np.isnan(t0) and front_s[n] >= brake_at[n]:
            t0 = t[n]
        t0_out[n] = t0
        pedal[n] = 0.0 if np.isnan(t0) else npclip((t[n] - t0) / ramp, 0.0, 1.0)
        dev = 0.0
        for m in range(unit_lat.shape[1]):
            dev = abs(unit_lat[n, m]) if m == 0 else npmax(dev, abs(unit_lat[n, m]))
        lat_dev[n] = dev
        for i in range(U):
            yaw_dep[n, i] = wrap_angle_fast(yaw[n, i] - route_heading[n, unit_idx[n, 2 * i]])


@njit(cache=True, error_model="numpy")
def _brake_inputs(act, driver_steer, brake_t0, pedal, steer_gain, steer_axle, group_of_axle, slip, abs_axle, abs_m,
                  abs_gain, abs_target, tbmax, steer, drive, brake):
    """``BrakeBendTask.apply_action`` after the driver's speed control (``drive`` and ``brake`` hold its
    torques and are overwritten where the driver brakes); the vehicle's ABS multipliers ``abs_m`` in place."""
    N, A = steer.shape
    for n in range(N):
        braking = not np.isnan(brake_t0[n])
        sd = driver_steer[n] + act[n, 0] * steer_gain
        for a in range(A):
            steer[n, a] = sd if steer_axle[a] else 0.0
            mod = npclip(1.0 + act[n, 1 + group_of_axle[a]], 0.0, 1.0)
            if abs_axle[n, a] and braking:
                s = npmin(slip[n, a, 0], slip[n, a, 1])
                abs_m[n, a] = npclip(abs_m[n, a] + abs_gain * (s - abs_target), 0.0, 1.0)
            else:
                abs_m[n, a] = 1.0
            if braking:
                dmd = pedal[n] * tbmax[n, a] * abs_m[n, a] * mod
                brake[n, a, 0] = dmd
                brake[n, a, 1] = dmd
        if braking:
            drive[n] = 0.0


@njit(cache=True, error_model="numpy")
def _evaluate(lat_dev, art, yaw_dep, group_slip, rollover, speed, lat_speed, lane_error, front_s, prev_t0, prev_speed,
              art_deg, brake_at, cfg, max_dev, reward, fail, success, dep_deg, stop):
    """``BrakeBendTask.classify`` and ``evaluate``: failure code, success, reward, the yaw departure in degrees and
    the stop distance; the episode's largest lateral deviation ``max_dev`` in place."""
    half, success_kmh, soft, r_speed, r_lane, r_time, r_art, r_success, r_fail, max_lat, jk_rad, locked_slip = (
        cfg[0], cfg[1], cfg[2], cfg[3], cfg[4], cfg[5], cfg[6], cfg[7], cfg[8], cfg[9], cfg[10], cfg[11])
    N, C = art.shape
    U = yaw_dep.shape[1]
    for n in range(N):
        max_dev[n] = npmax(max_dev[n], lat_dev[n])
        off_road = lat_dev[n] > max_lat
        f = 0
        if C:
            j = 0
            amax = abs(art[n, 0])
            for k in range(1, C):
                if abs(art[n, k]) > amax:
                    amax = abs(art[n, k])
                    j = k
            over = amax > jk_rad
            front_g = 1 if j == 0 else j + 1
            front_slides = group_slip[n, front_g] < locked_slip
            rear_slides = group_slip[n, j + 2] < locked_slip
            front_turns = abs(yaw_dep[n, j]) >= abs(yaw_dep[n, j + 1])
            front_leads = front_slides if front_slides != rear_slides else front_turns
            if over:
                f = JACKKNIFE if front_leads else TRAILER_SWING
            exit_ = off_road and not over
            steer_grips = j > 0 or not group_slip[n, 0] < locked_slip
            if exit_:
                f = PLOUGH_OUT
                if front_slides and not rear_slides and front_turns and steer_grips:
                    f = JACKKNIFE
                if rear_slides and not front_slides and not front_turns:
                    f = TRAILER_SWING
        elif off_road:
            f = PLOUGH_OUT
        for i in range(U):
            if rollover[n, i]:
                f = ROLLOVER
        fail[n] = f
        braking = not np.isnan(prev_t0[n])
        ok = braking and math.hypot(speed[n], lat_speed[n]) * 3.6 < success_kmh and f == 0
        success[n] = ok
        du = npmax(prev_speed[n] - speed[n], 0.0)
        a = 0.0
        for k in range(C):
            a = abs(art_deg[n, k]) if k == 0 else npmax(a, abs(art_deg[n, k]))
        q_lane = lane_error[n] / half
        q_art = npmax(a - soft, 0.0) / soft
        rw = r_speed * du - r_lane * (q_lane * q_lane)
        rw = rw - (r_time if braking else 0.0)
        rw = rw - r_art * (q_art * q_art)
        rw = rw + (r_success if ok else 0.0)
        reward[n] = rw + (r_fail if f > 0 else 0.0)
        for i in range(U):
            dep_deg[n, i] = yaw_dep[n, i] * DEG
        stop[n] = front_s[n] - brake_at[n] if ok else -1.0


class ArticBrakeBendEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask


class ArticBrakeBendVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask
