"""Evaluate controllers on an environment: a fixed, reproducible set of episodes per seed.

    artic evaluate ArticBrakeBend-v0 --controller driver --controller ebs --controller agents/models/ArticBrakeBend-v0_ppo.zip
                   --episodes 200 --seed 1000 [--json out/eval.json] [--plot out/eval.png]

Episode i runs in environment i of one native vector env reset with ``seed`` (so environment i is
seeded ``seed + i``): every controller sees the same episodes. Only each environment's first episode
counts. Per controller: success_rate, jackknife_rate, rollover_rate, mean_return, max_offtracking_m
(mean over episodes of each episode's maximum), max_articulation_deg (likewise), stop_distance_m (mean
over successful stops, where the env reports it), episodes and seed.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np


class LearnedPolicy:
    """An SB3 model (.zip) with the observation normalisation it was trained with."""

    def __init__(self, path: str | os.PathLike, env):
        from stable_baselines3 import PPO, SAC
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"no model file {path}")
        self.name = path.name
        head = path.read_bytes()[:4]
        if head[:2] != b"PK":
            raise ValueError(f"{path} is not an SB3 model zip")
        for cls in (PPO, SAC):
            try:
                self.model = cls.load(str(path), device="cpu")
                break
            except Exception:  # wrong algorithm class: try the next
                continue
        else:
            raise ValueError(f"{path}: could not load as PPO or SAC")
        stats = None
        for cand in (path.with_name(path.stem + "_vecnormalize.pkl"), path.with_name("vecnormalize.pkl")):
            if cand.exists():
                import pickle
                with open(cand, "rb") as f:
                    stats = pickle.load(f)
                break
        self.obs_rms = stats.obs_rms if stats is not None and getattr(stats, "norm_obs", False) else None
        self.clip = stats.clip_obs if stats is not None else 10.0
        self.eps = stats.epsilon if stats is not None else 1e-8
        want = self.model.observation_space.shape
        have = env.single_observation_space.shape
        if want != have:
            raise ValueError(f"{path}: the model expects observations of shape {want}, the environment gives {have}"
                             " (another vehicle or environment version?)")

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        o = np.asarray(obs, dtype=np.float32)
        if self.obs_rms is not None:
            o = np.clip((o - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + self.eps), -self.clip, self.clip)
        a, _ = self.model.predict(o.astype(np.float32), deterministic=True)
        return a


def make(controller: str, env):
    from artic_env.control.stability import make_controller
    if controller.endswith(".zip"):
        return LearnedPolicy(controller, env)
    return make_controller(controller, env)


def evaluate(env_id: str, controller: str, episodes: int = 100, seed: int = 0, env_kwargs: dict | None = None,
             record: int = 0) -> tuple[dict, list]:
    """Run ``episodes`` episodes; returns the metrics and, for the first ``record`` episodes, time
    histories (t, tractor and rearmost rear-end xy, articulation, speed)."""
    import gymnasium as gym

    import artic_env  # noqa: F401
    env = gym.make_vec(env_id, num_envs=episodes, autoreset_mode="same_step", **(env_kwargs or {}))
    task = env.task
    ctrl = make(controller, env)
    obs, _ = env.reset(seed=seed)
    ctrl.reset()
    N = episodes
    done = np.zeros(N, bool)
    ret = np.zeros(N)
    out = {k: np.zeros(N) for k in ("success", "jackknife", "rollover", "max_off", "max_art", "stop")}
    out["stop"][:] = np.nan
    jack = np.zeros(N, bool)
    roll = np.zeros(N, bool)
    hist = [{"t": [], "xy0": [], "xyr": [], "art": [], "speed": []} for _ in range(min(record, N))]
    for _ in range(task.max_steps + 1):
        a = ctrl(obs)
        obs, r, term, trunc, infos = env.step(a)
        live = ~done
        ret[live] += r[live]
        jack |= infos["jackknife"] & live
        roll |= infos["rollover"] & live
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
            out["success"][new] = fi["is_success"][new]
            out["max_off"][new] = fi["max_offtracking_m"][new]
            out["max_art"][new] = fi["max_articulation_deg"][new]
            if "stop_distance_m" in fi:
                sd = fi["stop_distance_m"][new]
                out["stop"][new] = np.where(sd >= 0, sd, np.nan)
        done |= term | trunc
        if done.all():
            break
    env.close()
    name = getattr(ctrl, "name", controller)
    stops = out["stop"][~np.isnan(out["stop"])]
    res = {"controller": name, "success_rate": float(out["success"].mean()), "jackknife_rate": float(jack.mean()),
           "rollover_rate": float(roll.mean()), "mean_return": float(ret.mean()),
           "max_offtracking_m": float(out["max_off"].mean()), "max_articulation_deg": float(out["max_art"].mean()),
           "stop_distance_m": float(stops.mean()) if stops.size else None, "episodes": int(N), "seed": int(seed)}
    return res, hist


def print_table(results: list[dict]) -> None:
    cols = ["success_rate", "jackknife_rate", "rollover_rate", "mean_return", "max_offtracking_m",
            "max_articulation_deg", "stop_distance_m"]
    print(f"{'controller':32s} " + " ".join(f"{c[:14]:>14s}" for c in cols))
    for r in results:
        vals = [("-" if r[c] is None else f"{r[c]:.3f}") for c in cols]
        print(f"{r['controller'][:32]:32s} " + " ".join(f"{v:>14s}" for v in vals))


def plot(histories: dict, path: str | os.PathLike, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(histories)
    fig, ax = plt.subplots(3, n, figsize=(5 * n, 11), squeeze=False)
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
    plt.close(fig)


def run(env_id: str, controllers: list[str], episodes: int, seed: int, json_path=None, plot_path=None,
        env_kwargs=None) -> list[dict]:
    results, hists = [], {}
    for c in controllers:
        res, hist = evaluate(env_id, c, episodes, seed, env_kwargs, record=3 if plot_path else 0)
        results.append(res)
        hists[res["controller"]] = hist
    print_table(results)
    if json_path:
        Path(json_path).parent.mkdir(parents=True, exist_ok=True)
        payload = results[0] if len(results) == 1 else {"env_id": env_id, "controllers": {r["controller"]: r for r in results}}
        with open(json_path, "w") as f:
            json.dump(payload, f, indent=2)
    if plot_path:
        plot(hists, plot_path, f"{env_id}: {episodes} episodes from seed {seed}")
    return results
