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
``Box(-10, 10, (n,), float32)``, on-board signals only (no road friction); every wheel is its own brake group.
Blocks in this order (``task.obs_slices[name]`` is where a block sits, ``task.obs_value(obs, name)`` undoes
its scale). Every block describes the state just returned: the lane and heading errors come from that state's
route projection, and the brake level is the one the driver derives from it (the next step applies it, with
the agent's modulation).

n = U + 2C + 2A + 7 (default vehicle ``tractor-semitrailer``: 21):

| entries | block | observation | normalisation |
|---|---|---|---|
| 1 | ``speed`` | tractor longitudinal speed | / 25 m/s |
| 1 | ``lateral_speed`` | tractor lateral speed | / 2 m/s |
| U | ``yaw_rate`` | yaw rate of each unit | / 0.5 rad/s |
| C | ``articulation`` | articulation angle of each coupling | / 0.5 rad |
| C | ``articulation_rate`` | articulation rate of each coupling | / 0.5 rad/s |
| 2A | ``wheel_slip`` | slip of every wheel (axle by axle, left then right), (omega R - u) / max(u, 0.5 m/s): -1 locked | as is, clipped to +-1.5 |
| 1 | ``lane_error`` | lateral error of the driver's preview point from the lane centre (left +) | / ``lane_half_width_m`` |
| 1 | ``heading_error`` | route heading at the preview point minus the tractor's yaw | / 0.2 rad |
| 1 | ``brake_demand`` | the driver's brake level (0..1) from this state | as is |
| 2 | ``acceleration`` | tractor longitudinal and lateral acceleration | / g |

## Rewards
Per step: ``reward_speed`` x speed shed (m/s) - ``reward_lane`` x (lane error / half width)^2 -
``reward_time`` while braking; ``reward_success`` on stopping in the lane, ``reward_failure`` on leaving
it, jack-knife or rollover.

## Episode end
Success: tractor below ``success_speed_kmh`` (its CG speed, forward and sideways) with every unit inside the lane. Failure: any unit's CG or
rear end beyond ``lane_half_width_m``, jack-knife, rollover. Truncated after 400 steps. ``info`` adds
``stop_distance_m`` (at success) and ``failure``.

## Arguments
``gymnasium.make("ArticSplitBrake-v0", vehicle="tractor-semitrailer", model="yaw-roll", render_mode=None,
**overrides)``; ``model="spatial"`` runs seed 000's 6-DOF model; every key of
``configs/envs/ArticSplitBrake-v0.yaml`` can be overridden.

## Version history
- v0, issue 10: the observation, reward and info describe the state the step returned (the route projection of
  the driver's preview point, and with it the lane and heading errors, the brake level and the stop distance,
  lagged one step before); layout and sizes unchanged, so models trained before still load.
- v0: first release.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import dynamics as dyn
from ..dynamics.params import G
from ..roads import Route
from .base import FAILURE_NAMES, ArticTask
from .frame import BRAKING_MOTION_BLOCKS, LANE_BLOCKS, Frame, ObsBlock
from .shells import ArticEnv, ArticVectorEnv


@dataclass(frozen=True)
class SplitBrakeFrame(Frame):
    brake_t0: np.ndarray  # (N,) time the driver started braking, s (NaN before)
    held_steer: np.ndarray  # (N,) the steer angle the driver holds from then on, rad
    pedal: np.ndarray  # (N,) the driver's brake level from this state (applied in the next step), 0..1

    @property
    def braking(self) -> np.ndarray:
        return ~np.isnan(self.brake_t0)


class SplitBrakeTask(ArticTask):
    env_id = "ArticSplitBrake-v0"
    route_capacity = 1800
    frame_unit_lane_errors = True  # lateral deviation / lane exits of every unit
    frame_cls = SplitBrakeFrame
    observation_blocks = BRAKING_MOTION_BLOCKS + (
        ObsBlock("wheel_slip", "2A", "wheel_slip", 1.0, "", "slip of every wheel (axle by axle, left then right), "
                 "(omega R - u) / max(u, 0.5 m/s): -1 locked", clip=1.5),
    ) + LANE_BLOCKS + (
        ObsBlock("brake_demand", "1", "pedal", 1.0, "", "the driver's brake level (0..1) from this state"),
        ObsBlock("acceleration", "2", "tractor_acceleration", G, "m/s^2",
                 "tractor longitudinal and lateral acceleration", scale_text="/ g"),
    )

    def setup(self):
        self.tractor_wheels = [(a, s) for a in range(self.A) if self.params.axle_unit[a] == 0 for s in (0, 1)]
        self.G = 2 * self.A  # every wheel is its own brake group here

    @property
    def action_size(self):
        return 1 + 2 * self.A

    def dims(self):
        return {**super().dims(), "G": self.G}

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
        # brake factor of every wheel: the episode's weak tractor wheel brakes ``imbalance`` less
        self.factor = np.ones((self.N, self.A, 2))
        w = self.ep["wheel"].astype(np.int64)
        for k, (ax, sd) in enumerate(self.tractor_wheels):
            m = w == k
            self.factor[m, ax, sd] = 1.0 - self.ep["imbalance"][m]

    def reset_info(self, i):
        return {"speed_kmh": float(self.state.vel[i, 0, 0] * 3.6), "mu": float(self.ep["mu"][i]),
                "mu_right": float(self.ep["mu_right"][i]), "imbalance": float(self.ep["imbalance"][i])}

    def frame_fields(self, base, prev, reset):
        st, c = base["state"], self.cfg
        # from where the front axle passes brake_at_m the driver brakes (ramp to brake_level in brake_ramp_s)
        # and holds the steering wheel where it is
        if prev is None:
            t0, held = np.full(self.N, np.nan), np.zeros(self.N)
        else:
            t0, held = np.where(reset, np.nan, prev.brake_t0), prev.held_steer
        start = np.isnan(t0) & (base["front_s"] >= self.ep["brake_at_m"])
        t0 = np.where(start, st.t, t0)
        held = np.where(start, st.steer[:, self.steer_axles_tractor[0]], held)
        braking = ~np.isnan(t0)
        pedal = np.where(braking, c["brake_level"] * np.clip((st.t - np.where(braking, t0, 0.0)) / c["brake_ramp_s"],
                                                             0, 1), 0.0)
        return {"brake_t0": t0, "held_steer": held, "pedal": pedal}

    def apply_action(self, a):
        st, p, c, f = self.state, self.params, self.cfg, self.frame
        braking = f.braking
        steer = np.where(braking, f.held_steer, f.driver_steer) + a[:, 0] * math.radians(c["steer_correction_max_deg"])
        inputs = dyn.Inputs.zeros(p)
        inputs.steer[:, self.steer_axles_tractor] = steer[:, None]
        mod = np.clip(1.0 + a[:, 1:], 0.0, 1.0).reshape(self.N, self.A, 2)
        demand = f.pedal[:, None, None] * p.axle_field("tbmax")[:, :, None] * self.factor * mod
        drive, service = self.driver.speed(st, self.ep["speed"])
        inputs.brake[:] = np.where(braking[:, None, None], demand, service)
        inputs.drive[:] = np.where(braking, 0.0, drive)
        return inputs

    def evaluate(self, prev, frame, info):
        c = self.cfg
        half = c["lane_half_width_m"]
        fail = self.lane_failures(frame, info)
        braking = prev.braking  # the driver braked during this step
        success = braking & (np.hypot(frame.speed, frame.lateral_speed) * 3.6 < c["success_speed_kmh"]) & (fail == 0)
        du = np.maximum(prev.speed - frame.speed, 0.0)
        reward = (c["reward_speed"] * du - c["reward_lane"] * (frame.lane_error / half) ** 2
                  - np.where(braking, c["reward_time"], 0.0)
                  + np.where(success, c["reward_success"], 0.0) + np.where(fail > 0, c["reward_failure"], 0.0))
        info["failure"] = FAILURE_NAMES[fail]
        info["stop_distance_m"] = np.where(success, frame.front_s - self.ep["brake_at_m"], -1.0)  # -1 until stopped
        return reward, (fail > 0) | success, success


class ArticSplitBrakeEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = SplitBrakeTask


class ArticSplitBrakeVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = SplitBrakeTask
