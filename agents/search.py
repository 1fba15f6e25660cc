"""Hyperparameter search for the stable-baselines3 backend with Optuna, CleanRL-style: read top to bottom.

    artic tune ENV_ID --algo ppo|sac --trials N [--trial-minutes M] [--timesteps T] [--space YAML]
               [--config YAML] [--seed S] [--out DIR] [--quiet]

A trial is one ``artic train`` run (``agents.train.train``): its hyperparameters are the config's section for
the env (``configs/agents/ALGO.yaml``, or ``--config``: ``default:`` updated by the env's section) with the
sampled values put in place, written as ``trials/trial_NNNN/trial.yaml`` (a one-section config file, with the
trial's ``timesteps`` and ``max_minutes``), and trained into that folder with ``--seed S`` (every trial the same
seed); ``command.txt`` there is the ``artic train`` command that repeats it. The trained model is then scored
by ``agents.evaluate.evaluate`` on the objective's validation episodes.

**Search space** (``configs/agents/search/ALGO.yaml``, or ``--space``): a ``default:`` section and optional env
sections, which update it parameter by parameter (``name: null`` drops one). A parameter is
``{low: a, high: b}`` (float; ``log: true`` samples on a log scale, ``int: true`` integers), or
``{choices: [a, b, ...]}``, or named choices ``{choices: {small: [64, 64], large: [256, 256]}}`` (for values
Optuna cannot store, such as lists: the trial records the name). Names are put where they belong: an argument
of SB3's PPO/SAC goes to the top of the section, an argument of its policy (``net_arch``, ``log_std_init``, ...)
into ``policy_kwargs``, an env keyword (``reward_failure``, ...) into ``env_kwargs``, ``n_envs`` to the run;
``policy_kwargs.X``, ``env_kwargs.X`` and ``normalize.X`` say it explicitly. A searched ``gamma`` also sets
``normalize.gamma`` (VecNormalize's return discount) unless that is searched itself.

**Objective** (the section's ``objective:`` key, merged key by key like the parameters): ``metric``, a mean of
``evaluate``'s (``success_rate``, ``mean_return``, ``max_offtracking_m``, ``max_articulation_deg``,
``stop_distance_m`` or a task metric such as ``rearward_amplification``), ``direction`` (maximize or
minimize), ``episodes`` (validation episodes) and optionally ``failure_value``: the value an episode that ended
in a failure (jack-knife, ...) counts with, so that folding early cannot score a small off-tracking.
Validation episodes run from seed 70000 (:data:`VALIDATION_SEED`): seeds used neither for training (from
``seed``), nor for the periodic evaluation during training (from ``seed + 10000``), nor for demonstrations
(``seed + 20000``), nor for choosing the shipped seed (50000), nor for the README's tables (100000 and up).
Validation runs the env with the config's env keywords: searched env keywords (reward weights) shape training
only.

**Sampler and pruner**: TPE seeded with ``--seed`` (plus the number of trials already in the study, so a
resumed search does not repeat its random start), a third of the trials (2 to 10) sampled at random first;
a new study's first trial is the config's own values (where they lie in the space), the baseline the search
has to beat. When the objective is ``success_rate``, each periodic evaluation's success rate (EvalCallback,
seeds from ``seed + 10000``) is reported to a ``MedianPruner``: from the second evaluation on, after 3
complete trials, a trial below the median of the earlier trials at the same evaluation is stopped (state
PRUNED). Other objectives are not pruned (the periodic evaluation measures success only).

**Outputs** in ``--out`` (default ``runs/<ENV>_<algo>_search_s<seed>_<time>``), rewritten after every trial:
``study.db`` (Optuna's SQLite storage: ``--out`` of an existing search continues it, ``--trials N`` adding N
trials), ``trials.csv`` (number, state, value, the parameters, wall time, training steps, folder),
``best.yaml`` (the env's section of the config file updated by the best trial's values, ready to paste into
``configs/agents/ALGO.yaml``, beside the file's ``default:`` section so that ``--config best.yaml`` trains with
those settings, with comments naming the study, trials and objective), ``best.json`` (the same,
machine-readable) and ``optimization_history.png`` (the value of each trial and the best so far). One progress
line per trial on stdout (trials train without a progress bar; ``progress`` / ``--quiet`` is the validation's
bar); each trial's ``artic train`` output goes to its folder's ``train.log``.
"""
from __future__ import annotations

import contextlib
import copy
import csv
import inspect
import json
import math
import os
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from .train import ALGOS, AGENT_CONFIG_DIR, RUN_KEYS, load_hyperparameters, train

SEARCH_DIR = AGENT_CONFIG_DIR / "search"
VALIDATION_SEED = 70_000  # first seed of the validation episodes (see the module docstring)
DEFAULT_TRIAL_MINUTES = 3.0
SPEC_KEYS = {"low", "high", "log", "int", "choices"}
OBJECTIVE_KEYS = {"metric", "direction", "episodes", "failure_value"}
# evaluate()'s mean -> the per-episode column it is the mean of
METRICS = {"success_rate": "success", "mean_return": "return", "max_offtracking_m": "max_offtracking_m",
           "max_articulation_deg": "max_articulation_deg", "stop_distance_m": "stop_distance_m"}
NESTED = ("policy_kwargs", "env_kwargs", "normalize")
PRUNE_AFTER_TRIALS = 3  # MedianPruner: complete trials before any pruning
PRUNE_FROM_EVALUATION = 2  # ... and only from this periodic evaluation on


def make_pruner(objective: dict):
    """The pruner of a search with this objective: median pruning after ``PRUNE_AFTER_TRIALS`` complete trials
    from evaluation ``PRUNE_FROM_EVALUATION`` on (evaluations are reported as steps 1, 2, ...; Optuna prunes
    from step ``n_warmup_steps`` on) for the success rate, none for other objectives."""
    import optuna
    if objective["metric"] != "success_rate":
        return optuna.pruners.NopPruner()
    return optuna.pruners.MedianPruner(n_startup_trials=PRUNE_AFTER_TRIALS, n_warmup_steps=PRUNE_FROM_EVALUATION)


# --- the search space: names, where they go, samplers --------------------------------------------------------

def _arguments(algo: str) -> tuple[set, set]:
    """The names SB3's ``algo`` class and its policy take (what a space may search besides env keywords)."""
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.policies import ActorCriticPolicy
    from stable_baselines3.sac.policies import SACPolicy
    cls, pol = (PPO, ActorCriticPolicy) if algo == "ppo" else (SAC, SACPolicy)
    own = {"self", "policy", "env", "seed", "verbose", "tensorboard_log", "device", "_init_setup_model", "policy_kwargs"}
    algo_args = set(inspect.signature(cls.__init__).parameters) - own
    policy_args = set(inspect.signature(pol.__init__).parameters) - {"self", "observation_space", "action_space",
                                                                        "lr_schedule"}
    return algo_args, policy_args


def _env_keywords(env_id: str) -> set:
    from artic_env.envs.base import load_env_config
    return set(load_env_config(env_id)["params"])


def _normalize_keywords() -> set:
    from stable_baselines3.common.vec_env import VecNormalize
    return set(inspect.signature(VecNormalize.__init__).parameters) - {"self", "venv", "training"}


def target(name: str, algo: str, env_id: str) -> tuple[str | None, str]:
    """Where the parameter ``name`` goes in a config section: (None, key) at its top, else (``policy_kwargs``,
    ``env_kwargs`` or ``normalize``, key). ValueError for a name that is none of these."""
    algo_args, policy_args = _arguments(algo)
    where, _, key = name.rpartition(".")
    known = {"policy_kwargs": policy_args, "env_kwargs": _env_keywords(env_id), "normalize": _normalize_keywords()}
    if where:
        if where not in known:
            raise ValueError(f"unknown parameter {name!r}: a prefix is one of {', '.join(NESTED)}")
        if key not in known[where]:
            raise ValueError(f"unknown parameter {name!r}: {key!r} is not a keyword of {where} for {algo} on {env_id}")
        return where, key
    if key in RUN_KEYS and key != "n_envs":
        raise ValueError(f"{name!r} cannot be searched: a run key (the budget is --timesteps / --trial-minutes)")
    if key in algo_args or key == "n_envs":
        return None, key
    if key in policy_args:
        return "policy_kwargs", key
    if key in known["env_kwargs"]:
        return "env_kwargs", key
    raise ValueError(f"unknown parameter {name!r}: not an argument of SB3's {algo.upper()} or of its policy, nor an "
                     f"env keyword of {env_id}, nor n_envs (explicit: policy_kwargs.X, env_kwargs.X, normalize.X)")


def _check_spec(name: str, spec) -> None:
    if not isinstance(spec, dict) or not spec or set(spec) - SPEC_KEYS:
        raise ValueError(f"{name}: expected {{low, high[, log, int]}} or {{choices: [...]}}, got {spec!r}")
    if "choices" in spec:
        ch = spec["choices"]
        if set(spec) != {"choices"}:
            raise ValueError(f"{name}: choices take no low/high/log/int, got {spec!r}")
        if not isinstance(ch, (list, dict)) or not ch:
            raise ValueError(f"{name}: choices must be a non-empty list or mapping of names to values, got {ch!r}")
        if isinstance(ch, list):
            bad = [c for c in ch if not (c is None or isinstance(c, (bool, int, float, str)))]
            if bad:
                raise ValueError(f"{name}: choice {bad[0]!r} is not a number or string; name such choices: "
                                 "{choices: {name: value, ...}}")
            if len(set(map(repr, ch))) != len(ch):
                raise ValueError(f"{name}: a choice is given twice in {ch!r}")
        return
    if "low" not in spec or "high" not in spec:
        raise ValueError(f"{name}: a range needs low and high, got {spec!r}")
    lo, hi = spec["low"], spec["high"]
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in (lo, hi)):
        raise ValueError(f"{name}: low and high must be finite numbers, got {lo!r}, {hi!r}")
    if not lo < hi:
        raise ValueError(f"{name}: low must be below high, got {lo} and {hi}")
    for k in ("log", "int"):
        if k in spec and not isinstance(spec[k], bool):
            raise ValueError(f"{name}: {k} must be true or false, got {spec[k]!r}")
    if spec.get("log") and lo <= 0:
        raise ValueError(f"{name}: a log scale needs low > 0, got {lo}")
    if spec.get("int") and not (float(lo).is_integer() and float(hi).is_integer()):
        raise ValueError(f"{name}: int: true needs whole-number low and high, got {lo} and {hi}")


def _check_objective(obj, env_id: str) -> dict:
    if not isinstance(obj, dict) or set(obj) - OBJECTIVE_KEYS:
        raise ValueError(f"objective: expected a mapping of {', '.join(sorted(OBJECTIVE_KEYS))}, got {obj!r}")
    missing = [k for k in ("metric", "direction", "episodes") if k not in obj]
    if missing:
        raise ValueError(f"objective: {missing[0]} is missing (have {obj!r})")
    import gymnasium as gym
    import artic_env  # noqa: F401
    env = gym.make(env_id)
    task_metrics = set(env.unwrapped.task.episode_metrics)
    env.close()
    if obj["metric"] not in set(METRICS) | task_metrics:
        raise ValueError(f"objective: unknown metric {obj['metric']!r} for {env_id} (one of "
                         f"{', '.join(list(METRICS) + sorted(task_metrics - set(METRICS)))})")
    if obj["direction"] not in ("maximize", "minimize"):
        raise ValueError(f"objective: direction must be maximize or minimize, got {obj['direction']!r}")
    if not isinstance(obj["episodes"], int) or isinstance(obj["episodes"], bool) or obj["episodes"] < 1:
        raise ValueError(f"objective: episodes must be a whole number >= 1, got {obj['episodes']!r}")
    fv = obj.get("failure_value")
    if fv is not None and not (isinstance(fv, (int, float)) and not isinstance(fv, bool) and math.isfinite(fv)):
        raise ValueError(f"objective: failure_value must be a finite number, got {fv!r}")
    return dict(obj)


def load_space(env_id: str, algo: str, path: str | os.PathLike | None = None) -> tuple[dict, dict, dict]:
    """The search space of ``env_id`` from ``path`` (default ``configs/agents/search/ALGO.yaml``): (name -> spec,
    name -> (where, key) of :func:`target`, the objective). ValueError naming the file for a bad space."""
    from artic_env._yaml import load
    if algo not in ALGOS:
        raise ValueError(f"--algo must be one of {ALGOS}, got {algo!r}")
    path = Path(path) if path else SEARCH_DIR / f"{algo}.yaml"
    with open(path) as f:
        data = load(f)
    if not isinstance(data, dict) or not all(isinstance(v, dict) or v is None for v in data.values()):
        raise ValueError(f"{path}: expected a mapping of environment ids (and default) to parameter mappings")
    if env_id not in data and "default" not in data:
        raise ValueError(f"{path}: no section for {env_id} and no default section (sections: {', '.join(data)})")
    params, objective = {}, {}
    for section in (data.get("default") or {}, data.get(env_id) or {}):
        for name, spec in section.items():
            if name == "objective":
                objective.update(spec if isinstance(spec, dict) else {"?": spec})
            elif spec is None:
                params.pop(name, None)
            else:
                params[name] = spec
    if not params:
        raise ValueError(f"{path}: the space of {env_id} is empty (no parameter to search)")
    try:
        for name, spec in params.items():
            _check_spec(name, spec)
        places = {name: target(name, algo, env_id) for name in params}
        dup = [n for n in places if list(places.values()).count(places[n]) > 1]
        if dup:
            raise ValueError(f"{dup[0]}: the same setting is searched under two names ({', '.join(dup)})")
        objective = _check_objective(objective, env_id)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None
    return params, places, objective


def suggest(trial, name: str, spec: dict):
    """The config value of ``name`` for this trial (the value behind a named choice)."""
    if "choices" in spec:
        ch = spec["choices"]
        if isinstance(ch, dict):
            return ch[trial.suggest_categorical(name, list(ch))]
        return trial.suggest_categorical(name, ch)
    if spec.get("int"):
        return trial.suggest_int(name, int(spec["low"]), int(spec["high"]), log=bool(spec.get("log")))
    return trial.suggest_float(name, float(spec["low"]), float(spec["high"]), log=bool(spec.get("log")))


def config_value(spec: dict, value):
    """The config value of the Optuna parameter ``value`` (a named choice's value, else itself)."""
    ch = spec.get("choices")
    return copy.deepcopy(ch[value]) if isinstance(ch, dict) else value


def optuna_value(spec: dict, value):
    """The Optuna parameter that gives the config value ``value``, or None when the space does not hold it."""
    ch = spec.get("choices")
    if isinstance(ch, dict):
        return next((k for k, v in ch.items() if v == value), None)
    if ch is not None:
        return value if value in ch else None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not spec["low"] <= value <= spec["high"]:
        return None
    if spec.get("int"):
        return int(value) if float(value).is_integer() else None
    return float(value)


def changes(values: dict, places: dict) -> dict:
    """Config values by parameter name -> the nested settings of a config section (``policy_kwargs`` etc.
    as mappings); a ``gamma`` also sets ``normalize.gamma`` unless that is among the values."""
    out: dict = {}
    for name, v in values.items():
        where, key = places[name]
        if where is None:
            out[key] = v
        else:
            out.setdefault(where, {})[key] = v
    if "gamma" in out and "gamma" not in out.get("normalize", {}):
        out.setdefault("normalize", {})["gamma"] = out["gamma"]
    return out


def apply(section: dict, settings: dict) -> dict:
    """``section`` updated by ``settings``, the nested mappings key by key (as ``load_hyperparameters`` merges)."""
    new = copy.deepcopy(section)
    for k, v in settings.items():
        if k in NESTED and isinstance(v, dict):
            new[k] = {**(new.get(k) or {}), **v}
        else:
            new[k] = copy.deepcopy(v)
    return new


# --- the objective --------------------------------------------------------------------------------------------

def objective_value(rows: list[dict], objective: dict) -> float:
    """The objective of one evaluation from its ``per_episode`` rows: the mean of the metric's column (missing
    values, e.g. the stopping distance of an episode that did not stop, left out), an episode that ended in a
    failure counted as ``failure_value`` when that is given. NaN when no episode has a value."""
    col = METRICS.get(objective["metric"], objective["metric"])
    fv = objective.get("failure_value")
    vals = []
    for r in rows:
        if fv is not None and r["failure"] != "none":
            vals.append(float(fv))
        elif r.get(col) is not None and math.isfinite(float(r[col])):
            vals.append(float(r[col]))
    return float(np.mean(vals)) if vals else float("nan")


def describe_objective(objective: dict) -> str:
    fv = objective.get("failure_value")
    return (f"{objective['direction']} {objective['metric']}" + (f" (failed episodes count as {fv})" if fv is not None
                                                                   else "")
            + f" over {objective['episodes']} validation episodes from seed {VALIDATION_SEED}")


class ReportEvaluations:
    """After each periodic evaluation (``train``'s ``after_eval``): report its success rate to the trial and
    stop training when the pruner says so (``pruned`` is then True)."""

    def __new__(cls, trial):
        from stable_baselines3.common.callbacks import BaseCallback

        class _Report(BaseCallback):
            pruned = False

            def _on_step(self):
                ev = self.parent
                if not ev.evaluations_successes:
                    return True
                k = len(ev.evaluations_successes)
                trial.report(float(np.mean(ev.evaluations_successes[-1])), k)
                if trial.should_prune():
                    self.pruned = True
                    return False
                return True

        return _Report()


# --- outputs --------------------------------------------------------------------------------------------------

def write_trials_csv(study, path: Path) -> None:
    names = sorted({n for t in study.trials for n in t.params})
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["number", "state", "value", *names, "wall_time_s", "timesteps", "run"])
        for t in study.trials:
            wall = (t.datetime_complete - t.datetime_start).total_seconds() if t.datetime_complete else None
            w.writerow([t.number, t.state.name, "" if t.value is None else repr(t.value),
                        *[t.params.get(n, "") for n in names], "" if wall is None else round(wall, 1),
                        t.user_attrs.get("timesteps", ""), t.user_attrs.get("run", "")])


def write_best(study, out: Path, env_id: str, algo: str, base_section: dict, config_path: Path,
               default_section: dict | None = None) -> dict | None:
    """best.yaml and best.json of the study's best complete trial (None while there is none). best.yaml holds
    the config file's ``default:`` section as it is and the env's section updated by the best values, so that
    ``artic train ENV --config best.yaml`` trains with the best trial's settings (at the file's budget)."""
    import optuna
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not done:
        return None
    best = study.best_trial
    settings = best.user_attrs["settings"]
    section = apply(base_section, settings)
    meta = study.user_attrs
    counts = {s: sum(t.state.name == s for t in study.trials) for s in ("COMPLETE", "PRUNED", "FAIL")}
    header = [f"# Best trial of the Optuna study {study.study_name} ({out / 'study.db'}): trial {best.number} of "
              f"{len(study.trials)} ({counts['COMPLETE']} complete, {counts['PRUNED']} pruned, {counts['FAIL']} failed)",
              f"# objective: {describe_objective(meta['objective'])}: {best.value:.6g}",
              f"# each trial: seed {meta['seed']}, {meta['timesteps']} steps or {meta['trial_minutes']} min of training "
              f"from {config_path}; searched: {', '.join(best.params)}",
              f"# the {env_id} section of {config_path} with the best values: paste it into configs/agents/{algo}.yaml",
              f"# (its timesteps / max_minutes are the file's, not the trials' short budget); the default: section",
              f"# is that file's, so that `artic train {env_id} --algo {algo} --config best.yaml` trains with the best",
              f"# trial's settings"]
    sections = ({"default": default_section} if default_section else {}) | {env_id: section}
    text = "\n".join(header) + "\n" + yaml.safe_dump(sections, sort_keys=False, default_flow_style=None)
    (out / "best.yaml").write_text(text)
    payload = {"study": study.study_name, "trial": best.number, "value": best.value, "params": best.params,
               "settings": settings, "section": section, "objective": meta["objective"],
               "validation_seed": VALIDATION_SEED, "run": best.user_attrs.get("run")}
    (out / "best.json").write_text(json.dumps(payload, indent=2))
    return payload


def plot_history(study, path: Path, title: str) -> None:
    import optuna
    from matplotlib.figure import Figure  # no pyplot: the backend stays as the caller set it
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    fig = Figure(figsize=(8, 4.5))
    ax = fig.subplots()
    if done:
        x = np.array([t.number for t in done])
        y = np.array([t.value for t in done])
        pick = np.maximum if study.direction.name == "MAXIMIZE" else np.minimum
        ax.plot(x, y, "o", label="trial")
        ax.step(x, pick.accumulate(y), where="post", lw=2, label="best so far")
    others = [t.number for t in study.trials if t.state.name in ("PRUNED", "FAIL")]
    for n in others:
        ax.axvline(n, color="0.8", lw=1, zorder=0)
    from matplotlib.ticker import MaxNLocator
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("trial" + (" (grey lines: pruned or failed)" if others else ""))
    ax.set_ylabel(study.user_attrs["objective"]["metric"])
    import textwrap
    ax.set_title("\n".join(textwrap.wrap(title, 90)), fontsize=10)  # long objectives wrap, not clip
    if done:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def progress_line(study, t, n_new: int, k: int) -> str:
    import optuna
    dur = (t.datetime_complete - t.datetime_start).total_seconds() / 60 if t.datetime_complete else float("nan")
    shown = " ".join(f"{n}={v:.3g}" if isinstance(v, float) else f"{n}={v}" for n, v in t.params.items())
    state = f"value {t.value:.4g}" if t.state == optuna.trial.TrialState.COMPLETE else t.state.name.lower()
    if t.state.name == "FAIL":
        state += f" ({t.user_attrs.get('error', 'see its train.log')})"
    done = [s for s in study.trials if s.state == optuna.trial.TrialState.COMPLETE]
    best = f"best {study.best_value:.4g} (trial {study.best_trial.number})" if done else "no complete trial yet"
    base = ""
    if t.user_attrs.get("baseline"):
        sampled = [n for n in t.params if n not in (t.user_attrs.get("baseline_values") or t.params)]
        base = (" [the config's values" + (f"; sampled, the config does not set them: {', '.join(sampled)}"
                                          if sampled else "") + "]")
    return (f"trial {t.number} ({k}/{n_new}): {state} | {best} | {dur:.1f} min, {t.user_attrs.get('timesteps', '?')} "
            f"steps | {shown}{base}")


# --- the search -----------------------------------------------------------------------------------------------

def search(env_id: str, algo: str = "ppo", trials: int = 10, space=None, config=None, timesteps: int | None = None,
           trial_minutes: float | None = DEFAULT_TRIAL_MINUTES, seed: int = 0, out=None, progress: bool = True,
           command: str | None = None):
    """Run ``trials`` more trials of the search (see the module docstring); returns the Optuna study."""
    import optuna
    if not isinstance(trials, int) or trials < 1:
        raise ValueError(f"--trials: must be >= 1, got {trials}")
    if trial_minutes is not None and not trial_minutes > 0:
        raise ValueError(f"--trial-minutes: must be > 0, got {trial_minutes}")
    params, places, objective = load_space(env_id, algo, space)
    config_path = Path(config) if config else AGENT_CONFIG_DIR / f"{algo}.yaml"
    hp = load_hyperparameters(env_id, algo, config_path)  # the base every trial starts from
    from artic_env._yaml import load
    file_sections = load(config_path.read_text()) or {}
    base_section = dict(file_sections.get(env_id) or {})  # what best.yaml updates
    default_section = dict(file_sections.get("default") or {})  # best.yaml keeps it, so --config best.yaml works
    total = int(timesteps if timesteps is not None else hp.get("timesteps", 100_000))
    minutes = trial_minutes if trial_minutes is not None else hp.get("max_minutes")
    eval_kwargs = dict(hp.get("env_kwargs") or {})  # validation: the task as the config defines it

    out = Path(out) if out else Path("runs") / f"{env_id}_{algo}_search_s{seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    storage = f"sqlite:///{out / 'study.db'}"
    name = f"{env_id}_{algo}"
    meta = {"env_id": env_id, "algo": algo, "objective": objective, "seed": seed, "timesteps": total,
            "trial_minutes": minutes, "config": str(config_path), "space": {k: params[k] for k in sorted(params)}}
    optuna.logging.set_verbosity(optuna.logging.ERROR)  # one line per trial of our own instead
    before = 0
    if (out / "study.db").exists():
        try:
            old = optuna.load_study(study_name=name, storage=storage)
        except KeyError:
            raise ValueError(f"--out {out}: its study.db holds no study {name} (another env or algorithm: "
                             f"{', '.join(optuna.get_all_study_names(storage))}); give another --out") from None
        if old.user_attrs.get("objective") != objective:
            raise ValueError(f"--out {out}: the study there has the objective {old.user_attrs.get('objective')}, "
                             f"this space {objective}: values would not compare; give another --out")
        before = len(old.trials)
    n_startup = max(2, min(10, (before + trials) // 3))
    pruner = make_pruner(objective)
    study = optuna.create_study(study_name=name, storage=storage, load_if_exists=True,
                                direction=objective["direction"],
                                sampler=optuna.samplers.TPESampler(seed=seed + before, n_startup_trials=n_startup),
                                pruner=pruner)
    if before and study.user_attrs.get("space") != meta["space"]:
        print(f"artic tune: note: the space differs from the one the study in {out} started with; continuing",
              file=sys.stderr)
    for k, v in meta.items():
        study.set_user_attr(k, v)
    with open(out / "command.txt", "a") as f:  # one line per invocation: a resumed search adds its own
        f.write((command or " ".join(shlex.quote(a) for a in sys.argv)) + "\n")
    if before == 0:  # the baseline: the config's own values, where the space holds them
        current = {}
        for n, (where, key) in places.items():
            v = hp.get(key) if where is None else (hp.get(where) or {}).get(key)
            ov = optuna_value(params[n], v) if v is not None else None
            if ov is not None:
                current[n] = ov
        if current:  # a searched parameter the config does not set is sampled (and named in the progress line)
            study.enqueue_trial(current, user_attrs={"baseline": True, "baseline_values": sorted(current)})

    def run_trial(trial) -> float:
        values = {n: suggest(trial, n, spec) for n, spec in params.items()}
        settings = changes(values, places)
        trial.set_user_attr("settings", settings)
        folder = out / "trials" / f"trial_{trial.number:04d}"
        folder.mkdir(parents=True, exist_ok=True)
        section = apply(hp, settings)
        section["timesteps"], section["max_minutes"] = total, minutes
        cfg = folder / "trial.yaml"
        cfg.write_text(f"# trial {trial.number} of the study {name} ({out / 'study.db'})\n"
                       + yaml.safe_dump({env_id: section}, sort_keys=False, default_flow_style=None))
        trial.set_user_attr("run", str(folder))
        report = ReportEvaluations(trial)
        cmd = (f"artic train {env_id} --algo {algo} --config {shlex.quote(str(cfg))} --seed {seed} "
               f"--out {shlex.quote(str(folder))}")
        try:
            with open(folder / "train.log", "w") as log, contextlib.redirect_stdout(log):
                train(env_id, algo, config=cfg, seed=seed, out=folder, progress=False, command=cmd,
                      final_eval_episodes=0, after_eval=report)
        except Exception as e:
            trial.set_user_attr("error", f"{type(e).__name__}: {' '.join(str(e).split())}"[:300])
            raise
        summary = json.loads((folder / "train_summary.json").read_text())
        trial.set_user_attr("timesteps", summary["timesteps"])
        trial.set_user_attr("train_wall_s", summary["wall_time_s"])
        if report.pruned:
            raise optuna.TrialPruned()
        from .evaluate import evaluate
        res, _ = evaluate(env_id, str(folder / "model.zip"), objective["episodes"], VALIDATION_SEED, eval_kwargs,
                          progress=progress)
        value = objective_value(res["per_episode"], objective)
        trial.set_user_attr("validation", {k: res[k] for k in ("success_rate", "failure_rates", "mean_return",
                                                                  "max_offtracking_m") if k in res})
        (folder / "validation.json").write_text(json.dumps({"objective": objective, "value": value, **res}, indent=2))
        if not math.isfinite(value):
            raise ValueError(f"objective {objective['metric']}: no validation episode has a value")
        return value

    k = 0

    def after_trial(study, t) -> None:
        nonlocal k
        k += 1
        print(progress_line(study, t, trials, k), flush=True)
        write_trials_csv(study, out / "trials.csv")
        write_best(study, out, env_id, algo, base_section, config_path, default_section)
        try:
            plot_history(study, out / "optimization_history.png",
                         f"{name}: {describe_objective(objective)}")
        except Exception as e:  # a plotting problem must not stop the search
            print(f"optimization history not drawn: {e}", file=sys.stderr)

    print(f"artic tune: {trials} trial(s) of {name} into {out} ({before} there before); objective: "
          f"{describe_objective(objective)}; each trial {total} steps or {minutes} min, seed {seed}", flush=True)
    study.optimize(run_trial, n_trials=trials, callbacks=[after_trial], catch=(Exception,))
    return study
