r"""Multi-unit yaw-roll model (seed 001, Miao and Zong), for any chain of units, batched.

Degrees of freedom
------------------
Each unit i has body-frame velocities (u_i, v_i, r_i) at its CG and the roll angle phi_i of its sprung
mass about the roll axis (seed 001 section 3); every wheel has its spin omega (eq 17). The tractor's CG
position (X_0, Y_0) and every unit's yaw psi_i and roll phi_i are integrated; the trailing units'
positions follow from the coupling geometry, so there is no position drift.

Equations of motion of unit i (body frame, x forward, y left, roll positive right side down)
-------------------------------------------------------------------------------------------------
    m (u' - v r)                              = sum F_x + F_x,c + m g_x
    m (v' + u r) - m_s h_s phi''              = sum F_y + F_y,c + m g_y
    I_zz r' - I_xz phi''                      = sum (x F_y - y F_x) + x_c F_y,c
    I_xx phi'' - m_s h_s (v' + u r) - I_xz r' = m_s h_s (g_z sin phi - g_y cos phi) - K phi - C phi'
                                                + K_c (phi_other - phi) - (z_c - h_rc) F_y,c

with I_xx the sprung-mass roll inertia about the roll axis (I_xx,s + m_s h_s^2), h_s the height of the
sprung CG above the roll axis, K the sum of the axles' roll stiffnesses and K_c the roll stiffness of
a fifth wheel (a drawbar couples no roll). This is the symmetric (Lagrangian) form of seed 001 eqs
(1)-(4); the printed roll equation multiplies h_s by the whole unit's mass, which double-counts the
unsprung mass. The last roll term is the seed's hitch-force roll moment (+ F_y,hitch h_hitch).

Couplings (seed 001 section 3.4)
--------------------------------
Coupling j joins unit j (point x_f on it) to unit j + 1 (point x_r), articulation Gamma_j = psi_j - psi_{j+1}.
The coupling points share their velocity, written in unit j+1's frame
    R(Gamma) [u_j, v_j + r_j x_f]^T = [u_{j+1}, v_{j+1} + r_{j+1} x_r]^T,
which is eqs (15)-(16); the force lambda_j on unit j+1 acts as -R(Gamma)^T lambda_j on unit j
(eqs 13-14). The time derivative of the velocity condition and the eight equations per unit form one
linear system, solved each evaluation by eliminating the unit accelerations (block-diagonal mass
matrices) and solving the 2C x 2C system for the coupling forces: one formulation for every chain.

Contact between the units: beyond its articulation limit coupling j adds the yaw couple M_j of
:func:`artic_env.dynamics.common.contact_moment` to the yaw equation of unit j and -M_j to unit j + 1
(:mod:`artic_env.dynamics.contact`: where the limit comes from, stiffness and damping).

Wheels, tyres and loads
-----------------------
Shared with the spatial model (:mod:`.common`): wheel spin I_w omega' = T_drive - T_brake sign(omega) - R F_x, the drive torque shared equally by the
driven wheels and limited by the engine power (|T| <= P / |omega|). The brake is Coulomb friction: a wheel
whose net torque cannot overcome its brake stays locked at omega = 0 (no chatter). Tyre forces come
from :mod:`artic_env.tyres`. Normal loads: static loads for any axle layout (each axle group shares
equally, seed 001 eqs 18-21 generalised by a compliance solution per unit: F_e = alpha + beta x_e
over the supports), plus longitudinal load transfer from the pitch balance of each unit and lateral
load transfer per axle Delta F_z = (K_phi phi + F_y h_rc)/T (eq 22). The loads follow these
quasi-static values with a first-order lag tau_fz (tyre and suspension vertical response), which
breaks the algebraic loop between loads and tyre forces.

Integration
-----------
Fixed step with substeps. Each substep: steering moves towards its command within its rate limit;
wheel speeds advance by backward Euler (the implicit equation solved per wheel: in closed form while
the tyre stays in its linear range, where the residual is linear or quadratic in the new wheel speed,
otherwise by bracketed regula falsi; brake lock handled exactly); the body velocities advance by
explicit Euler with the forces at the new wheel speeds, the poses by the new velocities (semi-implicit
Euler), then the trailing units' velocities are projected back onto the coupling constraints; the
loads relax towards their quasi-static values.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .common import (NT, T_ALPHA, T_FX, T_FY, T_FZ, T_FZQS, T_SLIP, brake_torque, clip_drive,  # noqa: F401
                     contact_moment, drive_torque, in_contact, first_non_finite, gravity, solve_inplace, steer_step, store_tyre,
                     wheel_spin_rate, wheel_steer, wheel_steer_cs, wheel_tyre_forces, wheel_update)
from .params import (A_CA, A_CS, A_DRIVE, A_HRC, A_HT, A_IW, A_KROLL, A_R, A_TBMAX, A_X, A_XS, C_CCONTACT,
                     C_ICONTACT, C_KCONTACT, C_KROLL, C_LIMIT, C_VERT,
                     C_XF, C_XR, C_Z, M_MAXDRIVE, M_MAXPOWER, M_TAUFZ, M_VLOW, SUP_I00, SUP_I01, SUP_I11,
                     SUP_ONE, U_CROLL, U_H, U_HRC, U_HS, U_KROLL, U_M, U_MS)


@njit(cache=True, error_model="numpy")
def _contact_velocities(vel, ax, axle_unit, A, cw, sw, uw, vw):
    for a in range(A):
        i = axle_unit[a]
        u = vel[i, 0]
        v = vel[i, 1]
        r = vel[i, 2]
        x = ax[a, A_X]
        for s in range(2):
            y = ax[a, A_HT] if s == 0 else -ax[a, A_HT]
            vx = u - r * y
            vy = v + r * x
            c = cw[a, s]
            sn = sw[a, s]
            uw[a, s] = c * vx + sn * vy
            vw[a, s] = -sn * vx + c * vy


@njit(cache=True, error_model="numpy")
def _gen_force(i, k, d, c, s, un, cp, out):
    """Generalised force (F_x, F_y, N, M_roll) on unit i from a unit force along axis d of coupling
    k's force (expressed in the trailing unit's frame, acting on the trailing unit)."""
    lx = 1.0 if d == 0 else 0.0
    ly = 1.0 - lx
    if k == i:  # unit i leads coupling k: force -R^T lambda at x_f
        Fx = -(c * lx + s * ly)
        Fy = -(-s * lx + c * ly)
        x = cp[k, C_XF]
    else:  # unit i trails coupling k (k == i - 1)
        Fx = lx
        Fy = ly
        x = cp[k, C_XR]
    out[0] = Fx
    out[1] = Fy
    out[2] = x * Fy
    out[3] = -(cp[k, C_Z] - un[i, U_HRC]) * Fy


@njit(cache=True, error_model="numpy")
def _matvec4(M, f, out):
    for r in range(4):
        out[r] = M[r, 0] * f[0] + M[r, 1] * f[1] + M[r, 2] * f[2] + M[r, 3] * f[3]


@njit(cache=True, error_model="numpy")
def _articulation_trig(yaw, C, cG, sG):
    """cos and sin of every articulation angle Gamma_j = psi_j - psi_{j+1}."""
    for j in range(C):
        Gm = yaw[j] - yaw[j + 1]
        cG[j] = math.cos(Gm)
        sG[j] = math.sin(Gm)


@njit(cache=True, error_model="numpy")
def _coupling_modes(un, cp, uminv, C, emode, tmp4, tmp4b):
    """Minv_i B_i(k, d) split by its dependence on the articulation: the leading unit's generalised
    force is linear in (cos Gamma_k, sin Gamma_k), so emode[k, d, 0] and emode[k, d, 1] are its parts
    at (1, 0) and (0, 1); emode[k, d, 2] is the trailing unit's, which does not depend on Gamma_k.
    Constant for a parameter set; the kernel computes them once per environment and step."""
    for k in range(C):
        for d in range(2):
            for m in range(3):
                if m < 2:
                    _gen_force(k, k, d, 1.0 - m, float(m), un, cp, tmp4b)
                    _matvec4(uminv[k], tmp4b, tmp4)
                else:
                    _gen_force(k + 1, k, d, 1.0, 0.0, un, cp, tmp4b)
                    _matvec4(uminv[k + 1], tmp4b, tmp4)
                for q in range(4):
                    emode[k, d, m, q] = tmp4[q]


@njit(cache=True, error_model="numpy")
def _accelerations(vel, roll, fx, fy, cw, sw, un, ax, cp, uminv, axle_unit, U, A, C, grav, cG, sG, emode, mc,
                   acc, lam, fxu_unit, fyu_axle, a0, e, S, b):
    """Unit accelerations (u', v', r', phi'') and coupling forces for given tyre forces.

    ``grav`` is from :func:`gravity`, (cG, sG) from :func:`_articulation_trig` and ``emode`` from
    :func:`_coupling_modes`. Also returns per-unit sums of tyre F_x (unit frame) and per-axle sums of
    tyre F_y (unit frame), which the load-transfer model uses."""
    gx = grav[0]
    gy = grav[1]
    gz = grav[2]
    # generalised forces (F_x, F_y, N, M_roll) without the couplings, in local sums; a0 = Minv f
    for i in range(U):
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        for a in range(A):
            if axle_unit[a] != i:
                continue
            x = ax[a, A_X]
            fya = 0.0
            for s in range(2):
                y = ax[a, A_HT] if s == 0 else -ax[a, A_HT]
                c = cw[a, s]
                sn = sw[a, s]
                fxu = fx[a, s] * c - fy[a, s] * sn
                fyu = fx[a, s] * sn + fy[a, s] * c
                f0 += fxu
                f1 += fyu
                f2 += x * fyu - y * fxu
                fya += fyu
            fyu_axle[a] = fya
        fxu_unit[i] = f0
        if i < C and mc[i] != 0.0:  # contact with the unit behind (a yaw couple, :func:`_contact_moments`)
            f2 += mc[i]
        if i > 0 and mc[i - 1] != 0.0:  # and with the unit in front
            f2 -= mc[i - 1]
        m = un[i, U_M]
        msh = un[i, U_MS] * un[i, U_HS]
        u = vel[i, 0]
        v = vel[i, 1]
        r = vel[i, 2]
        p = vel[i, 3]
        ph = roll[i]
        f0 += m * v * r + m * gx
        f1 += -m * u * r + m * gy
        f3 = msh * u * r + msh * (gz * math.sin(ph) - gy * math.cos(ph)) - un[i, U_KROLL] * ph \
            - un[i, U_CROLL] * p
        if i > 0 and cp[i - 1, C_KROLL] > 0.0:  # fifth-wheel roll stiffness to the unit in front
            f3 -= cp[i - 1, C_KROLL] * (roll[i] - roll[i - 1])
        if i < C and cp[i, C_KROLL] > 0.0:  # and to the unit behind
            f3 += cp[i, C_KROLL] * (roll[i + 1] - roll[i])
        M = uminv[i]
        for q in range(4):
            a0[i, q] = M[q, 0] * f0 + M[q, 1] * f1 + M[q, 2] * f2 + M[q, 3] * f3
    if C > 0:
        # e[i, k, d] = Minv_i B_i(k, d) for the two units of coupling k
        for k in range(C):
            for d in range(2):
                for q in range(4):
                    e[k, k, d, q] = cG[k] * emode[k, d, 0, q] + sG[k] * emode[k, d, 1, q]
                    e[k + 1, k, d, q] = emode[k, d, 2, q]
        for j in range(C):
            fi = j
            ri = j + 1
            cj = cG[j]
            sj = sG[j]
            xf = cp[j, C_XF]
            xr = cp[j, C_XR]
            # velocity-product terms of the differentiated constraint
            wf0 = vel[fi, 0]
            wf1 = vel[fi, 1] + vel[fi, 2] * xf
            wr0 = vel[ri, 0]
            wr1 = vel[ri, 1] + vel[ri, 2] * xr
            rf = vel[fi, 2]
            rr = vel[ri, 2]
            # gamma = r_r J w_r - R (r_f J w_f), J w = (-w1, w0)
            jf0 = -rf * wf1
            jf1 = rf * wf0
            g0 = -rr * wr1 - (cj * jf0 - sj * jf1)
            g1 = rr * wr0 - (sj * jf0 + cj * jf1)
            pf0 = a0[fi, 0]
            pf1 = a0[fi, 1] + xf * a0[fi, 2]
            pr0 = a0[ri, 0]
            pr1 = a0[ri, 1] + xr * a0[ri, 2]
            b[2 * j] = g0 - ((cj * pf0 - sj * pf1) - pr0)
            b[2 * j + 1] = g1 - ((sj * pf0 + cj * pf1) - pr1)
            for k in range(C):
                for d in range(2):
                    col = 2 * k + d
                    ef0 = 0.0
                    ef1 = 0.0
                    er0 = 0.0
                    er1 = 0.0
                    if k == fi or k == fi - 1:
                        ef0 = e[fi, k, d, 0]
                        ef1 = e[fi, k, d, 1] + xf * e[fi, k, d, 2]
                    if k == ri or k == ri - 1:
                        er0 = e[ri, k, d, 0]
                        er1 = e[ri, k, d, 1] + xr * e[ri, k, d, 2]
                    S[2 * j, col] = (cj * ef0 - sj * ef1) - er0
                    S[2 * j + 1, col] = (sj * ef0 + cj * ef1) - er1
        solve_inplace(S, b, 2 * C)
        for k in range(C):
            lam[k, 0] = b[2 * k]
            lam[k, 1] = b[2 * k + 1]
    for i in range(U):
        for q in range(4):
            acc[i, q] = a0[i, q]
        for k in range(max(i - 1, 0), min(i + 1, C)):  # the couplings of unit i (C = 0: none)
            for d in range(2):
                l = b[2 * k + d]
                for q in range(4):
                    acc[i, q] += l * e[i, k, d, q]


@njit(cache=True, error_model="numpy")
def _contact_moments(yaw, vel, cp, C, h, mc):
    """Contact yaw moment on the leading unit of every coupling (its trailing unit gets the opposite)."""
    for j in range(C):
        if not in_contact(yaw[j] - yaw[j + 1], cp[j, C_LIMIT]):  # the common case: apart
            mc[j] = 0.0
            continue
        mc[j] = contact_moment(yaw[j] - yaw[j + 1], vel[j, 2] - vel[j + 1, 2], cp[j, C_LIMIT], cp[j, C_KCONTACT],
                               cp[j, C_CCONTACT], cp[j, C_ICONTACT], h)


@njit(cache=True, error_model="numpy")
def _project(vel, cG, sG, cp, C):
    """Trailing units' (u, v) from the coupling velocity constraints, front to back (cos and sin of
    the articulation angles in cG, sG)."""
    for j in range(C):
        c = cG[j]
        s = sG[j]
        w0 = vel[j, 0]
        w1 = vel[j, 1] + vel[j, 2] * cp[j, C_XF]
        vel[j + 1, 0] = c * w0 - s * w1
        vel[j + 1, 1] = s * w0 + c * w1 - vel[j + 1, 2] * cp[j, C_XR]


@njit(cache=True, error_model="numpy")
def _fz_quasistatic(yaw, roll, lam, fxu_unit, fyu_axle, un, ax, cp, usup, misc, axle_unit, fcv, U, A, C,
                    qs, vrear):
    """Quasi-static normal loads per wheel (may be negative: lift-off)."""
    grav = np.empty(3)
    gravity(misc, grav)
    cG = np.empty(max(C, 1))
    sG = np.empty(max(C, 1))
    _articulation_trig(yaw, C, cG, sG)
    _fz_loads(roll, lam, fxu_unit, fyu_axle, un, ax, cp, usup, axle_unit, fcv, U, A, C, grav[2], cG, sG, qs,
              vrear)


@njit(cache=True, error_model="numpy")
def _fz_loads(roll, lam, fxu_unit, fyu_axle, un, ax, cp, usup, axle_unit, fcv, U, A, C, gz, cG, sG, qs, vrear):
    """:func:`_fz_quasistatic` with g_z and the articulation trigonometry given (as in the kernel)."""
    for i in range(U):
        vrear[i] = 0.0
    for i in range(U - 1, -1, -1):
        h = un[i, U_H]
        P = un[i, U_M] * gz + vrear[i]
        Q = -h * fxu_unit[i]
        if i < C:  # unit i leads coupling i: longitudinal force on i and the load from unit i+1
            fcx = -(cG[i] * lam[i, 0] + sG[i] * lam[i, 1])
            Q += -(h - cp[i, C_Z]) * fcx + cp[i, C_XF] * vrear[i]
        if i > 0:  # unit i trails coupling i - 1
            Q += -(h - cp[i - 1, C_Z]) * lam[i - 1, 0]
        if usup[i, SUP_ONE] > 0.0:  # one support location: only the vertical balance
            alpha = P * usup[i, SUP_I00]
            beta = 0.0
        else:
            alpha = usup[i, SUP_I00] * P + usup[i, SUP_I01] * Q
            beta = usup[i, SUP_I01] * P + usup[i, SUP_I11] * Q
        for a in range(A):
            if axle_unit[a] == i:
                fa = alpha + beta * ax[a, A_XS]
                T = 2.0 * ax[a, A_HT]
                dfz = (ax[a, A_KROLL] * roll[i] + fyu_axle[a] * ax[a, A_HRC]) / T
                qs[a, 0] = 0.5 * fa - dfz
                qs[a, 1] = 0.5 * fa + dfz
        if i > 0 and fcv[i] == 1:
            vrear[i - 1] = alpha + beta * cp[i - 1, C_XR]


@njit(cache=True, error_model="numpy")
def step_kernel(pos, yaw, roll, vel, omega, steer, fz, tyre, hitch, accout, contact, t,
                steer_cmd, drive, brake,
                unit, axle, coup, mu, misc, uminv, usup, axle_unit, fcv, model, dt, nsub):
    """Advance every environment by ``dt`` in ``nsub`` substeps, in place."""
    _step_rows(0, pos.shape[0], pos, yaw, roll, vel, omega, steer, fz, tyre, hitch, accout, contact, t, steer_cmd, drive,
               brake, unit, axle, coup, mu, misc, uminv, usup, axle_unit, fcv, model, dt, nsub)


@njit(cache=True, error_model="numpy", parallel=True)
def step_kernel_parallel(pos, yaw, roll, vel, omega, steer, fz, tyre, hitch, accout, contact, t,
                         steer_cmd, drive, brake,
                         unit, axle, coup, mu, misc, uminv, usup, axle_unit, fcv, model, dt, nsub, chunks):
    """``step_kernel`` on numba's threads: the environments in ``chunks`` contiguous blocks, one block per task
    (each with its own scratch arrays); every environment's numbers are those of ``step_kernel``."""
    N = pos.shape[0]
    for c in prange(chunks):
        _step_rows(c * N // chunks, (c + 1) * N // chunks, pos, yaw, roll, vel, omega, steer, fz, tyre, hitch, accout,
                   contact, t, steer_cmd, drive, brake, unit, axle, coup, mu, misc, uminv, usup, axle_unit, fcv, model,
                   dt, nsub)


@njit(cache=True, error_model="numpy")
def _step_rows(lo, hi, pos, yaw, roll, vel, omega, steer, fz, tyre, hitch, accout, contact, t,
               steer_cmd, drive, brake,
               unit, axle, coup, mu, misc, uminv, usup, axle_unit, fcv, model, dt, nsub):
    """Advance environments lo .. hi-1 by ``dt`` in ``nsub`` substeps, in place."""
    U = unit.shape[1]
    A = axle.shape[1]
    C = coup.shape[1]
    h = dt / nsub
    cw = np.ones((A, 2))
    sw = np.zeros((A, 2))
    uw = np.zeros((A, 2))
    vw = np.zeros((A, 2))
    fx = np.zeros((A, 2))
    fy = np.zeros((A, 2))
    acc = np.zeros((U, 4))
    lam = np.zeros((max(C, 1), 2))
    fxu_unit = np.zeros(U)
    fyu_axle = np.zeros(A)
    a0 = np.zeros((U, 4))
    e = np.zeros((U, max(C, 1), 2, 4))
    S = np.zeros((max(2 * C, 1), max(2 * C, 1)))
    b = np.zeros(max(2 * C, 1))
    tmp4 = np.zeros(4)
    tmp4b = np.zeros(4)
    qs = np.zeros((A, 2))
    fzu = np.zeros((A, 2))
    vrear = np.zeros(U)
    grav = np.zeros(3)
    cG = np.ones(max(C, 1))
    sG = np.zeros(max(C, 1))
    emode = np.zeros((max(C, 1), 2, 3, 4))
    mc = np.zeros(max(C, 1))
    for n in range(lo, hi):
        un = unit[n]
        ax = axle[n]
        cp = coup[n]
        ms = misc[n]
        vlow = ms[M_VLOW]
        afz = 1.0 - math.exp(-h / ms[M_TAUFZ])
        td = clip_drive(drive[n], ms[M_MAXDRIVE])
        # what stays constant over the step, or changes only at the end of a substep
        gravity(ms, grav)
        _coupling_modes(un, cp, uminv[n], C, emode, tmp4, tmp4b)
        _articulation_trig(yaw[n], C, cG, sG)
        for k in range(nsub):
            # steering with rate limits; the wheel angles only when the steer moved
            moved = steer_step(steer[n], steer_cmd[n], ax, A, h)
            if moved or k == 0:
                wheel_steer_cs(steer[n], ax, A, cw, sw)
            _contact_velocities(vel[n], ax, axle_unit, A, cw, sw, uw, vw)
            # wheel spin, implicit in the tyre force (backward Euler, solved per wheel)
            for a in range(A):
                R = ax[a, A_R]
                Iw = ax[a, A_IW]
                for s in range(2):
                    om = omega[n, a, s]
                    tb = brake_torque(brake[n, a, s], ax[a, A_TBMAX])
                    tdw = drive_torque(td, ax[a, A_DRIVE], ms[M_MAXPOWER], om)
                    omega[n, a, s], fx[a, s], fy[a, s] = wheel_update(
                        om, tdw, tb, uw[a, s], vw[a, s], R, Iw, h, fz[n, a, s], mu[n, a, s], ax[a, A_CS],
                        ax[a, A_CA], vlow, model)
            _contact_moments(yaw[n], vel[n], cp, C, h, mc)
            _accelerations(vel[n], roll[n], fx, fy, cw, sw, un, ax, cp, uminv[n], axle_unit, U, A, C, grav, cG, sG,
                           emode, mc, acc, lam, fxu_unit, fyu_axle, a0, e, S, b)
            for i in range(U):
                for q in range(4):
                    vel[n, i, q] += h * acc[i, q]
                yaw[n, i] += h * vel[n, i, 2]
                roll[n, i] += h * vel[n, i, 3]
            c0 = math.cos(yaw[n, 0])
            s0 = math.sin(yaw[n, 0])
            pos[n, 0] += h * (c0 * vel[n, 0, 0] - s0 * vel[n, 0, 1])
            pos[n, 1] += h * (s0 * vel[n, 0, 0] + c0 * vel[n, 0, 1])
            _articulation_trig(yaw[n], C, cG, sG)
            _project(vel[n], cG, sG, cp, C)
            _fz_loads(roll[n], lam, fxu_unit, fyu_axle, un, ax, cp, usup[n], axle_unit, fcv, U, A, C, grav[2], cG,
                      sG, qs, vrear)
            for a in range(A):
                for s in range(2):
                    fzu[a, s] = fz[n, a, s]
                    fz[n, a, s] += afz * (max(qs[a, s], 0.0) - fz[n, a, s])
        # diagnostics of the last substep
        for a in range(A):
            R = ax[a, A_R]
            for s in range(2):
                store_tyre(tyre[n], a, s, fx[a, s], fy[a, s], omega[n, a, s], R, uw[a, s], vw[a, s], vlow, qs[a, s],
                           fzu[a, s])
        for k in range(C):
            hitch[n, k, 0] = lam[k, 0]
            hitch[n, k, 1] = lam[k, 1]
            contact[n, k] = mc[k]
        for i in range(U):
            accout[n, i, 0] = acc[i, 0] - vel[n, i, 1] * vel[n, i, 2]
            accout[n, i, 1] = acc[i, 1] + vel[n, i, 0] * vel[n, i, 2]
        t[n] += dt


@njit(cache=True, error_model="numpy")
def rhs_single(x, steer_w_axle, drive, brake, un, ax, cp, mu, ms, uminv, usup, axle_unit, fcv, model, out):
    """Continuous-time right-hand side for one environment (reference integration with scipy).

    x = [X0, Y0, psi(U), phi(U), u0, v0, r(U), p(U), omega(A*2), fz(A*2)]; the trailing units' (u, v)
    follow from the constraints. Steering is held at ``steer_w_axle`` (mean steer per axle)."""
    U = un.shape[0]
    A = ax.shape[0]
    C = cp.shape[0]
    yaw = x[2:2 + U].copy()
    roll = x[2 + U:2 + 2 * U].copy()
    o = 2 + 2 * U
    vel = np.zeros((U, 4))
    vel[0, 0] = x[o]
    vel[0, 1] = x[o + 1]
    for i in range(U):
        vel[i, 2] = x[o + 2 + i]
        vel[i, 3] = x[o + 2 + U + i]
    grav = np.empty(3)
    gravity(ms, grav)
    cG = np.ones(max(C, 1))
    sG = np.zeros(max(C, 1))
    _articulation_trig(yaw, C, cG, sG)
    emode = np.zeros((max(C, 1), 2, 3, 4))
    _coupling_modes(un, cp, uminv, C, emode, np.zeros(4), np.zeros(4))
    _project(vel, cG, sG, cp, C)
    ow = o + 2 + 2 * U
    omega = x[ow:ow + 2 * A].copy().reshape((A, 2))
    fz = x[ow + 2 * A:ow + 4 * A].copy().reshape((A, 2))
    dw = np.zeros((A, 2))
    uw = np.zeros((A, 2))
    vw = np.zeros((A, 2))
    fx = np.zeros((A, 2))
    fy = np.zeros((A, 2))
    cw = np.ones((A, 2))
    sw = np.zeros((A, 2))
    wheel_steer(steer_w_axle, ax, A, dw, cw, sw)
    _contact_velocities(vel, ax, axle_unit, A, cw, sw, uw, vw)
    wheel_tyre_forces(model, uw, vw, omega, fz, mu, ax, A, ms[M_VLOW], fx, fy)
    acc = np.zeros((U, 4))
    lam = np.zeros((max(C, 1), 2))
    fxu_unit = np.zeros(U)
    fyu_axle = np.zeros(A)
    a0 = np.zeros((U, 4))
    e = np.zeros((U, max(C, 1), 2, 4))
    S = np.zeros((max(2 * C, 1), max(2 * C, 1)))
    b = np.zeros(max(2 * C, 1))
    mc = np.zeros(max(C, 1))
    _contact_moments(yaw, vel, cp, C, 0.0, mc)
    _accelerations(vel, roll, fx, fy, cw, sw, un, ax, cp, uminv, axle_unit, U, A, C, grav, cG, sG, emode, mc,
                   acc, lam, fxu_unit, fyu_axle, a0, e, S, b)
    qs = np.zeros((A, 2))
    _fz_loads(roll, lam, fxu_unit, fyu_axle, un, ax, cp, usup, axle_unit, fcv, U, A, C, grav[2], cG, sG, qs,
              np.zeros(U))
    c0 = math.cos(yaw[0])
    s0 = math.sin(yaw[0])
    out[0] = c0 * vel[0, 0] - s0 * vel[0, 1]
    out[1] = s0 * vel[0, 0] + c0 * vel[0, 1]
    for i in range(U):
        out[2 + i] = vel[i, 2]
        out[2 + U + i] = vel[i, 3]
    out[o] = acc[0, 0]
    out[o + 1] = acc[0, 1]
    for i in range(U):
        out[o + 2 + i] = acc[i, 2]
        out[o + 2 + U + i] = acc[i, 3]
    td = clip_drive(drive, ms[M_MAXDRIVE])
    for a in range(A):
        for s in range(2):
            R = ax[a, A_R]
            tb = brake_torque(brake[a, s], ax[a, A_TBMAX])
            tw = drive_torque(td, ax[a, A_DRIVE], ms[M_MAXPOWER], omega[a, s])
            out[ow + 2 * a + s] = wheel_spin_rate(tw, tb, omega[a, s], R, fx[a, s], ax[a, A_IW])
            out[ow + 2 * A + 2 * a + s] = (max(qs[a, s], 0.0) - fz[a, s]) / ms[M_TAUFZ]
