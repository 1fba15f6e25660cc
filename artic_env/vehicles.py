"""Vehicle descriptions: the YAML schema, its validation, and conversion to batched parameters.

A combination is a chain of units (tractor or rigid truck first, then semitrailers, dollies,
B-trailers, full trailers) joined by couplings. Each YAML file in ``configs/vehicles/`` describes one
combination; every field carries its unit in its name (``mass_kg``, ``x_m``, ``steer_max_deg``).

Frames and signs (SI inside, ISO 8855-like): each unit has a body frame at its centre of gravity with
x forward, y to the left and z up. Positions along a unit (axles, couplings, ends) are x coordinates
in that frame, so axles behind the CG have negative ``x_m``. Roll is positive right side down.

Loading validates every field: an unknown key, a missing field or a non-physical value raises
:class:`VehicleConfigError`, whose message names the file, the field path and the reason.
"""
from __future__ import annotations

import copy
import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import yaml

from ._paths import CONFIG_DIR  # noqa: E402  (configs/ of the checkout or the wheel)
VEHICLE_DIR = CONFIG_DIR / "vehicles"

UNIT_KINDS = ("tractor", "truck", "car", "semitrailer", "b-trailer", "dolly", "full-trailer", "trailer")
COUPLING_KINDS = ("fifth-wheel", "drawbar", "ball")


class VehicleConfigError(ValueError):
    """A vehicle file is malformed: the message names the file, the field and the reason."""


@dataclass(frozen=True)
class Tyre:
    """One tyre type. Stiffnesses are normalised by the tyre's normal load (brush-model scaling)."""

    radius_m: float
    wheel_inertia_kgm2: float  # spin inertia of one wheel with its tyre
    cornering_coeff_per_rad: float  # C_alpha / Fz
    longitudinal_coeff: float  # C_s / Fz (per unit slip)


@dataclass(frozen=True)
class Axle:
    x_m: float  # position along the unit, from its CG (forward positive)
    track_m: float
    tyre: str
    tyres_per_side: int = 1
    steer_max_deg: float = 0.0  # 0: not steerable
    steer_rate_max_dps: float = 0.0  # road-wheel steer rate limit, deg/s
    ackermann: bool = False  # left/right angles from Ackermann geometry (seed 000 eq 5)
    driven: bool = False
    brake_torque_max_Nm: float = 0.0  # per side (all tyres of that side together)
    roll_stiffness_Nm_per_rad: float = 0.0  # suspension roll stiffness of this axle (seed 001 eq 22)
    roll_centre_height_m: float | None = None  # defaults to the unit's roll-centre height
    group: str | None = None  # axles of one group share load equally; default: by spacing
    # spatial model only (seed 000 eqs 13-14): spring and damper per side (all tyres of the side together).
    # When absent they follow from the roll data: k = 2 K_axle / T^2 (so that k T^2 / 2 is the axle's roll
    # stiffness) and b = 2 C_unit / sum(T^2) over the unit's axles (the unit's roll damping).
    spring_N_per_m: float | None = None
    damper_Ns_per_m: float | None = None

    @property
    def steerable(self) -> bool:
        return self.steer_max_deg > 0.0


@dataclass(frozen=True)
class Unladen:
    """The unit without its payload (same CG x position; the payload is assumed centred there)."""

    mass_kg: float
    sprung_mass_kg: float
    yaw_inertia_kgm2: float
    roll_inertia_kgm2: float
    cg_height_m: float


@dataclass(frozen=True)
class Unit:
    name: str
    kind: str
    mass_kg: float
    sprung_mass_kg: float
    yaw_inertia_kgm2: float  # about the vertical axis through the CG, whole unit
    roll_inertia_kgm2: float  # sprung mass about its own CG (x axis)
    cg_height_m: float
    roll_centre_height_m: float
    roll_damping_Nms_per_rad: float
    front_x_m: float  # front end of the body, from the CG (>= 0)
    rear_x_m: float  # rear end of the body (the follow point), from the CG (<= 0)
    width_m: float
    axles: tuple[Axle, ...]
    roll_yaw_product_kgm2: float = 0.0  # I_xz of the sprung mass; 0 for a body symmetric fore and aft
    unladen: Unladen | None = None  # optional: the unit without payload, for load randomisation
    pitch_inertia_kgm2: float | None = None  # spatial model only; default: the yaw inertia (Iyy ~ Izz)

    @property
    def roll_stiffness_Nm_per_rad(self) -> float:
        return float(sum(a.roll_stiffness_Nm_per_rad for a in self.axles))


@dataclass(frozen=True)
class Coupling:
    """Coupling j joins unit j (leading) and unit j + 1 (trailing)."""

    kind: str  # fifth-wheel (carries load, couples roll), ball (carries load) or drawbar (neither)
    front_x_m: float  # on the leading unit, from its CG
    rear_x_m: float  # on the trailing unit, from its CG
    height_m: float
    roll_stiffness_Nm_per_rad: float = 0.0
    # where the two bodies meet: |articulation| at which the contact moment starts (0 < limit <= 180 deg);
    # default: derived from the units' body outlines and the coupling positions (artic_env.dynamics.contact)
    articulation_limit_deg: float | None = None

    @property
    def carries_load(self) -> bool:
        return self.kind in ("fifth-wheel", "ball")


@dataclass(frozen=True)
class Vehicle:
    name: str
    description: str
    source: str
    tyres: Mapping[str, Tyre]
    units: tuple[Unit, ...]
    couplings: tuple[Coupling, ...]
    max_drive_torque_Nm: float  # total at the driven wheels
    max_drive_power_W: float  # total at the driven wheels: the torque falls as P / omega at speed
    tyre_model: str = "brush"  # brush (Fancher/Dugoff combined slip) or linear
    path: str = "<dict>"

    # -- derived structure -------------------------------------------------------------
    @property
    def n_units(self) -> int:
        return len(self.units)

    @property
    def n_axles(self) -> int:
        return sum(len(u.axles) for u in self.units)

    @property
    def axle_list(self) -> list[tuple[int, int, Axle]]:
        """(unit index, axle index within unit, axle) for every axle, front of the chain first."""
        return [(i, k, a) for i, u in enumerate(self.units) for k, a in enumerate(u.axles)]

    @property
    def total_mass_kg(self) -> float:
        return float(sum(u.mass_kg for u in self.units))

    def steerable_axles(self) -> list[int]:
        """Global indices of steerable axles."""
        return [g for g, (_, _, a) in enumerate(self.axle_list) if a.steerable]

    def with_load(self, fraction: float) -> "Vehicle":
        """The combination with each unit that has ``unladen`` data carrying ``fraction`` (0 = empty,
        1 = as described) of its payload. Masses and inertias interpolate linearly (a payload of uniform
        density scaled in mass); the CG height is the mass-weighted mean of the empty unit's and the
        payload's."""
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"load fraction must be within 0..1, got {fraction}")
        units = []
        for u in self.units:
            e = u.unladen
            if e is None or fraction == 1.0:
                units.append(u)
                continue
            mp = u.mass_kg - e.mass_kg
            hp = (u.mass_kg * u.cg_height_m - e.mass_kg * e.cg_height_m) / mp if mp > 0 else u.cg_height_m
            m = e.mass_kg + fraction * mp
            lerp = lambda a, b: a + fraction * (b - a)  # noqa: E731
            iyy = None if u.pitch_inertia_kgm2 is None else \
                u.pitch_inertia_kgm2 * lerp(e.yaw_inertia_kgm2, u.yaw_inertia_kgm2) / u.yaw_inertia_kgm2
            units.append(dataclasses.replace(
                u, mass_kg=m, pitch_inertia_kgm2=iyy, sprung_mass_kg=lerp(e.sprung_mass_kg, u.sprung_mass_kg),
                yaw_inertia_kgm2=lerp(e.yaw_inertia_kgm2, u.yaw_inertia_kgm2),
                roll_inertia_kgm2=lerp(e.roll_inertia_kgm2, u.roll_inertia_kgm2),
                cg_height_m=(e.mass_kg * e.cg_height_m + fraction * mp * hp) / m))
        return dataclasses.replace(self, units=tuple(units))

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d.pop("path")
        d["tyres"] = {k: dataclasses.asdict(v) for k, v in self.tyres.items()}
        return d


# ---------------------------------------------------------------------------------------
# Loading and validation
# ---------------------------------------------------------------------------------------
_TOP_KEYS = {"name", "description", "source", "tyres", "units", "couplings", "max_drive_torque_Nm",
             "max_drive_power_W", "tyre_model"}

# Geometry tolerances of the load-time checks (documented in docs/vehicles.md).
GEOMETRY_TOL_M = 0.05  # axles and fifth wheels may sit this far beyond their body's ends
HITCH_OVERHANG_MAX_M = 1.0  # a ball or drawbar hitch may stick out this far behind the leading unit's rear end
TONGUE_MAX_M = 6.0  # a ball or drawbar eye may sit this far ahead of the trailing unit's front end
SINGLE_SUPPORT_TOL_M = 0.05  # a unit on one support line needs its CG this close above it


@dataclass(frozen=True)
class FieldSpec:
    """One field of the vehicle file: what docs/vehicles.md lists and what loading enforces."""

    name: str
    type: str  # number, integer, boolean, string, choice, mapping, list
    unit: str
    meaning: str
    required: bool = True
    default: Any = None  # shown when not required ("-": derived, see meaning)
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    choices: tuple = ()

    def range_text(self) -> str:
        """The allowed values as docs/vehicles.md shows them: [a, b], (a, b], > a, >= a, <= b or choices."""
        def g(x: float) -> str:
            return f"{x:g}".replace("e+0", "e").replace("e+", "e")
        if self.choices:
            return " | ".join(str(c) for c in self.choices)
        if self.lo is not None and self.hi is not None:
            return f"{'(' if self.lo_open else '['}{g(self.lo)}, {g(self.hi)}]"
        if self.lo is not None:
            return f"{'>' if self.lo_open else '>='} {g(self.lo)}"
        if self.hi is not None:
            return f"<= {g(self.hi)}"
        return ""


def _F(name, type_, unit, meaning, *, default=dataclasses.MISSING, **kw) -> FieldSpec:
    if default is dataclasses.MISSING:
        return FieldSpec(name, type_, unit, meaning, **kw)
    return FieldSpec(name, type_, unit, meaning, required=False, default=default, **kw)


SCHEMA: dict[str, tuple[FieldSpec, ...]] = {
    "vehicle": (
        _F("name", "string", "", "name of the combination (`artic list`, summaries)"),
        _F("description", "string", "", "free text shown by `artic describe`", default=""),
        _F("source", "string", "", "where every number comes from (paper, table, data sheet, or how it was chosen)"),
        _F("tyres", "mapping", "", "tyre types by name: name -> tyre (below); axles refer to them by name"),
        _F("units", "list", "", "the units front to rear: the lead unit (tractor, truck or car) first"),
        _F("couplings", "list", "", "one coupling per pair of consecutive units (`[]` for a single unit); "
                                    "coupling j joins unit j and unit j + 1"),
        _F("max_drive_torque_Nm", "number", "N m", "total drive torque at the driven wheels", lo=0.0, lo_open=True,
           hi=1e6),
        _F("max_drive_power_W", "number", "W", "total drive power at the driven wheels (the torque falls as "
                                              "P / omega at speed)", lo=0.0, lo_open=True, hi=5e6),
        _F("tyre_model", "choice", "", "brush: combined-slip brush model (Dugoff form); linear: forces "
                                       "proportional to slip", default="brush", choices=("brush", "linear")),
    ),
    "tyre": (
        _F("radius_m", "number", "m", "rolling radius", lo=0.1, hi=2.0),
        _F("wheel_inertia_kgm2", "number", "kg m^2", "spin inertia of one wheel with its tyre", lo=0.0,
           lo_open=True, hi=500.0),
        _F("cornering_coeff_per_rad", "number", "1/rad", "cornering stiffness divided by the tyre's normal load "
                                                         "(about 7.4 for truck tyres)", lo=0.0, lo_open=True, hi=100.0),
        _F("longitudinal_coeff", "number", "1", "longitudinal slip stiffness divided by the tyre's normal load "
                                                "(per unit slip)", lo=0.0, lo_open=True, hi=200.0),
    ),
    "unit": (
        _F("name", "string", "", "name of the unit (`artic describe`, plots)"),
        _F("kind", "choice", "", "what the unit is (descriptive: the model follows from its axles and couplings)",
           choices=UNIT_KINDS),
        _F("mass_kg", "number", "kg", "total mass of the unit including its axles (laden, as described)", lo=0.0,
           lo_open=True, hi=2e5),
        _F("sprung_mass_kg", "number", "kg", "the part of the mass that rolls on the suspension; at most mass_kg",
           lo=0.0, hi=2e5),
        _F("yaw_inertia_kgm2", "number", "kg m^2", "whole unit about the vertical axis through its CG", lo=0.0,
           lo_open=True, hi=1e8),
        _F("roll_inertia_kgm2", "number", "kg m^2", "sprung mass about the longitudinal axis through its own CG",
           lo=0.0, lo_open=True, hi=1e8),
        _F("cg_height_m", "number", "m", "height of the CG above the ground at rest", lo=0.0, lo_open=True, hi=5.0),
        _F("roll_centre_height_m", "number", "m", "height of the roll axis above the ground (axles may override "
                                                  "it); at most cg_height_m", lo=0.0, hi=5.0),
        _F("roll_damping_Nms_per_rad", "number", "N m s/rad", "roll damping of the suspension, whole unit",
           lo=0.0, hi=1e9),
        _F("front_x_m", "number", "m", "front end of the body, from the CG (forward positive)", lo=0.0, hi=30.0),
        _F("rear_x_m", "number", "m", "rear end of the body from the CG (negative); the follow point of "
                                      "off-tracking", lo=-30.0, hi=0.0),
        _F("width_m", "number", "m", "body width (drawings, rendering)", lo=0.5, hi=4.0),
        _F("axles", "list", "", "the unit's axles front to rear (x_m strictly decreasing), at least one"),
        _F("roll_yaw_product_kgm2", "number", "kg m^2", "roll-yaw product of inertia I_xz of the sprung mass "
                                                        "(0 for a body symmetric fore and aft)", default=0.0,
           lo=-1e7, hi=1e7),
        _F("unladen", "mapping", "", "the unit without its payload (below), for load randomisation and "
                                     "`artic describe --unladen`", default="none"),
        _F("pitch_inertia_kgm2", "number", "kg m^2", "about the lateral axis (spatial model only); default: the "
                                                     "yaw inertia", default="-", lo=0.0, lo_open=True, hi=1e8),
    ),
    "axle": (
        _F("x_m", "number", "m", "position along the unit from its CG (forward positive)", lo=-30.0, hi=30.0),
        _F("track_m", "number", "m", "distance between the left and right wheel (dual tyres: their centres)",
           lo=0.5, hi=3.5),
        _F("tyre", "string", "", "a tyre name from `tyres`"),
        _F("tyres_per_side", "integer", "", "1 (single) or 2 (dual) tyres on each side", default=1, choices=(1, 2)),
        _F("steer_max_deg", "number", "deg", "road-wheel steer limit; 0: not steerable", default=0.0, lo=0.0,
           hi=90.0),
        _F("steer_rate_max_dps", "number", "deg/s", "road-wheel steer rate limit; > 0 on a steerable axle",
           default=0.0, lo=0.0, hi=3600.0),
        _F("ackermann", "boolean", "", "left and right angles from Ackermann geometry", default=False),
        _F("driven", "boolean", "", "the drive torque acts on this axle (the lead unit needs one)", default=False),
        _F("brake_torque_max_Nm", "number", "N m", "brake torque capacity per side (all tyres of that side)",
           default=0.0, lo=0.0, hi=1e6),
        _F("roll_stiffness_Nm_per_rad", "number", "N m/rad", "suspension roll stiffness of this axle",
           default=0.0, lo=0.0, hi=1e9),
        _F("roll_centre_height_m", "number", "m", "roll-centre height at this axle; default: the unit's",
           default="-", lo=0.0, hi=3.0),
        _F("group", "string", "", "axles with the same group name share load equally; default: consecutive "
                                  "axles closer than 1.9 m form a group", default="-"),
        _F("spring_N_per_m", "number", "N/m", "spring per side (spatial model); default: 2 K / T^2 from the "
                                              "axle's roll stiffness K and track T", default="-", lo=0.0,
           lo_open=True, hi=1e8),
        _F("damper_Ns_per_m", "number", "N s/m", "damper per side (spatial model); default: from the unit's roll "
                                                 "damping", default="-", lo=0.0, hi=1e7),
    ),
    "unladen": (
        _F("mass_kg", "number", "kg", "mass without payload; at most the unit's mass_kg", lo=0.0, lo_open=True),
        _F("sprung_mass_kg", "number", "kg", "sprung mass without payload; at most the unit's sprung_mass_kg and "
                                             "this mass_kg", lo=0.0),
        _F("yaw_inertia_kgm2", "number", "kg m^2", "yaw inertia without payload", lo=0.0, lo_open=True, hi=1e8),
        _F("roll_inertia_kgm2", "number", "kg m^2", "roll inertia without payload", lo=0.0, lo_open=True, hi=1e8),
        _F("cg_height_m", "number", "m", "CG height without payload; above the unit's roll_centre_height_m",
           hi=5.0),
    ),
    "coupling": (
        _F("kind", "choice", "", "fifth-wheel: a semitrailer's king pin on a turntable, carries vertical load and "
                                 "couples roll; ball: a tow ball, carries vertical load, free in roll; drawbar: a "
                                 "pin joint at the end of a drawbar, carries no vertical load (the trailing unit "
                                 "stands on its own axles)", choices=COUPLING_KINDS),
        _F("front_x_m", "number", "m", "position on the leading unit, from its CG (<= 0)", lo=-30.0, hi=30.0),
        _F("rear_x_m", "number", "m", "position on the trailing unit, from its CG (>= 0)", lo=-30.0, hi=30.0),
        _F("height_m", "number", "m", "height of the joint above the ground", lo=0.0, hi=3.0),
        _F("roll_stiffness_Nm_per_rad", "number", "N m/rad", "roll stiffness of a fifth wheel (> 0); 0 for a ball "
                                                             "or drawbar", default=0.0, lo=0.0, hi=1e10),
        _F("articulation_limit_deg", "number", "deg", "|articulation| where the two bodies meet and the contact "
                                                      "moment starts; default (null): derived from the units' body "
                                                      "outlines and the coupling positions", default=None, lo=0.0,
           lo_open=True, hi=180.0),
    ),
}

RULES: tuple[str, ...] = (
    "every key is known (a misspelt key is an error, not ignored); numbers are finite",
    "`couplings` has one entry fewer than `units`",
    "the lead unit has a steerable and a driven axle",
    "axles are listed front to rear (`x_m` strictly decreasing) and lie within the body "
    f"(`rear_x_m` - {GEOMETRY_TOL_M:g} m .. `front_x_m` + {GEOMETRY_TOL_M:g} m)",
    "a coupling sits behind the leading unit's CG (`front_x_m` <= 0) and ahead of the trailing unit's CG "
    "(`rear_x_m` >= 0)",
    f"a fifth wheel lies within both bodies (tolerance {GEOMETRY_TOL_M:g} m); a ball or drawbar hitch lies within "
    f"the leading unit's body or at most {HITCH_OVERHANG_MAX_M:g} m behind its rear end, and its eye within the "
    f"trailing unit's body or at most {TONGUE_MAX_M:g} m ahead of its front end (the tongue or drawbar)",
    "positive wheelbases: a trailing unit's coupling lies ahead of its front axle",
    "each unit stands: its CG lies between its front-most and rear-most support (axles, and the front coupling "
    "if that carries load); a unit on a single support line (one axle, or a drawbar unit whose axles "
    f"coincide) needs its CG within {SINGLE_SUPPORT_TOL_M:g} m of it. A drawbar carries no vertical load, so a "
    "single-axle trailer needs a ball or fifth wheel, or a second axle",
    "a fifth wheel has a roll stiffness > 0; a ball or drawbar has none",
    "a steerable axle (`steer_max_deg` > 0) has `steer_rate_max_dps` > 0",
    "`sprung_mass_kg` <= `mass_kg`; `roll_centre_height_m` <= `cg_height_m`; `unladen` values do not exceed "
    "the laden ones",
)


def _spec(section: str, key: str) -> FieldSpec:
    for f in SCHEMA[section]:
        if f.name == key:
            return f
    raise KeyError(f"{section}.{key} is not in vehicles.SCHEMA")


def _err(path: str, where: str, msg: str) -> VehicleConfigError:
    return VehicleConfigError(f"{path}: {where}: {msg}")


def _check_keys(d: Any, cls, path: str, where: str, extra: set[str] = frozenset()) -> None:
    if not isinstance(d, Mapping):
        raise _err(path, where, f"expected a mapping, got {type(d).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)} if cls is not None else {}
    allowed = set(fields) | set(extra)
    for k in d:
        if k not in allowed:
            raise _err(path, f"{where}.{k}" if where else k, f"unknown key (allowed: {', '.join(sorted(allowed))})")
    for name, f in fields.items():
        if name in extra:
            continue
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        if required and name not in d:
            raise _err(path, f"{where}.{name}" if where else name, "missing required field")


def _num(d: Mapping, key: str, path: str, where: str, *, lo: float | None = None, hi: float | None = None,
         lo_open: bool = False, default: Any = dataclasses.MISSING) -> float:
    w = f"{where}.{key}" if where else key
    if key not in d:
        if default is dataclasses.MISSING:
            raise _err(path, w, "missing required field")
        return default
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _err(path, w, f"expected a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise _err(path, w, f"must be finite, got {v}")
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise _err(path, w, f"must be {'>' if lo_open else '>='} {lo:g}, got {v:g}")
    if hi is not None and v > hi:
        raise _err(path, w, f"must be <= {hi:g}, got {v:g}")
    return v


def _sn(section: str, d: Mapping, key: str, path: str, where: str, *, lo: float | None = None,
        hi: float | None = None, optional: bool = False) -> float | None:
    """A number checked against its SCHEMA entry (``lo``/``hi`` tighten it with values from other fields);
    ``optional``: None when absent or null."""
    f = _spec(section, key)
    if optional and d.get(key) is None:
        return None
    lo_ = f.lo if lo is None else (lo if f.lo is None else max(lo, f.lo))
    hi_ = f.hi if hi is None else (hi if f.hi is None else min(hi, f.hi))
    default = dataclasses.MISSING if f.required else f.default
    return _num(d, key, path, where, lo=lo_, hi=hi_, lo_open=f.lo_open if lo is None else False, default=default)


def _bool(d: Mapping, key: str, path: str, where: str, default: bool) -> bool:
    v = d.get(key, default)
    if not isinstance(v, bool):
        raise _err(path, f"{where}.{key}", f"expected true or false, got {v!r}")
    return v


def _str(d: Mapping, key: str, path: str, where: str, choices=None, default: Any = dataclasses.MISSING) -> str:
    w = f"{where}.{key}" if where else key
    if key not in d:
        if default is dataclasses.MISSING:
            raise _err(path, w, "missing required field")
        return default
    v = d[key]
    if not isinstance(v, str):
        raise _err(path, w, f"expected a string, got {v!r}")
    if choices is not None and v not in choices:
        raise _err(path, w, f"must be one of {', '.join(choices)}, got {v!r}")
    return v


def _parse_tyre(d: Mapping, path: str, where: str) -> Tyre:
    _check_keys(d, Tyre, path, where)
    return Tyre(**{f.name: _sn("tyre", d, f.name, path, where) for f in SCHEMA["tyre"]})


def _parse_axle(d: Mapping, path: str, where: str, tyres: Mapping[str, Tyre], unit_rc: float) -> Axle:
    _check_keys(d, Axle, path, where)
    tyre = _str(d, "tyre", path, where)
    if tyre not in tyres:
        raise _err(path, f"{where}.tyre", f"unknown tyre {tyre!r} (defined: {', '.join(tyres)})")
    n = d.get("tyres_per_side", 1)
    if isinstance(n, bool) or n not in (1, 2):
        raise _err(path, f"{where}.tyres_per_side", f"must be 1 (single) or 2 (dual), got {n!r}")
    steer_max = _sn("axle", d, "steer_max_deg", path, where)
    rate = _sn("axle", d, "steer_rate_max_dps", path, where)
    if steer_max > 0 and rate <= 0:
        raise _err(path, f"{where}.steer_rate_max_dps", "a steerable axle needs a steer rate limit > 0")
    group = d.get("group", None)
    if group is not None and not isinstance(group, str):
        raise _err(path, f"{where}.group", f"expected a string, got {group!r}")
    return Axle(
        x_m=_sn("axle", d, "x_m", path, where),
        track_m=_sn("axle", d, "track_m", path, where),
        tyre=tyre,
        tyres_per_side=int(n),
        steer_max_deg=steer_max,
        steer_rate_max_dps=rate,
        ackermann=_bool(d, "ackermann", path, where, False),
        driven=_bool(d, "driven", path, where, False),
        brake_torque_max_Nm=_sn("axle", d, "brake_torque_max_Nm", path, where),
        roll_stiffness_Nm_per_rad=_sn("axle", d, "roll_stiffness_Nm_per_rad", path, where),
        roll_centre_height_m=_sn("axle", d, "roll_centre_height_m", path, where, optional=True),
        group=group,
        spring_N_per_m=_sn("axle", d, "spring_N_per_m", path, where, optional=True),
        damper_Ns_per_m=_sn("axle", d, "damper_Ns_per_m", path, where, optional=True),
    )


def _parse_unit(d: Mapping, path: str, where: str, tyres: Mapping[str, Tyre]) -> Unit:
    _check_keys(d, Unit, path, where)
    mass = _sn("unit", d, "mass_kg", path, where)
    sprung = _sn("unit", d, "sprung_mass_kg", path, where)
    if sprung > mass:
        raise _err(path, f"{where}.sprung_mass_kg", f"sprung mass {sprung:g} exceeds the unit's mass {mass:g}")
    h = _sn("unit", d, "cg_height_m", path, where)
    hrc = _sn("unit", d, "roll_centre_height_m", path, where)
    if hrc > h:
        raise _err(path, f"{where}.roll_centre_height_m", f"roll centre ({hrc:g} m) above the CG ({h:g} m)")
    axles_raw = d["axles"]
    if not isinstance(axles_raw, list) or not axles_raw:
        raise _err(path, f"{where}.axles", "expected a non-empty list of axles")
    axles = tuple(_parse_axle(a, path, f"{where}.axles[{k}]", tyres, hrc) for k, a in enumerate(axles_raw))
    xs = [a.x_m for a in axles]
    if any(xs[k] <= xs[k + 1] for k in range(len(xs) - 1)):
        raise _err(path, f"{where}.axles", f"axles must be listed front to rear (x_m strictly decreasing), got {xs}")
    unladen = None
    if d.get("unladen") is not None:
        w = f"{where}.unladen"
        ud = d["unladen"]
        _check_keys(ud, Unladen, path, w)
        unladen = Unladen(
            mass_kg=_sn("unladen", ud, "mass_kg", path, w, hi=mass),
            sprung_mass_kg=_sn("unladen", ud, "sprung_mass_kg", path, w, hi=sprung),
            yaw_inertia_kgm2=_sn("unladen", ud, "yaw_inertia_kgm2", path, w),
            roll_inertia_kgm2=_sn("unladen", ud, "roll_inertia_kgm2", path, w),
            cg_height_m=_num(ud, "cg_height_m", path, w, lo=hrc, lo_open=True, hi=_spec("unladen", "cg_height_m").hi))
        if unladen.sprung_mass_kg > unladen.mass_kg:
            raise _err(path, f"{w}.sprung_mass_kg", "exceeds the unladen mass")
    return Unit(
        name=_str(d, "name", path, where),
        kind=_str(d, "kind", path, where, UNIT_KINDS),
        mass_kg=mass,
        sprung_mass_kg=sprung,
        yaw_inertia_kgm2=_sn("unit", d, "yaw_inertia_kgm2", path, where),
        roll_inertia_kgm2=_sn("unit", d, "roll_inertia_kgm2", path, where),
        roll_yaw_product_kgm2=_sn("unit", d, "roll_yaw_product_kgm2", path, where),
        cg_height_m=h,
        roll_centre_height_m=hrc,
        roll_damping_Nms_per_rad=_sn("unit", d, "roll_damping_Nms_per_rad", path, where),
        front_x_m=_sn("unit", d, "front_x_m", path, where),
        rear_x_m=_sn("unit", d, "rear_x_m", path, where),
        width_m=_sn("unit", d, "width_m", path, where),
        axles=axles,
        unladen=unladen,
        pitch_inertia_kgm2=_sn("unit", d, "pitch_inertia_kgm2", path, where, optional=True),
    )


def _parse_coupling(d: Mapping, path: str, where: str) -> Coupling:
    _check_keys(d, Coupling, path, where)
    return Coupling(
        kind=_str(d, "kind", path, where, COUPLING_KINDS),
        front_x_m=_sn("coupling", d, "front_x_m", path, where),
        rear_x_m=_sn("coupling", d, "rear_x_m", path, where),
        height_m=_sn("coupling", d, "height_m", path, where),
        roll_stiffness_Nm_per_rad=_sn("coupling", d, "roll_stiffness_Nm_per_rad", path, where),
        articulation_limit_deg=_sn("coupling", d, "articulation_limit_deg", path, where, optional=True),
    )


def axle_groups(unit: Unit, max_spacing_m: float = 1.9) -> list[list[int]]:
    """Axle groups of a unit (indices into ``unit.axles``): explicit ``group`` names, else consecutive
    axles closer than ``max_spacing_m``. Steerable-front and non-steerable axles never share a group."""
    groups: list[list[int]] = []
    for k, a in enumerate(unit.axles):
        if groups:
            prev = unit.axles[groups[-1][-1]]
            if a.group is not None or prev.group is not None:
                same = a.group is not None and a.group == prev.group
            else:
                same = (prev.x_m - a.x_m) < max_spacing_m and prev.steerable == a.steerable
            if same:
                groups[-1].append(k)
                continue
        groups.append([k])
    return groups


def _validate_vehicle(v: Vehicle) -> None:
    """Structure and geometry (see ``RULES``): couplings and axles on their bodies, positive wheelbases,
    and every unit standing on its supports."""
    p = v.path
    tol = GEOMETRY_TOL_M
    if not v.units:
        raise _err(p, "units", "at least one unit is required")
    if len(v.couplings) != len(v.units) - 1:
        raise _err(p, "couplings", f"{len(v.units)} units need {len(v.units) - 1} couplings, got {len(v.couplings)}")
    if not any(a.driven for a in v.units[0].axles):
        raise _err(p, "units[0].axles", "the lead unit needs at least one driven axle")
    if not any(a.steerable for a in v.units[0].axles):
        raise _err(p, "units[0].axles", "the lead unit needs a steerable axle")
    for i, u in enumerate(v.units):
        w = f"units[{i}]"
        for k, a in enumerate(u.axles):
            if a.x_m > u.front_x_m + tol:
                raise _err(p, f"{w}.axles[{k}].x_m", f"axle at x = {a.x_m:g} m is ahead of the unit's front end "
                                                      f"(front_x_m = {u.front_x_m:g} m; tolerance {tol:g} m)")
            if a.x_m < u.rear_x_m - tol:
                raise _err(p, f"{w}.axles[{k}].x_m", f"axle at x = {a.x_m:g} m is behind the unit's rear end "
                                                      f"(rear_x_m = {u.rear_x_m:g} m; tolerance {tol:g} m)")
    for j, c in enumerate(v.couplings):
        w = f"couplings[{j}]"
        lead, trail = v.units[j], v.units[j + 1]
        if c.front_x_m > 0.0:
            raise _err(p, f"{w}.front_x_m", "the coupling must be behind the leading unit's CG (x <= 0)")
        if c.rear_x_m < 0.0:
            raise _err(p, f"{w}.rear_x_m", "the coupling must be ahead of the trailing unit's CG (x >= 0)")
        if c.kind == "fifth-wheel" and c.roll_stiffness_Nm_per_rad <= 0:
            raise _err(p, f"{w}.roll_stiffness_Nm_per_rad", "a fifth wheel couples roll: give its roll stiffness (> 0)")
        if c.kind != "fifth-wheel" and c.roll_stiffness_Nm_per_rad > 0:
            raise _err(p, f"{w}.roll_stiffness_Nm_per_rad", f"a {c.kind} does not couple roll: leave it 0")
        behind = lead.rear_x_m - c.front_x_m  # > 0: behind the leading unit's rear end
        allow = tol if c.kind == "fifth-wheel" else HITCH_OVERHANG_MAX_M
        if behind > allow:
            raise _err(p, f"{w}.front_x_m", f"the {c.kind} is {behind:.2f} m behind the rear end of {lead.name!r} "
                                             f"(rear_x_m = {lead.rear_x_m:g} m); at most {allow:g} m for a {c.kind}")
        ahead = c.rear_x_m - trail.front_x_m  # > 0: ahead of the trailing unit's front end
        allow = tol if c.kind == "fifth-wheel" else TONGUE_MAX_M
        if ahead > allow:
            what = "king pin" if c.kind == "fifth-wheel" else "eye"
            raise _err(p, f"{w}.rear_x_m", f"the {c.kind}'s {what} is {ahead:.2f} m ahead of the front end of "
                                            f"{trail.name!r} (front_x_m = {trail.front_x_m:g} m); at most {allow:g} m "
                                            f"for a {c.kind}")
        first = trail.axles[0].x_m
        if c.rear_x_m <= first:
            raise _err(p, f"{w}.rear_x_m", f"the coupling (x = {c.rear_x_m:g} m on {trail.name!r}) must be ahead of "
                                            f"its front axle (x = {first:g} m): the wheelbase would be "
                                            f"{c.rear_x_m - first:.2f} m")
    for i, u in enumerate(v.units):
        w = f"units[{i}]"
        supports = [a.x_m for a in u.axles]
        front_c = v.couplings[i - 1] if i > 0 else None
        if front_c is not None and front_c.carries_load:
            supports.append(front_c.rear_x_m)
        lo, hi = min(supports), max(supports)
        if hi - lo > 1e-6:
            if not (lo - 1e-9 <= 0.0 <= hi + 1e-9):
                raise _err(p, w, f"CG outside the wheelbase: supports span x = {lo:.3f} .. {hi:.3f} m from the CG, "
                                 "which must lie between them")
        elif abs(lo) > SINGLE_SUPPORT_TOL_M:
            why = (f"a {front_c.kind} carries no vertical load, so {u.name!r} must stand on its own axles"
                   if front_c is not None else f"{u.name!r} has a single axle line")
            raise _err(p, w, f"{why}, but its CG is {abs(lo):.2f} m {'behind' if lo > 0 else 'ahead of'} its only "
                             f"axle line (at most {SINGLE_SUPPORT_TOL_M:g} m): it would tip over; use a ball or "
                             "fifth-wheel coupling, or add an axle on the other side of the CG")


def vehicle_from_dict(data: Mapping[str, Any], path: str = "<dict>") -> Vehicle:
    """Validate a vehicle mapping (as read from YAML) and build a :class:`Vehicle`."""
    if not isinstance(data, Mapping):
        raise _err(path, "(top)", f"expected a mapping, got {type(data).__name__}")
    for k in data:
        if k not in _TOP_KEYS:
            raise _err(path, k, f"unknown key (allowed: {', '.join(sorted(_TOP_KEYS))})")
    for k in ("name", "source", "tyres", "units", "couplings", "max_drive_torque_Nm", "max_drive_power_W"):
        if k not in data:
            raise _err(path, k, "missing required field")
    tyres_raw = data["tyres"]
    if not isinstance(tyres_raw, Mapping) or not tyres_raw:
        raise _err(path, "tyres", "expected a mapping of tyre names to tyre data")
    tyres = {str(k): _parse_tyre(t, path, f"tyres.{k}") for k, t in tyres_raw.items()}
    units_raw = data["units"]
    if not isinstance(units_raw, list) or not units_raw:
        raise _err(path, "units", "expected a non-empty list")
    units = tuple(_parse_unit(u, path, f"units[{i}]", tyres) for i, u in enumerate(units_raw))
    coup_raw = data["couplings"] or []
    if not isinstance(coup_raw, list):
        raise _err(path, "couplings", "expected a list")
    couplings = tuple(_parse_coupling(c, path, f"couplings[{j}]") for j, c in enumerate(coup_raw))
    source = data["source"]
    if not isinstance(source, str) or not source.strip():
        raise _err(path, "source", "state where the parameters come from")
    v = Vehicle(
        name=_str(data, "name", path, ""),
        description=str(data.get("description", "")),
        source=source.strip(),
        tyres=tyres,
        units=units,
        couplings=couplings,
        max_drive_torque_Nm=_sn("vehicle", data, "max_drive_torque_Nm", path, ""),
        max_drive_power_W=_sn("vehicle", data, "max_drive_power_W", path, ""),
        tyre_model=_str(data, "tyre_model", path, "", ("brush", "linear"), default="brush"),
        path=path,
    )
    _validate_vehicle(v)
    return v


def list_vehicles() -> list[str]:
    return sorted(p.stem for p in VEHICLE_DIR.glob("*.yaml"))


def resolve_config_path(name_or_path: str | os.PathLike, folder: Path, kind: str, names: list[str],
                        error=ValueError) -> Path:
    """A built-in config by name (``folder/NAME.yaml``) or a YAML path; ``error`` names what is wrong."""
    s = str(name_or_path)
    p = Path(s)
    if p.suffix in (".yaml", ".yml") or os.sep in s or (os.altsep and os.altsep in s):
        if p.is_dir():
            raise error(f"{s}: is a folder, not a {kind} file")
        if not p.exists():
            raise error(f"{s}: no such {kind} file")
        return p
    cand = folder / f"{s}.yaml"
    if not cand.is_file():
        raise error(f"unknown {kind} {s!r}; built in: {', '.join(names)} (or a YAML path)")
    return cand


def read_yaml_file(p: Path, kind: str, error=ValueError) -> Any:
    """The YAML of a config file (1e6-style numbers are numbers); any failure to read it raises ``error``
    naming the file."""
    from ._yaml import load
    try:
        with open(p, encoding="utf-8") as f:
            return load(f)
    except UnicodeDecodeError:
        raise error(f"{p}: not a {kind} file (not UTF-8 text)") from None
    except yaml.YAMLError as e:
        raise error(f"{p}: not valid YAML: {' '.join(str(e).split())}") from None
    except OSError as e:
        raise error(f"{p}: cannot read the {kind} file: {e.strerror or e}") from None


def resolve_vehicle_path(name_or_path: str | os.PathLike) -> Path:
    return resolve_config_path(name_or_path, VEHICLE_DIR, "vehicle", list_vehicles(), VehicleConfigError)


def load_vehicle_dict(name_or_path: str | os.PathLike) -> tuple[dict, str]:
    p = resolve_vehicle_path(name_or_path)
    return read_yaml_file(p, "vehicle", VehicleConfigError), str(p)


def load_vehicle(name_or_path: str | os.PathLike | Vehicle, overrides: Mapping[str, Any] | None = None) -> Vehicle:
    """Load a built-in vehicle by name (``configs/vehicles/NAME.yaml``) or a YAML path.

    ``overrides`` maps dotted keys to values, e.g. ``{"units.1.mass_kg": 20000}`` or
    ``{"units.0.axles.0.steer_max_deg": 40}``; an unknown key raises :class:`VehicleConfigError`.
    """
    if isinstance(name_or_path, Vehicle):
        if not overrides:
            return name_or_path
        data, path = name_or_path.to_dict(), name_or_path.path
    else:
        data, path = load_vehicle_dict(name_or_path)
    if overrides:
        data = copy.deepcopy(data)
        for key, value in overrides.items():
            set_dotted(data, key, value, path)
    return vehicle_from_dict(data, path)


def set_dotted(data: Any, key: str, value: Any, path: str = "<dict>") -> None:
    """Set ``a.b.0.c`` in nested dicts/lists; the key must already exist (typos are errors)."""
    parts = key.split(".")
    node = data
    for n, part in enumerate(parts):
        last = n == len(parts) - 1
        where = ".".join(parts[: n + 1])
        if isinstance(node, list):
            try:
                idx = int(part)
                node[idx]
            except (ValueError, IndexError):
                raise VehicleConfigError(f"{path}: {where}: no such list index") from None
            if last:
                node[idx] = value
            else:
                node = node[idx]
        elif isinstance(node, dict):
            if part not in node:
                # optional fields that are absent from the file may still be set
                if last:
                    node[part] = value
                    return
                raise VehicleConfigError(f"{path}: {where}: unknown key")
            if last:
                node[part] = value
            else:
                node = node[part]
        else:
            raise VehicleConfigError(f"{path}: {where}: cannot index into {type(node).__name__}")
