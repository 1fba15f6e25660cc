"""Train PPO or SAC on an artic-env environment (stable-baselines3), CleanRL-style: read top to bottom.

    artic train ArticBrakeBend-v0 --algo ppo [--config configs/agents/ppo.yaml] [--timesteps N]
                [--seed S] [--out DIR] [--resume DIR] [--max-minutes M]

The run folder keeps ``config.yaml`` (the resolved hyperparameters), ``command.txt``, ``model.zip``,
``vecnormalize.pkl`` (observation/reward normalisation statistics), ``monitor.csv`` (one row per
training episode), ``learning_curve.png``, TensorBoard logs (``tb/``), periodic checkpoints
(``checkpoints/``) and the best model by periodic evaluation (``best/``).
"""
from __future__ import annotations

import json
import os
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from artic_env._paths import CONFIG_DIR

AGENT_CONFIG_DIR = CONFIG_DIR / "agents"
ALGOS = ("ppo", "sac")
RUN_KEYS = {"n_envs", "timesteps", "normalize", "env_kwargs", "max_minutes", "eval_freq", "eval_episodes",
            "checkpoint_freq"}


def load_hyperparameters(env_id: str, algo: str, config: str | os.PathLike | None = None) -> dict:
    """The hyperparameters of ``env_id``: the file's ``default:`` section updated by the env's own section
    (rl-baselines3-zoo style; ``env_kwargs`` and ``normalize`` are merged key by key). A file without a
    ``default:`` section must have one for the env."""
    path = Path(config) if config else AGENT_CONFIG_DIR / f"{algo}.yaml"
    from artic_env._yaml import load
    with open(path) as f:
        data = load(f)
    if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
        raise ValueError(f"{path}: expected a mapping of environment ids (and default) to hyperparameter mappings")
    if env_id not in data and "default" not in data:
        raise ValueError(f"{path}: no section for {env_id} and no default section (sections: {', '.join(data)})")
    hp = dict(data.get("default") or {})
    for key, value in (data.get(env_id) or {}).items():
        if key in ("env_kwargs", "normalize", "policy_kwargs") and isinstance(value, dict):
            hp[key] = {**(hp.get(key) or {}), **value}
        else:
            hp[key] = value
    return hp


def make_training_env(env_id: str, n_envs: int, seed: int, env_kwargs: dict, monitor_path: str | None = None):
    from stable_baselines3.common.vec_env import VecMonitor

    from artic_env.sb3 import make_vec_env
    # infos="done": only finished environments' info dicts are built (all that VecMonitor, VecNormalize, the
    # algorithms and EvalCallback read)
    venv = make_vec_env(env_id, n_envs, seed=seed, infos="done", **env_kwargs)
    return VecMonitor(venv, filename=monitor_path, info_keywords=("is_success",))


class WallClockLimit:
    """Stops training after ``minutes`` of wall time (the budget of the 2-core machine)."""

    def __new__(cls, minutes: float):
        from stable_baselines3.common.callbacks import BaseCallback

        class _Limit(BaseCallback):
            def _on_training_start(self):
                self.t0 = time.time()

            def _on_step(self):
                return (time.time() - self.t0) < minutes * 60.0

        return _Limit()


def plot_learning_curve(monitor_csv: str | os.PathLike, path: str | os.PathLike, title: str) -> None:
    import csv

    from matplotlib.figure import Figure  # no pyplot: the backend stays as the caller set it
    with open(monitor_csv) as f:
        next(f)  # the monitor's JSON header line
        rows = list(csv.DictReader(f))
    if len(rows) < 2:
        return
    data = {k: np.array([float(r[k] in ("True", "1", "1.0")) if k == "is_success" else float(r[k]) for r in rows])
            for k in rows[0]}
    steps = np.cumsum(data["l"])
    w = max(1, len(steps) // 50)
    kern = np.ones(w) / w
    fig = Figure(figsize=(11, 4))
    ax = fig.subplots(1, 2)
    ax[0].plot(steps, data["r"], ".", ms=1, alpha=0.3)
    ax[0].plot(steps[w - 1:], np.convolve(data["r"], kern, "valid"), lw=2)
    ax[0].set_xlabel("environment steps"); ax[0].set_ylabel("episode return")
    if "is_success" in data:
        ax[1].plot(steps[w - 1:], np.convolve(data["is_success"], kern, "valid"), lw=2)
        ax[1].set_ylim(-0.02, 1.02)
    ax[1].set_xlabel("environment steps"); ax[1].set_ylabel(f"success rate (moving mean of {w})")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def train(env_id: str, algo: str = "ppo", config=None, timesteps: int | None = None, seed: int = 0,
          out: str | os.PathLike | None = None, resume: str | os.PathLike | None = None,
          max_minutes: float | None = None, progress: bool = True, command: str | None = None) -> Path:
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    if algo not in ALGOS:
        raise ValueError(f"--algo must be one of {ALGOS}, got {algo!r}")
    hp = load_hyperparameters(env_id, algo, config)
    run = {k: hp.pop(k) for k in list(hp) if k in RUN_KEYS}
    n_envs = int(run.get("n_envs", 16))
    total = int(timesteps if timesteps is not None else run.get("timesteps", 100_000))
    minutes = max_minutes if max_minutes is not None else run.get("max_minutes")
    env_kwargs = dict(run.get("env_kwargs") or {})
    out = Path(out) if out else Path("runs") / f"{env_id}_{algo}_s{seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    (out / "command.txt").write_text((command or " ".join(shlex.quote(a) for a in sys.argv)) + "\n")
    with open(out / "config.yaml", "w") as f:
        yaml.safe_dump({"env_id": env_id, "algo": algo, "seed": seed, "timesteps": total, "max_minutes": minutes,
                        "run": {**run, "n_envs": n_envs}, "hyperparameters": hp}, f, sort_keys=False)
    torch.set_num_threads(1)  # the environment runs on the other core of the 2-core machine

    venv = make_training_env(env_id, n_envs, seed, env_kwargs, str(out / "monitor.csv"))
    eval_env = make_training_env(env_id, 16, seed + 10_000, env_kwargs)
    norm = dict(run.get("normalize") or {})
    if resume:
        resume = Path(resume)
        venv = VecNormalize.load(str(resume / "vecnormalize.pkl"), venv)
        eval_env = VecNormalize.load(str(resume / "vecnormalize.pkl"), eval_env)
    else:
        venv = VecNormalize(venv, **norm) if norm else VecNormalize(venv, norm_obs=True, norm_reward=False)
        eval_env = VecNormalize(eval_env, **{**norm, "norm_reward": False}) if norm else VecNormalize(
            eval_env, norm_obs=True, norm_reward=False)
    eval_env.training = False
    cls = PPO if algo == "ppo" else SAC
    if resume:
        model = cls.load(str(resume / "model.zip"), env=venv, tensorboard_log=str(out / "tb"))
    else:
        model = cls(hp.pop("policy", "MlpPolicy"), venv, seed=seed, verbose=0, tensorboard_log=str(out / "tb"), **hp)
    eval_freq = max(int(run.get("eval_freq", 100_000)) // n_envs, 1)
    callbacks = [
        CheckpointCallback(save_freq=max(int(run.get("checkpoint_freq", 500_000)) // n_envs, 1),
                           save_path=str(out / "checkpoints"), name_prefix="model", save_vecnormalize=True),
        EvalCallback(eval_env, n_eval_episodes=int(run.get("eval_episodes", 32)), eval_freq=eval_freq,
                     best_model_save_path=str(out / "best"), log_path=str(out / "eval"), deterministic=True,
                     verbose=0),
    ]
    if minutes:
        callbacks.append(WallClockLimit(float(minutes)))
    t0 = time.time()
    start_steps = int(model.num_timesteps)
    model.learn(total_timesteps=total, callback=CallbackList(callbacks), progress_bar=progress,
                reset_num_timesteps=not resume)
    wall = time.time() - t0
    model.save(str(out / "model.zip"))
    venv.save(str(out / "vecnormalize.pkl"))
    venv.close()
    run_steps = int(model.num_timesteps) - start_steps
    summary = {"env_id": env_id, "algo": algo, "seed": seed, "timesteps": int(model.num_timesteps),
               "timesteps_this_run": run_steps, "wall_time_s": round(wall, 1),
               "steps_per_s": round(run_steps / max(wall, 1e-9), 1), "resumed_from": str(resume) if resume else None}
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2))
    try:
        plot_learning_curve(out / "monitor.csv", out / "learning_curve.png", f"{env_id} {algo.upper()}")
    except Exception as e:  # a plotting problem must not lose the trained model
        print(f"learning curve not drawn: {e}", file=sys.stderr)
    print(json.dumps(summary))
    return out
