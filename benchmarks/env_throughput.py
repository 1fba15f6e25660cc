"""Env-steps per second of the Gymnasium environments, measured in one run:

- the native vector env, ``gymnasium.make_vec(ENV_ID, num_envs=N)`` (one call of the batched core);
- ``gymnasium.vector.SyncVectorEnv`` over single environments (a Python loop over env copies);
- a single environment from ``gymnasium.make``.

    python benchmarks/env_throughput.py [--env ArticBrakeBend-v0] [--num-envs 1024] [--seconds 3]
"""
from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import artic_env  # noqa: F401


def rate(env, n_envs: int, seconds: float) -> float:
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, dtype=np.float32)
    env.step(a)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        out = env.step(a)
        steps += 1
        if n_envs == 1 and (out[2] or out[3]):
            env.reset()
    return n_envs * steps / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--env", default="ArticBrakeBend-v0")
    ap.add_argument("--num-envs", type=int, default=1024)
    ap.add_argument("--sync-envs", type=int, default=64, help="copies in the SyncVectorEnv")
    ap.add_argument("--seconds", type=float, default=3.0)
    a = ap.parse_args()
    single = rate(gym.make(a.env), 1, a.seconds)
    sync = rate(gym.vector.SyncVectorEnv([lambda: gym.make(a.env) for _ in range(a.sync_envs)]), a.sync_envs,
                a.seconds)
    native = rate(gym.make_vec(a.env, num_envs=a.num_envs), a.num_envs, a.seconds)
    print(f"{a.env}, one thread, 0.05 s steps")
    print(f"| env | env-steps/s | x single |")
    print(f"|---|---|---|")
    print(f"| single env (gymnasium.make) | {single:,.0f} | 1.0 |")
    print(f"| SyncVectorEnv, {a.sync_envs} envs | {sync:,.0f} | {sync / single:.1f} |")
    print(f"| make_vec native, {a.num_envs} envs | {native:,.0f} | {native / single:.1f} |")


if __name__ == "__main__":
    main()
