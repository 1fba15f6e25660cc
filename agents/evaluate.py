"""Evaluate controllers on an environment: a fixed, reproducible set of episodes per seed.

    artic evaluate ArticBrakeBend-v0 --controller driver --controller ebs --controller agents/models/ArticBrakeBend-v0_ppo.zip
                   [--label NAME ...] --episodes 200 --seed 1000 [--json out/eval.json] [--csv out/eval.csv]
                   [--plot out/eval.png] [--compare out/metrics.png] [--quiet]

A controller is a built-in one, a shipped model id, an SB3 model ``.zip`` or the run folder of ``artic train
--backend rllib`` (its RLlib checkpoint: :class:`artic_agents.rllib.RLlibPolicy`).

Episode i runs in environment i of one native vector env reset with ``seed`` (so environment i is
seeded ``seed + i``): every controller sees the same episodes. Only each environment's first episode
counts. A progress bar (stderr; ``--quiet`` without) starts after the first step, which numba's compilation
may make slow (a notice says so). Per controller (its label: the controller, a model's file name, the run
folder's name for ``artic train``'s ``model.zip``, see ``model_label``; or ``--label``; labels are kept
distinct):

- ``success_rate``; ``failure_rates``: the fraction of episodes that ended in each kind of failure
  (the env's ``info['failure']`` at the episode's end; the kinds are the task's ``failure_kinds`` when it
  lists them, e.g. jackknife, trailer_swing, plough_out, rollover for ArticBrakeBend-v0; for an env
  without ``info['failure']`` jackknife and rollover from its termination flags);
- ``jackknife_rate``: episodes whose articulation passed the env's ``jackknife_deg`` at any time (also
  those that went on to another outcome), ``rollover_rate`` likewise;
- ``mean_return``, ``max_offtracking_m`` (mean over episodes of each episode's maximum),
  ``max_articulation_deg`` (likewise), ``stop_distance_m`` (mean over successful stops, where the env
  reports it);
- per-task metrics: the mean over episodes of each final-info key the task lists in ``episode_metrics``
  (a per-unit array: its mean over the units), e.g. ``rearward_amplification`` for ArticLaneChange-v0;
  non-finite values are left out of the mean;
- ``<metric>_ci95`` for each of these means (``success_rate_ci95``, ``failure_rates_ci95`` per kind,
  ``mean_return_ci95``, ``rearward_amplification_ci95``, ...): the 95 % percentile-bootstrap interval over
  the episodes (``BOOTSTRAP_REPS`` resamples, the same ones for every metric, seeded by ``seed``: the
  stratified bootstrap of rliable with one stratum, ``agents.stats``; None where no episode has the metric);
  ``success_rate_wilson95``, ``failure_rates_wilson95``, ``jackknife_rate_wilson95``,
  ``rollover_rate_wilson95``: Wilson 95 % score intervals of the rates (they stay wide at 0 or n
  successes, where the bootstrap's collapses to a point); ``ci95_method`` says so;
- ``per_episode``: one row per episode: ``seed``, ``success``, ``failure`` (the kind, "none" for a success
  or an episode that ran out of time), ``return``, ``steps``, ``jackknife``, ``rollover``,
  ``max_offtracking_m``, ``max_articulation_deg``, ``stop_distance_m`` (None unless a successful stop) and
  the task metrics (``--csv`` writes these rows of every controller with a ``controller`` column);
- ``task_metrics``, ``episodes`` and ``seed``.

``--plot`` draws the tractor and rear-unit paths, articulation and speed of three episodes per controller,
and beside it (``NAME_metrics.EXT``, or where ``--compare`` says) the metric comparison (``plot_compare``):
success with its intervals, the outcome of the episodes stacked by kind, and the distributions of maximum
off-tracking, stopping distance and each task metric (e.g. rearward amplification) per controller.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from .stats import bootstrap_mean_ci


def model_config(path: Path) -> dict | None:
    """The training config of a model: ``<model>_config.yaml`` beside it (as shipped) or the ``config.yaml`` of
    its ``artic train`` run folder (beside it, or one up for ``best/best_model.zip``); None when there is none
    or it cannot be read."""
    from artic_env._yaml import load
    for cand in (path.with_name(path.stem + "_config.yaml"), path.with_name("config.yaml"),
                 path.parent.parent / "config.yaml"):
        if cand.is_file():
            try:
                cfg = load(cand.read_text())
            except Exception:  # noqa: BLE001 - an unreadable config says nothing
                return None
            return cfg if isinstance(cfg, dict) else None
    return None


def _trained_vehicle(path: Path) -> str | None:
    """The vehicle a model was trained on (its config's env_kwargs' vehicle, else the env's default), or None."""
    cfg = model_config(path)
    if not cfg or not cfg.get("env_id"):
        return None
    kw = (cfg.get("run") or {}).get("env_kwargs") or {}
    if kw.get("vehicle"):
        return str(kw["vehicle"])
    from artic_env.envs.base import load_env_config
    try:
        return str(load_env_config(cfg["env_id"])["params"]["vehicle"])
    except (OSError, KeyError):  # an env this install does not have
        return None


class LearnedPolicy:
    """An SB3 model (.zip) with the observation normalisation it was trained with."""

    def __init__(self, path: str | os.PathLike, env):
        try:
            from stable_baselines3 import PPO, SAC
        except ImportError as e:  # the train extra is missing
            raise ValueError(f"a model controller needs stable-baselines3 (pip install 'artic-env[train]'): {e}") from e
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"--controller {path}: no such model file")
        self.name = model_label(path)
        head = path.read_bytes()[:4]
        if head[:2] != b"PK":
            raise ValueError(f"--controller {path}: not an SB3 model zip")
        errors = []
        for cls in (PPO, SAC):
            try:
                self.model = cls.load(str(path), device="cpu")
                break
            except Exception as e:  # wrong algorithm class: try the next
                errors.append(f"{cls.__name__}: {type(e).__name__}: {e}")
                continue
        else:
            raise ValueError(f"--controller {path}: could not load as PPO or SAC ({'; '.join(errors)})")
        stats = None
        for cand in (path.with_name(path.stem + "_vecnormalize.pkl"), path.with_name("vecnormalize.pkl")):
            if cand.exists():
                import pickle
                try:
                    with open(cand, "rb") as f:
                        stats = pickle.load(f)
                    stats.obs_rms, stats.clip_obs, stats.epsilon  # noqa: B018  (a VecNormalize, not any pickle)
                except Exception as e:
                    raise ValueError(f"--controller {path}: the observation normalisation {cand} beside it cannot "
                                     f"be read ({type(e).__name__}: {e}); restore it or remove it") from None
                break
        self.obs_rms = stats.obs_rms if stats is not None and getattr(stats, "norm_obs", False) else None
        self.clip = stats.clip_obs if stats is not None else 10.0
        self.eps = stats.epsilon if stats is not None else 1e-8
        want = self.model.observation_space.shape
        have = env.single_observation_space.shape
        trained, used = _trained_vehicle(path), getattr(getattr(env, "task", None), "vehicle", None)
        other = trained is not None and used is not None and trained != used.name
        if want != have:
            hint = (f"the model was trained on vehicle {trained!r}, the environment runs {used.name!r}: add --set "
                    f"vehicle={trained}" if other else "another vehicle or environment version?")
            raise ValueError(f"--controller {path}: the model expects observations of shape {want}, the environment "
                             f"gives {have} ({hint})")
        want_a, have_a = self.model.action_space.shape, env.single_action_space.shape
        if want_a != have_a:
            raise ValueError(f"--controller {path}: the model gives actions of shape {want_a}, the environment takes "
                             f"{have_a} (trained on another environment?)")
        if other:
            raise ValueError(f"--controller {path}: the model was trained on vehicle {trained!r}, the environment "
                             f"runs {used.name!r} (same observation size, other dynamics); evaluate it on {trained!r}")

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        o = np.asarray(obs, dtype=np.float32)
        if self.obs_rms is not None:
            o = np.clip((o - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + self.eps), -self.clip, self.clip)
        a, _ = self.model.predict(o.astype(np.float32), deterministic=True)
        return a


def shipped_models() -> list[str]:
    """Ids of the shipped models (``agents/models/ID.zip``), usable as ``--controller ID``."""
    from artic_env._paths import model_dir
    return sorted(p.stem for p in model_dir().glob("*.zip"))


def model_path(controller: str) -> Path | None:
    """The model file a controller names: a ``.zip`` path, or the id of a shipped model; None otherwise."""
    if controller.endswith(".zip"):
        return Path(controller)
    from artic_env._paths import model_dir
    cand = model_dir() / f"{controller}.zip"
    return cand if cand.is_file() else None


class _ActionSizeCheck:
    """A built-in controller whose first action is checked against the environment's action size."""

    def __init__(self, ctrl, env, controller: str):
        self._ctrl, self._n, self._controller = ctrl, int(np.prod(env.single_action_space.shape)), controller
        self._env = env
        self._env_id = getattr(getattr(env, "spec", None), "id", None) or "this environment"
        self._checked = False

    def __getattr__(self, name):
        return getattr(self._ctrl, name)

    def reset(self, mask=None):
        return self._ctrl.reset(mask)

    def __call__(self, obs):
        a = self._ctrl(obs)
        if not self._checked:
            k = int(np.asarray(a).reshape(np.atleast_2d(obs).shape[0], -1).shape[1])
            if k != self._n:
                what = _DOES.get(self._controller, "gives")
                space = getattr(self._env, "single_action_space", None)
                raise ValueError(f"--controller {self._controller} {what} ({k} actions per step), but {self._env_id}'s "
                                 f"action space is {space} ({self._n} per step; its docstring's Action space says what "
                                 "each is); this controller does not fit this environment")
            self._checked = True
        return a


_DOES = {"driver": "gives zero actions", "unsteered": "holds the trailer axles straight",
         "path-following": "steers the trailer axles", "ebs": "modulates the brake groups",
         "esc": "modulates the brake groups and corrects the steer", "ra-feedback": "steers the trailer axles",
         "lqr": "steers the tractor and sets the reversing speed"}


def make(controller: str, env):
    from artic_env.control.stability import CONTROLLERS, make_controller
    if Path(controller).is_dir():  # the run folder of artic train --backend rllib (Ray is imported only here)
        from .rllib import RLlibPolicy, is_rllib_run
        if not is_rllib_run(controller):
            raise ValueError(f"--controller {controller}: a folder without checkpoint/ (not a run folder of artic "
                             "train --backend rllib)")
        try:
            return RLlibPolicy(controller, env)
        except ImportError as e:
            raise ValueError(f"--controller {controller}: {e}") from None
    path = model_path(controller)
    if path is not None:
        return LearnedPolicy(path, env)
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller!r}: unknown; built in: {', '.join(CONTROLLERS)}; shipped models: "
                         f"{', '.join(shipped_models())}; or a model .zip path or an RLlib run folder")
    try:
        return _ActionSizeCheck(make_controller(controller, env), env, controller)
    except ValueError as e:
        raise ValueError(f"--controller {controller}: {e}") from None


# failure kinds reported for a task that does not list its ``failure_kinds``
DEFAULT_FAILURE_KINDS = ("jackknife", "trailer_swing", "left_lane", "rollover")
Z95 = 1.959963984540054  # two-sided 95 % normal quantile


def wilson_interval(k: float, n: int, z: float = Z95) -> list[float]:
    """Wilson score interval [low, high] of a proportion with ``k`` successes in ``n`` trials."""
    if n <= 0:
        raise ValueError(f"wilson_interval: need at least one trial, got n={n}")
    if not 0 <= k <= n:
        raise ValueError(f"wilson_interval: k={k} outside 0..{n}")
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    low = 0.0 if k == 0 else max(0.0, centre - half)  # (exact at the ends, not rounding noise)
    high = 1.0 if k == n else min(1.0, centre + half)
    return [float(low), float(high)]


def failure_of(fi: dict, terminated: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The failure kind of each episode that ends in ``mask``, from its final info ``fi`` (batched): the
    task's ``failure`` where it reports one, else rollover or (on termination) jackknife from the flags;
    "none" for a success or an episode that ran out of time."""
    if "failure" in fi:
        return np.asarray(fi["failure"], dtype=object)[mask]
    return np.where(np.asarray(fi["rollover"], bool)[mask], "rollover",
                    np.where(np.asarray(fi["jackknife"], bool)[mask] & terminated[mask], "jackknife", "none"))


def failure_kinds(task, reports_failure: bool) -> list[str]:
    """The failure kinds a task reports: its ``failure_kinds``, else the defaults of a task with
    ``info['failure']``, else jackknife and rollover."""
    return list(getattr(task, "failure_kinds", DEFAULT_FAILURE_KINDS if reports_failure else ("jackknife", "rollover")))


def model_label(path: Path) -> str:
    """The name of a model in tables and JSON: its file name, except for the files of an ``artic train`` run
    folder, named by the folder: ``runs/a/model.zip`` is ``a``, ``runs/a/best/best_model.zip`` ``a/best``,
    ``runs/a/checkpoints/model_1000_steps.zip`` ``a/model_1000_steps``."""
    path = Path(path)
    if path.name == "model.zip" and path.parent.name:
        return path.resolve().parent.name
    if path.parent.name in ("best", "checkpoints"):
        run = path.resolve().parent.parent.name
        return f"{run}/best" if path.name == "best_model.zip" else f"{run}/{path.stem}"
    return path.name


def _folders_above(path: Path) -> tuple[str, ...]:
    """The folders above the file or run folder that ``model_label`` names ``path`` by."""
    r = Path(path).resolve()
    if r.name == "model.zip":
        r = r.parent
    elif r.parent.name in ("best", "checkpoints"):
        r = r.parent.parent
    return r.parent.parts[1:]


def controller_labels(controllers: list[str], labels: list[str] | None = None) -> list[str]:
    """One distinct label per controller: ``labels`` when given (one each, distinct), else a built-in
    controller's name, a model's ``model_label``; models whose labels still agree get their parent folders
    prefixed until they differ (the same controller twice: " (2)", " (3)" appended)."""
    if labels is not None:
        if len(labels) != len(controllers):
            raise ValueError(f"--label: {len(labels)} label(s) for {len(controllers)} --controller(s); give one "
                             "--label per --controller, in the same order")
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise ValueError(f"--label: {', '.join(map(repr, dup))} given more than once; labels name the rows")
        return list(labels)
    paths = [model_path(c) for c in controllers]
    base = [c if p is None else model_label(p) for c, p in zip(controllers, paths)]
    out = list(base)
    where = [None if p is None else Path(p).resolve() for p in paths]
    for j in range(1, 64):  # models whose labels collide: prefix the folders above them, one more each round
        clash = [i for i, x in enumerate(out) if paths[i] is not None
                 and any(out[k] == x and where[k] != where[i] for k in range(len(out)))]
        if not clash:
            break
        for i in clash:
            above = _folders_above(paths[i])
            out[i] = "/".join([*above[-j:], base[i]])
    seen: dict[str, int] = {}
    for i, x in enumerate(out):
        seen[x] = seen.get(x, 0) + 1
        if seen[x] > 1:
            out[i] = f"{x} ({seen[x]})"
    return out


BOOTSTRAP_REPS = 2000  # resamples of the episodes for the 95 % intervals of an evaluation


def evaluate(env_id: str, controller: str, episodes: int = 100, seed: int = 0, env_kwargs: dict | None = None,
             record: int = 0, label: str | None = None, progress: bool = False) -> tuple[dict, list]:
    """Run ``episodes`` episodes; returns the metrics (see the module docstring) and, for the first
    ``record`` episodes, time histories (t, tractor and rearmost rear-end xy, articulation, speed).
    ``label`` names the controller in the result (default: its name, a model's ``model_label``);
    ``progress`` shows a progress bar on stderr (after the first step: numba's compilation is announced)."""
    import contextlib

    import gymnasium as gym

    import artic_env  # noqa: F401
    from artic_env.scenarios import compile_notice
    N = episodes
    done = np.zeros(N, bool)
    ret = np.zeros(N)
    steps = np.zeros(N, np.int64)
    out = {k: np.zeros(N) for k in ("success", "max_off", "max_art", "stop")}
    out["stop"][:] = np.nan
    failure = np.full(N, "none", dtype=object)
    metrics = {}  # final-info key -> (N,) values at each episode's end (NaN where not reported)
    jack = np.zeros(N, bool)
    roll = np.zeros(N, bool)
    reports_failure = False
    hist = [{"t": [], "xy0": [], "xyr": [], "art": [], "speed": []} for _ in range(min(record, N))]

    def advance():
        nonlocal obs, reports_failure
        a = ctrl(obs)
        obs, r, term, trunc, infos = env.step(a)
        live = ~done
        ret[live] += r[live]
        steps[live] += 1
        jack[:] |= infos["jackknife"] & live
        roll[:] |= infos["rollover"] & live
        for k, h in enumerate(hist):
            if live[k] and not (term[k] or trunc[k]):  # a finished env has already been reset
                g = task.geo
                h["t"].append(float(task.state.t[k]))
                h["xy0"].append(g["cg"][k, 0].tolist())
                h["xyr"].append(g["rear"][k, -1].tolist())
                h["art"].append(float(infos["articulation_deg"][k, 0]) if task.C else 0.0)
                h["speed"].append(float(infos["speed_kmh"][k]))
        new = (term | trunc) & live
        if new.any():
            fi = infos["final_info"]
            reports_failure |= "failure" in fi
            out["success"][new] = fi["is_success"][new]
            out["max_off"][new] = fi["max_offtracking_m"][new]
            out["max_art"][new] = fi["max_articulation_deg"][new]
            if "stop_distance_m" in fi:
                sd = fi["stop_distance_m"][new]
                out["stop"][new] = np.where(sd >= 0, sd, np.nan)
            failure[new] = failure_of(fi, term, new)
            for key in metric_keys:
                if key in fi and key != "stop_distance_m":
                    col = metrics.setdefault(key, np.full(N, np.nan))
                    col[new] = np.asarray(fi[key], dtype=float).reshape(N, -1)[new].mean(axis=1)
        done[:] |= term | trunc
        return done.all()

    env = gym.make_vec(env_id, num_envs=episodes, autoreset_mode="same_step", **(env_kwargs or {}))
    task = env.task
    ctrl = make(controller, env)
    name = label or getattr(ctrl, "name", controller)
    metric_keys = list(task.episode_metrics)
    obs, _ = env.reset(seed=seed)
    ctrl.reset()
    with compile_notice() if progress else contextlib.nullcontext():  # the first step compiles the dynamics
        finished = advance()
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=task.max_steps + 1, initial=1, desc=f"{name} ({N} episodes)", unit="step", leave=False)
    try:
        for _ in range(task.max_steps):
            if finished:
                break
            finished = advance()
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{int(done.sum())}/{N} done", refresh=False)
    finally:
        if bar is not None:
            bar.close()
        env.close()
    reports_failure |= "failure" in task.last_info
    kinds = failure_kinds(task, reports_failure)
    kinds += sorted(set(failure[failure != "none"]) - set(kinds))  # a kind the task did not list still shows up
    fail_ind = {k: (failure == k).astype(float) for k in kinds}
    res = {"controller": name, "success_rate": float(out["success"].mean()),
           "failure_rates": {k: float(v.mean()) for k, v in fail_ind.items()},
           "jackknife_rate": float(jack.mean()), "rollover_rate": float(roll.mean()),
           "mean_return": float(ret.mean()),
           "max_offtracking_m": float(out["max_off"].mean()), "max_articulation_deg": float(out["max_art"].mean())}
    stops = out["stop"][np.isfinite(out["stop"])]
    res["stop_distance_m"] = float(stops.mean()) if stops.size else None
    for key, col in metrics.items():
        ok = np.isfinite(col)
        res[key] = float(col[ok].mean()) if ok.any() else None
    res["task_metrics"] = list(metrics)
    # 95 % intervals: the percentile bootstrap over the episodes (one stratum), every mean on the same resamples
    cols = {"success_rate": out["success"], **{f"failure:{k}": v for k, v in fail_ind.items()},
            "jackknife_rate": jack.astype(float), "rollover_rate": roll.astype(float), "mean_return": ret,
            "max_offtracking_m": out["max_off"], "max_articulation_deg": out["max_art"],
            "stop_distance_m": out["stop"], **{k: np.where(np.isfinite(v), v, np.nan) for k, v in metrics.items()}}
    cis = dict(zip(cols, bootstrap_mean_ci(np.column_stack(list(cols.values())), reps=BOOTSTRAP_REPS, seed=seed)))
    for key, ci in cis.items():
        if not key.startswith("failure:"):
            res[f"{key}_ci95"] = ci
    res["failure_rates_ci95"] = {k: cis[f"failure:{k}"] for k in kinds}
    res["success_rate_wilson95"] = wilson_interval(int(out["success"].sum()), N)
    res["failure_rates_wilson95"] = {k: wilson_interval(int(v.sum()), N) for k, v in fail_ind.items()}
    res["jackknife_rate_wilson95"] = wilson_interval(int(jack.sum()), N)
    res["rollover_rate_wilson95"] = wilson_interval(int(roll.sum()), N)
    res["ci95_method"] = (f"percentile bootstrap over the {N} episodes, {BOOTSTRAP_REPS} resamples (one stratum; "
                          "rliable's method); *_wilson95: Wilson score intervals of the rates")
    res["episodes"] = int(N)
    res["seed"] = int(seed)
    res["per_episode"] = [_episode_row(i, seed, out, failure, ret, steps, jack, roll, metrics) for i in range(N)]
    return res, hist


def _num(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _episode_row(i, seed, out, failure, ret, steps, jack, roll, metrics) -> dict:
    row = {"seed": int(seed) + i, "success": bool(out["success"][i]), "failure": str(failure[i]),
           "return": float(ret[i]), "steps": int(steps[i]), "jackknife": bool(jack[i]), "rollover": bool(roll[i]),
           "max_offtracking_m": float(out["max_off"][i]), "max_articulation_deg": float(out["max_art"][i]),
           "stop_distance_m": _num(out["stop"][i])}
    row.update({k: _num(v[i]) for k, v in metrics.items()})
    return row


EPISODE_COLUMNS = ("seed", "success", "failure", "return", "steps", "jackknife", "rollover", "max_offtracking_m",
                   "max_articulation_deg", "stop_distance_m")


def write_csv(results: list[dict], path: str | os.PathLike) -> None:
    """The per-episode rows of every result, one CSV: a ``controller`` column, then ``EPISODE_COLUMNS`` and the
    task metrics any result has (empty where an episode has none; booleans as 1/0)."""
    import csv
    extra: list[str] = []
    for r in results:
        extra += [k for k in r.get("task_metrics", []) if k not in extra]
    cols = ["controller", *EPISODE_COLUMNS, *extra]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in results:
            for row in r["per_episode"]:
                vals = [r["controller"]] + [row.get(c) for c in cols[1:]]
                w.writerow(["" if v is None else int(v) if isinstance(v, bool) else v for v in vals])


def table_rows(results: list[dict]) -> tuple[list[str], list[list[str]]]:
    """Headers and rows of the console table: one column per rate, failure kind (``fail:<kind>``),
    metric and per-task metric that any of the results has."""
    kinds: list[str] = []
    extra: list[str] = []
    for r in results:
        kinds += [k for k in r.get("failure_rates", {}) if k not in kinds]
        extra += [k for k in r.get("task_metrics", []) if k not in extra]
    cols = (["success_rate", "success_ci95"] + [f"fail:{k}" for k in kinds]
            + ["jackknife_rate", "rollover_rate", "mean_return", "max_offtracking_m", "max_articulation_deg",
               "stop_distance_m"] + extra)
    rows = []
    for r in results:
        vals = []
        for c in cols:
            if c == "success_ci95":
                ci = r.get("success_rate_ci95")
                vals.append("-" if ci is None else f"{ci[0]:.3f}-{ci[1]:.3f}")
                continue
            v = r.get("failure_rates", {}).get(c[5:]) if c.startswith("fail:") else r.get(c)
            vals.append("-" if v is None else f"{v:.3f}")
        rows.append([r["controller"]] + vals)
    return ["controller"] + cols, rows


def print_table(results: list[dict]) -> None:
    headers, rows = table_rows(results)
    widths = [max(len(h), *(len(row[j]) for row in rows)) for j, h in enumerate(headers)]
    line = lambda cells: "  ".join(c.ljust(w) if j == 0 else c.rjust(w)  # noqa: E731
                                   for j, (c, w) in enumerate(zip(cells, widths)))
    print(line(headers))
    for row in rows:
        print(line(row))
    if results:
        n = results[0]["episodes"]
        print(f"({n} episodes from seed {results[0]['seed']}; success_ci95: percentile bootstrap 95 % interval; "
              "the JSON has one for every mean, Wilson intervals of the rates and the per-episode rows)")


def plot(histories: dict, path: str | os.PathLike, title: str) -> None:
    from matplotlib.figure import Figure  # no pyplot: the backend stays as the caller set it
    n = len(histories)
    fig = Figure(figsize=(5 * n, 11))
    ax = fig.subplots(3, n, squeeze=False)
    for j, (name, hist) in enumerate(histories.items()):
        for k, h in enumerate(hist):
            xy0, xyr = np.array(h["xy0"]), np.array(h["xyr"])
            if len(xy0) == 0:
                continue
            l, = ax[0, j].plot(xy0[:, 0], xy0[:, 1], lw=1.2, label=f"episode {k} tractor")
            ax[0, j].plot(xyr[:, 0], xyr[:, 1], "--", lw=1, color=l.get_color(), label=f"episode {k} rear unit")
            ax[1, j].plot(h["t"], h["art"], color=l.get_color())
            ax[2, j].plot(h["t"], h["speed"], color=l.get_color())
        ax[0, j].set_title(name); ax[0, j].set_aspect("equal", adjustable="datalim"); ax[0, j].legend(fontsize=6)
        ax[1, j].set_ylabel("articulation [deg]"); ax[2, j].set_ylabel("speed [km/h]"); ax[2, j].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)


def compare_path(plot_path) -> Path:
    """Where ``--plot P`` puts the metric comparison beside the trajectories: ``P``'s name with ``_metrics``."""
    p = Path(plot_path)
    return p.with_name(p.stem + "_metrics" + p.suffix)


def _distribution_metrics(results: list[dict]) -> list[str]:
    keys = ["max_offtracking_m"]
    if any(row.get("stop_distance_m") is not None for r in results for row in r["per_episode"]):
        keys.append("stop_distance_m")
    for r in results:
        keys += [k for k in r.get("task_metrics", []) if k not in keys]
    return keys


def plot_compare(results: list[dict], path: str | os.PathLike, title: str) -> None:
    """The metric comparison of the controllers: success rate with its bootstrap 95 % interval (and Wilson's),
    the outcome of every episode stacked by kind (success, each failure, unfinished), and the distribution
    over the episodes of maximum off-tracking, the stopping distance (where the task reports it) and each
    task metric (e.g. rearward amplification), one box per controller with every episode drawn as a dot."""
    from matplotlib.figure import Figure  # no pyplot: the backend stays as the caller set it
    names = [r["controller"] for r in results]
    x = np.arange(len(names))
    dist = _distribution_metrics(results)
    n_ax = 2 + len(dist)
    ncol = min(3, n_ax)
    nrow = -(-n_ax // ncol)
    width = max(4.5, 0.9 * len(names) + 1.5)
    fig = Figure(figsize=(width * ncol, 4.2 * nrow))
    axes = fig.subplots(nrow, ncol, squeeze=False).ravel()
    for ax in axes[n_ax:]:
        ax.set_visible(False)
    ax = axes[0]
    sr = np.array([r["success_rate"] for r in results])
    ci = np.array([r.get("success_rate_ci95") or [v, v] for r, v in zip(results, sr)])
    ax.bar(x, sr, color="tab:green", alpha=0.7)
    ax.errorbar(x, sr, yerr=[sr - ci[:, 0], ci[:, 1] - sr], fmt="none", ecolor="k", capsize=5, lw=1.5,
                label="bootstrap 95 %")
    wil = [r.get("success_rate_wilson95") for r in results]
    if all(w is not None for w in wil):
        w = np.array(wil)
        ax.errorbar(x + 0.18, sr, yerr=[sr - w[:, 0], w[:, 1] - sr], fmt="none", ecolor="0.5", capsize=3, lw=1,
                    label="Wilson 95 %")
    for xi, v, hi in zip(x, sr, ci[:, 1]):
        ax.text(xi, hi + 0.02, f"{100 * v:.1f} %", ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 1.25)
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_ylabel("success rate")
    ax.set_title("success")
    ax.legend(fontsize=7, loc="upper center", ncol=2)
    ax = axes[1]
    kinds: list[str] = []
    for r in results:
        kinds += [k for k in r.get("failure_rates", {}) if k not in kinds]
    bottom = sr.copy()
    ax.bar(x, sr, color="tab:green", label="success")
    colors = ["tab:red", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "0.3"]
    for j, k in enumerate(kinds):
        v = np.array([r.get("failure_rates", {}).get(k, 0.0) for r in results])
        ax.bar(x, v, bottom=bottom, color=colors[j % len(colors)], label=k)
        bottom += v
    ax.bar(x, np.clip(1.0 - bottom, 0, None), bottom=bottom, color="0.85", label="unfinished")
    ax.set_ylim(0, 1)
    ax.set_ylabel("fraction of episodes")
    ax.set_title("outcome")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    rng = np.random.default_rng(0)
    for ax, key in zip(axes[2:], dist):
        data = [np.array([row.get(key) for row in r["per_episode"] if row.get(key) is not None], float)
                for r in results]
        keep = [j for j, d in enumerate(data) if d.size]
        if keep:
            ax.boxplot([data[j] for j in keep], positions=x[keep], widths=0.5, showfliers=False,
                       medianprops={"color": "k"})
            for j in keep:
                ax.plot(x[j] + rng.uniform(-0.18, 0.18, data[j].size), data[j], ".", ms=2, alpha=0.35,
                        color="tab:blue")
                m, mci = results[j].get(key), results[j].get(f"{key}_ci95")
                if m is not None:
                    err = None if mci is None else [[m - mci[0]], [mci[1] - m]]
                    ax.errorbar(x[j] + 0.32, m, yerr=err, fmt="D", color="tab:red", ms=4, capsize=3, lw=1.2,
                                label="mean, 95 % interval" if j == keep[0] else None)
            ax.legend(fontsize=7)
        ax.set_title(key + ("" if key != "stop_distance_m" else " (successful stops)"))
        ax.set_ylabel(key)
    for ax in axes[:n_ax]:
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=20 if len(names) > 2 else 0, ha="right" if len(names) > 2 else "center",
                           fontsize=8)
        ax.set_xlim(-0.6, len(names) - 0.4)
    fig.suptitle(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)


def run(env_id: str, controllers: list[str], episodes: int, seed: int, json_path=None, plot_path=None,
        env_kwargs=None, csv_path=None, compare=None, labels: list[str] | None = None,
        progress: bool = False) -> list[dict]:
    """Evaluate every controller on the same episodes, print the table and write what is asked: the JSON (one
    controller's entry, or ``{"env_id", "controllers": {label: entry}}``), the per-episode CSV, the trajectory
    plot and the metric comparison (``compare``; with a ``plot_path`` and no ``compare``, beside the plot as
    ``compare_path(plot_path)``)."""
    names = controller_labels(controllers, labels)
    results, hists = [], {}
    for c, name in zip(controllers, names):
        res, hist = evaluate(env_id, c, episodes, seed, env_kwargs, record=3 if plot_path else 0, label=name,
                             progress=progress)
        results.append(res)
        hists[res["controller"]] = hist
    print_table(results)
    if json_path:
        Path(json_path).parent.mkdir(parents=True, exist_ok=True)
        payload = results[0] if len(results) == 1 else {"env_id": env_id, "controllers": {r["controller"]: r for r in results}}
        with open(json_path, "w") as f:
            json.dump(payload, f, indent=2)
    if csv_path:
        write_csv(results, csv_path)
    title = f"{env_id}: {episodes} episodes from seed {seed}"
    if plot_path:
        plot(hists, plot_path, title)
    if compare is None and plot_path:
        compare = compare_path(plot_path)
    if compare:
        plot_compare(results, compare, title)
    return results
