"""Env-steps per second of RLlib PPO against the number of env runners (the ray extra), on a local Ray:

- ``sample``: the env runners' sampling alone (RLlib's ``EnvRunnerGroup.sample``: the native vector env of
  N environments per runner, the RLModule's inference and RLlib's episode bookkeeping), all runners at once;
- ``train``: whole PPO iterations (sampling, then the learner's update in the driver).

K = 0 samples in the driver process itself. Every runner steps ``--envs-per-runner`` environments, so the
batch grows with K (n_steps x max(K, 1) x N steps per iteration).

    python benchmarks/rllib_scaling.py [--env ArticBrakeBend-v0] [--runners 0 1 2] [--envs-per-runner 64]
                                       [--n-steps 64] [--iterations 3] [--markdown]
"""
from __future__ import annotations

import argparse
import os
import time


def measure(env_id: str, k: int, n: int, n_steps: int, iterations: int) -> dict:
    from artic_agents.rllib import init_ray, ppo_config
    from artic_agents.train import RUN_KEYS, load_hyperparameters
    hp = load_hyperparameters(env_id, "ppo")
    run = {key: hp.pop(key) for key in list(hp) if key in RUN_KEYS}
    hp["n_steps"] = n_steps
    cfg, _ = ppo_config(env_id, hp, run, k, n, seed=0)
    ray, _ = init_ray(None, k + 1)
    import torch
    torch.set_num_threads(1)
    algo = cfg.build_algo()
    try:
        group = algo.env_runner_group
        local = group.num_remote_env_runners() == 0

        def sample_once() -> int:
            if local:
                eps = group.local_env_runner.sample(num_timesteps=n_steps * n)
                return sum(len(e) for e in eps)
            out = group.foreach_env_runner(lambda r: sum(len(e) for e in r.sample(num_timesteps=n_steps * n)),
                                           local_env_runner=False)
            return int(sum(out))

        sample_once()  # warm-up: numba loads, the first reset
        steps, t0 = 0, time.perf_counter()
        for _ in range(iterations):
            steps += sample_once()
        sample_rate = steps / (time.perf_counter() - t0)
        algo.train()  # warm-up
        s0, t0 = None, time.perf_counter()
        for _ in range(iterations):
            r = algo.train()
            s0 = s0 if s0 is not None else r["num_env_steps_sampled_lifetime"] - r["env_runners"]["num_env_steps_sampled"]
        train_steps = r["num_env_steps_sampled_lifetime"] - s0
        train_rate = train_steps / (time.perf_counter() - t0)
    finally:
        algo.stop()
        ray.shutdown()
    return {"runners": k, "envs": max(k, 1) * n, "sample": sample_rate, "train": train_rate}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--env", default="ArticBrakeBend-v0")
    ap.add_argument("--runners", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--envs-per-runner", type=int, default=64)
    ap.add_argument("--n-steps", type=int, default=64)
    ap.add_argument("--iterations", type=int, default=3)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    print(f"{a.env}, PPO (RLlib), {a.envs_per_runner} envs per runner, {a.n_steps} steps per env per iteration, "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start")
    if a.markdown:
        print("| env runners | envs | sampling env-steps/s | x | PPO iteration env-steps/s | x |")
        print("|---|---|---|---|---|---|")
    base = None
    for k in a.runners:
        r = measure(a.env, k, a.envs_per_runner, a.n_steps, a.iterations)
        base = base or r
        cells = [r["runners"], r["envs"], f"{r['sample']:,.0f}", f"{r['sample'] / base['sample']:.2f}",
                 f"{r['train']:,.0f}", f"{r['train'] / base['train']:.2f}"]
        print(("| " + " | ".join(map(str, cells)) + " |") if a.markdown else "  ".join(map(str, cells)), flush=True)
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
