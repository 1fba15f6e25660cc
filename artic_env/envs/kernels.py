"""Compiled episode logic shared by every environment: the frame of a step in one pass over the environments.

:meth:`~artic_env.envs.base.ArticTask.build_frame` defines each frame quantity with batched numpy (the
reference, ``compiled=False``); the kernels here compute the same numbers, operation for operation, in one
loop over the environments (``compiled=True``, the default), and only over the rows asked for, so that a
partial reset costs what its own environments cost. ``tests/test_compiled.py`` checks that both give
bit-identical observations, rewards, flags, infos and frames. Two things the numpy path does not do change no
result: the route searches skip segments that provably cannot be the closest (``closest_pruned``), and the
loops issue prefetch hints for the route and trail windows of the environments a few rows on (in the vector
env's loop those are out of cache after the dynamics step).

Rules that keep the two paths bit-identical: the same floating-point operations in the same order (no
``fastmath``: no reassociation, no fused multiply-add), sums in index order, and no transcendental function
whose numpy (SIMD) and libm results may differ: ``np.arctan``, ``np.cos`` and ``np.sin`` stay numpy calls on the
batch (the kernels return their arguments, or take their results), while ``sqrt`` and ``hypot`` (correctly
rounded) are used here.
"""
from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from ..dynamics.common import wrap_angle_fast
from ..metrics import trail_closest_row, trail_curvature_row
from ..roads import _search_from

DEG = 180.0 / math.pi  # np.degrees(x) is x * (180 / pi), bit for bit


@intrinsic
def prefetch(typingctx, arr, i, j):
    """Ask the CPU to start loading the cache line of ``arr[i, j]`` (``arr[i, j, 0]`` for 3-D) and go on (LLVM's
    ``llvm.prefetch``: a hint, no effect on any result)."""
    if not isinstance(arr, types.Array) or arr.ndim not in (2, 3):
        return None
    sig = types.void(arr, i, j)

    def codegen(context, builder, signature, args):
        ary_t = signature.args[0]
        ary = context.make_array(ary_t)(context, builder, args[0])
        idx = [context.cast(builder, args[1], signature.args[1], types.intp),
               context.cast(builder, args[2], signature.args[2], types.intp)]
        idx += [context.get_constant(types.intp, 0)] * (ary_t.ndim - 2)
        ptr = cgutils.get_item_pointer(context, builder, ary_t, ary, idx)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]),
                                            "llvm.prefetch.p0i8")
        # read, keep in all cache levels, data cache
        builder.call(fn, [builder.bitcast(ptr, i8p), ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)])
        return context.get_dummy_value()
    return sig, codegen


# numpy's own comparisons (which operand wins for equal values, signed zeros, NaN), for bit-identical results
@njit(cache=True, inline="always")
def npmax(a, b):
    """``np.maximum(a, b)``."""
    return a if (a >= b or a != a) else b


@njit(cache=True, inline="always")
def npmin(a, b):
    """``np.minimum(a, b)``."""
    return a if (a <= b or a != a) else b


@njit(cache=True, inline="always")
def npclip(x, lo, hi):
    """``np.clip(x, lo, hi)``."""
    t = x if (x != x or x > lo) else lo
    return t if (t != t or t < hi) else hi


@njit(cache=True, error_model="numpy")
def closest_pruned(xy, n, lo, hi, px, py, lmax):
    """``roads.closest_on_polyline`` (the same segment, fraction, squared distance and side, bit for bit) without
    the projection onto a segment whose start is farther from the point than the best distance so far plus
    ``lmax``, an upper bound on the chords' lengths: every point of that segment is farther than the best, so it
    could not replace it (with margins far beyond the rounding of either distance)."""
    best = 1e300
    bj = lo
    bt = 0.0
    thr = math.inf
    for j in range(lo, hi):
        ax = xy[n, j, 0]
        ay = xy[n, j, 1]
        qx = px - ax
        qy = py - ay
        if qx * qx + qy * qy > thr:
            continue
        dx = xy[n, j + 1, 0] - ax
        dy = xy[n, j + 1, 1] - ay
        L2 = max(dx * dx + dy * dy, 1e-12)
        t = min(max(((px - ax) * dx + (py - ay) * dy) / L2, 0.0), 1.0)
        ex = px - (ax + t * dx)
        ey = py - (ay + t * dy)
        d2 = ex * ex + ey * ey
        if d2 < best:
            best = d2
            bj = j
            bt = t
            r = math.sqrt(best) * (1.0 + 1e-9) + lmax + 1e-9
            thr = r * r * (1.0 + 1e-9)
    dx = xy[n, bj + 1, 0] - xy[n, bj, 0]
    dy = xy[n, bj + 1, 1] - xy[n, bj, 1]
    cr = dx * (py - (xy[n, bj, 1] + bt * dy)) - dy * (px - (xy[n, bj, 0] + bt * dx))
    return bj, bt, best, (1.0 if cr > 0 else (-1.0 if cr < 0 else 0.0))


@njit(cache=True, error_model="numpy")
def trail_append_row(buf, count, hints, n, x, y, ds):
    """``PathHistory.append`` for environment ``n``: the point (x, y) joins the trail once it is ``ds`` from the
    last one; a full trail drops its oldest half first (``hints[n]``, the trail indices tracked on it, shift)."""
    K = buf.shape[1]
    c = count[n]
    if math.hypot(x - buf[n, c - 1, 0], y - buf[n, c - 1, 1]) >= ds:
        if c >= K:
            h = K // 2
            for j in range(K - h):
                buf[n, j, 0] = buf[n, j + h, 0]
                buf[n, j, 1] = buf[n, j + h, 1]
            c -= h
            for m in range(hints.shape[1]):
                hints[n, m] = max(hints[n, m] - h, 0)
        buf[n, c, 0] = x
        buf[n, c, 1] = y
        count[n] = c + 1


@njit(cache=True, error_model="numpy")
def frame_core(rows, search, first_trail, grow, yaw, vel, fzqs, c_yaw, s_yaw, cg, rear, hitch, axle_xy, axle_unit,
               rxy, rs, rhd, rk, lmax, buf, count, trail_ds, trail_hint, trail_half, preview_m, back, ahead,
               lat_gain, soft, heading_gain,
               unit_lane, ul_back, ul_ahead, jackknife_deg, look, look_from_front,
               p_s, p_lat, p_hd, p_k, p_idx, front_s, heading_error, unit_lat, unit_idx, off, trail_turn, trail_hd,
               trail_k, art, art_rate, jack, rollover, ltr, steer_heading, steer_atan_arg, curv_ahead):
    """The common frame quantities of environments ``rows`` (see ``ArticTask.build_frame``), written into the
    output arrays (the other rows are left as they are). ``search[n]``: a reset, every search over the whole
    route and trail; ``first_trail``: the trail has no tracked points yet (its first frame); ``grow``: the lead
    point joins the trail first. ``steer_heading`` and ``steer_atan_arg`` are the driver's heading term and the
    argument of its arctan (the caller adds ``np.arctan`` of it). ``trail_turn`` and ``trail_k``: the turn direction
    of the trail at each trailing unit's rear end (the caller computes the off-tracking rate from it with numpy's
    cos and sin) and the trail's curvature at its closest chord (``PathHistory.curvature`` with ``trail_half``). ``curv_ahead`` (N, len(look)): the route
    curvature ``look`` ahead of the preview point (of the front axle with ``look_from_front``), as
    ``RouteBatch.curvature_at(s + look, preview index)`` gives it (a task's ``frame_curvature_ahead``). Route
    searches use ``closest_pruned`` with ``lmax`` (``RouteBatch.max_chord``); the next environments' route and
    trail windows are prefetched."""
    U = yaw.shape[1]
    C = U - 1
    A = axle_unit.shape[0]
    K = rs.shape[1]
    R = rows.shape[0]
    touched = 0.0
    for r in range(R):
        if r + PREFETCH_AHEAD < R:
            touched += _prefetch(rows[r + PREFETCH_AHEAD], search, p_idx, unit_idx, unit_lane, trail_hint, rxy, rs, rhd,
                                 rk, buf, back, ahead, look)
        n = rows[r]
        full = search[n]
        # the trail of the lead point (hitch 0, else the tractor's CG)
        if grow:
            if hitch.shape[1] > 0:
                trail_append_row(buf, count, trail_hint, n, hitch[n, 0, 0], hitch[n, 0, 1], trail_ds)
            else:
                trail_append_row(buf, count, trail_hint, n, cg[n, 0, 0], cg[n, 0, 1], trail_ds)
        # the driver's preview point on the route: a whole-route search at a reset, then the window around it
        px = axle_xy[n, 0, 0] + preview_m * c_yaw[n, 0]
        py = axle_xy[n, 0, 1] + preview_m * s_yaw[n, 0]
        hint = p_idx[n]
        if full:
            hint = closest_pruned(rxy, n, 0, K - 1, px, py, lmax[n])[0]
        lo = max(hint - back, 0)
        hi = min(hint + ahead, K - 1)
        bj, bt, d2, sg = closest_pruned(rxy, n, lo, hi, px, py, lmax[n])
        p_lat[n] = sg * math.sqrt(d2)
        p_s[n] = rs[n, bj] + bt * (rs[n, bj + 1] - rs[n, bj])
        p_hd[n] = rhd[n, bj] + bt * (rhd[n, bj + 1] - rhd[n, bj])
        p_k[n] = rk[n, bj + 1]
        p_idx[n] = bj
        front_s[n] = p_s[n] - preview_m
        heading_error[n] = wrap_angle_fast(p_hd[n] - yaw[n, 0])
        j = bj
        for m in range(look.shape[0]):  # (RouteBatch.curvature_at's search from the projection's segment)
            j = _search_from(rs[n], (front_s[n] if look_from_front else p_s[n]) + look[m], j)
            curv_ahead[n, m] = rk[n, min(max(j, 1), K - 1)]
        # every unit's CG and rear end from the route
        if unit_lane:
            for m in range(2 * U):
                qx = cg[n, m // 2, 0] if m % 2 == 0 else rear[n, m // 2, 0]
                qy = cg[n, m // 2, 1] if m % 2 == 0 else rear[n, m // 2, 1]
                h = unit_idx[n, m]
                if full:
                    h = closest_pruned(rxy, n, 0, K - 1, qx, qy, lmax[n])[0]
                bj, bt, d2, sg = closest_pruned(rxy, n, max(h - ul_back, 0), min(h + ul_ahead, K - 1), qx, qy, lmax[n])
                unit_lat[n, m] = sg * math.sqrt(d2)
                unit_idx[n, m] = bj
        # each trailing unit's rear end from the lead point's trail
        for i in range(1, U):
            qx, qy = rear[n, i, 0], rear[n, i, 1]
            if first_trail:
                left, hd, turn, bj = trail_closest_row(buf, n, count[n], qx, qy, 0, 15, 15, True, 10)
            else:
                h = trail_hint[n, i - 1]
                if full:
                    h = trail_closest_row(buf, n, count[n], qx, qy, 0, 15, 15, True, 10)[3]
                left, hd, turn, bj = trail_closest_row(buf, n, count[n], qx, qy, h, 15, 15, False, 10)
            trail_hint[n, i - 1] = bj
            off[n, i - 1] = left * turn
            trail_hd[n, i - 1] = wrap_angle_fast(hd - yaw[n, i])
            trail_turn[n, i - 1] = turn
            trail_k[n, i - 1] = trail_curvature_row(buf, n, count[n], bj, trail_half)
        # articulation, jack-knife
        jk = False
        for j in range(C):
            a = wrap_angle_fast(yaw[n, j] - yaw[n, j + 1])
            art[n, j] = a
            art_rate[n, j] = vel[n, j, 2] - vel[n, j + 1, 2]
            if abs(a * DEG) > jackknife_deg:
                jk = True
        jack[n] = jk
        # rollover (every wheel of one side of the unit lifted) and load transfer ratio per unit
        for i in range(U):
            left_off = True
            right_off = True
            fl = 0.0
            fr = 0.0
            first = True
            for a in range(A):
                if axle_unit[a] == i:
                    left_off = left_off and fzqs[n, a, 0] <= 0
                    right_off = right_off and fzqs[n, a, 1] <= 0
                    fl = fzqs[n, a, 0] if first else fl + fzqs[n, a, 0]  # (a numpy sum starts from its first entry)
                    fr = fzqs[n, a, 1] if first else fr + fzqs[n, a, 1]
                    first = False
            rollover[n, i] = left_off or right_off
            ltr[n, i] = (fr - fl) / npmax(fr + fl, 1e-9)
        # the driver's next steer command: heading term, and the arctan's argument
        steer_heading[n] = heading_gain * heading_error[n]
        steer_atan_arg[n] = lat_gain * -p_lat[n] / (abs(vel[n, 0, 0]) + soft)
    return touched


PREFETCH_AHEAD = 8  # environments: ``frame_core`` reads this far ahead's route and trail windows first


@njit(cache=True, error_model="numpy")
def _prefetch(q, search, p_idx, unit_idx, unit_lane, trail_hint, rxy, rs, rhd, rk, buf, back, ahead, look):
    """Prefetch hints for the route and trail windows environment ``q`` will search (each environment's route and
    trail are far in memory from the next one's and usually out of cache after a dynamics step; the loads then
    overlap with the work on the environments before it). Returns 0.0."""
    if search[q]:
        return 0.0
    K = rs.shape[1]
    lo = p_idx[q]
    hi = p_idx[q]
    if unit_lane:
        for m in range(unit_idx.shape[1]):
            lo = min(lo, unit_idx[q, m])
            hi = max(hi, unit_idx[q, m])
    lo = min(max(lo - back, 0), K - 1)
    hi = min(max(hi + ahead, 0), K - 1)
    for j in range(lo, hi + 1, 4):  # 4 points of 16 bytes per 64-byte line
        prefetch(rxy, q, j)
    j = min(max(p_idx[q], 0), K - 1)
    end = j + 1
    if look.shape[0]:  # the curvature look-ahead's samples (at least 0.25 m apart)
        end = min(j + 4 * int(look[look.shape[0] - 1]) + 9, K)
    for i in range(j, end, 8):  # 8 values per 64-byte line
        prefetch(rs, q, i)
        prefetch(rk, q, i)
    prefetch(rhd, q, j)
    if unit_lane:  # (the route heading at the units' CGs: BrakeBend's yaw departure)
        for m in range(0, unit_idx.shape[1], 2):
            prefetch(rhd, q, min(max(unit_idx[q, m], 0), K - 1))
    nb = buf.shape[1]
    for i in range(trail_hint.shape[1]):
        h = trail_hint[q, i]
        for j in range(max(h - 15, 0), min(h + 17, nb), 4):
            prefetch(buf, q, j)
    return 0.0


@njit(cache=True, error_model="numpy")
def speed_control(vel, u_ref, gain, shift_speed, mass, drive_r, static_fz, r_wheel, tbmax, g, drive, brake):
    """``Driver.speed``: drive torque (N,) and service brake torques (N, A, 2) holding ``u_ref``, into ``drive``
    and ``brake``."""
    N, A = tbmax.shape
    for n in range(N):
        u = vel[n, 0, 0]
        a_cmd = gain * (u_ref[n] - u)
        if u_ref[n] < 0.0:
            along = a_cmd < 0
            against = u > shift_speed
        else:
            along = a_cmd > 0
            against = u < -shift_speed
        traction = along and not against
        drive[n] = a_cmd * mass[n] * drive_r[n] if traction else 0.0
        decel = 0.0 if traction else abs(a_cmd)
        for a in range(A):
            for s in range(2):
                brake[n, a, s] = npmin((decel / g) * static_fz[n, a, s] * r_wheel[n, a], tbmax[n, a])


@njit(cache=True, error_model="numpy")
def common_info(art, off, rollover, speed, max_art, max_off, art_deg, rollover_any, max_art_max, max_off_max,
                speed_kmh):
    """The running maxima of |articulation| (deg) and |off-tracking| (updated in place) and the info entries of
    ``ArticTask.common_info`` computed from the frame (degrees, any unit rolled over, km/h, the maxima's
    largest entry; 0 without couplings or trailing units)."""
    N, C = art.shape
    T = off.shape[1]
    U = rollover.shape[1]
    for n in range(N):
        for j in range(C):
            d = art[n, j] * DEG
            art_deg[n, j] = d
            max_art[n, j] = npmax(max_art[n, j], abs(d))
            max_art_max[n] = max_art[n, j] if j == 0 else npmax(max_art_max[n], max_art[n, j])
        for j in range(T):
            max_off[n, j] = npmax(max_off[n, j], abs(off[n, j]))
            max_off_max[n] = max_off[n, j] if j == 0 else npmax(max_off_max[n], max_off[n, j])
        r = False
        for i in range(U):
            r = r or rollover[n, i]
        rollover_any[n] = r
        speed_kmh[n] = speed[n] * 3.6
