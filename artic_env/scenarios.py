"""Scenarios: YAML files in ``configs/scenarios/`` run by one generic runner.

A scenario file holds ``name``, ``description``, ``source``, ``params`` and ``route``. ``params``
overrides the runner's defaults (``configs/scenarios/_defaults.yaml``, where every runner parameter is
documented) and may add route parameters, which the route refers to as ``$name``:

    params: {radius_m: 100.0, speed_kmh: 54.0}
    route:
      - straight: {length_m: 40}
      - arc: {radius_m: $radius_m, angle_deg: 120}

``load_scenario(name, {"speed_kmh": 30, "vehicle.units.1.mass_kg": 20000})`` applies overrides; a
key that is neither a parameter of the scenario nor a dotted vehicle key raises ScenarioError.
"""
from __future__ import annotations

import contextlib
import copy
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from . import dynamics as dyn
from .control.driver import BrakeProfile, Driver, DriverGains
from .control.trailer_steering import STEERING_LAWS, make_trailer_steering
from .dynamics.common import wrap_angle
from .dynamics.params import build_params
from .metrics import PathHistory, jackknife_flags, ltr, rollover_flags
from .roads import Route, RouteError, route_from_spec
from .vehicles import CONFIG_DIR, Vehicle, VehicleConfigError, load_vehicle, read_yaml_file, resolve_config_path

SCENARIO_DIR = CONFIG_DIR / "scenarios"
DEFAULTS_FILE = SCENARIO_DIR / "_defaults.yaml"


class ScenarioError(ValueError):
    pass


@dataclass
class Scenario:
    name: str
    description: str
    source: str
    params: dict
    route_spec: Any
    vehicle: Vehicle
    path: str

    def resolved(self) -> dict:
        return {"name": self.name, "path": self.path, "params": dict(self.params), "route": self.route_spec}


def list_scenarios() -> list[str]:
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml") if not p.name.startswith("_"))


def _read_yaml(p: Path) -> Any:
    return read_yaml_file(p, "scenario", ScenarioError)


def defaults() -> dict:
    return dict(_read_yaml(DEFAULTS_FILE)["params"])


# Runner parameters whose default is null (off) but which take a number when set.
NULLABLE_NUMBERS = ("mu_right", "speed_kmh", "hold_steer_deg", "initial_speed_kmh", "throttle_until_s", "brake_start_s", "brake_start_m")
# Sizes checked before anything is allocated: the route is sampled every 0.25 m and every step keeps a row.
MAX_ROUTE_LENGTH_M = 200_000.0
MAX_STEPS = 200_000
MAX_SUBSTEPS = 1000


def _type_check(key: str, value: Any, default: Any, where: str) -> Any:
    if value is None:
        return value
    if default is None:
        if key in NULLABLE_NUMBERS:
            default = 0.0
        else:
            return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ScenarioError(f"{where}: {key}: expected true or false, got {value!r}")
        return value
    if isinstance(default, (int, float)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ScenarioError(f"{where}: {key}: expected a finite number, got {value!r}")
        return type(default)(value) if isinstance(default, int) and float(value).is_integer() else float(value)
    if isinstance(default, str) and not isinstance(value, str):
        raise ScenarioError(f"{where}: {key}: expected a string, got {value!r}")
    if isinstance(default, dict) and not isinstance(value, dict):
        raise ScenarioError(f"{where}: {key}: expected a mapping, got {value!r}")
    return value


_CHOICES = {"model": dyn.MODELS, "brake_on": ("all", "tractor", "trailers", "none"), "reverse_steering": ("driver", "lqr"),
            "trailer_steering": STEERING_LAWS}


def _substitute(node: Any, params: Mapping[str, Any], used: set, where: str) -> Any:
    if isinstance(node, str) and node.startswith("$"):
        key = node[1:]
        if key not in params:
            raise ScenarioError(f"{where}: route refers to ${key}, which is not a parameter")
        used.add(key)
        return params[key]
    if isinstance(node, list):
        return [_substitute(x, params, used, where) for x in node]
    if isinstance(node, dict):
        return {k: _substitute(v, params, used, where) for k, v in node.items()}
    return node


def resolve_scenario_path(name_or_path: str | os.PathLike) -> Path:
    return resolve_config_path(name_or_path, SCENARIO_DIR, "scenario", list_scenarios(), ScenarioError)


def load_scenario(name_or_path: str | os.PathLike, overrides: Mapping[str, Any] | None = None) -> Scenario:
    path = resolve_scenario_path(name_or_path)
    data = _read_yaml(path)
    where = str(path)
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where}: expected a mapping")
    extra = set(data) - {"name", "description", "source", "params", "route"}
    if extra:
        raise ScenarioError(f"{where}: unknown top-level keys {sorted(extra)}")
    for k in ("name", "params", "route"):
        if k not in data:
            raise ScenarioError(f"{where}: {k}: missing required field")
    base = defaults()
    own = data["params"] or {}
    if not isinstance(own, Mapping):
        raise ScenarioError(f"{where}: params: expected a mapping of parameter names to values, got {own!r}")
    params = dict(base)
    for k, v in own.items():
        params[k] = _type_check(k, v, base.get(k), where) if k in base else v
    vehicle_over = {}
    for k, v in (overrides or {}).items():
        if k.startswith("vehicle."):
            vehicle_over[k[len("vehicle."):]] = v
            continue
        head, _, rest = k.partition(".")
        if rest and isinstance(params.get(head), dict):  # e.g. brake_factors.unit0_axle0R=0.8
            params[head] = {**params[head], rest: v}
            continue
        if not isinstance(k, str) or not k:
            raise ScenarioError(f"--set: expected KEY=VALUE with a parameter name, got {k!r}")
        if k not in params:
            raise ScenarioError(f"--set: unknown scenario parameter {k!r} for {data['name']}; known: "
                                f"{', '.join(sorted(params))} (or vehicle.<dotted key>)")
        if isinstance(params[k], dict) and "." not in k and not isinstance(v, dict):
            raise ScenarioError(f"--set: {k}: expected a mapping")
        params[k] = _type_check(k, v, base.get(k, own.get(k)), "--set")
    for k, choices in _CHOICES.items():
        if params.get(k) not in choices:
            raise ScenarioError(f"{where}: {k}: must be one of {', '.join(choices)}, got {params.get(k)!r}")
    for k in ("dt", "duration_s"):
        if not params[k] > 0:
            raise ScenarioError(f"{where}: {k}: must be > 0, got {params[k]}")
    if params["duration_s"] / params["dt"] > MAX_STEPS:
        raise ScenarioError(f"{where}: duration_s / dt = {params['duration_s'] / params['dt']:.3g} steps: at most "
                            f"{MAX_STEPS} (every step keeps a row of output)")
    if not (isinstance(params["substeps"], int) and 1 <= params["substeps"] <= MAX_SUBSTEPS):
        raise ScenarioError(f"{where}: substeps: must be an integer within 1..{MAX_SUBSTEPS}, got {params['substeps']!r}")
    if not isinstance(params["vehicle"], str):
        raise ScenarioError(f"{where}: vehicle: expected a vehicle name or YAML path, got {params['vehicle']!r}")
    if not isinstance(params["brake_factors"], Mapping):
        raise ScenarioError(f"{where}: brake_factors: expected a mapping like {{unit0_axle0R: 0.8}}, "
                            f"got {params['brake_factors']!r}")
    for k in ("mu", "mu_right"):
        if params[k] is not None and not (isinstance(params[k], (int, float)) and 0.05 <= params[k] <= 1.5):
            raise ScenarioError(f"{where}: {k}: must be a number within 0.05..1.5, got {params[k]!r}")
    used: set = set()
    route = _substitute(copy.deepcopy(data["route"]), params, used, where)
    unused = set(own) - set(base) - used
    if unused:
        raise ScenarioError(f"{where}: params {sorted(unused)} are neither runner parameters nor used by the route")
    _check_route_size(route, where)
    try:
        route_from_spec(route)
    except RouteError as e:
        raise ScenarioError(f"{where}: {e}") from e
    except (KeyError, TypeError, ValueError) as e:
        raise ScenarioError(f"{where}: route: malformed ({type(e).__name__}: {e}); expected a list of segments "
                            "or {segments: [...], start_xy_m: [x, y], heading_deg: h}") from e
    try:
        vehicle = load_vehicle(params["vehicle"], vehicle_over)
    except VehicleConfigError as e:
        raise ScenarioError(str(e)) from e
    _check_brake_factors(params["brake_factors"], vehicle, where)
    return Scenario(str(data["name"]), str(data.get("description", "")), str(data.get("source", "")), params,
                    route, vehicle, where)


def _check_route_size(route: Any, where: str) -> None:
    """Refuse a route longer than MAX_ROUTE_LENGTH_M before it is sampled (``radius_m=1e9``)."""
    segs = route.get("segments") if isinstance(route, Mapping) else route
    if not isinstance(segs, (list, tuple)):
        return  # route_from_spec names the problem
    total = 0.0
    for seg in segs:
        if not isinstance(seg, Mapping) or len(seg) != 1:
            return
        (kind, spec), = seg.items()
        if not isinstance(spec, Mapping):
            return
        try:
            if kind == "arc":
                total += abs(float(spec.get("radius_m", 0.0)) * math.radians(float(spec.get("angle_deg", 0.0))))
            else:
                total += abs(float(spec.get("length_m", 0.0)))
        except (TypeError, ValueError):
            return
    if not total <= MAX_ROUTE_LENGTH_M:
        raise ScenarioError(f"{where}: route: {total:.3g} m long; at most {MAX_ROUTE_LENGTH_M:g} m "
                            "(it is sampled every 0.25 m)")


def _check_brake_factors(factors: Mapping, vehicle: Vehicle, where: str) -> None:
    """Every brake_factors key names a wheel of the vehicle and its value is within 0..1 (checked at load,
    not at the start of the run)."""
    import re
    for key, val in factors.items():
        m = re.fullmatch(r"unit(\d+)_axle(\d+)([LR])", str(key))
        if not m:
            raise ScenarioError(f"brake_factors.{key}: not a wheel name like unit0_axle0R (unit index, axle index "
                                "within the unit, L or R)")
        i, k = int(m.group(1)), int(m.group(2))
        if i >= vehicle.n_units or k >= len(vehicle.units[i].axles):
            axles = ", ".join(f"unit{u}: {len(x.axles)}" for u, x in enumerate(vehicle.units))
            raise ScenarioError(f"brake_factors.{key}: no such wheel on {vehicle.name} (axles per unit: {axles})")
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not 0.0 <= val <= 1.0:
            raise ScenarioError(f"brake_factors.{key}: must be a number within 0..1, got {val!r}")


def parse_set(items: list[str]) -> dict:
    """``KEY=VALUE`` strings to a dict; values are parsed as YAML scalars (numbers, including ``1e6``,
    true/false, null, [lists], {mappings})."""
    from ._yaml import load
    out = {}
    for it in items:
        if "=" not in it:
            raise ScenarioError(f"--set expects KEY=VALUE, got {it!r}")
        k, v = it.split("=", 1)
        if not k.strip():
            raise ScenarioError(f"--set expects KEY=VALUE, got {it!r} (no key)")
        try:
            out[k.strip()] = load(v)
        except yaml.YAMLError as e:
            raise ScenarioError(f"--set {it}: the value is not valid YAML ({' '.join(str(e).split()[:8])} ...); "
                                "quote strings, write lists as [1, 2]") from None
    return out


# ---------------------------------------------------------------------------------------------
# Output columns
# ---------------------------------------------------------------------------------------------
def frame_columns(state: dyn.State, params, geo: dict, offtracking: np.ndarray) -> dict[str, np.ndarray]:
    """One sample of every output column, for all environments: name -> (N,) array (SI units unless
    the name says otherwise)."""
    cols: dict[str, np.ndarray] = {"t": state.t.copy()}
    U, C = params.n_units, params.n_couplings
    art = np.degrees(dyn.articulation(state))
    for i in range(U):
        cols[f"unit{i}_x"] = geo["cg"][:, i, 0]
        cols[f"unit{i}_y"] = geo["cg"][:, i, 1]
        cols[f"unit{i}_yaw"] = state.yaw[:, i]
        cols[f"unit{i}_vx"] = state.vel[:, i, 0]
        cols[f"unit{i}_vy"] = state.vel[:, i, 1]
        cols[f"unit{i}_yaw_rate"] = state.vel[:, i, 2]
        cols[f"unit{i}_roll"] = state.roll[:, i]
        cols[f"unit{i}_ax"] = state.acc[:, i, 0]
        cols[f"unit{i}_ay"] = state.acc[:, i, 1]
        cols[f"unit{i}_rear_x"] = geo["rear"][:, i, 0]
        cols[f"unit{i}_rear_y"] = geo["rear"][:, i, 1]
        if isinstance(state, dyn.SpatialState):
            cols[f"unit{i}_z"] = state.xyz[:, i, 2]
            cols[f"unit{i}_pitch"] = state.euler[:, i, 1]
    for j in range(C):
        cols[f"hitch{j}_x"] = geo["hitch"][:, j, 0]
        cols[f"hitch{j}_y"] = geo["hitch"][:, j, 1]
        cols[f"articulation{j}_deg"] = art[:, j]
        cols[f"hitch{j}_fx"] = state.hitch[:, j, 0]
        cols[f"hitch{j}_fy"] = state.hitch[:, j, 1]
        cols[f"contact{j}_Nm"] = state.contact[:, j]
        if isinstance(state, dyn.SpatialState):
            cols[f"hitch{j}_fz"] = state.hitch3[:, j, 2]
    if isinstance(state, dyn.SpatialState) and C:
        cols["joint_drift_m"] = state.drift
    k_in_unit = {}
    for a in range(params.n_axles):
        i = int(params.axle_unit[a])
        k = k_in_unit.get(i, 0)
        k_in_unit[i] = k + 1
        pre = f"unit{i}_axle{k}"
        cols[f"{pre}_x"] = geo["axle"][:, a, 0]
        cols[f"{pre}_y"] = geo["axle"][:, a, 1]
        cols[f"{pre}_steer_deg"] = np.degrees(state.steer[:, a])
        for s, S in enumerate("LR"):
            cols[f"{pre}{S}_fx"] = state.tyre[:, a, s, dyn.T_FX]
            cols[f"{pre}{S}_fy"] = state.tyre[:, a, s, dyn.T_FY]
            cols[f"{pre}{S}_fz"] = state.tyre[:, a, s, dyn.T_FZ]
            cols[f"{pre}{S}_omega"] = state.omega[:, a, s]
            cols[f"{pre}{S}_slip"] = state.tyre[:, a, s, dyn.T_SLIP]
            cols[f"{pre}{S}_alpha_deg"] = np.degrees(state.tyre[:, a, s, dyn.T_ALPHA])
            cols[f"{pre}{S}_mu"] = params.mu[:, a, s]
    lt = ltr(state, params)
    for i in range(U):
        cols[f"ltr{i}"] = lt[:, i]
    for i in range(1, U):
        cols[f"offtracking{i}_m"] = offtracking[:, i - 1]
    return cols


def wheel_key_index(params, key: str) -> tuple[int, int]:
    """'unit0_axle1R' -> (global axle index, side)."""
    import re
    m = re.fullmatch(r"unit(\d+)_axle(\d+)([LR])", key)
    if not m:
        raise ScenarioError(f"brake_factors: {key!r} is not a wheel name like unit0_axle0R")
    i, k, side = int(m.group(1)), int(m.group(2)), m.group(3)
    axles = [a for a in range(params.n_axles) if params.axle_unit[a] == i]
    if i >= params.n_units or k >= len(axles):
        raise ScenarioError(f"brake_factors: no wheel {key!r} on this vehicle")
    return axles[k], 0 if side == "L" else 1


# ---------------------------------------------------------------------------------------------
# Running
# ---------------------------------------------------------------------------------------------
@dataclass
class SimResult:
    scenario: Scenario
    columns: dict[str, np.ndarray]
    summary: dict
    error: Exception | None = None
    events: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.error is None


def _brake_factors(sc: Scenario, params) -> np.ndarray:
    p = sc.params
    f = np.ones((params.n_axles, 2))
    unit_of = params.axle_unit
    mode = p["brake_on"]
    if mode == "tractor":
        f[unit_of != 0] = 0.0
    elif mode == "trailers":
        f[unit_of == 0] = 0.0
    elif mode == "none":
        f[:] = 0.0
    if not p["trailer_brakes"]:
        f[unit_of != 0] = 0.0
    for key, val in (p.get("brake_factors") or {}).items():
        a, s = wheel_key_index(params, key)
        if not isinstance(val, (int, float)) or not 0.0 <= val <= 1.0:
            raise ScenarioError(f"brake_factors.{key}: must be a number within 0..1, got {val!r}")
        f[a, s] *= float(val)
    return f


@contextlib.contextmanager
def compile_notice(delay_s: float = 1.0):
    """Around the first step of a run, before its progress bar starts: a notice on stderr if the block takes
    over ``delay_s`` (numba compiling the dynamics on the first run after an install or a code change)."""
    import sys
    import threading
    notice = threading.Timer(delay_s, lambda: print("compiling the dynamics (numba, first run only; cached "
                                                    "afterwards) ...", file=sys.stderr, flush=True))
    notice.daemon = True
    notice.start()
    try:
        yield
    finally:
        notice.cancel()


def _compile_first(state, inputs, params, dt: float) -> None:
    """One throw-away step before the progress bar starts, so that its ETA does not include numba's
    compilation (first run after an install or a code change); a notice appears if that takes over 1 s."""
    with compile_notice():
        try:
            dyn.step(state, inputs, params, dt, 1)  # pure: the state is not modified
        except dyn.NonFiniteStateError:
            pass  # the real run reports it


def run(sc: Scenario, progress: bool = False, stop_on_event: bool | None = None) -> SimResult:
    """Run a scenario (one environment) for its full duration; returns the columns and a summary.

    A non-finite state stops the run: the result keeps every row up to it and carries the error."""
    p = sc.params
    stop = p["stop_on_event"] if stop_on_event is None else stop_on_event
    mu = np.full((1, sc.vehicle.n_axles, 2), float(p["mu"]))
    if p["mu_right"] is not None:
        mu[:, :, 1] = float(p["mu_right"])
    try:
        params = build_params(sc.vehicle, 1, mu=mu, grade_rad=math.radians(p["grade_deg"]),
                              camber_rad=math.radians(p["camber_deg"]), model=p["model"])
    except ValueError as e:
        raise ScenarioError(str(e)) from e
    route = route_from_spec(sc.route_spec, name=sc.name)
    dt, nsub = float(p["dt"]), int(p["substeps"])
    u_target = None if p["speed_kmh"] is None else p["speed_kmh"] / 3.6
    u0 = (p["initial_speed_kmh"] / 3.6) if p["initial_speed_kmh"] is not None else (u_target or 0.0)
    # place the front axle centre at the start of the route, heading along it; reversing (a negative target
    # speed) starts with the rearmost unit's rear end at the route's end (start_offset_m to its left, the
    # rearmost unit heading start_angle_deg off the route), facing along the route, and backs towards its start
    reversing = u_target is not None and u_target < 0.0
    art0 = p["initial_articulation_deg"]
    if art0 != 0.0 and params.n_couplings == 0:
        raise ScenarioError("initial_articulation_deg: the vehicle has no coupling to articulate")
    if abs(art0) >= 90.0:
        raise ScenarioError(f"initial_articulation_deg: must lie within -90 .. 90, got {art0}")
    if not reversing and (p["start_offset_m"] != 0.0 or p["start_angle_deg"] != 0.0 or p["reverse_steering"] != "driver"
                          or p["stop_at_dock"]):
        raise ScenarioError("start_offset_m, start_angle_deg, reverse_steering and stop_at_dock apply to reversing "
                            "runs (a negative speed_kmh)")
    if reversing:
        xyE, hE, _ = route.at(route.length)
        rear0 = xyE + p["start_offset_m"] * np.array([-math.sin(hE), math.cos(hE)])
        art = np.full(params.n_couplings, math.radians(art0))
        x0, y0, h0 = dyn.pose_from_rear(params, rear0, hE + math.radians(p["start_angle_deg"]), art)
        start = np.array([x0, y0])
    else:
        xy0, h0, _ = route.at(0.0)
        x_front = params.axle_field("x")[0, 0]
        start = xy0 - x_front * np.array([math.cos(h0), math.sin(h0)])
    state = dyn.initial_state(params, speed=u0, yaw=float(h0), x=start[0], y=start[1],
                              articulation=math.radians(art0) if art0 != 0.0 else None)
    lqr = None
    if reversing and p["reverse_steering"] == "lqr":
        from .control.reverse import ReversingLQR
        try:
            lqr = ReversingLQR(params, u_target, dt, float(params.axle_field("smax")[0, 0]))
        except ValueError as e:
            raise ScenarioError(f"reverse_steering: lqr: {e}") from e
    dock = {}  # reversing: the rear end's pose relative to the route's start (the dock)
    gains = DriverGains(preview_m=p["driver_preview_m"], lateral_gain=p["driver_lateral_gain"],
                        heading_gain=p["driver_heading_gain"], speed_gain_per_s=p["speed_gain_per_s"])
    driver = Driver(route, params, gains)
    driver.reset(state)
    law = make_trailer_steering(p["trailer_steering"], params, gain=p["trailer_steer_gain"]) \
        if p["trailer_steering"] == "path-following" else make_trailer_steering("unsteered", params)
    trail = PathHistory(1, ds=0.2, max_points=2048)
    geo = dyn.geometry(state, params)
    trail.reset(geo["hitch"][:, 0] if params.n_couplings else geo["cg"][:, 0], state.yaw[:, 0])
    profile = BrakeProfile(float(p["brake_level"]), float(p["brake_ramp_s"]), _brake_factors(sc, params))
    steer_units0 = [a for a in range(params.n_axles) if params.axle_unit[a] == 0 and params.axle_field("smax")[0, a] > 0]
    n_steps = int(round(p["duration_s"] / dt))
    rows: list[dict] = []
    brake_t0 = None
    brake_s0 = None
    cruise_ref = u_target
    events: list = []
    error = None
    inputs = dyn.Inputs.zeros(params)
    held = None

    def record(st):
        g = dyn.geometry(st, params)
        if params.n_units > 1:
            off = np.stack([trail.offset(g["rear"][:, i]) for i in range(1, params.n_units)], axis=1)
        else:
            off = np.zeros((1, 0))
        cols = frame_columns(st, params, g, off)
        cols["s_m"] = driver.front_s() if driver.last is not None else np.zeros(1)
        cols["lateral_error_m"] = driver.last.lateral.copy() if driver.last is not None else np.zeros(1)
        cols["speed_kmh"] = st.vel[:, 0, 0] * 3.6
        if reversing:
            rp = route.project(g["rear"][:, -1])
            dock.update(s=rp.s, lateral=rp.lateral, heading=wrap_angle(st.yaw[:, -1] - rp.heading))
            cols["rear_s_m"] = rp.s
            cols["rear_lateral_m"] = rp.lateral
            cols["rear_heading_error_deg"] = np.degrees(dock["heading"])
        cols["brake_level"] = np.array([0.0 if brake_t0 is None else
                                        float(p["brake_level"]) * min((st.t[0] - brake_t0) / max(p["brake_ramp_s"], 1e-9), 1.0)])
        rows.append({k: float(v[0]) for k, v in cols.items()})
        return g

    bar = None
    if progress:
        _compile_first(state, inputs, params, dt)
        from tqdm import tqdm
        bar = tqdm(total=n_steps, desc=f"{sc.name}", unit="step", leave=False)
    driver.steer(state)
    record(state)
    try:
        for n in range(n_steps):
            t = float(state.t[0])
            delta, proj = driver.steer(state)
            s_front = float(driver.front_s(proj)[0])
            if brake_t0 is None and p["brake_start_s"] is not None and t >= p["brake_start_s"] - 1e-9:
                brake_t0, brake_s0 = t, s_front
            if brake_t0 is None and p["brake_start_m"] is not None and s_front >= p["brake_start_m"]:
                brake_t0, brake_s0 = t, s_front
            if brake_t0 is not None and p["hold_steer_when_braking"]:
                if held is None:
                    held = state.steer[:, steer_units0[0]].copy()
                delta = held
            if lqr is not None:
                delta = lqr(state.yaw, dock["lateral"], state.yaw[:, -1] - dock["heading"])
            if p["hold_steer_deg"] is not None:
                delta = np.full(1, math.radians(p["hold_steer_deg"]))
            inputs.steer[:] = law(state, trail)
            for a in steer_units0:
                inputs.steer[:, a] = delta
            if brake_t0 is not None:
                inputs.drive[:] = 0.0
                inputs.brake[:] = profile.torque(params, np.array([t - brake_t0]))
            elif p["throttle_until_s"] is not None and t < p["throttle_until_s"]:
                inputs.drive[:] = params.misc_field("maxdrive") * float(p["throttle"])
                inputs.brake[:] = 0.0
            else:
                if cruise_ref is None:
                    cruise_ref = float(state.vel[0, 0, 0])
                inputs.drive[:], inputs.brake[:] = driver.speed(state, cruise_ref)
            state = dyn.step(state, inputs, params, dt, nsub)
            g = record(state)
            trail.append(g["hitch"][:, 0] if params.n_couplings else g["cg"][:, 0])
            if bar is not None:
                bar.update(1)
            ev = []
            if params.n_couplings and jackknife_flags(state, p["jackknife_deg"]).any():
                ev.append("jackknife")
            if rollover_flags(state, params).any():
                ev.append("rollover")
            for e in ev:
                if e not in [x[0] for x in events]:
                    events.append((e, float(state.t[0])))
            if ev and stop:
                break
            if p["stop_at_dock"] and dock["s"][0] <= p["dock_reach_m"]:
                events.append(("docked", float(state.t[0])))
                break
    except dyn.NonFiniteStateError as e:
        error = e
    finally:
        if bar is not None:
            bar.close()
    columns = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    summary = summarise(sc, params, columns, events, brake_t0, brake_s0, error)
    if reversing:  # the rear end's pose at the end, relative to the route's start (the dock)
        summary["docked"] = any(e == "docked" for e, _ in events)
        summary["final_rear_s_m"] = float(columns["rear_s_m"][-1])
        summary["final_rear_lateral_m"] = float(columns["rear_lateral_m"][-1])
        summary["final_rear_heading_error_deg"] = float(columns["rear_heading_error_deg"][-1])
    return SimResult(sc, columns, summary, error, events)


def summarise(sc: Scenario, params, cols: dict, events, brake_t0, brake_s0, error) -> dict:
    U, C = params.n_units, params.n_couplings
    art = [float(np.max(np.abs(cols[f"articulation{j}_deg"]))) for j in range(C)]
    off = [float(np.max(np.abs(cols[f"offtracking{i}_m"]))) for i in range(1, U)]
    final_off = [float(cols[f"offtracking{i}_m"][-1]) for i in range(1, U)]
    ltr_max = [float(np.max(np.abs(cols[f"ltr{i}"]))) for i in range(U)]
    # stopped: every unit's CG at rest (the largest CG speed, not the tractor's forward speed alone: a folded
    # combination can slide sideways with little forward speed)
    speed = np.max([np.hypot(cols[f"unit{i}_vx"], cols[f"unit{i}_vy"]) for i in range(U)], axis=0) * 3.6
    stop_distance = None
    stopped_at = None
    if brake_t0 is not None:
        stopped = np.nonzero((cols["t"] >= brake_t0) & (speed < 0.5))[0]
        if stopped.size:
            k = stopped[0]
            stopped_at = float(cols["t"][k])
            stop_distance = float(cols["s_m"][k] - brake_s0)
    thr = sc.params["jackknife_deg"]
    return {
        "scenario": sc.name,
        "vehicle": sc.vehicle.name,
        "total_mass_kg": float(params.total_mass()[0]),
        "duration_s": float(cols["t"][-1]),
        "max_abs_articulation_deg": art,
        "jackknife": any(e == "jackknife" for e, _ in events),
        "jackknife_time_s": next((t for e, t in events if e == "jackknife"), None),
        "jackknife_threshold_deg": thr,
        "articulation_limit_deg": [float(np.degrees(x)) for x in params.coupling_field("limit")[0]],
        "max_abs_contact_Nm": [float(np.max(np.abs(cols[f"contact{j}_Nm"]))) for j in range(C)],
        "rollover": any(e == "rollover" for e, _ in events),
        "max_offtracking_m": off,
        "final_offtracking_m": final_off,
        "max_abs_ltr": ltr_max,
        "max_abs_lateral_error_m": float(np.max(np.abs(cols["lateral_error_m"]))),
        "final_speed_kmh": float(speed[-1]),
        "brake_start_s": brake_t0,
        "stop_time_s": stopped_at,
        "stop_distance_m": stop_distance,
        "error": None if error is None else str(error),
        "resolved": {"scenario": sc.resolved(), "vehicle": sc.vehicle.to_dict()},
    }


def write_csv(columns: dict[str, np.ndarray], path: str | os.PathLike) -> None:
    names = list(columns)
    data = np.column_stack([columns[k] for k in names])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.6g")
