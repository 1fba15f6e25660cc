"""Batched dynamics core: state container, pure ``step`` and geometric outputs.

    params = build_params(load_vehicle("tractor-semitrailer"), n_envs=64)   # model="yaw-roll" or "spatial"
    state = initial_state(params, speed=15.0)
    state = step(state, inputs, params, dt=0.05, substeps=10)   # pure: returns a new State

Every array has the environment index first. ``step`` runs all environments in one call of a
compiled kernel (numba); there is no Python loop over environments. Two models share the inputs,
the stepping interface and the outputs: the yaw-roll model of seed 001 (:mod:`.yawroll`) and the
spatial 6-DOF model of seed 000 (:mod:`.spatial`), chosen by ``build_params(..., model=...)``. The
spatial model's state (:class:`SpatialState`) carries every field of :class:`State`, kept up to date
from its own degrees of freedom, plus heights, pitch and the full body velocities.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields

import numpy as np
from numba import njit

from .params import (A_X, C_XF, C_XR, G, MODELS, Params, U_XF, U_XR, build_params)
from . import spatial, yawroll
from .common import (NT, OMEGA_LIMIT, T_ALPHA, T_FX, T_FY, T_FZ, T_FZQS, T_SLIP, VEL_LIMIT, all_within, first_non_finite,
                     side_lifted, wrap_angle)

DEFAULT_DT = 0.05
DEFAULT_SUBSTEPS = 10


class NonFiniteStateError(FloatingPointError):
    """The state became NaN or infinite; names the environment, the time and the quantity."""

    def __init__(self, env: int, time: float, quantity: str, partial=None):
        self.env, self.time, self.quantity = env, time, quantity
        super().__init__(f"non-finite state in environment {env} at t = {time:.3f} s: {quantity} "
                         "(NaN, infinite or diverging; a smaller dt or more substeps may help)")


class TippedOverError(NonFiniteStateError):
    """A unit of the spatial model has rolled or pitched past 80 degrees: it has tipped over, and the model
    (wheels on the ground, no body-ground contact) ends there."""

    def __init__(self, env: int, time: float, quantity: str, partial=None):
        self.env, self.time, self.quantity = env, time, quantity
        FloatingPointError.__init__(self, f"environment {env} tipped over at t = {time:.3f} s: {quantity}")


@dataclass
class State:
    t: np.ndarray  # (N,) s
    pos: np.ndarray  # (N, 2) tractor CG in the world frame, m
    yaw: np.ndarray  # (N, U) rad
    roll: np.ndarray  # (N, U) rad, sprung-mass roll, positive right side down
    vel: np.ndarray  # (N, U, 4) body-frame u, v (m/s), yaw rate r, roll rate p (rad/s)
    omega: np.ndarray  # (N, A, 2) wheel spin, rad/s (left, right)
    steer: np.ndarray  # (N, A) mean road-wheel steer angle of each axle, rad
    fz: np.ndarray  # (N, A, 2) normal load per wheel side, N
    tyre: np.ndarray  # (N, A, 2, NT) last substep: Fx, Fy (wheel frame), slip, alpha, quasi-static Fz, Fz used
    hitch: np.ndarray  # (N, C, 2) coupling force on the trailing unit, its frame, N
    acc: np.ndarray  # (N, U, 2) CG acceleration (a_x, a_y) in the body frame, m/s^2
    contact: np.ndarray  # (N, C) contact yaw moment on the leading unit of each coupling (last substep), N m

    @classmethod
    def _names(cls) -> tuple[str, ...]:
        """The field names, in order (cached per class: ``copy`` runs every step)."""
        names = cls.__dict__.get("_field_names")
        if names is None:
            names = tuple(f.name for f in fields(cls))
            setattr(cls, "_field_names", names)
        return names

    def copy(self) -> "State":
        return type(self)(*(getattr(self, k).copy() for k in self._names()))

    @property
    def n_envs(self) -> int:
        return self.t.shape[0]

    def select(self, idx) -> "State":
        return type(self)(*(getattr(self, k)[idx].copy() for k in self._names()))

    def assign(self, i, other: "State", j=0) -> None:
        if type(other) is not type(self):
            raise TypeError(f"assign: a {type(other).__name__} into a {type(self).__name__} (different models)")
        for k in self._names():
            getattr(self, k)[i] = getattr(other, k)[j]

    def assign_rows(self, idx, other: "State") -> None:
        """Environments ``idx`` (indices) set to ``other``'s rows 0, 1, ... (one per index)."""
        if type(other) is not type(self):
            raise TypeError(f"assign: a {type(other).__name__} into a {type(self).__name__} (different models)")
        for k in self._names():
            getattr(self, k)[idx] = getattr(other, k)


@dataclass
class SpatialState(State):
    """State of the spatial model. The inherited fields are outputs kept consistent with the spatial degrees of
    freedom after every step (``vel`` holds the CG velocity in each unit's heading frame, the Euler yaw rate
    and the roll rate; ``hitch`` the joint force in the trailing unit's heading frame)."""

    xyz: np.ndarray = None  # (N, U, 3) CG of every unit in the world frame (z up), m
    euler: np.ndarray = None  # (N, U, 3) roll (right side down), pitch (nose down), yaw, rad
    w6: np.ndarray = None  # (N, U, 6) body-frame u, v, w (m/s) and p, q, r (rad/s)
    hitch3: np.ndarray = None  # (N, C, 3) joint force on the trailing unit, world frame, N
    drift: np.ndarray = None  # (N,) largest joint gap the projection removed during the last step, m
    lifted_s: np.ndarray = None  # (N, U) how long each unit has had every wheel of one side off the ground, s

    @property
    def pitch(self) -> np.ndarray:
        return self.euler[:, :, 1]

    @property
    def z(self) -> np.ndarray:
        return self.xyz[:, :, 2]


@dataclass
class Inputs:
    steer: np.ndarray  # (N, A) commanded road-wheel angle per axle, rad (non-steerable axles ignored)
    drive: np.ndarray  # (N,) total drive torque at the driven wheels, N m
    brake: np.ndarray  # (N, A, 2) brake torque per wheel side, N m (clipped to each brake's capacity)

    @staticmethod
    def zeros(params: Params) -> "Inputs":
        N, A = params.n_envs, params.n_axles
        return Inputs(np.zeros((N, A)), np.zeros(N), np.zeros((N, A, 2)))

    def copy(self) -> "Inputs":
        return Inputs(self.steer.copy(), self.drive.copy(), self.brake.copy())


def static_loads(params: Params) -> np.ndarray:
    """Static normal load per wheel side (N, A, 2): each unit's weight and the loads it carries,
    spread over its axle groups (equal sharing within a group) and its front coupling."""
    N, U, A, C = params.n_envs, params.n_units, params.n_axles, params.n_couplings
    out = np.zeros((N, A, 2))
    for n in range(N):  # set-up only, not in the step
        yawroll._fz_quasistatic(np.zeros(U), np.zeros(U), np.zeros((max(C, 1), 2)), np.zeros(U), np.zeros(A),
                                params.unit[n], params.axle[n], params.coup[n], params.usup[n],
                                params.misc[n], params.axle_unit, params.front_coupling_vert, U, A, C,
                                out[n], np.zeros(U))
    return out


def initial_state(params: Params, speed=0.0, yaw=0.0, x=0.0, y=0.0, articulation=None) -> State:
    """All units in line, heading ``yaw``, tractor CG at (x, y), rolling at ``speed`` (m/s, negative: in
    reverse). ``articulation`` (rad; scalar, (C,) or (N, C)), if given, bends the chain at its couplings
    (Gamma_j = psi_j - psi_{j+1}): the trailing units' yaw follows from it, their CG velocities from the
    coupling constraints at zero yaw rates, and each wheel spins with its unit's longitudinal speed."""
    N, U, A, C = params.n_envs, params.n_units, params.n_axles, params.n_couplings
    speed = np.broadcast_to(np.asarray(speed, dtype=float), (N,)).copy()
    yaw0 = np.broadcast_to(np.asarray(yaw, dtype=float), (N,)).copy()
    st = State(
        t=np.zeros(N), pos=np.stack([np.broadcast_to(x, (N,)), np.broadcast_to(y, (N,))], axis=1).astype(float),
        yaw=np.repeat(yaw0[:, None], U, axis=1), roll=np.zeros((N, U)), vel=np.zeros((N, U, 4)),
        omega=np.zeros((N, A, 2)), steer=np.zeros((N, A)), fz=static_loads(params),
        tyre=np.zeros((N, A, 2, NT)), hitch=np.zeros((N, max(C, 0), 2)), acc=np.zeros((N, U, 2)),
        contact=np.zeros((N, max(C, 0))))
    st.vel[:, :, 0] = speed[:, None]
    st.omega[:] = (speed[:, None] / params.axle_field("r"))[:, :, None]
    if articulation is not None and C > 0:
        art = np.broadcast_to(np.asarray(articulation, dtype=float), (N, C))
        if not np.isfinite(art).all() or (np.abs(art) >= math.pi / 2).any():
            raise ValueError(f"initial articulation must be finite and within +-90 deg, got {articulation!r}")
        st.yaw[:, 1:] = yaw0[:, None] - np.cumsum(art, axis=1)
        for j in range(C):  # coupling point velocity of unit j, in unit j+1's frame (zero yaw rates)
            c, s = np.cos(art[:, j]), np.sin(art[:, j])
            w0, w1 = st.vel[:, j, 0].copy(), st.vel[:, j, 1].copy()
            st.vel[:, j + 1, 0] = c * w0 - s * w1
            st.vel[:, j + 1, 1] = s * w0 + c * w1
        st.omega[:] = (st.vel[:, params.axle_unit, 0] / params.axle_field("r"))[:, :, None]
    st.tyre[..., T_FZQS] = st.fz
    st.tyre[..., T_FZ] = st.fz
    if params.model == "spatial":
        cg = unit_positions(st, params)
        xyz = np.concatenate([cg, params.sunit[:, :, spatial.SU_H][:, :, None]], axis=2)
        euler = np.zeros((N, U, 3))
        euler[:, :, 2] = st.yaw
        w6 = np.zeros((N, U, 6))
        w6[:, :, 0] = speed[:, None]
        if articulation is not None and C > 0:
            w6[:, :, :2] = st.vel[:, :, :2]
        st = SpatialState(*(getattr(st, f.name) for f in fields(State)), xyz=xyz, euler=euler, w6=w6,
                          hitch3=np.zeros((N, max(C, 0), 3)), drift=np.zeros(N), lifted_s=np.zeros((N, U)))
    return st


def pose_from_rear(params: Params, rear_xy, yaw_last: float, articulation=None, n: int = 0):
    """Tractor CG (x, y) and heading for a chain whose rearmost unit's rear end (its ``rear_x_m`` on its axis)
    is at ``rear_xy`` with heading ``yaw_last``, bent by ``articulation`` (rad, (C,); None: straight), from
    environment ``n``'s geometry: the inverse of :func:`geometry` for :func:`initial_state`'s arguments."""
    C = params.n_couplings
    art = np.zeros(C) if articulation is None else np.broadcast_to(np.asarray(articulation, float), (C,))
    yaws = float(yaw_last) + np.concatenate([np.cumsum(art[::-1])[::-1], [0.0]])  # psi_i = psi_last + sum_{j>=i} Gamma_j
    d = lambda a: np.array([math.cos(a), math.sin(a)])  # noqa: E731
    cg = np.asarray(rear_xy, float) - params.unit_field("xr")[n, -1] * d(yaws[-1])
    for j in range(C - 1, -1, -1):  # forward through the couplings to the tractor
        hitch = cg + params.coupling_field("xr")[n, j] * d(yaws[j + 1])
        cg = hitch - params.coupling_field("xf")[n, j] * d(yaws[j])
    return float(cg[0]), float(cg[1]), float(yaws[0])


@njit(cache=True)
def _state_ok(pos, yaw, roll, vel, omega, fz, tyre, hitch):
    """True when ``first_non_finite`` would find nothing (same tests, one pass, no allocation)."""
    return (all_within(pos) and all_within(yaw) and all_within(roll) and all_within(vel, VEL_LIMIT)
            and all_within(omega, OMEGA_LIMIT) and all_within(fz) and all_within(tyre) and all_within(hitch))


def check_inputs(inputs: Inputs, params: Params) -> None:
    N, A = params.n_envs, params.n_axles
    for name, arr, shape in (("steer", inputs.steer, (N, A)), ("drive", inputs.drive, (N,)),
                             ("brake", inputs.brake, (N, A, 2))):
        if np.shape(arr) != shape:
            raise ValueError(f"inputs.{name} has shape {np.shape(arr)}, expected {shape}")
        if isinstance(arr, np.ndarray) and arr.dtype == np.float64 and all_within(arr.ravel()):
            continue
        ok = np.isfinite(arr)
        if not ok.all():
            idx = np.argwhere(~ok)[0]
            raise ValueError(f"inputs.{name} is not finite in environment {idx[0]} (index {tuple(idx[1:])})")


THREADS_ENV = "ARTIC_THREADS"


def resolve_threads(threads=None, where: str = "threads") -> int:
    """The number of threads the kernel steps on: ``threads`` if given, else the ``ARTIC_THREADS`` environment
    variable, else 1 (one thread: the default). ValueError for anything but a whole number >= 1."""
    src = "threads"
    if threads is None:
        threads, src = os.environ.get(THREADS_ENV, "1"), f"the {THREADS_ENV} environment variable"
    try:
        n = int(threads)
        ok = not isinstance(threads, bool) and float(threads) == n and n >= 1
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"{where}: {src} must be a whole number >= 1 (threads the dynamics kernel steps on), "
                         f"got {threads!r}")
    return n


def _parallel_args(threads: int, n_envs: int) -> tuple:
    """() for the one-thread kernel, else (chunks,) for the parallel one, numba's thread count set (at most its
    NUMBA_NUM_THREADS, the machine's cores unless set otherwise)."""
    if threads <= 1 or n_envs < 2:
        return ()
    import numba
    t = min(int(threads), numba.config.NUMBA_NUM_THREADS)
    if t <= 1:
        return ()
    numba.set_num_threads(t)
    return (min(n_envs, 4 * t),)  # a few blocks per thread evens out the work


def step(state: State, inputs: Inputs, params: Params, dt: float = DEFAULT_DT,
         substeps: int = DEFAULT_SUBSTEPS, threads: int = 1) -> State:
    """Advance all environments by ``dt`` (pure: the input state is not modified). ``threads`` > 1 runs the
    environments on that many threads (numba's parallel kernel; the same numbers, environment by environment).

    Raises :class:`NonFiniteStateError` naming the first environment whose state is not finite."""
    check_inputs(inputs, params)
    s = state.copy()
    par = _parallel_args(threads, state.n_envs)
    if params.model == "spatial":
        if not isinstance(s, SpatialState):
            raise TypeError("the spatial model steps a SpatialState: make it with initial_state(params)")
        (spatial.step_kernel_parallel if par else spatial.step_kernel)(s.xyz, s.euler, s.w6, s.omega, s.steer, s.fz, s.tyre, s.hitch3, s.drift, s.acc, s.contact,
                            s.t,
                            np.ascontiguousarray(inputs.steer, dtype=float),
                            np.ascontiguousarray(inputs.drive, dtype=float),
                            np.ascontiguousarray(inputs.brake, dtype=float),
                            params.unit, params.axle, params.coup, params.mu, params.misc, params.sunit,
                            params.siinv, params.swheel, params.axle_unit, params.tyre_model, float(dt),
                            int(substeps), *par)
        spatial.planar_outputs(s.xyz, s.euler, s.w6, s.hitch3, s.pos, s.yaw, s.roll, s.vel, s.hitch)
        _update_lift(s, params.axle_unit, float(dt))
        check_finite(s, state)
        return s
    if isinstance(s, SpatialState):
        raise TypeError("a SpatialState needs parameters built with model='spatial'")
    (yawroll.step_kernel_parallel if par else yawroll.step_kernel)(
        s.pos, s.yaw, s.roll, s.vel, s.omega, s.steer, s.fz, s.tyre, s.hitch, s.acc, s.contact, s.t,
        np.ascontiguousarray(inputs.steer, dtype=float), np.ascontiguousarray(inputs.drive, dtype=float),
        np.ascontiguousarray(inputs.brake, dtype=float),
        params.unit, params.axle, params.coup, params.mu, params.misc, params.uminv, params.usup,
        params.axle_unit, params.front_coupling_vert, params.tyre_model, float(dt), int(substeps), *par)
    check_finite(s, state)
    return s


_QUANTITIES = ("tractor position", "yaw or roll angle", "unit velocity", "wheel speed", "normal load or tyre force",
               "coupling force", "a unit's roll or pitch passed 80 deg (the spatial model has no "
               "body-ground contact; the rows up to here are valid)", "a unit's roll or pitch or its position")
TIPPED_RAD = math.radians(80.0)


def _capsized(s: "SpatialState", before, n: int) -> bool:
    """Did environment n tip over rather than diverge numerically? Every quantity is finite and the unit past
    80 degrees had had every wheel of one side off the ground for at least half a second (a physical
    capsize: lift-off, then the roll grows; a numerical blow-up gets there within a few steps)."""
    if not isinstance(before, SpatialState) or not np.isfinite(s.xyz[n]).all():
        return False
    over = np.abs(s.euler[n, :, :2]).max(axis=1) > TIPPED_RAD
    return bool((before.lifted_s[n][over] >= 0.5).any())


def _update_lift(s: "SpatialState", axle_unit, dt: float) -> None:
    s.lifted_s[:] = np.where(side_lifted(s.fz, axle_unit), s.lifted_s + dt, 0.0)


def check_finite(s: State, before: State | None = None) -> None:
    spatial_ok = not isinstance(s, SpatialState) or (
        np.isfinite(s.xyz).all() and np.abs(s.euler[:, :, :2]).max(initial=0.0) <= TIPPED_RAD)
    if spatial_ok and _state_ok(s.pos.ravel(), s.yaw.ravel(), s.roll.ravel(), s.vel.ravel(), s.omega.ravel(),
                                s.fz.ravel(), s.tyre.ravel(), s.hitch.ravel()):
        return  # the common case; otherwise locate the first bad entry for the message
    n, q = first_non_finite(s.pos, s.yaw, s.roll, s.vel, s.omega, s.fz, s.tyre, s.hitch)
    if isinstance(s, SpatialState):
        bad = (np.abs(s.euler[:, :, :2]) > TIPPED_RAD).any(axis=(1, 2)) | ~np.isfinite(s.xyz).all(axis=(1, 2))
        if bad.any() and (n < 0 or int(np.argmax(bad)) <= n):
            n, q = int(np.argmax(bad)), 7
            if _capsized(s, before, n):
                q = 6
    if n >= 0:
        t = float(before.t[n]) if before is not None else float(s.t[n])
        raise (TippedOverError if q == 6 else NonFiniteStateError)(int(n), t, _QUANTITIES[q])


# ---------------------------------------------------------------------------------------------
# Geometry (outputs)
# ---------------------------------------------------------------------------------------------
def _rot(yaw):
    return np.cos(yaw), np.sin(yaw)


def unit_positions(state: State, params: Params, cos_yaw=None, sin_yaw=None) -> np.ndarray:
    """CG of every unit in the world frame, (N, U, 2), from the tractor's and the chain geometry
    (``cos_yaw``, ``sin_yaw``: the cosines and sines of ``state.yaw`` if already at hand); the spatial
    model's own positions for a :class:`SpatialState`."""
    if isinstance(state, SpatialState) and state.xyz is not None:
        return state.xyz[:, :, :2].copy()
    N, U = state.yaw.shape
    c, s = (np.cos(state.yaw), np.sin(state.yaw)) if cos_yaw is None else (cos_yaw, sin_yaw)
    out = np.empty((N, U, 2))
    out[:, 0] = state.pos
    for j in range(U - 1):
        xf = params.coupling_field("xf")[:, j]
        hx = out[:, j, 0] + c[:, j] * xf
        hy = out[:, j, 1] + s[:, j] * xf
        xr = params.coupling_field("xr")[:, j]
        out[:, j + 1, 0] = hx - c[:, j + 1] * xr
        out[:, j + 1, 1] = hy - s[:, j + 1] * xr
    return out


def body_point(state: State, cg: np.ndarray, unit: int, x_local, y_local=0.0) -> np.ndarray:
    c, s = _rot(state.yaw[:, unit])
    return np.stack([cg[:, unit, 0] + c * x_local - s * y_local, cg[:, unit, 1] + s * x_local + c * y_local], axis=-1)


@njit(cache=True)
def _geometry_kernel(pos, c, s, unit, axle, coup, axle_unit, cg, front, rear, hitch, axles, cg_given):
    """Fills cg (N, U, 2) as ``unit_positions`` does (unless ``cg_given``: the spatial model's positions are
    already in it), then the front and rear ends, hitch points and axle centres on each unit's axis,
    x_world = cg + (cos, sin)(yaw) * x_body (same operations, one pass)."""
    N, U = c.shape
    C = coup.shape[1]
    for n in range(N):
        if not cg_given:
            cg[n, 0, 0] = pos[n, 0]
            cg[n, 0, 1] = pos[n, 1]
        for j in range(U - 1 if not cg_given else 0):
            hx = cg[n, j, 0] + c[n, j] * coup[n, j, C_XF]
            hy = cg[n, j, 1] + s[n, j] * coup[n, j, C_XF]
            cg[n, j + 1, 0] = hx - c[n, j + 1] * coup[n, j, C_XR]
            cg[n, j + 1, 1] = hy - s[n, j + 1] * coup[n, j, C_XR]
        for i in range(U):
            for out, x in ((front, unit[n, i, U_XF]), (rear, unit[n, i, U_XR])):
                out[n, i, 0] = c[n, i] * x + cg[n, i, 0]
                out[n, i, 1] = s[n, i] * x + cg[n, i, 1]
        for j in range(C):
            x = coup[n, j, C_XF]
            hitch[n, j, 0] = c[n, j] * x + cg[n, j, 0]
            hitch[n, j, 1] = s[n, j] * x + cg[n, j, 1]
        for a in range(axle_unit.shape[0]):
            i = axle_unit[a]
            x = axle[n, a, A_X]
            axles[n, a, 0] = c[n, i] * x + cg[n, i, 0]
            axles[n, a, 1] = s[n, i] * x + cg[n, i, 1]


def geometry(state: State, params: Params) -> dict:
    """World positions (N, ..., 2) of CGs, front/rear ends, hitch points and axle centres."""
    N, U = state.yaw.shape
    C, A = params.n_couplings, params.n_axles
    spatial_cg = isinstance(state, SpatialState) and state.xyz is not None
    geo = {"cg": np.ascontiguousarray(state.xyz[:, :, :2]) if spatial_cg else np.empty((N, U, 2)),
           "front": np.empty((N, U, 2)), "rear": np.empty((N, U, 2)),
           "hitch": np.empty((N, C, 2)), "axle": np.empty((N, A, 2))}
    _geometry_kernel(np.ascontiguousarray(state.pos), np.cos(state.yaw), np.sin(state.yaw), params.unit, params.axle,
                     params.coup, params.axle_unit, geo["cg"], geo["front"], geo["rear"], geo["hitch"], geo["axle"],
                     spatial_cg)
    return geo


def articulation(state: State) -> np.ndarray:
    """Articulation angle of each coupling, yaw of the leading unit minus the trailing, wrapped (N, C)."""
    return wrap_angle(state.yaw[:, :-1] - state.yaw[:, 1:])


__all__ = ["State", "SpatialState", "Inputs", "Params", "build_params", "initial_state", "step", "static_loads", "geometry",
           "articulation", "unit_positions", "pose_from_rear", "NonFiniteStateError", "TippedOverError", "DEFAULT_DT", "DEFAULT_SUBSTEPS", "MODELS",
           "T_FX", "T_FY", "T_SLIP", "T_ALPHA", "T_FZQS", "T_FZ", "G"]
