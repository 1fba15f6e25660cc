"""ArticLaneChange-v0: ISO 14791 single lane change at about 80 km/h with steered trailer axles.

## Description
The driver follows a single lane change (cosine-shaped lateral shift of 3 to 3.7 m, length set so the
path's peak lateral acceleration is 1.5 to 2.5 m/s^2) at 75 to 85 km/h. Multi-articulated vehicles
amplify the motion towards the rear (rearward amplification, SAE J2179) and their rear units
overshoot the tractor's path (high-speed transient off-tracking, PBS: <= 0.6 to 1.2 m). The agent
steers the steerable trailer and dolly axles to keep the rear units on the tractor's path. Default
vehicle ``a-double``.

## Action space
``Box(-1, 1, (n_steered_axles,))``: each steerable trailer or dolly axle's steer angle / its limit.

## Observation space
``Box(-10, 10, (n,), float32)``: tractor speed (/ 25 m/s), each unit's yaw rate (/ 0.5 rad/s) and lateral
acceleration (/ g), articulation angles and rates (/ 0.5), off-tracking of each trailing unit's rear
end from the fifth-wheel path (/ 1 m), the steer angles of the steered axles (/ limit), the route's
lateral offset 0, 10, 20, 40 m ahead of the driver's preview point (``driver_preview_m``), relative to the
tractor's front axle in its heading frame (/ 4 m).

## Rewards
Per step: - ``reward_offtracking`` x sum of squared off-tracking - ``reward_amplification`` x (max(0,
|a_y| rearmost - peak |a_y| tractor so far) / g)^2 - ``reward_effort`` x the mean squared trailer steer angle
(relative to its limit);
``reward_failure`` on jack-knife or rollover.

## Episode end
Terminates on jack-knife or rollover, or when the lane change and ``exit_m`` are done; truncated after 300
steps. At the end ``info['rearward_amplification']`` (peak |a_y| of the rearmost unit / of the tractor)
and ``info['max_offtracking_m']``; ``is_success`` when rearward amplification <= 2.0 and off-tracking
<= 0.8 m (Swedish PBS proposal: 2.4 and 0.8 m).

## Arguments
``gymnasium.make("ArticLaneChange-v0", vehicle="a-double", model="yaw-roll", render_mode=None, **overrides)``;
``model="spatial"`` runs seed 000's 6-DOF model; every key of ``configs/envs/ArticLaneChange-v0.yaml`` can be
overridden.

## Version history
- v0: first release.
"""
from __future__ import annotations

import math

import numpy as np

from .. import dynamics as dyn
from ..dynamics.params import A_SMAX, G
from ..roads import Route
from .base import ArticTask
from .shells import ArticEnv, ArticVectorEnv


class LaneChangeTask(ArticTask):
    env_id = "ArticLaneChange-v0"
    route_capacity = 1800

    def setup(self):
        self.limits = self.params.axle[:, self.trailer_steer_axles, A_SMAX] if self.trailer_steer_axles else None
        self.peak = np.zeros((self.N, 2))
        self.failed = np.zeros(self.N, bool)

    @property
    def action_size(self):
        return max(len(self.trailer_steer_axles), 1)

    @property
    def observation_size(self):
        return 1 + 2 * self.U + 2 * self.C + (self.U - 1) + self.action_size + 4

    def default_route(self):
        return Route([{"straight": {"length_m": 40.0}}, {"lane-change": {"length_m": 70.0, "offset_m": 3.5}},
                      {"straight": {"length_m": 200.0}}], ds=0.5, tail_m=100.0, lead_m=80.0)

    def sample_episode(self, rng):
        c = self.cfg
        u = rng.uniform(*c["speed_kmh"]) / 3.6
        off = rng.uniform(*c["lane_offset_m"]) * rng.choice([-1.0, 1.0])
        ay = rng.uniform(*c["lateral_accel"])
        # y = off/2 (1 - cos(pi x / L)): peak lateral acceleration u^2 |off|/2 (pi/L)^2
        L = math.pi * u * math.sqrt(abs(off) / (2.0 * ay))
        return {"speed": u, "mu": rng.uniform(*c["mu"]), "offset": off, "length": L}

    def make_route(self, ep):
        c = self.cfg
        return Route([{"straight": {"length_m": c["approach_m"]}},
                      {"lane-change": {"length_m": float(ep["length"]), "offset_m": float(ep["offset"])}},
                      {"straight": {"length_m": c["exit_m"]}}], ds=0.5, tail_m=100.0, lead_m=80.0)

    def on_reset(self, idx):
        self.peak[idx] = 0.0
        self.failed[idx] = False
        self.driver.steer(self.state, self.geo["axle"][:, 0])

    def apply_action(self, a):
        delta, _ = self.driver.steer(self.state, self.geo["axle"][:, 0])
        drive, brake = self.driver.speed(self.state, self.ep["speed"])
        inputs = dyn.Inputs(np.zeros((self.N, self.A)), drive, brake)
        inputs.steer[:, self.steer_axles_tractor] = delta[:, None]
        if self.trailer_steer_axles:
            inputs.steer[:, self.trailer_steer_axles] = a * self.limits
        return inputs

    def observe(self):
        st = self.state
        geo = self.geo  # geometry of the current state (set by every step and reset)
        off = np.zeros((self.N, self.U - 1))
        for i in range(1, self.U):
            left, _, turn, _ = self.trail.tracked(("rear", i), geo["rear"][:, i], self._reset_flags)
            off[:, i - 1] = left * turn
        proj = self.driver.last
        ahead = np.stack([self.routes.at(proj.s + d)[0] for d in (0.0, 10.0, 20.0, 40.0)], axis=1)
        c, s = np.cos(st.yaw[:, 0]), np.sin(st.yaw[:, 0])
        rel = ahead - geo["axle"][:, 0][:, None, :]
        lat_ahead = -s[:, None] * rel[..., 0] + c[:, None] * rel[..., 1]
        steer = st.steer[:, self.trailer_steer_axles] / self.limits if self.trailer_steer_axles else np.zeros((self.N, 1))
        art = dyn.articulation(st)
        art_rate = st.vel[:, :-1, 2] - st.vel[:, 1:, 2]
        return np.concatenate([st.vel[:, 0, :1] / 25.0, st.vel[:, :, 2] / 0.5, st.acc[:, :, 1] / G, art / 0.5,
                               art_rate / 0.5, off, steer, lat_ahead / 4.0], axis=1)

    def evaluate(self, prev, info):
        c = self.cfg
        ay = np.abs(self.state.acc[:, :, 1])
        self.peak[:, 0] = np.maximum(self.peak[:, 0], ay[:, 0])
        self.peak[:, 1] = np.maximum(self.peak[:, 1], ay[:, -1])
        excess = np.maximum(ay[:, -1] - self.peak[:, 0], 0.0) / G
        fail = info["jackknife"] | info["rollover"]
        self.failed |= fail
        steer = self.state.steer[:, self.trailer_steer_axles] / self.limits if self.trailer_steer_axles else 0.0
        reward = (-c["reward_offtracking"] * (info["offtracking_m"] ** 2).sum(axis=1)
                  - c["reward_amplification"] * excess ** 2 - c["reward_effort"] * np.mean(np.square(steer), axis=-1)
                  + np.where(fail, c["reward_failure"], 0.0))
        ra = self.peak[:, 1] / np.maximum(self.peak[:, 0], 1e-6)
        info["rearward_amplification"] = ra
        s_front = self.driver.front_s()
        done = s_front >= self.routes.length
        success = ~self.failed & (ra <= 2.0) & (info["max_offtracking_m"] <= 0.8)
        return reward, fail | done, success


class ArticLaneChangeEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = LaneChangeTask


class ArticLaneChangeVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = LaneChangeTask
