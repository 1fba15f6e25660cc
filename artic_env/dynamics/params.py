"""Batched, SI-unit parameter arrays built from :class:`~artic_env.vehicles.Vehicle` descriptions.

All environments of one batch share the vehicle's topology (units, axles, couplings); every number
may differ per environment (mass, load, inertia, friction, ...: domain randomisation). Arrays have
the environment index as first axis. Field indices are the module constants ``U_*``, ``A_*``,
``C_*`` and ``M_*``; the numba kernels read them as compile-time constants.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..vehicles import Vehicle, axle_groups

G = 9.81

# unit fields
U_M, U_MS, U_IZZ, U_IXX, U_IXZ, U_H, U_HS, U_HRC, U_CROLL, U_KROLL, U_XF, U_XR, U_W = range(13)
NU = 13
# axle fields (per axle; forces and torques per side)
(A_X, A_HT, A_R, A_IW, A_TBMAX, A_CA, A_CS, A_KROLL, A_HRC, A_SMAX, A_SRATE, A_ACKL, A_DRIVE,
 A_XS, A_NT) = range(15)
NA = 15
# coupling fields
C_XF, C_XR, C_Z, C_KROLL, C_VERT, C_SVERT = range(6)
NC = 6  # C_SVERT: the spatial model's joint carries vertical force (a fifth wheel or ball; a drawbar only
        # when the trailing unit has a single axle position and needs it for pitch)
# misc per environment
M_GRADE, M_CAMBER, M_VLOW, M_TAUFZ, M_MAXDRIVE, M_MAXPOWER = range(6)
NM = 6

# spatial model (seed 000): body inertia per unit, suspension per wheel side
SU_IXX, SU_IYY, SU_IZZ, SU_IXZ, SU_H = range(5)  # SU_H: height of the body's CG (sprung and unsprung mass)
NSU = 5
SW_K, SW_B, SW_F0, SW_ZS = range(4)  # spring N/m, damper N s/m, static spring force N, attachment z (body) m
NSW = 4

TYRE_MODELS = {"brush": 0, "linear": 1}
MODELS = ("yaw-roll", "spatial")

DEFAULT_V_LOW = 0.5  # m/s, slip denominators never fall below this (low-speed regularisation)
DEFAULT_TAU_FZ = 0.02  # s, lag of the normal loads behind their quasi-static values


@dataclass
class Params:
    """Batched parameters. Treat as immutable inside a step; ``assign`` swaps one environment's row."""

    vehicle: Vehicle
    unit: np.ndarray  # (N, U, NU)
    axle: np.ndarray  # (N, A, NA)
    coup: np.ndarray  # (N, C, NC)
    mu: np.ndarray  # (N, A, 2) road friction under each wheel (left, right)
    misc: np.ndarray  # (N, NM)
    uminv: np.ndarray  # (N, U, 4, 4) inverse of each unit's mass matrix
    usup: np.ndarray  # (N, U, 4) vertical-support solver per unit: [i00, i01, i11, n_supports]
    axle_unit: np.ndarray  # (A,) int64, unit of each axle
    front_coupling_vert: np.ndarray  # (U,) int64, 1 if the unit rests on its front coupling
    tyre_model: int = 0
    vehicles: list = field(default_factory=list)  # the Vehicle behind each environment row
    model: str = "yaw-roll"  # which dynamics model ``step`` runs: "yaw-roll" or "spatial"
    sunit: np.ndarray | None = None  # (N, U, NSU) spatial model: body inertia about the CG
    siinv: np.ndarray | None = None  # (N, U, 3, 3) its inverse
    swheel: np.ndarray | None = None  # (N, A, 2, NSW) spatial model: suspension per wheel side

    @property
    def n_envs(self) -> int:
        return self.unit.shape[0]

    @property
    def n_units(self) -> int:
        return self.unit.shape[1]

    @property
    def n_axles(self) -> int:
        return self.axle.shape[1]

    @property
    def n_couplings(self) -> int:
        return self.coup.shape[1]

    def total_mass(self) -> np.ndarray:
        return self.unit[:, :, U_M].sum(axis=1)

    def copy(self) -> "Params":
        return Params(self.vehicle, self.unit.copy(), self.axle.copy(), self.coup.copy(), self.mu.copy(),
                      self.misc.copy(), self.uminv.copy(), self.usup.copy(), self.axle_unit,
                      self.front_coupling_vert, self.tyre_model, list(self.vehicles), self.model,
                      self.sunit.copy(), self.siinv.copy(), self.swheel.copy())

    def assign(self, i: int, other: "Params", j: int = 0) -> None:
        """Copy environment row ``j`` of ``other`` (same topology) into row ``i`` of this batch."""
        if other.unit.shape[1:] != self.unit.shape[1:] or other.axle.shape[1:] != self.axle.shape[1:]:
            raise ValueError("assign: the two parameter sets have different vehicle topologies")
        if other.model != self.model:
            raise ValueError(f"assign: model {other.model!r} into a batch of model {self.model!r}")
        for name in ("unit", "axle", "coup", "mu", "misc", "uminv", "usup", "sunit", "siinv", "swheel"):
            getattr(self, name)[i] = getattr(other, name)[j]
        if self.vehicles:
            self.vehicles[i] = other.vehicles[j] if other.vehicles else other.vehicle

    def with_mu(self, mu) -> "Params":
        """A copy with road friction ``mu``: scalar, (N,), (N, A) or (N, A, 2)."""
        p = self.copy()
        p.mu[:] = _mu_array(mu, p.mu.shape)
        _check_mu(p.mu)
        return p

    def with_road(self, grade_rad=None, camber_rad=None) -> "Params":
        p = self.copy()
        if grade_rad is not None:
            p.misc[:, M_GRADE] = grade_rad
        if camber_rad is not None:
            p.misc[:, M_CAMBER] = camber_rad
        return p


def _check_mu(mu: np.ndarray) -> None:
    if not np.all(np.isfinite(mu)) or np.any(mu < 0.05) or np.any(mu > 1.5):
        bad = mu[~(np.isfinite(mu) & (mu >= 0.05) & (mu <= 1.5))]
        raise ValueError(f"road friction mu must be finite and within 0.05..1.5, got {bad[:5]}")


def _unit_rows(v: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    U = v.n_units
    unit = np.zeros((U, NU))
    uminv = np.zeros((U, 4, 4))
    for i, u in enumerate(v.units):
        hs = u.cg_height_m - u.roll_centre_height_m
        ixx_axis = u.roll_inertia_kgm2 + u.sprung_mass_kg * hs * hs
        unit[i] = [u.mass_kg, u.sprung_mass_kg, u.yaw_inertia_kgm2, ixx_axis, u.roll_yaw_product_kgm2,
                   u.cg_height_m, hs, u.roll_centre_height_m, u.roll_damping_Nms_per_rad,
                   u.roll_stiffness_Nm_per_rad, u.front_x_m, u.rear_x_m, u.width_m]
        M = np.array([[u.mass_kg, 0, 0, 0],
                      [0, u.mass_kg, 0, -u.sprung_mass_kg * hs],
                      [0, 0, u.yaw_inertia_kgm2, -u.roll_yaw_product_kgm2],
                      [0, -u.sprung_mass_kg * hs, -u.roll_yaw_product_kgm2, ixx_axis]])
        if np.linalg.cond(M) > 1e12:
            raise ValueError(f"{v.path}: units[{i}]: mass matrix is singular (check inertias and heights)")
        uminv[i] = np.linalg.inv(M)
    return unit, uminv


def _axle_rows(v: Vehicle) -> np.ndarray:
    rows = []
    for i, u in enumerate(v.units):
        groups = axle_groups(u)
        centre = {}
        for g in groups:
            xc = float(np.mean([u.axles[k].x_m for k in g]))
            for k in g:
                centre[k] = xc
        fixed = [a.x_m for a in u.axles if not a.steerable]
        xref = float(np.mean(fixed)) if fixed else None
        n_driven = sum(1 for uu in v.units for a in uu.axles if a.driven)
        for k, a in enumerate(u.axles):
            t = v.tyres[a.tyre]
            ack = abs(a.x_m - xref) if (a.ackermann and xref is not None) else 0.0
            rc = a.roll_centre_height_m if a.roll_centre_height_m is not None else u.roll_centre_height_m
            rows.append([a.x_m, 0.5 * a.track_m, t.radius_m, t.wheel_inertia_kgm2 * a.tyres_per_side,
                         a.brake_torque_max_Nm, t.cornering_coeff_per_rad, t.longitudinal_coeff,
                         a.roll_stiffness_Nm_per_rad, rc, math.radians(a.steer_max_deg),
                         math.radians(a.steer_rate_max_dps), ack,
                         (0.5 / n_driven) if a.driven else 0.0, centre[k], a.tyres_per_side])
    return np.array(rows, dtype=float)


def _support_rows(v: Vehicle, axle: np.ndarray, axle_unit: np.ndarray, coup: np.ndarray) -> np.ndarray:
    """Per unit, the inverse of the 2x2 compliance system that spreads a vertical load P and a pitch
    moment Q over the supports (axles at their group centre, weight 1 each; the front coupling when it
    carries load, weight 1): F_e = alpha + beta * xs_e with sum F_e = P and sum xs_e F_e = Q."""
    out = np.zeros((v.n_units, 4))
    for i in range(v.n_units):
        xs = list(axle[axle_unit == i, A_XS])
        if i > 0 and coup[i - 1, C_VERT] > 0:
            xs.append(coup[i - 1, C_XR])
        xs = np.array(xs)
        n = len(xs)
        S = np.array([[n, xs.sum()], [xs.sum(), (xs ** 2).sum()]])
        if np.ptp(xs) < 1e-6:
            out[i] = [1.0 / n, 0.0, 0.0, -n]  # one support location: only the vertical balance
        else:
            Si = np.linalg.inv(S)
            out[i] = [Si[0, 0], Si[0, 1], Si[1, 1], n]
    return out


def _spatial_rows(v: Vehicle, axle: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Spatial-model rows: one rigid body per unit (seed 000 neglects unsprung masses; a truck's are
    lumped into the body at its wheel-centre height, so the body's CG sits at (m_s h + m_u r) / m and its
    roll and pitch inertias gain the parallel-axis terms), the inverse inertia, and per wheel side the
    spring, the damper and the attachment height (the wheel centre at the static ride height, so the strut
    deflection is 0 there). The static spring forces are filled in by :func:`build_params`."""
    U = v.n_units
    sunit = np.zeros((U, NSU))
    siinv = np.zeros((U, 3, 3))
    sw = np.zeros((v.n_axles, 2, NSW))
    g = 0
    for i, u in enumerate(v.units):
        rows = list(range(g, g + len(u.axles)))
        r_w = float(np.mean(axle[rows, A_R]))
        mu_ = u.mass_kg - u.sprung_mass_kg
        hb = (u.sprung_mass_kg * u.cg_height_m + mu_ * r_w) / u.mass_kg
        extra = u.sprung_mass_kg * (u.cg_height_m - hb) ** 2 + mu_ * (hb - r_w) ** 2
        iyy = (u.pitch_inertia_kgm2 if u.pitch_inertia_kgm2 is not None else u.yaw_inertia_kgm2) + extra
        ixx = u.roll_inertia_kgm2 + extra
        sunit[i] = [ixx, iyy, u.yaw_inertia_kgm2, u.roll_yaw_product_kgm2, hb]
        Ib = np.array([[ixx, 0.0, -u.roll_yaw_product_kgm2], [0.0, iyy, 0.0],
                       [-u.roll_yaw_product_kgm2, 0.0, u.yaw_inertia_kgm2]])
        if np.linalg.cond(Ib) > 1e12 or np.any(np.linalg.eigvalsh(Ib) <= 0):
            raise ValueError(f"{v.path}: units[{i}]: inertia tensor is not positive definite")
        siinv[i] = np.linalg.inv(Ib)
        sum_t2 = sum(a.track_m ** 2 for a in u.axles)
        for k, a in enumerate(u.axles):
            kk = a.spring_N_per_m
            if kk is None:
                if a.roll_stiffness_Nm_per_rad <= 0:
                    raise ValueError(f"{v.path}: units[{i}].axles[{k}]: the spatial model needs spring_N_per_m "
                                     "or a roll stiffness > 0 to derive it from")
                kk = 2.0 * a.roll_stiffness_Nm_per_rad / a.track_m ** 2
            bb = a.damper_Ns_per_m if a.damper_Ns_per_m is not None else 2.0 * u.roll_damping_Nms_per_rad / sum_t2
            sw[g, :, SW_K] = kk
            sw[g, :, SW_B] = bb
            sw[g, :, SW_ZS] = axle[g, A_R] - hb
            g += 1
    return sunit, siinv, sw


def build_params(vehicles: Vehicle | list[Vehicle], n_envs: int | None = None, mu: float | np.ndarray = 0.8,
                 grade_rad: float = 0.0, camber_rad: float = 0.0, v_low: float = DEFAULT_V_LOW,
                 tau_fz: float = DEFAULT_TAU_FZ, model: str = "yaw-roll") -> Params:
    """Stack one vehicle (repeated ``n_envs`` times) or a list of same-topology vehicles into Params.

    ``model`` selects the dynamics model that :func:`artic_env.dynamics.step` runs with these parameters."""
    if model not in MODELS:
        raise ValueError(f"unknown dynamics model {model!r}; available: {', '.join(MODELS)}")
    if isinstance(vehicles, Vehicle):
        vehicles = [vehicles] * (1 if n_envs is None else int(n_envs))
    elif n_envs is not None and n_envs != len(vehicles):
        raise ValueError(f"n_envs={n_envs} but {len(vehicles)} vehicles given")
    if len(vehicles) < 1:
        raise ValueError("need at least one environment")
    v0 = vehicles[0]
    sig = _topology(v0)
    units, axles, coups, uminvs, usups, sunits, siinvs, swheels = [], [], [], [], [], [], [], []
    axle_unit = np.array([i for i, u in enumerate(v0.units) for _ in u.axles], dtype=np.int64)
    for v in vehicles:
        if _topology(v) != sig:
            raise ValueError(f"all environments of a batch need the same vehicle topology: {v.name} differs "
                             f"from {v0.name}")
        unit, uminv = _unit_rows(v)
        axle = _axle_rows(v)
        coup = np.array([[c.front_x_m, c.rear_x_m, c.height_m, c.roll_stiffness_Nm_per_rad,
                          1.0 if c.carries_load else 0.0,
                          1.0 if (c.carries_load or len({a.x_m for a in v.units[j + 1].axles}) < 2) else 0.0]
                         for j, c in enumerate(v.couplings)], dtype=float).reshape(-1, NC)
        units.append(unit); axles.append(axle); coups.append(coup); uminvs.append(uminv)
        usups.append(_support_rows(v, axle, axle_unit, coup))
        su, si, sw = _spatial_rows(v, axle) if model == "spatial" else _no_spatial_rows(v)
        sunits.append(su); siinvs.append(si); swheels.append(sw)
    N = len(vehicles)
    misc = np.zeros((N, NM))
    misc[:, M_GRADE] = grade_rad
    misc[:, M_CAMBER] = camber_rad
    misc[:, M_VLOW] = v_low
    misc[:, M_TAUFZ] = tau_fz
    misc[:, M_MAXDRIVE] = [v.max_drive_torque_Nm for v in vehicles]
    misc[:, M_MAXPOWER] = [v.max_drive_power_W for v in vehicles]
    fcv = np.array([0] + [1 if c.carries_load else 0 for c in v0.couplings], dtype=np.int64)
    p = Params(v0, np.stack(units), np.stack(axles), np.stack(coups), np.zeros((N, v0.n_axles, 2)), misc,
               np.stack(uminvs), np.stack(usups), axle_unit, fcv, TYRE_MODELS[v0.tyre_model], list(vehicles),
               model, np.stack(sunits), np.stack(siinvs), np.stack(swheels))
    p.mu[:] = _mu_array(mu, p.mu.shape)
    _check_mu(p.mu)
    if model == "spatial":  # spring preloads: the static loads hold at the design ride height
        p.swheel[..., SW_F0] = _spatial_static_loads(p)
    return p


def _spatial_static_loads(p: Params) -> np.ndarray:
    """Static wheel loads for the spatial model's spring preloads. As :func:`static_loads`, except that a unit
    whose axles form one load-sharing group and which hangs on a drawbar (a dolly: its drawbar carries no
    vertical force) balances its pitch over its individual axles, as its springs do."""
    from . import static_loads
    q = p.copy()
    for n in range(p.n_envs):
        changed = False
        for i in range(1, p.n_units):
            ax_i = np.nonzero(p.axle_unit == i)[0]
            if q.usup[n, i, 3] < 0 and p.coup[n, i - 1, C_SVERT] == 0 and np.ptp(p.axle[n, ax_i, A_X]) > 1e-6:
                q.axle[n, ax_i, A_XS] = p.axle[n, ax_i, A_X]
                changed = True
        if changed:
            q.usup[n] = _support_rows(p.vehicles[n] if p.vehicles else p.vehicle, q.axle[n], p.axle_unit, q.coup[n])
    return static_loads(q)


def _no_spatial_rows(v: Vehicle):
    """Placeholder rows for a yaw-roll batch, which does not read them (and whose vehicle may lack springs)."""
    return np.zeros((v.n_units, NSU)), np.zeros((v.n_units, 3, 3)), np.zeros((v.n_axles, 2, NSW))


def _mu_array(mu, shape) -> np.ndarray:
    """Friction as (N, A, 2) from a scalar, (N,), (N, A) or (N, A, 2)."""
    m = np.asarray(mu, dtype=float)
    if m.ndim == 1:
        m = m[:, None, None]
    elif m.ndim == 2:
        m = m[:, :, None]
    return np.broadcast_to(m, shape)


def _topology(v: Vehicle):
    return (tuple(len(u.axles) for u in v.units), tuple(c.carries_load for c in v.couplings), v.tyre_model)
