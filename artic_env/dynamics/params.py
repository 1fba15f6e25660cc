"""Batched, SI-unit parameter arrays built from :class:`~artic_env.vehicles.Vehicle` descriptions.

All environments of one batch share the vehicle's topology (units, axles, couplings); every number
may differ per environment (mass, load, inertia, friction, ...: domain randomisation). Arrays have
the environment index as first axis.

Packed rows
-----------
Each kind of packed row (``unit``, ``axle``, ``coup``, ``misc``, the spatial model's ``sunit`` and
``swheel``, the support solver ``usup``) is declared once, as a :class:`RowLayout`: an ordered table of
:class:`Field` (name, SI unit, default, and the vehicle-schema field it comes from). From that table
follow the index constants (``U_*``, ``A_*``, ``C_*``, ``M_*``, ``SU_*``, ``SW_*``, ``SUP_*``: the field
name in capitals behind the layout's prefix), which the numba kernels read as compile-time constants;
the row width (``NU``, ``NA``, ``NC``, ``NM``, ``NSU``, ``NSW``, ``NSUP``); and the row filling
(:meth:`RowLayout.pack` takes each field from its schema source, or from an explicit value for a
derived field, or its default, and refuses unknown or missing names). Code outside the kernels reads
a field by name: ``params.axle_field("tbmax")`` is the (N, A) array of every brake's capacity.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields as dc_fields

import numpy as np

from ..vehicles import Vehicle, axle_groups

G = 9.81


@dataclass(frozen=True)
class Field:
    """One column of a packed row.

    ``source`` is where :meth:`RowLayout.pack` takes the value from: ``"obj.attr"`` reads attribute
    ``attr`` of the source object ``obj`` (e.g. ``"axle.x_m"``: the vehicle schema's ``Axle.x_m``);
    ``"derived: ..."`` says how the builder computes it (the builder passes the value); ``"default"``
    takes ``default`` unless the builder passes a value."""

    name: str
    unit: str
    source: str
    doc: str = ""
    default: float | None = None

    @property
    def attr(self) -> tuple[str, str] | None:
        if self.source.startswith(("derived", "default")):
            return None
        obj, _, attr = self.source.partition(".")
        return obj, attr


class RowLayout:
    """An ordered table of :class:`Field` for one kind of packed row: indices, width, filling."""

    def __init__(self, kind: str, prefix: str, width_name: str, fields: tuple[Field, ...]):
        names = [f.name for f in fields]
        if len(set(names)) != len(names):
            raise ValueError(f"{kind} row: duplicate field names")
        self.kind, self.prefix, self.width_name, self.fields = kind, prefix, width_name, tuple(fields)
        self._index = {n: i for i, n in enumerate(names)}

    @property
    def width(self) -> int:
        return len(self.fields)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    def index(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"{self.kind} row has no field {name!r}; fields: {', '.join(self.names)}") from None

    def constant(self, name: str) -> str:
        """The module constant naming the index of field ``name`` (``"tbmax"`` -> ``"A_TBMAX"``)."""
        return self.prefix + name.upper()

    def constants(self) -> dict[str, int]:
        out = {self.constant(f.name): i for i, f in enumerate(self.fields)}
        out[self.width_name] = self.width
        return out

    def pack(self, sources: dict | None = None, **values) -> np.ndarray:
        """One row: each field from ``values`` if given there, else from its schema source in ``sources``
        (``{"axle": axle, "tyre": tyre, ...}``), else its default. Unknown names and fields left without a
        value raise."""
        unknown = set(values) - set(self._index)
        if unknown:
            raise KeyError(f"{self.kind} row has no field(s) {sorted(unknown)}")
        row = np.empty(self.width)
        for i, f in enumerate(self.fields):
            if f.name in values:
                v = values[f.name]
            elif f.attr is not None and sources is not None and f.attr[0] in sources:
                v = getattr(sources[f.attr[0]], f.attr[1])
            elif f.default is not None:
                v = f.default
            else:
                raise ValueError(f"{self.kind} row: no value for field {f.name!r} ({f.source})")
            row[i] = float(v)
        return row

    def describe(self) -> str:
        """The table as text (name, unit, default, source)."""
        return "\n".join(f"{self.constant(f.name):12s} {f.unit:10s} {'' if f.default is None else f.default!s:8s} "
                         f"{f.source}" for f in self.fields)


UNIT_ROW = RowLayout("unit", "U_", "NU", (
    Field("m", "kg", "unit.mass_kg"),
    Field("ms", "kg", "unit.sprung_mass_kg"),
    Field("izz", "kg m^2", "unit.yaw_inertia_kgm2"),
    Field("ixx", "kg m^2", "derived: roll_inertia_kgm2 + m_s h_s^2", "sprung roll inertia about the roll axis"),
    Field("ixz", "kg m^2", "unit.roll_yaw_product_kgm2"),
    Field("h", "m", "unit.cg_height_m"),
    Field("hs", "m", "derived: cg_height_m - roll_centre_height_m", "CG height above the roll axis"),
    Field("hrc", "m", "unit.roll_centre_height_m"),
    Field("croll", "N m s/rad", "unit.roll_damping_Nms_per_rad"),
    Field("kroll", "N m/rad", "unit.roll_stiffness_Nm_per_rad", "sum of the axles' roll stiffnesses"),
    Field("xf", "m", "unit.front_x_m"),
    Field("xr", "m", "unit.rear_x_m"),
    Field("w", "m", "unit.width_m"),
))

AXLE_ROW = RowLayout("axle", "A_", "NA", (  # per axle; forces and torques per side
    Field("x", "m", "axle.x_m"),
    Field("ht", "m", "derived: track_m / 2", "half track"),
    Field("r", "m", "tyre.radius_m"),
    Field("iw", "kg m^2", "derived: wheel_inertia_kgm2 * tyres_per_side", "spin inertia of one side"),
    Field("tbmax", "N m", "axle.brake_torque_max_Nm", "brake capacity of one side"),
    Field("ca", "1/rad", "tyre.cornering_coeff_per_rad"),
    Field("cs", "1", "tyre.longitudinal_coeff"),
    Field("kroll", "N m/rad", "axle.roll_stiffness_Nm_per_rad"),
    Field("hrc", "m", "derived: roll_centre_height_m, else the unit's"),
    Field("smax", "rad", "derived: radians(steer_max_deg)", "0: not steerable"),
    Field("srate", "rad/s", "derived: radians(steer_rate_max_dps)"),
    Field("ackl", "m", "derived: |x - mean x of the fixed axles| if ackermann else 0", "Ackermann wheelbase"),
    Field("drive", "1", "derived: 0.5 / number of driven axles if driven else 0", "share of the drive torque per side"),
    Field("xs", "m", "derived: centre of the axle's load-sharing group", "support position of the load solver"),
    Field("nt", "1", "axle.tyres_per_side"),
))

COUPLING_ROW = RowLayout("coupling", "C_", "NC", (
    Field("xf", "m", "coupling.front_x_m", "joint on the leading unit"),
    Field("xr", "m", "coupling.rear_x_m", "joint on the trailing unit"),
    Field("z", "m", "coupling.height_m"),
    Field("kroll", "N m/rad", "coupling.roll_stiffness_Nm_per_rad"),
    Field("vert", "1", "derived: 1 if carries_load else 0", "the yaw-roll model's joint carries vertical load"),
    # the spatial model's joint carries vertical force (a fifth wheel or ball; a drawbar only when the trailing
    # unit has a single axle position and needs it for pitch)
    Field("svert", "1", "derived: carries_load or one axle position on the trailing unit"),
    # contact between the two units (artic_env.dynamics.contact)
    Field("limit", "rad", "derived: radians(articulation_limit_deg), else where the body outlines meet",
          "|articulation| at which the contact moment starts"),
    Field("kcontact", "N m/rad", "derived: I_c (2 pi CONTACT_HZ)^2", "contact stiffness"),
    Field("ccontact", "N m s/rad", "derived: 2 CONTACT_DAMPING_RATIO I_c 2 pi CONTACT_HZ", "contact damping"),
    Field("icontact", "kg m^2", "derived: inertia I_c of the articulation under the contact couple, at the limit",
          "bounds k <= I_c / h^2 and c <= I_c / h at the substep h (stability)"),
))

MISC_ROW = RowLayout("misc", "M_", "NM", (  # per environment
    Field("grade", "rad", "default", "road grade, positive uphill", 0.0),
    Field("camber", "rad", "default", "road camber, positive falling to the right", 0.0),
    Field("vlow", "m/s", "default", "slip denominators never fall below this (low-speed regularisation)", 0.5),
    Field("taufz", "s", "default", "lag of the normal loads behind their quasi-static values", 0.02),
    Field("maxdrive", "N m", "vehicle.max_drive_torque_Nm"),
    Field("maxpower", "W", "vehicle.max_drive_power_W"),
))

# spatial model (seed 000): body inertia per unit, suspension per wheel side
SPATIAL_UNIT_ROW = RowLayout("spatial unit", "SU_", "NSU", (
    Field("ixx", "kg m^2", "derived: roll_inertia_kgm2 + unsprung parallel-axis terms"),
    Field("iyy", "kg m^2", "derived: pitch_inertia_kgm2 (else yaw) + parallel-axis terms"),
    Field("izz", "kg m^2", "unit.yaw_inertia_kgm2"),
    Field("ixz", "kg m^2", "unit.roll_yaw_product_kgm2"),
    Field("h", "m", "derived: (m_s h + m_u r_w) / m", "height of the body's CG (sprung and unsprung mass)"),
))
SPATIAL_WHEEL_ROW = RowLayout("spatial wheel", "SW_", "NSW", (
    Field("k", "N/m", "derived: spring_N_per_m, else 2 K_axle / T^2"),
    Field("b", "N s/m", "derived: damper_Ns_per_m, else 2 C_unit / sum T^2"),
    Field("f0", "N", "derived: static wheel load", "spring preload"),
    Field("zs", "m", "derived: r_w - body CG height", "strut attachment z in the body frame"),
))
# vertical-support solver per unit (see _support_rows)
SUPPORT_ROW = RowLayout("support", "SUP_", "NSUP", (
    Field("i00", "1", "derived: inverse of the support compliance system"),
    Field("i01", "1/m", "derived"),
    Field("i11", "1/m^2", "derived"),
    Field("n", "1", "derived: number of supports"),
    Field("one", "1", "derived: 1 if all supports sit at one x (only the vertical balance), else 0"),
))

LAYOUTS = (UNIT_ROW, AXLE_ROW, COUPLING_ROW, MISC_ROW, SPATIAL_UNIT_ROW, SPATIAL_WHEEL_ROW, SUPPORT_ROW)
for _layout in LAYOUTS:  # U_M, ..., NU, A_X, ..., NA, ...: generated from the tables above
    globals().update(_layout.constants())
del _layout

TYRE_MODELS = {"brush": 0, "linear": 1}
MODELS = ("yaw-roll", "spatial")

DEFAULT_V_LOW = MISC_ROW.fields[MISC_ROW.index("vlow")].default  # m/s
DEFAULT_TAU_FZ = MISC_ROW.fields[MISC_ROW.index("taufz")].default  # s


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
    usup: np.ndarray  # (N, U, NSUP) vertical-support solver per unit (SUPPORT_ROW)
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
        return self.unit_field("m").sum(axis=1)

    # named access to the packed rows (views: writing to them writes the parameters)
    def unit_field(self, name: str) -> np.ndarray:
        """(N, U) values of unit-row field ``name`` (see ``UNIT_ROW.describe()``), e.g. ``"m"``, ``"xr"``."""
        return self.unit[..., UNIT_ROW.index(name)]

    def axle_field(self, name: str) -> np.ndarray:
        """(N, A) values of axle-row field ``name`` (``AXLE_ROW``), e.g. ``"tbmax"``, ``"r"``, ``"smax"``."""
        return self.axle[..., AXLE_ROW.index(name)]

    def coupling_field(self, name: str) -> np.ndarray:
        """(N, C) values of coupling-row field ``name`` (``COUPLING_ROW``), e.g. ``"xf"``, ``"xr"``."""
        return self.coup[..., COUPLING_ROW.index(name)]

    def misc_field(self, name: str) -> np.ndarray:
        """(N,) values of per-environment field ``name`` (``MISC_ROW``), e.g. ``"maxdrive"``."""
        return self.misc[..., MISC_ROW.index(name)]

    def copy(self) -> "Params":
        kw = {f.name: getattr(self, f.name) for f in dc_fields(self)}
        for name in ("unit", "axle", "coup", "mu", "misc", "uminv", "usup", "sunit", "siinv", "swheel"):
            kw[name] = kw[name].copy()
        kw["vehicles"] = list(self.vehicles)
        return Params(**kw)

    def take(self, idx) -> "Params":
        """Environments ``idx`` (indices) as parameters of their own (copies of their rows)."""
        idx = np.asarray(idx, dtype=np.int64)
        kw = {f.name: getattr(self, f.name) for f in dc_fields(self)}
        for name in ("unit", "axle", "coup", "mu", "misc", "uminv", "usup", "sunit", "siinv", "swheel"):
            if kw[name] is not None:
                kw[name] = kw[name][idx]
        kw["vehicles"] = [self.vehicles[i] for i in idx] if self.vehicles else []
        return Params(**kw)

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


def check_mu(mu: np.ndarray) -> None:
    """ValueError unless every friction value is finite and within 0.05..1.5."""
    _check_mu(mu)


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
        unit[i] = UNIT_ROW.pack({"unit": u}, ixx=ixx_axis, hs=hs)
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
            rows.append(AXLE_ROW.pack({"axle": a, "tyre": t}, ht=0.5 * a.track_m,
                                      iw=t.wheel_inertia_kgm2 * a.tyres_per_side, hrc=rc,
                                      smax=math.radians(a.steer_max_deg), srate=math.radians(a.steer_rate_max_dps),
                                      ackl=ack, drive=(0.5 / n_driven) if a.driven else 0.0, xs=centre[k]))
    return np.array(rows, dtype=float).reshape(-1, NA)


def _coupling_rows(v: Vehicle) -> np.ndarray:
    from . import contact
    limits = contact.articulation_limits(v)
    rows = []
    for j, c in enumerate(v.couplings):
        ic = contact.contact_inertia(v, j, limits[j])
        k, b = contact.contact_stiffness_damping(v, j, inertia=ic)
        rows.append(COUPLING_ROW.pack(
            {"coupling": c}, vert=1.0 if c.carries_load else 0.0,
            svert=1.0 if (c.carries_load or len({a.x_m for a in v.units[j + 1].axles}) < 2) else 0.0,
            limit=limits[j], kcontact=k, ccontact=b, icontact=ic))
    return np.array(rows, dtype=float).reshape(-1, NC)


def _support_rows(v: Vehicle, axle: np.ndarray, axle_unit: np.ndarray, coup: np.ndarray) -> np.ndarray:
    """Per unit, the inverse of the 2x2 compliance system that spreads a vertical load P and a pitch
    moment Q over the supports (axles at their group centre, weight 1 each; the front coupling when it
    carries load, weight 1): F_e = alpha + beta * xs_e with sum F_e = P and sum xs_e F_e = Q."""
    out = np.zeros((v.n_units, NSUP))
    for i in range(v.n_units):
        xs = list(axle[axle_unit == i, A_XS])
        if i > 0 and coup[i - 1, C_VERT] > 0:
            xs.append(coup[i - 1, C_XR])
        xs = np.array(xs)
        n = len(xs)
        S = np.array([[n, xs.sum()], [xs.sum(), (xs ** 2).sum()]])
        if np.ptp(xs) < 1e-6:  # one support location: only the vertical balance
            out[i] = SUPPORT_ROW.pack(i00=1.0 / n, i01=0.0, i11=0.0, n=n, one=1.0)
        else:
            Si = np.linalg.inv(S)
            out[i] = SUPPORT_ROW.pack(i00=Si[0, 0], i01=Si[0, 1], i11=Si[1, 1], n=n, one=0.0)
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
        sunit[i] = SPATIAL_UNIT_ROW.pack({"unit": u}, ixx=ixx, iyy=iyy, h=hb)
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
        coup = _coupling_rows(v)
        units.append(unit); axles.append(axle); coups.append(coup); uminvs.append(uminv)
        usups.append(_support_rows(v, axle, axle_unit, coup))
        su, si, sw = _spatial_rows(v, axle) if model == "spatial" else _no_spatial_rows(v)
        sunits.append(su); siinvs.append(si); swheels.append(sw)
    N = len(vehicles)
    misc = np.stack([MISC_ROW.pack({"vehicle": v}, grade=grade_rad, camber=camber_rad, vlow=v_low, taufz=tau_fz)
                     for v in vehicles])
    fcv = np.array([0] + [1 if c.carries_load else 0 for c in v0.couplings], dtype=np.int64)
    p = Params(vehicle=v0, unit=np.stack(units), axle=np.stack(axles), coup=np.stack(coups),
               mu=np.zeros((N, v0.n_axles, 2)), misc=misc, uminv=np.stack(uminvs), usup=np.stack(usups),
               axle_unit=axle_unit, front_coupling_vert=fcv, tyre_model=TYRE_MODELS[v0.tyre_model],
               vehicles=list(vehicles), model=model, sunit=np.stack(sunits), siinv=np.stack(siinvs),
               swheel=np.stack(swheels))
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
            if q.usup[n, i, SUP_ONE] > 0 and p.coup[n, i - 1, C_SVERT] == 0 and np.ptp(p.axle[n, ax_i, A_X]) > 1e-6:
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
