"""Classical controllers acting through the environments' action spaces (batched).

Each is a small object built from an environment: ``ctrl = make_controller("ebs", env)``, then
``action = ctrl(obs)`` for a batch of observations (N, n); ``ctrl.reset(mask)`` at episode starts.

- ``driver``: no assistance (zero action): the plain driver, pedal straight to the brakes, unsteered
  trailer axles.
- ``ebs``: electronic braking system, wheel-slip control of every brake group (ArticBrakeBend,
  ArticSplitBrake).
- ``esc``: ``ebs`` plus yaw and articulation feedback: selective braking that takes brake off the
  tractor's drive axle when the combination folds (jack-knife) and off the trailers when they swing
  out, and a steer correction towards the route's yaw rate (ArticBrakeBend, ArticSplitBrake).
- ``unsteered``: trailer axles straight (ArticTrailerSteer, ArticLaneChange).
- ``path-following``: seed 001's trailer steering law, generalised to any chain of units
  (``artic_env/control/trailer_steering.py``; ArticTrailerSteer, ArticLaneChange).
- ``ra-feedback``: high-speed trailer steering against rearward amplification: each steered unit's axles steer
  in proportion to its yaw-rate error against the tractor's yaw rate delayed by the travel time to the unit
  (ArticLaneChange).
- ``lqr``: reversing to a dock, LQR on the linearised kinematic reversing model about the straight
  equilibrium along the bay's centreline (``artic_env/control/reverse.py``; ArticReverse).
"""
from __future__ import annotations

import numpy as np

from .reverse import ReverseLQR
from .trailer_steering import PathFollowing as _PathFollowingLaw


def _task(env):
    """The ArticTask behind an env, a wrapped env, a vector env, or the task itself."""
    e = env
    while not hasattr(e, "task") and not hasattr(e, "frame") and hasattr(e, "env"):
        e = e.env
    if hasattr(e, "frame") and hasattr(e, "observation_blocks"):
        return e
    return e.task if hasattr(e, "task") else e.unwrapped.task


class PlainDriver:
    """No assistance: zero action."""

    name = "driver"

    def __init__(self, env):
        self.n = _task(env).action_size

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        return np.zeros((np.atleast_2d(obs).shape[0], self.n), dtype=np.float32)


class EBS:
    """Wheel-slip control per brake group: an integral controller moves each group's brake multiplier
    m (action = m - 1) so that the group's mean slip approaches ``target`` (about -0.12: braking near the
    top of the force curve while keeping lateral grip); a group slipping less gets the full demand.

    It reads the slip from the observation block ``group_slip`` (axle groups, ArticBrakeBend) or
    ``wheel_slip`` (every wheel its own group, ArticSplitBrake), de-normalised with the block's declared
    scale (``task.obs_value``)."""

    name = "ebs"
    SLIP_BLOCKS = ("group_slip", "wheel_slip")

    def __init__(self, env, target: float = -0.12, gain: float = 2.0):
        self.task = task = _task(env)
        blocks = getattr(task, "obs_slices", {})
        found = [b for b in self.SLIP_BLOCKS if b in blocks]
        if not found:
            raise ValueError(f"{self.name} needs an environment with brake groups (ArticBrakeBend, ArticSplitBrake): "
                             f"an observation block {' or '.join(self.SLIP_BLOCKS)}")
        self.slip_block = found[0]
        self.n = task.G
        if blocks[self.slip_block].stop - blocks[self.slip_block].start != self.n:
            raise ValueError(f"{self.name}: observation block {self.slip_block!r} does not have one entry per brake group")
        self.target = target
        self.gain = gain
        self.m = None

    def reset(self, mask=None):
        if self.m is not None:
            self.m[slice(None) if mask is None else np.asarray(mask)] = 1.0

    def modulation(self, obs):
        if self.m is None or self.m.shape[0] != obs.shape[0]:
            self.m = np.ones((obs.shape[0], self.n))
        slip = self.task.obs_value(obs, self.slip_block)
        self.m = np.clip(self.m + self.gain * (slip - self.target), 0.0, 1.0)
        return self.m

    def __call__(self, obs):
        obs = np.atleast_2d(obs)
        a = np.zeros((obs.shape[0], 1 + self.n), dtype=np.float32)
        a[:, 1:] = self.modulation(obs) - 1.0
        return a


class ESC(EBS):
    """EBS plus stability feedback. The articulation rate (tractor yaw rate minus trailer yaw rate) tells
    which way the combination is folding: folding faster than the bend asks for (jack-knife: the tractor
    yaws into the trailer) takes brake off the tractor's drive axle; the trailer swinging out takes brake
    off the trailers. The steer correction counters the tractor's yaw-rate error against the route.

    Everything is read by block name in SI units (``task.obs_value``): ``speed``, ``yaw_rate``,
    ``articulation``, ``articulation_rate``, ``lane_error`` (as a fraction of ``lane_half_width_m``) and,
    if the env has it, ``curvature_ahead`` (its first entry). The fold feedback needs axle brake groups
    (``group_slip`` and the task's ``groups`` axle masks: the tractor's unsteered axles, each trailing unit);
    with a brake per wheel (``wheel_slip``) only the slip control and the steer correction act."""

    name = "esc"
    # a combination folding at this rate (rad/s, articulation rate plus LEAD_S x articulation) takes all brake
    # off the group concerned (with art_gain 4: 0.25 rad/s)
    LEAD_S = 0.5
    LANE_GAIN = 0.3  # steer correction per lane half-width of lateral error
    STRAIGHT_YAW_RATE = 5e-10  # rad/s: the tie-break of the fold direction's sign

    def __init__(self, env, art_gain: float = 4.0, steer_gain: float = 2.0, **kw):
        super().__init__(env, **kw)
        task = self.task
        blocks = task.obs_slices
        for b in ("speed", "yaw_rate", "articulation", "articulation_rate", "lane_error"):
            if b not in blocks:
                raise ValueError(f"{self.name} needs the observation block {b!r} ({task.env_id} has {list(blocks)})")
        self.curv = "curvature_ahead" if "curvature_ahead" in blocks else None
        self.half_width = float(task.cfg["lane_half_width_m"])
        # the fold feedback acts on axle groups: which group brakes the tractor's unsteered (drive) axles and
        # which brake the trailing units, from the task's axle masks
        self.drive_groups, self.trailer_groups = [], []
        if self.slip_block == "group_slip" and task.C:
            unit = task.params.axle_unit
            for g, mask in enumerate(task.groups):
                axles = np.nonzero(mask)[0]
                if axles.size and (unit[axles] == 0).all() and not set(axles) & set(task.steer_axles_tractor):
                    self.drive_groups.append(g)
                elif axles.size and (unit[axles] >= 1).all():
                    self.trailer_groups.append(g)
        self.art_gain = art_gain
        self.steer_gain = steer_gain

    def __call__(self, obs):
        obs = np.atleast_2d(obs)
        task = self.task
        m = self.modulation(obs).copy()
        a = np.zeros((obs.shape[0], 1 + self.n), dtype=np.float32)
        yaw_rate = task.obs_value(obs, "yaw_rate")
        if self.drive_groups or self.trailer_groups:
            rate = task.obs_value(obs, "articulation_rate")[:, 0] + self.LEAD_S * task.obs_value(obs, "articulation")[:, 0]
            fold = np.clip(self.art_gain * np.abs(rate), 0.0, 1.0)
            # the tractor turns further into the trailer (a tractor going straight, |r| below 5e-10 rad/s, counts
            # as turning left)
            jack = np.sign(rate) == np.sign(yaw_rate[:, 0] + self.STRAIGHT_YAW_RATE)
            d, t = self.drive_groups, self.trailer_groups
            m[:, d] = np.where(jack[:, None], m[:, d] * (1.0 - fold[:, None]), m[:, d])
            m[:, t] = np.where(jack[:, None], m[:, t], m[:, t] * (1.0 - fold[:, None]))
        u = task.obs_value(obs, "speed")[:, 0]
        r = yaw_rate[:, 0]
        kappa = task.obs_value(obs, self.curv)[:, 0] if self.curv is not None else 0.0
        lane = task.obs_value(obs, "lane_error")[:, 0] / self.half_width
        a[:, 0] = np.clip(self.steer_gain * (u * kappa - r) - self.LANE_GAIN * lane, -1.0, 1.0)
        a[:, 1:] = m - 1.0
        return a


class Unsteered(PlainDriver):
    name = "unsteered"


class PathFollowingController:
    """Seed 001's path-following trailer steering law (generalised to any chain), as normalised actions
    (reads the task's state: the law needs the recorded fifth-wheel path; environments that start a new
    episode are searched on the whole trail again)."""

    name = "path-following"

    def __init__(self, env, gain: float = 0.5):
        self.task = _task(env)
        if not self.task.trailer_steer_axles:
            raise ValueError("path-following needs steerable trailer axles")
        self.law = _PathFollowingLaw(self.task.params, gain=gain)
        self.limits = self.task.params.axle_field("smax")[:, self.task.trailer_steer_axles]

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        cmd = self.law(self.task.state, self.task.trail, reset=self.task._reset_flags)
        return (cmd[:, self.task.trailer_steer_axles] / self.limits).astype(np.float32)


class RAFeedback:
    """High-speed trailer steering against rearward amplification (classical yaw-rate feedback).

    A unit that follows the tractor's path yaws as the tractor did when the tractor was where the unit is:
    its reference yaw rate is the tractor's, delayed by d_i / u (d_i: distance from the steer axle to the unit's
    CG along the combination, u: speed). Every steerable axle of unit i steers

        delta = gain_i * (r_i - r_0(t - d_i / u)),   clipped to the axle's limit,

    i.e. towards the side the unit yaws too much to; for axles behind the unit's CG the tyre force this
    produces turns the unit back, so a positive gain damps the amplified yaw. ``gains`` by unit kind
    (``dolly``, ``semitrailer``, any other under ``trailer``) in rad of steer per rad/s of yaw-rate error; the
    defaults were tuned on the A-triple in ArticLaneChange-v0 (seeds 0-31). It reads the task's state (yaw
    rates, speed, geometry) and keeps the tractor's yaw-rate history itself; an environment whose episode
    restarted (``task.steps == 0``) starts a new history."""

    name = "ra-feedback"

    def __init__(self, env, gains: dict | None = None, history_s: float = 6.0):
        self.task = task = _task(env)
        if not task.trailer_steer_axles:
            raise ValueError("ra-feedback needs steerable trailer axles")
        g = {"dolly": 1.5, "semitrailer": 0.7, "trailer": 0.7}  # tuned on the A-triple, seeds 0-31
        g.update(gains or {})
        p = task.params
        self.axles = np.array(task.trailer_steer_axles)
        self.units = p.axle_unit[self.axles]
        kinds = [p.vehicle.units[int(u)].kind for u in self.units]
        self.gain = np.array([g.get(k, g["trailer"]) for k in kinds])
        self.limits = p.axle_field("smax")[:, self.axles]
        self.n_hist = int(round(history_s / task.dt)) + 1
        self.hist = None  # (N, n_hist) tractor yaw rate, newest last
        self.dist = None

    def reset(self, mask=None):
        self.hist = None

    def _distances(self, idx):
        """Distance from the steer axle to each steered unit's CG along the combination (as set up straight)."""
        geo = self.task.geo
        d = np.zeros((len(idx), len(self.units)))
        for k, u in enumerate(self.units):
            seg = np.linalg.norm(geo["axle"][idx, 0] - geo["cg"][idx, 0], axis=-1)
            for j in range(1, int(u) + 1):  # through each coupling
                seg = seg + np.linalg.norm(geo["cg"][idx, j - 1] - geo["hitch"][idx, j - 1], axis=-1) \
                    + np.linalg.norm(geo["hitch"][idx, j - 1] - geo["cg"][idx, j], axis=-1)
            d[:, k] = seg
        return d

    def __call__(self, obs):
        task = self.task
        st = task.state
        N = st.yaw.shape[0]
        r0 = st.vel[:, 0, 2]
        new = task.steps == 0
        if self.hist is None or self.hist.shape[0] != N:
            self.hist = np.repeat(r0[:, None], self.n_hist, axis=1)
            self.dist = self._distances(np.arange(N))
            new = np.zeros(N, bool)
        if new.any():
            i = np.nonzero(new)[0]
            self.hist[i] = r0[i, None]
            self.dist[i] = self._distances(i)
        self.hist = np.roll(self.hist, -1, axis=1)
        self.hist[:, -1] = r0
        u = np.maximum(st.vel[:, 0, 0], 1.0)
        lag = np.clip(np.rint(self.dist / (u[:, None] * task.dt)).astype(np.int64), 0, self.n_hist - 1)
        r_ref = np.take_along_axis(self.hist, self.n_hist - 1 - lag, axis=1)
        err = st.vel[:, self.units, 2] - r_ref
        cmd = np.clip(self.gain * err, -self.limits, self.limits)
        return (cmd / self.limits).astype(np.float32)


CONTROLLERS = {"driver": PlainDriver, "ebs": EBS, "esc": ESC, "unsteered": Unsteered,
               "path-following": PathFollowingController, "ra-feedback": RAFeedback,
               "lqr": ReverseLQR}


def make_controller(name: str, env, **kw):
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; built in: {', '.join(CONTROLLERS)} (or a .zip model)")
    return CONTROLLERS[name](env, **kw)
