"""What the two dynamics models share (:mod:`.yawroll` and :mod:`.spatial` import it; neither imports the other).

- Wheels: steering with rate limits and per-wheel (Ackermann) steer angles, brake and drive torques, the
  tyre forces of every wheel, the backward-Euler wheel spin update (:func:`wheel_update`: closed form
  while the tyre is linear, bracketed regula falsi otherwise, brake lock exact) and the wheel spin rate
  of the continuous-time right-hand sides; the tyre diagnostics stored after a step.
- Road: gravity in a unit's heading frame on a road of grade and camber.
- Linear algebra: a small dense solver and 3-vector helpers (cross product, R x, R^T x).
- Checks: the finiteness limits of the state (speeds, wheel speeds) and the scan for the first bad entry.
- Angles and loads for the outputs: angle wrapping, "every wheel of one side of a unit lifted".

Private helpers of one model stay in that model's module.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..tyres import linear_limit, tyre_force, wheel_slips
from .params import A_ACKL, A_CA, A_CS, A_HT, A_R, A_SMAX, A_SRATE, G, M_CAMBER, M_GRADE

# tyre diagnostics stored per wheel (last substep): forces in the wheel frame, practical slip
# (omega R - u)/max(|u|, v_low), slip angle, quasi-static and used normal load
T_FX, T_FY, T_SLIP, T_ALPHA, T_FZQS, T_FZ = range(6)
NT = 6

# finiteness limits of the state: beyond these an integration counts as diverged (on its way to overflow)
VEL_LIMIT = 1e3  # body speeds and rates, m/s and rad/s
OMEGA_LIMIT = 1e4  # wheel speeds, rad/s
_FMAX = float(np.finfo(np.float64).max)


def wrap_angle(a):
    """Angle (scalar or array) wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


wrap_angle_jit = njit(cache=True, error_model="numpy")(wrap_angle)  # the same, for compiled code
_TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always", error_model="numpy")
def wrap_angle_fast(a):
    """``wrap_angle`` bit for bit, without the floating-point remainder when ``a + pi`` is already in [0, 2 pi)
    (there the remainder returns its argument unchanged)."""
    x = a + math.pi
    if 0.0 <= x < _TWO_PI:
        return x - math.pi
    return x % _TWO_PI - math.pi


def side_lifted(fz, axle_unit) -> np.ndarray:
    """(N, U) bool: every wheel of one side (left or right) of the unit carries no load, from per-wheel
    loads ``fz`` (N, A, 2) and each axle's unit index ``axle_unit`` (A,)."""
    axle_unit = np.asarray(axle_unit)
    U = int(axle_unit.max()) + 1 if axle_unit.size else 0
    out = np.zeros((fz.shape[0], U), bool)
    for i in range(U):
        m = axle_unit == i
        out[:, i] = (fz[:, m, 0] <= 0).all(axis=1) | (fz[:, m, 1] <= 0).all(axis=1)
    return out


@njit(cache=True, inline="always", error_model="numpy")
def cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True, inline="always", error_model="numpy")
def mv(R, x0, x1, x2):
    """R x for a 3 x 3 matrix R."""
    return (R[0, 0] * x0 + R[0, 1] * x1 + R[0, 2] * x2,
            R[1, 0] * x0 + R[1, 1] * x1 + R[1, 2] * x2,
            R[2, 0] * x0 + R[2, 1] * x1 + R[2, 2] * x2)


@njit(cache=True, inline="always", error_model="numpy")
def mtv(R, x0, x1, x2):
    """R^T x."""
    return (R[0, 0] * x0 + R[1, 0] * x1 + R[2, 0] * x2,
            R[0, 1] * x0 + R[1, 1] * x1 + R[2, 1] * x2,
            R[0, 2] * x0 + R[1, 2] * x1 + R[2, 2] * x2)


@njit(cache=True, inline="always", error_model="numpy")
def in_contact(gamma, limit):
    """True when the articulation ``gamma`` (any multiple of 2 pi off) is beyond ``limit``."""
    g = gamma if -math.pi <= gamma < math.pi else wrap_angle_jit(gamma)
    return abs(g) > limit


@njit(cache=True, error_model="numpy")
def contact_moment(gamma, gamma_rate, limit, k, c, ic, h):
    """Yaw moment on the leading unit of a coupling from the contact between the two bodies (the trailing
    unit gets its opposite): beyond the articulation limit, -sign(Gamma) max(0, k delta + c delta') with
    delta = |Gamma| - limit; k and c bounded by ic / h^2 and ic / h at the substep h (h = 0: no bound).
    ``gamma`` is the articulation (wrapped here), ``gamma_rate`` its rate. See :mod:`.contact`."""
    g = gamma if -math.pi <= gamma < math.pi else wrap_angle_jit(gamma)
    ag = abs(g)
    if ag <= limit:
        return 0.0
    sg = 1.0 if g > 0.0 else -1.0
    if h > 0.0:
        k = min(k, ic / (h * h))
        c = min(c, ic / h)
    m = k * (ag - limit) + c * sg * gamma_rate
    if m <= 0.0:  # the bodies separate faster than the spring pushes: no pull
        return 0.0
    return -sg * m


@njit(cache=True, inline="always", error_model="numpy")
def brake_torque(command, capacity):
    """The brake torque a wheel gets for a command: clipped to 0 .. its capacity."""
    return min(max(command, 0.0), capacity)


@njit(cache=True, inline="always", error_model="numpy")
def clip_drive(drive, misc_max):
    """The total drive torque clipped to +- the engine's maximum."""
    return min(max(drive, -misc_max), misc_max)


@njit(cache=True, inline="always", error_model="numpy")
def wheel_spin_rate(tdrive, tb, om, R, fx, Iw):
    """omega' = (T_drive - T_brake sign(omega) - R F_x) / I_w (continuous-time right-hand sides)."""
    sg = 1.0 if om > 0 else (-1.0 if om < 0 else 0.0)
    return (tdrive - tb * sg - R * fx) / Iw


@njit(cache=True, inline="always", error_model="numpy")
def store_tyre(tyre, a, s, fx, fy, om, R, uw, vw, vlow, fzqs, fz):
    """The diagnostics row tyre[a, s, T_*] of a wheel after a step."""
    tyre[a, s, T_FX] = fx
    tyre[a, s, T_FY] = fy
    tyre[a, s, T_SLIP] = (om * R - uw) / max(abs(uw), vlow)
    tyre[a, s, T_ALPHA] = math.atan2(vw, max(abs(uw), vlow))
    tyre[a, s, T_FZQS] = fzqs
    tyre[a, s, T_FZ] = fz


@njit(cache=True, inline="always", error_model="numpy")
def road_gravity(misc):
    """Gravity (g_x, g_y, g_z) in a unit's heading frame on a road of grade (positive uphill: g_x < 0) and
    camber (positive falling to the right: g_y < 0), g_z down into the road."""
    gr = misc[M_GRADE]
    cb = misc[M_CAMBER]
    return -G * math.sin(gr), -G * math.sin(cb), G * math.cos(gr) * math.cos(cb)


@njit(cache=True, error_model="numpy")
def gravity(misc, out):
    """:func:`road_gravity` into ``out``."""
    gx, gy, gz = road_gravity(misc)
    out[0] = gx
    out[1] = gy
    out[2] = gz


@njit(cache=True, error_model="numpy")
def solve_inplace(S, b, n):
    """Gaussian elimination with partial pivoting; b is overwritten with the solution."""
    for col in range(n):
        piv = col
        best = abs(S[col, col])
        for rr in range(col + 1, n):
            if abs(S[rr, col]) > best:
                best = abs(S[rr, col])
                piv = rr
        if piv != col:
            for cc in range(n):
                tmp = S[col, cc]
                S[col, cc] = S[piv, cc]
                S[piv, cc] = tmp
            tmp = b[col]
            b[col] = b[piv]
            b[piv] = tmp
        p = S[col, col]
        for rr in range(col + 1, n):
            fct = S[rr, col] / p
            if fct != 0.0:
                for cc in range(col, n):
                    S[rr, cc] -= fct * S[col, cc]
                b[rr] -= fct * b[col]
    for rr in range(n - 1, -1, -1):
        acc = b[rr]
        for cc in range(rr + 1, n):
            acc -= S[rr, cc] * b[cc]
        b[rr] = acc / S[rr, rr]


@njit(cache=True, inline="always", error_model="numpy")
def steer_step(steer, steer_cmd, ax, A, h):
    """Move each steerable axle's steer towards its command, within its angle limit and its rate limit over
    the substep h (in place); True if any axle moved."""
    moved = False
    for a in range(A):
        smax = ax[a, A_SMAX]
        if smax > 0.0:
            cmd = min(max(steer_cmd[a], -smax), smax)
            dmax = ax[a, A_SRATE] * h
            old = steer[a]
            steer[a] += min(max(cmd - old, -dmax), dmax)
            moved = moved or steer[a] != old
    return moved


@njit(cache=True, error_model="numpy")
def wheel_steer(steer, ax, A, dw, cw, sw):
    """Per-wheel steer angles (Ackermann where configured) from the mean steer of each axle, with their
    cosines and sines (from :func:`wheel_steer_cs`)."""
    for a in range(A):
        d = steer[a]
        L = ax[a, A_ACKL]
        if L > 0.0 and abs(d) > 1e-9:
            t = math.tan(d)
            ht = ax[a, A_HT]
            dw[a, 0] = math.atan2(L * t, L - ht * t) if d > 0 else -math.atan2(-L * t, L - ht * t)
            dw[a, 1] = math.atan2(L * t, L + ht * t) if d > 0 else -math.atan2(-L * t, L + ht * t)
        else:
            dw[a, 0] = d
            dw[a, 1] = d
    wheel_steer_cs(steer, ax, A, cw, sw)


@njit(cache=True, error_model="numpy")
def wheel_steer_cs(steer, ax, A, cw, sw):
    """Cosines and sines of the per-wheel steer angles of :func:`wheel_steer`, without the angles (all
    the kernel needs). The Ackermann angles atan2(L t, L -+ h t), t = tan of the axle's mean steer, have
    cos = (L -+ h t) / r and sin = L t / r with r the hypotenuse: no inverse trigonometry; unsteered
    wheels skip the trigonometry."""
    for a in range(A):
        d = steer[a]
        L = ax[a, A_ACKL]
        if d == 0.0:
            for s in range(2):
                cw[a, s] = 1.0
                sw[a, s] = 0.0
        elif L > 0.0 and abs(d) > 1e-9:
            t = math.tan(d)
            ht = ax[a, A_HT]
            lt = L * t
            for s in range(2):
                xs = L - ht * t if s == 0 else L + ht * t
                r = math.sqrt(lt * lt + xs * xs)
                cw[a, s] = xs / r
                sw[a, s] = lt / r
        else:
            c = math.cos(d)
            sn = math.sin(d)
            for s in range(2):
                cw[a, s] = c
                sw[a, s] = sn


@njit(cache=True, error_model="numpy")
def wheel_tyre_forces(model, uw, vw, omega, fz, mu, ax, A, vlow, fx, fy):
    for a in range(A):
        R = ax[a, A_R]
        for s in range(2):
            sx, sy = wheel_slips(uw[a, s], vw[a, s], omega[a, s], R, vlow)
            fx[a, s], fy[a, s] = tyre_force(model, sx, sy, fz[a, s], mu[a, s], ax[a, A_CS], ax[a, A_CA])


@njit(cache=True, error_model="numpy")
def drive_torque(total, share, power, omega):
    """The wheel's share of the drive torque, limited by the engine power: |T| <= share P / |omega|."""
    t = total * share
    if share > 0.0 and abs(omega) > 1e-6:
        lim = share * power / abs(omega)
        t = min(max(t, -lim), lim)
    return t


@njit(cache=True, error_model="numpy")
def wheel_eval(om, uw, vw, R, fz, mu, cs, ca, vlow, model):
    sx, sy = wheel_slips(uw, vw, om, R, vlow)
    return tyre_force(model, sx, sy, fz, mu, cs, ca)


@njit(cache=True, error_model="numpy")
def wheel_linear(om, tq, uw, vw, R, Iw, h, fz, mu, cs, ca, vlow, model):
    """Closed-form backward-Euler wheel spin for a rolling wheel whose tyre stays in its linear range.

    With F_x = c_s F_z sigma_x the residual g(om') = I_w (om' - om) - h (tq - R F_x(om')) is linear in om'
    where the slip denominator is v_low (|om' R| < v_low) and, times |om'|, quadratic where it is |om' R|,
    with a single root of the sign of om when the contact point moves that way (u_w om >= 0). The root is
    taken in the denominator branch of om and accepted only if it lies in that branch, keeps the sign of om
    and leaves the tyre in its linear range: it is then the root of the full residual. Returns
    (ok, om', F_x, F_y); ok False means "use the bracketed solver"."""
    if fz <= 0.0:  # unloaded: no tyre force, the explicit update is exact
        x = om + h * tq / Iw
        return x * om > 0.0, x, 0.0, 0.0
    K = cs * fz
    if abs(om * R) < vlow:
        x = (Iw * om + h * tq + h * R * K * uw / vlow) / (Iw + h * R * R * K / vlow)
        if abs(x * R) > vlow:
            return False, om, 0.0, 0.0
    else:  # I_w y^2 + bq y - cq = 0 for y = |om'|, with the contact speed us = sign(om) u_w >= 0
        sg = 1.0 if om > 0.0 else -1.0
        us = sg * uw
        if us < 0.0:
            return False, om, 0.0, 0.0
        bq = h * K * R - Iw * sg * om - h * sg * tq
        cq = h * K * us
        sq = math.sqrt(bq * bq + 4.0 * Iw * cq)
        y = (sq - bq) / (2.0 * Iw) if bq <= 0.0 else 2.0 * cq / (bq + sq)  # no cancellation either way
        if y * R < vlow:
            return False, om, 0.0, 0.0
        x = sg * y
    if x * om <= 0.0:  # the brake would reverse the wheel: the bracketed solver decides the lock
        return False, om, 0.0, 0.0
    sx, sy = wheel_slips(uw, vw, x, R, vlow)
    fx = cs * fz * sx  # tyre_force in its linear range, term for term
    fy = -ca * fz * sy
    lim = linear_limit(model, mu, fz)
    if fx * fx + fy * fy > lim * lim:
        return False, om, 0.0, 0.0
    return True, x, fx, fy


@njit(cache=True, error_model="numpy")
def wheel_update(om, tdrive, tb, uw, vw, R, Iw, h, fz, mu, cs, ca, vlow, model):
    """Backward-Euler wheel spin, the one update of both models: I (om' - om) = h (T_drive - T_brake - R F_x(om')),
    with the brake as Coulomb friction against the rotation. A rolling wheel whose tyre stays linear is
    solved in closed form (:func:`wheel_linear`); any other (locked, saturated or reversing) by
    :func:`wheel_bracketed`, with the tyre forces at om evaluated only then. Returns om' and the tyre
    forces there."""
    if abs(om) > 1e-9:
        ok, x, fx, fy = wheel_linear(om, tdrive - tb if om > 0.0 else tdrive + tb, uw, vw, R, Iw, h, fz, mu,
                                      cs, ca, vlow, model)
        if ok:
            return x, fx, fy
    fx0, fy0 = wheel_eval(om, uw, vw, R, fz, mu, cs, ca, vlow, model)
    return wheel_bracketed(om, tdrive, tb, fx0, fy0, uw, vw, R, Iw, h, fz, mu, cs, ca, vlow, model)


@njit(cache=True, error_model="numpy")
def wheel_bracketed(om, tdrive, tb, fx0, fy0, uw, vw, R, Iw, h, fz, mu, cs, ca, vlow, model):
    """The backward-Euler wheel equation of :func:`wheel_update` solved iteratively, for any wheel.
    F_x rises monotonically with om', so the root lies between om and the explicit (zero-tyre-stiffness)
    update; a Newton step with the linear-range tyre stiffness finds it directly for a rolling wheel,
    regula falsi (Illinois) on the bracket otherwise. A wheel whose update would reverse its rotation
    under the brake locks at 0. Returns om' and the tyre forces there."""
    if om > 1e-9:
        tq = tdrive - tb
    elif om < -1e-9:
        tq = tdrive + tb
    else:  # locked: does the net torque overcome the brake?
        t0 = tdrive - R * fx0
        if t0 > tb:
            tq = tdrive - tb
        elif t0 < -tb:
            tq = tdrive + tb
        else:
            return 0.0, fx0, fy0
    g0 = -h * (tq - R * fx0)  # residual at om' = om (Iw * 0 - h * torque)
    if g0 == 0.0:
        return om, fx0, fy0
    tol = 1e-6 * h * (abs(tq) + 1.0)
    # in the tyre's linear range (a rolling wheel) a Newton step with the linear stiffness, the steepest
    # slope of F_x(om) so it never overshoots, is the answer; a saturated tyre goes to regula falsi
    lim = linear_limit(model, mu, fz)  # brush: half the friction; linear model: the friction limit
    linear = fx0 * fx0 + fy0 * fy0 < lim * lim
    x = om
    fxx, fyx = fx0, fy0
    done = False
    if linear:
        klin = cs * fz * R / max(abs(om * R), vlow)
        x0 = om - g0 / (Iw + h * R * klin)
        fx1, fy1 = wheel_eval(x0, uw, vw, R, fz, mu, cs, ca, vlow, model)
        g1 = Iw * (x0 - om) - h * (tq - R * fx1)
        if abs(g1) < tol:
            x, fxx, fyx = x0, fx1, fy1
            done = True
        elif g1 * g0 < 0.0:  # bracketed by om and the guess
            x, fxx, fyx = regula_falsi(om, g0, fx0, fy0, x0, g1, fx1, fy1, om, tq, tol, uw, vw, R, Iw, h,
                                        fz, mu, cs, ca, vlow, model)
            done = True
    if not done:  # saturated tyre: bracket by om and the explicit (zero-stiffness) bound
        om_b = om - g0 / Iw
        fxb, fyb = wheel_eval(om_b, uw, vw, R, fz, mu, cs, ca, vlow, model)
        gb = Iw * (om_b - om) - h * (tq - R * fxb)
        x, fxx, fyx = regula_falsi(om, g0, fx0, fy0, om_b, gb, fxb, fyb, om, tq, tol, uw, vw, R, Iw, h,
                                    fz, mu, cs, ca, vlow, model)
    if (om > 1e-9 and x < 0.0) or (om < -1e-9 and x > 0.0) or (abs(om) <= 1e-9 and x * tq < 0.0):
        f0x, f0y = wheel_eval(0.0, uw, vw, R, fz, mu, cs, ca, vlow, model)
        return 0.0, f0x, f0y
    return x, fxx, fyx


@njit(cache=True, error_model="numpy")
def regula_falsi(a_om, a_g, a_fx, a_fy, b_om, b_g, b_fx, b_fy, om, tq, tol, uw, vw, R, Iw, h, fz, mu, cs, ca,
                  vlow, model):
    """Illinois regula falsi on the bracket [a, b] of the backward-Euler wheel residual."""
    if a_g * b_g > 0.0:  # no sign change (should not happen): take the far end
        return b_om, b_fx, b_fy
    x, fxx, fyx = b_om, b_fx, b_fy
    side = 0
    for _ in range(6):
        if abs(b_om - a_om) < 1e-4:
            break
        x = (a_om * b_g - b_om * a_g) / (b_g - a_g)
        fxx, fyx = wheel_eval(x, uw, vw, R, fz, mu, cs, ca, vlow, model)
        gx = Iw * (x - om) - h * (tq - R * fxx)
        if abs(gx) < tol:
            break
        if gx * b_g > 0.0:
            b_om, b_g, b_fx, b_fy = x, gx, fxx, fyx
            if side == -1:
                a_g *= 0.5
            side = -1
        else:
            a_om, a_g, a_fx, a_fy = x, gx, fxx, fyx
            if side == 1:
                b_g *= 0.5
            side = 1
    return x, fxx, fyx


@njit(cache=True, error_model="numpy")
def all_within(a, limit=_FMAX):
    """True if every entry of ``a`` is finite and |entry| <= limit (a scalar loop: no temporary arrays)."""
    for x in a.flat:
        if not abs(x) <= limit:  # false for NaN, and for infinities as limit is finite
            return False
    return True


@njit(cache=True, error_model="numpy")
def first_non_finite(pos, yaw, roll, vel, omega, fz, tyre, hitch):
    """(env, quantity code) of the first non-finite entry, or (-1, -1). A diverged integration (speeds
    beyond 1000 m/s or rad/s, wheel speeds beyond 10^4 rad/s) counts as non-finite too: it is on its
    way to overflow."""
    N = pos.shape[0]
    for n in range(N):
        if not all_within(pos[n]):
            return n, 0
        if not (all_within(yaw[n]) and all_within(roll[n])):
            return n, 1
        if not all_within(vel[n], VEL_LIMIT):
            return n, 2
        if not all_within(omega[n], OMEGA_LIMIT):
            return n, 3
        if not (all_within(fz[n]) and all_within(tyre[n])):
            return n, 4
        if not all_within(hitch[n]):
            return n, 5
    return -1, -1
