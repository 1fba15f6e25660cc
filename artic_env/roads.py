"""Routes: sequences of straights, arcs and lane changes; distance along and signed lateral error.

A route is described by a list of segments (YAML or Python dicts), each a one-key mapping:

    - straight: {length_m: 50}
    - arc: {radius_m: 12.5, angle_deg: 90}        # positive angle turns left
    - lane-change: {length_m: 60, offset_m: 3.5}  # cosine-shaped lateral shift, positive to the left

It is sampled into a dense polyline (``ds``); the last heading is continued by a straight tail so that
projection stays defined past the end. ``lateral`` is positive to the left of the direction of travel.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np
from numba import njit

SEGMENT_KEYS = {"straight": {"length_m"}, "arc": {"radius_m", "angle_deg"},
                "lane-change": {"length_m", "offset_m"}}


class RouteError(ValueError):
    pass


@functools.lru_cache(maxsize=64)
def _straight_points(L: float, ds: float):
    """``_seg_points`` of a straight (read-only arrays, cached: environments rebuild routes with the
    same approach and tail straights at every reset)."""
    n = max(int(math.ceil(L / ds)), 1)
    s = np.linspace(0.0, L, n + 1)
    out = (s, np.zeros_like(s), np.zeros_like(s), np.zeros_like(s))
    for a in out:
        a.flags.writeable = False
    return out


@functools.lru_cache(maxsize=64)
def _lead_offsets(n_lead: int, ds: float) -> np.ndarray:
    """Distances of the lead-in samples behind a route's start (read-only, cached)."""
    back = np.linspace(-n_lead * ds, 0.0, n_lead + 1) if n_lead else np.array([0.0])
    back.flags.writeable = False
    return back


def _seg_points(kind: str, spec: Mapping[str, float], ds: float):
    """Local samples (x, y, heading, curvature) of one segment starting at the origin heading +x."""
    if kind == "straight":
        return _straight_points(float(spec["length_m"]), float(ds))
    if kind == "arc":
        R = float(spec["radius_m"])
        ang = math.radians(float(spec["angle_deg"]))
        L = abs(ang) * R
        n = max(int(math.ceil(L / ds)), 1)
        th = np.linspace(0.0, ang, n + 1)
        sg = 1.0 if ang >= 0 else -1.0
        x = R * np.sin(np.abs(th))
        y = sg * R * (1.0 - np.cos(th))
        return x, y, th, np.full_like(th, sg / R)
    if kind == "lane-change":
        L = float(spec["length_m"])
        off = float(spec["offset_m"])
        n = max(int(math.ceil(L / ds)), 2)
        x = np.linspace(0.0, L, 4 * n + 1)
        y = 0.5 * off * (1.0 - np.cos(np.pi * x / L))
        dy = 0.5 * off * np.pi / L * np.sin(np.pi * x / L)
        ddy = 0.5 * off * (np.pi / L) ** 2 * np.cos(np.pi * x / L)
        hd = np.arctan(dy)
        k = ddy / (1.0 + dy ** 2) ** 1.5
        return x, y, hd, k
    raise RouteError(f"unknown segment type {kind!r} (use {', '.join(SEGMENT_KEYS)})")


def parse_segments(segments: Sequence[Any], where: str = "route") -> list[tuple[str, dict]]:
    out = []
    if not isinstance(segments, (list, tuple)) or not segments:
        raise RouteError(f"{where}: expected a non-empty list of segments")
    for k, seg in enumerate(segments):
        w = f"{where}[{k}]"
        if not isinstance(seg, (dict, Mapping)) or len(seg) != 1:  # dict first: the fast common case
            raise RouteError(f"{w}: each segment is a one-key mapping like {{straight: {{length_m: 50}}}}")
        (kind, spec), = seg.items()
        if kind not in SEGMENT_KEYS:
            raise RouteError(f"{w}: unknown segment type {kind!r} (use {', '.join(SEGMENT_KEYS)})")
        if not isinstance(spec, (dict, Mapping)):
            raise RouteError(f"{w}.{kind}: expected a mapping of parameters")
        keys = set(spec)
        if keys != SEGMENT_KEYS[kind]:
            missing = SEGMENT_KEYS[kind] - keys
            extra = keys - SEGMENT_KEYS[kind]
            raise RouteError(f"{w}.{kind}: " + (f"missing {sorted(missing)} " if missing else "")
                             + (f"unknown {sorted(extra)}" if extra else ""))
        vals = {}
        for key, val in spec.items():
            if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
                raise RouteError(f"{w}.{kind}.{key}: expected a finite number, got {val!r}")
            vals[key] = float(val)
        if kind in ("straight", "lane-change") and vals["length_m"] <= 0:
            raise RouteError(f"{w}.{kind}.length_m: must be > 0")
        if kind == "arc" and vals["radius_m"] <= 0:
            raise RouteError(f"{w}.arc.radius_m: must be > 0")
        out.append((kind, vals))
    return out


@dataclass
class Projection:
    s: np.ndarray  # distance along the route, m
    lateral: np.ndarray  # signed lateral offset, positive left, m
    heading: np.ndarray  # route heading at the projection, rad
    curvature: np.ndarray  # route curvature at the projection, 1/m (positive left)
    index: np.ndarray  # polyline segment index (use as the next hint)


class Route:
    """A dense polyline built from segments, with batched projection."""

    def __init__(self, segments: Sequence[Any], start=(0.0, 0.0), heading: float = 0.0, ds: float = 0.25,
                 tail_m: float = 300.0, name: str = "", lead_m: float = 0.0):
        """``lead_m`` prepends a straight of that length behind the start (negative distances), so that
        the units of a vehicle starting at the route's start project onto the route too."""
        self.segments = parse_segments(segments)
        self.name = name
        self.ds = ds
        self.lead_m = float(lead_m)
        n_lead = int(math.ceil(lead_m / ds)) if lead_m > 0 else 0
        if all(kind in ("straight", "arc") for kind, _ in self.segments) and not _NUMPY_ROUTES:
            self._build_compiled(start, heading, ds, tail_m, n_lead)
            return
        back = _lead_offsets(n_lead, float(ds))
        xs = [start[0] + back * math.cos(heading)]
        ys = [start[1] + back * math.sin(heading)]
        hs, ks = [np.full(back.size, float(heading))], [np.zeros(back.size)]
        x0, y0, h0 = float(start[0]), float(start[1]), float(heading)
        self.segment_start_s = []
        s_acc = 0.0
        for kind, spec in self.segments + [("straight", {"length_m": tail_m})]:
            lx, ly, lh, lk = _seg_points(kind, spec, ds)
            c, s = math.cos(h0), math.sin(h0)
            gx = x0 + c * lx - s * ly
            gy = y0 + s * lx + c * ly
            xs.append(gx[1:]); ys.append(gy[1:]); hs.append(h0 + lh[1:]); ks.append(lk[1:])
            x0, y0, h0 = float(gx[-1]), float(gy[-1]), float(h0 + lh[-1])
            self.segment_start_s.append(s_acc)
            s_acc += float(np.hypot(np.diff(gx), np.diff(gy)).sum())
        self.xy = np.stack([np.concatenate(xs), np.concatenate(ys)], axis=1)
        self.heading = np.concatenate(hs)
        self.curvature = np.concatenate(ks)
        d = np.hypot(*np.diff(self.xy, axis=0).T)
        self.s = np.concatenate([[0.0], np.cumsum(d)]) - n_lead * ds
        self.length = float(self.s[-1] - tail_m)  # from the start, without the tail
        self.end_xy = np.array([x0, y0])

    def _build_compiled(self, start, heading, ds, tail_m, n_lead) -> None:
        """``__init__``'s polyline for straights and arcs, sampled by ``_polyline_kernel`` with the same
        operations as the numpy construction (np.linspace, the segment transforms, np.hypot, np.cumsum): the
        same samples, bit for bit (``tests/test_compiled.py`` compares the two)."""
        segs = self.segments + [("straight", {"length_m": tail_m})]
        kinds = np.empty(len(segs), np.int64)
        a1, a2, ns = np.empty(len(segs)), np.empty(len(segs)), np.empty(len(segs), np.int64)
        for k, (kind, spec) in enumerate(segs):
            if kind == "straight":
                L = float(spec["length_m"])
                kinds[k], a1[k], a2[k], ns[k] = 0, L, 0.0, max(int(math.ceil(L / ds)), 1)
            else:
                R = float(spec["radius_m"])
                ang = math.radians(float(spec["angle_deg"]))
                kinds[k], a1[k], a2[k], ns[k] = 1, R, ang, max(int(math.ceil(abs(ang) * R / ds)), 1)
        n = n_lead + 1 + int(ns.sum())
        xy, hd, kappa, s, d = np.empty((n, 2)), np.empty(n), np.empty(n), np.empty(n), np.empty(n - 1)
        end = _polyline_kernel(kinds, a1, a2, ns, float(start[0]), float(start[1]), float(heading), float(ds), n_lead,
                               xy, hd, kappa, d, s)
        self.xy, self.heading, self.curvature, self.s = xy, hd, kappa, s
        self.segment_start_s = []
        s_acc, b = 0.0, n_lead  # segment k's samples: its start point b and the ns[k] after it
        for m in ns:
            self.segment_start_s.append(s_acc)
            s_acc += float(d[b:b + m].sum())  # (numpy's sum of the segment's chord lengths, as __init__ takes it)
            b += int(m)
        self.length = float(s[-1] - tail_m)
        self.end_xy = np.array([end[0], end[1]])

    # -- queries ------------------------------------------------------------------------
    def project(self, pts: np.ndarray, hint: np.ndarray | None = None, window: int = 200) -> Projection:
        """Project points (N, 2) onto the route. With ``hint`` (segment indices from a previous call)
        only a window around it is searched, which keeps progress through loops (a 450-degree
        roundabout passes the same place twice) and costs O(window) per point."""
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        N = pts.shape[0]
        K = self.xy.shape[0] - 1
        if hint is None:
            cand = np.broadcast_to(np.arange(K), (N, K))
        else:
            hint = np.clip(np.asarray(hint, dtype=np.int64).reshape(N), 0, K - 1)
            offs = np.arange(-window // 4, window)
            cand = np.clip(hint[:, None] + offs[None, :], 0, K - 1)
        a = self.xy[cand]  # (N, W, 2)
        b = self.xy[cand + 1]
        ab = b - a
        L2 = np.maximum((ab ** 2).sum(-1), 1e-12)
        t = np.clip(((pts[:, None, :] - a) * ab).sum(-1) / L2, 0.0, 1.0)
        proj = a + t[..., None] * ab
        dist2 = ((pts[:, None, :] - proj) ** 2).sum(-1)
        j = np.argmin(dist2, axis=1)
        rows = np.arange(N)
        seg = cand[rows, j]
        tt = t[rows, j]
        abj = ab[rows, j]
        rel = pts - proj[rows, j]
        cross = abj[:, 0] * rel[:, 1] - abj[:, 1] * rel[:, 0]
        lat = np.sign(cross) * np.sqrt(dist2[rows, j])
        s = self.s[seg] + tt * (self.s[seg + 1] - self.s[seg])
        hd = self.heading[seg] + tt * (self.heading[seg + 1] - self.heading[seg])
        k = self.curvature[seg + 1]
        return Projection(s, lat, hd, k, seg)

    def at(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position (.., 2), heading and curvature at distance ``s`` along the route."""
        if isinstance(s, float):  # one distance (an episode's start): np.interp's arithmetic, compiled
            x, y, h, k = _at_scalar(self.s, self.xy, self.heading, self.curvature, s)
            return np.array([x, y]), np.float64(h), np.float64(k)
        s = np.clip(np.asarray(s, dtype=float), self.s[0], self.s[-1])
        x = np.interp(s, self.s, self.xy[:, 0])
        y = np.interp(s, self.s, self.xy[:, 1])
        return np.stack([x, y], axis=-1), np.interp(s, self.s, self.heading), np.interp(s, self.s, self.curvature)


_NUMPY_ROUTES = False  # True: every Route sampled by the numpy construction (the reference, for tests)


@njit(cache=True, error_model="numpy")
def interp_scalar(x, xp, fp):
    """``np.interp(x, xp, fp)`` for one x and increasing xp, with numpy's arithmetic (the segment's slope times
    the distance from its start, plus its start value; its end values at and beyond the ends)."""
    n = xp.shape[0]
    if x != x:
        return x
    if x >= xp[n - 1]:
        return fp[n - 1]
    if x < xp[0]:
        return fp[0]
    lo, hi = 0, n - 1  # xp[lo] <= x < xp[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    j = lo
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (x - xp[j]) + fp[j]
    if r != r:
        r = slope * (x - xp[j + 1]) + fp[j + 1]
        if r != r and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


@njit(cache=True, error_model="numpy")
def _at_scalar(s, xy, hd, kappa, q):
    """``Route.at`` of one distance: clipped to the route, then ``np.interp`` of x, y, heading and curvature."""
    q = min(max(q, s[0]), s[s.shape[0] - 1]) if q == q else q
    return (interp_scalar(q, s, np.ascontiguousarray(xy[:, 0])), interp_scalar(q, s, np.ascontiguousarray(xy[:, 1])),
            interp_scalar(q, s, hd), interp_scalar(q, s, kappa))


@njit(cache=True, inline="always")
def _linspace_at(a, b, num, j):
    """Entry j of ``np.linspace(a, b, num)`` (num >= 2), computed as numpy computes it."""
    div = num - 1
    if j == div:
        return b
    delta = b - a
    step = delta / div
    if step == 0:
        return (j / div) * delta + a
    return j * step + a


@njit(cache=True, error_model="numpy")
def _polyline_kernel(kinds, a1, a2, ns, x_start, y_start, heading, ds, n_lead, xy, hd, kappa, d, s):
    """Route samples of straights (kind 0, length a1) and arcs (kind 1, radius a1, angle a2 rad), ``ns[k]`` samples
    after each segment's start, behind a lead-in of ``n_lead`` samples: positions, headings, curvatures, chord
    lengths ``d`` and distances ``s``, as ``Route.__init__`` computes them. Returns the end point (x, y)."""
    c = math.cos(heading)
    sn = math.sin(heading)
    for j in range(n_lead + 1):  # the lead-in: _lead_offsets
        back = 0.0 if n_lead == 0 else _linspace_at(-n_lead * ds, 0.0, n_lead + 1, j)
        xy[j, 0] = x_start + back * c
        xy[j, 1] = y_start + back * sn
        hd[j] = heading
        kappa[j] = 0.0
    x0, y0, h0 = x_start, y_start, heading
    p = n_lead + 1
    for k in range(kinds.shape[0]):
        n = ns[k]
        c = math.cos(h0)
        sn = math.sin(h0)
        if kinds[k] == 0:
            L = a1[k]
            gx = gy = lh = 0.0
            for j in range(1, n + 1):
                lx = _linspace_at(0.0, L, n + 1, j)
                gx = x0 + c * lx - sn * 0.0
                gy = y0 + sn * lx + c * 0.0
                lh = 0.0
                xy[p, 0] = gx
                xy[p, 1] = gy
                hd[p] = h0 + lh
                kappa[p] = 0.0
                p += 1
        else:
            R = a1[k]
            ang = a2[k]
            sg = 1.0 if ang >= 0 else -1.0
            gx = gy = lh = 0.0
            for j in range(1, n + 1):
                th = _linspace_at(0.0, ang, n + 1, j)
                lx = R * math.sin(abs(th))
                ly = sg * R * (1.0 - math.cos(th))
                gx = x0 + c * lx - sn * ly
                gy = y0 + sn * lx + c * ly
                lh = th
                xy[p, 0] = gx
                xy[p, 1] = gy
                hd[p] = h0 + lh
                kappa[p] = sg / R
                p += 1
        x0, y0, h0 = gx, gy, h0 + lh
    acc = 0.0
    s[0] = 0.0 - n_lead * ds
    for j in range(xy.shape[0] - 1):
        d[j] = math.hypot(xy[j + 1, 0] - xy[j, 0], xy[j + 1, 1] - xy[j, 1])
        acc += d[j]
        s[j + 1] = acc - n_lead * ds
    return x0, y0


@njit(cache=True, error_model="numpy")
def _pad_row(xy, s, hd, kappa, i, k, ds, c, sn):
    """Row i of a RouteBatch beyond its route's k samples: the tail straight continued, sample j (k, k + 1, ...)
    ``(j - k + 1) * ds`` beyond the last (what ``np.arange(1, K - k + 1) * ds`` gives)."""
    x, y, s0, h = xy[i, k - 1, 0], xy[i, k - 1, 1], s[i, k - 1], hd[i, k - 1]
    for j in range(k, s.shape[1]):
        e = (j - k + 1) * ds
        xy[i, j, 0] = x + e * c
        xy[i, j, 1] = y + e * sn
        s[i, j] = s0 + e
        hd[i, j] = h
        kappa[i, j] = 0.0


def _max_chord(route: Route) -> float:
    """The longest chord of the route's polyline, from its distances (each chord is the difference of two; the
    caller's margin covers their rounding), cached on the route (routes are not modified once built)."""
    m = route.__dict__.get("_max_chord")
    if m is None or m[0] is not route.s:
        m = route._max_chord = (route.s, float(np.diff(route.s).max()) if route.s.size > 1 else 0.0)
    return m[1]


def route_from_spec(spec: Any, name: str = "") -> Route:
    """A Route from a YAML value: a list of segments, or a mapping {segments: [...], start_xy_m: [x, y],
    heading_deg: h}."""
    if isinstance(spec, Mapping):
        extra = set(spec) - {"segments", "start_xy_m", "heading_deg"}
        if extra:
            raise RouteError(f"route: unknown keys {sorted(extra)}")
        start = spec.get("start_xy_m", (0.0, 0.0))
        return Route(spec["segments"], start=start, heading=math.radians(spec.get("heading_deg", 0.0)), name=name)
    return Route(spec, name=name)


@njit(cache=True, error_model="numpy")
def closest_on_polyline(xy, n, lo, hi, px, py):
    """Closest point to (px, py) on segments lo .. hi-1 of polyline ``xy[n]``: (segment, fraction along
    it, squared distance, signed side: +1 left of the direction of travel, -1 right, 0 on it)."""
    best = 1e300
    bj = lo
    bt = 0.0
    for j in range(lo, hi):
        ax = xy[n, j, 0]
        ay = xy[n, j, 1]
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
    dx = xy[n, bj + 1, 0] - xy[n, bj, 0]
    dy = xy[n, bj + 1, 1] - xy[n, bj, 1]
    cr = dx * (py - (xy[n, bj, 1] + bt * dy)) - dy * (px - (xy[n, bj, 0] + bt * dx))
    return bj, bt, best, (1.0 if cr > 0 else (-1.0 if cr < 0 else 0.0))


@njit(cache=True, error_model="numpy")
def _project_kernel(xy, s, hd, kappa, pts, hint, back, ahead, full):
    """Closest point of each environment's polyline to its query point (windowed around hint unless
    ``full``). Returns s, signed lateral offset (left +), heading, curvature, segment index."""
    N, K = s.shape
    s_out = np.empty(N)
    lat = np.empty(N)
    h_out = np.empty(N)
    k_out = np.empty(N)
    idx = np.empty(N, np.int64)
    for n in range(N):
        lo = 0 if full else max(hint[n] - back, 0)
        hi = K - 1 if full else min(hint[n] + ahead, K - 1)
        bj, bt, d2, sg = closest_on_polyline(xy, n, lo, hi, pts[n, 0], pts[n, 1])
        lat[n] = sg * math.sqrt(d2)
        s_out[n] = s[n, bj] + bt * (s[n, bj + 1] - s[n, bj])
        h_out[n] = hd[n, bj] + bt * (hd[n, bj + 1] - hd[n, bj])
        k_out[n] = kappa[n, bj + 1]
        idx[n] = bj
    return s_out, lat, h_out, k_out, idx


@njit(cache=True, error_model="numpy")
def _closest_rows_kernel(xy, rows, pts):
    """Whole-route search: closest segment (R, M) of environment rows[k]'s polyline to each of the
    points pts[k] (R, M, 2); ``_project_kernel(..., full=True)``'s index without copying the rows."""
    R, M = pts.shape[0], pts.shape[1]
    K = xy.shape[1]
    idx = np.empty((R, M), np.int64)
    for k in range(R):
        for m in range(M):
            idx[k, m] = closest_on_polyline(xy, rows[k], 0, K - 1, pts[k, m, 0], pts[k, m, 1])[0]
    return idx


PREFETCH_AHEAD = 8  # environments: the lateral kernel touches this far ahead's route samples


@njit(cache=True, error_model="numpy")
def _lateral_many_kernel(xy, pts, hint, back, ahead):
    """Signed lateral offset (left +) and segment index of M points per environment, pts (N, M, 2),
    searched in the window hint-back .. hint+ahead (N, M) as ``_project_kernel`` does: one pass over
    the environments, reading only the route's points (each environment's nearby samples once).

    Each environment's route is far in memory from the next one's and usually out of cache after a
    dynamics step, so the loop first reads one value per cache line of the windows of environment
    n + PREFETCH_AHEAD (a software prefetch; their sum is returned, unused, so that the reads are not
    optimised away): about a third faster at N = 1024."""
    N, K = xy.shape[0], xy.shape[1]
    M = pts.shape[1]
    lat = np.empty((N, M))
    idx = np.empty((N, M), np.int64)
    touched = 0.0
    for n in range(N):
        q = n + PREFETCH_AHEAD
        if q < N:
            lo = min(max(min(hint[q, 0], hint[q, M - 1]) - back, 0), K - 1)
            hi = min(max(max(hint[q, 0], hint[q, M - 1]) + ahead, 0), K - 1)
            for j in range(lo, hi + 1, 4):  # 4 points of 16 bytes per 64-byte line
                touched += xy[q, j, 0]
        for m in range(M):
            lo = max(hint[n, m] - back, 0)
            hi = min(hint[n, m] + ahead, K - 1)
            bj, bt, d2, sg = closest_on_polyline(xy, n, lo, hi, pts[n, m, 0], pts[n, m, 1])
            lat[n, m] = sg * math.sqrt(d2)
            idx[n, m] = bj
    return lat, idx, touched


@njit(cache=True, error_model="numpy")
def _curvature_kernel(s, kappa, q):
    N, M = q.shape
    out = np.empty((N, M))
    for n in range(N):
        for m in range(M):
            j = np.searchsorted(s[n], q[n, m])
            j = min(max(j, 1), s.shape[1] - 1)
            out[n, m] = kappa[n, j]
    return out


@njit(cache=True, error_model="numpy")
def _search_from(sn, x, j):
    """``np.searchsorted(sn, x)`` for the sorted row ``sn``, found by galloping out from index ``j``
    (a few nearby probes instead of a binary search over the whole row)."""
    K = sn.shape[0]
    j = min(max(j, 0), K - 1)
    step = 1
    if sn[j] < x:  # the answer is after j: bracket it in [lo, hi)
        lo, p = j + 1, j + 1
        while p < K and sn[p] < x:
            lo = p + 1
            p = j + 2 * step
            step *= 2
        hi = min(p + 1, K)
    else:  # the answer is at or before j
        hi, p = j + 1, j - 1
        while p >= 0 and sn[p] >= x:
            hi = p + 1
            p = j - 2 * step
            step *= 2
        lo = max(p + 1, 0)
    return lo + np.searchsorted(sn[lo:hi], x)


@njit(cache=True, error_model="numpy")
def _curvature_from_kernel(s, kappa, q, start):
    N, M = q.shape
    out = np.empty((N, M))
    for n in range(N):
        j = start[n]
        for m in range(M):
            j = _search_from(s[n], q[n, m], j)
            out[n, m] = kappa[n, min(max(j, 1), s.shape[1] - 1)]
    return out


class RouteBatch:
    """One route per environment, stored as equally long polylines (N, K) so that projection, look-up
    and replacement are vectorised. Build from Route objects; ``set(i, route)`` swaps one row."""

    def __init__(self, routes: Sequence[Route], capacity: int | None = None):
        K = max(r.xy.shape[0] for r in routes)
        self.K = int(capacity or K)
        N = len(routes)
        self.xy = np.zeros((N, self.K, 2))
        self.s = np.zeros((N, self.K))
        self.heading = np.zeros((N, self.K))
        self.curvature = np.zeros((N, self.K))
        self.length = np.zeros(N)
        # an upper bound on every chord of each row (the route's and the padding's): a point farther than this plus
        # the best distance so far from a chord's start cannot be closer to that chord (the compiled searches skip it)
        self.max_chord = np.zeros(N)
        self.routes = [None] * N
        for i, r in enumerate(routes):
            self.set(i, r)

    @property
    def n(self) -> int:
        return self.xy.shape[0]

    def set(self, i: int, route: Route) -> None:
        k = route.xy.shape[0]
        if k > self.K:
            raise RouteError(f"route {route.name!r} has {k} samples, more than this batch's capacity {self.K}")
        self.xy[i, :k] = route.xy
        self.s[i, :k] = route.s
        self.heading[i, :k] = route.heading
        self.curvature[i, :k] = route.curvature
        if k < self.K:  # pad by continuing the tail straight, keeping samples distinct
            h = route.heading[-1]
            _pad_row(self.xy, self.s, self.heading, self.curvature, i, k, float(route.ds), math.cos(h), math.sin(h))
        self.length[i] = route.length
        self.max_chord[i] = max(_max_chord(route), float(route.ds)) * (1.0 + 1e-9) + 1e-9
        self.routes[i] = route

    def project(self, pts: np.ndarray, hint: np.ndarray | None = None, back: int = 8, ahead: int = 40,
                rows: np.ndarray | None = None) -> Projection:
        """Project one point per environment (N, 2). With ``hint`` only segments hint-back .. hint+ahead
        are searched (the point moved little since the hint); without it the whole route. ``rows``
        restricts the query to those environments (``pts`` and ``hint`` then have one row per entry)."""
        pts = np.ascontiguousarray(pts, dtype=float)
        h = np.zeros(pts.shape[0], np.int64) if hint is None else np.ascontiguousarray(hint, dtype=np.int64)
        arrs = (self.xy, self.s, self.heading, self.curvature) if rows is None else \
            (self.xy[rows], self.s[rows], self.heading[rows], self.curvature[rows])
        s, lat, hd, k, idx = _project_kernel(*arrs, pts, h, int(back), int(ahead), hint is None)
        return Projection(s, lat, hd, k, idx)

    def project_tracked(self, pts: np.ndarray, hint: np.ndarray | None, reset: np.ndarray | None,
                        back: int = 6, ahead: int = 14) -> Projection:
        """Windowed projection around ``hint``; environments in ``reset`` (or all, without a hint) are
        searched over the whole route first."""
        N = pts.shape[0]
        if hint is None:
            hint = self.project(pts).index
        elif reset is not None and np.any(reset):
            r = np.nonzero(reset)[0]
            hint = hint.copy()
            hint[r] = self.closest_rows(r, pts[r][:, None])[:, 0]
        return self.project(pts, hint, back=back, ahead=ahead)

    def closest_rows(self, rows: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """Closest segment index (R, M) on the whole route of environment ``rows[k]`` to each point
        ``pts[k, m]`` (R, M, 2): the index ``project(pts[:, m], rows=rows)`` gives, without copying rows."""
        return _closest_rows_kernel(self.xy, np.ascontiguousarray(rows, dtype=np.int64),
                                    np.ascontiguousarray(pts, dtype=float))

    def lateral_many(self, pts: np.ndarray, hint: np.ndarray | None, reset: np.ndarray | None,
                     back: int = 6, ahead: int = 14) -> tuple[np.ndarray, np.ndarray]:
        """Lateral offsets and segment indices (N, M) of M points per environment, ``pts`` (N, M, 2),
        tracked like ``project_tracked`` (``hint`` (N, M) or None; whole-route search first for the
        environments in ``reset``): point m gives exactly ``project_tracked(pts[:, m], hint[:, m],
        reset)``'s lateral and index, in one pass."""
        pts = np.ascontiguousarray(pts, dtype=float)
        N, M = pts.shape[:2]
        if hint is None:
            hint = self.closest_rows(np.arange(N), pts)
        elif reset is not None and np.any(reset):
            r = np.nonzero(reset)[0]
            hint = hint.copy()
            hint[r] = self.closest_rows(r, pts[r])
        lat, idx, _ = _lateral_many_kernel(self.xy, pts, np.ascontiguousarray(hint, dtype=np.int64), int(back),
                                           int(ahead))
        return lat, idx

    def curvature_at(self, s: np.ndarray, start: np.ndarray | None = None) -> np.ndarray:
        """Curvature at distances ``s`` (N, M) along each environment's route. ``start`` (N,), a sample
        index near ``s`` (e.g. a projection's segment index), only speeds up the search."""
        q = np.ascontiguousarray(s, dtype=float)
        if start is None:
            return _curvature_kernel(self.s, self.curvature, q)
        return _curvature_from_kernel(self.s, self.curvature, q, np.ascontiguousarray(start, dtype=np.int64))

    def at(self, s: np.ndarray):
        """Position (N, 2) and heading (N,) at distance ``s`` (N,) along each route."""
        s = np.asarray(s, float)
        big = self.s[:, -1].max() - self.s[:, 0].min() + 1.0
        return _at_kernel(self.s, self.xy, self.heading, np.ascontiguousarray(s), float(big))


@njit(cache=True, error_model="numpy")
def _at_kernel(s, xy, hd, q_s, big):
    """``RouteBatch.at``: linear interpolation in the routes laid end to end, row n shifted by n * big
    (the arithmetic of a searchsorted over that flattened, shifted array, without building it: row n's
    first sample interpolates from row n - 1's last, weight 1)."""
    N, K = s.shape
    xy_out = np.empty((N, 2))
    hd_out = np.empty(N)
    for n in range(N):
        off = big * float(n)
        q = min(max(q_s[n], s[n, 0]), s[n, K - 1]) + off
        lo, hi = 0, K - 1  # first sample of row n at or beyond q (the last one always is)
        while lo < hi:
            mid = (lo + hi) // 2
            if s[n, mid] + off < q:
                lo = mid + 1
            else:
                hi = mid
        g = min(max(n * K + lo, 1), N * K - 1)
        n0, j0 = divmod(g - 1, K)
        n1, j1 = divmod(g, K)
        s0 = s[n0, j0] + big * float(n0)
        s1 = s[n1, j1] + big * float(n1)
        w = min(max((q - s0) / max(s1 - s0, 1e-12), 0.0), 1.0)
        for k in range(2):
            xy_out[n, k] = xy[n0, j0, k] + w * (xy[n1, j1, k] - xy[n0, j0, k])
        hd_out[n] = hd[n0, j0] + w * (hd[n1, j1] - hd[n0, j0])
    return xy_out, hd_out
