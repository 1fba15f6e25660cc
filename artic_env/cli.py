"""Command line ``artic``:

- ``artic list``: scenarios, vehicles, environments and controllers;
- ``artic simulate SCENARIO [--vehicle V] [--set K=V]... [--csv P] [--summary P] [--plot P]``;
- ``artic train ENV_ID [--algo ppo|sac] ...`` and ``artic evaluate ENV_ID --controller C ... [--set K=V]``.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return o


def cmd_list(args) -> int:
    from .scenarios import list_scenarios, load_scenario
    from .vehicles import list_vehicles, load_vehicle
    print("scenarios:")
    for n in list_scenarios():
        sc = load_scenario(n)
        print(f"  {n:22s} {sc.description.splitlines()[0][:90] if sc.description else ''}")
    print("vehicles:")
    for n in list_vehicles():
        v = load_vehicle(n)
        print(f"  {n:22s} {v.n_units} units, {v.n_axles} axles, {v.total_mass_kg / 1000:.1f} t")
    from .envs.base import load_env_config
    from .envs import ENV_IDS
    print("environments:")
    for e in ENV_IDS:
        print(f"  {e:22s} {load_env_config(e).get('description', '')}")
    from .control.stability import CONTROLLERS
    print("controllers: " + ", ".join(CONTROLLERS) + " (or a model .zip)")
    return 0


def cmd_simulate(args) -> int:
    from .scenarios import ScenarioError, load_scenario, parse_set, run, write_csv
    from .vehicles import VehicleConfigError
    try:
        over = parse_set(args.set or [])
        if args.vehicle:
            over["vehicle"] = args.vehicle
        sc = load_scenario(args.scenario, over)
    except (ScenarioError, VehicleConfigError) as e:
        print(f"artic: error: {e}", file=sys.stderr)
        return 2
    res = run(sc, progress=not args.quiet)
    if args.csv:
        write_csv(res.columns, args.csv)
    if args.summary:
        with open(args.summary, "w") as f:
            json.dump(_jsonable(res.summary), f, indent=2)
    if args.plot:
        from .plot import plot_run
        plot_run(res.columns, args.plot, title=f"{sc.name} ({sc.vehicle.name})", summary=res.summary)
    s = res.summary
    art = ", ".join(f"{a:.1f}" for a in s["max_abs_articulation_deg"])
    off = ", ".join(f"{o:.2f}" for o in s["max_offtracking_m"])
    print(f"{sc.name} with {sc.vehicle.name}: {s['duration_s']:.2f} s simulated; max |articulation| [{art}] deg; "
          f"max off-tracking [{off}] m; jack-knife {s['jackknife']}; rollover {s['rollover']}; "
          f"final speed {s['final_speed_kmh']:.1f} km/h"
          + (f"; stopped in {s['stop_distance_m']:.1f} m" if s["stop_distance_m"] is not None else ""))
    if res.error is not None:
        print(f"artic: error: {res.error} (the {len(res.columns['t'])} rows before it were written)", file=sys.stderr)
        return 1
    return 0


def cmd_train(args) -> int:
    try:
        from agents.train import train
    except ImportError as e:  # pragma: no cover - the train extra is missing
        print(f"artic: error: training needs the train extra (pip install -e '.[train]'): {e}", file=sys.stderr)
        return 2
    train(args.env_id, args.algo, config=args.config, timesteps=args.timesteps, seed=args.seed, out=args.out,
          resume=args.resume, max_minutes=args.max_minutes, progress=not args.quiet,
          command="artic " + " ".join(sys.argv[1:]))
    return 0


def cmd_evaluate(args) -> int:
    from agents.evaluate import run
    from .scenarios import ScenarioError, parse_set
    try:
        env_kwargs = parse_set(args.set or [])
        run(args.env_id, args.controller, args.episodes, args.seed, args.json, args.plot, env_kwargs=env_kwargs)
    except (ValueError, TypeError, FileNotFoundError, ScenarioError) as e:
        print(f"artic: error: {e}", file=sys.stderr)
        return 2
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="artic", description="Articulated-vehicle dynamics and RL environments")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("list", help="list the built-in scenarios, vehicles, environments and controllers")
    p.set_defaults(func=cmd_list)
    p = sub.add_parser("simulate", help="run a scenario and write CSV, summary JSON and plot")
    p.add_argument("scenario", help="scenario name (configs/scenarios/) or YAML path")
    p.add_argument("--vehicle", help="vehicle name (configs/vehicles/) or YAML path")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario parameter; vehicle.<dotted.key> reaches into the vehicle")
    p.add_argument("--csv", help="write one row per sample here")
    p.add_argument("--summary", help="write the summary JSON here")
    p.add_argument("--plot", help="write a PNG of paths, articulation, tyre forces and roll here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("train", help="train PPO or SAC (stable-baselines3) on an environment")
    p.add_argument("env_id")
    p.add_argument("--algo", choices=("ppo", "sac"), default="ppo")
    p.add_argument("--config", help="hyperparameter YAML (default configs/agents/ALGO.yaml)")
    p.add_argument("--timesteps", type=int, help="training steps (default from the config; with --resume, additional)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", help="run folder (default runs/ENV_ALGO_sSEED_TIME in the repository)")
    p.add_argument("--resume", help="start from the model.zip and vecnormalize.pkl in this run folder (the new run goes to --out; "
                        "--timesteps then counts additional steps)")
    p.add_argument("--max-minutes", type=float, help="stop after this much wall time")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_train)
    p = sub.add_parser("evaluate", help="evaluate controllers on a fixed set of episodes")
    p.add_argument("env_id")
    p.add_argument("--controller", action="append", required=True,
                   help="driver, ebs, esc, unsteered, path-following, or a model .zip (repeatable)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="write the metrics here")
    p.add_argument("--plot", help="write trajectories and time histories of a few episodes here")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="environment keyword, e.g. model=spatial or vehicle=b-double (repeatable)")
    p.set_defaults(func=cmd_evaluate)
    args = ap.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
