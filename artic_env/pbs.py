"""Performance-Based Standards report card: ``artic pbs VEHICLE``.

Schemes: ``au-pbs`` (Australian PBS, levels 1-4, ``configs/pbs/au-pbs.yaml``) and ``se-hct`` (the Swedish HCT
proposal, ``configs/pbs/se-hct.yaml``); a scheme runs the manoeuvres of the measures it lists. The trailer
steering is ``unsteered``, ``path-following`` or a trained policy (:func:`policy_steering`).

Each ``measure_*`` function runs its manoeuvre with the batched core, laden and unladen side by side (one
environment each: a batch of 2), and returns :class:`Measure` objects (value per load, unit). The limits per
level, the manoeuvre definitions and the source of every number are in ``configs/pbs/au-pbs.yaml``;
:func:`assess` runs them all and assigns the levels.

Definitions (the standard's, as far as the model allows; what differs is said):

- **Low-speed turn** (``low-speed-turn``): 90-degree turn at 5 km/h, the outer edge of the outer steer tyre on
  12.5 m (the driver holds the front axle centre on 12.5 m minus half the steer track and half a tyre width).
  *Swept path*: the largest width, normal to the route, between the outermost and the innermost points of the
  vehicle (body corners and tyre outer edges) over all times at the same distance along the route (0.5 m
  stations). *Frontal swing*: how far the prime mover's outer front corner passes outside the path of the outer
  steer tyre's outer edge. *Tail swing*: the largest outward move of each unit's outer rear corner beyond its
  line on the approach, the largest over the units. *Steer-tyre friction demand*: the largest resultant
  horizontal force of the prime mover's steer tyres over mu times their load, in %.
- **Static rollover threshold** (``rollover``): a slowly increasing steady turn (ramp steer at constant
  speed), not a tilt table: for each roll-coupled unit (:func:`roll_coupled_groups`) the lateral acceleration
  (g) of its trailers (CG accelerations weighted by sprung mass x CG height) when its non-steer wheels'
  load transfer ratio, from the quasi-static loads, reaches ``lift_ltr`` (0.98: all wheels of one side lifted
  but for a few % the model's load sharing leaves on a tri-axle's front axle). The card's value is the lowest
  over the roll-coupled units; the rearmost one's sets the RA limit. If the tyres saturate before a unit lifts,
  the run cannot show its threshold: the data-based estimate of
  :func:`artic_env.envs.lane_change.static_rollover_threshold` is used instead, with a note.
- **Rearward amplification, HSTO** (``lane-change``): the PBS single lane change of ArticLaneChange-v0 (its
  route :func:`~artic_env.envs.lane_change.pbs_lane_change_route` and rearmost roll-coupled units): peak
  |a_y| of the rearmost roll-coupled unit over the steer axle's (the tractor's CG a_y plus x_steer times yaw
  acceleration, both at mid-step); HSTO the last axle's largest overshoot beyond the steer axle's final line.
- **Yaw damping** (``pulse-steer``): a half-sine steer pulse at 100 km/h, then steer held straight; for each
  unit the peaks of |yaw rate| after the pulse (below 5 % of the first ignored), A the mean ratio of
  successive peaks, zeta = ln A / sqrt(pi^2 + ln^2 A); the minimum over the units.
- **High-speed steady off-tracking** (``steady-turn``): 100 km/h on 393 m radius: the last axle centre's mean
  lateral offset from the steer axle centre's path over the last part of the arc (outboard positive).
- **Tracking ability** (``straight``): 1000 m straight at 100 km/h on 3 % crossfall; the standard's road
  roughness is replaced by a seeded band-limited steer disturbance (the model has no road profile). The
  measure is the width of the band swept by the vehicle (body corners and tyre edges) after 200 m.
- **Powertrain**: startability and gradeability A from the vehicle data (drive torque at the wheels and the
  traction limit mu x static drive-axle load; the model has no rolling or aerodynamic resistance, so they are
  upper bounds); gradeability B is not assessable (no resistances and no top speed in the vehicle data);
  acceleration capability by simulation (full drive torque, limited by the engine power, from rest to 100 m).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from . import dynamics as dyn
from ._paths import CONFIG_DIR
from .control.driver import Driver, DriverGains
from .control.trailer_steering import make_trailer_steering
from .dynamics.params import G, build_params
from .metrics import PathHistory
from .roads import Route
from .vehicles import Unladen, Vehicle, load_vehicle

PBS_DIR = CONFIG_DIR / "pbs"
SCHEMES = {"au-pbs": "au-pbs.yaml", "se-hct": "se-hct.yaml"}
LOADS = {"laden": 1.0, "unladen": 0.0}
LEVELS = ("L1", "L2", "L3", "L4")


class PbsError(ValueError):
    """Bad PBS input (scheme file, vehicle, load)."""


@dataclass
class Measure:
    """One PBS measure: ``value`` per load case (``None``: not assessable, ``reason`` says why)."""

    name: str
    unit: str
    value: dict  # load -> float | None
    note: str = ""
    reason: str | None = None
    per_unit: dict | None = None  # load -> list (per unit), where the measure has one
    extra: dict | None = None  # further results by name (load -> value), copied into the card


@dataclass
class Run:
    """Time histories of one manoeuvre for every load case: ``columns[load]`` in the CSV contract of
    ``artic simulate`` (name -> (T,) array), plus extra arrays used by the measures."""

    name: str
    loads: list
    columns: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)


# ---------------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------------
def load_scheme(scheme: str = "au-pbs") -> dict:
    """The scheme's YAML (limits, manoeuvres, sources): a built-in name or a YAML path."""
    from ._yaml import load
    p = Path(SCHEMES[scheme]) if scheme in SCHEMES else Path(scheme)
    if scheme in SCHEMES:
        p = PBS_DIR / p
    if not p.is_file():
        raise PbsError(f"unknown PBS scheme {scheme!r}; built in: {', '.join(SCHEMES)} (or a YAML path)")
    with open(p) as f:
        cfg = load(f.read())
    if not isinstance(cfg, dict) or "measures" not in cfg or "manoeuvres" not in cfg:
        raise PbsError(f"{p}: a PBS scheme needs 'measures' and 'manoeuvres'")
    return cfg


def apply_set(cfg: dict, over: dict) -> dict:
    """``--set`` overrides by dotted key (``manoeuvres.lane_change.speed_kmh=80``); unknown keys are refused."""
    import copy
    cfg = copy.deepcopy(cfg)
    for key, val in over.items():
        parts = key.split(".")
        d = cfg
        for k in parts[:-1]:
            if not isinstance(d, dict) or k not in d:
                raise PbsError(f"--set {key}: no {k!r} in the PBS scheme (keys: {', '.join(d) if isinstance(d, dict) else '-'})")
            d = d[k]
        if not isinstance(d, dict) or parts[-1] not in d:
            raise PbsError(f"--set {key}: no {parts[-1]!r} in the PBS scheme"
                           + (f" (keys here: {', '.join(d)})" if isinstance(d, dict) else ""))
        old = d[parts[-1]]
        if isinstance(old, (int, float)) and not isinstance(old, bool) and \
                (isinstance(val, bool) or not isinstance(val, (int, float))):
            raise PbsError(f"--set {key}: expected a number, got {val!r}")
        if parts[0] == "manoeuvres" and isinstance(val, (int, float)) and not isinstance(val, bool):
            _check_manoeuvre_number(key, parts[-1], float(val))
        d[parts[-1]] = val
    return cfg


# allowed values of a manoeuvre parameter, by the unit its name ends in (checked before any run)
_MANOEUVRE_DOMAINS = (("_kmh", 0.0, 150.0, "km/h"), ("_hz", 0.0, 5.0, "Hz"), ("_m", 0.0, 20000.0, "m"),
                      ("_deg_s", 0.0, 90.0, "deg/s"), ("_s", 0.0, 3600.0, "s"), ("_deg", 0.0, 180.0, "deg"),
                      ("_g", 0.0, 1.0, "g"), ("mu", 0.0, 1.5, ""))
_MAY_BE_ZERO = ("crossfall_pct", "disturbance_steer_rms_deg", "disturbance_seed")


def _check_manoeuvre_number(key: str, name: str, val: float) -> None:
    import math
    if not math.isfinite(val):
        raise PbsError(f"--set {key}: expected a finite number, got {val!r}")
    if name in _MAY_BE_ZERO:
        if val < 0:
            raise PbsError(f"--set {key}: must be >= 0, got {val!r}")
        return
    for suffix, lo, hi, unit in _MANOEUVRE_DOMAINS:
        if name.endswith(suffix):
            if not lo < val <= hi:
                raise PbsError(f"--set {key}: must be in ({lo:g}, {hi:g}] {unit}, got {val!r}".replace(" ,", ","))
            return
    if val < 0:
        raise PbsError(f"--set {key}: must be >= 0, got {val!r}")


def load_cases(vehicle: Vehicle, load: str, cfg: dict) -> dict[str, Vehicle]:
    """The vehicle per load case; units without ``unladen`` data: semitrailers get the scheme's
    ``unladen_semitrailer`` tare, others stay as described (the note of the card says which)."""
    if load not in ("laden", "unladen", "both"):
        raise PbsError(f"--load: laden, unladen or both, got {load!r}")
    names = ["laden", "unladen"] if load == "both" else [load]
    out = {}
    for n in names:
        if n == "laden":
            out[n] = vehicle
            continue
        t = cfg["unladen_semitrailer"]
        units = []
        for u in vehicle.units:
            if u.unladen is None and u.kind == "semitrailer" and u.mass_kg > t["mass_kg"]:
                f = t["mass_kg"] / u.mass_kg
                u = dataclasses.replace(u, unladen=Unladen(
                    mass_kg=t["mass_kg"], sprung_mass_kg=t["mass_kg"] - (u.mass_kg - u.sprung_mass_kg),
                    yaw_inertia_kgm2=u.yaw_inertia_kgm2 * f, roll_inertia_kgm2=u.roll_inertia_kgm2 * f,
                    cg_height_m=t["cg_height_m"]))
            units.append(u)
        out[n] = dataclasses.replace(vehicle, units=tuple(units)).with_load(0.0)
    return out


# ---------------------------------------------------------------------------------------------
# The batched manoeuvre runner
# ---------------------------------------------------------------------------------------------
def _gains(d: dict | None) -> DriverGains:
    d = d or {}
    return DriverGains(preview_m=d.get("preview_m", 0.0), lateral_gain=d.get("lateral_gain", 1.0),
                       heading_gain=d.get("heading_gain", 1.0), speed_gain_per_s=d.get("speed_gain_per_s", 3.0))


class Steering:
    """The trailer-steering controller of a card: ``unsteered``, ``path-following`` or a trained policy
    (``factory(params, driver) -> law``; see :func:`make_steering`). ``make(params, driver)`` gives the law
    ``(state, trail) -> (N, A)`` road-wheel commands for one manoeuvre."""

    def __init__(self, name: str, factory: Callable | None = None):
        self.name = name
        self.factory = factory

    def make(self, params, driver):
        if self.factory is not None:
            return self.factory(params, driver)
        law = make_trailer_steering(self.name, params)
        return lambda state, trail: law(state, trail)


# environments whose trained policies can steer the trailers in the PBS manoeuvres: their observation is built
# by the environment's own ``observe`` from the manoeuvre's state, trail, driver and route
POLICY_ENVS = ("ArticTrailerSteer-v0", "ArticLaneChange-v0")


def _policy_env_id(path: Path) -> str:
    """The environment a model was trained on: the file name's prefix (``ENV_ID_algo.zip``, as shipped) or
    ``env_id`` in the run folder's ``config.yaml`` beside it (``artic train``)."""
    from .envs import ENV_IDS
    for e in ENV_IDS:
        if path.name.startswith(e):
            return e
    from artic_agents.evaluate import model_config
    env_id = (model_config(path) or {}).get("env_id")
    if env_id:
        return str(env_id)
    raise PbsError(f"--trailer-steering {path}: cannot tell which environment the model was trained on (a file "
                   f"name starting with {' or '.join(POLICY_ENVS)}, or env_id in a config.yaml beside it)")


def policy_steering(spec: str) -> Steering:
    """A trained policy (a model .zip path or a shipped model id) as the trailer-steering law: at every step the
    observation of the environment it was trained on is built by that environment's ``observe`` from the
    manoeuvre's state, fifth-wheel trail, driver and route; its action (each steerable trailer axle's angle
    over its limit) is applied as in the environment."""
    try:
        from artic_agents.evaluate import LearnedPolicy, model_path
    except ImportError as e:  # pragma: no cover - artic_agents not importable
        raise PbsError(f"--trailer-steering {spec}: a model needs artic_agents ({e})") from None
    path = model_path(spec)
    if path is None or not Path(path).is_file():
        raise PbsError(f"--trailer-steering {spec}: no such model file or shipped model")
    path = Path(path)
    env_id = _policy_env_id(path)
    if env_id not in POLICY_ENVS:
        raise PbsError(f"--trailer-steering {spec}: trained on {env_id}; artic pbs steers trailers with models of "
                       f"{', '.join(POLICY_ENVS)}")
    cache: dict = {}

    def factory(params, driver):
        from .envs import lane_change, trailer_steer
        task_cls, vec_cls = {"ArticTrailerSteer-v0": (trailer_steer.TrailerSteerTask,
                                                      trailer_steer.ArticTrailerSteerVectorEnv),
                             "ArticLaneChange-v0": (lane_change.LaneChangeTask,
                                                    lane_change.ArticLaneChangeVectorEnv)}[env_id]
        key = params.vehicle.name
        if key not in cache:
            env = vec_cls(num_envs=1, vehicle=params.vehicle)  # spaces and vehicle checks of the environment
            try:
                cache[key] = LearnedPolicy(path, env)
            except ValueError as e:
                raise PbsError(str(e).replace("--controller", "--trailer-steering")) from None
            finally:
                env.close()
        policy = cache[key]
        N, A = params.n_envs, params.n_axles
        # the environment's own task builds the observation: its frame of the manoeuvre's state, on the
        # manoeuvre's parameters, route, driver and fifth-wheel trail (which the manoeuvre grows itself)
        task = task_cls(num_envs=N, vehicle=params.vehicle, model=params.model)
        task.params, task.routes, task.driver = params, driver.route, driver
        axles = task.trailer_steer_axles
        task.limits = params.axle_field("smax")[:, axles]
        first = [True]

        def law(state, trail):
            task.state, task.trail = state, trail
            task.frame = task.build_frame(np.ones(N, bool) if first[0] else None, grow_trail=False)
            first[0] = False
            act = np.clip(np.asarray(policy(task.observe()), float).reshape(N, len(axles)), -1.0, 1.0)
            cmd = np.zeros((N, A))
            cmd[:, axles] = act * task.limits
            return cmd
        return law

    return Steering(path.name, factory)


def make_steering(spec: str) -> Steering:
    if spec in ("unsteered", "path-following"):
        return Steering(spec)
    from .envs import ENV_IDS
    if str(spec).endswith(".zip") or str(spec).startswith(tuple(ENV_IDS)):
        return policy_steering(spec)
    raise PbsError(f"--trailer-steering: unsteered, path-following, a shipped model id (artic list) or a MODEL.zip, "
                   f"got {spec!r}")


def simulate(name: str, cases: dict[str, Vehicle], route: Route, speed_kmh: float, duration_s: float, cfg: dict,
             steering: Steering, mu: float, gains: DriverGains, camber_rad: float = 0.0, grade_rad: float = 0.0,
             steer_override: Callable | None = None, drive_override: Callable | None = None,
             stop: Callable | None = None, initial_speed_kmh: float | None = None, progress=None) -> Run:
    """Run the load cases side by side (environment k = ``list(cases)[k]``) on ``route`` for ``duration_s``.

    The driver (``gains``) steers the prime mover's steer axles along the route and holds ``speed_kmh``;
    ``steer_override(t, delta) -> delta`` replaces or modifies its steer command (open-loop manoeuvres),
    ``drive_override(t, state, params, driver) -> (drive, brake)`` its speed control; ``stop(t, cols, state) -> bool``
    ends the run early. Returns the CSV columns per load case (``scenarios.frame_columns`` plus ``s_m``,
    ``lateral_error_m``, ``speed_kmh``); ``extra["fzqs"][load]`` the quasi-static wheel loads (T, A, 2)."""
    from .scenarios import frame_columns
    loads = list(cases)
    vehicles = [cases[k] for k in loads]
    N = len(vehicles)
    params = build_params(vehicles, model=cfg.get("model", "yaw-roll"), mu=mu, grade_rad=grade_rad,
                          camber_rad=camber_rad)
    dt, nsub = float(cfg["dt"]), int(cfg["substeps"])
    u = speed_kmh / 3.6
    u0 = u if initial_speed_kmh is None else initial_speed_kmh / 3.6
    xy0, h0, _ = route.at(0.0)
    x_front = params.axle_field("x")[0, 0]
    start = xy0 - x_front * np.array([math.cos(h0), math.sin(h0)])
    state = dyn.initial_state(params, speed=u0, yaw=float(h0), x=start[0], y=start[1])
    driver = Driver(route, params, gains)
    driver.reset(state)
    law = steering.make(params, driver)
    trail = PathHistory(N, ds=0.2, max_points=4096)
    geo = dyn.geometry(state, params)
    lead = (lambda g: g["hitch"][:, 0]) if params.n_couplings else (lambda g: g["cg"][:, 0])
    trail.reset(lead(geo), state.yaw[:, 0])
    steer0 = [a for a in range(params.n_axles) if params.axle_unit[a] == 0 and params.axle_field("smax")[0, a] > 0]
    inputs = dyn.Inputs.zeros(params)
    rows: list[dict] = []
    fzqs: list[np.ndarray] = []  # quasi-static wheel loads (N, A, 2) per sample (not in the CSV)

    def record(st, g):
        if params.n_units > 1:
            off = np.stack([trail.offset(g["rear"][:, i]) for i in range(1, params.n_units)], axis=1)
        else:
            off = np.zeros((N, 0))
        cols = frame_columns(st, params, g, off)
        cols["s_m"] = driver.front_s() if driver.last is not None else np.zeros(N)
        cols["lateral_error_m"] = driver.last.lateral.copy() if driver.last is not None else np.zeros(N)
        cols["speed_kmh"] = st.vel[:, 0, 0] * 3.6
        rows.append(cols)
        fzqs.append(st.tyre[..., dyn.T_FZQS].copy())

    n_steps = int(round(duration_s / dt))
    driver.steer(state)
    record(state, geo)
    error = None
    try:
        for _ in range(n_steps):
            t = float(state.t[0])
            delta, _ = driver.steer(state)
            if steer_override is not None:
                delta = steer_override(t, delta)
            inputs.steer[:] = law(state, trail)
            for a in steer0:
                inputs.steer[:, a] = delta
            if drive_override is not None:
                inputs.drive[:], inputs.brake[:] = drive_override(t, state, params, driver)
            else:
                inputs.drive[:], inputs.brake[:] = driver.speed(state, u)
            state = dyn.step(state, inputs, params, dt, nsub)
            geo = dyn.geometry(state, params)
            trail.append(lead(geo))
            record(state, geo)
            if progress is not None:
                progress(1)
            if stop is not None and stop(float(state.t[0]), rows[-1], state):
                break
    except dyn.NonFiniteStateError as e:  # the rows before it stay; the measures say the run failed
        error = e
    run = Run(name, loads)
    keys = list(rows[0])
    for k, load in enumerate(loads):
        run.columns[load] = {c: np.array([r[c][k] for r in rows]) for c in keys}
    q = np.stack(fzqs)
    run.extra["fzqs"] = {load: q[:, k] for k, load in enumerate(loads)}
    run.extra["params"] = params
    run.extra["error"] = None if error is None else str(error)
    return run


# ---------------------------------------------------------------------------------------------
# Geometry helpers: body corners and tyre outer edges from the columns
# ---------------------------------------------------------------------------------------------
def _edge_offsets(v: Vehicle, cfg: dict) -> list[float]:
    """Half-width of each axle to its tyres' outer edge, m."""
    w, ds = float(cfg["tyre_section_width_m"]), float(cfg["dual_spacing_m"])
    return [a.track_m / 2 + (ds / 2 if a.tyres_per_side == 2 else 0.0) + w / 2 for _, _, a in v.axle_list]


def outline_points(cols: dict, v: Vehicle, cfg: dict) -> dict[str, np.ndarray]:
    """World points (T, K, 2) of the vehicle's outline: ``corners`` (4 per unit: front-left, front-right,
    rear-left, rear-right) and ``tyres`` (left and right outer tyre edge of every axle)."""
    corners, tyres = [], []
    for i, u in enumerate(v.units):
        x, y, psi = cols[f"unit{i}_x"], cols[f"unit{i}_y"], cols[f"unit{i}_yaw"]
        c, s = np.cos(psi), np.sin(psi)
        for bx in (u.front_x_m, u.rear_x_m):
            for by in (u.width_m / 2, -u.width_m / 2):
                corners.append(np.stack([x + c * bx - s * by, y + s * bx + c * by], axis=-1))
    edges = _edge_offsets(v, cfg)
    for g, (i, k, a) in enumerate(v.axle_list):
        ax, ay, psi = cols[f"unit{i}_axle{k}_x"], cols[f"unit{i}_axle{k}_y"], cols[f"unit{i}_yaw"]
        for by in (edges[g], -edges[g]):
            tyres.append(np.stack([ax - np.sin(psi) * by, ay + np.cos(psi) * by], axis=-1))
    return {"corners": np.stack(corners, axis=1), "tyres": np.stack(tyres, axis=1)}


def route_frame(route: Route, pts: np.ndarray, chunk: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    """Distance along and signed lateral offset (left +) of points (..., 2) from the route (whole-route search)."""
    shape = pts.shape[:-1]
    if len(route.segments) == 1 and route.segments[0][0] == "straight" and abs(route.heading[0]) < 1e-12:
        return pts[..., 0] - route.xy[np.searchsorted(route.s, 0.0), 0], pts[..., 1] - route.xy[0, 1]
    flat = pts.reshape(-1, 2)
    s = np.empty(len(flat))
    lat = np.empty(len(flat))
    for k in range(0, len(flat), chunk):
        p = route.project(flat[k:k + chunk])
        s[k:k + chunk], lat[k:k + chunk] = p.s, p.lateral
    return s.reshape(shape), lat.reshape(shape)


def swept_width(s: np.ndarray, lat: np.ndarray, station_m: float = 0.5, s_min=-np.inf, s_max=np.inf) -> float:
    """Largest width of the band swept by points at (s, lateral): per station of ``station_m`` along the
    route, the largest lateral minus the smallest over every point and time."""
    s, lat = s.ravel(), lat.ravel()
    keep = (s >= s_min) & (s <= s_max)
    s, lat = s[keep], lat[keep]
    if s.size == 0:
        return float("nan")
    k = np.floor((s - s.min()) / station_m).astype(np.int64)
    nb = int(k.max()) + 1
    hi = np.full(nb, -np.inf)
    lo = np.full(nb, np.inf)
    np.maximum.at(hi, k, lat)
    np.minimum.at(lo, k, lat)
    ok = np.isfinite(hi) & np.isfinite(lo)
    return float((hi[ok] - lo[ok]).max())


# ---------------------------------------------------------------------------------------------
# Measures
# ---------------------------------------------------------------------------------------------
def low_speed_turn_route(v: Vehicle, m: dict) -> Route:
    edge = _edge_offsets(v, {"tyre_section_width_m": m["_w"], "dual_spacing_m": m["_ds"]})[0]
    length = v.units[0].front_x_m - sum(c.front_x_m - c.rear_x_m for c in v.couplings) - v.units[-1].rear_x_m
    radius = float(m["outer_steer_tyre_radius_m"]) - edge
    return Route([{"straight": {"length_m": float(m["approach_m"])}},
                  {"arc": {"radius_m": radius, "angle_deg": float(m["angle_deg"])}},
                  {"straight": {"length_m": float(m["exit_lengths"]) * length}}], ds=0.25, lead_m=length + 5.0,
                 tail_m=50.0)


def _length(v: Vehicle) -> float:
    return v.units[0].front_x_m - sum(c.front_x_m - c.rear_x_m for c in v.couplings) - v.units[-1].rear_x_m


def measure_low_speed(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    """Low-speed swept path, frontal swing, tail swing and steer-tyre friction demand (module docstring)."""
    m = dict(cfg["manoeuvres"]["low_speed_turn"], _w=cfg["tyre_section_width_m"], _ds=cfg["dual_spacing_m"])
    v0 = next(iter(cases.values()))
    route = low_speed_turn_route(v0, m)
    u = float(m["speed_kmh"]) / 3.6
    dur = route.length / u + 2.0
    run = simulate("low-speed-turn", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   _gains(m.get("driver")), progress=progress)
    run.extra["route"] = route
    run.extra["length_m"] = _length(v0)
    arc = route.segments[1][1]
    run.extra["turn_end_s"] = float(m["approach_m"]) + arc["radius_m"] * math.radians(abs(arc["angle_deg"]))
    lssp, fs, ts, fd, ts_units = {}, {}, {}, {}, {}
    steer_axles = [g for g, (i, _, a) in enumerate(v0.axle_list) if i == 0 and a.steerable]
    for load, v in cases.items():
        cols = run.columns[load]
        pts = outline_points(cols, v, cfg)
        allp = np.concatenate([pts["corners"], pts["tyres"]], axis=1)
        s, lat = route_frame(route, allp)
        lssp[load] = swept_width(s, lat)
        run.extra[f"outline_{load}"] = allp
        # frontal swing: outer (right, the turn is to the left) front corner of the prime mover beyond the outer
        # steer tyre edge's path, both as lateral offsets from the route (radial in the arc)
        s_c, lat_c = route_frame(route, pts["corners"][:, 1])
        g0 = steer_axles[0]
        s_t, lat_t = route_frame(route, pts["tyres"][:, 2 * g0 + 1])
        in_turn = (s_c > float(m["approach_m"]) - 1.0)
        outer_tyre = float(np.max(-lat_t))  # the outer steer tyre edge's largest outward offset
        fs[load] = max(float(np.max(-lat_c[in_turn])) - outer_tyre, 0.0) if in_turn.any() else 0.0
        # tail swing: each unit's outer rear corner beyond its approach line (y = -W/2 in the route's start frame)
        xy0, h0, _ = route.at(0.0)
        nrm = np.array([-math.sin(h0), math.cos(h0)])
        per = []
        for i, un in enumerate(v.units):
            rr = pts["corners"][:, 4 * i + 3]
            y = (rr - xy0) @ nrm
            per.append(max(float(np.max(-y - un.width_m / 2)), 0.0))
        ts[load] = max(per)
        ts_units[load] = per
        # steer-tyre friction demand
        mu = float(m["mu"])
        fx = sum(cols[f"unit0_axle{k}{S}_fx"] for k in range(len(steer_axles)) for S in "LR")
        fy = sum(cols[f"unit0_axle{k}{S}_fy"] for k in range(len(steer_axles)) for S in "LR")
        fz = sum(cols[f"unit0_axle{k}{S}_fz"] for k in range(len(steer_axles)) for S in "LR")
        dem = np.hypot(fx, fy) / np.maximum(mu * fz, 1.0)
        fd[load] = 100.0 * float(np.max(dem[1:]))
    note = "90-degree turn, outer steer tyre edge on 12.5 m, 5 km/h; body corners and tyre outer edges"
    return [Measure("low_speed_swept_path_m", "m", lssp, note),
            Measure("frontal_swing_m", "m", fs, "prime mover's outer front corner beyond the outer steer tyre's path"),
            Measure("tail_swing_m", "m", ts, "largest over the units", per_unit=ts_units),
            Measure("steer_tyre_friction_demand_pct", "%", fd,
                    "steer tyres' resultant horizontal force over mu = 0.8 times their load")], run


def rearmost_units(params) -> list[int]:
    from .envs.lane_change import rearmost_roll_coupled_units
    return rearmost_roll_coupled_units(params)


def _group_ay(cols: dict, params, units: list[int]) -> np.ndarray:
    w = params.unit_field("ms")[0, units] * params.unit_field("h")[0, units]
    w = w / w.sum()
    return sum(wk * cols[f"unit{i}_ay"] for wk, i in zip(w, units))


def measure_rollover(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    """Static rollover threshold from a slowly increasing steady turn (module docstring)."""
    from .envs.lane_change import static_rollover_threshold
    m = cfg["manoeuvres"]["rollover"]
    u = float(m["speed_kmh"]) / 3.6
    dur = float(m["max_steer_deg"]) / float(m["steer_rate_deg_s"])
    route = Route([{"straight": {"length_m": u * dur + 50.0}}], ds=1.0, lead_m=60.0)
    rate = math.radians(float(m["steer_rate_deg_s"]))
    v0 = next(iter(cases.values()))
    probe = build_params(v0)
    U = probe.n_units
    axle_unit = probe.axle_unit
    nonsteer = np.array([probe.axle_field("smax")[0, a] == 0 or axle_unit[a] > 0 for a in range(probe.n_axles)])
    groups = roll_coupled_groups(probe)
    lift_ltr = float(m["lift_ltr"])

    def group_ltr(fz, units):
        """|right - left| / total quasi-static load of the non-steer wheels of ``units``; fz (..., A, 2)."""
        sel = np.array([axle_unit[a] in units and nonsteer[a] for a in range(len(nonsteer))])
        left, right = fz[..., sel, 0].sum(axis=-1), fz[..., sel, 1].sum(axis=-1)
        return np.abs(right - left) / np.maximum(right + left, 1e-9)  # beyond 1 once a side is "negative"

    def stop(t, c, state):
        fz = state.tyre[..., dyn.T_FZQS]
        return all(bool(np.all(group_ltr(fz, g) >= lift_ltr)) for g in groups)

    run = simulate("rollover", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   DriverGains(), steer_override=lambda t, d: np.full_like(d, rate * t), stop=stop,
                   progress=progress)
    params = run.extra["params"]
    srt, srt_rrcu, per_group, per_unit, notes = {}, {}, {}, {}, []
    for k, (load, v) in enumerate(cases.items()):
        cols = run.columns[load]
        fq = run.extra["fzqs"][load]
        vals = []
        for g in groups:
            body = [i for i in g if i > 0] or g  # a semitrailer group's a_y: its trailers' (the prime mover steers)
            ay = np.abs(_group_ay(cols, params, body)) / G
            ltr_g = group_ltr(fq, g)
            lift = np.nonzero(ltr_g >= lift_ltr)[0]
            if lift.size:  # interpolated to the crossing
                n = lift[0]
                vals.append(float(np.interp(lift_ltr, ltr_g[n - 1:n + 1], ay[n - 1:n + 1])) if n > 0 else float(ay[n]))
            else:
                vals.append(static_rollover_threshold(build_params(v), g))
                notes.append(f"{load}, {'+'.join(v.units[i].name for i in g)}: no lift-off before the tyres saturated "
                             f"(max {ay.max():.2f} g): the data-based estimate of lane_change.static_rollover_threshold")
            run.extra[f"ltr_{load}_{'-'.join(map(str, g))}"] = ltr_g
        per_group[load] = vals
        srt[load] = min(vals)
        srt_rrcu[load] = vals[-1]
        pu = []
        for i in range(U):
            li = np.nonzero(group_ltr(fq, [i]) >= lift_ltr)[0]
            pu.append(float(abs(cols[f"unit{i}_ay"][li[0]]) / G) if li.size else None)
        per_unit[load] = pu
    names = ", ".join("+".join(v0.units[i].name for i in g) for g in groups)
    note = ("slowly increasing steady turn (ramp steer at %.0f km/h, %.1f deg/s), not a tilt table; the lowest over "
            "the roll-coupled units (%s; the last is the rearmost, whose SRT sets the RA limit); lift-off when the load "
            "transfer ratio of a unit's non-steer wheels reaches %.2f; per unit: its own wheels alone, null if they "
            "did not lift" % (float(m["speed_kmh"]), float(m["steer_rate_deg_s"]), names, lift_ltr))
    if notes:
        note += "; " + "; ".join(notes)
    return [Measure("static_rollover_threshold_g", "g", srt, note, per_unit=per_unit,
                    extra={"rearmost_roll_coupled_unit_g": srt_rrcu, "per_roll_coupled_unit_g": per_group})], run


def roll_coupled_groups(params) -> list[list[int]]:
    """The roll-coupled units, front to rear: units joined by roll-stiff couplings (fifth wheels, B-links) form
    one (a semitrailer with its prime mover or dolly); the last is the rearmost roll-coupled unit (with the prime
    mover, for a tractor-semitrailer)."""
    groups = [[0]]
    for j in range(params.n_couplings):
        if params.coupling_field("kroll")[0, j] > 0:
            groups[-1].append(j + 1)
        else:
            groups.append([j + 1])
    return groups


def measure_lane_change(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    """Rearward amplification and high-speed transient off-tracking in the PBS single lane change."""
    from .envs.lane_change import pbs_lane_change_route
    m = cfg["manoeuvres"]["lane_change"]
    u = float(m["speed_kmh"]) / 3.6
    f = float(m["frequency_hz"])
    offset = float(m["path_peak_g"]) * G / (2.0 * math.pi * f * f)
    route = pbs_lane_change_route(float(m["approach_m"]), u / f, offset, float(m["exit_m"]))
    dur = route.length / u
    run = simulate("lane-change", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   _gains(m.get("driver")), progress=progress)
    params = run.extra["params"]
    rr = rearmost_units(params)
    ra, ra_yaw, hsto, peak = {}, {}, {}, {}
    dt = float(cfg["dt"])
    v0 = next(iter(cases.values()))
    x_steer = v0.units[0].axles[0].x_m
    last = f"unit{v0.n_units - 1}_axle{len(v0.units[-1].axles) - 1}_y"
    for load in cases:
        c = run.columns[load]
        a_steer, a_rear = lane_change_accelerations(c, params, rr, x_steer, dt)
        peak[load] = float(np.max(np.abs(a_steer)) / G)
        ra[load] = float(np.max(np.abs(a_rear)) / np.max(np.abs(a_steer)))
        y_last = np.sign(offset) * c[last]
        y_steer_final = np.sign(offset) * c["unit0_axle0_y"][-1]
        hsto[load] = max(float(np.max(y_last) - y_steer_final), 0.0)
        ra_yaw[load] = float(np.max(np.abs(c[f"unit{v0.n_units - 1}_yaw_rate"])) / np.max(np.abs(c["unit0_yaw_rate"])))
        run.extra[f"a_steer_{load}"], run.extra[f"a_rear_{load}"] = a_steer, a_rear
    run.extra["route"] = route
    names = "+".join(v0.units[i].name for i in rr)
    pk = ", ".join(f"{k} {v:.3f} g" for k, v in peak.items())
    return [Measure("rearward_amplification", "-", ra,
                    f"single lane change {float(m['speed_kmh']):.0f} km/h, {f} Hz; rearmost roll-coupled unit "
                    f"{names}; steer-axle peak {pk}"),
            Measure("high_speed_transient_offtracking_m", "m", hsto, "last axle beyond the steer axle's final line"),
            Measure("rearward_amplification_yaw_rate", "-", ra_yaw,
                    f"single lane change {float(m['speed_kmh']):.0f} km/h, {f} Hz; peak |yaw rate| of the last unit "
                    f"over the tractor's; steer-axle peak {pk}")], run


def lane_change_accelerations(c: dict, params, rr: list[int], x_steer: float, dt: float):
    """(steer axle, rearmost roll-coupled unit) lateral accelerations at the middle of every step, m/s^2, from
    the columns (as ArticLaneChange-v0 computes them online)."""
    ay0 = c["unit0_ay"]
    mid0 = 0.5 * (ay0[1:] + ay0[:-1])
    r = c["unit0_yaw_rate"]
    a_steer = mid0 + x_steer * np.diff(r) / dt
    a = _group_ay(c, params, rr)
    a_rear = 0.5 * (a[1:] + a[:-1])
    return a_steer, a_rear


def _zeta(A: float) -> float:
    if A <= 1.0:
        return 0.0
    la = math.log(A)
    return la / math.sqrt(math.pi ** 2 + la ** 2)


def log_decrement_damping(signal: np.ndarray, min_fraction: float = 0.05) -> tuple[float | None, bool]:
    """Damping ratio from the successive peaks of a decaying oscillation (alternating extrema of ``signal``):
    zeta = ln A / sqrt(pi^2 + ln^2 A), A the mean ratio of successive peak magnitudes; peaks below
    ``min_fraction`` of the first are ignored. Returns (zeta, lower_bound): when only the first peak is above
    the fraction the decay is too fast to measure and zeta is the lower bound that a ratio of 1 / min_fraction
    gives (lower_bound True); (None, False) without any peak."""
    x = np.asarray(signal, float)
    d = np.diff(x)
    idx = [k for k in range(1, len(x) - 1) if (d[k - 1] > 0 >= d[k]) or (d[k - 1] < 0 <= d[k])]
    peaks, last_sign = [], 0
    for k in idx:
        sg = np.sign(x[k])
        if sg == 0:
            continue
        if sg == last_sign:  # keep the larger of two same-sign extrema
            if abs(x[k]) > abs(peaks[-1]):
                peaks[-1] = x[k]
            continue
        peaks.append(x[k])
        last_sign = sg
    mags = np.abs(np.array(peaks))
    if mags.size == 0:
        return None, False
    mags = mags[mags >= min_fraction * mags[0]]
    if mags.size < 2:
        return _zeta(1.0 / min_fraction), True
    return _zeta(float(np.mean(mags[:-1] / mags[1:]))), False


def linear_modes(vehicle: Vehicle, speed_kmh: float = 100.0, dt: float = 0.05, substeps: int = 10,
                 settle_steps: int = 60, rel_eps: float = 1e-5) -> list[tuple[float, float]]:
    """(frequency Hz, damping ratio) of the oscillatory modes of the model linearised about straight running at
    ``speed_kmh`` with no inputs: the Jacobian of one ``step`` over every state field but time and position, by
    central differences (all perturbations side by side as one batch), and its eigenvalues z:
    f = |arg z| / (2 pi dt), zeta = -ln|z| / sqrt(ln^2|z| + arg^2 z)."""
    p1 = build_params(vehicle, 1)
    st = dyn.initial_state(p1, speed=speed_kmh / 3.6)
    for _ in range(settle_steps):
        st = dyn.step(st, dyn.Inputs.zeros(p1), p1, dt, substeps)
    names = [f.name for f in dataclasses.fields(st) if f.name not in ("t", "pos")]
    sizes = [getattr(st, n)[0].size for n in names]

    def flat(x):
        return np.concatenate([getattr(x, n).reshape(x.n_envs, -1) for n in names], axis=1)

    x0 = flat(st)[0]
    K = x0.size
    P = build_params([vehicle] * (2 * K))
    S = st.select(np.zeros(2 * K, int))
    eps = rel_eps * np.maximum(1.0, np.abs(x0))
    X = np.repeat(x0[None], 2 * K, axis=0)
    X[np.arange(K), np.arange(K)] += eps
    X[K + np.arange(K), np.arange(K)] -= eps
    o = 0
    for n, sz in zip(names, sizes):
        a = getattr(S, n)
        a[:] = X[:, o:o + sz].reshape(a.shape)
        o += sz
    Y = flat(dyn.step(S, dyn.Inputs.zeros(P), P, dt, substeps))
    z = np.linalg.eigvals(((Y[:K] - Y[K:]) / (2 * eps)[:, None]).T)
    out = set()
    for q in z:
        ang, mag = abs(float(np.angle(q))), abs(q)
        if ang > 1e-3 and mag > 1e-9:
            out.add((ang / (2 * math.pi * dt), -math.log(mag) / math.hypot(math.log(mag), ang)))
    return sorted(out)


def measure_yaw_damping(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    """Yaw damping ratio from a pulse steer at 100 km/h (module docstring)."""
    m = cfg["manoeuvres"]["pulse_steer"]
    u = float(m["speed_kmh"]) / 3.6
    t0, tp = float(m["settle_s"]), float(m["pulse_s"])
    dur = t0 + tp + float(m["record_s"])
    route = Route([{"straight": {"length_m": u * dur + 100.0}}], ds=1.0, lead_m=60.0)
    amp = math.radians(float(m["pulse_deg"]))

    def steer(t, d):
        if t0 <= t < t0 + tp:
            return np.full_like(d, amp * math.sin(math.pi * (t - t0) / tp))
        return np.zeros_like(d)

    run = simulate("pulse-steer", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   DriverGains(), steer_override=steer, progress=progress)
    v0 = next(iter(cases.values()))
    zeta, per, bounds = {}, {}, []
    for load in cases:
        c = run.columns[load]
        after = c["t"] >= t0 + tp
        res = [log_decrement_damping(c[f"unit{i}_yaw_rate"][after], float(m["min_peak_fraction"]))
               for i in range(v0.n_units)]
        per[load] = [z for z, _ in res]
        ok = [(z, b) for z, b in res if z is not None]
        zeta[load] = min(z for z, _ in ok) if ok else None
        if ok and min(ok)[1]:
            bounds.append(load)
    note = ("pulse steer %.0f km/h, %.1f deg for %.1f s; peaks of each unit's yaw rate after the pulse, the lowest "
            "over the units" % (float(m["speed_kmh"]), float(m["pulse_deg"]), tp))
    if bounds:
        note += (f"; {', '.join(bounds)}: a lower bound (no second peak above {float(m['min_peak_fraction']):.0%} of "
                 "the first: the decay is faster than the measure resolves)")
    return [Measure("yaw_damping_ratio", "-", zeta, note, per_unit=per)], run


def measure_steady_offtracking(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    m = cfg["manoeuvres"]["steady_turn"]
    u = float(m["speed_kmh"]) / 3.6
    R, ang = float(m["radius_m"]), float(m["angle_deg"])
    route = Route([{"straight": {"length_m": float(m["approach_m"])}}, {"arc": {"radius_m": R, "angle_deg": ang}}],
                  ds=1.0, lead_m=60.0, tail_m=100.0)
    arc = math.radians(ang) * R
    dur = (float(m["approach_m"]) + arc) / u
    run = simulate("steady-turn", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   _gains(m.get("driver")), progress=progress)
    v0 = next(iter(cases.values()))
    last = (v0.n_units - 1, len(v0.units[-1].axles) - 1)
    out = {}
    s_end0 = float(m["approach_m"]) + (1.0 - float(m["measure_last_fraction"])) * arc
    for load in cases:
        c = run.columns[load]
        pts = np.stack([c[f"unit{last[0]}_axle{last[1]}_x"], c[f"unit{last[0]}_axle{last[1]}_y"]], axis=-1)
        front = np.stack([c["unit0_axle0_x"], c["unit0_axle0_y"]], axis=-1)
        _, lat_last = route_frame(route, pts)
        _, lat_front = route_frame(route, front)
        win = c["s_m"] >= s_end0
        # outboard (to the right of a left turn) positive
        out[load] = float(np.mean(-(lat_last[win] - lat_front[win]))) if win.any() else None
    return [Measure("high_speed_steady_offtracking_m", "m", out,
                    f"{float(m['speed_kmh']):.0f} km/h on {R:.0f} m ({u * u / R / G:.2f} g); last axle centre "
                    "outboard of the steer axle's path")], run


def _disturbance(m: dict, dt: float, n: int) -> np.ndarray:
    """Band-limited steer disturbance (rad) of the tracking-ability run: seeded white noise filtered to the band
    by FFT and scaled to the rms."""
    rng = np.random.default_rng(int(m["disturbance_seed"]))
    x = rng.standard_normal(n)
    X = np.fft.rfft(x)
    f = np.fft.rfftfreq(n, dt)
    lo, hi = m["disturbance_band_hz"]
    X[(f < lo) | (f > hi)] = 0.0
    y = np.fft.irfft(X, n)
    y *= math.radians(float(m["disturbance_steer_rms_deg"])) / max(float(np.sqrt(np.mean(y ** 2))), 1e-12)
    return y


def measure_tracking(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    m = cfg["manoeuvres"]["straight"]
    u = float(m["speed_kmh"]) / 3.6
    L = float(m["length_m"])
    route = Route([{"straight": {"length_m": L}}], ds=1.0, lead_m=60.0)
    dt = float(cfg["dt"])
    dur = L / u
    dist = _disturbance(m, dt, int(round(dur / dt)) + 2)
    camber = math.atan(float(m["crossfall_pct"]) / 100.0)
    run = simulate("straight", cases, route, float(m["speed_kmh"]), dur, cfg, steering, float(m["mu"]),
                   _gains(m.get("driver")), camber_rad=camber,
                   steer_override=lambda t, d: d + dist[min(int(round(t / dt)), len(dist) - 1)], progress=progress)
    out, dev = {}, {}
    for load, v in cases.items():
        c = run.columns[load]
        pts = outline_points(c, v, cfg)
        allp = np.concatenate([pts["corners"], pts["tyres"]], axis=1)
        s, lat = route_frame(route, allp)
        win = c["s_m"] >= float(m["settle_m"])
        out[load] = float(lat[win].max() - lat[win].min()) if win.any() else None
        last = f"unit{v.n_units - 1}_axle{len(v.units[-1].axles) - 1}_y"
        dev[load] = float(np.max(np.abs(c[last][win] - c["unit0_axle0_y"][win]))) if win.any() else None
    return [Measure("tracking_deviation_m", "m", dev, f"{float(m['speed_kmh']):.0f} km/h, "
                    f"{float(m['crossfall_pct']):.1f} % crossfall, mu {float(m['mu'])}: largest lateral offset of the "
                    "last axle centre from the steer axle's"),
            Measure("tracking_ability_m", "m", out,
                    f"{float(m['speed_kmh']):.0f} km/h, {float(m['crossfall_pct']):.0f} % crossfall, seeded steer "
                    f"disturbance {float(m['disturbance_steer_rms_deg'])} deg rms in place of the standard's road "
                    "profile; width swept by body and tyres")], run


def measure_powertrain(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run | None]:
    m = cfg["manoeuvres"]["powertrain"]
    mu = float(m["mu"])
    start, grade = {}, {}
    for load, v in cases.items():
        p = build_params(v)
        fz = dyn.static_loads(p)[0].sum(axis=1)
        driven = [g for g, (_, _, a) in enumerate(v.axle_list) if a.driven]
        if not driven or v.max_drive_torque_Nm <= 0:
            start[load] = grade[load] = None
            continue
        r = v.axle_list[driven[0]][2]
        radius = v.tyres[r.tyre].radius_m
        F = min(v.max_drive_torque_Nm / radius, mu * float(fz[driven].sum()))
        W = v.total_mass_kg * G
        th = math.asin(min(F / W, 1.0))
        start[load] = grade[load] = 100.0 * math.tan(th)
    # acceleration capability: full drive torque from rest, time to the distance
    dist = float(m["acceleration_distance_m"])
    route = Route([{"straight": {"length_m": dist + 50.0}}], ds=1.0, lead_m=60.0)

    def full(t, state, params, driver):
        return params.misc_field("maxdrive").copy(), np.zeros((params.n_envs, params.n_axles, 2))

    run = simulate("acceleration", cases, route, 0.0, float(m["acceleration_max_s"]), cfg, steering, mu,
                   DriverGains(), drive_override=full, initial_speed_kmh=0.1,
                   stop=lambda t, c, st: bool(np.all(c["s_m"] >= dist)), progress=progress)
    acc = {}
    for load in cases:
        c = run.columns[load]
        hit = np.nonzero(c["s_m"] >= dist)[0]
        acc[load] = float(np.interp(dist, c["s_m"][hit[0] - 1:hit[0] + 1], c["t"][hit[0] - 1:hit[0] + 1])) \
            if hit.size and hit[0] > 0 else None
    why = "the model has no rolling or aerodynamic resistance, no gearbox: upper bound"
    ms = [Measure("startability_pct", "%", start, f"drive torque at the wheels and mu = {mu} x drive-axle load; {why}"),
          Measure("gradeability_pct", "%", grade, f"gradeability A (maintain motion), as startability; {why}"),
          Measure("gradeability_speed_kmh", "km/h", {k: None for k in cases}, reason=
                  "not assessable: the vehicle data have no rolling or aerodynamic resistance and no top speed"),
          Measure("acceleration_capability_s", "s", acc, f"full drive torque (power-limited) from rest to {dist:.0f} m; {why}")]
    return ms, run


def measure_brake_turn(cases, cfg, steering, progress=None) -> tuple[list[Measure], Run]:
    """Braking stability in a turn (the Swedish proposal; the ArticBrakeBend-v0 kind of manoeuvre): at the start of
    a curve of ``radius_m`` entered at ``speed_kmh`` the driver brakes to standstill (service brakes, load-
    proportional distribution standing in for EBS/ABS, deceleration demand ``decel_g``) while steering along it;
    the measure is the largest lateral deviation of any axle centre from the route until standstill."""
    from .control.driver import service_brake
    m = cfg["manoeuvres"]["brake_turn"]
    u = float(m["speed_kmh"]) / 3.6
    R = float(m["radius_m"])
    appr = float(m["approach_m"])
    route = Route([{"straight": {"length_m": appr}}, {"arc": {"radius_m": R, "angle_deg": 90.0}}], ds=0.5,
                  lead_m=60.0, tail_m=100.0)
    t_b = appr / u
    decel = float(m["decel_g"]) * G
    fz0 = {}

    def brake(t, state, params, driver):
        if t < t_b:
            return driver.speed(state, u)
        if "fz" not in fz0:
            fz0["fz"] = static_loads_of(params)
        return np.zeros(params.n_envs), service_brake(params, fz0["fz"], np.full(params.n_envs, decel))

    run = simulate("brake-turn", cases, route, float(m["speed_kmh"]), t_b + 3.0 * u / decel, cfg, steering,
                   float(m["mu"]), _gains(m.get("driver")), drive_override=brake,
                   stop=lambda t, c, st: t > t_b and bool(np.all(c["speed_kmh"] < 1.0)), progress=progress)
    out = {}
    v0 = next(iter(cases.values()))
    for load, v in cases.items():
        c = run.columns[load]
        pts = np.stack([np.stack([c[f"unit{i}_axle{k}_x"], c[f"unit{i}_axle{k}_y"]], -1) for i, k, _ in v.axle_list], 1)
        _, lat = route_frame(route, pts)
        out[load] = float(np.max(np.abs(lat[c["t"] >= t_b])))
    return [Measure("braking_in_a_turn_deviation_m", "m", out,
                    f"brake at {float(m['decel_g'])} g from {float(m['speed_kmh']):.0f} km/h entering a {R:.0f} m curve "
                    f"on mu {float(m['mu'])}; largest lateral deviation of an axle centre from the route "
                    f"({v0.n_axles} axles) until standstill")], run


def static_loads_of(params) -> np.ndarray:
    return dyn.static_loads(params)


# each manoeuvre's function and the measures it gives; a scheme runs those whose measures it lists
MEASURE_OUTPUTS = {
    "measure_low_speed": ("low_speed_swept_path_m", "frontal_swing_m", "tail_swing_m", "steer_tyre_friction_demand_pct"),
    "measure_rollover": ("static_rollover_threshold_g",),
    "measure_lane_change": ("rearward_amplification", "high_speed_transient_offtracking_m",
                            "rearward_amplification_yaw_rate"),
    "measure_yaw_damping": ("yaw_damping_ratio",),
    "measure_steady_offtracking": ("high_speed_steady_offtracking_m",),
    "measure_tracking": ("tracking_ability_m", "tracking_deviation_m"),
    "measure_powertrain": ("startability_pct", "gradeability_pct", "gradeability_speed_kmh", "acceleration_capability_s"),
    "measure_brake_turn": ("braking_in_a_turn_deviation_m",),
}

MEASURE_FUNCTIONS = (measure_low_speed, measure_rollover, measure_lane_change, measure_yaw_damping,
                     measure_steady_offtracking, measure_tracking, measure_powertrain, measure_brake_turn)


# ---------------------------------------------------------------------------------------------
# Levels
# ---------------------------------------------------------------------------------------------
def round_value(name: str, value: float | None, cfg: dict) -> float | None:
    """PBS rounding of a value (scheme's ``rounding``: up or down to a step)."""
    if value is None:
        return None
    r = (cfg.get("rounding") or {}).get(name)
    if not r:
        return value
    q = value / float(r["step"])
    q = math.ceil(q - 1e-9) if r["direction"] == "up" else math.floor(q + 1e-9)
    return round(q * float(r["step"]), 10)


def limits_for(name: str, cfg: dict, srt_rrcu: float | None = None) -> dict | None:
    spec = cfg["measures"][name]
    if "limits_per_srt" in spec:
        if srt_rrcu is None:
            return None
        return {L: float(spec["limits_per_srt"]) * srt_rrcu for L in LEVELS}
    return spec.get("limits")


def level_of(value: float | None, limits: dict | None, sense: str) -> str | None:
    """The best level (L1 best, L4 least demanding) whose limit the value meets; "FAIL" if none; ``None`` if
    the measure is not assessed (no value or no limits)."""
    if value is None or limits is None:
        return None
    for L in LEVELS:
        lim = limits.get(L)
        if lim is None:
            continue
        ok = value <= lim if sense == "max" else value >= lim
        if ok:
            return L
    return "FAIL"


def overall_level(levels: list[str | None]) -> str:
    """The lowest level reached over the assessed measures (L4 below L1); FAIL if any fails."""
    got = [x for x in levels if x is not None]
    if not got:
        return "not assessed"
    if "FAIL" in got:
        return "FAIL"
    return max(got, key=LEVELS.index)


def card(vehicle: Vehicle, load: str, steering: Steering, measures: list[Measure], cfg: dict) -> dict:
    """The JSON report card: ``{"vehicle", "load", "trailer_steering", "measures": {NAME: {"value", "unit",
    "limits", "level", ...}}, "level"}``; with ``load == "both"`` each measure's value, limits and level are
    mappings by load case and ``level`` is the lower of the two."""
    loads = list(measures[0].value) if measures else []
    srt_m = next((mm for mm in measures if mm.name == "static_rollover_threshold_g"), None)
    srt = {} if srt_m is None else (srt_m.extra or {}).get("rearmost_roll_coupled_unit_g", srt_m.value)
    out = {}
    all_levels = []
    for mm in measures:
        spec = cfg["measures"][mm.name]
        entry = {"unit": mm.unit, "sense": spec["sense"], "note": mm.note}
        vals, lims, lvls, margins = {}, {}, {}, {}
        for ld in loads:
            v = round_value(mm.name, mm.value.get(ld), cfg)
            srt_ld = round_value("static_rollover_threshold_g", srt.get(ld), cfg)  # the SRT as reported
            lim = limits_for(mm.name, cfg, srt_ld)
            lv = level_of(v, lim, spec["sense"])
            vals[ld], lims[ld], lvls[ld] = v, lim, lv
            all_levels.append(lv)
            if v is not None and lim is not None and lim.get("L1") is not None:
                l1 = lim["L1"]
                margins[ld] = (l1 - v) if spec["sense"] == "max" else (v - l1)
            else:
                margins[ld] = None
        if mm.reason:
            entry["reason"] = mm.reason
        if mm.per_unit:
            entry["per_unit"] = mm.per_unit if load == "both" else mm.per_unit[loads[0]]
        for k, val in (mm.extra or {}).items():
            entry[k] = val if load == "both" else val[loads[0]]
        if load == "both":
            entry.update(value=vals, limits=lims, level=lvls, margin_L1=margins)
        else:
            ld = loads[0]
            entry.update(value=vals[ld], limits=lims[ld], level=lvls[ld], margin_L1=margins[ld])
        out[mm.name] = entry
    return {"vehicle": vehicle.name, "load": load, "trailer_steering": steering.name, "scheme": cfg.get("scheme"),
            "measures": out, "level": overall_level(all_levels)}


def assess(vehicle: str | Vehicle, load: str = "both", trailer_steering: str = "unsteered", scheme: str = "au-pbs",
           overrides: dict | None = None, progress: bool = False, keep_runs: bool = False):
    """Run every manoeuvre and return the card (and the runs with ``keep_runs``)."""
    cfg = apply_set(load_scheme(scheme), overrides or {})
    v = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    cases = load_cases(v, load, cfg)
    steering = make_steering(trailer_steering)
    wanted = set(cfg["measures"])
    unknown = wanted - {n for outs in MEASURE_OUTPUTS.values() for n in outs}
    if unknown:
        raise PbsError(f"scheme {scheme}: unknown measures {sorted(unknown)}")
    fns = [fn for fn in MEASURE_FUNCTIONS if wanted & set(MEASURE_OUTPUTS[fn.__name__])]
    bar = None
    tick = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(fns), desc=cfg.get("scheme", "pbs"), unit="manoeuvre", leave=False)
    measures, runs = [], []
    try:
        for fn in fns:
            if bar is not None:
                bar.set_postfix_str(fn.__name__.replace("measure_", ""))
            ms, run = fn(cases, cfg, steering, progress=tick)
            measures += [mm for mm in ms if mm.name in wanted]
            if run is not None:
                runs.append(run)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    c = card(v, load, steering, measures, cfg)
    if "unladen" in cases:
        c["unladen_tare"] = {u.name: ("vehicle file" if u.unladen is not None else
                                      "scheme's unladen_semitrailer" if u.kind == "semitrailer" and
                                      u.mass_kg > cfg["unladen_semitrailer"]["mass_kg"] else "as laden (no unladen data)")
                             for u in v.units}
    return (c, runs) if keep_runs else c


# ---------------------------------------------------------------------------------------------
# Text card and HTML report
# ---------------------------------------------------------------------------------------------
def _cells(entry: dict, loads: list[str], both: bool):
    out = []
    for ld in loads:
        v = entry["value"][ld] if both else entry["value"]
        lv = entry["level"][ld] if both else entry["level"]
        out.append(("-" if v is None else f"{v:.3g}", lv or "-"))
    return out


def _limit_text(entry: dict, loads: list[str], both: bool) -> str:
    """The limits column; with both load cases, each load's limits where they differ (e.g. RA, which follows
    each load's SRT)."""
    def one(lim):
        if lim is None:
            return "-"
        vals = [lim[L] for L in LEVELS if lim.get(L) is not None]
        sym = "<=" if entry["sense"] == "max" else ">="
        if len(set(round(x, 6) for x in vals)) == 1:
            return f"{sym} {vals[0]:.3g}"
        return f"{sym} " + "/".join(f"{x:.3g}" for x in vals)
    if not both:
        return one(entry["limits"])
    texts = [one(entry["limits"][ld]) for ld in loads]
    return texts[0] if len(set(texts)) == 1 else ", ".join(f"{ld} {t}" for ld, t in zip(loads, texts))


def format_card(c: dict) -> str:
    """The card as a text table (one row per measure, one value and level column per load case)."""
    both = c["load"] == "both"
    loads = ["laden", "unladen"] if both else [c["load"]]
    head = f"{'measure':36s} {'unit':5s} " + " ".join(f"{ld:>9s} {'level':>5s}" for ld in loads) + "  limit L1/L2/L3/L4"
    lines = [f"PBS card ({c.get('scheme')}): {c['vehicle']}, {c['load']}, trailer steering {c['trailer_steering']}",
             head]
    for name, e in c["measures"].items():
        cells = " ".join(f"{v:>9s} {lv:>5s}" for v, lv in _cells(e, loads, both))
        lines.append(f"{name:36s} {e['unit']:5s} {cells}  {_limit_text(e, loads, both)}")
    lines.append(f"overall level: {c['level']} (the lowest reached over the assessed measures)")
    return "\n".join(lines)


def _png(fig) -> str:
    import base64
    import io
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def report_figures(runs: list[Run], cfg: dict) -> dict[str, str]:
    """Base64 PNGs: swept path of the low-speed turn, lane-change lateral accelerations and off-tracking, pulse
    steer yaw-rate decay."""
    from matplotlib.figure import Figure
    figs = {}
    by = {r.name: r for r in runs}
    r = by.get("low-speed-turn")
    if r is not None:
        fig = Figure(figsize=(6.5, 6.5))
        ax = fig.subplots()
        for k, load in enumerate(r.loads):
            pts = r.extra[f"outline_{load}"]
            ax.plot(pts[:, :, 0], pts[:, :, 1], color=f"C{k}", lw=0.4, alpha=0.5)
            ax.plot([], [], color=f"C{k}", label=f"{load}: body corners and tyre edges")
        route = r.extra["route"]
        ax.plot(route.xy[:, 0], route.xy[:, 1], "k--", lw=0.8, label="front axle centre route")
        # frame: the turn, one vehicle length of approach and of exit
        v_len = float(r.extra.get("length_m", 20.0))
        ss = np.linspace(-v_len, float(r.extra["turn_end_s"]) + v_len, 200)
        box = route.at(ss)[0]
        ax.set_xlim(box[:, 0].min() - 4.0, box[:, 0].max() + 4.0)
        ax.set_ylim(box[:, 1].min() - 4.0, box[:, 1].max() + 4.0)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(fontsize=7)
        ax.set_title("low-speed turn: swept path")
        fig.tight_layout()
        figs["Swept path of the low-speed turn"] = _png(fig)
    r = by.get("lane-change")
    if r is not None:
        fig = Figure(figsize=(9, 6))
        a1, a2 = fig.subplots(2, 1, sharex=True)
        for k, load in enumerate(r.loads):
            c = r.columns[load]
            tm = 0.5 * (c["t"][1:] + c["t"][:-1])
            a1.plot(tm, r.extra[f"a_steer_{load}"] / G, color=f"C{k}", ls="--", label=f"steer axle ({load})")
            a1.plot(tm, r.extra[f"a_rear_{load}"] / G, color=f"C{k}", label=f"rearmost roll-coupled unit ({load})")
            last = [n for n in c if n.endswith("_y") and "_axle" in n][-1]
            a2.plot(c["t"], c["unit0_axle0_y"], color=f"C{k}", ls="--", label=f"steer axle ({load})")
            a2.plot(c["t"], c[last], color=f"C{k}", label=f"last axle ({load})")
        a1.set_ylabel("lateral acceleration [g]")
        a2.set_ylabel("lateral position [m]")
        a2.set_xlabel("t [s]")
        a1.legend(fontsize=7)
        a2.legend(fontsize=7)
        a1.set_title("single lane change")
        fig.tight_layout()
        figs["Lane change: lateral accelerations and off-tracking"] = _png(fig)
    r = by.get("pulse-steer")
    if r is not None:
        fig = Figure(figsize=(9, 3.5))
        ax = fig.subplots()
        for k, load in enumerate(r.loads):
            c = r.columns[load]
            U = sum(1 for n in c if n.endswith("_yaw_rate"))
            for i in range(U):
                ax.plot(c["t"], np.degrees(c[f"unit{i}_yaw_rate"]), color=f"C{i}", ls="-" if k == 0 else ":",
                        label=f"unit {i} ({load})")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("yaw rate [deg/s]")
        ax.legend(fontsize=7, ncol=2)
        ax.set_title("pulse steer: yaw-rate decay")
        fig.tight_layout()
        figs["Pulse steer: yaw-rate decay"] = _png(fig)
    return figs


def write_report(c: dict, runs: list[Run], path, cfg: dict) -> None:
    """The HTML page: the card (value, limit, level, margin to level 1 per measure, load cases side by side)
    and the figures, embedded as base64 PNGs."""
    import html
    both = c["load"] == "both"
    loads = ["laden", "unladen"] if both else [c["load"]]
    rows = []
    for name, e in c["measures"].items():
        tds = []
        for ld in loads:
            v = e["value"][ld] if both else e["value"]
            lv = e["level"][ld] if both else e["level"]
            mg = e["margin_L1"][ld] if both else e["margin_L1"]
            colour = {"FAIL": "#f4c7c3", None: "#eee"}.get(lv, "#d9ead3")
            tds.append(f"<td>{'-' if v is None else f'{v:.3g}'}</td><td style='background:{colour}'>{lv or '-'}</td>"
                       f"<td>{'-' if mg is None else f'{mg:+.3g}'}</td>")
        why = e.get("reason") or e.get("note", "")
        rows.append(f"<tr><td><b>{html.escape(name)}</b></td><td>{html.escape(e['unit'])}</td>{''.join(tds)}"
                    f"<td>{html.escape(_limit_text(e, loads, both))}</td><td><small>{html.escape(why)}</small></td></tr>")
    head = "".join(f"<th>{ld}</th><th>level</th><th>margin to L1</th>" for ld in loads)
    figs = report_figures(runs, cfg)
    imgs = "".join(f"<h2>{html.escape(t)}</h2><img src='data:image/png;base64,{b}'/>" for t, b in figs.items())
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>PBS card: {html.escape(c['vehicle'])}</title>
<style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;
padding:3px 6px;text-align:left;vertical-align:top}}</style></head><body>
<h1>PBS report card: {html.escape(c['vehicle'])}</h1>
<p>Scheme {html.escape(str(c.get('scheme')))}; load {html.escape(c['load'])}; trailer steering
{html.escape(c['trailer_steering'])}. <b>Overall level: {html.escape(c['level'])}</b> (the lowest level reached
over the assessed measures). Limits and sources: configs/pbs/{html.escape(str(c.get('scheme')))}.yaml;
definitions: artic_env/pbs.py. Model results, not a certified assessment.</p>
<table><tr><th>measure</th><th>unit</th>{head}<th>limit L1/L2/L3/L4</th><th>manoeuvre, note</th></tr>
{''.join(rows)}</table>{imgs}</body></html>"""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(page)
