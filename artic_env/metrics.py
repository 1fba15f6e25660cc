"""Performance measures shared by the CLI, the environments' info and evaluation.

- articulation angle of each coupling (yaw of the leading unit minus the trailing unit);
- off-tracking: signed distance of each trailing unit's rear end (its follow point) from the path
  traced by hitch 0 (the tractor's fifth wheel), positive towards the inside of the turn (seed 001
  section 8);
- load transfer ratio per unit, |sum F_z,right - sum F_z,left| / sum F_z;
- jack-knife flag (|articulation| beyond a threshold) and rollover flag (every wheel of one side of a
  unit unloaded).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .dynamics import T_FZQS, State, articulation
from .dynamics.common import side_lifted, wrap_angle_fast
from .dynamics.params import Params
from .roads import closest_on_polyline

TRAIL_CURVATURE_HALF_WINDOW = 4  # chords each side of the closest one in PathHistory.curvature (about 2 m)


class PathHistory:
    """Batched breadcrumb trail of one point per environment (the path of hitch 0).

    Points are appended whenever the point has moved ``ds`` since the last one; when the buffer is
    full the oldest half is dropped (all environments at once, vectorised)."""

    def __init__(self, n_envs: int, ds: float = 0.2, max_points: int = 1024):
        self.ds = ds
        self.K = max_points
        self.buf = np.zeros((n_envs, max_points, 2))
        self.count = np.zeros(n_envs, dtype=np.int64)
        self.hints: dict = {}  # tracked points' closest-segment indices (see ``tracked``)

    def reset(self, xy: np.ndarray, heading: np.ndarray, back_m: float = 60.0, mask=None) -> None:
        """Start the trails at ``xy`` with a straight lead-in of ``back_m`` behind it along ``heading``
        (the vehicle starts in line, as if it had driven straight)."""
        N = self.buf.shape[0]
        rows = np.arange(N) if mask is None else np.nonzero(np.asarray(mask, bool))[0]
        n = int(min(back_m / self.ds, self.K // 2)) + 1
        d = np.linspace(-(n - 1) * self.ds, 0.0, n)
        hd = np.broadcast_to(np.asarray(heading, float), (N,))[rows]
        xy = np.asarray(xy, float)[rows]  # only the rows being reset are computed
        self.buf[rows, :n] = xy[:, None, :] + d[None, :, None] * np.stack([np.cos(hd), np.sin(hd)], -1)[:, None, :]
        self.count[rows] = n

    def append(self, xy: np.ndarray) -> None:
        N = self.buf.shape[0]
        rows = np.arange(N)
        last = self.buf[rows, self.count - 1]
        move = np.hypot(*(xy - last).T) >= self.ds
        if not move.any():
            return
        full = move & (self.count >= self.K)
        if full.any():
            h = self.K // 2
            self.buf[full, : self.K - h] = self.buf[full, h:]
            self.count[full] -= h
            for hint in self.hints.values():
                hint[full] = np.maximum(hint[full] - h, 0)
        idx = self.count[move]
        self.buf[rows[move], idx] = xy[move]
        self.count[move] += 1

    def closest(self, pts: np.ndarray, hint: np.ndarray | None = None, back: int = 15, ahead: int = 15,
                look: int = 10, rows: np.ndarray | None = None):
        """For points (N, 2): signed distance from the trail (positive left of its direction), the
        trail heading at the closest point (blended between neighbouring chords), the turn direction
        there (+1 left, -1 right; +1 on a straight) and the closest segment index (a hint for the next
        call, which then searches only hint-back .. hint+ahead). ``rows`` restricts the query to
        those environments (``pts`` and ``hint`` then have one row per entry)."""
        buf = self.buf if rows is None else self.buf[rows]
        count = self.count if rows is None else self.count[rows]
        h = np.zeros(buf.shape[0], np.int64) if hint is None else np.ascontiguousarray(hint, dtype=np.int64)
        return _trail_closest(buf, count, np.ascontiguousarray(pts, dtype=float), h, int(back), int(ahead),
                              hint is None, int(look))

    def tracked(self, key, pts: np.ndarray, reset: np.ndarray | None = None):
        """``closest`` for a point that moves along the trail, remembering its hint under ``key``:
        a whole-trail search the first time and for the environments in ``reset``, a short window
        otherwise (the cost of a step does not grow with the trail)."""
        h = self.hints.get(key)
        if h is None:
            out = self.closest(pts)
            self.hints[key] = out[3].copy()
            return out
        if reset is not None and np.any(reset):
            r = np.nonzero(reset)[0]
            h[r] = self.closest(pts[r], rows=r)[3]
        out = self.closest(pts, h)
        self.hints[key] = out[3].copy()
        return out

    def curvature(self, idx: np.ndarray, half_window: int = TRAIL_CURVATURE_HALF_WINDOW) -> np.ndarray:
        """Curvature (1/m, positive turning left) of the trail at segments ``idx`` (N, M) (e.g. ``closest``'s
        index): the heading change from chord idx - half_window to chord idx + half_window over the length of
        trail between the two chords' midpoints (about 2 m at ds = 0.25; exact on a circle up to the chords'
        O((ds/R)^2) shortening). The window is clipped to the trail's ends (0 on a trail of one chord)."""
        idx = np.ascontiguousarray(np.asarray(idx).reshape(self.buf.shape[0], -1), dtype=np.int64)
        return _trail_curvature(self.buf, self.count, idx, int(half_window))

    def offset(self, pts: np.ndarray, hint: np.ndarray | None = None) -> np.ndarray:
        """Signed distance of ``pts`` (N, 2) from the trail, positive towards the inside of the turn."""
        left, _, turn, _ = self.closest(pts, hint)
        return left * turn


def ltr(state: State, params: Params) -> np.ndarray:
    """Signed load transfer ratio per unit (N, U): (right - left) / total, positive = right loaded."""
    fz = state.tyre[..., T_FZQS]
    U = params.n_units
    out = np.zeros((state.n_envs, U))
    for i in range(U):
        m = params.axle_unit == i
        left = fz[:, m, 0].sum(axis=1)
        right = fz[:, m, 1].sum(axis=1)
        out[:, i] = (right - left) / np.maximum(right + left, 1e-9)
    return out


def rollover_flags(state: State, params: Params) -> np.ndarray:
    """(N, U) bool: every wheel of one side of the unit has lifted (quasi-static load <= 0)."""
    return side_lifted(state.tyre[..., T_FZQS], params.axle_unit)


def jackknife_flags(state: State, threshold_deg: float) -> np.ndarray:
    """(N, C) bool: |articulation| of the coupling exceeds ``threshold_deg``."""
    return np.abs(np.degrees(articulation(state))) > threshold_deg


@njit(cache=True, error_model="numpy")
def _seg_heading(buf, n, k, count):
    k = min(max(k, 0), max(count - 2, 0))
    return math.atan2(buf[n, k + 1, 1] - buf[n, k, 1], buf[n, k + 1, 0] - buf[n, k, 0])


@njit(cache=True, error_model="numpy")
def trail_closest_row(buf, n, c, px, py, hint, back, ahead, full, look):
    """``PathHistory.closest`` for environment ``n`` (its trail ``buf[n]`` of ``c`` points) and one point: signed
    distance (left +), blended heading, turn direction and closest segment (the compiled frame calls it per
    environment; ``_trail_closest`` loops it over the batch)."""
    last = c - 2  # last valid segment
    lo = 0 if full else min(max(hint - back, 0), max(last, 0))
    hi = last if full else min(hint + ahead, last)
    bj, bt, d2, sg = closest_on_polyline(buf, n, lo, hi + 1, px, py)
    # heading blended between neighbouring chords so that it varies smoothly along the trail
    hj = _seg_heading(buf, n, bj, c)
    if bt < 0.5:
        heading = hj + (bt - 0.5) * wrap_angle_fast(hj - _seg_heading(buf, n, bj - 1, c))
    else:
        heading = hj + (bt - 0.5) * wrap_angle_fast(_seg_heading(buf, n, bj + 1, c) - hj)
    dh = wrap_angle_fast(_seg_heading(buf, n, bj + look, c) - _seg_heading(buf, n, bj - look, c))
    turn = (1.0 if dh > 0 else -1.0) if abs(dh) > 1e-3 else 1.0
    return sg * math.sqrt(d2), heading, turn, bj


@njit(cache=True, error_model="numpy")
def _trail_closest(buf, count, pts, hint, back, ahead, full, look):
    N = buf.shape[0]
    left = np.empty(N)
    heading = np.empty(N)
    turn = np.empty(N)
    idx = np.empty(N, np.int64)
    for n in range(N):
        left[n], heading[n], turn[n], idx[n] = trail_closest_row(buf, n, count[n], pts[n, 0], pts[n, 1], hint[n], back,
                                                                 ahead, full, look)
    return left, heading, turn, idx


@njit(cache=True, error_model="numpy")
def trail_curvature_row(buf, n, c, j, half):
    """``PathHistory.curvature`` of environment ``n`` (its trail ``buf[n]`` of ``c`` points) at segment ``j`` (the
    compiled frame calls it per environment; ``_trail_curvature`` loops it over the batch)."""
    last = c - 2  # last valid chord
    a = min(max(j - half, 0), max(last, 0))
    b = min(max(j + half, 0), max(last, 0))
    if b <= a:
        return 0.0
    turn = 0.0
    length = 0.0
    prev = _seg_heading(buf, n, a, c)
    for k in range(a, b + 1):
        ch = math.hypot(buf[n, k + 1, 0] - buf[n, k, 0], buf[n, k + 1, 1] - buf[n, k, 1])
        length += 0.5 * ch if (k == a or k == b) else ch
        if k > a:
            h = _seg_heading(buf, n, k, c)
            turn += wrap_angle_fast(h - prev)
            prev = h
    return turn / length if length > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def _trail_curvature(buf, count, idx, half):
    N, M = idx.shape
    out = np.zeros((N, M))
    for n in range(N):
        for m in range(M):
            out[n, m] = trail_curvature_row(buf, n, count[n], idx[n, m], half)
    return out
