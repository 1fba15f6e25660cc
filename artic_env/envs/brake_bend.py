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
distance; this term makes shorter stops worth more); ``reward_success`` on success, ``reward_failure`` on failure.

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

from .. import dynamics as dyn
from ..dynamics.common import wrap_angle
from ..dynamics.params import G
from ..roads import Route
from .base import FAILURE_NAMES, FAILURES, ArticTask
from .frame import BRAKING_MOTION_BLOCKS, LANE_BLOCKS, Frame, ObsBlock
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
        info["failure"] = FAILURE_NAMES[fail]
        info["brake_level"] = prev.pedal.copy()  # applied during this step
        info["yaw_departure_deg"] = np.degrees(frame.yaw_departure)
        info["lateral_deviation_m"] = frame.lateral_deviation.copy()
        info["max_lateral_deviation_m"] = self.max_dev.copy()
        info["stop_distance_m"] = np.where(success, frame.front_s - self.ep["brake_at_m"], -1.0)  # -1 until stopped
        return reward, (fail > 0) | success, success


class ArticBrakeBendEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask


class ArticBrakeBendVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask
