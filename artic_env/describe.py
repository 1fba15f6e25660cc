"""``artic describe VEHICLE``: what a vehicle file amounts to before anything is simulated.

Total mass; static load per axle and per wheel (the model's own static load distribution,
:func:`artic_env.dynamics.static_loads`: each unit's weight over its axle groups and its load-carrying
front coupling); wheelbases; coupling positions, kinds, static vertical loads and articulation limits;
a static rollover threshold estimate per unit; and a top-down drawing.

Static rollover threshold (SRT) estimate, per unit on its own axles (rigid tyres, the unit's whole mass
at its CG height h, roll about its roll centre h_rc, roll coupling through a fifth wheel ignored):
the body rolls phi = m_s g h' a / (K - m_s g h') per unit lateral acceleration a (in g), with
h' = h - h_rc and K the unit's suspension roll stiffness, so the wheels lift at
a = (T / 2) / (h + (m_s / m) h' phi / a), T being the load-weighted mean track. A unit with
K <= m_s g h' is unstable in roll on its own suspension (SRT reported as 0).
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .dynamics.contact import articulation_limits
from .vehicles import Vehicle, axle_groups

G = 9.81


def _group_centres(unit) -> list[float]:
    return [float(np.mean([unit.axles[k].x_m for k in grp])) for grp in axle_groups(unit)]


def unit_positions(v: Vehicle) -> list[float]:
    """x of each unit's CG in the combination frame (lead unit's CG at 0, forward positive), straight line."""
    xs = [0.0]
    for j, c in enumerate(v.couplings):
        xs.append(xs[j] + c.front_x_m - c.rear_x_m)
    return xs


def describe_vehicle(v: Vehicle) -> dict:
    """A JSON-ready description (see the module docstring); loads in kg, lengths in m."""
    from . import dynamics as dyn
    from .dynamics.params import build_params

    params = build_params(v, 1)
    fz = dyn.static_loads(params)[0]  # (A, 2) N
    X = unit_positions(v)
    front = X[0] + v.units[0].front_x_m
    axles, per_unit_axle_load = [], [0.0] * v.n_units
    for g, (i, k, a) in enumerate(v.axle_list):
        load = float(fz[g].sum()) / G
        per_unit_axle_load[i] += load
        axles.append({"unit": i, "unit_name": v.units[i].name, "axle": k, "x_m": a.x_m,
                      "from_front_m": round(front - (X[i] + a.x_m), 4), "load_kg": load,
                      "wheel_loads_kg": [float(fz[g, 0]) / G / a.tyres_per_side, float(fz[g, 1]) / G / a.tyres_per_side],
                      "tyres_per_side": a.tyres_per_side, "steerable": a.steerable, "driven": a.driven,
                      "braked": a.brake_torque_max_Nm > 0})
    # vertical load through coupling j: the weight of units j+1.. minus what their axles carry
    coup = []
    limits = articulation_limits(v)  # the vehicle file's articulation_limit_deg, else where the outlines meet
    for j, c in enumerate(v.couplings):
        behind = sum(u.mass_kg for u in v.units[j + 1:]) - sum(per_unit_axle_load[j + 1:])
        lim = math.degrees(limits[j])
        coup.append({"kind": c.kind, "leading": v.units[j].name, "trailing": v.units[j + 1].name,
                     "front_x_m": c.front_x_m, "rear_x_m": c.rear_x_m, "height_m": c.height_m,
                     "from_front_m": round(front - (X[j] + c.front_x_m), 4), "static_load_kg": max(behind, 0.0),
                     "articulation_limit_deg": lim})
    units = []
    for i, u in enumerate(v.units):
        centres = _group_centres(u)
        fc = v.couplings[i - 1] if i > 0 else None
        if fc is not None and fc.carries_load:
            wb, wb_from = fc.rear_x_m - centres[-1], f"{fc.kind} to the rear axle group"
        elif len(centres) >= 2:
            wb, wb_from = centres[0] - centres[-1], "front to rear axle group"
        else:
            wb, wb_from = None, "one axle group"
        a0 = sum(len(x.axles) for x in v.units[:i])
        loads = np.array([axles[a0 + k]["load_kg"] for k in range(len(u.axles))])
        tracks = np.array([a.track_m for a in u.axles])
        T = float((loads * tracks).sum() / loads.sum()) if loads.sum() > 0 else float(tracks.mean())
        hp = u.cg_height_m - u.roll_centre_height_m
        K = u.roll_stiffness_Nm_per_rad
        ms = u.sprung_mass_kg
        if K > ms * G * hp:
            phi_per_g = ms * G * hp / (K - ms * G * hp)
            srt = (T / 2) / (u.cg_height_m + (ms / u.mass_kg) * hp * phi_per_g)
        else:
            srt = 0.0
        units.append({"name": u.name, "kind": u.kind, "mass_kg": u.mass_kg, "cg_height_m": u.cg_height_m,
                      "length_m": u.front_x_m - u.rear_x_m, "cg_from_front_m": round(front - X[i], 4),
                      "axle_loads_kg": float(loads.sum()),
                      "wheelbase_m": wb, "wheelbase_from": wb_from,
                      "drawbar_m": (fc.rear_x_m - centres[0]) if fc is not None and not fc.carries_load else None,
                      "static_rollover_threshold_g": srt})
    total = v.total_mass_kg
    return {"vehicle": v.name, "path": v.path, "total_mass_kg": total,
            "static_axle_loads_kg": [a["load_kg"] for a in axles],
            "length_m": front - (X[-1] + v.units[-1].rear_x_m), "units": units, "axles": axles, "couplings": coup}


def _f(x, fmt="{:.2f}") -> str:
    return "-" if x is None else fmt.format(x)


def format_description(d: dict, unladen: bool = False) -> str:
    lines = [f"{d['vehicle']} ({d['path']}){' unladen' if unladen else ''}: {d['total_mass_kg'] / 1000:.2f} t, "
             f"{len(d['units'])} units, {len(d['axles'])} axles, {d['length_m']:.2f} m long"]
    lines.append("units:")
    lines.append(f"  {'unit':18s} {'kind':12s} {'mass t':>7s} {'CG h m':>7s} {'wheelbase m':>12s} "
                 f"{'drawbar m':>10s} {'SRT g':>6s}")
    for u in d["units"]:
        lines.append(f"  {u['name'][:18]:18s} {u['kind']:12s} {u['mass_kg'] / 1000:7.2f} {u['cg_height_m']:7.2f} "
                     f"{_f(u['wheelbase_m']):>12s} {_f(u['drawbar_m']):>10s} {u['static_rollover_threshold_g']:6.2f}")
    lines.append("axles (static loads):")
    lines.append(f"  {'unit':18s} {'axle':>4s} {'from front m':>12s} {'load kg':>8s} {'per wheel kg':>13s} "
                 f"{'tyres':>5s}  features")
    for a in d["axles"]:
        feat = ",".join(n for n in ("steerable", "driven", "braked") if a[n]) or "-"
        wl = "/".join(f"{w:.0f}" for w in a["wheel_loads_kg"])
        lines.append(f"  {a['unit_name'][:18]:18s} {a['axle']:4d} {a['from_front_m']:12.2f} {a['load_kg']:8.0f} "
                     f"{wl:>13s} {'dual' if a['tyres_per_side'] == 2 else 'single':>5s}  {feat}")
    lines.append(f"  sum of axle loads {sum(d['static_axle_loads_kg']):.0f} kg (per wheel: left/right, one tyre)")
    if d["couplings"]:
        lines.append("couplings:")
        lines.append(f"  {'kind':12s} {'between':36s} {'from front m':>12s} {'static load kg':>14s} "
                     f"{'art. limit deg':>14s}")
        for c in d["couplings"]:
            lines.append(f"  {c['kind']:12s} {(c['leading'] + ' - ' + c['trailing'])[:36]:36s} "
                         f"{c['from_front_m']:12.2f} {c['static_load_kg']:14.0f} "
                         f"{_f(c['articulation_limit_deg'], '{:.1f}'):>14s}")
    lines.append("SRT: quasi-static estimate per unit on its own axles (rigid tyres, roll coupling ignored); "
                 "see artic_env/describe.py")
    return "\n".join(lines)


def plot_vehicle(v: Vehicle, d: dict, path: str | os.PathLike) -> None:
    """Top-down drawing at zero articulation: bodies, axles and wheels with their static loads, couplings, CGs."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    X = unit_positions(v)
    fig = Figure(figsize=(max(8.0, d["length_m"] * 0.55), 3.2))
    ax = fig.subplots()
    for i, u in enumerate(v.units):
        col = f"C{i}"
        ax.add_patch(Rectangle((X[i] + u.rear_x_m, -u.width_m / 2), u.front_x_m - u.rear_x_m, u.width_m,
                               facecolor=col, alpha=0.18, edgecolor=col, lw=1.5, zorder=1 + i))
        ax.plot([X[i]], [0.0], marker="o", mfc="white", mec=col, ms=8, zorder=20)
        ax.text(X[i] + (u.front_x_m + u.rear_x_m) / 2, u.width_m / 2 + 0.25 + 0.45 * (i % 2),
                f"{u.name} ({u.kind}) {u.mass_kg / 1000:.1f} t", ha="center", fontsize=8, color=col, zorder=30)
    for g, (i, k, a) in enumerate(v.axle_list):
        x = X[i] + a.x_m
        ax.plot([x, x], [-a.track_m / 2, a.track_m / 2], color="0.3", lw=1, zorder=10)
        for side in (-1, 1):
            for t in range(a.tyres_per_side):
                y = side * (a.track_m / 2 + (t - (a.tyres_per_side - 1) / 2) * 0.32)
                ax.add_patch(Rectangle((x - 0.5, y - 0.13), 1.0, 0.26, facecolor="k" if not a.steerable else "0.35",
                                       zorder=11))
        ax.text(x, -max(u.width_m for u in v.units) / 2 - 0.6 - 0.45 * (g % 2),
                f"{d['axles'][g]['load_kg'] / 1000:.1f} t", ha="center", fontsize=7)
    marks = {"fifth-wheel": "^", "ball": "o", "drawbar": "s"}
    for j, c in enumerate(v.couplings):
        xh, xe = X[j] + c.front_x_m, X[j + 1] + c.rear_x_m  # equal at zero articulation
        ax.plot([xh], [0.0], marker=marks[c.kind], color="crimson", ms=9, zorder=21, label=c.kind)
        if not c.carries_load or c.kind == "ball":
            u = v.units[j + 1]
            ax.plot([xe, X[j + 1] + u.front_x_m], [0.0, 0.0], color="crimson", lw=2, zorder=9)
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h))
    if uniq:
        ax.legend(uniq.values(), uniq.keys(), fontsize=7, loc="lower left")
    W = max(u.width_m for u in v.units)
    ax.set_aspect("equal")
    ax.set_xlim(X[-1] + v.units[-1].rear_x_m - 1.0, X[0] + v.units[0].front_x_m + 1.0)
    ax.set_ylim(-W / 2 - 1.6, W / 2 + 1.4)
    ax.set_xlabel("x [m] (lead unit's CG at 0; CGs: circles)")
    ax.set_yticks([])
    ax.set_title(f"{d['vehicle']}: {d['total_mass_kg'] / 1000:.2f} t, {len(d['axles'])} axles; static axle loads")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
