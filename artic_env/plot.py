"""Plots of a simulation: what the seeds' figures show (paths, articulation, tyre forces, roll).

Drawn on a stand-alone ``matplotlib.figure.Figure`` (no pyplot): importing or calling this never changes
the matplotlib backend, so inline figures in Jupyter keep working."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure


def _units(cols):
    return sorted({int(k[4:k.index("_")]) for k in cols if k.startswith("unit") and k.endswith("_yaw")})


def _axles(cols, i):
    return sorted({int(k.split("_")[1][4:-1]) for k in cols if k.startswith(f"unit{i}_axle") and k.endswith("L_fz")})


def plot_run(cols: dict, path: str | os.PathLike, title: str = "", summary: dict | None = None) -> None:
    """Six panels: paths of the units (with outlines at a few instants), speed, articulation,
    lateral tyre forces per axle, normal loads per axle side, and roll angle of each unit."""
    t = cols["t"]
    units = _units(cols)
    fig = Figure(figsize=(16, 9))
    ax = fig.subplots(2, 3)
    a = ax[0, 0]
    for i in units:
        a.plot(cols[f"unit{i}_x"], cols[f"unit{i}_y"], lw=1.2, label=f"unit {i} CG")
        if i > 0:
            a.plot(cols[f"unit{i}_rear_x"], cols[f"unit{i}_rear_y"], "--", lw=0.9, label=f"unit {i} rear end")
    if "hitch0_x" in cols:
        a.plot(cols["hitch0_x"], cols["hitch0_y"], ":", color="k", lw=0.9, label="hitch 0")
    for k in np.linspace(0, len(t) - 1, 6).astype(int):
        for i in units:
            xs = [cols[f"unit{i}_x"][k], cols[f"unit{i}_rear_x"][k]]
            ys = [cols[f"unit{i}_y"][k], cols[f"unit{i}_rear_y"][k]]
            a.plot(xs, ys, "-", color="0.4", lw=3, alpha=0.5)
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("x [m]"); a.set_ylabel("y [m]"); a.set_title("paths")
    a.legend(fontsize=7, loc="best")
    a = ax[0, 1]
    for i in units:
        a.plot(t, np.hypot(cols[f"unit{i}_vx"], cols[f"unit{i}_vy"]) * 3.6, label=f"unit {i}")
    a.set_xlabel("t [s]"); a.set_ylabel("speed [km/h]"); a.set_title("speed"); a.legend(fontsize=7)
    a = ax[0, 2]
    j = 0
    while f"articulation{j}_deg" in cols:
        a.plot(t, cols[f"articulation{j}_deg"], label=f"hitch {j}")
        j += 1
    if summary and summary.get("jackknife_threshold_deg") and j:
        thr = summary["jackknife_threshold_deg"]
        a.axhline(thr, color="r", ls=":", lw=0.8, label=f"jack-knife threshold +-{thr:g} deg")
        a.axhline(-thr, color="r", ls=":", lw=0.8)
    for k, lim in enumerate((summary or {}).get("articulation_limit_deg") or []):
        if lim < 179.9:  # where the bodies meet (contact); a limit of 180 deg means they never do
            a.axhline(lim, color=f"C{k}", ls="--", lw=0.8, label=f"hitch {k}: bodies meet at +-{lim:.1f} deg")
            a.axhline(-lim, color=f"C{k}", ls="--", lw=0.8)
    a.set_xlabel("t [s]"); a.set_ylabel("articulation [deg]"); a.set_title("articulation"); a.legend(fontsize=7)
    for panel, comp, lab in ((ax[1, 0], "fy", "lateral tyre force per axle (L + R) [kN]"),
                             (ax[1, 1], "fz", "normal load per wheel side [kN]")):
        for i in units:
            for k in _axles(cols, i):
                pre = f"unit{i}_axle{k}"
                if comp == "fy":
                    panel.plot(t, (cols[f"{pre}L_fy"] + cols[f"{pre}R_fy"]) / 1e3, lw=1, label=pre)
                else:
                    l, = panel.plot(t, cols[f"{pre}L_fz"] / 1e3, lw=1, label=f"{pre} L")
                    panel.plot(t, cols[f"{pre}R_fz"] / 1e3, lw=1, ls="--", color=l.get_color(), label=f"{pre} R")
        panel.set_xlabel("t [s]"); panel.set_title(lab); panel.legend(fontsize=6, ncol=2)
    a = ax[1, 2]
    for i in units:
        a.plot(t, np.degrees(cols[f"unit{i}_roll"]), label=f"unit {i}")
    a.set_xlabel("t [s]"); a.set_ylabel("roll [deg] (right side down +)"); a.set_title("roll angle")
    a.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
