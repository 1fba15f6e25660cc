"""Env-steps per second of the two dynamics models side by side, measured in one run.

    python benchmarks/model_throughput.py [--seconds 2] [--sizes 1,64,1024] [--vehicles car-trailer,tractor-semitrailer]

Same workload as ``step_throughput.py`` (a steady turn at 20 m/s with light braking; 0.05 s control step,
default substeps, one thread), for ``model="yaw-roll"`` and ``model="spatial"``; the last column is the
spatial model's cost relative to the yaw-roll model's. The two are timed alternately, cell by cell, so a
change in the machine's speed during the run affects both.
"""
from __future__ import annotations

import argparse

import step_throughput  # same folder
from artic_env.dynamics import DEFAULT_DT, DEFAULT_SUBSTEPS


def throughput(vehicle: str, n: int, model: str, seconds: float) -> float:
    return step_throughput.throughput(vehicle, n, seconds, model=model,
                                      brake_Nm=100.0 if vehicle == "car-trailer" else 500.0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0, help="timing per cell")
    ap.add_argument("--sizes", default="1,64,1024")
    ap.add_argument("--vehicles", default="car-trailer,tractor-semitrailer,a-triple")
    a = ap.parse_args()
    print(f"dt = {DEFAULT_DT} s, {DEFAULT_SUBSTEPS} substeps, one thread; env-steps/s")
    print("| vehicle | N | yaw-roll | spatial | spatial / yaw-roll |")
    print("|---|---|---|---|---|")
    for v in a.vehicles.split(","):
        for n in (int(x) for x in a.sizes.split(",")):
            yr = throughput(v, n, "yaw-roll", a.seconds)
            sp = throughput(v, n, "spatial", a.seconds)
            print(f"| {v} | {n} | {yr:,.0f} | {sp:,.0f} | {sp / yr:.2f} |", flush=True)


if __name__ == "__main__":
    main()
