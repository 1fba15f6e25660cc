"""PPO on Ray RLlib (new API stack: RLModule, EnvRunner, Learner) and Tune sweeps; the optional extra
``artic-env[ray]``. Nothing outside this module imports Ray, and this module imports it only inside its
functions.

    artic train ENV --algo ppo --backend rllib [--num-env-runners K] [--envs-per-runner N] [--timesteps T]
                [--config YAML] [--seed S] [--out DIR] [--address ray://HOST:10001 | auto]
    artic evaluate ENV --controller RUN_DIR
    artic tune ENV --algo ppo --samples S [--space YAML] [--timesteps T] [--out DIR] [--address ...]

Each env runner steps N environments in one call of the batched core: RLlib's ``vector_entry_point``
vectorisation mode builds the env through :func:`make_vector_env`, which returns the native vector env
(``gymnasium.make_vec(ENV, num_envs=N)``) with its default autoreset mode ``NEXT_STEP``, the one RLlib's
``SingleAgentEnvRunner`` expects (the step after an episode's end returns the reset observation, which the
runner records as the start of the next episode). Env i of the runner that RLlib gives the seed s is
seeded ``s * N + i`` (RLlib gives runner k the seed ``seed + k``): runners never share an episode.

Hyperparameters come from ``configs/agents/ppo.yaml`` (its ``default:`` section updated by the env's, as for
stable-baselines3), translated to RLlib's names by :data:`PPO_NAMES`; what SB3 takes by default and RLlib
does otherwise is set to SB3's choice (:data:`SB3_PPO_DEFAULTS`, :data:`SB3_MODEL_DEFAULTS`), so one file
means nearly the same PPO on both backends (left different: RLlib has no reward normalisation, initialises
the networks its own way and standardises advantages over the whole batch, SB3 per minibatch). The run folder: ``checkpoint/`` (the RLlib algorithm checkpoint), ``config.yaml``,
``command.txt``, ``train_summary.json`` (``timesteps``, ``num_env_runners``, ``envs_per_runner``,
``wall_time_s``, ``steps_per_s``, ...), ``learning_curve.csv`` (one row per training iteration) and
``learning_curve.png``.
"""
from __future__ import annotations

import csv
import json
import os
import shlex
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

from .train import RUN_KEYS, load_hyperparameters

RAY_EXTRA = "pip install 'artic-env[ray]'"

# configs/agents/ppo.yaml name (stable-baselines3) -> PPOConfig.training() name
PPO_NAMES = {"learning_rate": "lr", "gamma": "gamma", "gae_lambda": "lambda_", "clip_range": "clip_param",
             "ent_coef": "entropy_coeff", "vf_coef": "vf_loss_coeff", "max_grad_norm": "grad_clip",
             "n_epochs": "num_epochs", "batch_size": "minibatch_size"}
# what SB3's PPO does when the file does not say, where RLlib's default differs: same algorithm on both
SB3_PPO_DEFAULTS = {"vf_loss_coeff": 0.5, "grad_clip": 0.5, "grad_clip_by": "global_norm", "use_kl_loss": False,
                    "vf_clip_param": float("inf")}
# SB3 MlpPolicy: tanh, separate policy and value networks, a state-independent log std
SB3_MODEL_DEFAULTS = {"fcnet_hiddens": [64, 64], "fcnet_activation": "tanh", "vf_share_layers": False,
                      "free_log_std": True}
# keys of the file that are about the run, or handled here (not PPO hyperparameters)
HANDLED = {"n_steps", "policy", "policy_kwargs", "normalize"}
SAMPLE_TIMEOUT_S = 1800.0  # seconds an iteration waits for the env runners' samples
RLLIB_ENV = "artic_env-vector"  # the name make_vector_env is registered under with RLlib
SUCCESS = "is_success"  # the custom metric every env runner reports: the fraction of successful episodes
SUCCESS_METRIC = f"env_runners/{SUCCESS}"


def require_ray():
    """Import Ray (with RLlib and Tune) or fail with one line naming the extra."""
    try:
        import ray
        import ray.rllib  # noqa: F401
        import ray.tune  # noqa: F401
    except ImportError as e:
        raise ImportError(f"the rllib backend needs the ray extra ({RAY_EXTRA}): {e}") from None
    return ray


# -- the environment inside each env runner -------------------------------------------------------------
def make_vector_env(config: dict):
    """RLlib env creator: the native vector env of ``config['env_id']`` with ``config['num_envs']``
    environments (RLlib adds ``num_envs``; ``env_kwargs`` go to the env)."""
    import artic_env  # noqa: F401  (registers the environments in this env runner's process)
    env = gym.make_vec(config["env_id"], num_envs=int(config["num_envs"]), autoreset_mode="next_step",
                       **dict(config.get("env_kwargs") or {}))
    return RunnerSeeds(env)


class RunnerSeeds(gym.vector.VectorWrapper):
    """``reset(seed=s)`` seeds environment i with ``s * num_envs + i`` (the native env would give ``s + i``,
    which overlaps the runner seeded ``s + 1``)."""

    def reset(self, *, seed=None, options=None):
        if isinstance(seed, (int, np.integer)):
            seed = [int(seed) * self.num_envs + i for i in range(self.num_envs)]
        return self.env.reset(seed=seed, options=options)


def _success_callback_class():
    from ray.rllib.callbacks.callbacks import RLlibCallback

    class SuccessMetric(RLlibCallback):
        """Logs each finished episode's ``info['is_success']`` as the env-runner metric ``is_success``
        (mean over the last ``metrics_num_episodes_for_smoothing`` episodes, like episode_return_mean)."""

        def on_episode_end(self, *, episode, env_runner=None, metrics_logger=None, **kwargs):
            info = episode.get_infos(-1)
            win = env_runner.config.metrics_num_episodes_for_smoothing if env_runner is not None else 100
            if metrics_logger is not None:
                metrics_logger.log_value(SUCCESS, float(bool(info.get(SUCCESS, False))), window=win)

        def on_train_result(self, *, algorithm=None, metrics_logger=None, result: dict, **kwargs):
            # an iteration in which no episode has ended yet reports NaN (Tune wants the metric in every result)
            result.setdefault("env_runners", {}).setdefault(SUCCESS, float("nan"))

    return SuccessMetric


# -- hyperparameters --------------------------------------------------------------------------------------
def translate(hp: dict) -> tuple[dict, dict, list[str]]:
    """The PPOConfig.training() keywords, the DefaultModelConfig keywords and the keys with no RLlib
    counterpart (reported in config.yaml) of a hyperparameter mapping of configs/agents/ppo.yaml (without
    its run keys)."""
    training = dict(SB3_PPO_DEFAULTS)
    model = dict(SB3_MODEL_DEFAULTS)
    untranslated = []
    for key, value in hp.items():
        if key in PPO_NAMES:
            training[PPO_NAMES[key]] = value
        elif key == "policy_kwargs":
            pk = dict(value or {})
            arch = pk.pop("net_arch", None)
            if isinstance(arch, dict):  # SB3's dict(pi=[...], vf=[...]): RLlib has one size for both
                if arch.get("pi") != arch.get("vf"):
                    untranslated.append("policy_kwargs.net_arch (different pi and vf)")
                arch = arch.get("pi")
            if arch is not None:
                model["fcnet_hiddens"] = [int(x) for x in arch]
            untranslated += [f"policy_kwargs.{k}" for k in pk]
        elif key == "policy":
            if value != "MlpPolicy":
                untranslated.append(f"policy ({value})")
        elif key not in HANDLED:
            untranslated.append(key)
    if training.get("grad_clip") is None:
        training.pop("grad_clip_by")
    return training, model, untranslated


def ppo_config(env_id: str, hp: dict, run: dict, num_env_runners: int, envs_per_runner: int, seed: int,
               training_overrides: dict | None = None):
    """The PPOConfig of a run: ``num_env_runners`` runners (0: sampling in the driver) of
    ``envs_per_runner`` environments, ``n_steps`` steps per environment per iteration."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.connectors.env_to_module import MeanStdFilter
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    training, model, untranslated = translate(hp)
    n_steps = int(hp.get("n_steps", 2048))
    batch = n_steps * max(num_env_runners, 1) * envs_per_runner
    training["train_batch_size_per_learner"] = batch
    training["minibatch_size"] = min(int(training.get("minibatch_size", 64)), batch)
    training.update(training_overrides or {})
    norm = run.get("normalize")
    norm_obs = True if norm is None else bool((norm or {}).get("norm_obs", False))
    if norm and norm.get("norm_reward"):
        untranslated.append("normalize.norm_reward (RLlib has no reward normalisation)")
    from ray.tune.registry import register_env
    register_env(RLLIB_ENV, make_vector_env)  # RLlib takes a class or a registered name, not a function
    env_config = {"env_id": env_id, "env_kwargs": dict(run.get("env_kwargs") or {})}
    cfg = (PPOConfig()
           .environment(RLLIB_ENV, env_config=env_config)
           .env_runners(num_env_runners=num_env_runners, num_envs_per_env_runner=envs_per_runner,
                        gym_env_vectorize_mode="vector_entry_point", rollout_fragment_length=n_steps,
                        num_cpus_per_env_runner=1,
                        # RLlib's default (60 s) drops a slow runner's samples from the batch: wait instead
                        sample_timeout_s=SAMPLE_TIMEOUT_S,
                        env_to_module_connector=(lambda env, spaces, device: MeanStdFilter(clip_by_value=10.0))
                        if norm_obs else None)
           .training(**training)
           .rl_module(model_config=DefaultModelConfig(**model))
           .callbacks(_success_callback_class())
           .debugging(seed=seed, log_level="ERROR")
           .reporting(metrics_num_episodes_for_smoothing=100))
    cfg.framework("torch")
    resolved = {"training": training, "model": model, "observation_filter": "MeanStdFilter" if norm_obs else None,
                "num_env_runners": num_env_runners, "envs_per_runner": envs_per_runner,
                "rollout_fragment_length": n_steps, "untranslated": untranslated}
    return cfg, resolved


def init_ray(address: str | None, num_cpus: int):
    """Connect to the cluster at ``address`` (``ray://HOST:10001`` through Ray Client, or ``auto`` on a
    node of a running cluster), or start a local Ray with ``num_cpus`` logical CPUs; a Ray this process
    has already started is used as it is. Returns (ray, whether this call started it)."""
    ray = require_ray()
    if ray.is_initialized():
        return ray, False
    common = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    if address:
        ray.init(address=address, **common)
        return ray, True
    for attempt in range(3):
        try:
            ray.init(num_cpus=num_cpus, object_store_memory=256 * 1024 ** 2, **common)
            return ray, True
        except Exception as e:  # Ray waits 30 s (fixed) for its raylet: a busy machine can take longer
            if "timed out during startup" not in str(e) or attempt == 2:
                raise
            ray.shutdown()
    raise AssertionError("unreachable")


def _finite(x):
    """A float for JSON: None for NaN or a missing value."""
    return float(x) if x is not None and np.isfinite(float(x)) else None


def _runner_envs(algo) -> list[str]:
    """'<vector env class> x <num_envs>' of every env runner that has an env."""
    def describe(runner):
        env = getattr(runner, "env", None)
        return None if env is None else f"{type(env.unwrapped).__name__} x {env.unwrapped.num_envs}"
    group = algo.env_runner_group
    found = group.foreach_env_runner(describe, local_env_runner=group.num_remote_env_runners() == 0)
    return [d for d in found if d is not None]


def _iteration_row(result: dict, t0: float) -> dict:
    er = result.get("env_runners", {}) or {}
    def num(v):
        return float(v) if v is not None and np.isfinite(float(v)) else float("nan")
    return {"iteration": int(result.get("training_iteration", 0)),
            "env_steps": int(result.get("num_env_steps_sampled_lifetime", er.get("num_env_steps_sampled_lifetime", 0))),
            "wall_time_s": round(time.time() - t0, 2),
            "episode_return_mean": num(er.get("episode_return_mean")),
            "episode_len_mean": num(er.get("episode_len_mean")),
            "episode_len_max": num(er.get("episode_len_max")),
            "success_rate": num(er.get(SUCCESS)),
            "episodes": int(er.get("num_episodes_lifetime", 0) or 0)}


def plot_learning_curve(rows: list[dict], path, title: str) -> None:
    from matplotlib.figure import Figure  # no pyplot: the backend stays as the caller set it
    if not rows:
        return
    steps = [r["env_steps"] for r in rows]
    fig = Figure(figsize=(11, 4))
    ax = fig.subplots(1, 2)
    ax[0].plot(steps, [r["episode_return_mean"] for r in rows], ".-")
    ax[0].set_xlabel("environment steps"); ax[0].set_ylabel("episode return (mean of the last 100)")
    ax[1].plot(steps, [r["success_rate"] for r in rows], ".-")
    ax[1].set_ylim(-0.02, 1.02)
    ax[1].set_xlabel("environment steps"); ax[1].set_ylabel("success rate (last 100 episodes)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def train(env_id: str, algo: str = "ppo", config=None, timesteps: int | None = None, seed: int = 0,
          out=None, num_env_runners: int = 2, envs_per_runner: int | None = None, address: str | None = None,
          max_minutes: float | None = None, progress: bool = True, command: str | None = None,
          num_cpus: int | None = None, env_kwargs: dict | None = None) -> Path:
    """Train PPO with RLlib; see the module docstring for the run folder. ``envs_per_runner`` defaults to
    the config's ``n_envs`` shared out over the runners; ``env_kwargs`` (``--set``) update the config's."""
    if algo != "ppo":
        raise ValueError(f"--backend rllib trains ppo only, got --algo {algo}")
    if num_env_runners < 0:
        raise ValueError(f"--num-env-runners: must be >= 0, got {num_env_runners}")
    hp = load_hyperparameters(env_id, algo, config)
    run = {k: hp.pop(k) for k in list(hp) if k in RUN_KEYS}
    if env_kwargs:
        run["env_kwargs"] = {**(run.get("env_kwargs") or {}), **env_kwargs}
    if envs_per_runner is None:
        envs_per_runner = max(1, int(run.get("n_envs", 16)) // max(num_env_runners, 1))
    if envs_per_runner < 1:
        raise ValueError(f"--envs-per-runner: must be >= 1, got {envs_per_runner}")
    total = int(timesteps if timesteps is not None else run.get("timesteps", 100_000))
    minutes = max_minutes if max_minutes is not None else run.get("max_minutes")
    out = Path(out) if out else Path("runs") / f"{env_id}_{algo}_rllib_s{seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "command.txt").write_text((command or " ".join(shlex.quote(a) for a in sys.argv)) + "\n")
    cfg, resolved = ppo_config(env_id, hp, run, num_env_runners, envs_per_runner, seed)
    import ray as _ray_version
    with open(out / "config.yaml", "w") as f:
        yaml.safe_dump({"env_id": env_id, "algo": algo, "backend": "rllib", "ray_version": _ray_version.__version__,
                        "seed": seed, "timesteps": total, "max_minutes": minutes, "address": address,
                        "run": {**run, "n_envs": num_env_runners * envs_per_runner or envs_per_runner},
                        "hyperparameters": hp, "rllib": resolved}, f, sort_keys=False)
    ray, started = init_ray(address, num_cpus or num_env_runners + 1)
    import torch
    torch.set_num_threads(1)  # the env runners use the other cores
    algo_obj = cfg.build_algo()
    # what steps inside each env runner: the native vector env (not a Sync/Async wrapper of single envs)
    envs = _runner_envs(algo_obj)
    rows, t0 = [], time.time()
    try:
        steps = 0
        while steps < total:
            result = algo_obj.train()
            row = _iteration_row(result, t0)
            rows.append(row)
            steps = row["env_steps"]
            if progress:
                print(f"iteration {row['iteration']}: {steps} steps, return {row['episode_return_mean']:.3g}, "
                      f"success {row['success_rate']:.3f}, {row['wall_time_s']:.0f} s", flush=True)
            if minutes and time.time() - t0 > 60.0 * float(minutes):
                break
        wall = time.time() - t0
        algo_obj.save_to_path(str(out / "checkpoint"))
    finally:
        algo_obj.stop()
        if started:
            ray.shutdown()
    with open(out / "learning_curve.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    summary = {"env_id": env_id, "algo": algo, "backend": "rllib", "seed": seed, "timesteps": int(steps),
               "iterations": len(rows), "num_env_runners": num_env_runners, "envs_per_runner": envs_per_runner,
               "wall_time_s": round(wall, 2), "steps_per_s": round(steps / max(wall, 1e-9), 1),
               "final_success_rate": _finite(rows[-1]["success_rate"]),
               "final_episode_return_mean": _finite(rows[-1]["episode_return_mean"]), "env_runner_envs": envs}
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2))
    try:
        plot_learning_curve(rows, out / "learning_curve.png", f"{env_id} PPO (RLlib, {num_env_runners} env runners "
                            f"x {envs_per_runner} envs)")
    except Exception as e:  # a plotting problem must not lose the trained model
        print(f"learning curve not drawn: {e}", file=sys.stderr)
    print(json.dumps(summary))
    return out


# -- evaluation: a run folder as a controller -------------------------------------------------------------
def is_rllib_run(path) -> bool:
    p = Path(path)
    return p.is_dir() and (p / "checkpoint").is_dir()


class RLlibPolicy:
    """The policy of an ``artic train --backend rllib`` run folder (or of its ``checkpoint/``): the RLModule
    and the observation filter's statistics, acting deterministically (the mean of the Gaussian, clipped
    to the action space)."""

    def __init__(self, path, env):
        require_ray()
        from ray.rllib.core import (COMPONENT_ENV_RUNNER, COMPONENT_ENV_TO_MODULE_CONNECTOR, COMPONENT_LEARNER,
                                    COMPONENT_LEARNER_GROUP, COMPONENT_RL_MODULE, DEFAULT_MODULE_ID)
        from ray.rllib.core.rl_module.rl_module import RLModule
        path = Path(path)
        ckpt = path / "checkpoint" if (path / "checkpoint").is_dir() else path
        mod_dir = ckpt / COMPONENT_LEARNER_GROUP / COMPONENT_LEARNER / COMPONENT_RL_MODULE / DEFAULT_MODULE_ID
        if not mod_dir.is_dir():
            raise ValueError(f"--controller {path}: not an RLlib run folder or checkpoint (no {mod_dir.relative_to(ckpt)})")
        self.name = path.name
        self.module = RLModule.from_checkpoint(str(mod_dir))
        self.filter = None
        conn = ckpt / COMPONENT_ENV_RUNNER / COMPONENT_ENV_TO_MODULE_CONNECTOR
        if conn.is_dir():
            from ray.rllib.connectors.connector_pipeline_v2 import ConnectorPipelineV2
            pipe = ConnectorPipelineV2.from_checkpoint(str(conn))
            for piece in pipe.connectors:
                if type(piece).__name__ == "MeanStdFilter":
                    self.filter = _filter_stats(piece.get_state())
        want = self.module.observation_space.shape
        have = env.single_observation_space.shape
        if want != have:
            raise ValueError(f"--controller {path}: the model expects observations of shape {want}, the environment "
                             f"gives {have} (another vehicle or environment version?)")
        want_a, have_a = self.module.action_space.shape, env.single_action_space.shape
        if want_a != have_a:
            raise ValueError(f"--controller {path}: the model gives actions of shape {want_a}, the environment takes "
                             f"{have_a} (trained on another environment?)")
        from .evaluate import _trained_vehicle
        trained = _trained_vehicle(ckpt)  # from the run folder's config.yaml, beside checkpoint/
        used = getattr(getattr(env, "task", None), "vehicle", None)
        if trained and used is not None and trained != used.name:
            raise ValueError(f"--controller {path}: the model was trained on vehicle {trained!r}, the environment "
                             f"runs {used.name!r}; evaluate it on {trained!r}")
        self.low, self.high = env.single_action_space.low, env.single_action_space.high

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        import torch
        o = np.asarray(obs, dtype=np.float32)
        if self.filter is not None:  # as RLlib's MeanStdFilter does it (ray.rllib.utils.filter), without updating
            mean, std, clip, eps = self.filter
            o = (o - mean) / (std + eps)
            if clip:
                o = np.clip(o, -clip, clip)
        with torch.no_grad():
            out = self.module.forward_inference({"obs": torch.as_tensor(o.astype(np.float32))})
            dist = self.module.get_inference_action_dist_cls().from_logits(out["action_dist_inputs"])
            a = dist.to_deterministic().sample().numpy()
        return np.clip(a, self.low, self.high)


def _filter_stats(state: dict):
    """(mean, std, clip, epsilon) of the single-agent MeanStdFilter state of a checkpoint."""
    from ray.rllib.utils.filter import RunningStat
    from ray.rllib.utils.numpy import SMALL_NUMBER
    (agent_state,) = state.values()
    rs = RunningStat.from_state(agent_state["running_stats"][0])
    return np.asarray(rs.mean, float), np.asarray(rs.std, float), agent_state.get("clip_by_value"), SMALL_NUMBER


# -- Tune --------------------------------------------------------------------------------------------------
SAMPLERS = ("uniform", "loguniform", "choice", "randint", "grid")


def load_space(env_id: str, path=None) -> dict:
    """The search space of ``env_id``: a file of the shape of configs/agents/ppo.yaml whose values are
    ``{uniform: [lo, hi]}``, ``{loguniform: [lo, hi]}``, ``{randint: [lo, hi]}``, ``{choice: [...]}`` or
    ``{grid: [...]}``, under names of :data:`PPO_NAMES`."""
    from artic_env._paths import CONFIG_DIR
    path = Path(path) if path else CONFIG_DIR / "tune" / "ppo.yaml"
    space = load_hyperparameters(env_id, "ppo", path)
    for key, spec in space.items():
        if key not in PPO_NAMES:
            raise ValueError(f"{path}: {key} cannot be swept (sweepable: {', '.join(PPO_NAMES)})")
        if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in SAMPLERS):
            raise ValueError(f"{path}: {key} must be one of {{{'|'.join(SAMPLERS)}: [...]}}, got {spec!r}")
        kind, args = next(iter(spec.items()))
        if not isinstance(args, list) or not args or (kind in ("uniform", "loguniform", "randint") and len(args) != 2):
            raise ValueError(f"{path}: {key}: {kind} takes " + ("[low, high]" if kind in ("uniform", "loguniform",
                             "randint") else "a non-empty list") + f", got {args!r}")
    return space


def _sampler(spec: dict):
    from ray import tune
    kind, args = next(iter(spec.items()))
    if kind == "grid":
        return tune.grid_search(args)
    if kind == "choice":
        return tune.choice(args)
    return getattr(tune, kind)(*args)


def tune_ppo(env_id: str, samples: int, space=None, config=None, timesteps: int | None = None, seed: int = 0,
             out=None, num_env_runners: int = 0, envs_per_runner: int | None = None, address: str | None = None,
             max_concurrent: int | None = None, num_cpus: int | None = None, command: str | None = None,
             env_kwargs: dict | None = None) -> dict:
    """A Tune sweep of ``samples`` trials over the ranges of ``space`` (default configs/tune/ppo.yaml); each
    trial is the PPO of :func:`train` (same hyperparameter file, same env runners) stopped at ``timesteps``
    env steps and scored by its success rate over the last 100 episodes. Writes ``tune_summary.json``
    (every trial's values and scores, the best) and ``command.txt`` in ``out``; Tune's own results in
    ``out/tune/``."""
    if samples < 1:
        raise ValueError(f"--samples: must be >= 1, got {samples}")
    sweep = load_space(env_id, space)
    hp = load_hyperparameters(env_id, "ppo", config)
    run = {k: hp.pop(k) for k in list(hp) if k in RUN_KEYS}
    if env_kwargs:
        run["env_kwargs"] = {**(run.get("env_kwargs") or {}), **env_kwargs}
    if envs_per_runner is None:
        envs_per_runner = max(1, int(run.get("n_envs", 16)) // max(num_env_runners, 1))
    total = int(timesteps if timesteps is not None else run.get("timesteps", 100_000))
    out = Path(out) if out else Path("runs") / f"{env_id}_ppo_tune_s{seed}_{time.strftime('%Y%m%d-%H%M%S')}"
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "command.txt").write_text((command or " ".join(shlex.quote(a) for a in sys.argv)) + "\n")
    overrides = {PPO_NAMES[k]: _sampler(v) for k, v in sweep.items()}
    cfg, resolved = ppo_config(env_id, hp, run, num_env_runners, envs_per_runner, seed, overrides)
    ray, started = init_ray(address, num_cpus or os.cpu_count() or 1)
    from ray import tune
    import torch
    torch.set_num_threads(1)
    per_trial = num_env_runners + 1
    tuner = tune.Tuner(
        "PPO", param_space=cfg,
        tune_config=tune.TuneConfig(num_samples=samples, metric=SUCCESS_METRIC, mode="max",
                                    max_concurrent_trials=max_concurrent),
        run_config=tune.RunConfig(storage_path=str(out), name="tune", verbose=0,
                                  stop={"num_env_steps_sampled_lifetime": total}))
    t0 = time.time()
    try:
        grid = tuner.fit()
    except Exception as e:  # Tune's errors carry a whole traceback and the trial's result: keep the gist
        msg = " ".join(str(e).split())
        raise RuntimeError(f"the sweep failed: {msg[:500]}") from e
    finally:
        if started:
            ray.shutdown()
    inverse = {v: k for k, v in PPO_NAMES.items()}
    trials = []
    for r in grid:
        if r.error is not None:
            trials.append({"error": " ".join(str(r.error).split())[:300]})
            continue
        er = r.metrics.get("env_runners", {}) or {}
        # (the config dict Tune reports spells lambda_ as lambda)
        values = {inverse[k]: r.config[k] if k in r.config else r.config.get(k.rstrip("_")) for k in overrides}
        trials.append({"values": values,
                       "success_rate": _finite(er.get(SUCCESS)), "episode_return_mean": _finite(er.get("episode_return_mean")),
                       "timesteps": r.metrics.get("num_env_steps_sampled_lifetime")})
    scored = [t for t in trials if t.get("success_rate") is not None]
    best = max(scored, key=lambda t: (t["success_rate"], t["episode_return_mean"] or -np.inf)) if scored else None
    summary = {"env_id": env_id, "algo": "ppo", "backend": "rllib", "samples": samples, "metric": SUCCESS_METRIC,
               "timesteps_per_trial": total, "num_env_runners": num_env_runners, "envs_per_runner": envs_per_runner,
               "cpus_per_trial": per_trial, "wall_time_s": round(time.time() - t0, 1), "space": sweep,
               "trials": trials, "best": best}
    (out / "tune_summary.json").write_text(json.dumps(summary, indent=2, default=float))
    for t in trials:
        print(json.dumps(t, default=float))
    print(f"best: {json.dumps(best, default=float)}")
    return summary
