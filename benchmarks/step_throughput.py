"""Env-steps per second of the batched core (0.05 s control step, default substeps), measured in one run.

    python benchmarks/step_throughput.py [--seconds 2] [--markdown]

For each vehicle and batch size N it times repeated ``step`` calls (a steady turn at 20 m/s with
light braking, so tyres, loads and couplings all work) and prints env-steps/s and the ratio to N = 1.
The kernel is compiled and warmed up before timing; the numba kernel runs on one thread.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from artic_env.dynamics import DEFAULT_DT, DEFAULT_SUBSTEPS, Inputs, build_params, initial_state, step
from artic_env.vehicles import load_vehicle


def throughput(vehicle: str, n: int, seconds: float, model: str = "yaw-roll", brake_Nm: float = 500.0) -> float:
    p = build_params(load_vehicle(vehicle), n, model=model)
    s = initial_state(p, speed=20.0)
    i = Inputs.zeros(p)
    i.steer[:, 0] = np.radians(1.0)
    i.brake[:] = brake_Nm
    s = step(s, i, p)  # compile / warm up
    reps, elapsed = 0, 0.0
    t0 = time.perf_counter()
    while elapsed < seconds:
        s = step(s, i, p, DEFAULT_DT, DEFAULT_SUBSTEPS)
        reps += 1
        elapsed = time.perf_counter() - t0
    return n * reps / elapsed


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0, help="timing per cell")
    ap.add_argument("--sizes", default="1,64,1024,4096")
    ap.add_argument("--vehicles", default="tractor-semitrailer,a-triple")
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    sizes = [int(x) for x in a.sizes.split(",")]
    print(f"dt = {DEFAULT_DT} s, {DEFAULT_SUBSTEPS} substeps, one thread")
    if a.markdown:
        print("| vehicle | " + " | ".join(f"N = {n}" for n in sizes) + " |")
        print("|---|" + "---|" * len(sizes))
    for v in a.vehicles.split(","):
        rates = [throughput(v, n, a.seconds) for n in sizes]
        if a.markdown:
            print(f"| {v} | " + " | ".join(f"{r:,.0f} ({r / rates[0]:.0f}x)" for r in rates) + " |")
        else:
            for n, r in zip(sizes, rates):
                print(f"{v:22s} N = {n:5d}: {r:12,.0f} env-steps/s  ({r / rates[0]:6.1f} x N = 1)")


if __name__ == "__main__":
    main()
