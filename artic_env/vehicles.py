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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"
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
    roll_yaw_product_kgm2: float
    cg_height_m: float
    roll_centre_height_m: float
    roll_damping_Nms_per_rad: float
    front_x_m: float  # front end of the body, from the CG (>= 0)
    rear_x_m: float  # rear end of the body (the follow point), from the CG (<= 0)
    width_m: float
    axles: tuple[Axle, ...]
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
    w = f"{where}.{key}"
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
        raise _err(path, w, f"must be {'>' if lo_open else '>='} {lo}, got {v}")
    if hi is not None and v > hi:
        raise _err(path, w, f"must be <= {hi}, got {v}")
    return v


def _bool(d: Mapping, key: str, path: str, where: str, default: bool) -> bool:
    v = d.get(key, default)
    if not isinstance(v, bool):
        raise _err(path, f"{where}.{key}", f"expected true or false, got {v!r}")
    return v


def _str(d: Mapping, key: str, path: str, where: str, choices=None, default: Any = dataclasses.MISSING) -> str:
    if key not in d:
        if default is dataclasses.MISSING:
            raise _err(path, f"{where}.{key}", "missing required field")
        return default
    v = d[key]
    if not isinstance(v, str):
        raise _err(path, f"{where}.{key}", f"expected a string, got {v!r}")
    if choices is not None and v not in choices:
        raise _err(path, f"{where}.{key}", f"must be one of {', '.join(choices)}, got {v!r}")
    return v


def _parse_tyre(d: Mapping, path: str, where: str) -> Tyre:
    _check_keys(d, Tyre, path, where)
    return Tyre(
        radius_m=_num(d, "radius_m", path, where, lo=0.1, hi=2.0),
        wheel_inertia_kgm2=_num(d, "wheel_inertia_kgm2", path, where, lo=0.0, lo_open=True, hi=500.0),
        cornering_coeff_per_rad=_num(d, "cornering_coeff_per_rad", path, where, lo=0.0, lo_open=True, hi=100.0),
        longitudinal_coeff=_num(d, "longitudinal_coeff", path, where, lo=0.0, lo_open=True, hi=200.0),
    )


def _parse_axle(d: Mapping, path: str, where: str, tyres: Mapping[str, Tyre], unit_rc: float) -> Axle:
    _check_keys(d, Axle, path, where)
    tyre = _str(d, "tyre", path, where)
    if tyre not in tyres:
        raise _err(path, f"{where}.tyre", f"unknown tyre {tyre!r} (defined: {', '.join(tyres)})")
    n = d.get("tyres_per_side", 1)
    if n not in (1, 2):
        raise _err(path, f"{where}.tyres_per_side", f"must be 1 (single) or 2 (dual), got {n!r}")
    steer_max = _num(d, "steer_max_deg", path, where, lo=0.0, hi=90.0, default=0.0)
    rate = _num(d, "steer_rate_max_dps", path, where, lo=0.0, hi=3600.0, default=0.0)
    if steer_max > 0 and rate <= 0:
        raise _err(path, f"{where}.steer_rate_max_dps", "a steerable axle needs a steer rate limit > 0")
    rc = d.get("roll_centre_height_m", None)
    if rc is not None:
        rc = _num(d, "roll_centre_height_m", path, where, lo=0.0, hi=3.0)
    group = d.get("group", None)
    if group is not None and not isinstance(group, str):
        raise _err(path, f"{where}.group", f"expected a string, got {group!r}")
    return Axle(
        x_m=_num(d, "x_m", path, where, lo=-30.0, hi=30.0),
        track_m=_num(d, "track_m", path, where, lo=0.5, hi=3.5),
        tyre=tyre,
        tyres_per_side=int(n),
        steer_max_deg=steer_max,
        steer_rate_max_dps=rate,
        ackermann=_bool(d, "ackermann", path, where, False),
        driven=_bool(d, "driven", path, where, False),
        brake_torque_max_Nm=_num(d, "brake_torque_max_Nm", path, where, lo=0.0, hi=1e6, default=0.0),
        roll_stiffness_Nm_per_rad=_num(d, "roll_stiffness_Nm_per_rad", path, where, lo=0.0, hi=1e9, default=0.0),
        roll_centre_height_m=rc,
        group=group,
        spring_N_per_m=(_num(d, "spring_N_per_m", path, where, lo=0.0, lo_open=True, hi=1e8)
                        if d.get("spring_N_per_m") is not None else None),
        damper_Ns_per_m=(_num(d, "damper_Ns_per_m", path, where, lo=0.0, hi=1e7)
                         if d.get("damper_Ns_per_m") is not None else None),
    )


def _parse_unit(d: Mapping, path: str, where: str, tyres: Mapping[str, Tyre]) -> Unit:
    _check_keys(d, Unit, path, where)
    mass = _num(d, "mass_kg", path, where, lo=0.0, lo_open=True, hi=2e5)
    sprung = _num(d, "sprung_mass_kg", path, where, lo=0.0, hi=2e5)
    if sprung > mass:
        raise _err(path, f"{where}.sprung_mass_kg", f"sprung mass {sprung} exceeds the unit's mass {mass}")
    h = _num(d, "cg_height_m", path, where, lo=0.0, lo_open=True, hi=5.0)
    hrc = _num(d, "roll_centre_height_m", path, where, lo=0.0, hi=5.0)
    if hrc > h:
        raise _err(path, f"{where}.roll_centre_height_m", f"roll centre ({hrc} m) above the CG ({h} m)")
    axles_raw = d["axles"]
    if not isinstance(axles_raw, list) or not axles_raw:
        raise _err(path, f"{where}.axles", "expected a non-empty list of axles")
    axles = tuple(_parse_axle(a, path, f"{where}.axles[{k}]", tyres, hrc) for k, a in enumerate(axles_raw))
    xs = [a.x_m for a in axles]
    if any(xs[k] <= xs[k + 1] for k in range(len(xs) - 1)):
        raise _err(path, f"{where}.axles", f"axles must be listed front to rear (x_m strictly decreasing), got {xs}")
    front = _num(d, "front_x_m", path, where, lo=0.0, hi=30.0)
    rear = _num(d, "rear_x_m", path, where, lo=-30.0, hi=0.0)
    unladen = None
    if d.get("unladen") is not None:
        w = f"{where}.unladen"
        ud = d["unladen"]
        _check_keys(ud, Unladen, path, w)
        unladen = Unladen(
            mass_kg=_num(ud, "mass_kg", path, w, lo=0.0, lo_open=True, hi=mass),
            sprung_mass_kg=_num(ud, "sprung_mass_kg", path, w, lo=0.0, hi=sprung),
            yaw_inertia_kgm2=_num(ud, "yaw_inertia_kgm2", path, w, lo=0.0, lo_open=True, hi=1e8),
            roll_inertia_kgm2=_num(ud, "roll_inertia_kgm2", path, w, lo=0.0, lo_open=True, hi=1e8),
            cg_height_m=_num(ud, "cg_height_m", path, w, lo=hrc, lo_open=True, hi=5.0))
        if unladen.sprung_mass_kg > unladen.mass_kg:
            raise _err(path, f"{w}.sprung_mass_kg", "exceeds the unladen mass")
    return Unit(
        name=_str(d, "name", path, where),
        kind=_str(d, "kind", path, where, UNIT_KINDS),
        mass_kg=mass,
        sprung_mass_kg=sprung,
        yaw_inertia_kgm2=_num(d, "yaw_inertia_kgm2", path, where, lo=0.0, lo_open=True, hi=1e8),
        roll_inertia_kgm2=_num(d, "roll_inertia_kgm2", path, where, lo=0.0, lo_open=True, hi=1e8),
        roll_yaw_product_kgm2=_num(d, "roll_yaw_product_kgm2", path, where, lo=-1e7, hi=1e7),
        cg_height_m=h,
        roll_centre_height_m=hrc,
        roll_damping_Nms_per_rad=_num(d, "roll_damping_Nms_per_rad", path, where, lo=0.0, hi=1e9),
        front_x_m=front,
        rear_x_m=rear,
        width_m=_num(d, "width_m", path, where, lo=0.5, hi=4.0),
        axles=axles,
        unladen=unladen,
        pitch_inertia_kgm2=(_num(d, "pitch_inertia_kgm2", path, where, lo=0.0, lo_open=True, hi=1e8)
                            if d.get("pitch_inertia_kgm2") is not None else None),
    )


def _parse_coupling(d: Mapping, path: str, where: str) -> Coupling:
    _check_keys(d, Coupling, path, where)
    return Coupling(
        kind=_str(d, "kind", path, where, COUPLING_KINDS),
        front_x_m=_num(d, "front_x_m", path, where, lo=-30.0, hi=30.0),
        rear_x_m=_num(d, "rear_x_m", path, where, lo=-30.0, hi=30.0),
        height_m=_num(d, "height_m", path, where, lo=0.0, hi=3.0),
        roll_stiffness_Nm_per_rad=_num(d, "roll_stiffness_Nm_per_rad", path, where, lo=0.0, hi=1e10, default=0.0),
        articulation_limit_deg=_num(d, "articulation_limit_deg", path, where, lo=0.0, lo_open=True, hi=180.0,
                                    default=None),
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
    p = v.path
    if not v.units:
        raise _err(p, "units", "at least one unit is required")
    if len(v.couplings) != len(v.units) - 1:
        raise _err(p, "couplings", f"{len(v.units)} units need {len(v.units) - 1} couplings, got {len(v.couplings)}")
    if not any(a.driven for a in v.units[0].axles):
        raise _err(p, "units[0].axles", "the lead unit needs at least one driven axle")
    for j, c in enumerate(v.couplings):
        w = f"couplings[{j}]"
        if c.front_x_m > 0.0:
            raise _err(p, f"{w}.front_x_m", "the coupling must be behind the leading unit's CG (x <= 0)")
        if c.rear_x_m < 0.0:
            raise _err(p, f"{w}.rear_x_m", "the coupling must be ahead of the trailing unit's CG (x >= 0)")
        if c.kind == "fifth-wheel" and c.roll_stiffness_Nm_per_rad <= 0:
            raise _err(p, f"{w}.roll_stiffness_Nm_per_rad", "a fifth wheel couples roll: give its roll stiffness (> 0)")
        if c.kind != "fifth-wheel" and c.roll_stiffness_Nm_per_rad > 0:
            raise _err(p, f"{w}.roll_stiffness_Nm_per_rad", f"a {c.kind} does not couple roll: leave it 0")
    for i, u in enumerate(v.units):
        w = f"units[{i}]"
        if u.front_x_m < max(a.x_m for a in u.axles):
            raise _err(p, f"{w}.front_x_m", "the front end must be ahead of every axle")
        # supports: axles plus the load-carrying front coupling
        supports = [a.x_m for a in u.axles]
        if i > 0 and v.couplings[i - 1].carries_load:
            supports.append(v.couplings[i - 1].rear_x_m)
        lo, hi = min(supports), max(supports)
        if len(set(round(s, 6) for s in supports)) >= 2:
            if not (lo - 1e-9 <= 0.0 <= hi + 1e-9):
                raise _err(p, f"{w}", f"CG outside the wheelbase: supports span x = {lo:.3f} .. {hi:.3f} m "
                                      "from the CG, which must lie between them")
        elif abs(lo) > 1.0:
            raise _err(p, f"{w}", f"CG {abs(lo):.2f} m from the unit's only support: it would tip over")
        if i == 0 and not any(a.steerable for a in u.axles):
            raise _err(p, f"{w}.axles", "the lead unit needs a steerable axle")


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
        max_drive_torque_Nm=_num(data, "max_drive_torque_Nm", path, "", lo=0.0, lo_open=True, hi=1e6),
        max_drive_power_W=_num(data, "max_drive_power_W", path, "", lo=0.0, lo_open=True, hi=5e6),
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
    if p.suffix in (".yaml", ".yml") or os.sep in s:
        if not p.exists():
            raise error(f"{s}: no such {kind} file")
        return p
    cand = folder / f"{s}.yaml"
    if not cand.exists():
        raise error(f"unknown {kind} {s!r}; built in: {', '.join(names)}")
    return cand


def resolve_vehicle_path(name_or_path: str | os.PathLike) -> Path:
    return resolve_config_path(name_or_path, VEHICLE_DIR, "vehicle", list_vehicles(), VehicleConfigError)


def load_vehicle_dict(name_or_path: str | os.PathLike) -> tuple[dict, str]:
    p = resolve_vehicle_path(name_or_path)
    try:
        with open(p) as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as e:  # pragma: no cover - message passthrough
        raise VehicleConfigError(f"{p}: not valid YAML: {e}") from e
    return data, str(p)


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
