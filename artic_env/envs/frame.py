"""The per-step frame and the named observation blocks of the artic-env environments.

**Frame.** After every step (and at reset) :class:`~artic_env.envs.base.ArticTask` computes, once, everything
the environment derives from the new state: geometry, the route projection of the driver's preview point, the
lane and heading errors, every unit's offset from the lane, the off-tracking from the fifth-wheel path (with its
rate and that path's heading and curvature at each rear end), articulation, the driver's next command, and each environment's own quantities. They go into one immutable
:class:`Frame` (a frozen dataclass of arrays, environment index first; task modules subclass it with their own
fields). Observation, reward, termination and info read only from frames, and the driver's next command is the
frame's, so nothing the agent sees lags the state it describes.

**Observation blocks.** Each environment declares its observation as a tuple of :class:`ObsBlock`: a name, a
size written in the vehicle's dimensions (``"U"``, ``"C - 1"``, ``"2A"``: U units, C couplings, A axles, S
steered trailer axles, and what the task adds, e.g. G brake groups), the frame field it shows, the scale it is
divided by and a description. The observation space, the slices, ``observe``, the docstring table and the
controllers' de-normalisation (``ArticTask.obs_value``) all derive from that declaration; the observation's size
is never counted by hand. A declaration is data: for a vehicle it resolves to a gather plan (frame field, entry,
slice, divisor, clip per block; ``ArticTask._layout`` and ``ArticTask._scale``) that a compiled kernel can run
as well as ``ArticTask.observe`` does.

``python -c "from artic_env.envs.frame import print_sections; print_sections()"`` prints each environment's
observation section for its docstring (a test checks that every docstring contains its own).
"""
from __future__ import annotations

import ast
import dataclasses
from dataclasses import dataclass, fields
from typing import Any, Mapping, Sequence

import numpy as np

from ..dynamics import State
from ..roads import Projection


def _frozen(x):
    """A read-only view of an array (the frame's arrays cannot be written through)."""
    if isinstance(x, np.ndarray):
        v = x.view()
        v.flags.writeable = False
        return v
    return x


def _frozen_values(values: dict) -> dict:
    """``values`` with every array, dict of arrays and projection replaced by read-only views (``Frame.make``)."""
    for k, v in values.items():
        if type(v) is np.ndarray:
            values[k] = _frozen(v)
        elif type(v) is dict:
            values[k] = {kk: _frozen(vv) for kk, vv in v.items()}
        elif type(v) is Projection:
            values[k] = Projection(*(_frozen(getattr(v, f.name)) for f in fields(v)))
    return values


@dataclass(frozen=True)
class Frame:
    """Everything derived from one state of N environments (arrays (N, ...), SI units, read-only).

    ``state`` is the state the frame describes (not copied: a new State comes out of every step, and a reset
    copies the state before writing into it). Task modules subclass this with the quantities of their own
    observation, reward and termination."""

    state: State
    reset: np.ndarray  # (N,) bool: the environment's episode started in this frame
    geo: Mapping[str, np.ndarray]  # dynamics.geometry: cg, front, rear (N, U, 2), hitch (N, C, 2), axle (N, A, 2)
    preview: Projection  # route projection of the driver's preview point (front axle centre + preview_m ahead)
    front_s: np.ndarray  # (N,) distance along the route of the tractor's front axle centre, m
    lane_error: np.ndarray  # (N,) lateral offset of the preview point from the route, positive left, m
    heading_error: np.ndarray  # (N,) route heading at the preview point minus the tractor's yaw, wrapped, rad
    unit_lane_error: np.ndarray | None  # (N, 2U) lateral offset from the route of unit 0's CG, rear end, unit 1's
    # CG, ..., m (None unless the task sets ``frame_unit_lane_errors``)
    unit_route_index: np.ndarray | None  # (N, 2U) route segment nearest each of those points
    speed: np.ndarray  # (N,) tractor longitudinal speed, m/s
    lateral_speed: np.ndarray  # (N,) tractor lateral speed, m/s
    yaw_rate: np.ndarray  # (N, U) rad/s
    lateral_acceleration: np.ndarray  # (N, U) CG lateral acceleration of each unit, body frame, m/s^2
    tractor_acceleration: np.ndarray  # (N, 2) tractor CG longitudinal and lateral acceleration, m/s^2
    articulation: np.ndarray  # (N, C) leading unit's yaw minus the trailing unit's, wrapped, rad
    articulation_rate: np.ndarray  # (N, C) rad/s
    wheel_slip: np.ndarray  # (N, 2A) longitudinal slip of every wheel, axle by axle, left then right
    trailer_steer: np.ndarray  # (N, S) road-wheel angle of each steerable trailer axle, rad
    offtracking: np.ndarray  # (N, U - 1) each trailing unit's rear end from the fifth-wheel path, inside +, m
    offtracking_rate: np.ndarray  # (N, U - 1) its rate, from the rear end's velocity (not differenced), m/s
    trail_heading_error: np.ndarray  # (N, U - 1) heading of that path at the rear end minus the unit's yaw, rad
    trail_curvature: np.ndarray  # (N, U - 1) curvature of that path at the rear end's closest point, left +, 1/m
    jackknife: np.ndarray  # (N,) bool: some |articulation| beyond the task's jackknife_deg
    rollover: np.ndarray  # (N, U) bool: every wheel of one side of the unit lifted
    ltr: np.ndarray  # (N, U) signed load transfer ratio
    driver_steer: np.ndarray  # (N,) the driver's front steer command from this state (applied in the next step), rad

    @classmethod
    def make(cls, **values) -> "Frame":
        """Build a frame, every array read-only (geometry and projection included; not the state's own)."""
        return cls(**_frozen_values(values))

    @classmethod
    def make_owned(cls, owned: dict, **values) -> "Frame":
        """``make`` for a caller whose arrays in ``owned`` (plain arrays, dicts of them and projections) are its
        own, new and referenced nowhere else: they are made read-only in place instead of through a view (the
        compiled frame's outputs); ``values`` go through ``make``."""
        for v in owned.values():
            if type(v) is np.ndarray:
                v.flags.writeable = False
            elif type(v) is dict:
                for vv in v.values():
                    vv.flags.writeable = False
            elif type(v) is Projection:
                for a in (v.s, v.lateral, v.heading, v.curvature, v.index):
                    a.flags.writeable = False
        return cls(**owned, **_frozen_values(values))

    def merge_rows(self, other: "Frame", idx: np.ndarray, state: State) -> "Frame":
        """This frame with environments ``idx`` (indices) taken from ``other``, describing ``state``."""
        def take(a, b):
            if isinstance(a, np.ndarray):
                out = a.copy()
                out[idx] = b[idx]
                return out
            if isinstance(a, dict):
                return {k: take(a[k], b[k]) for k in a}
            if isinstance(a, Projection):
                return Projection(*(take(getattr(a, f.name), getattr(b, f.name)) for f in fields(a)))
            return b
        return type(self).make_owned({f.name: take(getattr(self, f.name), getattr(other, f.name))
                                      for f in fields(self) if f.name != "state"}, state=state)

    def merge(self, other: "Frame", rows: np.ndarray) -> "Frame":
        """This frame with environments ``rows`` (bool (N,)) taken from ``other`` (a partial reset); the state
        is ``other``'s (it holds every environment)."""
        def pick(a, b):
            if isinstance(a, np.ndarray):
                m = rows.reshape((-1,) + (1,) * (a.ndim - 1))
                return np.where(m, b, a)
            if isinstance(a, dict):
                return {k: pick(a[k], b[k]) for k in a}
            if isinstance(a, Projection):
                return Projection(*(pick(getattr(a, f.name), getattr(b, f.name)) for f in fields(a)))
            return b
        return type(self).make(**{f.name: other.state if f.name == "state" else
                                  pick(getattr(self, f.name), getattr(other, f.name)) for f in fields(self)})


# -- observation blocks ---------------------------------------------------------------------------
_ALLOWED = (ast.Expression, ast.BinOp, ast.Add, ast.Sub, ast.Mult, ast.Constant, ast.Name, ast.Load)


def _linear(expr: str) -> dict:
    """A size expression as a linear form {symbol or "": coefficient}: "2U - 1" -> {"U": 2, "": -1}."""
    text = expr.replace(" ", "")
    # "2A" means 2 * A: insert the multiplication between a digit and a letter
    spaced = "".join(c + ("*" if c.isdigit() and i + 1 < len(text) and text[i + 1].isalpha() else "")
                     for i, c in enumerate(text))
    tree = ast.parse(spaced, mode="eval")
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED) or (isinstance(node, ast.Constant) and not isinstance(node.value, int)):
            raise ValueError(f"observation block size {expr!r}: only integers, dimension names, +, - and *")

    def ev(n) -> dict:
        if isinstance(n, ast.Expression):
            return ev(n.body)
        if isinstance(n, ast.Constant):
            return {"": n.value}
        if isinstance(n, ast.Name):
            return {n.id: 1}
        a, b = ev(n.left), ev(n.right)
        if isinstance(n.op, ast.Mult):
            if set(a) == {""}:
                return {k: a[""] * v for k, v in b.items()}
            if set(b) == {""}:
                return {k: b[""] * v for k, v in a.items()}
            raise ValueError(f"observation block size {expr!r}: not linear in the dimensions")
        sign = 1 if isinstance(n.op, ast.Add) else -1
        out = dict(a)
        for k, v in b.items():
            out[k] = out.get(k, 0) + sign * v
        return out
    return {k: v for k, v in ev(tree).items() if v != 0}


def block_size(expr: str, dims: Mapping[str, int]) -> int:
    """The size of a block for a vehicle's dimensions ``dims`` (e.g. {"U": 2, "C": 1, ...})."""
    form = _linear(expr)
    missing = [k for k in form if k and k not in dims]
    if missing:
        raise ValueError(f"observation block size {expr!r}: unknown dimension(s) {missing}; known: {sorted(dims)}")
    n = sum(v * (dims[k] if k else 1) for k, v in form.items())
    if n < 0:
        raise ValueError(f"observation block size {expr!r} is negative for {dict(dims)}")
    return int(n)


def size_formula(blocks: Sequence["ObsBlock"]) -> str:
    """The observation size as a formula in the dimensions, like terms collected: "n = 3U + 2C + S + 4"."""
    total: dict = {}
    for b in blocks:
        for k, v in _linear(b.size).items():
            total[k] = total.get(k, 0) + v
    order = {k: i for i, k in enumerate("UCASG")}
    terms = [(k, v) for k, v in sorted(total.items(), key=lambda kv: (kv[0] == "", order.get(kv[0], 9), kv[0])) if v]
    text = ""
    for k, v in terms:
        mag = abs(v)
        t = (str(mag) if k == "" else (k if mag == 1 else f"{mag}{k}"))
        text += (t if not text and v > 0 else (f" + {t}" if v > 0 else (f" - {t}" if text else f"-{t}")))
    return "n = " + (text or "0")


@dataclass(frozen=True)
class ObsBlock:
    """One named block of an observation: ``source`` (a field of the task's frame, (N,) or (N, k), in
    ``unit``; with ``index``, only that entry of its last axis) divided by ``scale`` (or, for a small quantity, times ``gain``), then clipped to +-``clip``
    if given.

    ``size`` is written in the vehicle's dimensions (see the module docstring). ``scale`` is a number (in
    ``unit``), or the name of a key of the environment's config (``"lane_half_width_m"``), or the name of a
    task attribute holding per-entry scales (e.g. ``"limits"``, each steered axle's limit; then ``scale_text``
    says what it is)."""

    name: str
    size: str
    source: str
    scale: float | str
    unit: str
    description: str
    clip: float | None = None
    scale_text: str = ""
    gain: float | None = None
    index: int | None = None

    def __post_init__(self):
        _linear(self.size)  # a malformed size is an error where the block is declared
        if isinstance(self.scale, (int, float)) and not self.scale > 0:
            raise ValueError(f"observation block {self.name!r}: scale must be positive, got {self.scale!r}")
        if self.gain is not None and (self.scale != 1.0 or not self.gain > 0):
            raise ValueError(f"observation block {self.name!r}: a positive gain replaces the scale (leave scale 1)")

    def normalisation(self, config_keys=()) -> str:
        """The table's normalisation column."""
        clip = f", clipped to +-{self.clip:g}" if self.clip is not None else ""
        if self.scale_text:
            text = self.scale_text
        elif self.gain is not None:
            text = f"x {self.gain:g} {self.unit[2:] if self.unit.startswith('1/') else '/ ' + self.unit}"
        elif isinstance(self.scale, str):
            text = f"/ ``{self.scale}``" if self.scale in config_keys else f"/ {self.scale}"
        elif self.scale == 1.0:
            text = "as is"
        else:
            text = f"/ {self.scale:g} {self.unit}".rstrip()
        return text + clip


# blocks the two braking environments (ArticBrakeBend-v0, ArticSplitBrake-v0) share
BRAKING_MOTION_BLOCKS = (
        ObsBlock("speed", "1", "speed", 25.0, "m/s", "tractor longitudinal speed"),
        ObsBlock("lateral_speed", "1", "lateral_speed", 2.0, "m/s", "tractor lateral speed"),
        ObsBlock("yaw_rate", "U", "yaw_rate", 0.5, "rad/s", "yaw rate of each unit"),
        ObsBlock("articulation", "C", "articulation", 0.5, "rad", "articulation angle of each coupling"),
        ObsBlock("articulation_rate", "C", "articulation_rate", 0.5, "rad/s", "articulation rate of each coupling"),
)
LANE_BLOCKS = (
        ObsBlock("lane_error", "1", "lane_error", "lane_half_width_m", "m",
                 "lateral error of the driver's preview point from the lane centre (left +)"),
        ObsBlock("heading_error", "1", "heading_error", 0.2, "rad",
                 "route heading at the preview point minus the tractor's yaw"),
)


def observation_table(blocks: Sequence[ObsBlock], config_keys=()) -> str:
    """The docstring's observation table, generated from the blocks (``tests`` check each env's docstring
    contains it; ``print_sections()`` prints every env's)."""
    rows = ["| entries | block | observation | normalisation |", "|---|---|---|---|"]
    for b in blocks:
        rows.append(f"| {b.size} | ``{b.name}`` | {b.description} | {b.normalisation(config_keys)} |")
    return "\n".join(rows)


def observation_section(task_cls) -> str:
    """Size formula (with the default vehicle's size) and table of a task class's observation, as they appear
    in its module docstring."""
    from .base import load_env_config
    params = load_env_config(task_cls.env_id)["params"]
    blocks = task_cls.observation_blocks
    n = task_cls(1).observation_size
    return (f"{size_formula(blocks)} (default vehicle ``{params['vehicle']}``: {n}):\n\n"
            f"{observation_table(blocks, set(params))}")


def replace_block(blocks: Sequence[ObsBlock], name: str, **changes: Any) -> tuple:
    """``blocks`` with block ``name`` changed (``dataclasses.replace``), e.g. a different scale."""
    if name not in [b.name for b in blocks]:
        raise KeyError(f"no observation block {name!r}; blocks: {[b.name for b in blocks]}")
    return tuple(dataclasses.replace(b, **changes) if b.name == name else b for b in blocks)


def print_sections() -> None:
    """Print every environment's observation section (to paste into its module docstring)."""
    from . import brake_bend, lane_change, reverse, split_brake, trailer_steer
    for cls in (brake_bend.BrakeBendTask, split_brake.SplitBrakeTask, trailer_steer.TrailerSteerTask,
                lane_change.LaneChangeTask, reverse.ReverseTask):
        print(f"## {cls.env_id}\n{observation_section(cls)}\n")
