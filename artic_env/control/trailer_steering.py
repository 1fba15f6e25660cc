"""Trailer steering laws of seed 001 section 5: unsteered, and path-following.

Path-following (Jujnovich 2005, Cheng 2009): the follow point at the rear end of a steered unit tracks
the path traced by the lead point, the tractor's fifth wheel (hitch 0). For unit i with its front
coupling at x_h and follow point at x_F (unit frame, L_F = x_h - x_F), the hitch velocity (u_h, v_h)
in the unit's frame is imposed by the unit ahead. The law asks for the follow point's velocity to
point along the recorded hitch-0 path at the follow point, turned towards it by the lateral error e
(positive left of the path):

    chi = theta_path - psi_i - atan(k e),        v_F = u_h tan(chi)
    r_i* = (v_h - v_F) / L_F                     (rigid body: v(x) = v_h - r (x_h - x))
    delta_a = atan((v_h - r_i* (x_h - x_a)) / u_h)   for every steerable axle a of the unit,

the kinematic (no tyre slip) steer angle that makes the unit yaw at r_i*. As in the seed, the hitch
velocity is taken from the leading unit assuming no sideslip at its fixed axles (v_h = r (x_c - x_0),
x_0 the centre of those axles; the measured velocity where the leading unit has none); this is what
leaves the seed's small steady error, and it keeps the loop free of the fast tyre-slip feedback
through the coupling. Each angle is clipped to
its axle's limit (33.5 deg for dollies and B-trailers, 16.7/16.7/23.5 deg for A-trailers in seed 001).
"""
from __future__ import annotations

import numpy as np

from ..dynamics import State, geometry
from ..dynamics.params import A_SMAX, A_X, C_XF, C_XR, U_XR, Params
from ..metrics import PathHistory

STEERING_LAWS = ("unsteered", "path-following")


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def trailer_axles(params: Params) -> list[int]:
    """Global indices of the steerable axles on trailing units (unit index >= 1)."""
    return [a for a in range(params.n_axles) if params.axle_unit[a] >= 1 and params.axle[0, a, A_SMAX] > 0]


class Unsteered:
    name = "unsteered"

    def __init__(self, params: Params):
        self.params = params

    def __call__(self, state: State, trail: PathHistory | None = None) -> np.ndarray:
        return np.zeros((state.n_envs, self.params.n_axles))


class PathFollowing:
    name = "path-following"

    def __init__(self, params: Params, gain: float = 0.5, min_speed: float = 0.3):
        self.params = params
        self.gain = gain
        self.min_speed = min_speed
        self.axles = trailer_axles(params)
        self.units = sorted({int(params.axle_unit[a]) for a in self.axles})
        # no-slip point of each unit: the centre of its fixed (non-steerable) axles, if it has any
        self.noslip = []
        for i in range(params.n_units):
            fixed = [a for a in range(params.n_axles) if params.axle_unit[a] == i and params.axle[0, a, A_SMAX] == 0]
            self.noslip.append(params.axle[:, fixed, A_X].mean(axis=1) if fixed else None)

    def __call__(self, state: State, trail: PathHistory) -> np.ndarray:
        p = self.params
        N = state.n_envs
        cmd = np.zeros((N, p.n_axles))
        if not self.axles:
            return cmd
        geo = geometry(state, p)
        for i in self.units:
            j = i - 1  # front coupling of unit i
            G = state.yaw[:, j] - state.yaw[:, i]
            c, s = np.cos(G), np.sin(G)
            w0 = state.vel[:, j, 0]
            if self.noslip[j] is not None:  # seed 001: zero sideslip at the leading unit's fixed axles
                w1 = state.vel[:, j, 2] * (p.coup[:, j, C_XF] - self.noslip[j])
            else:
                w1 = state.vel[:, j, 1] + state.vel[:, j, 2] * p.coup[:, j, C_XF]
            uh = c * w0 - s * w1
            vh = s * w0 + c * w1
            uh_s = np.where(np.abs(uh) < self.min_speed, np.where(uh < 0, -self.min_speed, self.min_speed), uh)
            xh = p.coup[:, j, C_XR]
            xF = p.unit[:, i, U_XR]
            LF = xh - xF
            left, theta, _, _ = trail.closest(geo["rear"][:, i])
            chi = _wrap(theta - state.yaw[:, i]) - np.arctan(self.gain * left)
            vF = uh_s * np.tan(np.clip(chi, -1.2, 1.2))
            r_star = (vh - vF) / LF
            for a in self.axles:
                if p.axle_unit[a] != i:
                    continue
                xa = p.axle[:, a, A_X]
                d = np.arctan((vh - r_star * (xh - xa)) / uh_s)
                lim = p.axle[:, a, A_SMAX]
                cmd[:, a] = np.clip(d, -lim, lim)
        return cmd


def make_trailer_steering(name: str, params: Params, **kw):
    if name == "unsteered":
        return Unsteered(params)
    if name == "path-following":
        return PathFollowing(params, **kw)
    raise ValueError(f"unknown trailer steering {name!r}; choose from {', '.join(STEERING_LAWS)}")
