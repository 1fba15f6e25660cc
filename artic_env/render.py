"""Top-down rendering: unit outlines, wheels with their steer angles, route and lane, trails."""
from __future__ import annotations

import numpy as np

from . import dynamics as dyn


class Renderer:
    """Draws environment ``i`` of a task to an RGB array (matplotlib, no display needed), or to a
    window when ``human`` is true. The RGB path draws on a stand-alone figure with an Agg canvas and never
    changes the matplotlib backend (inline figures in Jupyter keep working)."""

    def __init__(self, task, width: int = 640, height: int = 480, view_m: float = 60.0, human: bool = False):
        self.task = task
        self.view = view_m
        self.human = human
        if human:
            import matplotlib.pyplot as plt
            self.plt = plt
            self.fig = plt.figure(figsize=(width / 80, height / 80), dpi=80)
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure
            self.plt = None
            self.fig = Figure(figsize=(width / 80, height / 80), dpi=80)
            FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_axes([0, 0, 1, 1])
        self.trails: list = []

    def reset(self):
        self.trails = []

    def draw(self, i: int = 0) -> np.ndarray:
        t, st, p = self.task, self.task.state, self.task.params
        geo = dyn.geometry(st, p)
        ax = self.ax
        ax.clear()
        cx, cy = geo["cg"][i, 0]
        self.trails.append(geo["rear"][i].copy())
        self.trails = self.trails[-400:]
        r = t.routes
        m = np.hypot(r.xy[i, :, 0] - cx, r.xy[i, :, 1] - cy) < 1.5 * self.view
        xy, hd = r.xy[i, m], r.heading[i, m]
        if hasattr(t, "draw_scene"):  # a task with its own scene (ArticReverse-v0: the bay and the dock)
            t.draw_scene(ax, i)
        else:
            half = t.cfg.get("lane_half_width_m", 1.75) + 1.3
            nrm = np.stack([-np.sin(hd), np.cos(hd)], axis=1)
            ax.plot(xy[:, 0], xy[:, 1], color="0.6", lw=1, ls="--")
            for sgn in (-1, 1):
                e = xy + sgn * half * nrm
                ax.plot(e[:, 0], e[:, 1], color="0.3", lw=1.5)
        tr = np.array(self.trails)
        for u in range(p.n_units):
            ax.plot(tr[:, u, 0], tr[:, u, 1], lw=0.8, color=f"C{u}", alpha=0.7)
        for u in range(p.n_units):
            c, s = np.cos(st.yaw[i, u]), np.sin(st.yaw[i, u])
            xf, xr, w = p.unit_field("xf")[i, u], p.unit_field("xr")[i, u], p.unit_field("w")[i, u] / 2
            box = np.array([[xf, w], [xr, w], [xr, -w], [xf, -w], [xf, w]])
            wx = geo["cg"][i, u, 0] + c * box[:, 0] - s * box[:, 1]
            wy = geo["cg"][i, u, 1] + s * box[:, 0] + c * box[:, 1]
            ax.fill(wx, wy, color=f"C{u}", alpha=0.35)
            ax.plot(wx, wy, color=f"C{u}", lw=1.2)
        for a in range(p.n_axles):
            u = p.axle_unit[a]
            c, s = np.cos(st.yaw[i, u]), np.sin(st.yaw[i, u])
            ht = p.axle_field("ht")[i, a]
            for side, y in ((0, ht), (1, -ht)):
                d = st.steer[i, a]
                x0, y0 = p.axle_field("x")[i, a], y
                seg = np.array([[x0 + 0.5 * np.cos(d), y0 + 0.5 * np.sin(d)], [x0 - 0.5 * np.cos(d), y0 - 0.5 * np.sin(d)]])
                wx = geo["cg"][i, u, 0] + c * seg[:, 0] - s * seg[:, 1]
                wy = geo["cg"][i, u, 1] + s * seg[:, 0] + c * seg[:, 1]
                ax.plot(wx, wy, color="k", lw=3)
        ax.set_xlim(cx - self.view / 2, cx + self.view / 2)
        ax.set_ylim(cy - self.view * 3 / 8, cy + self.view * 3 / 8)
        ax.set_aspect("equal")
        ax.set_xticks([]); ax.set_yticks([])
        ax.text(0.01, 0.97, f"{t.env_id}  t = {st.t[i]:.2f} s  {st.vel[i, 0, 0] * 3.6:.1f} km/h", transform=ax.transAxes,
                va="top", fontsize=9)
        self.fig.canvas.draw()
        frame = np.asarray(self.fig.canvas.buffer_rgba())[..., :3].copy()
        if self.human:
            self.plt.pause(0.001)
        return frame

    def close(self):
        if self.plt is not None:
            self.plt.close(self.fig)
