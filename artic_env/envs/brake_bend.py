"""ArticBrakeBend-v0: jack-knife avoidance while braking hard in a bend.

## Description
A combination (default ``tractor-semitrailer``) drives into a bend and, at a random point in it, the
driver stands on the brakes: the pedal goes straight to the full capacity of every brake within
``brake_ramp_s`` (seed 000 section VI; the Swedish PBS "braking stability in a turn"). Radius, entry
speed, road friction (0.2 to 0.9), load (laden or empty trailers) and whether the trailer brakes work
are randomised. Locking the drive axle jack-knifes the combination, locking the trailer axles swings
the trailer, locking the steer axle ploughs it out of the lane. The agent is a stability controller:
it corrects the driver's steering and modulates the brakes of each axle group.

## Action space
``Box(-1, 1, (U + 2,))`` for U units (4 for the tractor-semitrailer):

| index | meaning | scaling |
|---|---|---|
| 0 | steer correction added to the driver's front steer angle | x ``steer_correction_max_deg`` |
| 1 | brake modulation, tractor steer axle(s) | brake = demand x clip(1 + a, 0, 1) |
| 2 | brake modulation, tractor drive axle(s) | as above |
| 3 ... | brake modulation, the axles of each trailing unit | as above |

Zero action is the plain driver (no assistance). Finite out-of-range actions are clipped; NaN or
infinite actions raise ValueError.

## Observation space
``Box(-10, 10, (n,), float32)``, on-board signals only (no road friction):

| index | observation | normalisation |
|---|---|---|
| 0, 1 | tractor longitudinal and lateral speed | / 25 m/s, / 2 m/s |
| 2 .. U+1 | yaw rate of each unit | / 0.5 rad/s |
| then C | articulation angle of each coupling | / 0.5 rad |
| then C | articulation rate of each coupling | / 0.5 rad/s |
| then G | mean wheel slip of each brake group, (omega R - u)/max(u, 0.5 m/s) | as is (-1 locked) |
| then 2 | lateral error (left +) and heading error of the driver's preview point to the lane | / half width, / 0.2 rad |
| then 4 | route curvature 0, 10, 20, 40 m ahead of the driver's preview point | x 100 m |
| then 2 | driver's brake demand (0..1) and steer angle | as is, / 0.2 rad |
| then 2 | tractor longitudinal and lateral acceleration | / g |

## Rewards
Per step: ``reward_speed`` x speed shed (m/s), minus ``reward_lane`` x (lane error / half width)^2,
minus ``reward_articulation`` x ((|articulation| - soft) / soft)^2 beyond ``soft_articulation_deg``;
``reward_success`` on success, ``reward_failure`` on failure.

## Starting state
In line on the straight approach at the entry speed, ``approach_m`` before the bend.

## Episode end
Terminates on success (tractor below ``success_speed_kmh`` inside the lane, braking done), jack-knife
(|articulation| > ``jackknife_deg``), rollover, or leaving the lane (any unit's CG or rear end more than
``lane_half_width_m`` from the lane centre; a trailer leaving first is reported as trailer swing).
Truncated after ``max_episode_steps`` (400, 20 s). ``info['is_success']``, ``info['failure']``
(none, jackknife, trailer_swing, left_lane, rollover).

## Arguments
``gymnasium.make("ArticBrakeBend-v0", vehicle="tractor-semitrailer", model="yaw-roll", render_mode=None,
**overrides)``; ``model="spatial"`` runs seed 000's 6-DOF model; every key of
``configs/envs/ArticBrakeBend-v0.yaml`` can be overridden, e.g.
``mu=[0.3, 0.3]``, ``laden_probability=1.0``.

## Version history
- v0: first release.
"""
from __future__ import annotations

import math

import numpy as np

from .. import dynamics as dyn
from ..control.driver import BrakeProfile
from ..dynamics.params import A_TBMAX, A_X, G
from ..roads import Route
from .base import FAILURE_NAMES, ArticTask
from .shells import ArticEnv, ArticVectorEnv

CURVATURE_AHEAD_M = np.array([0.0, 10.0, 20.0, 40.0])  # observed curvature this far ahead of the preview point


def brake_groups(task) -> list[np.ndarray]:
    """Axle masks: tractor steerable axles, tractor other axles, then each trailing unit."""
    p = task.params
    steer = np.array([p.axle_unit[a] == 0 and a in task.steer_axles_tractor for a in range(task.A)])
    drive = np.array([p.axle_unit[a] == 0 and a not in task.steer_axles_tractor for a in range(task.A)])
    groups = [steer, drive] + [p.axle_unit == i for i in range(1, task.U)]
    return groups


class BrakeBendTask(ArticTask):
    env_id = "ArticBrakeBend-v0"
    route_capacity = 1600

    def setup(self):
        self.last_steer = np.zeros(self.N)
        self.groups = brake_groups(self)
        self.G = len(self.groups)
        self.group_of_axle = np.zeros(self.A, np.int64)
        for g, m in enumerate(self.groups):
            self.group_of_axle[m] = g
        self.brake_t0 = np.full(self.N, np.nan)
        self.pedal = np.zeros(self.N)
        self.failure = np.zeros(self.N, np.int64)

    @property
    def action_size(self):
        return 1 + self.G

    @property
    def observation_size(self):
        return 2 + self.U + 2 * self.C + self.G + 2 + 4 + 2 + 2

    @property
    def obs_slices(self) -> dict:
        """Where each observation block sits (for scripted controllers)."""
        sizes = [("speed", 2), ("yaw_rate", self.U), ("articulation", self.C), ("articulation_rate", self.C),
                 ("group_slip", self.G), ("lane", 2), ("curvature", 4), ("driver", 2), ("accel", 2)]
        out, k = {}, 0
        for name, n in sizes:
            out[name] = slice(k, k + n)
            k += n
        return out

    def default_route(self):
        return Route([{"straight": {"length_m": 40.0}}, {"arc": {"radius_m": 200.0, "angle_deg": 90.0}}],
                     ds=0.5, tail_m=100.0, lead_m=80.0)

    def sample_episode(self, rng):
        c = self.cfg
        R = rng.uniform(*c["radius_m"])
        side = rng.choice([-1.0, 1.0])
        mu = rng.uniform(*c["mu"])
        v_cap = math.sqrt(c["entry_lateral_mu_fraction"] * mu * G * R)
        speed = min(rng.uniform(*c["speed_kmh"]) / 3.6, v_cap)
        return {"radius": R, "side": side, "mu": mu, "speed": speed,
                "load": 1.0 if rng.random() < c["laden_probability"] else 0.0,
                "trailer_brakes": 0.0 if rng.random() < c["trailer_brake_failure_probability"] else 1.0,
                "brake_at_m": c["approach_m"] + rng.uniform(*c["brake_after_entry_m"])}

    def make_route(self, ep):
        R = float(ep["radius"])
        ang = min(math.degrees(420.0 / R), 170.0) * float(ep["side"])
        return Route([{"straight": {"length_m": self.cfg["approach_m"]}}, {"arc": {"radius_m": R, "angle_deg": ang}}],
                     ds=0.5, tail_m=100.0, lead_m=80.0)

    def on_reset(self, idx):
        self.brake_t0[idx] = np.nan
        self.pedal[idx] = 0.0
        self.failure[idx] = 0
        self.last_steer[idx] = 0.0  # no steering command yet in a new episode
        self.driver.steer(self.state, self.geo["axle"][:, 0])  # locate the preview point for the first observation

    def reset_info(self, i):
        return {"speed_kmh": float(self.state.vel[i, 0, 0] * 3.6), "mu": float(self.ep["mu"][i]),
                "laden": bool(self.ep["load"][i] > 0.5), "trailer_brakes": bool(self.ep["trailer_brakes"][i] > 0.5),
                "radius_m": float(self.ep["radius"][i])}

    def apply_action(self, a):
        st, p, c = self.state, self.params, self.cfg
        delta, proj = self.driver.steer(st, self.geo["axle"][:, 0])
        t = st.t
        s_front = self.driver.front_s(proj)
        start = np.isnan(self.brake_t0) & (s_front >= self.ep["brake_at_m"])
        self.brake_t0[start] = t[start]
        braking = ~np.isnan(self.brake_t0)
        elapsed = t - np.where(braking, self.brake_t0, 0.0)  # (the value where not braking is unused)
        self.pedal = np.where(braking, np.clip(elapsed / c["brake_ramp_s"], 0, 1), 0.0)
        steer = np.zeros((self.N, self.A))
        steer[:, self.steer_axles_tractor] = (delta + a[:, 0] * math.radians(c["steer_correction_max_deg"]))[:, None]
        drive, service = self.driver.speed(st, self.ep["speed"])
        mod = np.clip(1.0 + a[:, 1:], 0.0, 1.0)[:, self.group_of_axle]  # (N, A)
        trailer_ok = np.where(p.axle_unit[None, :] >= 1, self.ep["trailer_brakes"][:, None], 1.0)
        demand = self.pedal[:, None] * p.axle[:, :, A_TBMAX] * trailer_ok * mod
        self.last_steer = np.array(delta, dtype=float)
        return dyn.Inputs(steer, np.where(braking, 0.0, drive), np.where(braking[:, None, None], demand[:, :, None], service))

    def group_slip(self):
        slip = self.state.tyre[..., dyn.T_SLIP].mean(axis=2)  # (N, A)
        return np.stack([slip[:, m].mean(axis=1) for m in self.groups], axis=1)

    def observe(self):
        st = self.state
        lat, herr, s = self.route_errors()
        curv = self.routes.curvature_at(s[:, None] + CURVATURE_AHEAD_M[None, :],
                                         self.driver.last.index)
        art = dyn.articulation(st)
        art_rate = st.vel[:, :-1, 2] - st.vel[:, 1:, 2]
        obs = np.concatenate([
            st.vel[:, 0, :1] / 25.0, st.vel[:, 0, 1:2] / 2.0, st.vel[:, :, 2] / 0.5, art / 0.5, art_rate / 0.5,
            np.clip(self.group_slip(), -1.5, 1.5), (lat / self.cfg["lane_half_width_m"])[:, None],
            (herr / 0.2)[:, None], curv * 100.0, self.pedal[:, None],
            (self.last_steer / 0.2)[:, None], st.acc[:, 0, :] / G], axis=1)
        return obs

    def evaluate(self, prev, info):
        c = self.cfg
        st = self.state
        half = c["lane_half_width_m"]
        fail = self.lane_failures(info)
        braking = ~np.isnan(self.brake_t0)
        success = braking & (st.vel[:, 0, 0] * 3.6 < c["success_speed_kmh"]) & (fail == 0)
        du = np.maximum(prev.vel[:, 0, 0] - st.vel[:, 0, 0], 0.0)
        art = np.abs(info["articulation_deg"]).max(axis=1) if self.C else np.zeros(self.N)
        soft = c["soft_articulation_deg"]
        reward = (c["reward_speed"] * du - c["reward_lane"] * (info["lane_error_m"] / half) ** 2
                  - c["reward_articulation"] * (np.maximum(art - soft, 0.0) / soft) ** 2
                  + np.where(success, c["reward_success"], 0.0) + np.where(fail > 0, c["reward_failure"], 0.0))
        info["failure"] = FAILURE_NAMES[fail]
        info["brake_level"] = self.pedal.copy()
        s_front = self.driver.front_s()
        info["stop_distance_m"] = np.where(success, s_front - self.ep["brake_at_m"], -1.0)  # -1 until stopped
        return reward, (fail > 0) | success, success


class ArticBrakeBendEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask


class ArticBrakeBendVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = BrakeBendTask
