"""Train PPO or SAC on an artic-env environment (stable-baselines3), CleanRL-style: read top to bottom.

    artic train ArticBrakeBend-v0 --algo ppo [--config configs/agents/ppo.yaml] [--timesteps N]
                [--seed S | --seeds S1 S2 ...] [--out DIR] [--resume DIR] [--max-minutes M]
                [--final-eval-episodes E]

The run folder keeps ``config.yaml`` (the resolved hyperparameters), ``command.txt``, ``model.zip``,
``vecnormalize.pkl`` (observation/reward normalisation statistics), ``monitor.csv`` (one row per
training episode; its JSON header line names the env: ``env_id``), ``learning_curve.png``, TensorBoard logs
(``tb/``), periodic checkpoints (``checkpoints/``), the best model by periodic evaluation (``best/``,
``eval/evaluations.npz``) and ``train_summary.json``.

TensorBoard shows, beside SB3's own curves, the task's results of the training episodes under ``task/``
(the mean over the episodes that ended since the last log line, from each episode's final info):
``task/success_rate``, ``task/failure_<kind>`` for each of the task's failure kinds (``failure_kinds``, e.g.
jackknife, trailer_swing, plough_out, rollover), ``task/max_offtracking_m``, ``task/max_articulation_deg``,
``task/stop_distance_m`` (successful stops) and each of the task's ``episode_metrics`` (e.g.
``task/rearward_amplification``).

Periodic evaluation runs every ``eval_freq`` steps (a run key of the config): a run too short for one is
warned about on stderr before it starts, and ``train_summary.json`` lists it under ``warnings`` (with
``evaluations``, how many ran). ``final_eval_episodes`` (a run key, or ``--final-eval-episodes``; default 0:
none) evaluates the final model with ``agents.evaluate.evaluate`` on that many episodes from
``final_eval_seed`` (default 50000: seeds used neither for training, from ``seed``, nor for periodic
evaluation, from ``seed + 10000``, nor for the README's tables, from 100000); the summary's ``final_eval``
has its success rate, failure rates and 95 % intervals.

``demonstrations: {controller: NAME, steps: K}`` (a run key; SAC only) fills the replay buffer with K steps
of a classical controller (``artic evaluate --controller`` names) before SAC learns, on seeds from ``seed +
20000`` (``add_demonstrations``); ``train_summary.json`` reports them under ``demonstrations`` (episodes, success
rate, wall time, which is not part of ``wall_time_s``). ``--set KEY=VALUE`` adds environment keywords to the
config's ``env_kwargs`` (e.g. ``vehicle=b-double``); the run's config.yaml records them.

``--seeds 0 1 2`` (``train_seeds``) trains one run per seed, one after another, each in its own folder
``<ENV>_<algo>_s<seed>`` under ``--out`` (default ``runs/<ENV>_<algo>_seeds<...>_<time>``), each with a final
evaluation (100 episodes unless configured), and writes ``seeds_summary.json`` and ``seeds_summary.md``
there: per-seed rows, the IQM and the mean of the final success rates across seeds with stratified
(rliable-style, ``agents.stats``) bootstrap 95 % intervals, and the median seed (the run to ship).
"""
from __future__ import annotations

import json
import os
import shlex
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

from artic_env._paths import CONFIG_DIR

AGENT_CONFIG_DIR = CONFIG_DIR / "agents"
ALGOS = ("ppo", "sac")
RUN_KEYS = {"n_envs", "timesteps", "normalize", "env_kwargs", "max_minutes", "eval_freq", "eval_episodes",
            "checkpoint_freq", "final_eval_episodes", "final_eval_seed", "demonstrations"}
FINAL_EVAL_SEED = 50_000  # first seed of the final evaluation (see the module docstring)
DEMO_SEED_OFFSET = 20_000  # demonstrations run on seeds from seed + 20000 (see the module docstring)
SEEDS_FINAL_EPISODES = 100  # final evaluation episodes per seed of ``train_seeds`` unless configured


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
    if "default" not in data and path.resolve() != (AGENT_CONFIG_DIR / f"{algo}.yaml").resolve():
        missing = sorted({"n_envs", "normalize", "eval_freq"} - set(data[env_id]))
        if missing:  # a section copied out of the package file loses the default: section it relied on
            warnings.warn(f"{path}: no default: section, so only its {env_id} section applies; unset "
                          f"{', '.join(missing)} take artic train's own defaults (16 envs, no VecNormalize, "
                          f"evaluation every 100,000 steps), not configs/agents/{algo}.yaml's", stacklevel=2)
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


def task_episode_values(infos: list[dict], kinds: list[str], metric_keys) -> dict[str, np.ndarray]:
    """The task's results of the episodes whose final infos are ``infos`` (one dict per ended episode, as the
    SB3 adapter reports them): TensorBoard key -> one value per episode that has it (``task/success_rate``,
    ``task/failure_<kind>`` for each kind in ``kinds`` and any other a task reports, ``task/max_offtracking_m``,
    ``task/max_articulation_deg``, ``task/stop_distance_m`` of the successful stops, ``task/<key>`` per
    episode metric, non-finite values left out)."""
    from .evaluate import failure_of
    if not infos:
        return {}
    n = len(infos)
    fi = {k: np.array([inf.get(k) for inf in infos], dtype=object) for k in infos[0]}
    term = np.array([not inf.get("TimeLimit.truncated", False) for inf in infos])
    every = np.ones(n, bool)
    out = {"task/success_rate": fi["is_success"].astype(float)}
    fail = failure_of(fi, term, every)
    for k in list(kinds) + sorted(set(fail[fail != "none"]) - set(kinds)):
        out[f"task/failure_{k}"] = (fail == k).astype(float)
    for k in ("max_offtracking_m", "max_articulation_deg"):
        if k in fi:
            out[f"task/{k}"] = fi[k].astype(float)
    if "stop_distance_m" in fi:
        sd = fi["stop_distance_m"].astype(float)
        out["task/stop_distance_m"] = sd[sd >= 0]
    for k in metric_keys:
        if k in fi and k != "stop_distance_m":
            v = np.array([np.mean(np.asarray(x, dtype=float)) for x in fi[k]])
            out[f"task/{k}"] = v[np.isfinite(v)]
    return out


class TaskMetrics:
    """Logs ``task_episode_values`` of the training episodes that end at each step to TensorBoard (SB3's
    ``record_mean``: the mean over the episodes since the last log line)."""

    def __new__(cls, task):
        from stable_baselines3.common.callbacks import BaseCallback

        from .evaluate import failure_kinds
        metric_keys = tuple(task.episode_metrics)

        class _TaskMetrics(BaseCallback):
            def _on_step(self):
                dones = self.locals.get("dones")
                if dones is None or not np.any(dones):
                    return True
                infos = [self.locals["infos"][i] for i in np.nonzero(dones)[0]]
                kinds = failure_kinds(task, "failure" in infos[0])
                for key, values in task_episode_values(infos, kinds, metric_keys).items():
                    for v in values:
                        self.logger.record_mean(key, float(v))
                return True

        return _TaskMetrics()


def vector_steps(algo: str, total: int, n_envs: int, hp: dict) -> int:
    """The vector steps a run of ``total`` steps takes: PPO collects whole rollouts of ``n_steps``, SAC whole
    ``train_freq`` chunks (not counting a stop by the wall-clock limit)."""
    calls = -(-total // n_envs)
    chunk = int(hp.get("n_steps", 2048)) if algo == "ppo" else hp.get("train_freq", 1)
    if isinstance(chunk, (int, np.integer)) and chunk > 0:
        calls = -(-calls // int(chunk)) * int(chunk)
    return calls


def evaluation_count(algo: str, total: int, n_envs: int, eval_freq: int, hp: dict) -> int:
    """How many periodic evaluations a run of ``total`` steps makes (EvalCallback evaluates every
    ``max(eval_freq // n_envs, 1)`` vector steps of ``vector_steps``)."""
    return vector_steps(algo, total, n_envs, hp) // max(eval_freq // n_envs, 1)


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
          max_minutes: float | None = None, progress: bool = True, command: str | None = None,
          final_eval_episodes: int | None = None, env_kwargs: dict | None = None, after_eval=None) -> Path:
    """One training run (see the module docstring); returns its folder. ``final_eval_episodes`` overrides the
    config's run key of that name (0: no final evaluation); ``env_kwargs`` (``artic train --set``) update the
    config's env keywords and are recorded with them in the run's config.yaml. ``after_eval``: an SB3 callback
    run after each periodic evaluation (``EvalCallback``'s ``callback_after_eval``, its ``parent``; returning
    False stops training): ``agents.search`` reports the evaluations to Optuna's pruner with it."""
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    if algo not in ALGOS:
        raise ValueError(f"--algo must be one of {ALGOS}, got {algo!r}")
    hp = load_hyperparameters(env_id, algo, config)
    run = {k: hp.pop(k) for k in list(hp) if k in RUN_KEYS}
    if env_kwargs:
        run["env_kwargs"] = {**(run.get("env_kwargs") or {}), **env_kwargs}
    n_envs = int(run.get("n_envs", 16))
    total = int(timesteps if timesteps is not None else run.get("timesteps", 100_000))
    minutes = max_minutes if max_minutes is not None else run.get("max_minutes")
    env_kwargs = dict(run.get("env_kwargs") or {})
    final_episodes = int(final_eval_episodes if final_eval_episodes is not None else run.get("final_eval_episodes", 0))
    final_seed = int(run.get("final_eval_seed", FINAL_EVAL_SEED))
    out = Path(out) if out else Path("runs") / f"{env_id}_{algo}_s{seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    (out / "command.txt").write_text((command or " ".join(shlex.quote(a) for a in sys.argv)) + "\n")
    with open(out / "config.yaml", "w") as f:
        yaml.safe_dump({"env_id": env_id, "algo": algo, "seed": seed, "timesteps": total, "max_minutes": minutes,
                        "run": {**run, "n_envs": n_envs, "timesteps": total,
                                **({"max_minutes": minutes} if minutes is not None else {})},
                        "hyperparameters": hp}, f, sort_keys=False)  # (run: the values in effect, options included)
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
    demos = run.get("demonstrations")
    demo_summary = None
    if demos:
        if algo != "sac":
            raise ValueError(f"demonstrations: only SAC (off-policy) can learn from them, got --algo {algo}")
        demo_summary = add_demonstrations(model, venv, env_id, env_kwargs, str(demos["controller"]),
                                          int(demos["steps"]), seed + DEMO_SEED_OFFSET, progress)
    eval_steps = int(run.get("eval_freq", 100_000))
    eval_freq = max(eval_steps // n_envs, 1)
    warnings = []
    if evaluation_count(algo, total, n_envs, eval_steps, hp) == 0:
        warnings.append(f"--timesteps {total} is below the evaluation frequency (eval_freq {eval_steps} steps with "
                        f"{n_envs} envs): no periodic evaluation will run and best/best_model.zip will not be "
                        "written; lower eval_freq in the config or train longer")
        print(f"artic train: warning: {warnings[-1]}", file=sys.stderr)
    trained = vector_steps(algo, total, n_envs, hp) * n_envs
    if algo == "ppo" and trained != total:  # SB3's PPO stops only at the end of a rollout
        n_steps = int(hp.get("n_steps", 2048))
        warnings.append(f"--timesteps {total} is not a whole number of PPO rollouts (n_steps {n_steps} x "
                        f"{n_envs} envs = {n_steps * n_envs} steps): it trains {trained} steps")
        print(f"artic train: note: {warnings[-1]}", file=sys.stderr)
    eval_cb = EvalCallback(eval_env, n_eval_episodes=int(run.get("eval_episodes", 32)), eval_freq=eval_freq,
                           best_model_save_path=str(out / "best"), log_path=str(out / "eval"), deterministic=True,
                           verbose=0, callback_after_eval=after_eval)
    callbacks = [
        CheckpointCallback(save_freq=max(int(run.get("checkpoint_freq", 500_000)) // n_envs, 1),
                           save_path=str(out / "checkpoints"), name_prefix="model", save_vecnormalize=True),
        eval_cb,
        TaskMetrics(venv.unwrapped.task),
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
    n_evals = len(eval_cb.evaluations_timesteps)
    if n_evals == 0 and not warnings:
        warnings.append(f"no periodic evaluation ran in {run_steps} steps (eval_freq {eval_steps}; stopped by "
                        "the wall-clock limit?); best/best_model.zip was not written")
        print(f"artic train: warning: {warnings[-1]}", file=sys.stderr)
    summary = {"env_id": env_id, "algo": algo, "seed": seed, "timesteps": int(model.num_timesteps),
               "timesteps_this_run": run_steps, "wall_time_s": round(wall, 1),
               "steps_per_s": round(run_steps / max(wall, 1e-9), 1), "resumed_from": str(resume) if resume else None,
               "evaluations": n_evals, "warnings": warnings}
    if demo_summary is not None:
        summary["demonstrations"] = demo_summary
    if final_episodes > 0:
        summary["final_eval"] = final_evaluation(env_id, out / "model.zip", final_episodes, final_seed, env_kwargs,
                                                 progress)
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2))
    try:
        plot_learning_curve(out / "monitor.csv", out / "learning_curve.png", f"{env_id} {algo.upper()}")
    except Exception as e:  # a plotting problem must not lose the trained model
        print(f"learning curve not drawn: {e}", file=sys.stderr)
    print(json.dumps(summary))
    return out


def add_demonstrations(model, venv, env_id: str, env_kwargs: dict, controller: str, steps: int, seed: int,
                       progress: bool = False) -> dict:
    """Put ``steps`` transitions of a classical ``controller`` (a name of ``artic evaluate --controller``) into
    the replay buffer of the off-policy ``model`` before it learns (SAC from demonstrations, the simplest form:
    the transitions are ordinary replay samples, replaced first-in first-out like the agent's own).

    The demonstrator drives a native vector env with as many environments as the training env (the buffer's
    layout), on seeds from ``seed``. Stored as SB3 stores its own: raw observations and rewards (the
    VecNormalize wrapper ``venv`` normalises them when sampling; its observation statistics are updated with
    the demonstration observations), actions rescaled to [-1, 1], the final observation of an episode as its
    next observation, and time-outs marked as truncations. Returns the demonstrations' summary (episodes,
    success rate)."""
    import gymnasium as gym

    from .evaluate import make
    buf = model.replay_buffer
    n = int(buf.n_envs)
    if steps < n:
        raise ValueError(f"demonstrations: steps must be >= the training env count {n}, got {steps}")
    env = gym.make_vec(env_id, num_envs=n, vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP},
                       **env_kwargs)
    ctrl = make(controller, env)
    space = env.single_action_space
    t0 = time.time()
    obs, _ = env.reset(seed=seed)
    ctrl.reset()
    episodes = successes = 0
    iters = -(-steps // n)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=iters * n, desc=f"demonstrations ({controller})", unit="step", leave=False)
    try:
        for _ in range(iters):
            a = np.clip(np.asarray(ctrl(obs), dtype=np.float32).reshape(n, -1), space.low, space.high)
            nobs, r, term, trunc, infos = env.step(a)
            done = term | trunc
            next_obs = np.array(nobs, copy=True)
            if done.any():
                next_obs[done] = np.stack([infos["final_obs"][i] for i in np.flatnonzero(done)])
                fi = infos["final_info"]
                episodes += int(done.sum())
                successes += int(np.asarray(fi["is_success"])[done].sum())
                ctrl.reset(done)
            if venv.norm_obs:
                venv.obs_rms.update(obs)
            buf.add(obs, next_obs, model.policy.scale_action(a), r, done,
                    [{"TimeLimit.truncated": bool(trunc[i] and not term[i])} for i in range(n)])
            obs = nobs
            if bar is not None:
                bar.update(n)
    finally:
        if bar is not None:
            bar.close()
        env.close()
    return {"controller": controller, "steps": iters * n, "episodes": episodes, "seed": seed,
            "success_rate": successes / episodes if episodes else None, "wall_time_s": round(time.time() - t0, 1)}


FINAL_EVAL_KEYS = ("success_rate", "success_rate_ci95", "success_rate_wilson95", "failure_rates",
                   "failure_rates_ci95", "mean_return", "mean_return_ci95", "max_offtracking_m",
                   "max_offtracking_m_ci95", "stop_distance_m", "stop_distance_m_ci95", "episodes", "seed")


def final_evaluation(env_id: str, model: Path, episodes: int, seed: int, env_kwargs: dict, progress: bool) -> dict:
    """``agents.evaluate.evaluate`` of the final model: its rates, intervals and the task metrics' means."""
    from .evaluate import evaluate
    res, _ = evaluate(env_id, str(model), episodes, seed, env_kwargs, progress=progress)
    keep = {k: res[k] for k in FINAL_EVAL_KEYS if k in res}
    for k in res.get("task_metrics", []):
        keep[k], keep[f"{k}_ci95"] = res.get(k), res.get(f"{k}_ci95")
    return keep


def median_seed(rows: list[dict]) -> dict:
    """The run to ship: the middle one by final success rate (ties broken by mean return; of an even count,
    the lower of the two middle ones)."""
    order = sorted(rows, key=lambda r: (r["success_rate"], r["mean_return"]))
    return order[(len(order) - 1) // 2]


def aggregate_seeds(rows: list[dict]) -> dict:
    """Across the seeds' final evaluations (``rows``: seed, success_rate, mean_return, ...): the IQM and the
    mean of the success rates, each with a stratified bootstrap 95 % interval over the seeds (one stratum:
    one environment; rliable's 50,000 resamples), and the median seed."""
    from .stats import bootstrap_ci, iqm
    sr = np.array([r["success_rate"] for r in rows], dtype=float)
    med = median_seed(rows)
    return {"seeds": [r["seed"] for r in rows], "n_seeds": len(rows),
            "success_iqm": float(iqm(sr)), "success_iqm_ci95": bootstrap_ci(sr, iqm),
            "success_mean": float(sr.mean()), "success_mean_ci95": bootstrap_ci(sr, np.mean),
            "success_min": float(sr.min()), "success_max": float(sr.max()),
            "median_seed": med["seed"], "median_run": med["run"],
            "ci95_method": "percentile bootstrap over the seeds, 50000 resamples (rliable's stratified bootstrap "
                           "with one task); with fewer than 4 seeds the IQM is the mean"}


def seeds_markdown(env_id: str, algo: str, agg: dict, rows: list[dict]) -> str:
    """The summary table of ``train_seeds``: one row per seed and the aggregate lines."""
    pct = lambda v: f"{100 * v:.1f} %"  # noqa: E731
    ci = lambda c: "-" if c is None else f"{100 * c[0]:.1f}-{100 * c[1]:.1f} %"  # noqa: E731
    lines = [f"# {env_id} {algo.upper()}: {agg['n_seeds']} seeds", "",
             f"Final evaluation: {rows[0]['episodes']} episodes from seed {rows[0]['eval_seed']} per run.", "",
             "| seed | run | success | 95 % interval | mean return | timesteps | wall time [s] | evaluations |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        mark = " (median)" if r["seed"] == agg["median_seed"] else ""
        lines.append(f"| {r['seed']}{mark} | {r['run']} | {pct(r['success_rate'])} | {ci(r['success_rate_ci95'])} | "
                     f"{r['mean_return']:.2f} | {r['timesteps']} | {r['wall_time_s']} | {r['evaluations']} |")
    lines += ["", f"- IQM of the success rates: {pct(agg['success_iqm'])} (95 % interval {ci(agg['success_iqm_ci95'])})",
              f"- mean: {pct(agg['success_mean'])} ({ci(agg['success_mean_ci95'])}); range "
              f"{pct(agg['success_min'])}-{pct(agg['success_max'])}",
              f"- median seed: {agg['median_seed']} ({agg['median_run']})",
              f"- intervals: {agg['ci95_method']}", ""]
    return "\n".join(lines)


def train_seeds(env_id: str, algo: str = "ppo", seeds=(0, 1, 2), config=None, timesteps: int | None = None,
                out: str | os.PathLike | None = None, max_minutes: float | None = None, progress: bool = True,
                command: str | None = None, final_eval_episodes: int | None = None,
                env_kwargs: dict | None = None) -> Path:
    """Train one run per seed, one after another, and aggregate their final evaluations (see the module
    docstring); returns the folder holding the runs and ``seeds_summary.{json,md}``."""
    seeds = [int(s) for s in seeds]
    if not seeds or len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds: give distinct seeds, got {seeds}")
    if final_eval_episodes is None:
        run = {k: v for k, v in load_hyperparameters(env_id, algo, config).items() if k in RUN_KEYS}
        final_eval_episodes = int(run.get("final_eval_episodes") or SEEDS_FINAL_EPISODES)
    if final_eval_episodes < 1:
        raise ValueError("--seeds aggregates the final evaluations: --final-eval-episodes must be >= 1")
    group = Path(out) if out else Path("runs") / (f"{env_id}_{algo}_seeds{'-'.join(map(str, seeds))}_"
                                                  f"{time.strftime('%Y%m%d-%H%M%S')}")
    group.mkdir(parents=True, exist_ok=True)
    rows = []
    for s in seeds:
        run_dir = train(env_id, algo, config=config, timesteps=timesteps, seed=s, out=group / f"{env_id}_{algo}_s{s}",
                        max_minutes=max_minutes, progress=progress, command=command,
                        final_eval_episodes=final_eval_episodes, env_kwargs=env_kwargs)
        summ = json.loads((run_dir / "train_summary.json").read_text())
        fe = summ["final_eval"]
        rows.append({"seed": s, "run": run_dir.name, "success_rate": fe["success_rate"],
                     "success_rate_ci95": fe.get("success_rate_ci95"), "mean_return": fe["mean_return"],
                     "failure_rates": fe.get("failure_rates", {}), "episodes": fe["episodes"], "eval_seed": fe["seed"],
                     "timesteps": summ["timesteps"], "wall_time_s": summ["wall_time_s"],
                     "evaluations": summ["evaluations"], "warnings": summ["warnings"]})
    agg = aggregate_seeds(rows)
    payload = {"env_id": env_id, "algo": algo, **agg, "runs": rows}
    (group / "seeds_summary.json").write_text(json.dumps(payload, indent=2))
    md = seeds_markdown(env_id, algo, agg, rows)
    (group / "seeds_summary.md").write_text(md)
    print(md)
    return group
