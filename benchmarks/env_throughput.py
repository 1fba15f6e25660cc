"""Env-steps per second of an environment, every figure measured in one run (random actions, a fixed table
of them drawn before timing):

- the compiled dynamics kernel alone (``dynamics.step`` of the env's vehicle and parameters at N envs,
  the reference every other figure is compared with);
- the native vector env ``gymnasium.make_vec(ENV_ID, num_envs=N)`` at N = 64 and N = 1024 (``--num-envs``)
  in each of Gymnasium's autoreset modes (NEXT_STEP, SAME_STEP, DISABLED with ``reset(options=
  {"reset_mask": done})``);
- ``vectorization_mode="sync"`` (a ``SyncVectorEnv`` of 64 single environments, a Python loop over copies);
- the environment's share of a PPO update cycle with the shipped settings (``configs/agents/ppo.yaml``: 64
  envs through ``artic_env.sb3.make_vec_env`` with ``VecMonitor`` and ``VecNormalize`` as ``artic train``
  builds them, n_steps 128, batch 1024, 5 epochs, MlpPolicy [128, 128], torch on one thread): the time in
  the vector env's ``step_wait`` (the SB3 adapter itself, and with its wrappers) over the wall time of
  ``PPO.learn`` for ``--ppo-iterations`` rollout + train cycles.

    python benchmarks/env_throughput.py [--env ArticBrakeBend-v0] [--num-envs 1024] [--seconds 3] [--threads 2]

``--threads T`` adds the opt-in multi-core path (``make_vec(..., threads=T)``) at the largest N.
"""
from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

import artic_env  # noqa: F401
from artic_env import dynamics as dyn

MODES = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED)


def action_table(space, n: int = 64, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (n,) + space.shape).astype(np.float32)


def vec_rate(env, seconds: float, disabled: bool = False) -> float:
    """Env-steps/s of a vector env stepping random actions (DISABLED: finished envs reset by mask)."""
    env.reset(seed=0)
    acts = action_table(env.action_space)
    n = env.num_envs

    def one(k):
        out = env.step(acts[k % len(acts)])
        if disabled:
            done = out[2] | out[3]
            if done.any():
                env.reset(options={"reset_mask": done})

    for k in range(5):  # warm up (first resets, caches)
        one(k)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        one(steps)
        steps += 1
    return n * steps / (time.perf_counter() - t0)


def kernel_rate(env_id: str, n: int, seconds: float, **kw) -> float:
    """The dynamics kernel alone: ``dynamics.step`` from the env's state after a reset, with its inputs."""
    venv = gym.make_vec(env_id, num_envs=n, **kw)
    venv.reset(seed=0)
    task = venv.unwrapped.task if hasattr(venv, "unwrapped") else venv.task
    inputs = task.apply_action(np.zeros((n, task.action_size)))
    state, p = task.state, task.params
    dyn.step(state, inputs, p, task.dt, task.substeps)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        dyn.step(state, inputs, p, task.dt, task.substeps)
        steps += 1
    return n * steps / (time.perf_counter() - t0)


def ppo_share(env_id: str, iterations: int) -> dict:
    """Seconds of ``PPO.learn`` for ``iterations`` rollout + train cycles with the shipped settings, and the
    seconds spent in the SB3 adapter's ``step_wait`` and in the wrapped env's ``step_wait``."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from artic_env.sb3 import make_vec_env
    torch.set_num_threads(1)
    raw = make_vec_env(env_id, 64, seed=0)
    venv = VecNormalize(VecMonitor(raw, info_keywords=("is_success",)), norm_obs=True, norm_reward=True, gamma=0.99)
    spent = {"adapter": 0.0, "wrapped": 0.0}

    def timed(obj, key):
        inner = obj.step_wait

        def step_wait():
            t = time.perf_counter()
            try:
                return inner()
            finally:
                spent[key] += time.perf_counter() - t
        obj.step_wait = step_wait

    timed(raw, "adapter")
    timed(venv, "wrapped")
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=1024, n_epochs=5, learning_rate=3e-4, gamma=0.99,
                gae_lambda=0.95, clip_range=0.2, ent_coef=0.0, policy_kwargs={"net_arch": [128, 128]}, seed=0,
                device="cpu", verbose=0)
    model.learn(64 * 128)  # warm up (first resets, torch)
    spent["adapter"] = spent["wrapped"] = 0.0
    t0 = time.perf_counter()
    model.learn(64 * 128 * iterations, reset_num_timesteps=False)
    total = time.perf_counter() - t0
    return {"total": total, **spent}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--env", default="ArticBrakeBend-v0")
    ap.add_argument("--num-envs", type=int, default=1024)
    ap.add_argument("--sync-envs", type=int, default=64, help="copies in the SyncVectorEnv")
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--ppo-iterations", type=int, default=3, help="PPO rollout + train cycles timed (0: skip)")
    ap.add_argument("--threads", type=int, default=0, help="also time make_vec(..., threads=T) at --num-envs")
    a = ap.parse_args()
    big, small = a.num_envs, 64
    rows = []
    kern = kernel_rate(a.env, big, a.seconds)
    rows.append((f"dynamics kernel alone, N = {big}", kern))
    kern_small = kernel_rate(a.env, small, a.seconds)
    rows.append((f"dynamics kernel alone, N = {small}", kern_small))
    native = {}
    for n in (small, big):
        for mode in MODES:
            env = gym.make_vec(a.env, num_envs=n, vector_kwargs={"autoreset_mode": mode})
            native[n, mode] = vec_rate(env, a.seconds, disabled=mode == AutoresetMode.DISABLED)
            rows.append((f"make_vec native, N = {n}, {mode.name}", native[n, mode]))
    if a.threads:
        env = gym.make_vec(a.env, num_envs=big, threads=a.threads)
        rows.append((f"make_vec native, N = {big}, NEXT_STEP, threads = {a.threads}",
                     vec_rate(env, a.seconds)))
        rows.append((f"dynamics kernel alone, N = {big}, threads = {a.threads}",
                     kernel_rate(a.env, big, a.seconds, threads=a.threads)))
    sync = vec_rate(gym.make_vec(a.env, num_envs=a.sync_envs, vectorization_mode="sync"), a.seconds)
    rows.append((f"vectorization_mode=\"sync\", {a.sync_envs} envs, NEXT_STEP", sync))
    load = os.getloadavg()[0]
    print(f"{a.env}, one thread, 0.05 s steps, random actions; load average {load:.1f} on {os.cpu_count()} cores")
    print("| env | env-steps/s | x kernel alone (same N) | x sync |")
    print("|---|---|---|---|")
    for name, r in rows:
        n = big if f"N = {big}" in name else small
        ref = kern if n == big else kern_small
        print(f"| {name} | {r:,.0f} | {r / ref:.2f} | {r / sync:.1f} |")
    if a.ppo_iterations:
        p = ppo_share(a.env, a.ppo_iterations)
        print(f"\nPPO (64 envs, n_steps 128, batch 1024, 5 epochs, torch 1 thread), {a.ppo_iterations} cycles in "
              f"{p['total']:.1f} s: the SB3 adapter's step_wait {100 * p['adapter'] / p['total']:.1f} % of the wall "
              f"time, with VecMonitor and VecNormalize {100 * p['wrapped'] / p['total']:.1f} %")


if __name__ == "__main__":
    main()
