"""Trailer steering laws of seed 001 section 5: unsteered, and path-following, for any chain of units.

Seed 001's law (Jujnovich 2005, Cheng 2009): the follow point at the rear end of a steered unit tracks
the path traced by the lead point, the tractor's fifth wheel (hitch 0). For unit i with its front
coupling at x_h and its rear end (follow point) at x_F in the unit's frame, L_F = x_h - x_F, and the
velocity (u_h, v_h) of that coupling in the unit's frame, the follow point's velocity is asked to point
along the recorded hitch-0 path at the follow point, turned towards it by the lateral error e (positive
left of the path):

    chi = theta_path - psi_i - atan(k e),        v_F* = u_h tan(chi)
    r_i* = (v_h - v_F*) / L_F                     (rigid body: v(x) = v_h - r_i (x_h - x))
    t_a* = tan(delta_a*) = (v_h - r_i* (x_h - x_a)) / u_h     for every steerable axle a of the unit,

the kinematic (no tyre slip) steer angle that makes the unit yaw at r_i*. The seed takes the hitch
velocity from the leading unit assuming no sideslip at its fixed axles, which keeps the loop free of
the fast tyre-slip feedback through the coupling (and leaves the seed's small steady error, 0.13 m).

As printed this does not carry over to dollies and multi-trailer chains, for two reasons:

1. The unit ahead of a semitrailer towed by a dolly (or of a B-double's rear trailer) is itself steered
   and has no fixed axles, so "zero sideslip at the leading unit's fixed axles" gives no hitch velocity.
   Here the kinematic velocity is propagated down the chain from the tractor. On unit k, the lateral
   velocity at x is w_k(x) = w_k0 + r_k (x - x_k0), with (w_k0, x_k0) = (0, centre of the fixed axles)
   if unit k has fixed axles (the seed's assumption) and (v_h,k, x_h,k) if all its axles steer. Coupling
   j = k - 1 at x_c on unit j and x_h on unit k, articulation G = psi_j - psi_k:

       u_h,k = cos G u_j - sin G w_j(x_c),        v_h,k = sin G u_j + cos G w_j(x_c),

   starting from u_0 (measured) and w_0(x) = r_0 (x - x_00) (no sideslip at the tractor's rear axles);
   only measured yaw rates and geometry enter, never a steered unit's own tyre slip.
2. The follow point of every unit is its own rear end, but the unit it tows hangs on its rear coupling
   (a dolly's fifth wheel, a B-trailer's fifth wheel over its axle group), which sits inside the path
   (a chord's sagitta) when the towing unit's ends are on it. The towed semitrailer must then steer its
   rear out further, and with the A-trailer limits of seed 001 (16.7/16.7/23.5 deg) its axles saturate
   in a 12.5 m roundabout: the printed law leaves it 0.3-1.0 m inside while the unit ahead tracks
   exactly. Two steps fix what can be fixed:

   a. Saturation: when an axle's t_a* exceeds its limit T_a, the other axles of the unit make up the
      yaw moment about the coupling that the kinematic angles would give (linear tyres, cornering
      stiffness C_a = coefficient x current load, lever l_a = x_h - x_a):

          t_a = clip(t_a* + lam, -T_a, T_a),   lam such that  sum_a C_a l_a t_a = sum_a C_a l_a t_a*

      (lam = 0 while no axle saturates: the seed's law; bisection otherwise). Its saturation level
      s_i = clip((|sum C l t*| / sum C l T - s0) / (1 - s0), 0, 1) says how far the demand exceeds reach.
   b. Meeting half-way: a unit that tows a steered unit k = i + 1 steers on the error
      e_i + s_k e_k instead of e_i. When unit k is saturated (s_k = 1) the pair settles at e_i = -e_k:
      the towing unit's rear end moves out of the path by as much as the towed unit stays inside,
      the smallest largest error of the two that the geometry allows; with s_k = 0 it is the seed's law.

What the limits allow (roundabout-450: front axle on 11.475 m, 10 km/h). With no tyre slip a unit whose
ends lie on circles R_k (coupling) and R_e (rear end) about the centre turns about the point at
d = (L^2 + R_k^2 - R_e^2) / (2 L) behind the coupling (L = x_h - x_F) and y = sqrt(R_k^2 - d^2) to the
side, and axle a needs tan(delta_a) = (x_h - d - x_a) / y. The tractor-semitrailer's trailer needs
4/12/20 deg and the A-double's first semitrailer 5/13/20 deg, inside 16.7/16.7/23.5; the A-triple's
semitrailers (kingpin 9.33 m ahead of the tri-axle centre) need 11/20/28 deg and the B-double's rear
trailer (kingpin 0.9 m inside the path on the B-trailer's fifth wheel) 16/25/32 deg
(tests/test_trailer_steering.py); moment allocation recovers most of it
through tyre scrub, and meeting half-way splits the rest: steady errors of about 0.45 m (B-double lead
and rear trailer) and 0.35 m (A-triple dolly / semitrailer pairs). The tractor-semitrailer and the
A-double stay within 0.02 m. Each angle is clipped to its axle's limit (seed 001 section 5).
"""
from __future__ import annotations

import numpy as np

from ..dynamics import State, geometry
from ..dynamics.params import Params
from ..metrics import PathHistory

STEERING_LAWS = ("unsteered", "path-following")


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def trailer_axles(params: Params) -> list[int]:
    """Global indices of the steerable axles on trailing units (unit index >= 1)."""
    return [a for a in range(params.n_axles) if params.axle_unit[a] >= 1 and params.axle_field("smax")[0, a] > 0]


class Unsteered:
    name = "unsteered"

    def __init__(self, params: Params):
        self.params = params

    def __call__(self, state: State, trail: PathHistory | None = None, reset=None) -> np.ndarray:
        return np.zeros((state.n_envs, self.params.n_axles))


class PathFollowing:
    name = "path-following"

    def __init__(self, params: Params, gain: float = 0.5, min_speed: float = 0.3, iterations: int = 40,
                 sat_start: float = 0.9, meet: bool = True):
        self.params = params
        self.gain = gain
        self.min_speed = min_speed
        self.iterations = iterations
        self.axles = trailer_axles(params)
        self.units = sorted({int(params.axle_unit[a]) for a in self.axles})
        self.unit_axles = {i: [a for a in self.axles if params.axle_unit[a] == i] for i in self.units}
        # no-slip point of each unit: the centre of its fixed (non-steerable) axles, if it has any
        self.noslip = []
        for i in range(params.n_units):
            fixed = [a for a in range(params.n_axles) if params.axle_unit[a] == i and params.axle_field("smax")[0, a] == 0]
            self.noslip.append(params.axle_field("x")[:, fixed].mean(axis=1) if fixed else None)
        self._hints: dict = {}
        self._trail_id = None
        self._sat: dict = {}
        if not 0.0 <= sat_start < 1.0:
            raise ValueError(f"sat_start must lie in [0, 1), got {sat_start!r}")
        self.sat_start = sat_start
        self.meet = meet  # False: every unit follows its own rear end only (no meeting half-way)

    def reset(self) -> None:
        """Forget where each rear end was on the trail (the next call searches the whole trail)."""
        self._hints = {}
        self._sat = {}

    def _closest(self, trail: PathHistory, i: int, pts: np.ndarray, reset: np.ndarray | None):
        """The trail point closest to unit i's rear end, searched near the last call's (the whole trail
        the first time, for a new trail, for the environments in ``reset`` and where the windowed
        search lost the point)."""
        if self._trail_id != id(trail):
            self._trail_id, self._hints, self._sat = id(trail), {}, {}
        h = self._hints.get(i)
        if h is None or h.shape[0] != pts.shape[0]:
            out = trail.closest(pts)
        else:
            out = trail.closest(pts, h)
            redo = np.abs(out[0]) > 5.0
            if reset is not None:
                redo |= reset
            if redo.any():
                r = np.nonzero(redo)[0]
                full = trail.closest(pts[r], rows=r)
                out = tuple(np.array(o) for o in out)
                for o, f in zip(out, full):
                    o[r] = f
        self._hints[i] = out[3].copy()
        return out

    def hitch_velocity(self, state: State):
        """Kinematic velocity (u_h, v_h) of each trailing unit's front coupling in that unit's frame,
        (N, U) each (column 0 unused): propagated from the tractor, see the module docstring."""
        p = self.params
        N, U = state.n_envs, p.n_units
        r = state.vel[:, :, 2]
        uh = np.zeros((N, U))
        vh = np.zeros((N, U))
        u = state.vel[:, 0, 0]  # longitudinal speed of the current unit
        # lateral velocity of the current unit at x: w0 + r (x - x0)
        if self.noslip[0] is not None:
            w0, x0 = np.zeros(N), self.noslip[0]
        else:
            w0, x0 = state.vel[:, 0, 1], np.zeros(N)
        for k in range(1, U):
            j = k - 1
            wc = w0 + r[:, j] * (p.coupling_field("xf")[:, j] - x0)  # coupling j on unit j
            G = state.yaw[:, j] - state.yaw[:, k]
            c, s = np.cos(G), np.sin(G)
            uh[:, k] = c * u - s * wc
            vh[:, k] = s * u + c * wc
            u = uh[:, k]
            if self.noslip[k] is not None:  # zero sideslip at unit k's fixed axles (seed 001)
                w0, x0 = np.zeros(N), self.noslip[k]
            else:  # a unit whose axles all steer: rigid body from its front coupling
                w0, x0 = vh[:, k], p.coupling_field("xr")[:, j]
        return uh, vh

    def _allocate(self, t_star, lim_t, w):
        """Tangents t_a = clip(t*_a + lam, -T_a, T_a) with the shift lam chosen so that the unit's
        yaw moment about its coupling, sum_a w_a t_a, equals the unclipped one (when reachable)."""
        target = (w * t_star).sum(axis=1)
        reach = (w * lim_t).sum(axis=1)
        target = np.clip(target, -reach, reach)
        lo = np.full(t_star.shape[0], -1.0) * (np.abs(t_star).max(axis=1) + lim_t.max(axis=1))
        hi = -lo
        excess = np.abs((w * t_star).sum(axis=1)) / np.maximum(reach, 1e-12)
        level = np.clip((excess - self.sat_start) / (1.0 - self.sat_start), 0.0, 1.0)
        sat = np.abs(t_star) > lim_t
        if not sat.any():
            return t_star, level
        for _ in range(self.iterations):
            lam = 0.5 * (lo + hi)
            m = (w * np.clip(t_star + lam[:, None], -lim_t, lim_t)).sum(axis=1)
            low = m < target
            lo = np.where(low, lam, lo)
            hi = np.where(low, hi, lam)
        lam = np.where(sat.any(axis=1), 0.5 * (lo + hi), 0.0)
        return np.clip(t_star + lam[:, None], -lim_t, lim_t), level

    def __call__(self, state: State, trail: PathHistory, reset: np.ndarray | None = None) -> np.ndarray:
        p = self.params
        N = state.n_envs
        cmd = np.zeros((N, p.n_axles))
        if not self.axles:
            return cmd
        geo = geometry(state, p)
        uh_all, vh_all = self.hitch_velocity(state)
        load = state.fz.sum(axis=2)  # (N, A)
        near = {i: self._closest(trail, i, geo["rear"][:, i], reset) for i in self.units}
        if reset is not None:
            for lvl in self._sat.values():
                lvl[reset] = 0.0
        for i in self.units:
            ax = self.unit_axles[i]
            uh, vh = uh_all[:, i], vh_all[:, i]
            uh_s = np.where(np.abs(uh) < self.min_speed, np.where(uh < 0, -self.min_speed, self.min_speed), uh)
            xh = p.coupling_field("xr")[:, i - 1]
            LF = xh - p.unit_field("xr")[:, i]
            left, theta = near[i][0], near[i][1]
            e = left.copy()
            k = i + 1  # the unit this one tows: when its steering is saturated, meet it half-way
            if self.meet and k in near and k in self._sat and self._sat[k].shape == e.shape:
                e += self._sat[k] * near[k][0]
            chi = _wrap(theta - state.yaw[:, i]) - np.arctan(self.gain * e)
            vF = uh_s * np.tan(np.clip(chi, -1.2, 1.2))
            r_star = (vh - vF) / LF
            xa = p.axle_field("x")[:, ax]
            t_star = (vh[:, None] - r_star[:, None] * (xh[:, None] - xa)) / uh_s[:, None]
            lim = p.axle_field("smax")[:, ax]
            w = (xh[:, None] - xa) * p.axle_field("ca")[:, ax] * load[:, ax]
            t, self._sat[i] = self._allocate(t_star, np.tan(lim), w)
            cmd[:, ax] = np.arctan(t)
        return cmd


def make_trailer_steering(name: str, params: Params, **kw):
    if name == "unsteered":
        return Unsteered(params)
    if name == "path-following":
        return PathFollowing(params, **kw)
    raise ValueError(f"unknown trailer steering {name!r}; choose from {', '.join(STEERING_LAWS)}")
