"""Env-steps per second of an environment, every figure measured in one run (random actions, a fixed table
of them drawn before timing):

- the compiled dynamics kernel alone (``dynamics.step`` at N envs on the states and inputs the env steps with
  random actions: the reference every other figure is compared with);
- the native vector env ``gymnasium.make_vec(ENV_ID, num_envs=N)`` at N = 64 and N = 1024 (``--num-envs``)
  in each of Gymnasium's autoreset modes (NEXT_STEP, SAME_STEP, DISABLED with ``reset(options=
  {"reset_mask": done})``);
- ``vectorization_mode="sync"`` (a ``SyncVectorEnv`` of 64 single environments, a Python loop over copies);
- the environment's share of a PPO update cycle with the shipped settings (``configs/agents/ppo.yaml``: 64
  envs through ``artic_env.sb3.make_vec_env`` with ``VecMonitor`` and ``VecNormalize`` as ``artic train``
  builds them, n_steps 128, batch 1024, 5 epochs, MlpPolicy [128, 128], torch on one thread): the time in
  the vector env's ``step_wait`` (the SB3 adapter itself, and with its wrappers) over the time of
  ``PPO.learn`` for ``--ppo-iterations`` rollout + train cycles (and the share the kernel alone would take of
  those env-steps at N = 64: the floor under any environment layer), with every environment's info dict built each
  step (``infos="all"``, SB3's default convention) and with only finished environments' (``infos="done"``, what
  ``artic train`` uses).

    python benchmarks/env_throughput.py [--env ArticBrakeBend-v0] [--num-envs 1024] [--seconds 3] [--threads 2]

``--threads T`` adds the opt-in multi-core path (``make_vec(..., threads=T)``) at the largest N. Rates are per
second of this process's CPU time (``--seconds`` of it per figure; on a shared machine the wall clock mostly
measures the other processes) and per second of wall time.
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


def vec_rate(env, seconds: float, disabled: bool = False) -> tuple[float, float]:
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
    return _timed(one, n, seconds)


def _timed(fn, n: int, seconds: float) -> tuple[float, float]:
    """(env-steps per second of wall time, per second of this process's CPU time) of calling ``fn(k)`` for
    ``seconds`` of CPU time, ``n`` env-steps a call."""
    steps, t0, c0 = 0, time.perf_counter(), time.process_time()
    while time.process_time() - c0 < seconds:
        fn(steps)
        steps += 1
    return n * steps / (time.perf_counter() - t0), n * steps / (time.process_time() - c0)


def kernel_rate(env_id: str, n: int, seconds: float, **kw) -> tuple[float, float]:
    """The dynamics kernel alone (``dynamics.step``) on the states and inputs the native vector env steps with
    random actions (40 steps recorded after 20: cruising, braking, sliding, as in the env rows)."""
    venv = gym.make_vec(env_id, num_envs=n, **kw)
    venv.reset(seed=0)
    task = venv.unwrapped.task if hasattr(venv, "unwrapped") else venv.task
    acts = action_table(venv.action_space)
    real, calls = dyn.step, []

    def spy(state, inputs, params, *args, **kwargs):
        calls.append((state, inputs.copy(), args, kwargs))
        return real(state, inputs, params, *args, **kwargs)
    dyn.step = spy
    try:
        for k in range(60):
            venv.step(acts[k % len(acts)])
    finally:
        dyn.step = real
    calls = calls[20:]
    return _timed(lambda k: real(calls[k % len(calls)][0], calls[k % len(calls)][1], task.params,
                                 *calls[k % len(calls)][2], **calls[k % len(calls)][3]), n, seconds)


def ppo_share(env_id: str, iterations: int, infos: str = "all") -> dict:
    """Seconds of ``PPO.learn`` for ``iterations`` rollout + train cycles with the shipped settings, and the
    seconds spent in the SB3 adapter's ``step_wait`` and in the wrapped env's ``step_wait``."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from artic_env.sb3 import make_vec_env
    torch.set_num_threads(1)
    raw = make_vec_env(env_id, 64, seed=0, **({"infos": infos} if infos != "all" else {}))
    venv = VecNormalize(VecMonitor(raw, info_keywords=("is_success",)), norm_obs=True, norm_reward=True, gamma=0.99)
    spent = {"adapter": 0.0, "wrapped": 0.0, "adapter_cpu": 0.0, "wrapped_cpu": 0.0}

    def timed(obj, key):
        inner = obj.step_wait

        def step_wait():
            t, c = time.perf_counter(), time.process_time()
            try:
                return inner()
            finally:
                spent[key] += time.perf_counter() - t
                spent[key + "_cpu"] += time.process_time() - c
        obj.step_wait = step_wait

    timed(raw, "adapter")
    timed(venv, "wrapped")
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=1024, n_epochs=5, learning_rate=3e-4, gamma=0.99,
                gae_lambda=0.95, clip_range=0.2, ent_coef=0.0, policy_kwargs={"net_arch": [128, 128]}, seed=0,
                device="cpu", verbose=0)
    model.learn(64 * 128)  # warm up (first resets, torch)
    for k in spent:
        spent[k] = 0.0
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(64 * 128 * iterations, reset_num_timesteps=False)
    return {"total": time.perf_counter() - t0, "total_cpu": time.process_time() - c0, **spent}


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
    for n in (small, big):
        for mode in MODES:
            env = gym.make_vec(a.env, num_envs=n, vector_kwargs={"autoreset_mode": mode})
            rows.append((f"make_vec native, N = {n}, {mode.name}",
                         vec_rate(env, a.seconds, disabled=mode == AutoresetMode.DISABLED)))
    if a.threads:
        env = gym.make_vec(a.env, num_envs=big, threads=a.threads)
        rows.append((f"make_vec native, N = {big}, NEXT_STEP, threads = {a.threads}", vec_rate(env, a.seconds)))
        rows.append((f"dynamics kernel alone, N = {big}, threads = {a.threads}",
                     kernel_rate(a.env, big, a.seconds, threads=a.threads)))
    sync = vec_rate(gym.make_vec(a.env, num_envs=a.sync_envs, vectorization_mode="sync"), a.seconds)
    rows.append((f"vectorization_mode=\"sync\", {a.sync_envs} envs, NEXT_STEP", sync))
    load = os.getloadavg()
    print(f"{a.env}, 0.05 s steps, random actions; load average {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} on "
          f"{os.cpu_count()} cores. env-steps per second of CPU time (this process's; the measure that holds on a "
          f"shared machine) and of wall time; ratios of the CPU-time rates")
    print("| env | env-steps/s (CPU time) | env-steps/s (wall) | x kernel alone (same N) | x sync |")
    print("|---|---|---|---|---|")
    for name, (wall, cpu) in rows:
        ref = kern if f"N = {big}" in name else kern_small
        print(f"| {name} | {cpu:,.0f} | {wall:,.0f} | {cpu / ref[1]:.2f} | {cpu / sync[1]:.1f} |")
    if a.ppo_iterations:
        import inspect

        from artic_env.sb3 import make_vec_env
        modes = ["all"] + (["done"] if "infos" in inspect.signature(make_vec_env).parameters else [])
        print(f"\nPPO (64 envs, n_steps 128, batch 1024, 5 epochs, torch 1 thread), {a.ppo_iterations} rollout + train "
              f"cycles; the environment's share of the time:")
        for infos in modes:
            p = ppo_share(a.env, a.ppo_iterations, infos)
            print(f"- make_vec_env(infos={infos!r}): {p['total_cpu']:.1f} s CPU ({p['total']:.1f} s wall); the SB3 "
                  f"adapter's step_wait {100 * p['adapter_cpu'] / p['total_cpu']:.1f} % of the CPU time "
                  f"({100 * p['adapter'] / p['total']:.1f} % of the wall time), with VecMonitor and VecNormalize "
                  f"{100 * p['wrapped_cpu'] / p['total_cpu']:.1f} % ({100 * p['wrapped'] / p['total']:.1f} %)")
        # the floor under any environment layer: the kernel alone stepping the same env-steps at N = 64
        floor = 64 * 128 * a.ppo_iterations / kern_small[1]
        print(f"- the dynamics kernel alone would take {floor:.2f} s CPU of those env-steps (N = {small}): "
              f"{100 * floor / p['total_cpu']:.1f} % of PPO's CPU time, the floor of the environment's share")


if __name__ == "__main__":
    main()
