"""The simulated driver of seed 001 section 4, batched, and brake profiles for scenarios.

Lateral: the front axle centre of the tractor follows the route. Seed 001 uses proportional control
on the lateral error of a single preview point (preview 0 m in its simulations), front steer limited
to 45 degrees. With zero preview a pure proportional law on the front axle error needs the heading
of the front wheels too, so this driver uses the front-axle (Stanley) form of it:

    delta = k_psi * (psi_route(s_p) - psi_tractor) + atan(k_e * e_p / (|u| + u_soft))

where e_p is the lateral error of the preview point (front axle centre plus ``preview_m`` ahead;
positive to the right of the route, so a positive error steers left) and psi_route(s_p) the route
heading there. At low speed it places the front wheels along the route tangent, so it steers the
kinematic angle of a steady turn without any model of the vehicle.

Longitudinal: proportional speed control (seed 001 section 4.2), a_cmd = k_v (u_ref - u). The gear
follows the sign of the target: forward for u_ref >= 0, reverse for u_ref < 0 (the drive torque is then
negative). A command along the gear's direction becomes drive torque on the driven axle(s), one against
it service braking in proportion to each wheel's static load. Gear change through zero: while the
vehicle still rolls against the gear faster than ``shift_speed`` (forward with reverse selected, or
backwards with forward selected) the command brakes it instead of driving, so the drive only engages
near standstill. Forward with the vehicle rolling forward this is the seed's law unchanged.

In reverse the steering law is the same (front-axle point on the route, heading term): it keeps the
tractor on the route but does nothing to stabilise a trailer, whose articulation is open-loop
unstable in reverse (a reversing controller, e.g. ``artic_env.control.reverse``, steers for that).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics import State, geometry, static_loads
from ..dynamics.common import wrap_angle
from ..dynamics.params import G, Params
from ..roads import Route, RouteBatch


@dataclass
class DriverGains:
    preview_m: float = 0.0
    lateral_gain: float = 1.0  # k_e, 1/s (per m of error at 1 m/s)
    heading_gain: float = 1.0  # k_psi
    soft_speed: float = 1.0  # u_soft, m/s
    speed_gain_per_s: float = 1.0  # k_v, (m/s^2) per (m/s)
    shift_speed: float = 0.3  # m/s: rolling against the selected gear faster than this brakes instead of driving


class Driver:
    """Route-following steering and speed holding for N environments, each on its own route (a
    RouteBatch; a single Route is used for every environment)."""

    # segments searched behind and ahead of the last projection when the preview point is projected again
    window_back, window_ahead = 6, 16

    def __init__(self, route: Route | RouteBatch, params: Params, gains: DriverGains | None = None):
        if isinstance(route, Route):
            route = RouteBatch([route] * params.n_envs)
        self.route = route
        self.params = params
        self.gains = gains or DriverGains()
        self.hint = None
        self.mass = params.total_mass()
        self.static_fz = static_loads(params)
        drive_axles = [k for k, (_, _, a) in enumerate(params.vehicle.axle_list) if a.driven]
        self.drive_R = params.axle_field("r")[:, drive_axles[0]]
        self.last = None

    def reset(self, state: State, mask=None, front_axle=None) -> None:
        """Locate the preview point on the route for the environments in ``mask`` (a whole-route
        search for those; the others keep their position). ``front_axle`` as in ``steer``."""
        pts = self.preview_point(state, front_axle)
        reset = np.ones(len(pts), bool) if (mask is None or self.hint is None) else np.asarray(mask, bool)
        proj = self.route.project_tracked(pts, self.hint, reset, back=self.window_back, ahead=self.window_ahead)
        self.hint = proj.index
        self.last = proj

    def _front_axle(self, state: State):
        geo = geometry(state, self.params)
        return geo["axle"][:, 0], geo

    def preview_point(self, state: State, front_axle=None) -> np.ndarray:
        """The preview point (N, 2): the front axle centre (``front_axle``, or from ``state``'s geometry)
        plus ``preview_m`` along the tractor's heading."""
        fa = self._front_axle(state)[0] if front_axle is None else front_axle
        psi = state.yaw[:, 0]
        L = self.gains.preview_m
        return fa + L * np.stack([np.cos(psi), np.sin(psi)], -1)

    _preview_point = preview_point

    def command(self, state: State, proj) -> np.ndarray:
        """Front road-wheel steer command (N,), rad, from ``state`` and the route projection ``proj`` of its
        preview point (the environments compute that projection once per step, in their frame)."""
        g = self.gains
        u = state.vel[:, 0, 0]
        e = -proj.lateral  # positive when the vehicle is right of the route
        return g.heading_gain * wrap_angle(proj.heading - state.yaw[:, 0]) + np.arctan(
            g.lateral_gain * e / (np.abs(u) + g.soft_speed))

    def steer(self, state: State, front_axle=None) -> tuple[np.ndarray, "object"]:
        """Front road-wheel steer command (N,), rad, and the route projection of the preview point
        (windowed around the last one). ``front_axle`` (N, 2), if given, is the front axle centre of
        ``state`` (saves a geometry pass)."""
        pts = self.preview_point(state, front_axle)
        proj = self.route.project(pts, hint=self.hint, back=self.window_back, ahead=self.window_ahead)
        self.hint = proj.index
        self.last = proj
        return self.command(state, proj), proj

    def front_s(self, proj=None) -> np.ndarray:
        """Distance along the route of the front axle (N,): that of the preview point in ``proj`` (default: the
        last projection) minus the preview distance."""
        return (self.last if proj is None else proj).s - self.gains.preview_m

    def speed(self, state: State, u_ref) -> tuple[np.ndarray, np.ndarray]:
        """Drive torque (N,) and service brake torques (N, A, 2) holding the speed ``u_ref`` (m/s, negative:
        reverse gear, negative drive torque)."""
        u_ref = np.asarray(u_ref, float)
        u = state.vel[:, 0, 0]
        a_cmd = self.gains.speed_gain_per_s * (u_ref - u)
        reverse = u_ref < 0.0
        along = np.where(reverse, a_cmd < 0, a_cmd > 0)  # the command pushes in the gear's direction
        against = np.where(reverse, u > self.gains.shift_speed, u < -self.gains.shift_speed)
        traction = along & ~against
        drive = np.where(traction, a_cmd * self.mass * self.drive_R, 0.0)
        decel = np.where(traction, 0.0, np.abs(a_cmd))
        brake = service_brake(self.params, self.static_fz, decel)
        return drive, brake


def service_brake(params: Params, static_fz: np.ndarray, decel: np.ndarray) -> np.ndarray:
    """Brake torque per wheel side for a deceleration demand (N,) m/s^2, distributed in proportion to
    each wheel's static load (ideal distribution), limited by each brake's capacity."""
    T = (np.asarray(decel, float)[:, None, None] / G) * static_fz * params.axle_field("r")[:, :, None]
    return np.minimum(T, params.axle_field("tbmax")[:, :, None])


@dataclass
class BrakeProfile:
    """Pedal straight to the brakes: from ``start`` the level ramps to ``level`` (fraction of every
    brake's capacity) in ``ramp_s``; ``factors`` (A, 2) scales each wheel (0 = no brake there)."""

    level: float
    ramp_s: float
    factors: np.ndarray

    def torque(self, params: Params, elapsed: np.ndarray) -> np.ndarray:
        ramp = np.clip(np.asarray(elapsed, float) / max(self.ramp_s, 1e-9), 0.0, 1.0)
        ramp = np.where(np.asarray(elapsed) >= 0, ramp, 0.0)
        return (self.level * ramp)[:, None, None] * params.axle_field("tbmax")[:, :, None] * self.factors[None]
