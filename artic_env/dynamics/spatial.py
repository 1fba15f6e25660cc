r"""Spatial multibody model (seed 000, Bouzar Essaidi et al.), for any chain of units, batched.

Bodies
------
Each unit is one rigid body with six degrees of freedom (seed 000 eqs 1-2): CG position X = (x, y, z)
in the world frame (z up) and the orientation as Z-Y-X Euler angles, yaw psi, pitch theta, roll phi,

    R = R_z(psi) R_y(theta) R_x(phi)   (body -> world; body x forward, y left, z up),

so roll is positive right side down and pitch positive nose down, as elsewhere in the package. The
velocities are body-frame: v = (u, v, w) at the CG and omega = (p, q, r). Newton-Euler in the body
frame (seed 000 eqs 11-12):

    m (v' + omega x v) = sum F + m R^T g + (coupling forces)
    I omega' + omega x (I omega) = sum (r_F x F) + (coupling moments)

with I the body's inertia tensor about its CG (Ixx, Iyy, Izz and the product Ixz; the unsprung
masses are lumped into the body, which is seed 000's assumption). The Euler angles follow

    phi'   = p + tan(theta) (q sin phi + r cos phi)
    theta' = q cos phi - r sin phi
    psi'   = (q sin phi + r cos phi) / cos theta.

Wheels and suspension
---------------------
Each wheel side hangs from its body on a strut along the body z axis, attached at
s = (x_axle, +-T/2, r_w - h_cg) (the wheel centre at the static ride height). The wheel is massless
and stays on the ground (seed 000 eqs 6-8): the wheel centre c = X + R s - d e_z lies at height r_w,
which fixes the strut extension d = ((X + R s)_z - r_w) / e_z,z and its rate d' from the
differentiated contact condition. The spring-damper (eqs 13-14) pushes with

    F_s = k (L_0 - d) - b d',   L_0 = F_static / k,

the free length chosen so the static loads (:func:`artic_env.dynamics.static_loads`) hold at the
design CG heights. Along the strut the massless wheel is in balance, F_ground . e_z = F_s, which gives
the normal load F_z = (F_s - F_h . e_z) / e_z,z (F_h: the tyre's horizontal force, taken from the
previous substep); F_z < 0 means the wheel lifts and it carries nothing. The ground force acts on the
body at the contact point (eq 11). Where an axle's roll centre is above the ground (truck data from
seed 001), its links carry part of the lateral load transfer: the wheel loads get -+ F_lat h_rc / T
(F_lat the axle's lateral force across the unit's heading, h_rc the roll-centre height, T the track),
which is the same moment on the body as the lateral force acting at the roll centre, so the springs see
only the rest. With the car-trailer's roll centres at ground level the model is exactly seed 000's.

Tyres, wheel spin, brakes and steering are those of the yaw-roll core (:mod:`.common`): the same backward-Euler wheel
update (:func:`artic_env.dynamics.common.wheel_update`), tyre models of :mod:`artic_env.tyres`
(linear, seed 000; or the combined-slip brush model), per-axle Ackermann geometry, steer rate limits.
The slip velocities are those of the wheel centre in the ground plane, along and across the wheel's
heading.

Couplings
---------
A spherical joint (eqs 9-10): point s_f = (x_f, 0, z_c - h_lead) of the leading unit and
s_r = (x_r, 0, z_c - h_trail) of the trailing unit coincide. Differentiated twice,

    R_t (v'_t + omega'_t x s_r + omega_t x v_t + omega_t x (omega_t x s_r))
        = R_l (v'_l + omega'_l x s_f + omega_l x v_l + omega_l x (omega_l x s_f)),

with the joint force lambda (world frame) acting on the trailing unit and -lambda on the leading one.
As in the yaw-roll core, the body accelerations are eliminated (their 6 x 6 mass matrices are block
diagonal) and the 3C x 3C system for the joint forces is solved each substep: one formulation for any
chain. A fifth wheel also couples roll: the moment K_c Delta about the leading unit's x axis, Delta the
tilt of the trailing unit's vertical axis about that axis, atan2(-z_t . y_l, z_t . z_l) (at zero
articulation the roll difference; at 90 degrees the trailer's roll is the fifth wheel's free pitch). A
ball does not couple roll. Where the bodies meet (beyond the coupling's articulation limit) a couple about the
world vertical acts on the two units as in the yaw-roll core (:mod:`.contact`), from the Euler yaw angles
and rates. A drawbar is pinned to its dolly for pitch, so it carries no vertical force
(lambda_z = 0; the dolly stands on its own axles, whose spring preloads balance its pitch over each
axle), unless the trailing unit has a single axle position and needs it for pitch.

Integration and drift
---------------------
Semi-implicit Euler with substeps (velocities, then angles and positions from the new velocities).
After each substep the trailing units are moved back onto their joints, front to back: position by the
gap between the two joint points, CG velocity by the difference of the joint points' velocities (for a
drawbar both in the horizontal components only, and the reported gap is horizontal: its eye rides up
and down against the hitch as the dolly pitches). The correction goes to the trailing unit alone rather than mass-weighted, a simplification
that is harmless at the size of the gaps. The
largest gap removed in a step is reported (``SpatialState.drift``): it is the integrator's constraint
error, O(h^2) per substep, and the tests bound it.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .common import (T_FX, T_FY, brake_torque, clip_drive, contact_moment, cross as _cross, in_contact, drive_torque, mtv as _mtv,
                     mv as _mv, road_gravity, solve_inplace, steer_step, store_tyre, wheel_spin_rate,
                     wheel_steer_cs, wheel_tyre_forces, wheel_update)
from .params import (A_CA, A_CS, A_DRIVE, A_HRC, A_HT, A_IW, A_R, A_TBMAX, A_X, C_CCONTACT, C_ICONTACT,
                     C_KCONTACT, C_KROLL, C_LIMIT, C_SVERT, C_XF, C_XR,
                     C_Z, M_MAXDRIVE, M_MAXPOWER, M_VLOW, SU_H, SU_IXX, SU_IXZ, SU_IYY, SU_IZZ, SW_B, SW_F0, SW_K,
                     SW_ZS, U_M)

_MIN_EZZ = 0.2  # a body tilted beyond ~78 deg has its wheels off the ground (the model ends there)


@njit(cache=True, error_model="numpy")
def _rotation(phi, theta, psi, R):
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    R[0, 0] = cp * ct
    R[0, 1] = cp * st * sf - sp * cf
    R[0, 2] = cp * st * cf + sp * sf
    R[1, 0] = sp * ct
    R[1, 1] = sp * st * sf + cp * cf
    R[1, 2] = sp * st * cf - cp * sf
    R[2, 0] = -st
    R[2, 1] = ct * sf
    R[2, 2] = ct * cf


@njit(cache=True, inline="always", error_model="numpy")
def _euler_rates(phi, theta, p, q, r):
    """(phi', theta', psi') of the Z-Y-X Euler angles from the body rates (p, q, r)."""
    qr = q * math.sin(phi) + r * math.cos(phi)
    return p + math.tan(theta) * qr, q * math.cos(phi) - r * math.sin(phi), qr / math.cos(theta)


@njit(cache=True, error_model="numpy")
def _joint_point(cp, su, j, leading):
    """Body-frame joint point of coupling j on its leading (True) or trailing unit."""
    if leading:
        return cp[j, C_XF], 0.0, cp[j, C_Z] - su[j, SU_H]
    return cp[j, C_XR], 0.0, cp[j, C_Z] - su[j + 1, SU_H]


@njit(cache=True, error_model="numpy")
def _wheel_kinematics(xyz, w6, Rm, ax, sw, axle_unit, A, cw, snw, fxp, fyp, kin, fzq, fz):
    """Per wheel side: contact point (x, y), heading (hx, hy), slip velocities (uw, vw), and the normal load:
    the strut's share plus the axle's link load transfer (F_lat h_rc / T, from the previous substep's
    lateral tyre forces across the unit's heading). kin[a, s] = [px, py, hx, hy, uw, vw]; fzq may be
    negative (a lifting wheel), fz is clipped at 0."""
    for a in range(A):
        i = axle_unit[a]
        R = Rm[i]
        u, v, w = w6[i, 0], w6[i, 1], w6[i, 2]
        p, q, r = w6[i, 3], w6[i, 4], w6[i, 5]
        rw = ax[a, A_R]
        ezx, ezy, ezz = R[0, 2], R[1, 2], R[2, 2]
        dzx, dzy, dzz = _mv(R, q, -p, 0.0)  # rate of the strut axis
        # the unit's lateral direction in the ground plane
        ux, uy = R[0, 0], R[1, 0]
        un_ = math.sqrt(ux * ux + uy * uy)
        lx, ly = -uy / un_, ux / un_
        flat = 0.0
        for s in range(2):
            sx = ax[a, A_X]
            sy = ax[a, A_HT] if s == 0 else -ax[a, A_HT]
            sz = sw[a, s, SW_ZS]
            ax_, ay_, az_ = _mv(R, sx, sy, sz)
            ax_ += xyz[i, 0]
            ay_ += xyz[i, 1]
            az_ += xyz[i, 2]
            c0, c1, c2 = _cross(p, q, r, sx, sy, sz)
            vax, vay, vaz = _mv(R, u + c0, v + c1, w + c2)  # attachment velocity (world)
            cd = cw[a, s]  # cos and sin of the wheel's steer angle
            sd = snw[a, s]
            hx = R[0, 0] * cd + R[0, 1] * sd
            hy = R[1, 0] * cd + R[1, 1] * sd
            hn = math.sqrt(hx * hx + hy * hy)
            hx /= hn
            hy /= hn
            ghx = fxp[a, s] * hx - fyp[a, s] * hy
            ghy = fxp[a, s] * hy + fyp[a, s] * hx
            flat += ghx * lx + ghy * ly
            if ezz < _MIN_EZZ:
                d = 0.0
                dd = 0.0
                f = -1.0
            else:
                d = (az_ - rw) / ezz
                dd = (vaz - d * dzz) / ezz
                fs = sw[a, s, SW_F0] - sw[a, s, SW_K] * d - sw[a, s, SW_B] * dd
                f = (fs - ghx * ezx - ghy * ezy) / ezz
            cx = ax_ - d * ezx
            cy = ay_ - d * ezy
            wvx = vax - dd * ezx - d * dzx
            wvy = vay - dd * ezy - d * dzy
            kin[a, s, 0] = cx
            kin[a, s, 1] = cy
            kin[a, s, 2] = hx
            kin[a, s, 3] = hy
            kin[a, s, 4] = wvx * hx + wvy * hy
            kin[a, s, 5] = -wvx * hy + wvy * hx
            fzq[a, s] = f
        dl = flat * ax[a, A_HRC] / (2.0 * ax[a, A_HT])  # towards the outer wheel
        fzq[a, 0] -= dl
        fzq[a, 1] += dl
        for s in range(2):
            fz[a, s] = max(fzq[a, s], 0.0)


@njit(cache=True, error_model="numpy")
def _accelerations(xyz, euler, w6, Rm, kin, fx, fy, fz, un, ax, cp, sunit, siinv, misc, axle_unit, U, A, C, mc,
                   f, a0, e, S, b, acc, lam):
    """Body accelerations (v', omega') in body frames and the joint forces lambda (world frame)."""
    gxh, gyh, gzh = road_gravity(misc)
    for i in range(U):
        for k in range(6):
            f[i, k] = 0.0
    # tyre forces at the contact points (the roll-centre links' share of the load transfer is in fz)
    for a in range(A):
        i = axle_unit[a]
        R = Rm[i]
        for s in range(2):
            hx = kin[a, s, 2]
            hy = kin[a, s, 3]
            gx = fx[a, s] * hx - fy[a, s] * hy
            gy = fx[a, s] * hy + fy[a, s] * hx
            gz = fz[a, s]
            Fb0, Fb1, Fb2 = _mtv(R, gx, gy, gz)
            r0, r1, r2 = _mtv(R, kin[a, s, 0] - xyz[i, 0], kin[a, s, 1] - xyz[i, 1], -xyz[i, 2])
            m0, m1, m2 = _cross(r0, r1, r2, Fb0, Fb1, Fb2)
            f[i, 0] += Fb0
            f[i, 1] += Fb1
            f[i, 2] += Fb2
            f[i, 3] += m0
            f[i, 4] += m1
            f[i, 5] += m2
    # gravity (grade and camber relative to each unit's heading, as in the yaw-roll core), inertial terms
    for i in range(U):
        R = Rm[i]
        m = un[i, U_M]
        cpsi = math.cos(euler[i, 2])
        spsi = math.sin(euler[i, 2])
        g0, g1, g2 = _mtv(R, gxh * cpsi - gyh * spsi, gxh * spsi + gyh * cpsi, -gzh)
        u, v, w = w6[i, 0], w6[i, 1], w6[i, 2]
        p, q, r = w6[i, 3], w6[i, 4], w6[i, 5]
        c0, c1, c2 = _cross(p, q, r, u, v, w)
        f[i, 0] += m * (g0 - c0)
        f[i, 1] += m * (g1 - c1)
        f[i, 2] += m * (g2 - c2)
        ixx, iyy, izz, ixz = sunit[i, SU_IXX], sunit[i, SU_IYY], sunit[i, SU_IZZ], sunit[i, SU_IXZ]
        L0 = ixx * p - ixz * r
        L1 = iyy * q
        L2 = -ixz * p + izz * r
        c0, c1, c2 = _cross(p, q, r, L0, L1, L2)
        f[i, 3] -= c0
        f[i, 4] -= c1
        f[i, 5] -= c2
    # fifth-wheel roll coupling
    for j in range(C):
        kc = cp[j, C_KROLL]
        if kc > 0.0:
            # the trailing unit's vertical axis seen in the leading unit's frame: its tilt about the leading
            # x axis is the relative roll a fifth wheel resists (pitch and yaw are free)
            Rl = Rm[j]
            Rt = Rm[j + 1]
            zy = Rl[0, 1] * Rt[0, 2] + Rl[1, 1] * Rt[1, 2] + Rl[2, 1] * Rt[2, 2]
            zz = Rl[0, 2] * Rt[0, 2] + Rl[1, 2] * Rt[1, 2] + Rl[2, 2] * Rt[2, 2]
            tq = kc * math.atan2(-zy, zz)
            f[j, 3] += tq
            ex0, ex1, ex2 = Rl[0, 0], Rl[1, 0], Rl[2, 0]
            t0, t1, t2 = _mtv(Rm[j + 1], ex0, ex1, ex2)
            f[j + 1, 3] -= tq * t0
            f[j + 1, 4] -= tq * t1
            f[j + 1, 5] -= tq * t2
    # contact between the bodies: a couple about the world vertical, mc[j] on the leading unit, -mc[j] on the
    # trailing one (body-frame components R^T e_z = third row of R)
    for j in range(C):
        if mc[j] != 0.0:
            for q_ in range(3):
                f[j, 3 + q_] += mc[j] * Rm[j, 2, q_]
                f[j + 1, 3 + q_] -= mc[j] * Rm[j + 1, 2, q_]
    for i in range(U):
        m = un[i, U_M]
        Ii = siinv[i]
        a0[i, 0] = f[i, 0] / m
        a0[i, 1] = f[i, 1] / m
        a0[i, 2] = f[i, 2] / m
        a0[i, 3] = Ii[0, 0] * f[i, 3] + Ii[0, 1] * f[i, 4] + Ii[0, 2] * f[i, 5]
        a0[i, 4] = Ii[1, 0] * f[i, 3] + Ii[1, 1] * f[i, 4] + Ii[1, 2] * f[i, 5]
        a0[i, 5] = Ii[2, 0] * f[i, 3] + Ii[2, 1] * f[i, 4] + Ii[2, 2] * f[i, 5]
        for k in range(6):
            acc[i, k] = a0[i, k]
    if C == 0:
        return
    # e[i, k, d]: generalised acceleration of unit i from a unit world force along d at coupling k
    # (+ on the trailing unit, - on the leading unit)
    for i in range(U):
        m = un[i, U_M]
        Ii = siinv[i]
        R = Rm[i]
        for k in range(C):
            if k == i or k == i - 1:
                lead = k == i
                sg = -1.0 if lead else 1.0
                s0, s1, s2 = _joint_point(cp, sunit, k, lead)
                for d in range(3):
                    fb0 = sg * R[d, 0]
                    fb1 = sg * R[d, 1]
                    fb2 = sg * R[d, 2]
                    m0, m1, m2 = _cross(s0, s1, s2, fb0, fb1, fb2)
                    e[i, k, d, 0] = fb0 / m
                    e[i, k, d, 1] = fb1 / m
                    e[i, k, d, 2] = fb2 / m
                    e[i, k, d, 3] = Ii[0, 0] * m0 + Ii[0, 1] * m1 + Ii[0, 2] * m2
                    e[i, k, d, 4] = Ii[1, 0] * m0 + Ii[1, 1] * m1 + Ii[1, 2] * m2
                    e[i, k, d, 5] = Ii[2, 0] * m0 + Ii[2, 1] * m1 + Ii[2, 2] * m2
    n3 = 3 * C
    for r_ in range(n3):
        b[r_] = 0.0
        for c_ in range(n3):
            S[r_, c_] = 0.0
    for j in range(C):
        for side in range(2):  # 0: trailing unit (+), 1: leading unit (-)
            i = j + 1 if side == 0 else j
            sgn = 1.0 if side == 0 else -1.0
            R = Rm[i]
            s0, s1, s2 = _joint_point(cp, sunit, j, side == 1)
            u, v, w = w6[i, 0], w6[i, 1], w6[i, 2]
            p, q, r = w6[i, 3], w6[i, 4], w6[i, 5]
            # velocity-product terms omega x v + omega x (omega x s)
            k0, k1, k2 = _cross(p, q, r, u, v, w)
            o0, o1, o2 = _cross(p, q, r, s0, s1, s2)
            oo0, oo1, oo2 = _cross(p, q, r, o0, o1, o2)
            t0, t1, t2 = _cross(a0[i, 3], a0[i, 4], a0[i, 5], s0, s1, s2)
            w0, w1, w2 = _mv(R, a0[i, 0] + t0 + k0 + oo0, a0[i, 1] + t1 + k1 + oo1, a0[i, 2] + t2 + k2 + oo2)
            b[3 * j] -= sgn * w0
            b[3 * j + 1] -= sgn * w1
            b[3 * j + 2] -= sgn * w2
            for k in range(C):
                if k == i or k == i - 1:
                    for d in range(3):
                        t0, t1, t2 = _cross(e[i, k, d, 3], e[i, k, d, 4], e[i, k, d, 5], s0, s1, s2)
                        w0, w1, w2 = _mv(R, e[i, k, d, 0] + t0, e[i, k, d, 1] + t1, e[i, k, d, 2] + t2)
                        S[3 * j, 3 * k + d] += sgn * w0
                        S[3 * j + 1, 3 * k + d] += sgn * w1
                        S[3 * j + 2, 3 * k + d] += sgn * w2
    for j in range(C):
        if cp[j, C_SVERT] == 0.0:  # a drawbar: no vertical force (its pitch hinge), lambda_z = 0
            for c_ in range(n3):
                S[3 * j + 2, c_] = 0.0
            S[3 * j + 2, 3 * j + 2] = 1.0
            b[3 * j + 2] = 0.0
    solve_inplace(S, b, n3)
    for k in range(C):
        for d in range(3):
            lam[k, d] = b[3 * k + d]
    for i in range(U):
        for k in range(C):
            if k == i or k == i - 1:
                for d in range(3):
                    l_ = b[3 * k + d]
                    for q_ in range(6):
                        acc[i, q_] += l_ * e[i, k, d, q_]


@njit(cache=True, error_model="numpy")
def _contact_moments(euler, w6, cp, C, h, mc):
    """Contact yaw moment on the leading unit of every coupling (:func:`artic_env.dynamics.common.contact_moment`,
    from the Euler yaw angles and rates)."""
    for j in range(C):
        if not in_contact(euler[j, 2] - euler[j + 1, 2], cp[j, C_LIMIT]):  # the common case: apart
            mc[j] = 0.0
            continue
        _, _, rl = _euler_rates(euler[j, 0], euler[j, 1], w6[j, 3], w6[j, 4], w6[j, 5])
        _, _, rt = _euler_rates(euler[j + 1, 0], euler[j + 1, 1], w6[j + 1, 3], w6[j + 1, 4], w6[j + 1, 5])
        mc[j] = contact_moment(euler[j, 2] - euler[j + 1, 2], rl - rt, cp[j, C_LIMIT], cp[j, C_KCONTACT],
                               cp[j, C_CCONTACT], cp[j, C_ICONTACT], h)


@njit(cache=True, error_model="numpy")
def _workspace(U, C):
    """Scratch arrays of :func:`_accelerations`: f, a0, acc (U, 6), e (U, C, 3, 6), S, b, lambda."""
    return (np.zeros((U, 6)), np.zeros((U, 6)), np.zeros((U, 6)), np.zeros((U, max(C, 1), 3, 6)),
            np.zeros((max(3 * C, 1), max(3 * C, 1))), np.zeros(max(3 * C, 1)), np.zeros((max(C, 1), 3)))


@njit(cache=True, error_model="numpy")
def _project(xyz, w6, Rm, cp, sunit, C):
    """Move the trailing units back onto their joints (position and CG velocity), front to back; returns
    the largest position gap removed."""
    gap = 0.0
    for j in range(C):
        L = j
        T = j + 1
        a0, a1, a2 = _joint_point(cp, sunit, j, True)
        b0, b1, b2 = _joint_point(cp, sunit, j, False)
        pl0, pl1, pl2 = _mv(Rm[L], a0, a1, a2)
        pt0, pt1, pt2 = _mv(Rm[T], b0, b1, b2)
        vert = cp[j, C_SVERT] != 0.0  # a drawbar eye may ride up and down against the hitch (pitch hinge)
        d0 = xyz[L, 0] + pl0 - xyz[T, 0] - pt0
        d1 = xyz[L, 1] + pl1 - xyz[T, 1] - pt1
        d2 = xyz[L, 2] + pl2 - xyz[T, 2] - pt2 if vert else 0.0
        gap = max(gap, math.sqrt(d0 * d0 + d1 * d1 + d2 * d2))
        xyz[T, 0] += d0
        xyz[T, 1] += d1
        xyz[T, 2] += d2
        c0, c1, c2 = _cross(w6[L, 3], w6[L, 4], w6[L, 5], a0, a1, a2)
        vl0, vl1, vl2 = _mv(Rm[L], w6[L, 0] + c0, w6[L, 1] + c1, w6[L, 2] + c2)
        c0, c1, c2 = _cross(w6[T, 3], w6[T, 4], w6[T, 5], b0, b1, b2)
        vt0, vt1, vt2 = _mv(Rm[T], w6[T, 0] + c0, w6[T, 1] + c1, w6[T, 2] + c2)
        q0, q1, q2 = _mtv(Rm[T], vl0 - vt0, vl1 - vt1, (vl2 - vt2) if vert else 0.0)
        w6[T, 0] += q0
        w6[T, 1] += q1
        w6[T, 2] += q2
    return gap


@njit(cache=True, error_model="numpy")
def step_kernel(xyz, euler, w6, omega, steer, fz, tyre, hitch3, drift, accout, contact, t, steer_cmd, drive, brake,
                unit, axle, coup, mu, misc, sunit, siinv, swheel, axle_unit, model, dt, nsub):
    """Advance every environment by ``dt`` in ``nsub`` substeps, in place.

    xyz (N, U, 3) CG positions; euler (N, U, 3) roll, pitch, yaw; w6 (N, U, 6) body-frame (u, v, w, p, q, r);
    hitch3 (N, C, 3) joint force on the trailing unit (world frame); drift (N,) largest joint gap removed;
    accout (N, U, 2) CG acceleration in each unit's heading frame (last substep)."""
    _step_rows(0, xyz.shape[0], xyz, euler, w6, omega, steer, fz, tyre, hitch3, drift, accout, contact, t, steer_cmd,
               drive, brake, unit, axle, coup, mu, misc, sunit, siinv, swheel, axle_unit, model, dt, nsub)


@njit(cache=True, error_model="numpy", parallel=True)
def step_kernel_parallel(xyz, euler, w6, omega, steer, fz, tyre, hitch3, drift, accout, contact, t, steer_cmd, drive,
                         brake, unit, axle, coup, mu, misc, sunit, siinv, swheel, axle_unit, model, dt, nsub, chunks):
    """``step_kernel`` on numba's threads, the environments in ``chunks`` contiguous blocks (see yawroll)."""
    N = xyz.shape[0]
    for c in prange(chunks):
        _step_rows(c * N // chunks, (c + 1) * N // chunks, xyz, euler, w6, omega, steer, fz, tyre, hitch3, drift,
                   accout, contact, t, steer_cmd, drive, brake, unit, axle, coup, mu, misc, sunit, siinv, swheel,
                   axle_unit, model, dt, nsub)


@njit(cache=True, error_model="numpy")
def _step_rows(lo, hi, xyz, euler, w6, omega, steer, fz, tyre, hitch3, drift, accout, contact, t, steer_cmd, drive,
               brake, unit, axle, coup, mu, misc, sunit, siinv, swheel, axle_unit, model, dt, nsub):
    """Advance environments lo .. hi-1 (``step_kernel``)."""
    U = unit.shape[1]
    A = axle.shape[1]
    C = coup.shape[1]
    h = dt / nsub
    Rm = np.zeros((U, 3, 3))
    cw = np.ones((A, 2))
    sw = np.zeros((A, 2))
    kin = np.zeros((A, 2, 6))
    fx = np.zeros((A, 2))
    fy = np.zeros((A, 2))
    fzq = np.zeros((A, 2))
    fzc = np.zeros((A, 2))
    f, a0, acc, e, S, b, lam = _workspace(U, C)
    mc = np.zeros(max(C, 1))
    for n in range(lo, hi):
        un = unit[n]
        ax = axle[n]
        cp = coup[n]
        ms = misc[n]
        sp = swheel[n]
        vlow = ms[M_VLOW]
        td = clip_drive(drive[n], ms[M_MAXDRIVE])
        for i in range(U):
            _rotation(euler[n, i, 0], euler[n, i, 1], euler[n, i, 2], Rm[i])
        for a in range(A):
            for s in range(2):
                fx[a, s] = tyre[n, a, s, T_FX]
                fy[a, s] = tyre[n, a, s, T_FY]
        gap = 0.0
        for k in range(nsub):
            if steer_step(steer[n], steer_cmd[n], ax, A, h) or k == 0:  # wheel angles only when they moved
                wheel_steer_cs(steer[n], ax, A, cw, sw)
            _wheel_kinematics(xyz[n], w6[n], Rm, ax, sp, axle_unit, A, cw, sw, fx, fy, kin, fzq, fzc)
            for a in range(A):
                R_ = ax[a, A_R]
                Iw = ax[a, A_IW]
                for s in range(2):
                    uw = kin[a, s, 4]
                    vw = kin[a, s, 5]
                    tb = brake_torque(brake[n, a, s], ax[a, A_TBMAX])
                    om_new, fxn, fyn = wheel_update(
                        omega[n, a, s], drive_torque(td, ax[a, A_DRIVE], ms[M_MAXPOWER], omega[n, a, s]), tb,
                        uw, vw, R_, Iw, h, fzc[a, s], mu[n, a, s], ax[a, A_CS], ax[a, A_CA], vlow, model)
                    omega[n, a, s] = om_new
                    fx[a, s] = fxn
                    fy[a, s] = fyn
            _contact_moments(euler[n], w6[n], cp, C, h, mc)
            _accelerations(xyz[n], euler[n], w6[n], Rm, kin, fx, fy, fzc, un, ax, cp, sunit[n], siinv[n], ms,
                           axle_unit, U, A, C, mc, f, a0, e, S, b, acc, lam)
            for i in range(U):
                for k in range(6):
                    w6[n, i, k] += h * acc[i, k]
                u, v, w = w6[n, i, 0], w6[n, i, 1], w6[n, i, 2]
                p, q, r = w6[n, i, 3], w6[n, i, 4], w6[n, i, 5]
                vx, vy, vz = _mv(Rm[i], u, v, w)
                xyz[n, i, 0] += h * vx
                xyz[n, i, 1] += h * vy
                xyz[n, i, 2] += h * vz
                dphi, dth, dpsi = _euler_rates(euler[n, i, 0], euler[n, i, 1], p, q, r)
                euler[n, i, 0] += h * dphi
                euler[n, i, 1] += h * dth
                euler[n, i, 2] += h * dpsi
                _rotation(euler[n, i, 0], euler[n, i, 1], euler[n, i, 2], Rm[i])
            gap = max(gap, _project(xyz[n], w6[n], Rm, cp, sunit[n], C))
        drift[n] = gap
        for a in range(A):
            for s in range(2):
                store_tyre(tyre[n], a, s, fx[a, s], fy[a, s], omega[n, a, s], ax[a, A_R], kin[a, s, 4], kin[a, s, 5],
                           vlow, fzq[a, s], fzc[a, s])
                fz[n, a, s] = fzc[a, s]
        for k in range(C):
            for d in range(3):
                hitch3[n, k, d] = lam[k, d]
            contact[n, k] = mc[k]
        for i in range(U):
            c0, c1, c2 = _cross(w6[n, i, 3], w6[n, i, 4], w6[n, i, 5], w6[n, i, 0], w6[n, i, 1], w6[n, i, 2])
            gx, gy, gz = _mv(Rm[i], acc[i, 0] + c0, acc[i, 1] + c1, acc[i, 2] + c2)
            cpsi = math.cos(euler[n, i, 2])
            spsi = math.sin(euler[n, i, 2])
            accout[n, i, 0] = cpsi * gx + spsi * gy
            accout[n, i, 1] = -spsi * gx + cpsi * gy
        t[n] += dt


@njit(cache=True, error_model="numpy")
def planar_outputs(xyz, euler, w6, hitch3, pos, yaw, roll, vel, hitch):
    """Fill the yaw-roll style fields from the spatial state: tractor CG (x, y), yaw and roll, CG velocity
    in each unit's heading frame (u, v), Euler yaw rate and roll rate, joint forces in the trailing unit's
    heading frame."""
    N = xyz.shape[0]
    U = xyz.shape[1]
    C = hitch3.shape[1]
    Rm = np.zeros((3, 3))
    for n in range(N):
        pos[n, 0] = xyz[n, 0, 0]
        pos[n, 1] = xyz[n, 0, 1]
        for i in range(U):
            phi, th, psi = euler[n, i, 0], euler[n, i, 1], euler[n, i, 2]
            _rotation(phi, th, psi, Rm)
            yaw[n, i] = psi
            roll[n, i] = phi
            vx, vy, vz = _mv(Rm, w6[n, i, 0], w6[n, i, 1], w6[n, i, 2])
            c = math.cos(psi)
            s = math.sin(psi)
            vel[n, i, 0] = c * vx + s * vy
            vel[n, i, 1] = -s * vx + c * vy
            dphi, _, dpsi = _euler_rates(phi, th, w6[n, i, 3], w6[n, i, 4], w6[n, i, 5])
            vel[n, i, 2] = dpsi
            vel[n, i, 3] = dphi
        for k in range(C):
            psi = euler[n, k + 1, 2]
            c = math.cos(psi)
            s = math.sin(psi)
            hitch[n, k, 0] = c * hitch3[n, k, 0] + s * hitch3[n, k, 1]
            hitch[n, k, 1] = -s * hitch3[n, k, 0] + c * hitch3[n, k, 1]


@njit(cache=True, error_model="numpy")
def rhs_single(x, steer_axle, drive, brake, un, ax, cp, mu, ms, sunit, siinv, sw, axle_unit, model, out):
    """Continuous-time right-hand side for one environment (reference integration with scipy).

    x = [xyz (U*3), euler (U*3), w6 (U*6), omega (A*2)], steering held at ``steer_axle``. The normal loads
    use the tyre forces of the same instant (three fixed-point passes) where the stepping kernel takes them
    from the previous substep; the joints are enforced at acceleration level only (no projection)."""
    U = un.shape[0]
    A = ax.shape[0]
    C = cp.shape[0]
    xyz = x[0:3 * U].copy().reshape((U, 3))
    euler = x[3 * U:6 * U].copy().reshape((U, 3))
    w6 = x[6 * U:12 * U].copy().reshape((U, 6))
    o = 12 * U
    omega = x[o:o + 2 * A].copy().reshape((A, 2))
    Rm = np.zeros((U, 3, 3))
    for i in range(U):
        _rotation(euler[i, 0], euler[i, 1], euler[i, 2], Rm[i])
    cw = np.ones((A, 2))
    swh = np.zeros((A, 2))
    wheel_steer_cs(steer_axle, ax, A, cw, swh)
    kin = np.zeros((A, 2, 6))
    fx = np.zeros((A, 2))
    fy = np.zeros((A, 2))
    fzq = np.zeros((A, 2))
    fz = np.zeros((A, 2))
    vlow = ms[M_VLOW]
    for _ in range(3):
        _wheel_kinematics(xyz, w6, Rm, ax, sw, axle_unit, A, cw, swh, fx, fy, kin, fzq, fz)
        wheel_tyre_forces(model, kin[:, :, 4], kin[:, :, 5], omega, fz, mu, ax, A, vlow, fx, fy)
    f, a0, acc, e, S, b, lam = _workspace(U, C)
    mc = np.zeros(max(C, 1))
    _contact_moments(euler, w6, cp, C, 0.0, mc)
    _accelerations(xyz, euler, w6, Rm, kin, fx, fy, fz, un, ax, cp, sunit, siinv, ms, axle_unit, U, A, C, mc,
                   f, a0, e, S, b, acc, lam)
    for i in range(U):
        vx, vy, vz = _mv(Rm[i], w6[i, 0], w6[i, 1], w6[i, 2])
        out[3 * i] = vx
        out[3 * i + 1] = vy
        out[3 * i + 2] = vz
        rates = _euler_rates(euler[i, 0], euler[i, 1], w6[i, 3], w6[i, 4], w6[i, 5])
        for k in range(3):
            out[3 * U + 3 * i + k] = rates[k]
        for k in range(6):
            out[6 * U + 6 * i + k] = acc[i, k]
    td = clip_drive(drive, ms[M_MAXDRIVE])
    for a in range(A):
        for s in range(2):
            tb = brake_torque(brake[a, s], ax[a, A_TBMAX])
            tw = drive_torque(td, ax[a, A_DRIVE], ms[M_MAXPOWER], omega[a, s])
            out[o + 2 * a + s] = wheel_spin_rate(tw, tb, omega[a, s], ax[a, A_R], fx[a, s], ax[a, A_IW])
