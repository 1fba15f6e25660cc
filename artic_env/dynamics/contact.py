r"""Contact between the units of a combination: where the bodies meet, and how stiff the contact is.

Articulation limit of a coupling
--------------------------------
Unless the vehicle file gives ``articulation_limit_deg`` on the coupling, the limit is the smallest
|articulation| at which the two units' plan-view outlines meet, found by turning the trailing unit's
outline about the hitch (the bodies are symmetric about their axes, so the limit is the same either
way). The outlines come from each unit's body extent (``front_x_m``, ``rear_x_m``) and width, in a
frame centred on the hitch (x forward along the unit):

- The leading unit's rear end lies at ``a = rear_x_m - front_x_m(coupling)`` (negative: behind the
  hitch), the trailing unit's full-width front at ``b = front_x_m - rear_x_m(coupling)``. A dolly's
  ``front_x_m`` includes its drawbar: its full-width part is its wheel set, which starts at its front
  axle plus that axle's tyre radius.
- **Apart** (``a > b``: a ball or drawbar behind the leading body, a drawbar ahead of the trailing
  body): both bodies are their rectangles. A trailing unit whose body starts behind the hitch
  (``b < 0``) also has its drawbar, drawn as the A-frame from the hitch to its front corners, where the
  hitch is at or behind the leading body's rear end (``a >= 0``); a hitch under the leading body's
  rear overhang has the drawbar pass beneath it. The leading unit's tow bar is a line on its axis and
  is left out. The contact is the leading unit's rear corner on the A-frame, or a front corner of
  the trailing body on the leading body's side.
- **Layered** (``a <= b``: the outlines overlap at zero articulation, so the parts are at different
  heights: a semitrailer's front over the tractor's chassis, a dolly's drawbar under a trailer's rear
  overhang): the parts that can meet are the trailing body and the leading unit's full-height part
  (the cab, a box's rear wall), which the model takes to start at the swing radius
  ``r = hypot(b, w_trailing / 2)`` of the trailing front corners ahead of the hitch (the clearance a
  cab or wall is given so that the trailer swings freely): the rectangle from ``max(a, r)`` to the
  leading unit's front. The contact is then the trailing body's side on that part's corner. When no
  such part exists the coupling has no limit (180 degrees).

Contact moment
--------------
Beyond the limit both models apply a pair of equal and opposite yaw moments about the vertical to the
two units (a couple: no net force, so the hitch force is unchanged in sum), pushing the articulation
back: with penetration ``delta = |Gamma| - Gamma_lim`` and its rate,

    M = max(0, k delta + c delta'),   on the leading unit -sign(Gamma) M, on the trailing +sign(Gamma) M.

It never pulls (the ``max``), so the damping dissipates energy only while the bodies press together.
The defaults come from the contact mode itself: ``I_c`` is the inertia of the articulation under that
couple, for the two units pinned at the hitch at the limit angle and free otherwise (their masses, yaw
inertias and the hitch positions; :func:`contact_inertia`), and ``k = I_c (2 pi f)^2``,
``c = 2 zeta I_c 2 pi f`` with ``f = CONTACT_HZ`` and ``zeta = CONTACT_DAMPING_RATIO``: critically damped,
so the bodies meet without bouncing apart, and stiff enough that the largest moments the tyres of a
heavy trailer can put on the hitch (about 1 MN m) press it in by about a degree. 15 Hz is as stiff as
the explicit integration allows with margin at the default substep (0.05 s / 10): the kernels bound
``k <= I_c / h^2`` and ``c <= I_c / h`` at the substep h, which keeps it stable at any step (a coarser step
gets a softer contact). Units further along the chain add inertia, which only slows the mode.
"""
from __future__ import annotations

import math

import numpy as np

CONTACT_HZ = 15.0  # natural frequency of the contact mode, Hz
CONTACT_DAMPING_RATIO = 1.0  # its damping ratio (critical: no bounce)


def _rect(x0: float, x1: float, hw: float) -> np.ndarray:
    return np.array([[x0, -hw], [x1, -hw], [x1, hw], [x0, hw]], dtype=float)


def coupling_outlines(vehicle, j: int):
    """Convex pieces (lists of (n, 2) polygons) of the leading and trailing outlines of coupling j, each in
    its own unit's hitch-centred frame; None when the bodies cannot meet (see the module notes)."""
    lead, trail, c = vehicle.units[j], vehicle.units[j + 1], vehicle.couplings[j]
    a = lead.rear_x_m - c.front_x_m
    fl = lead.front_x_m - c.front_x_m
    front = trail.front_x_m
    if trail.kind == "dolly":  # its front_x_m includes the drawbar: the full-width part is the wheel set
        k = int(np.argmax([ax.x_m for ax in trail.axles]))
        front = min(front, trail.axles[k].x_m + vehicle.tyres[trail.axles[k].tyre].radius_m)
    b = front - c.rear_x_m
    rt = trail.rear_x_m - c.rear_x_m
    hl, ht = 0.5 * lead.width_m, 0.5 * trail.width_m
    trail_pieces = [_rect(rt, b, ht)]
    if a > b:  # apart
        lead_pieces = [_rect(a, fl, hl)]
        if b < 0.0 and a >= 0.0:  # the trailing unit's drawbar (A-frame) from the hitch to its front corners
            trail_pieces.append(np.array([[0.0, 0.0], [b, -ht], [b, ht]]))
    else:  # layered: the leading unit's full-height part starts at the trailing front's swing radius
        x0 = max(a, math.hypot(b, ht) + 1e-6)  # + 1 micron: the front corners only graze it, they do not meet
        if x0 >= fl:
            return None
        lead_pieces = [_rect(x0, fl, hl)]
    return lead_pieces, trail_pieces


def _separated(P: np.ndarray, Q: np.ndarray) -> bool:
    """Separating-axis test for two convex polygons (touching counts as separated)."""
    for poly in (P, Q):
        n = len(poly)
        for k in range(n):
            e = poly[(k + 1) % n] - poly[k]
            ax = np.array([-e[1], e[0]])
            p, q = P @ ax, Q @ ax
            if p.max() <= q.min() + 1e-12 or q.max() <= p.min() + 1e-12:
                return True
    return False


def _meet(lead_pieces, trail_pieces, gamma: float) -> bool:
    # the trailing unit's heading relative to the leading one is -gamma
    c, s = math.cos(gamma), math.sin(gamma)
    R = np.array([[c, s], [-s, c]])  # rotation by -gamma
    for T in trail_pieces:
        Tw = T @ R.T
        for L in lead_pieces:
            if not _separated(L, Tw):
                return True
    return False


def geometric_articulation_limit(vehicle, j: int) -> float:
    """Articulation (rad, in (0, pi]) at which the outlines of coupling j meet; pi if they never do."""
    o = coupling_outlines(vehicle, j)
    if o is None:
        return math.pi
    lead_pieces, trail_pieces = o
    if _meet(lead_pieces, trail_pieces, 1e-9):
        raise ValueError(f"{vehicle.path}: couplings[{j}]: the unit outlines overlap at zero articulation")
    grid = np.radians(np.arange(0.25, 180.0 + 1e-9, 0.25))
    lo = 0.0
    for g in grid:
        if _meet(lead_pieces, trail_pieces, g):
            hi = g
            break
        lo = g
    else:
        return math.pi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if _meet(lead_pieces, trail_pieces, mid):
            hi = mid
        else:
            lo = mid
    return hi


def articulation_limits(vehicle) -> list[float]:
    """Per coupling, the articulation limit in rad: ``articulation_limit_deg`` from the vehicle file where
    given, else :func:`geometric_articulation_limit`."""
    return [math.radians(c.articulation_limit_deg) if c.articulation_limit_deg is not None
            else geometric_articulation_limit(vehicle, j) for j, c in enumerate(vehicle.couplings)]


def contact_inertia(vehicle, j: int, gamma: float | None = None) -> float:
    """Inertia (kg m^2) of the articulation of coupling j under a pair of opposite yaw couples: the two units
    pinned at the hitch at articulation ``gamma`` (default: the limit), free otherwise, velocities zero."""
    if gamma is None:
        gamma = articulation_limits(vehicle)[j]
    lead, trail, c = vehicle.units[j], vehicle.units[j + 1], vehicle.couplings[j]
    m1, m2, i1, i2 = lead.mass_kg, trail.mass_kg, lead.yaw_inertia_kgm2, trail.yaw_inertia_kgm2
    d1 = (c.front_x_m, 0.0)  # hitch from each CG, in the leading unit's frame
    d2 = (c.rear_x_m * math.cos(gamma), -c.rear_x_m * math.sin(gamma))
    # unknowns: a1 (2), a2 (2), alpha1, alpha2, F (2, on the leading unit); Newton-Euler and the hitch
    # accelerating as one point
    A = np.zeros((8, 8))
    rhs = np.zeros(8)
    A[0, 0] = A[1, 1] = m1
    A[0, 6] = A[1, 7] = -1.0
    A[2, 2] = A[3, 3] = m2
    A[2, 6] = A[3, 7] = 1.0
    A[4, 4], A[4, 6], A[4, 7], rhs[4] = i1, d1[1], -d1[0], 1.0
    A[5, 5], A[5, 6], A[5, 7], rhs[5] = i2, -d2[1], d2[0], -1.0
    A[6, 0], A[6, 4], A[6, 2], A[6, 5] = 1.0, -d1[1], -1.0, d2[1]
    A[7, 1], A[7, 4], A[7, 3], A[7, 5] = 1.0, d1[0], -1.0, -d2[0]
    x = np.linalg.solve(A, rhs)
    return 1.0 / (x[4] - x[5])


def contact_stiffness_damping(vehicle, j: int, hz: float = CONTACT_HZ, zeta: float = CONTACT_DAMPING_RATIO,
                              inertia: float | None = None) -> tuple[float, float]:
    """Default contact stiffness (N m/rad) and damping (N m s/rad) of coupling j."""
    ic = contact_inertia(vehicle, j) if inertia is None else inertia
    w = 2.0 * math.pi * hz
    return ic * w * w, 2.0 * zeta * ic * w
