"""ArticReverse-v0: back the trailer's rear to a loading dock, with tyres, inertia and load (issue 14).

## Description
The truck backer-upper on the dynamic core. A loading bay: the dock face is the line x = 0 of the dock frame,
two side walls run out from it at y = +- ``bay_half_width_m`` for ``wall_length_m``; the bay's centreline is
the +x axis. The combination (default ``tractor-semitrailer``) starts at rest facing out of the bay, its
rearmost unit's rear ``start_distance_m`` from the dock, ``start_lateral_m`` off the centreline, the
rearmost unit's heading ``start_heading_deg`` off the centreline and every coupling articulated by
``start_articulation_deg`` (all uniform in their ranges; a pose with a unit already against a wall is drawn
again, up to 50 times: arguments that leave no clear pose start against a wall and fail at the first step). Reversing is open-loop unstable: with the steer
held straight the articulation grows until the combination jack-knifes or a unit hits a wall. The agent
steers the tractor and commands the speed (reverse, or forward to pull up).

## Action space
``Box(-1, 1, (2,))``:

| index | action | scaling |
|-------|--------|---------|
| 0 | tractor front road-wheel steer angle command | x ``steer_max_deg`` (the core's steer rate limit applies) |
| 1 | target speed of the speed controller | ``reverse_speed_kmh`` + a x ``speed_span_kmh`` (default -5.4 + 7.2 a km/h: -12.6 .. +1.8) |

Zero action is the plain driver: steer straight, reversing at ``reverse_speed_kmh``. The speed controller
is the driver's (reverse gear for a negative target; through zero it brakes to a stop before the drive
engages in the other direction).

## Observation space
``Box(-10, 10, (n,), float32)``, declared as named blocks (``ReverseTask.observation_blocks``):
n = 2C + 7 (default vehicle ``tractor-semitrailer``: 9):

| entries | block | observation | normalisation |
|---|---|---|---|
| 1 | ``dock_x`` | rear centre of the rearmost unit: distance out from the dock | / 20 m |
| 1 | ``dock_lateral`` | rear centre of the rearmost unit: lateral offset from the centreline | / ``bay_half_width_m`` |
| 1 | ``dock_heading`` | heading error of the rearmost unit (its heading minus the centreline's, wrapped) | / 0.5 rad |
| C | ``articulation`` | articulation angle of each coupling, front to rear | / 0.5 rad |
| C | ``articulation_rate`` | articulation rate of each coupling | / 0.5 rad/s |
| 1 | ``speed`` | tractor longitudinal speed | / 2 m/s |
| 1 | ``lateral_speed`` | tractor lateral speed | / 0.5 m/s |
| 1 | ``yaw_rate`` | tractor yaw rate | / 0.5 rad/s |
| 1 | ``steer`` | tractor front steer angle | / ``steer_max_deg`` |

## Rewards
Per step: ``reward_progress`` x the decrease of the distance from the rear centre to the dock point (m)
- ``reward_time``; ``reward_success`` on docking, ``reward_failure`` on a failure.

## Episode end
Terminated when the rear centre of the rearmost unit reaches ``dock_reach_m`` from the dock face: success if
it is within ``dock_tolerance_m`` of the centreline, its heading within ``dock_heading_tolerance_deg`` and
the tractor slower than ``success_speed_kmh``, else the failure ``missed_dock``. Other failures: ``jackknife``
(any |articulation| > ``jackknife_deg``, standing for the units' contact limit), ``wall`` (a corner of any
unit's outline past a side wall within its length, or behind the dock face: a geometric check of the unit
rectangles; the walls are straight, so corners suffice while a wall's open end is not inside an outline),
``rollover``. Truncated after ``max_episode_steps`` (a time-out: neither success nor one of these failures, so
``info['failure']`` stays ``none``; the TimeLimit wrapper of ``gym.make`` truncates single envs). ``info`` adds ``failure``,
``dock_x_m``, ``dock_lateral_m``, ``dock_heading_deg`` (the rear's pose in the dock frame) and their
magnitudes ``dock_lateral_error_m``, ``dock_heading_error_deg`` (``episode_metrics``: ``artic evaluate``
reports their means at the episodes' ends).

## Arguments
``gymnasium.make("ArticReverse-v0", vehicle="tractor-semitrailer", model="yaw-roll", render_mode=None,
**overrides)``: ``vehicle="car-trailer"`` for a car and trailer (give it a matching bay, e.g.
``bay_half_width_m=2.5``), multi-trailer combinations (``b-double``, ...) as a hard mode; ``model="spatial"``
runs seed 000's 6-DOF model; ``mu`` (a range) the road friction; every key of
``configs/envs/ArticReverse-v0.yaml`` can be overridden.

## Version history
- v0: first release; the observation declared as named blocks read from the post-step frame (values
  unchanged), wider default start poses (2 m, 12 deg, 8 deg of articulation).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import dynamics as dyn
from ..dynamics.common import wrap_angle
from ..roads import Route
from .base import ArticTask
from .frame import Frame, ObsBlock
from .shells import ArticEnv, ArticVectorEnv

# failure kinds of this task (info['failure']); index 0 is "none"
REVERSE_FAILURES = ("none", "jackknife", "wall", "missed_dock", "rollover")
REVERSE_FAILURE_NAMES = np.array(REVERSE_FAILURES, dtype=object)
START_POSE_TRIES = 50  # draws of a start pose clear of the walls (then the last one stands)


def unit_corners(state: dyn.State, params, cg=None) -> np.ndarray:
    """World corners (N, U, 4, 2) of every unit's outline rectangle (front_x_m .. rear_x_m, width_m)."""
    cg = dyn.unit_positions(state, params) if cg is None else cg
    xf, xr = params.unit_field("xf"), params.unit_field("xr")
    w = 0.5 * params.unit_field("w")
    bx = np.stack([xf, xf, xr, xr], axis=-1)  # (N, U, 4)
    by = np.stack([w, -w, -w, w], axis=-1)
    c, s = np.cos(state.yaw)[..., None], np.sin(state.yaw)[..., None]
    return np.stack([cg[..., 0:1] + c * bx - s * by, cg[..., 1:2] + s * bx + c * by], axis=-1)


def wall_contact(corners: np.ndarray, half_width: float, wall_length: float) -> np.ndarray:
    """(N,) bool: a corner (N, U, 4, 2) behind the dock face (x < 0) or past a side wall (|y| > half width
    with 0 <= x <= wall length)."""
    x, y = corners[..., 0], corners[..., 1]
    hit = (x < 0.0) | ((np.abs(y) > half_width) & (x <= wall_length))
    return hit.any(axis=(1, 2))


@dataclass(frozen=True)
class ReverseFrame(Frame):
    dock_pose: np.ndarray  # (N, 3) rearmost unit's rear centre (x out from the dock, y) in the dock frame, m, and
    # its heading minus the centreline's, wrapped, rad
    front_steer: np.ndarray  # (N,) tractor front road-wheel steer angle, rad
    wall: np.ndarray  # (N,) bool: a corner of some unit's outline behind the dock face or past a side wall


class ReverseTask(ArticTask):
    env_id = "ArticReverse-v0"
    route_capacity = 512
    episode_metrics = ("dock_lateral_error_m", "dock_heading_error_deg")
    failure_kinds = REVERSE_FAILURES[1:]
    frame_cls = ReverseFrame
    observation_blocks = (
        ObsBlock("dock_x", "1", "dock_pose", 20.0, "m", "rear centre of the rearmost unit: distance out from the dock",
                 index=0),
        ObsBlock("dock_lateral", "1", "dock_pose", "bay_half_width_m", "m",
                 "rear centre of the rearmost unit: lateral offset from the centreline", index=1),
        ObsBlock("dock_heading", "1", "dock_pose", 0.5, "rad",
                 "heading error of the rearmost unit (its heading minus the centreline's, wrapped)", index=2),
        ObsBlock("articulation", "C", "articulation", 0.5, "rad", "articulation angle of each coupling, front to rear"),
        ObsBlock("articulation_rate", "C", "articulation_rate", 0.5, "rad/s", "articulation rate of each coupling"),
        ObsBlock("speed", "1", "speed", 2.0, "m/s", "tractor longitudinal speed"),
        ObsBlock("lateral_speed", "1", "lateral_speed", 0.5, "m/s", "tractor lateral speed"),
        ObsBlock("yaw_rate", "1", "yaw_rate", 0.5, "rad/s", "tractor yaw rate", index=0),
        ObsBlock("steer", "1", "front_steer", "steer_max_rad", "rad", "tractor front steer angle",
                 scale_text="/ ``steer_max_deg``"),
    )

    def setup(self):
        if self.C == 0:
            raise ValueError(f"{self.env_id}: vehicle {self.vehicle.name!r} has no coupling; reversing a trailer "
                             "needs an articulated vehicle")
        self.steer_max_rad = math.radians(self.cfg["steer_max_deg"])
        self.u_ref = np.zeros(self.N)

    @property
    def action_size(self):
        return 2

    def default_route(self):
        # the bay's centreline, out from the dock (the driver's projection and lane error use it)
        return Route([{"straight": {"length_m": 120.0}}], ds=0.5, tail_m=20.0, lead_m=20.0)

    def sample_episode(self, rng):
        return {"speed": 0.0, "mu": rng.uniform(*self.cfg["mu"]), **self._draw_pose(rng)}

    def make_route(self, ep):
        if not hasattr(self, "_route"):
            self._route = self.default_route()
        return self._route

    def _start_state(self, i: int):
        """The episode's start state (and its single-environment parameters): the rearmost unit's rear at
        (distance, lateral) heading ``heading``, the chain bent by ``articulation``, at rest."""
        ep = {k: v[i] for k, v in self.ep.items()}
        pi = self.variant_params(ep.get("load", 1.0), np.full((self.A, 2), float(ep["mu"])))
        art = np.atleast_1d(ep["articulation"])
        x, y, yaw0 = dyn.pose_from_rear(pi, (ep["distance"], ep["lateral"]), float(ep["heading"]), art)
        return dyn.initial_state(pi, speed=0.0, yaw=yaw0, x=x, y=y, articulation=art), pi

    def _draw_pose(self, rng) -> dict:
        c = self.cfg
        return {"distance": rng.uniform(*c["start_distance_m"]), "lateral": rng.uniform(*c["start_lateral_m"]),
                "heading": math.radians(rng.uniform(*c["start_heading_deg"])),
                "articulation": np.radians(rng.uniform(*c["start_articulation_deg"], size=self.C))}

    def on_reset(self, idx):
        c = self.cfg
        for i in idx:  # the episode's own start pose replaces the route start of the common reset
            i = int(i)
            for _ in range(START_POSE_TRIES):  # a pose with a unit already against a wall is drawn again
                si, pi = self._start_state(i)
                if not wall_contact(unit_corners(si, pi), c["bay_half_width_m"], c["wall_length_m"])[0]:
                    break
                for k, v in self._draw_pose(self.rngs[i]).items():
                    self.ep[k][i] = v
            else:  # none clear: the last draw stands
                si, _ = self._start_state(i)
            self.state.assign(i, si)
        self.u_ref[idx] = 0.0

    def reset_info(self, i):
        return {"mu": float(self.ep["mu"][i]), "start_distance_m": float(self.ep["distance"][i]),
                "start_lateral_m": float(self.ep["lateral"][i]),
                "start_heading_deg": float(np.degrees(self.ep["heading"][i])),
                "start_articulation_deg": float(np.degrees(self.ep["articulation"][i][0]))}

    def rear_pose(self) -> np.ndarray:
        """(N, 3): the rearmost unit's rear centre (x, y) in the dock frame and its heading error (rad), of the
        current frame."""
        return np.asarray(self.frame.dock_pose)

    def frame_fields(self, base, prev, reset):
        st, c = base["state"], self.cfg
        rear = base["geo"]["rear"][:, -1]
        corners = unit_corners(st, self.params, base["geo"]["cg"])
        return {"dock_pose": np.concatenate([rear, wrap_angle(st.yaw[:, -1:])], axis=1),
                "front_steer": st.steer[:, self.steer_axles_tractor[0]].copy(),
                "wall": wall_contact(corners, c["bay_half_width_m"], c["wall_length_m"])}

    def apply_action(self, a):
        c = self.cfg
        inputs = dyn.Inputs.zeros(self.params)
        inputs.steer[:, self.steer_axles_tractor] = (a[:, 0] * math.radians(c["steer_max_deg"]))[:, None]
        self.u_ref = (c["reverse_speed_kmh"] + a[:, 1] * c["speed_span_kmh"]) / 3.6
        inputs.drive[:], inputs.brake[:] = self.driver.speed(self.state, self.u_ref)
        return inputs

    def evaluate(self, prev, frame, info):
        c = self.cfg
        pose = frame.dock_pose
        docked = pose[:, 0] <= c["dock_reach_m"]
        aligned = (np.abs(pose[:, 1]) <= c["dock_tolerance_m"]) \
            & (np.abs(pose[:, 2]) <= math.radians(c["dock_heading_tolerance_deg"])) \
            & (np.hypot(frame.speed, frame.lateral_speed) * 3.6 <= c["success_speed_kmh"])
        fail = np.zeros(self.N, np.int64)
        fail[docked & ~aligned] = REVERSE_FAILURES.index("missed_dock")
        fail[frame.wall] = REVERSE_FAILURES.index("wall")
        fail[info["jackknife"]] = REVERSE_FAILURES.index("jackknife")
        fail[info["rollover"]] = REVERSE_FAILURES.index("rollover")
        success = docked & aligned & (fail == 0)
        terminated = success | (fail > 0)
        progress = np.hypot(prev.dock_pose[:, 0], prev.dock_pose[:, 1]) - np.hypot(pose[:, 0], pose[:, 1])
        reward = (c["reward_progress"] * progress - c["reward_time"]
                  + np.where(success, c["reward_success"], 0.0)
                  + np.where(terminated & ~success, c["reward_failure"], 0.0))
        info["failure"] = REVERSE_FAILURE_NAMES[fail]
        info["dock_x_m"] = pose[:, 0].copy()
        info["dock_lateral_m"] = pose[:, 1].copy()
        info["dock_heading_deg"] = np.degrees(pose[:, 2])
        info["dock_lateral_error_m"] = np.abs(info["dock_lateral_m"])
        info["dock_heading_error_deg"] = np.abs(info["dock_heading_deg"])
        return reward, terminated, success

    def draw_scene(self, ax, i: int) -> None:
        """The bay for :class:`artic_env.render.Renderer`: dock face and side walls, the dock tolerance."""
        c = self.cfg
        W, L, tol = c["bay_half_width_m"], c["wall_length_m"], c["dock_tolerance_m"]
        ax.plot([0.0, 0.0], [-W - 3.0, W + 3.0], color="k", lw=3)
        for sgn in (-1.0, 1.0):
            ax.plot([0.0, L], [sgn * W, sgn * W], color="0.2", lw=2.5)
        ax.plot([0.0, 0.0], [-tol, tol], color="tab:green", lw=6)
        ax.plot([0.0, L + 30.0], [0.0, 0.0], color="0.6", lw=1, ls="--")


class ArticReverseEnv(ArticEnv):
    __doc__ = __doc__
    task_cls = ReverseTask


class ArticReverseVectorEnv(ArticVectorEnv):
    __doc__ = __doc__
    task_cls = ReverseTask
