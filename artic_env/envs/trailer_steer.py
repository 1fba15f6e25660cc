"""ArticTrailerSteer-v0: low-speed path following with steered trailer axles (seed 001).

## Description
The simulated driver steers the tractor's front axle along a route (450-degree roundabout, PBS
90-degree turn, S-bend or a random sequence of arcs) at 5 to 15 km/h on a road of friction 0.1 to 0.8
with random camber and grade (seed 001 section 7). The agent steers every steerable trailer and dolly
axle so that the rear end of each trailing unit follows the path of the tractor's fifth wheel (hitch 0).
Works for ``tractor-semitrailer`` (default), ``b-double``, ``a-double`` and ``a-triple``; ``gymnasium.make``
refuses a vehicle without steerable trailer axles (``car-trailer``) with a ValueError.

## Action space
``Box(-1, 1, (n_steered_axles,))``: the road-wheel angle of each steerable axle on a trailing unit
(front to rear), scaled to that axle's limit (seed 001 section 5: 33.5 deg for dollies and B-trailers,
16.7/16.7/23.5 deg for A-trailer axles). Zero is the unsteered trailer.

## Observation space
``Box(-10, 10, (n,), float32)``; S steerable trailer and dolly axles. Blocks in this order
(``task.obs_slices[name]`` is where a block sits, ``task.obs_value(obs, name)`` undoes its scale). The
curvature look-ahead starts from the returned state's own route projection.

n = 4U + 2C + 2S + 3 (default vehicle ``tractor-semitrailer``: 19):

| entries | block | observation | normalisation |
|---|---|---|---|
| 1 | ``speed`` | tractor speed | / 5 m/s |
| 1 | ``tractor_yaw_rate`` | tractor yaw rate | / 0.5 rad/s |
| C | ``articulation`` | articulation angle of each coupling | / 0.5 rad |
| C | ``articulation_rate`` | articulation rate of each coupling | / 0.5 rad/s |
| U - 1 | ``offtracking`` | off-tracking of each trailing unit's rear end from the fifth-wheel path (inside +) | / 1 m |
| U - 1 | ``offtracking_rate`` | its rate, from the rear end's velocity (not differenced) | / 0.5 m/s |
| U - 1 | ``path_heading_error`` | heading of that path at the rear end minus the unit's yaw | / 0.5 rad |
| U - 1 | ``path_curvature`` | curvature of that path at the rear end (left +) | x 10 m |
| S | ``trailer_steer`` | current steer angle of each steered trailer axle | / its limit |
| S | ``law_steer`` | the ``path-following`` law's command from this state for each of those axles | / its limit |
| 4 | ``curvature_ahead`` | route curvature 0, 5, 10, 20 m ahead of the tractor's front axle | x 10 m |
| 1 | ``max_offtracking`` | largest off-tracking (absolute) of any trailing unit so far in the episode | / 1 m |

The ``path-following`` law (``artic_env/control/trailer_steering.py``) steers each unit from its follow point's
error from the fifth-wheel path and that path's heading there (``offtracking``, ``path_heading_error``), the
kinematic velocity of the unit's front coupling, propagated from the tractor's speed, the units' yaw rates and
the articulation (``speed``, ``tractor_yaw_rate``, ``articulation_rate``, ``articulation``), and, not observed,
the saturation level of the unit it tows and the axle loads of its moment allocation. It uses neither the
error's rate nor the path's curvature explicitly: its command sets the error's rate (about -0.5 x speed x
error) and settles at the angles the path's curvature needs. ``offtracking_rate`` (the follow point's velocity
across the path, from the unit's own velocities, tyre slip included) and ``path_curvature`` (of the fifth-wheel
path at the follow point, over about 2 m of it) give the policy both directly. ``law_steer`` is the law's own
command in this state, computed once per frame by a ``PathFollowing`` of the task (the command the
``path-following`` controller gives in this state): a policy that sees it can copy the law or learn a
correction to it (a residual policy), so a policy trained on this observation is informed by the classical
controller, not learned from scratch. ``max_offtracking`` is the episode's worst off-tracking so far: the
state of the reward's peak term (below), so that the reward is a function of what the policy observes.

## Rewards
Per step: minus ``reward_offtracking`` x the sum over trailing units of |off-tracking| (m), minus
``reward_max_offtracking`` x the growth in this step of the episode's largest |off-tracking| (``max_offtracking``;
its sum over an episode is ``reward_max_offtracking`` x that episode's maximum off-tracking, the task's target
metric), minus ``reward_effort`` x the mean squared trailer steer angle (relative to its limit);
``reward_failure`` on jack-knife or rollover.

## Starting state
In line on a straight approach at the episode speed.

## Episode end
Terminates at the end of the route (success if every |off-tracking| stayed below
``success_offtracking_m``), on jack-knife (|articulation| > ``jackknife_deg``) or rollover;
truncated after ``max_episode_steps`` (1200, 60 s; success judged the same way). At the default speeds
(5-15 km/h) many routes take longer than 60 s (most random routes, many roundabouts): those episodes are judged
on the part driven, and ``info['route_progress']`` (0..1, an ``episode_metrics`` entry) says how much that was;
pass ``max_episode_steps`` to ``gym.make`` to drive whole routes.

## Arguments
``gymnasium.make("ArticTrailerSteer-v0", vehicle=..., model="yaw-roll", render_mode=None, **overrides)``,
overrides from ``configs/envs/ArticTrailerSteer-v0.yaml`` (e.g. ``routes=["roundabout"]``); ``model="spatial"``
runs seed 000's 6-DOF model.

## Version history
- v0, issue 12: the observation gains ``offtracking_rate``, ``path_curvature``, ``law_steer`` and
  ``max_offtracking`` (tractor-semitrailer 13 -> 19 entries, b-double 20 -> 31, a-double 26 -> 41, a-triple
  39 -> 63), and the reward the peak term ``reward_max_offtracking`` (default 20; 0 gives the reward before);
  ``reward_failure`` -1000 (was -10: a completed unsteered episode returns about -530, so folding paid).
  Models trained before no longer load (their observation size differs): the shipped
  ``ArticTrailerSteer-v0_{ppo,sac}`` are of the old layout until they are retrained. The ``path-following`` and
  ``unsteered`` controllers steer exactly as before.
- v0, issue 10: the observation, reward and info describe the state the step returned (the route projection of
  the driver's preview point, and with it the curvature look-ahead and the end-of-route test, lagged one step
  before; episodes now end one step earlier); layout and sizes unchanged, so models trained before still load.
- v0: first release. Issue 9: the first semitrailer of ``a-double`` and ``a-triple`` steers too (seed 001:
  every trailing unit; three more actions), and the ``path-following`` controller handles any chain
  (``artic_env/control/trailer_steering.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import dynamics as dyn
from ..control.trailer_steering import PathFollowing
from ..roads import Route
from .base import ArticTask
from .frame import Frame, ObsBlock
from .shells import ArticEnv, ArticVectorEnv

ROUTE_KINDS = ("roundabout", "pbs-turn", "s-bend", "random")
CURVATURE_AHEAD_M = np.array([0.0, 5.0, 10.0, 20.0])  # observed curvature this far ahead of the front axle


@dataclass(frozen=True)
class TrailerSteerFrame(Frame):
    curvature_ahead: np.ndarray  # (N, 4) route curvature CURVATURE_AHEAD_M ahead of the tractor's front axle, 1/m
    law_steer: np.ndarray  # (N, S) the path-following law's command from this state for each steered axle, rad
    max_offtracking: np.ndarray  # (N,) largest |off-tracking| of any trailing unit so far in the episode, m


class TrailerSteerTask(ArticTask):
    env_id = "ArticTrailerSteer-v0"
    route_capacity = 2000
    requires_steerable_trailer_axles = True
    episode_metrics = ("route_progress",)
    frame_curvature_ahead = (tuple(CURVATURE_AHEAD_M), True)  # ahead of the front axle
    frame_cls = TrailerSteerFrame
    observation_blocks = (
        ObsBlock("speed", "1", "speed", 5.0, "m/s", "tractor speed"),
        ObsBlock("tractor_yaw_rate", "1", "yaw_rate", 0.5, "rad/s", "tractor yaw rate", index=0),
        ObsBlock("articulation", "C", "articulation", 0.5, "rad", "articulation angle of each coupling"),
        ObsBlock("articulation_rate", "C", "articulation_rate", 0.5, "rad/s", "articulation rate of each coupling"),
        ObsBlock("offtracking", "U - 1", "offtracking", 1.0, "m",
                 "off-tracking of each trailing unit's rear end from the fifth-wheel path (inside +)", scale_text="/ 1 m"),
        ObsBlock("offtracking_rate", "U - 1", "offtracking_rate", 0.5, "m/s",
                 "its rate, from the rear end's velocity (not differenced)"),
        ObsBlock("path_heading_error", "U - 1", "trail_heading_error", 0.5, "rad",
                 "heading of that path at the rear end minus the unit's yaw"),
        ObsBlock("path_curvature", "U - 1", "trail_curvature", 1.0, "1/m",
                 "curvature of that path at the rear end (left +)", gain=10.0),
        ObsBlock("trailer_steer", "S", "trailer_steer", "limits", "rad",
                 "current steer angle of each steered trailer axle", scale_text="/ its limit"),
        ObsBlock("law_steer", "S", "law_steer", "limits", "rad",
                 "the ``path-following`` law's command from this state for each of those axles",
                 scale_text="/ its limit"),
        ObsBlock("curvature_ahead", "4", "curvature_ahead", 1.0, "1/m",
                 "route curvature 0, 5, 10, 20 m ahead of the tractor's front axle", gain=10.0),
        ObsBlock("max_offtracking", "1", "max_offtracking", 1.0, "m",
                 "largest off-tracking (absolute) of any trailing unit so far in the episode", scale_text="/ 1 m"),
    )

    def setup(self):
        bad = [r for r in self.cfg["routes"] if r not in ROUTE_KINDS]
        if bad or not self.cfg["routes"]:
            raise ValueError(f"{self.env_id}: routes must be a non-empty list from {ROUTE_KINDS}, got {self.cfg['routes']}")
        self.limits = self.params.axle_field("smax")[:, self.trailer_steer_axles]
        self.failed = np.zeros(self.N, bool)
        self.law = None  # the path-following law whose command the frame carries (built on first use)

    @property
    def action_size(self):
        return len(self.trailer_steer_axles)

    def default_route(self):
        return Route([{"straight": {"length_m": 20.0}}, {"arc": {"radius_m": 15.0, "angle_deg": 90.0}}],
                     ds=0.5, tail_m=60.0, lead_m=80.0)

    def sample_episode(self, rng):
        c = self.cfg
        kind = c["routes"][int(rng.integers(len(c["routes"])))]
        ep = {"kind": float(ROUTE_KINDS.index(kind)), "speed": rng.uniform(*c["speed_kmh"]) / 3.6,
              "mu": rng.uniform(*c["mu"]), "camber": math.radians(rng.uniform(*c["camber_deg"])),
              "grade": math.radians(rng.uniform(*c["grade_deg"])),
              "side": float(rng.choice([-1.0, 1.0])), "r1": rng.uniform(*c["roundabout_radius_m"]),
              "sb_r": rng.uniform(*c["sbend_radius_m"]), "sb_a": rng.uniform(*c["sbend_angle_deg"])}
        n = int(c["random_segments"])
        ep["rand_r"] = rng.uniform(*c["random_radius_m"], size=n)
        ep["rand_a"] = rng.uniform(*c["random_angle_deg"], size=n) * rng.choice([-1.0, 1.0], size=n)
        return ep

    def make_route(self, ep):
        c = self.cfg
        kind = ROUTE_KINDS[int(ep["kind"])]
        side = float(ep["side"])
        segs = [{"straight": {"length_m": c["approach_m"]}}]
        if kind == "roundabout":
            segs.append({"arc": {"radius_m": float(ep["r1"]), "angle_deg": side * c["roundabout_sweep_deg"]}})
        elif kind == "pbs-turn":
            segs.append({"arc": {"radius_m": c["pbs_radius_m"], "angle_deg": side * 90.0}})
        elif kind == "s-bend":
            r, a = float(ep["sb_r"]), float(ep["sb_a"])
            segs += [{"arc": {"radius_m": r, "angle_deg": side * a}}, {"arc": {"radius_m": r, "angle_deg": -side * a}}]
        else:
            segs += [{"arc": {"radius_m": float(r), "angle_deg": float(a)}} for r, a in zip(ep["rand_r"], ep["rand_a"])]
        segs.append({"straight": {"length_m": c["exit_m"]}})
        return Route(segs, ds=0.5, tail_m=60.0, lead_m=80.0)

    def on_reset(self, idx):
        self.failed[idx] = False

    def frame_fields(self, base, prev, reset):
        s = base["front_s"][:, None] + CURVATURE_AHEAD_M[None, :]
        worst = np.abs(base["offtracking"]).max(axis=1) if self.U > 1 else np.zeros(self.N)
        if prev is not None:
            worst = np.where(reset, worst, np.maximum(prev.max_offtracking, worst))
        return {"curvature_ahead": self.routes.curvature_at(s, base["preview"].index),
                "law_steer": self._law_command(base["state"], reset, prev is None),
                "max_offtracking": worst}

    def _law_command(self, state, reset, first):
        """The path-following law's command (N, S) from ``state`` on the task's fifth-wheel trail: the law with
        its default gain, called once per frame, so that it is the command the ``path-following`` controller
        gives in this state. The law remembers, per environment, where each rear end was on the trail and how
        saturated each unit was; a partial reset's frame (every environment computed, only ``reset``'s kept)
        leaves the other environments' memory as the step's frame left it."""
        if self.law is None or self.law.params is not self.params:  # (artic pbs swaps the task's params)
            self.law = PathFollowing(self.params)
        law = self.law
        keep = None if first or reset.all() or not reset.any() else ~reset
        saved = None if keep is None else ({k: v.copy() for k, v in law._hints.items()},
                                           {k: v.copy() for k, v in law._sat.items()})
        cmd = law(state, self.trail, reset=reset)[:, self.trailer_steer_axles]
        if saved is not None:
            for now, before in zip((law._hints, law._sat), saved):
                for k, v in before.items():
                    if k in now and now[k].shape == v.shape:
                        now[k][keep] = v[keep]
        return cmd

    def row_owners(self):
        return super().row_owners() + (() if self.law is None else (self.law,))  # (its per-environment memory)

    def frame_fields_compiled(self, base, prev, reset, rows, partial):
        """``frame_fields`` with the curvature look-ahead from the common compiled frame; the law's command is the
        same numpy call (every environment; at a partial reset only ``reset``'s rows are kept, as ``merge``
        keeps them on the numpy path)."""
        worst = np.abs(base["offtracking"]).max(axis=1) if self.U > 1 else np.zeros(self.N)
        law = self._law_command(base["state"], reset, prev is None)
        if partial:
            worst = np.where(reset, worst, prev.max_offtracking)
            law = np.where(reset[:, None], law, prev.law_steer)
        elif prev is not None and not reset.all():
            worst = np.maximum(prev.max_offtracking, worst)
        return {"curvature_ahead": base.pop("curvature_ahead"), "law_steer": law, "max_offtracking": worst}

    def apply_action(self, a):
        drive, brake = self.driver.speed(self.state, self.ep["speed"])
        inputs = dyn.Inputs(np.zeros((self.N, self.A)), drive, brake)
        inputs.steer[:, self.steer_axles_tractor] = self.frame.driver_steer[:, None]
        inputs.steer[:, self.trailer_steer_axles] = a * self.limits
        return inputs

    def evaluate(self, prev, frame, info):
        c = self.cfg
        off = np.abs(frame.offtracking).sum(axis=1)
        fail = frame.jackknife | frame.rollover.any(axis=1)
        at_end = frame.front_s >= self.routes.length
        a = frame.trailer_steer / self.limits
        reward = -c["reward_offtracking"] * off - c["reward_effort"] * (a ** 2).mean(axis=1) \
            - c["reward_max_offtracking"] * (frame.max_offtracking - prev.max_offtracking) \
            + np.where(fail, c["reward_failure"], 0.0)
        self.failed |= fail
        success = ~self.failed & (info["max_offtracking_m"] <= c["success_offtracking_m"])
        info["route_progress"] = np.clip(frame.front_s / self.routes.length, 0.0, 1.0)
        return reward, fail | at_end, success


class ArticTrailerSteerEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = TrailerSteerTask


class ArticTrailerSteerVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = TrailerSteerTask
