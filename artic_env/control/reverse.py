"""Classical reversing controller for ArticReverse-v0: LQR on the linearised kinematic reversing model.

The plant is the kinematic (no tyre slip) chain of REFERENCES.md "Kinematics", linearised about straight
reversing along the dock's centreline at the speed v = ``reverse_speed_kmh`` < 0 of the env's zero speed
action. With psi_0 the tractor's heading and psi_i the trailing units':

    psi_0' = v delta / L_0
    psi_i' = [v (psi_{i-1} - psi_i) - c_{i-1} psi_{i-1}'] / L_i       (sin Gamma ~ Gamma, cos Gamma ~ 1)
    y'     = v psi_{U-1}

where L_0 is the tractor's wheelbase (front axle to the no-slip point of its rear axles), L_i the distance
from unit i's front coupling to its no-slip point (the axle group's centre, with the equivalent wheelbase
L + sum d^2 / (n L) of a multi-axle group) and c_{i-1} the distance of that coupling behind unit i-1's
no-slip point; y is the lateral offset, from the centreline, of the rearmost unit's no-slip point. The
state x = (y, psi_0, ..., psi_{U-1}) is controllable from delta for any chain; the discrete-time LQR
(zero-order hold at the env's dt, Q = diag(1/y_s^2, 1/psi_s^2 ...), R = 1/delta_s^2) gives delta = -K x,
clipped to the steer limit. The reference path is the centreline itself (the straight equilibrium ends at
the dock), so no separate planner is needed for starts within the env's ranges. The speed action is zero
(reversing at ``reverse_speed_kmh``). It reads the task's state (poses in the dock frame), like the
trailer-steering controllers.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm, solve_discrete_are

from ..dynamics.common import wrap_angle


def _task(env):
    e = env
    while not hasattr(e, "task") and hasattr(e, "env"):
        e = e.env
    return e.task if hasattr(e, "task") else e.unwrapped.task


def chain_geometry(params, n: int = 0):
    """(L (U,), c (C,), x_noslip (U,)) of the kinematic chain for environment ``n`` of ``params``."""
    U, C = params.n_units, params.n_couplings
    x = params.axle_field("x")[n]
    smax = params.axle_field("smax")[n]
    unit = params.axle_unit
    xf, xr = params.coupling_field("xf")[n], params.coupling_field("xr")[n]
    xns = np.zeros(U)
    L = np.zeros(U)
    for i in range(U):
        ax = x[(unit == i) & ~((i == 0) & (smax > 0))]  # the tractor's no-slip point from its unsteered axles
        if ax.size == 0:
            raise ValueError(f"unit {i} has no unsteered axle: no kinematic no-slip point")
        ref = x[(unit == 0) & (smax > 0)].max() if i == 0 else xr[i - 1]
        Lg = ref - ax.mean()
        Leq = Lg + ((ax - ax.mean()) ** 2).sum() / (ax.size * Lg)
        L[i] = Leq
        xns[i] = ref - Leq
    c = np.array([xns[j] - xf[j] for j in range(C)])
    return L, c, xns


def reversing_model(L, c, v: float):
    """Continuous-time (A, B) of the linearised kinematic chain (module docstring), x = (y, psi_0 .. psi_{U-1})."""
    U = len(L)
    n = U + 1
    A = np.zeros((n, n))
    B = np.zeros(n)
    # rows of psi_i' as (coefficients over x, coefficient of delta)
    rows = [(np.zeros(n), v / L[0])]
    for i in range(1, U):
        ra, rb = rows[i - 1]
        a = -c[i - 1] * ra / L[i]
        a[i] += v / L[i]       # psi_{i-1}: state index i (y is 0)
        a[i + 1] -= v / L[i]   # psi_i
        rows.append((a, -c[i - 1] * rb / L[i]))
    for i, (a, b) in enumerate(rows):
        A[i + 1] = a
        B[i + 1] = b
    A[0, U] = v
    return A, B


def dlqr(A, B, dt: float, Q, R: float):
    """Zero-order-hold discretisation and the discrete-time LQR gain K (delta = -K x)."""
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = B
    E = expm(M * dt)
    Ad, Bd = E[:n, :n], E[:n, n:]
    P = solve_discrete_are(Ad, Bd, Q, np.array([[R]]))
    K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    return K[0], Ad, Bd


class ReversingLQR:
    """The LQR reversing law for a combination (``params``, environment 0's geometry) reversing at ``v`` < 0
    with control step ``dt``: ``delta = law(yaw, rear_lateral, ref_heading)`` from every unit's yaw (N, U), the
    lateral offset (N,) of the rearmost unit's rear end from the reference line (positive left) and the
    line's heading (N,); clipped to +- ``steer_max`` (rad). The weights' scales (0.3 m, 3 deg per heading,
    10 deg of steer) were chosen on ArticReverse-v0 seeds 0-199 (tractor-semitrailer), from a 12-point grid
    in which the neighbours of this choice all docked 200 of 200."""

    def __init__(self, params, v: float, dt: float, steer_max: float, y_scale: float = 0.3,
                 heading_scale_deg: float = 3.0, steer_scale_deg: float = 10.0):
        if not v < 0.0:
            raise ValueError(f"the reversing LQR needs a negative (reverse) design speed, got {v} m/s")
        self.v, self.steer_max = float(v), float(steer_max)
        self.L, self.c, self.xns = chain_geometry(params)
        A, B = reversing_model(self.L, self.c, self.v)
        U = params.n_units
        q = np.array([1.0 / y_scale ** 2] + [1.0 / math.radians(heading_scale_deg) ** 2] * U)
        self.K, self.Ad, self.Bd = dlqr(A, B, dt, np.diag(q), 1.0 / math.radians(steer_scale_deg) ** 2)
        # rear end of the rearmost unit to its no-slip point, along the unit
        self.rear_to_noslip = float(self.xns[-1] - params.unit_field("xr")[0, -1])

    def state(self, yaw, rear_lateral, ref_heading):
        psi = wrap_angle(np.asarray(yaw) - np.asarray(ref_heading)[:, None])
        y = rear_lateral + self.rear_to_noslip * np.sin(psi[:, -1])
        return np.concatenate([y[:, None], psi], axis=1)

    def __call__(self, yaw, rear_lateral, ref_heading):
        x = self.state(yaw, rear_lateral, ref_heading)
        return np.clip(-x @ self.K, -self.steer_max, self.steer_max)


class ReverseLQR:
    """:class:`ReversingLQR` to the dock (reference line: the bay's centreline, heading 0) as normalised
    ArticReverse-v0 actions; the speed action stays 0 (reversing at ``reverse_speed_kmh``)."""

    name = "lqr"

    def __init__(self, env, **gains):
        self.task = task = _task(env)
        if getattr(task, "env_id", "") != "ArticReverse-v0":
            raise ValueError("lqr is the reversing controller of ArticReverse-v0")
        self.steer_max = math.radians(task.cfg["steer_max_deg"])
        v = task.cfg["reverse_speed_kmh"] / 3.6
        if v >= 0.0:
            raise ValueError("lqr: reverse_speed_kmh must be negative")
        self.law = ReversingLQR(task.params, v, task.dt, self.steer_max, **gains)

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        t = self.task
        N = t.N
        delta = self.law(t.state.yaw, t.rear_pose()[:, 1], np.zeros(N))
        a = np.zeros((N, 2), dtype=np.float32)
        a[:, 0] = delta / self.steer_max
        return a
