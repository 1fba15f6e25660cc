"""ArticSplitBrake-v0: emergency braking on a straight with unbalanced brakes or split friction.

## Description
Seed 000 section V generalised: the combination (default ``tractor-semitrailer``) runs straight at 60
to 100 km/h; at a random point the driver brakes hard (pedal straight to ``brake_level`` of every
brake's capacity) and then holds the steering wheel where it is. One random tractor wheel brakes up to
30 % less than its partner and/or the road has split friction (one side 0.15 to 0.4, the other 0.5 to
0.9). The unbalanced braking force yaws the combination off the lane; the agent corrects the steering
and modulates every wheel's brake.

## Action space
``Box(-1, 1, (1 + 2A,))``: index 0 the steer correction added to the held steer angle (x
``steer_correction_max_deg``); then per axle (front to rear) and side (left, right) the brake
modulation, brake = demand x clip(1 + a, 0, 1). Zero action is the plain driver.

## Observation space
``Box(-10, 10, (n,), float32)``: tractor speeds (/ 25, / 2 m/s), each unit's yaw rate (/ 0.5 rad/s),
articulation angles and rates (/ 0.5), every wheel's slip (left and right per axle, as is), lateral and
heading error to the lane (/ half width, / 0.2 rad), the brake demand (0..1), tractor accelerations (/ g).
No road friction.

## Rewards
Per step: ``reward_speed`` x speed shed (m/s) - ``reward_lane`` x (lane error / half width)^2 -
``reward_time`` while braking; ``reward_success`` on stopping in the lane, ``reward_failure`` on leaving
it, jack-knife or rollover.

## Episode end
Success: tractor below ``success_speed_kmh`` with every unit inside the lane. Failure: any unit's CG or
rear end beyond ``lane_half_width_m``, jack-knife, rollover. Truncated after 400 steps. ``info`` adds
``stop_distance_m`` (at success) and ``failure``.

## Arguments
``gymnasium.make("ArticSplitBrake-v0", vehicle="tractor-semitrailer", model="yaw-roll", render_mode=None,
**overrides)``; ``model="spatial"`` runs seed 000's 6-DOF model; every key of
``configs/envs/ArticSplitBrake-v0.yaml`` can be overridden.

## Version history
- v0: first release.
"""
from __future__ import annotations

import math

import numpy as np

from .. import dynamics as dyn
from ..dynamics.params import G
from ..roads import Route
from .base import FAILURE_NAMES, ArticTask
from .shells import ArticEnv, ArticVectorEnv


class SplitBrakeTask(ArticTask):
    env_id = "ArticSplitBrake-v0"
    route_capacity = 1800

    def setup(self):
        self.brake_t0 = np.full(self.N, np.nan)
        self.pedal = np.zeros(self.N)
        self.held = np.zeros(self.N)
        self.tractor_wheels = [(a, s) for a in range(self.A) if self.params.axle_unit[a] == 0 for s in (0, 1)]
        self.G = 2 * self.A  # every wheel is its own brake group here

    @property
    def obs_slices(self) -> dict:
        sizes = [("speed", 2), ("yaw_rate", self.U), ("articulation", self.C), ("articulation_rate", self.C),
                 ("group_slip", 2 * self.A), ("lane", 2), ("driver", 1), ("accel", 2)]
        out, k = {}, 0
        for name, n in sizes:
            out[name] = slice(k, k + n)
            k += n
        return out

    @property
    def action_size(self):
        return 1 + 2 * self.A

    @property
    def observation_size(self):
        return 2 + self.U + 2 * self.C + 2 * self.A + 2 + 1 + 2

    def default_route(self):
        return Route([{"straight": {"length_m": 500.0}}], ds=0.5, tail_m=100.0, lead_m=80.0)

    def sample_episode(self, rng):
        c = self.cfg
        mu = rng.uniform(*c["mu"])
        ep = {"speed": rng.uniform(*c["speed_kmh"]) / 3.6, "mu": mu,
              "brake_at_m": rng.uniform(*c["brake_at_m"]),
              "wheel": float(rng.integers(len(self.tractor_wheels))), "imbalance": rng.uniform(*c["imbalance"])}
        if rng.random() < c["split_mu_probability"]:
            low = rng.uniform(*c["mu_low"])
            if rng.random() < 0.5:
                ep["mu"], ep["mu_right"] = low, mu
            else:
                ep["mu_right"] = low
        else:
            ep["mu_right"] = mu
        return ep

    def make_route(self, ep):
        if not hasattr(self, "_route"):  # the same straight every episode: built once (routes are not mutated)
            self._route = self.default_route()
        return self._route

    def on_reset(self, idx):
        self.brake_t0[idx] = np.nan
        self.pedal[idx] = 0.0
        self.driver.steer(self.state, self.geo["axle"][:, 0])
        # brake factor of every wheel: the episode's weak tractor wheel brakes ``imbalance`` less
        self.factor = np.ones((self.N, self.A, 2))
        w = self.ep["wheel"].astype(np.int64)
        for k, (ax, sd) in enumerate(self.tractor_wheels):
            m = w == k
            self.factor[m, ax, sd] = 1.0 - self.ep["imbalance"][m]

    def reset_info(self, i):
        return {"speed_kmh": float(self.state.vel[i, 0, 0] * 3.6), "mu": float(self.ep["mu"][i]),
                "mu_right": float(self.ep["mu_right"][i]), "imbalance": float(self.ep["imbalance"][i])}

    def apply_action(self, a):
        st, p, c = self.state, self.params, self.cfg
        delta, proj = self.driver.steer(st, self.geo["axle"][:, 0])
        s_front = self.driver.front_s(proj)
        start = np.isnan(self.brake_t0) & (s_front >= self.ep["brake_at_m"])
        self.brake_t0[start] = st.t[start]
        self.held[start] = st.steer[start, self.steer_axles_tractor[0]]
        braking = ~np.isnan(self.brake_t0)
        self.pedal = np.where(braking, c["brake_level"] * np.clip((st.t - np.where(braking, self.brake_t0, 0.0))
                                                                  / c["brake_ramp_s"], 0, 1), 0.0)
        steer = np.where(braking, self.held, delta) + a[:, 0] * math.radians(c["steer_correction_max_deg"])
        inputs = dyn.Inputs.zeros(p)
        inputs.steer[:, self.steer_axles_tractor] = steer[:, None]
        mod = np.clip(1.0 + a[:, 1:], 0.0, 1.0).reshape(self.N, self.A, 2)
        demand = self.pedal[:, None, None] * p.axle_field("tbmax")[:, :, None] * self.factor * mod
        drive, service = self.driver.speed(st, self.ep["speed"])
        inputs.brake[:] = np.where(braking[:, None, None], demand, service)
        inputs.drive[:] = np.where(braking, 0.0, drive)
        return inputs

    def observe(self):
        st = self.state
        lat, herr, _ = self.route_errors()
        art = dyn.articulation(st)
        art_rate = st.vel[:, :-1, 2] - st.vel[:, 1:, 2]
        slip = np.clip(st.tyre[..., dyn.T_SLIP].reshape(self.N, -1), -1.5, 1.5)
        return np.concatenate([st.vel[:, 0, :1] / 25.0, st.vel[:, 0, 1:2] / 2.0, st.vel[:, :, 2] / 0.5, art / 0.5,
                               art_rate / 0.5, slip, (lat / self.cfg["lane_half_width_m"])[:, None],
                               (herr / 0.2)[:, None], self.pedal[:, None], st.acc[:, 0, :] / G], axis=1)

    def evaluate(self, prev, info):
        c = self.cfg
        half = c["lane_half_width_m"]
        fail = self.lane_failures(info)
        braking = ~np.isnan(self.brake_t0)
        success = braking & (self.state.vel[:, 0, 0] * 3.6 < c["success_speed_kmh"]) & (fail == 0)
        du = np.maximum(prev.vel[:, 0, 0] - self.state.vel[:, 0, 0], 0.0)
        reward = (c["reward_speed"] * du - c["reward_lane"] * (info["lane_error_m"] / half) ** 2
                  - np.where(braking, c["reward_time"], 0.0)
                  + np.where(success, c["reward_success"], 0.0) + np.where(fail > 0, c["reward_failure"], 0.0))
        info["failure"] = FAILURE_NAMES[fail]
        s_front = self.driver.front_s()
        info["stop_distance_m"] = np.where(success, s_front - self.ep["brake_at_m"], -1.0)  # -1 until stopped
        return reward, (fail > 0) | success, success


class ArticSplitBrakeEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = SplitBrakeTask


class ArticSplitBrakeVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = SplitBrakeTask
