"""The batched episode engine shared by every artic-env environment.

An :class:`ArticTask` runs N episodes at once on the batched dynamics core: one route, one set of
parameters and one random generator per environment, one ``step`` call of the core per step. The
Gymnasium ``Env`` (N = 1), the native ``VectorEnv`` and the stable-baselines3 ``VecEnv`` are thin
shells over it (``artic_env/envs/shells.py``, ``artic_env/sb3.py``), so every view of an environment
steps the same code.

Every step computes, once, everything derived from the new state into one immutable :class:`~.frame.Frame`
(``task.frame``: geometry, the route projection of the driver's preview point, lane and heading errors,
every unit's offset from the lane, off-tracking from the fifth-wheel path, articulation, the driver's next
command, and the task's own quantities); a reset builds the frame of the new episodes the same way. The
observation, the reward, the termination and the info read only from frames (the new one and the one
before the step), and the next step's driver command is the frame's.

Each environment module subclasses ArticTask and defines what is specific to it: how an episode is
sampled (``sample_episode``), the route (``make_route``), the action (``apply_action``), its own frame
quantities (``frame_cls`` and ``frame_fields``), the observation as named blocks
(``observation_blocks``, :class:`~.frame.ObsBlock`; size, slices, ``observe`` and the de-normalisation
``obs_value`` derive from them) and the reward and termination (``evaluate``). Its tunable numbers live
in ``configs/envs/<ENV_ID>.yaml``, each beside its domain; keyword arguments of ``gymnasium.make`` override
them, each checked against its domain (ValueError naming it, its value and the domain), and an unknown
keyword raises TypeError naming it.

Two paths compute the same numbers, bit for bit (``tests/test_compiled.py``): with ``compiled=True`` (the
default) the frame is built by one kernel pass over the environments (:mod:`.kernels`; at a partial reset over
the reset rows only), observations are gathered into one array, and a task's compiled twins
(``frame_fields_compiled``, ``apply_action_compiled``, ``evaluate_compiled``) replace its numpy hooks where it
defines them; ``compiled=False`` runs the numpy definitions here and in each env module, the reference.
``threads`` (default: the ``ARTIC_THREADS`` environment variable, else 1) is the number of threads the
dynamics kernel steps on.
"""
from __future__ import annotations

import ast
import dataclasses
import math
from typing import Any

import numpy as np
import yaml

from .. import dynamics as dyn
from ..control.driver import Driver, DriverGains
from ..dynamics.common import wrap_angle
from ..dynamics.params import M_CAMBER, M_GRADE, Params, build_params, check_mu
from ..metrics import TRAIL_CURVATURE_HALF_WINDOW, PathHistory, ltr, rollover_flags
from ..roads import Projection, Route, RouteBatch
from ..vehicles import CONFIG_DIR, Vehicle, load_vehicle
from . import kernels
from .frame import Frame, ObsBlock, block_size

ENV_CONFIG_DIR = CONFIG_DIR / "envs"
# failure codes (index) and names: left_lane is ArticSplitBrake-v0's lane exit (lane_failures), plough_out
# ArticBrakeBend-v0's road exit without a unit rotating away (appended, so the older codes keep their values)
FAILURES = ("none", "jackknife", "trailer_swing", "left_lane", "rollover", "plough_out")
FAILURE_NAMES = np.array(FAILURES, dtype=object)  # FAILURE_NAMES[codes]: the names of failure codes
# the compiled frame's key in PathHistory.hints: (N, U - 1) trail indices of the trailing units' rear ends
TRAIL_HINT_KEY = ("rear", "compiled")


# -- arguments: defaults and their domains (configs/envs/<ENV_ID>.yaml) -------------------------------
#
# Each key of ``params`` is either a plain ``key: value`` (the default; only its type is checked) or a
# mapping that keeps the default and its domain together:
#
#     dt:     {default: 0.05, range: [0.01, 0.1], unit: s, doc: time per step}
#     mu:     {default: [0.2, 0.9], range: [0.05, 1.2], doc: road friction, sampled per episode}
#     routes: {default: [roundabout, s-bend], choices: [roundabout, pbs-turn, s-bend, random]}
#
# ``range: [lo, hi]`` bounds every value the argument can take (closed interval): a number, or both ends
# of a sampled range ``[low, high]`` (which also needs low <= high), so a range is checked over its whole
# extent. A list of numbers of another length (e.g. load fractions) has every item in ``range``. ``choices`` lists the allowed strings (for a list of strings: each item, at least one).
# ``unit`` and ``doc`` are documentation. Integers (int defaults) must be whole numbers. A top-level
# ``constraints`` list relates arguments: ``- {check: "dt / substeps <= 0.01", doc: ...}`` (arithmetic,
# comparisons, ``min``/``max``/``abs``/``sqrt``/``radians``/``pi``/``len``/``sum`` and indexing ``mu[1]`` on the argument names), checked after every
# argument is in its own domain. Defaults are checked against their domains when the file is loaded.

DOMAIN_KEYS = frozenset({"default", "range", "choices", "unit", "doc"})


def load_env_config(env_id: str) -> dict:
    """The env's YAML with ``params`` split into ``params`` (defaults) and ``domains`` (the mapping of
    each key that declares one: range / choices / unit / doc), and ``constraints`` (a list, maybe empty).
    Every default is checked against its own domain and the constraints (ValueError naming the file)."""
    path = ENV_CONFIG_DIR / f"{env_id}.yaml"
    with open(path) as f:
        data = yaml.safe_load(f)
    params, domains = {}, {}
    for key, entry in (data.get("params") or {}).items():
        if isinstance(entry, dict) and ("default" in entry or set(entry) & DOMAIN_KEYS):
            extra = set(entry) - DOMAIN_KEYS  # (a mapping without any of DOMAIN_KEYS is a plain value)
            if "default" not in entry or extra:
                raise ValueError(f"{path}: params.{key}: a mapping needs 'default' and may have "
                                 f"{sorted(DOMAIN_KEYS - {'default'})}" + (f"; unknown {sorted(extra)}" if extra else ""))
            params[key] = entry["default"]
            domains[key] = {k: v for k, v in entry.items() if k != "default"}
        else:
            params[key] = entry
    constraints = list(data.get("constraints") or [])
    for c in constraints:
        if not isinstance(c, dict) or not isinstance(c.get("check"), str):
            raise ValueError(f"{path}: constraints: each entry is {{check: '<expression>', doc: ...}}, got {c!r}")
    out = dict(data)
    out["params"], out["domains"], out["constraints"] = params, domains, constraints
    try:
        for key, value in params.items():
            _check_value(env_id, key, value, value, domains.get(key))
        check_constraints(env_id, params, constraints)
    except ValueError as e:
        raise ValueError(f"{path}: the default breaks its own domain: {e}") from None
    return out


def _num(x) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_))


def describe_domain(default: Any, domain: dict | None) -> str:
    """The allowed values of an argument in words (for error messages and docs)."""
    unit = f" {domain['unit']}" if domain and domain.get("unit") else ""
    if domain and "choices" in domain:
        if isinstance(default, list):
            return f"a non-empty list of {domain['choices']}"
        return f"one of {domain['choices']}"
    whole = isinstance(default, int) and not isinstance(default, bool)
    kind = "a whole number" if whole else "a finite number"
    if domain and "range" in domain:
        lo, hi = domain["range"]
        if isinstance(default, list) and len(default) != 2:
            return f"a non-empty list of numbers in [{lo}, {hi}]{unit}"
        if isinstance(default, list):
            return f"a range [low, high] with {lo} <= low <= high <= {hi}{unit}"
        return f"{kind} in [{lo}, {hi}]{unit}"
    if isinstance(default, bool):
        return "true or false"
    if isinstance(default, list) and len(default) == 2 and all(_num(x) for x in default):
        return "a range [low, high] of finite numbers with low <= high"
    if isinstance(default, list) and default and all(_num(x) for x in default):
        return "a non-empty list of finite numbers"
    if isinstance(default, str):
        return "a string"
    return kind if _num(default) else f"a value like {default!r}"


def _check_value(env_id: str, key: str, value: Any, default: Any, domain: dict | None = None) -> Any:
    """``value`` of argument ``key`` checked against the default's type and the declared domain (None:
    the type only); returns it normalised (float, int, [low, high] of floats). ValueError naming the
    argument, the value and the allowed domain."""
    where = f"{env_id}: argument {key!r}"

    def bad():
        return ValueError(f"{where} = {value!r} is not allowed: expected {describe_domain(default, domain)}")

    if isinstance(default, bool):
        if not isinstance(value, (bool, np.bool_)):
            raise bad()
        return bool(value)
    rng = domain.get("range") if domain else None
    if _num(default):
        if not _num(value) or not math.isfinite(value):
            raise bad()
        if isinstance(default, int):
            if float(value) != int(value):
                raise bad()
            value = int(value)
        else:
            value = float(value)
        if rng is not None and not (rng[0] <= value <= rng[1]):
            raise bad()
        return value
    if isinstance(default, list) and len(default) == 2 and all(_num(x) for x in default):
        try:
            lo, hi = (float(x) for x in value)
        except (TypeError, ValueError):
            raise bad() from None
        if isinstance(value, (str, bytes)) or not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise bad()
        if rng is not None and not (rng[0] <= lo and hi <= rng[1]):
            raise bad()
        return [lo, hi]
    if isinstance(default, list) and default and all(_num(x) for x in default):
        # a list of numbers other than a [low, high] range (e.g. load fractions): every item in the range
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)) or not value \
                or not all(_num(x) and math.isfinite(x) for x in value):
            raise bad()
        if rng is not None and not all(rng[0] <= x <= rng[1] for x in value):
            raise bad()
        return [float(x) for x in value]
    choices = domain.get("choices") if domain else None
    if isinstance(default, str):
        if not isinstance(value, str) or (choices is not None and value not in choices):
            raise bad()
        return value
    if isinstance(default, list) and choices is not None:
        if isinstance(value, str) or not isinstance(value, (list, tuple)) or not value \
                or any(not isinstance(v, str) or v not in choices for v in value):
            raise bad()
        return list(value)
    return value


_EXPR_NODES = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Compare, ast.BoolOp, ast.Name, ast.Load, ast.Constant,
               ast.Subscript, ast.Call, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow, ast.USub, ast.UAdd, ast.Lt,
               ast.LtE, ast.Gt, ast.GtE, ast.Eq, ast.NotEq, ast.And, ast.Or, ast.Not)
_EXPR_FUNCS = {"min": min, "max": max, "abs": abs, "sqrt": math.sqrt, "radians": math.radians, "pi": math.pi,
               "len": len, "sum": sum}


def check_constraints(env_id: str, cfg: dict, constraints: list) -> None:
    """Each ``{check: expr, doc: ...}`` of the YAML's ``constraints`` must hold for the arguments
    ``cfg``; ValueError naming the expression, the arguments it reads with their values, and the doc."""
    for c in constraints:
        expr = c["check"]
        tree = ast.parse(expr, mode="eval")
        for node in ast.walk(tree):
            if not isinstance(node, _EXPR_NODES) or (isinstance(node, ast.Call) and not (
                    isinstance(node.func, ast.Name) and node.func.id in _EXPR_FUNCS)):
                raise ValueError(f"{env_id}: constraint {expr!r}: {type(node).__name__} is not allowed")
        names = sorted({n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} - set(_EXPR_FUNCS))
        missing = [n for n in names if n not in cfg]
        if missing:
            raise ValueError(f"{env_id}: constraint {expr!r} names unknown arguments {missing}")
        if not eval(compile(tree, expr, "eval"), {"__builtins__": {}}, {**_EXPR_FUNCS, **cfg}):
            vals = ", ".join(f"{n}={cfg[n]!r}" for n in names)
            doc = f" ({c['doc']})" if c.get("doc") else ""
            raise ValueError(f"{env_id}: arguments {vals} are not allowed together: {expr} must hold{doc}")


class ArticTask:
    """N episodes of one environment family on the batched core."""

    env_id: str = ""
    # metres of route per sample of the polyline; every route of a task fits ``route_capacity`` samples
    route_capacity: int = 4096
    # the task's action steers trailer axles: a vehicle without steerable axles on its trailing units is
    # refused by __init__ with a ValueError (rather than failing on the first step)
    requires_steerable_trailer_axles: bool = False
    # final-info keys that are the task's own results per episode (``artic evaluate`` reports their means)
    episode_metrics: tuple[str, ...] = ()
    # the frame class (a subclass of Frame with the task's own fields, filled by ``frame_fields``)
    frame_cls: type = Frame
    # the frame carries every unit's offset from the lane (Frame.unit_lane_error; None where not needed)
    frame_unit_lane_errors: bool = False
    # the observation, block by block (sizes in the dimensions of ``dims``)
    observation_blocks: tuple[ObsBlock, ...] = ()
    # the frame's ``curvature_ahead`` field: route curvature these distances (m) ahead of the driver's preview
    # point, or of the front axle (True); the compiled frame computes it with the projection (None: no field)
    frame_curvature_ahead: tuple[tuple[float, ...], bool] | None = None

    def __init__(self, num_envs: int = 1, vehicle: str | Vehicle | None = None, model: str = "yaw-roll",
                 compiled: bool = True, threads: int | None = None, **kwargs):
        config = load_env_config(self.env_id)
        cfg = dict(config["params"])
        for k, v in kwargs.items():
            if k not in cfg:
                raise TypeError(f"{self.env_id}: unknown keyword argument {k!r}; known: vehicle, model, compiled, "
                                f"threads, render_mode, {', '.join(sorted(cfg))}")
            cfg[k] = _check_value(self.env_id, k, v, cfg[k], config["domains"].get(k))
        check_constraints(self.env_id, cfg, config["constraints"])
        if model not in dyn.MODELS:
            raise ValueError(f"{self.env_id}: model {model!r} is not available (built: {', '.join(dyn.MODELS)})")
        if not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"{self.env_id}: num_envs must be a positive integer, got {num_envs!r}")
        if not isinstance(compiled, (bool, np.bool_)):
            raise ValueError(f"{self.env_id}: compiled must be true or false, got {compiled!r}")
        self.compiled = bool(compiled)
        self.threads = dyn.resolve_threads(threads, self.env_id)
        self.cfg = cfg
        self.model = model
        self.vehicle = load_vehicle(vehicle if vehicle is not None else cfg["vehicle"])
        self.N = int(num_envs)
        self.dt = float(cfg["dt"])
        self.substeps = int(cfg["substeps"])
        self.max_steps = int(cfg["max_episode_steps"])
        self.params = build_params(self.vehicle, self.N, model=model)
        if self.params.n_couplings and "jackknife_deg" in cfg:
            limit = float(np.degrees(self.params.coupling_field("limit")[0].min()))
            if cfg["jackknife_deg"] >= limit:
                raise ValueError(f"{self.env_id}: argument 'jackknife_deg' = {cfg['jackknife_deg']!r} is not allowed: "
                                 f"vehicle {self.vehicle.name!r} has a coupling whose bodies meet at {limit:.1f} deg "
                                 "(its contact limit), so a jack-knife must be detected below that")
        self._variants: dict = {}
        self.state = dyn.initial_state(self.params)
        self.routes = RouteBatch([self.default_route()] * self.N, capacity=self.route_capacity)
        self.driver = Driver(self.routes, self.params, DriverGains(
            preview_m=cfg.get("driver_preview_m", 0.0), lateral_gain=cfg.get("driver_lateral_gain", 1.0),
            heading_gain=cfg.get("driver_heading_gain", 1.0), speed_gain_per_s=cfg.get("speed_gain_per_s", 3.0)))
        self.trail = PathHistory(self.N, ds=0.25, max_points=512)
        self.rngs = [np.random.default_rng() for _ in range(self.N)]
        self.steps = np.zeros(self.N, dtype=np.int64)
        self.ep: dict[str, np.ndarray] = {}
        self.U, self.A, self.C = self.params.n_units, self.params.n_axles, self.params.n_couplings
        self.steer_axles_tractor = [a for a in range(self.A) if self.params.axle_unit[a] == 0
                                    and self.params.axle_field("smax")[0, a] > 0]
        self.trailer_steer_axles = [a for a in range(self.A) if self.params.axle_unit[a] >= 1
                                    and self.params.axle_field("smax")[0, a] > 0]
        if self.requires_steerable_trailer_axles and not self.trailer_steer_axles:
            raise ValueError(f"{self.env_id}: vehicle {self.vehicle.name!r} has no steerable trailer axle, and this "
                             "environment's action steers the trailing units' axles; choose a vehicle whose trailer "
                             "or dolly axles have steer_max_deg > 0")
        self.max_art = np.zeros((self.N, self.C))
        self.max_off = np.zeros((self.N, self.U - 1))
        self.frame: Frame | None = None  # built by the first reset
        self.last_info: dict = {}
        self._all_rows = np.arange(self.N)
        ahead = self.frame_curvature_ahead
        self._look_ahead = (np.zeros(0), False) if ahead is None else (np.asarray(ahead[0], float), bool(ahead[1]))
        self.setup()
        self.setup_compiled()
        self._layout = self._observation_layout()

    # -- hooks for the environment modules -----------------------------------------------------
    def setup(self) -> None:
        """Allocate task-specific arrays (called at the end of __init__)."""

    def setup_compiled(self) -> None:
        """Arrays the task's compiled twins need (called after ``setup``)."""

    def default_route(self) -> Route:
        raise NotImplementedError

    def sample_episode(self, rng: np.random.Generator) -> dict:
        """Episode parameters for one environment, drawn from its own generator."""
        raise NotImplementedError

    def make_route(self, ep: dict) -> Route:
        raise NotImplementedError

    @property
    def action_size(self) -> int:
        raise NotImplementedError

    def apply_action(self, action: np.ndarray) -> dyn.Inputs:
        """The dynamics inputs for the clipped action (N, n): the driver's command is ``self.frame``'s (the
        frame of the state the step starts from)."""
        raise NotImplementedError

    def frame_fields(self, base: dict, prev: Frame | None, reset: np.ndarray) -> dict:
        """The task's own frame fields (those ``frame_cls`` adds to Frame), from the common ones ``base``
        (the keyword arguments of Frame), the frame before (None before the first reset) and the reset mask
        (environments whose episode starts in this frame)."""
        return {}

    def evaluate(self, prev: Frame, frame: Frame, info: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(reward, terminated, is_success) for every environment after a step, from the frames before and
        after it (``info`` holds the common entries; the task adds its own)."""
        raise NotImplementedError

    def dims(self) -> dict:
        """The dimensions the observation blocks' sizes are written in: U units, C couplings, A axles, S
        steerable trailer axles (tasks add their own, e.g. G brake groups)."""
        return {"U": self.U, "C": self.C, "A": self.A, "S": len(self.trailer_steer_axles)}

    # -- episode management ------------------------------------------------------------------
    def seed(self, seeds) -> None:
        """Seed each environment's generator (``seeds`` a list with one int or None per env)."""
        for i, s in enumerate(seeds):
            self.rngs[i] = np.random.default_rng(s)

    def build_variant(self, load: float) -> Params:
        """Single-environment parameters of the vehicle at load fraction ``load`` (built once per load: see
        ``variant_base``)."""
        return build_params(self.vehicle.with_load(load), 1, model=self.model)

    def variant_base(self, load: float) -> Params:
        """``build_variant`` of the load fraction rounded to 0.001, cached."""
        key = round(float(load), 3)
        base = self._variants.get(key)
        if base is None:
            base = self._variants[key] = self.build_variant(key)
        return base

    def variant_params(self, load: float, mu: np.ndarray, grade: float = 0.0, camber: float = 0.0) -> Params:
        """Single-environment parameters for a load fraction (cached per load), friction and road."""
        p = self.variant_base(load).with_mu(np.broadcast_to(mu, (1, self.A, 2)))
        p.misc[:, M_GRADE], p.misc[:, M_CAMBER] = grade, camber  # (with_road's writes, into with_mu's own copy)
        return p

    def reset_envs(self, idx) -> None:
        """Start new episodes in the environments ``idx`` (each from its own generator)."""
        idx = np.atleast_1d(np.asarray(idx, dtype=np.int64))
        if idx.size == 0:
            return
        mask = np.zeros(self.N, bool)
        mask[idx] = True
        # the frames keep the state they describe: write the new episodes into a copy
        self.state = self.state.copy()
        if self.compiled:
            self._sample_episodes(idx)
        else:
            self._sample_episodes_numpy(idx)
        self.on_reset(idx)
        self.driver.mass = self.params.total_mass()
        self.driver.static_fz = dyn.static_loads(self.params) if idx.size == self.N else self._update_static(idx)
        geo = dyn.geometry(self.state, self.params)
        self.trail.reset(self._lead_point(geo), self.state.yaw[:, 0], mask=mask)
        self.steps[idx] = 0
        self.max_art[idx] = 0.0
        self.max_off[idx] = 0.0
        if self.frame is None or mask.all() or self.compiled:  # (the compiled frame computes only the rows reset)
            self.frame = self.build_frame(mask, geo)
        else:  # the other environments keep their frame (and the trail's search hints)
            saved = {k: v.copy() for k, v in self.trail.hints.items()}
            new = self.build_frame(mask, geo)
            for k, v in saved.items():
                self.trail.hints[k][~mask] = v[~mask]
            self.frame = self.frame.merge(new, mask)

    def _sample_row(self, i):
        """Environment ``i``'s next episode from its own generator, stored in ``ep`` with its route in ``routes``:
        (the episode, its route, its (A, 2) friction left/right)."""
        ep = self.sample_episode(self.rngs[i])
        for k, v in ep.items():
            if k not in self.ep:
                self.ep[k] = np.zeros((self.N,) + np.shape(v), dtype=np.asarray(v).dtype)
            self.ep[k][i] = v
        route = self.make_route(ep)
        self.routes.set(int(i), route)
        mu = np.full((self.A, 2), float(ep["mu"]))
        if "mu_right" in ep:
            mu[:, 1] = float(ep["mu_right"])
        return ep, route, mu

    def _sample_episodes_numpy(self, idx) -> None:
        """Each environment of ``idx``: its episode, route, parameters and start state (the reference)."""
        for i in idx:
            ep, route, mu = self._sample_row(i)
            pi = self.variant_params(ep.get("load", 1.0), mu, ep.get("grade", 0.0), ep.get("camber", 0.0))
            self.params.assign(int(i), pi)
            xy0, h0, _ = route.at(0.0)
            x_front = pi.axle_field("x")[0, 0]
            start = xy0 - x_front * np.array([math.cos(h0), math.sin(h0)])
            si = dyn.initial_state(pi, speed=float(ep["speed"]), yaw=float(h0), x=start[0], y=start[1])
            self.state.assign(int(i), si)

    def _sample_episodes(self, idx) -> None:
        """``_sample_episodes_numpy`` with the start states of all of ``idx`` from one ``initial_state`` call (the
        same numbers: it computes every environment's row on its own)."""
        starts = np.empty((len(idx), 4))
        for j, i in enumerate(idx):
            ep, route, mu = self._sample_row(i)
            # variant_params' row written in place: the load's parameters, then friction and road
            base = self.variant_base(ep.get("load", 1.0))
            self.params.assign(int(i), base)
            self.params.mu[i] = mu
            check_mu(self.params.mu[i])
            self.params.misc[i, M_GRADE], self.params.misc[i, M_CAMBER] = ep.get("grade", 0.0), ep.get("camber", 0.0)
            xy0, h0, _ = route.at(0.0)
            x_front = base.axle_field("x")[0, 0]
            start = xy0 - x_front * np.array([math.cos(h0), math.sin(h0)])
            starts[j] = float(ep["speed"]), float(h0), start[0], start[1]
        si = dyn.initial_state(self.params.take(idx), speed=starts[:, 0], yaw=starts[:, 1], x=starts[:, 2],
                               y=starts[:, 3])
        self.state.assign_rows(idx, si)

    def snapshot_rows(self, idx) -> dict:
        """The per-environment state of environments ``idx`` (their rows of every array attribute with the
        environment index first, of the episode parameters, the trail and the state, and the frame), for
        ``restore_rows``: the native vector env's NEXT_STEP resets environments before a step that must leave them
        at their reset, without sampling their episodes twice."""
        idx = np.asarray(idx, dtype=np.int64)
        arrays = []
        for owner in self.row_owners():
            for k, v in vars(owner).items():
                if isinstance(v, np.ndarray) and v.ndim and v.shape[0] == self.N:
                    arrays.append((owner, k, None, v[idx].copy()))
                elif isinstance(v, dict):
                    for kk, vv in v.items():
                        if isinstance(vv, np.ndarray) and vv.ndim and vv.shape[0] == self.N:
                            arrays.append((owner, k, kk, vv[idx].copy()))
        return {"idx": idx, "arrays": arrays, "state": self.state.select(idx), "frame": self.frame}

    def rear_trail_index(self) -> np.ndarray:
        """(N, U - 1) the trail segment closest to each trailing unit's rear end in the current frame (where
        ``offtracking`` was measured), on either path."""
        if self.compiled:
            return self.trail.hints[TRAIL_HINT_KEY].copy()
        return np.stack([self.trail.hints[("rear", i)] for i in range(1, self.U)], 1) if self.U > 1 \
            else np.zeros((self.N, 0), np.int64)

    def row_owners(self) -> tuple:
        """The objects whose array attributes (environment index first, directly or in a dict) hold per-environment
        episode state, for ``snapshot_rows``: the task, its trail and its driver (a task with more adds them)."""
        return (self, self.trail, self.driver)

    def restore_rows(self, snap: dict) -> None:
        """Environments ``snap["idx"]`` back to their state in ``snap`` (``snapshot_rows``), the others as they are;
        the frame's rows of those environments are the snapshot frame's."""
        idx = snap["idx"]
        for owner, k, kk, rows in snap["arrays"]:
            arr = getattr(owner, k) if kk is None else getattr(owner, k).get(kk)
            if arr is not None:
                arr[idx] = rows
        for j, i in enumerate(idx):  # (the state is the step's new one, referenced only by its frame)
            self.state.assign(int(i), snap["state"], j)
        self.frame = self.frame.merge_rows(snap["frame"], idx, self.state)

    def _update_static(self, idx) -> np.ndarray:
        fz = self.driver.static_fz.copy()
        for i in idx:
            fz[i] = self.state.fz[i]  # initial_state starts at the static loads
        return fz

    def on_reset(self, idx) -> None:
        """Task-specific per-episode initialisation of the environments ``idx``: called once their episode,
        route, parameters and start state are in place (it may change them, e.g. a start pose of its own),
        before the geometry, the trail and the new frame are built from them."""

    def reset_info(self, i: int) -> dict:
        """The info returned by reset for environment ``i`` (episode parameters, for evaluation)."""
        return {"speed_kmh": float(self.state.vel[i, 0, 0] * 3.6), "mu": float(self.ep["mu"][i])}

    @staticmethod
    def _lead_point(geo) -> np.ndarray:
        return geo["hitch"][:, 0] if geo["hitch"].shape[1] else geo["cg"][:, 0]

    # -- stepping ------------------------------------------------------------------------------
    def check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (self.N, self.action_size):
            a = a.reshape(self.N, self.action_size) if a.size == self.N * self.action_size else a
        if a.shape != (self.N, self.action_size):
            raise ValueError(f"{self.env_id}: action has shape {np.shape(action)}, expected "
                             f"{(self.N, self.action_size) if self.N > 1 else (self.action_size,)}")
        bad = ~np.isfinite(a)
        if bad.any():
            n, k = np.argwhere(bad)[0]
            where = f"environment {n}, " if self.N > 1 else ""
            raise ValueError(f"{self.env_id}: action is not finite ({where}action index {k}: {a[n, k]})")
        return np.clip(a, -1.0, 1.0)

    def step(self, action):
        a = self.check_action(action)
        self.action = a  # the clipped action of this step, for evaluate's action terms
        prev = self.frame
        fast = self.compiled
        inputs = self.apply_action_compiled(a) if fast and self.has_compiled("apply_action_compiled") \
            else self.apply_action(a)
        self.state = dyn.step(self.state, inputs, self.params, self.dt, self.substeps, threads=self.threads)
        self.steps += 1
        self.frame = frame = self.build_frame()
        if fast:
            info = self._common_info_compiled(frame)
        else:
            self.max_art = np.maximum(self.max_art, np.abs(np.degrees(frame.articulation)))
            self.max_off = np.maximum(self.max_off, np.abs(frame.offtracking))
            info = self.common_info(frame)
        if fast and self.has_compiled("evaluate_compiled"):
            reward, terminated, success = self.evaluate_compiled(prev, frame, info)
        else:
            reward, terminated, success = self.evaluate(prev, frame, info)
        truncated = (self.steps >= self.max_steps) & ~terminated
        info["is_success"] = success
        self.last_info = info
        return self.observe(), reward.astype(np.float64), terminated, truncated, info

    # -- the compiled path ---------------------------------------------------------------------
    # A task may define compiled twins of its numpy hooks (same numbers, bit for bit; used when ``compiled``):
    # ``apply_action_compiled(a)``, ``evaluate_compiled(prev, frame, info)`` and
    # ``frame_fields_compiled(base, prev, reset, rows, partial)`` (the task's frame fields of environments
    # ``rows`` only; with ``partial`` the other rows keep the previous frame's values).
    def has_compiled(self, name: str) -> bool:
        return getattr(type(self), name, None) is not None

    apply_action_compiled = None
    evaluate_compiled = None
    frame_fields_compiled = None

    # -- the frame -----------------------------------------------------------------------------
    def build_frame(self, reset: np.ndarray | None = None, geo: dict | None = None,
                    grow_trail: bool = True) -> Frame:
        """The frame of the current state. After a step (``reset`` None) the lead point's trail grows first
        (unless ``grow_trail`` is false: a caller that keeps the trail itself) and every search starts from
        the last frame's hints; at a reset the environments in ``reset`` are searched on their whole route
        and trail (with ``compiled``, only those rows are computed and the others keep the last frame's
        values; the numpy reference below computes every row, and ``reset_envs`` merges)."""
        if self.compiled:
            return self._build_frame_compiled(reset, geo, grow_trail)
        st, p = self.state, self.params
        prev = self.frame
        geo = dyn.geometry(st, p) if geo is None else geo
        if reset is None:
            if grow_trail:
                self.trail.append(self._lead_point(geo))
            reset = np.zeros(self.N, bool)
        search = reset if prev is not None else np.ones(self.N, bool)
        d = self.driver
        pts = d.preview_point(st, geo["axle"][:, 0])
        proj = self.routes.project_tracked(pts, None if prev is None else prev.preview.index.copy(), search,
                                           back=d.window_back, ahead=d.window_ahead)
        unit_lat = unit_idx = None
        if self.frame_unit_lane_errors:
            unit_pts = np.empty((self.N, 2 * self.U, 2))
            unit_pts[:, 0::2] = geo["cg"]
            unit_pts[:, 1::2] = geo["rear"]
            unit_lat, unit_idx = self.routes.lateral_many(
                unit_pts, None if prev is None else prev.unit_route_index.copy(), search)
        off = np.zeros((self.N, self.U - 1))
        trail_hd = np.zeros((self.N, self.U - 1))
        turns = np.ones((self.N, self.U - 1))
        trail_idx = np.zeros((self.N, self.U - 1), np.int64)
        for i in range(1, self.U):
            left, heading, turn, idx = self.trail.tracked(("rear", i), geo["rear"][:, i], search)
            off[:, i - 1] = left * turn
            trail_hd[:, i - 1] = heading
            turns[:, i - 1], trail_idx[:, i - 1] = turn, idx
        trail_hd = wrap_angle(trail_hd - st.yaw[:, 1:])
        # rate of the off-tracking from the rear ends' velocities: the rear end (x_r on unit i, rigid) moves at
        # (u_i, v_i + r_i x_r) in the unit's frame; its component along the trail's left normal at the closest
        # point is d(left)/dt (the closest point slides along the trail), signed like the off-tracking
        v_rear = st.vel[:, 1:, 1] + st.vel[:, 1:, 2] * p.unit_field("xr")[:, 1:]
        off_rate = turns * (v_rear * np.cos(trail_hd) - st.vel[:, 1:, 0] * np.sin(trail_hd))
        trail_kappa = self.trail.curvature(trail_idx) if self.U > 1 else np.zeros((self.N, 0))
        art = dyn.articulation(st)
        base = dict(
            state=st, reset=reset.copy(), geo=geo, preview=proj, front_s=proj.s - d.gains.preview_m,
            lane_error=proj.lateral, heading_error=wrap_angle(proj.heading - st.yaw[:, 0]),
            unit_lane_error=unit_lat, unit_route_index=unit_idx,
            speed=st.vel[:, 0, 0], lateral_speed=st.vel[:, 0, 1], yaw_rate=st.vel[:, :, 2],
            lateral_acceleration=st.acc[:, :, 1], tractor_acceleration=st.acc[:, 0, :],
            articulation=art, articulation_rate=st.vel[:, :-1, 2] - st.vel[:, 1:, 2],
            wheel_slip=st.tyre[..., dyn.T_SLIP].reshape(self.N, -1), trailer_steer=st.steer[:, self.trailer_steer_axles],
            offtracking=off, offtracking_rate=off_rate, trail_heading_error=trail_hd, trail_curvature=trail_kappa,
            jackknife=(np.abs(np.degrees(art)) > self.cfg["jackknife_deg"]).any(axis=1) if self.C
            else np.zeros(self.N, bool),
            rollover=rollover_flags(st, p), ltr=ltr(st, p), driver_steer=d.command(st, proj))
        base.update(self.frame_fields(base, prev, reset))
        return self.frame_cls.make(**base)

    def _build_frame_compiled(self, reset, geo, grow_trail) -> Frame:
        """``build_frame`` by the kernels of :mod:`.kernels`: one pass over the rows that change."""
        st, p, N, U = self.state, self.params, self.N, self.U
        prev = self.frame
        geo = dyn.geometry(st, p) if geo is None else geo
        grow = reset is None and grow_trail
        if reset is None:
            reset = np.zeros(N, bool)
        partial = prev is not None and reset.any() and not reset.all()
        search = reset if prev is not None else np.ones(N, bool)
        rows = np.flatnonzero(reset) if partial else self._all_rows
        d, g, tr, rt = self.driver, self.driver.gains, self.trail, self.routes
        # the trail indices tracked for the trailing units' rear ends live with the trail (its append shifts them)
        trail_hint = tr.hints.get(TRAIL_HINT_KEY)
        first_trail = trail_hint is None
        if first_trail:
            trail_hint = tr.hints[TRAIL_HINT_KEY] = np.zeros((N, U - 1), np.int64)
        ul = self.frame_unit_lane_errors
        if prev is None:
            out = dict(p_s=np.empty(N), p_lat=np.empty(N), p_hd=np.empty(N), p_k=np.empty(N),
                       p_idx=np.zeros(N, np.int64), unit_lat=np.empty((N, 2 * U if ul else 0)),
                       unit_idx=np.zeros((N, 2 * U if ul else 0), np.int64))
        else:  # the hints (and, for a partial reset, every row not reset) from the last frame
            pv = prev.preview
            out = dict(p_s=pv.s.copy() if partial else np.empty(N), p_lat=pv.lateral.copy() if partial else np.empty(N),
                       p_hd=pv.heading.copy() if partial else np.empty(N),
                       p_k=pv.curvature.copy() if partial else np.empty(N), p_idx=pv.index.copy(),
                       unit_lat=(prev.unit_lane_error.copy() if partial else np.empty((N, 2 * U))) if ul
                       else np.empty((N, 0)),
                       unit_idx=prev.unit_route_index.copy() if ul else np.zeros((N, 0), np.int64))
        keep = (lambda name, shape, dtype=float: getattr(prev, name).copy()) if partial else \
            (lambda name, shape, dtype=float: np.empty(shape, dtype))
        C = self.C
        out.update(front_s=keep("front_s", N), heading_error=keep("heading_error", N),
                   off=keep("offtracking", (N, U - 1)), turn=np.ones((N, U - 1)),
                   trail_hd=keep("trail_heading_error", (N, U - 1)), trail_k=keep("trail_curvature", (N, U - 1)),
                   art=keep("articulation", (N, C)), art_rate=keep("articulation_rate", (N, C)),
                   jack=keep("jackknife", N, bool), rollover=keep("rollover", (N, U), bool), ltr=keep("ltr", (N, U)))
        steer_heading, steer_arg = np.zeros(N), np.zeros(N)
        look, look_front = self._look_ahead
        curv = (prev.curvature_ahead.copy() if partial else np.empty((N, look.size))) if look.size else np.empty((N, 0))
        c_yaw, s_yaw = np.cos(st.yaw), np.sin(st.yaw)
        kernels.frame_core(
            rows, search, first_trail, grow, st.yaw, st.vel, st.tyre[..., dyn.T_FZQS], c_yaw, s_yaw, geo["cg"],
            geo["rear"], geo["hitch"], geo["axle"], p.axle_unit, rt.xy, rt.s, rt.heading,
            rt.curvature, rt.max_chord, tr.buf, tr.count, float(tr.ds), trail_hint, TRAIL_CURVATURE_HALF_WINDOW,
            float(g.preview_m), d.window_back,
            d.window_ahead, float(g.lateral_gain), float(g.soft_speed), float(g.heading_gain), ul, 6, 14,
            float(self.cfg.get("jackknife_deg", np.inf)), look, look_front, out["p_s"], out["p_lat"], out["p_hd"],
            out["p_k"], out["p_idx"], out["front_s"], out["heading_error"], out["unit_lat"], out["unit_idx"],
            out["off"], out["turn"], out["trail_hd"], out["trail_k"], out["art"], out["art_rate"], out["jack"],
            out["rollover"], out["ltr"], steer_heading, steer_arg, curv)
        driver_steer = steer_heading + np.arctan(steer_arg)
        # the off-tracking rate as build_frame writes it (numpy's cos and sin, whose SIMD results libm's may not match)
        thd = out["trail_hd"]
        v_rear = st.vel[:, 1:, 1] + st.vel[:, 1:, 2] * p.unit_field("xr")[:, 1:]
        off_rate = out["turn"] * (v_rear * np.cos(thd) - st.vel[:, 1:, 0] * np.sin(thd))
        if partial:
            driver_steer = np.where(reset, driver_steer, prev.driver_steer)
            off_rate = np.where(reset[:, None], off_rate, prev.offtracking_rate)
        proj = Projection(out["p_s"], out["p_lat"], out["p_hd"], out["p_k"], out["p_idx"])
        base = dict(
            reset=reset.copy(), geo=geo, preview=proj, front_s=out["front_s"], lane_error=proj.lateral,
            heading_error=out["heading_error"], unit_lane_error=out["unit_lat"] if ul else None,
            unit_route_index=out["unit_idx"] if ul else None,
            speed=st.vel[:, 0, 0], lateral_speed=st.vel[:, 0, 1], yaw_rate=st.vel[:, :, 2],
            lateral_acceleration=st.acc[:, :, 1], tractor_acceleration=st.acc[:, 0, :],
            articulation=out["art"], articulation_rate=out["art_rate"],
            wheel_slip=st.tyre[..., dyn.T_SLIP].reshape(N, -1), trailer_steer=st.steer[:, self.trailer_steer_axles],
            offtracking=out["off"], offtracking_rate=off_rate, trail_heading_error=out["trail_hd"],
            trail_curvature=out["trail_k"], jackknife=out["jack"],
            rollover=out["rollover"], ltr=out["ltr"], driver_steer=driver_steer)
        base["state"] = st
        if look.size:
            base["curvature_ahead"] = curv
        if self.has_compiled("frame_fields_compiled"):
            own = self.frame_fields_compiled(base, prev, reset, rows, partial)
            fields = {}
        else:
            own = {}
            base.pop("curvature_ahead", None)  # (frame_fields computes it, with numpy)
            fields = self.frame_fields(base, prev, reset)
            if partial:  # numpy frame fields of every row: the rows not reset keep the last frame's
                fields = {k: np.where(reset.reshape((-1,) + (1,) * (np.ndim(v) - 1)), v, getattr(prev, k))
                          for k, v in fields.items()}
        del base["state"]
        return self.frame_cls.make_owned({**base, **own}, state=st, **fields)

    def _common_info_compiled(self, frame: Frame) -> dict:
        """``common_info`` (and the running maxima of the step) in one kernel pass."""
        N, C, U = self.N, self.C, self.U
        art_deg, rollover_any = np.empty((N, C)), np.empty(N, bool)
        max_art, max_off, speed_kmh = np.zeros(N), np.zeros(N), np.empty(N)
        kernels.common_info(frame.articulation, frame.offtracking, frame.rollover, frame.speed, self.max_art,
                            self.max_off, art_deg, rollover_any, max_art, max_off, speed_kmh)
        return {
            "articulation_deg": art_deg, "offtracking_m": frame.offtracking.copy(), "jackknife": frame.jackknife.copy(),
            "rollover": rollover_any, "lane_error_m": frame.lane_error.copy(), "speed_kmh": speed_kmh,
            "ltr": frame.ltr.copy(), "max_articulation_deg": max_art, "max_offtracking_m": max_off}

    @property
    def geo(self) -> dict:
        """Geometry of the current state (the frame's)."""
        return self.frame.geo

    @property
    def _reset_flags(self) -> np.ndarray:
        """Environments whose episode started in the current frame (no step since their reset)."""
        return self.frame.reset

    def common_info(self, frame: Frame) -> dict:
        """The info entries every environment returns, from the frame after a step."""
        return {
            "articulation_deg": np.degrees(frame.articulation),
            "offtracking_m": frame.offtracking.copy(),
            "jackknife": frame.jackknife.copy(),
            "rollover": frame.rollover.any(axis=1),
            "lane_error_m": frame.lane_error.copy(),
            "speed_kmh": frame.speed * 3.6,
            "ltr": frame.ltr.copy(),
            "max_articulation_deg": self.max_art.max(axis=1) if self.C else np.zeros(self.N),
            "max_offtracking_m": self.max_off.max(axis=1) if self.U > 1 else np.zeros(self.N),
        }

    def lane_failures(self, frame: Frame, info: dict) -> np.ndarray:
        """Failure code per environment (index into FAILURES): a jack-knife or rollover, else the tractor
        leaving the lane, else a trailer leaving it first (trailer swing); 0 when none (needs
        ``frame_unit_lane_errors``)."""
        out = np.abs(frame.unit_lane_error) > self.cfg["lane_half_width_m"]
        tractor_out = out[:, :2].any(axis=1)
        fail = np.zeros(self.N, np.int64)
        fail[tractor_out] = FAILURES.index("left_lane")
        fail[out[:, 2:].any(axis=1) & ~tractor_out] = FAILURES.index("trailer_swing")
        fail[info["jackknife"]] = FAILURES.index("jackknife")
        fail[info["rollover"]] = FAILURES.index("rollover")
        return fail

    # -- the observation -----------------------------------------------------------------------
    def _observation_layout(self) -> list:
        """(block, slice) per observation block, for this vehicle (sizes from ``dims``); every block's scale
        checked once here (see ``_scale``)."""
        dims = self.dims()
        known = {f.name for f in dataclasses.fields(self.frame_cls)}
        out, k = [], 0
        for b in self.observation_blocks:
            if b.name in [o.name for o, _ in out]:
                raise ValueError(f"{self.env_id}: observation block {b.name!r} declared twice")
            if b.source not in known:
                raise ValueError(f"{self.env_id}: observation block {b.name!r}: {self.frame_cls.__name__} has no field "
                                 f"{b.source!r}")
            n = block_size(b.size, dims)
            out.append((b, slice(k, k + n)))
            k += n
        self._layout = out
        for b, sl in out:
            self._scale(b, sl)
        # the gather plan of the compiled path: (block, slice, entries, multiplier or None, fixed divisor or None)
        attr_scaled = [b for b, _ in out if b.gain is None and isinstance(b.scale, str) and b.scale not in self.cfg]
        self._plan = [(b, sl, sl.stop - sl.start, b.gain, None if b in attr_scaled or b.gain is not None
                       else self._scale(b, sl)) for b, sl in out]
        return out

    def _scale(self, b: ObsBlock, sl: slice) -> np.ndarray | float:
        """Block ``b``'s divisor: a number, a config value, or a task attribute's per-entry values ((n,) or
        (N, n), read at every call: it may change with the episode)."""
        if b.gain is not None:
            return 1.0 / b.gain
        if not isinstance(b.scale, str):
            return float(b.scale)
        if b.scale in self.cfg:
            v = self.cfg[b.scale]
        elif hasattr(self, b.scale):
            v = getattr(self, b.scale)
        else:
            raise ValueError(f"{self.env_id}: observation block {b.name!r}: scale {b.scale!r} is neither a "
                             "config key nor a task attribute")
        v = np.asarray(v, float)
        n = sl.stop - sl.start
        if v.shape not in ((), (n,), (self.N, n)):
            raise ValueError(f"{self.env_id}: observation block {b.name!r}: scale {b.scale!r} has shape {v.shape}, "
                             f"expected (), ({n},) or ({self.N}, {n})")
        if not (np.isfinite(v).all() and (v > 0).all()):
            raise ValueError(f"{self.env_id}: observation block {b.name!r}: scale {b.scale!r} must be positive "
                             f"and finite, got {v}")
        return float(v) if v.ndim == 0 else v

    @property
    def observation_size(self) -> int:
        """The observation's length, the sum of its blocks' sizes for this vehicle."""
        return self._layout[-1][1].stop if self._layout else 0

    @property
    def obs_slices(self) -> dict:
        """Where each observation block sits, by name (slices into the observation's last axis)."""
        return {b.name: sl for b, sl in self._layout}

    def obs_block(self, name: str) -> ObsBlock:
        """The declaration of observation block ``name``."""
        for b, _ in self._layout:
            if b.name == name:
                return b
        raise KeyError(f"{self.env_id}: no observation block {name!r}; blocks: {list(self.obs_slices)}")

    def obs_value(self, obs: np.ndarray, name: str) -> np.ndarray:
        """Block ``name`` of observations ``obs`` (N, n) back in its unit (N, size): the declared scale undone
        (an entry the block or the shell clipped stays at its limit). Float32 observations stay float32 where
        the scale is a single number."""
        for b, sl in self._layout:
            if b.name == name:
                v = np.atleast_2d(np.asarray(obs))[:, sl]
                if v.dtype.kind != "f":
                    v = v.astype(np.float64)
                return v / b.gain if b.gain is not None else v * self._scale(b, sl)
        raise KeyError(f"{self.env_id}: no observation block {name!r}; blocks: {list(self.obs_slices)}")

    def observe(self, frame: Frame | None = None, rows: np.ndarray | None = None) -> np.ndarray:
        """The observation (N, n) of ``frame`` (default: the current one), block by block; with ``rows``
        (environment indices) only theirs, (len(rows), n)."""
        f = self.frame if frame is None else frame
        if rows is not None and not self.compiled:
            return self.observe(f)[rows]
        if self.compiled:  # the same operations, written into one array (no per-block temporaries)
            N = self.N if rows is None else len(rows)
            obs = np.empty((N, self.observation_size))
            for b, sl, n, gain, div in self._plan:
                raw = getattr(f, b.source)
                if b.index is not None:
                    raw = raw[..., b.index]
                if rows is not None:
                    raw = raw[rows]
                if raw.ndim != 2:
                    raw = raw.reshape(N, -1)
                if raw.shape[1] != n:
                    raise ValueError(f"{self.env_id}: observation block {b.name!r} declares {n} entries (size "
                                     f"{b.size!r}) but frame field {b.source!r} has {raw.shape[1]}")
                dst = obs[:, sl]
                if gain is not None:
                    np.multiply(raw, gain, out=dst)
                else:
                    d = self._scale(b, sl) if div is None else div
                    if rows is not None and isinstance(d, np.ndarray) and d.ndim == 2:
                        d = d[rows]  # (per-environment scales)
                    np.divide(raw, d, out=dst)
                if b.clip is not None:
                    np.clip(dst, -b.clip, b.clip, out=dst)
            return obs
        parts = []
        for b, sl in self._layout:
            raw = getattr(f, b.source)
            raw = np.asarray(raw if b.index is None else raw[..., b.index], float).reshape(self.N, -1)
            if raw.shape[1] != sl.stop - sl.start:
                raise ValueError(f"{self.env_id}: observation block {b.name!r} declares {sl.stop - sl.start} "
                                 f"entries (size {b.size!r}) but frame field {b.source!r} has {raw.shape[1]}")
            v = raw * b.gain if b.gain is not None else raw / self._scale(b, sl)
            if b.clip is not None:
                v = np.clip(v, -b.clip, b.clip)
            parts.append(v)
        return np.concatenate(parts, axis=1) if parts else np.zeros((self.N, 0))
