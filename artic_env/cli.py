"""Command line ``artic``:

- ``artic list``: scenarios, vehicles, environments, controllers and shipped models;
- ``artic simulate SCENARIO [--vehicle V] [--set K=V]... [--csv P] [--summary P] [--plot P]``;
- ``artic describe VEHICLE [--json P] [--unladen] [--plot P]``: masses, static axle loads, wheelbases,
  couplings, rollover threshold estimates, a top-down drawing;
- ``artic pbs VEHICLE [--load laden|unladen|both] [--trailer-steering unsteered|path-following|MODEL] [--json P]
  [--csv-dir D] [--report P.html] [--set K=V]``: the Performance-Based Standards report card (artic_env/pbs.py);
- ``artic train ENV_ID [--algo ppo|sac] [--seed S | --seeds S ...] [--backend sb3|rllib] ...`` (``agents/train.py``,
  ``agents/rllib.py``) and ``artic evaluate ENV_ID --controller C [--label L] ... [--json P] [--csv P] [--plot P]
  [--compare P] [--set K=V]`` (``agents/evaluate.py``);
- ``artic tune ENV_ID --algo ppo|sac --trials N [--trial-minutes M] [--space YAML] [--out DIR] ...``: an Optuna
  search of stable-baselines3 hyperparameters (``agents/search.py``); ``artic tune ENV_ID --backend rllib
  --samples S ...`` (or ``--samples`` without ``--backend``): a Ray Tune sweep of RLlib PPO (the ray extra).

Bad input gives one line ``artic: error: ...`` naming the argument, and a non-zero exit status (2 for
input, 1 for a run that failed); output paths are checked before a run starts. ``--debug`` (before or
after the command) shows the Python traceback instead.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import textwrap
from pathlib import Path

import numpy as np


class CliError(Exception):
    """Bad command-line input: printed as one line, exit status 2."""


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


def _use_agg() -> None:
    """The CLI draws to files: the non-interactive backend (never chosen on import of the library)."""
    import matplotlib
    matplotlib.use("Agg")


def image_formats() -> list[str]:
    from matplotlib.backend_bases import FigureCanvasBase
    return sorted(FigureCanvasBase.get_supported_filetypes())


def check_output(path: str | None, option: str, formats: list[str] | None = None) -> Path | None:
    """Refuse an output path that cannot be written, before any work is done: a folder, a parent that is
    a file, a folder that cannot be created or written, an image format matplotlib does not know. Creates
    missing parent folders (the write would create them anyway)."""
    if path is None:
        return None
    p = Path(path)
    if str(path) == "" or p.is_dir():
        raise CliError(f"{option} {path}: is a folder; give a file name")
    if formats is not None:
        ext = p.suffix.lower().lstrip(".")
        if ext not in formats:
            raise CliError(f"{option} {path}: unknown image format {p.suffix or '(no extension)'!r}; use one of "
                           f"{', '.join('.' + f for f in formats)}")
    parent = p.parent
    anc = parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if anc.exists() and not anc.is_dir():
        raise CliError(f"{option} {path}: {anc} is a file, not a folder")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise CliError(f"{option} {path}: cannot create the folder {parent}: {e.strerror or e}") from None
    existed = p.exists()
    try:
        with open(p, "a"):
            pass
    except OSError as e:
        raise CliError(f"{option} {path}: cannot write there: {e.strerror or e}") from None
    if not existed:
        p.unlink()
    return p


def _check_env_id(env_id: str) -> None:
    from .envs import ENV_IDS
    if env_id not in ENV_IDS:
        raise CliError(f"unknown environment {env_id!r}; built in: {', '.join(ENV_IDS)}")


def _wrap(text: str, indent: int, width: int = 100) -> str:
    """A description wrapped at word boundaries, continuation lines indented under its first line."""
    text = " ".join((text or "").split())
    pad = " " * indent
    return "\n".join(textwrap.wrap(text, width=width, initial_indent=pad, subsequent_indent=pad))[indent:]


def cmd_list(args) -> int:
    from .scenarios import list_scenarios, load_scenario
    from .vehicles import list_vehicles, load_vehicle
    w = 24
    print("scenarios:")
    for n in list_scenarios():
        sc = load_scenario(n)
        print(f"  {n:{w - 2}s}{_wrap(sc.description, w)}")
    print("vehicles:")
    for n in list_vehicles():
        v = load_vehicle(n)
        print(f"  {n:{w - 2}s}{v.n_units} units, {v.n_axles} axles, {v.total_mass_kg / 1000:.1f} t")
    from .envs import ENV_IDS
    from .envs.base import load_env_config
    print("environments:")
    for e in ENV_IDS:
        print(f"  {e:{w - 2}s}{_wrap(load_env_config(e).get('description', ''), w)}")
    from .control.stability import CONTROLLERS
    print("controllers: " + ", ".join(CONTROLLERS) + ", a shipped model id below, or a model .zip path")
    try:
        from artic_agents.evaluate import shipped_models
        print("shipped models:\n" + "\n".join(f"  {m}" for m in shipped_models()))
    except ImportError:  # pragma: no cover - artic_agents not importable
        pass
    return 0


def cmd_simulate(args) -> int:
    from .scenarios import load_scenario, parse_set, run, write_csv
    over = parse_set(args.set or [])
    if args.vehicle:
        over["vehicle"] = args.vehicle
    sc = load_scenario(args.scenario, over)
    check_output(args.csv, "--csv")
    check_output(args.summary, "--summary")
    if args.plot:
        check_output(args.plot, "--plot", image_formats())
    res = run(sc, progress=not args.quiet)
    if args.csv:
        write_csv(res.columns, args.csv)
    if args.summary:
        with open(args.summary, "w") as f:
            json.dump(_jsonable(res.summary), f, indent=2)
    if args.plot:
        _use_agg()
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


def cmd_describe(args) -> int:
    from .describe import describe_vehicle, format_description, plot_vehicle
    from .vehicles import load_vehicle
    check_output(args.json, "--json")
    if args.plot:
        check_output(args.plot, "--plot", image_formats())
    v = load_vehicle(args.vehicle)
    if args.unladen:
        empty = [u.name for u in v.units if u.unladen is not None]
        if not empty:
            raise CliError(f"--unladen: {v.name} has no unladen data (units[i].unladen) for any unit")
        v = v.with_load(0.0)
        lacking = [u.name for u in v.units if u.unladen is None]
    d = describe_vehicle(v)
    if args.unladen:
        d["unladen"] = True
        d["units_without_unladen_data"] = lacking
    print(format_description(d, unladen=args.unladen))
    if args.unladen and lacking:
        print(f"note: {', '.join(lacking)} without unladen data: described as laden")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(_jsonable(d), f, indent=2)
    if args.plot:
        _use_agg()
        plot_vehicle(v, d, args.plot)
    return 0


def cmd_pbs(args) -> int:
    from . import pbs
    from .scenarios import parse_set
    from .vehicles import load_vehicle
    over = parse_set(args.set or [])
    check_output(args.json, "--json")
    if args.report:
        if Path(args.report).suffix.lower() not in (".html", ".htm"):
            raise CliError(f"--report {args.report}: the report is an HTML page; give a .html file name")
        check_output(args.report, "--report")
    if args.csv_dir:
        d = Path(args.csv_dir)
        if d.exists() and not d.is_dir():
            raise CliError(f"--csv-dir {args.csv_dir}: is a file; give a folder")
        check_output(str(d / "low-speed-turn.csv"), "--csv-dir")
    cfg = pbs.apply_set(pbs.load_scheme(args.scheme), over)  # bad --set keys fail before the run
    pbs.make_steering(args.trailer_steering)
    v = load_vehicle(args.vehicle)
    result, runs = pbs.assess(v, args.load, args.trailer_steering, args.scheme, over, progress=not args.quiet,
                              keep_runs=True)
    print(pbs.format_card(result))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(_jsonable(result), f, indent=2)
    if args.csv_dir:
        from .scenarios import write_csv
        for run in runs:
            for k, load in enumerate(run.loads):
                suffix = "" if k == 0 else f"-{load}"
                write_csv(run.columns[load], Path(args.csv_dir) / f"{run.name}{suffix}.csv")
    if args.report:
        _use_agg()
        pbs.write_report(result, runs, args.report, cfg)
    failed = [r.name for r in runs if r.extra.get("error")]
    if failed:
        print(f"artic: error: the {', '.join(failed)} run(s) stopped on a non-finite state; their measures use the "
              "rows before it", file=sys.stderr)
        return 1
    return 0


def _require_ray_extra() -> None:
    """CliError naming the extra when Ray (with RLlib and Tune) is not installed; imports nothing else."""
    import importlib.util
    if importlib.util.find_spec("ray") is None:
        raise CliError("the rllib backend needs the ray extra (pip install 'artic-env[ray]'): no module named 'ray'")


def _check_ray_options(args) -> None:
    if args.num_env_runners is not None and args.num_env_runners < 0:
        raise CliError(f"--num-env-runners: must be >= 0, got {args.num_env_runners}")
    if args.envs_per_runner is not None and args.envs_per_runner < 1:
        raise CliError(f"--envs-per-runner: must be >= 1, got {args.envs_per_runner}")
    if args.address is not None and not (args.address == "auto" or args.address.startswith("ray://")
                                         or ":" in args.address):
        raise CliError(f"--address {args.address}: give ray://HOST:PORT (Ray Client), HOST:PORT of the head "
                       "node or auto (a node of a running cluster)")


def cmd_train_rllib(args) -> int:
    if args.algo != "ppo":
        raise CliError(f"--backend rllib: trains ppo only, got --algo {args.algo}")
    if args.resume:
        raise CliError("--resume: not available with --backend rllib")
    _require_ray_extra()
    from artic_agents.rllib import train
    train(args.env_id, args.algo, config=args.config, timesteps=args.timesteps, seed=args.seed, out=args.out,
          num_env_runners=2 if args.num_env_runners is None else args.num_env_runners,
          envs_per_runner=args.envs_per_runner, address=args.address, max_minutes=args.max_minutes,
          progress=not args.quiet, command="artic " + " ".join(sys.argv[1:]), env_kwargs=args.env_kwargs)
    return 0


def cmd_train(args) -> int:
    _check_env_id(args.env_id)
    if args.backend == "sb3":
        given = [o for o, v in (("--num-env-runners", args.num_env_runners), ("--envs-per-runner", args.envs_per_runner),
                                ("--address", args.address)) if v is not None]
        if given:
            raise CliError(f"{given[0]}: only with --backend rllib")
    else:
        _check_ray_options(args)
        _check_train_common(args)
        return cmd_train_rllib(args)
    try:
        from artic_agents.train import train
        import stable_baselines3  # noqa: F401
    except ImportError as e:  # the train extra is missing
        raise CliError(f"training needs the train extra (pip install 'artic-env[train]'): {e}") from None
    _check_train_common(args)
    if args.resume:
        for f in ("model.zip", "vecnormalize.pkl"):
            if not (Path(args.resume) / f).is_file():
                raise CliError(f"--resume {args.resume}: no {f} there (a run folder of artic train)")
    _use_agg()
    command = "artic " + " ".join(sys.argv[1:])
    if args.seeds is not None:
        from artic_agents.train import train_seeds
        train_seeds(args.env_id, args.algo, args.seeds, config=args.config, timesteps=args.timesteps, out=args.out,
                    max_minutes=args.max_minutes, progress=not args.quiet, command=command,
                    final_eval_episodes=args.final_eval_episodes, env_kwargs=args.env_kwargs)
        return 0
    train(args.env_id, args.algo, config=args.config, timesteps=args.timesteps, seed=args.seed, out=args.out,
          resume=args.resume, max_minutes=args.max_minutes, progress=not args.quiet, command=command,
          final_eval_episodes=args.final_eval_episodes, env_kwargs=args.env_kwargs)
    return 0


def _check_train_common(args) -> None:
    """The checks of artic train (and tune) that hold for both backends, before any work is done."""
    from artic_agents.train import load_hyperparameters
    if args.timesteps is not None and args.timesteps < 1:
        raise CliError(f"--timesteps: must be >= 1, got {args.timesteps}")
    if getattr(args, "max_minutes", None) is not None and not args.max_minutes > 0:
        raise CliError(f"--max-minutes: must be > 0, got {args.max_minutes}")
    seeds, final_eval = getattr(args, "seeds", None), getattr(args, "final_eval_episodes", None)
    if seeds is not None:
        if getattr(args, "backend", "sb3") != "sb3":
            raise CliError("--seeds: with the sb3 backend only (--backend rllib trains one seed per run)")
        if args.seed is not None:
            raise CliError("--seed and --seeds: give one of them (--seeds trains one run per seed)")
        if getattr(args, "resume", None):
            raise CliError("--seeds and --resume: resume one run at a time (--seed)")
        bad = [s for s in seeds if s < 0]
        if bad:
            raise CliError(f"--seeds: must be >= 0, got {bad[0]}")
        dup = sorted({s for s in seeds if seeds.count(s) > 1})
        if dup:
            raise CliError(f"--seeds: seed {dup[0]} given more than once")
        if final_eval is not None and final_eval < 1:
            raise CliError("--final-eval-episodes: --seeds aggregates the final evaluations; must be >= 1, got "
                           f"{final_eval}")
    if args.seed is not None and args.seed < 0:
        raise CliError(f"--seed: must be >= 0, got {args.seed}")
    if seeds is None and args.seed is None:
        args.seed = 0
    if final_eval is not None and not 0 <= final_eval <= MAX_EVAL_EPISODES:
        raise CliError(f"--final-eval-episodes: must be within 0..{MAX_EVAL_EPISODES}, got {final_eval}")
    if args.config is not None and not Path(args.config).is_file():
        raise CliError(f"--config {args.config}: no such file")
    try:
        hp = load_hyperparameters(args.env_id, args.algo, args.config)
    except (ValueError, TypeError, AttributeError, OSError) as e:
        raise CliError(f"--config {args.config or '(default)'}: {e}") from None
    from .scenarios import parse_set
    args.env_kwargs = parse_set(getattr(args, "set", None) or []) or None
    if args.env_kwargs:  # checked against the env's domains now, not after the model is built
        import gymnasium as gym
        try:
            gym.make(args.env_id, **{**(hp.get("env_kwargs") or {}), **args.env_kwargs}).close()
        except (ValueError, TypeError) as e:
            raise CliError(f"--set: {e}") from None
    if args.out and Path(args.out).exists() and not Path(args.out).is_dir():
        raise CliError(f"--out {args.out}: is a file; give a folder")
    if args.out:
        check_output(str(Path(args.out) / ("seeds_summary.json" if seeds else "command.txt")), "--out")
    _use_agg()


def cmd_tune(args) -> int:
    """``artic tune``: an Optuna search over stable-baselines3 runs (``--backend sb3``, ``agents/search.py``) or a
    Ray Tune sweep of RLlib PPO (``--backend rllib``, ``agents/rllib.py``). Without ``--backend``: rllib when
    ``--samples`` is given (the command before the sb3 search existed), else sb3."""
    _check_env_id(args.env_id)
    backend = args.backend or ("rllib" if args.samples is not None else "sb3")
    if backend == "rllib":
        return cmd_tune_rllib(args)
    if args.samples is not None:
        raise CliError("--samples: the rllib backend's trial count; with --backend sb3 give --trials")
    given = [o for o, v in (("--num-env-runners", args.num_env_runners), ("--envs-per-runner", args.envs_per_runner),
                            ("--address", args.address), ("--max-concurrent", args.max_concurrent)) if v is not None]
    if given:
        raise CliError(f"{given[0]}: only with --backend rllib")
    if args.trials is None:
        raise CliError("--trials: required (how many trials to run; with --out of an earlier search: how many more)")
    if args.trials < 1:
        raise CliError(f"--trials: must be >= 1, got {args.trials}")
    if args.trial_minutes is not None and not args.trial_minutes > 0:
        raise CliError(f"--trial-minutes: must be > 0, got {args.trial_minutes}")
    try:
        from artic_agents.search import DEFAULT_TRIAL_MINUTES, load_space, search
        import optuna  # noqa: F401
        import stable_baselines3  # noqa: F401
    except ImportError as e:  # the train extra is missing
        raise CliError(f"artic tune needs the train extra (pip install 'artic-env[train]'): {e}") from None
    _check_train_common(args)
    if args.space is not None and not Path(args.space).is_file():
        raise CliError(f"--space {args.space}: no such file")
    try:
        load_space(args.env_id, args.algo, args.space)
    except (ValueError, TypeError, AttributeError, OSError) as e:
        raise CliError(f"--space: {e}") from None
    if args.out and (Path(args.out) / "study.db").exists():
        print(f"artic tune: continuing the search in {args.out}", file=sys.stderr)
    study = search(args.env_id, args.algo, args.trials, space=args.space, config=args.config,
                   timesteps=args.timesteps,
                   # --timesteps alone: every trial the same steps (the config's max_minutes still caps them)
                   trial_minutes=args.trial_minutes if args.trial_minutes is not None
                   else (None if args.timesteps else DEFAULT_TRIAL_MINUTES),
                   seed=args.seed, out=args.out, progress=not args.quiet, command="artic " + " ".join(sys.argv[1:]))
    if not any(t.state.name == "COMPLETE" for t in study.trials):
        print("artic: error: no trial completed (trials.csv has their states; a failed trial's error is in its "
              "progress line and its folder's train.log)", file=sys.stderr)
        return 1
    return 0


def cmd_tune_rllib(args) -> int:
    if args.algo != "ppo":
        raise CliError(f"--algo: the rllib backend of artic tune sweeps ppo only, got {args.algo}")
    for opt, v in (("--trial-minutes", args.trial_minutes), ("--quiet", args.quiet or None)):
        if v is not None:
            raise CliError(f"{opt}: only with --backend sb3")
    if args.samples is not None and args.trials is not None:
        raise CliError("--samples and --trials: give one of them (the same count for the rllib backend)")
    samples = args.samples if args.samples is not None else args.trials
    if samples is None:
        raise CliError("--samples: required with --backend rllib (trials, times each grid value)")
    if samples < 1:
        raise CliError(f"--samples: must be >= 1, got {samples}")
    if args.max_concurrent is not None and args.max_concurrent < 1:
        raise CliError(f"--max-concurrent: must be >= 1, got {args.max_concurrent}")
    _check_ray_options(args)
    _check_train_common(args)
    if args.space is not None and not Path(args.space).is_file():
        raise CliError(f"--space {args.space}: no such file")
    from artic_agents.rllib import load_space
    try:
        load_space(args.env_id, args.space)
    except (ValueError, TypeError, AttributeError, OSError) as e:
        raise CliError(f"--space {args.space or '(default)'}: {e}") from None
    _require_ray_extra()
    from artic_agents.rllib import tune_ppo
    tune_ppo(args.env_id, samples, space=args.space, config=args.config, timesteps=args.timesteps,
             seed=args.seed, out=args.out, num_env_runners=args.num_env_runners or 0,
             envs_per_runner=args.envs_per_runner, address=args.address, max_concurrent=args.max_concurrent,
             command="artic " + " ".join(sys.argv[1:]))
    return 0


MAX_EVAL_EPISODES = 100_000  # episodes run side by side: one environment each


def cmd_evaluate(args) -> int:
    from .scenarios import parse_set
    _check_env_id(args.env_id)
    if not 1 <= args.episodes <= MAX_EVAL_EPISODES:
        raise CliError(f"--episodes: must be within 1..{MAX_EVAL_EPISODES}, got {args.episodes}")
    if args.seed < 0:
        raise CliError(f"--seed: must be >= 0, got {args.seed}")
    from artic_agents.evaluate import compare_path, controller_labels, run
    try:
        labels = controller_labels(args.controller, args.label)
    except ValueError as e:
        raise CliError(str(e)) from None
    check_output(args.json, "--json")
    check_output(args.csv, "--csv")
    if args.plot:
        check_output(args.plot, "--plot", image_formats())
        if args.compare is None:
            check_output(str(compare_path(args.plot)), "--plot")
    if args.compare:
        check_output(args.compare, "--compare", image_formats())
    if args.plot or args.compare:
        _use_agg()
    env_kwargs = parse_set(args.set or [])
    run(args.env_id, args.controller, args.episodes, args.seed, args.json, args.plot, env_kwargs=env_kwargs,
        csv_path=args.csv, compare=args.compare, labels=labels, progress=not args.quiet)
    return 0


def ray_options(p: argparse.ArgumentParser, runners_default: str) -> None:
    p.add_argument("--num-env-runners", type=int, help=f"Ray env runners (rllib; default {runners_default})")
    p.add_argument("--envs-per-runner", type=int,
                   help="environments in each env runner's native vector env (rllib; default: the config's n_envs "
                        "shared out over the runners)")
    p.add_argument("--address", help="Ray cluster to run on (rllib): ray://HEAD:10001 (Ray Client) or auto (on a node "
                   "of the cluster); default: a local Ray")


def _parser() -> argparse.ArgumentParser:
    dbg = argparse.ArgumentParser(add_help=False)
    dbg.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                     help="show the Python traceback of an error (for developers)")
    ap = argparse.ArgumentParser(prog="artic", description="Articulated-vehicle dynamics and RL environments")
    ap.add_argument("--debug", action="store_true", help="show the Python traceback of an error (for developers)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("list", parents=[dbg], help="list the built-in scenarios, vehicles, environments and controllers")
    p.set_defaults(func=cmd_list)
    p = sub.add_parser("simulate", parents=[dbg], help="run a scenario and write CSV, summary JSON and plot")
    p.add_argument("scenario", help="scenario name (artic list) or YAML path")
    p.add_argument("--vehicle", help="vehicle name (artic list) or YAML path")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario parameter; vehicle.<dotted.key> reaches into the vehicle")
    p.add_argument("--csv", help="write one row per sample here")
    p.add_argument("--summary", help="write the summary JSON here")
    p.add_argument("--plot", help="write a plot (.png, .pdf, .svg, ...) of paths, articulation, tyre forces and roll")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("describe", parents=[dbg],
                       help="masses, static axle and wheel loads, wheelbases, couplings, rollover thresholds")
    p.add_argument("vehicle", help="vehicle name (artic list) or YAML path")
    p.add_argument("--json", help="write the description as JSON here")
    p.add_argument("--unladen", action="store_true", help="the units with unladen data without their payload")
    p.add_argument("--plot", help="write a top-down drawing (.png, .pdf, .svg, ...) here")
    p.set_defaults(func=cmd_describe)
    p = sub.add_parser("pbs", parents=[dbg], help="Performance-Based Standards report card of a vehicle and a "
                       "trailer-steering controller")
    p.add_argument("vehicle", help="vehicle name (artic list) or YAML path")
    p.add_argument("--load", choices=("laden", "unladen", "both"), default="both")
    p.add_argument("--trailer-steering", default="unsteered",
                   help="unsteered, path-following, a shipped model id (artic list) or a model .zip trained on "
                        "ArticTrailerSteer-v0 or ArticLaneChange-v0")
    p.add_argument("--scheme", default="au-pbs", help="au-pbs (Australian PBS, levels 1-4), se-hct (Swedish HCT proposal) "
                   "or a scheme YAML path (configs/pbs/)")
    p.add_argument("--json", help="write the card as JSON here")
    p.add_argument("--csv-dir", help="write every manoeuvre's time history here (CSV of artic simulate)")
    p.add_argument("--report", help="write an HTML report (card and figures) here")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scheme value by dotted key, e.g. manoeuvres.lane_change.speed_kmh=80")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_pbs)
    p = sub.add_parser("train", parents=[dbg], help="train PPO or SAC (stable-baselines3), or PPO on Ray RLlib, on an "
                       "environment")
    p.add_argument("env_id")
    p.add_argument("--algo", choices=("ppo", "sac"), default="ppo")
    p.add_argument("--backend", choices=("sb3", "rllib"), default="sb3",
                   help="sb3: stable-baselines3 in this process; rllib: Ray RLlib env runners (the ray extra)")
    ray_options(p, runners_default="2")
    p.add_argument("--config", help="hyperparameter YAML (default: the package's configs/agents/ALGO.yaml)")
    p.add_argument("--timesteps", type=int, help="training steps (default from the config; with --resume, additional)")
    p.add_argument("--seed", type=int, help="seed of the run (default 0)")
    p.add_argument("--seeds", type=int, nargs="+", metavar="SEED",
                   help="train one run per seed, one after another, and aggregate their final evaluations (IQM, "
                        "bootstrap intervals, the median seed) in seeds_summary.json and seeds_summary.md")
    p.add_argument("--out", help="run folder (default runs/ENV_ALGO_sSEED_TIME under the current folder); with --seeds "
                                 "the folder of the runs and the summary (default runs/ENV_ALGO_seedsS1-S2-..._TIME)")
    p.add_argument("--resume", help="start from the model.zip and vecnormalize.pkl in this run folder (the new run goes to --out; "
                        "--timesteps then counts additional steps)")
    p.add_argument("--max-minutes", type=float, help="stop after this much wall time (per seed with --seeds)")
    p.add_argument("--final-eval-episodes", type=int, metavar="E",
                   help="evaluate the final model on E episodes from seed 50000 into train_summary.json (default: the "
                        "config's final_eval_episodes, else 0; with --seeds 100)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="environment keyword for training, evaluation and the final evaluation, e.g. "
                        "vehicle=b-double (repeatable; recorded in the run's config.yaml)")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_train)
    p = sub.add_parser("tune", parents=[dbg], help="hyperparameter search: Optuna over stable-baselines3 PPO or SAC "
                       "runs (default), or a Ray Tune sweep of RLlib PPO (--backend rllib, the ray extra)")
    p.add_argument("env_id")
    p.add_argument("--backend", choices=("sb3", "rllib"),
                   help="sb3: an Optuna search, each trial an artic train run (agents/search.py); rllib: a Ray Tune "
                        "sweep (agents/rllib.py). Default: rllib when --samples is given, else sb3")
    p.add_argument("--algo", choices=("ppo", "sac"), default="ppo", help="ppo or sac (rllib: ppo)")
    p.add_argument("--trials", type=int, help="sb3: trials to run (with --out of an earlier search: trials to add)")
    p.add_argument("--trial-minutes", type=float,
                   help="sb3: wall-time limit of each trial's training (default 3, or with --timesteps the "
                        "config's max_minutes; validation comes on top)")
    p.add_argument("--samples", type=int, help="rllib: trials (times each grid value)")
    p.add_argument("--space", help="search space YAML (default: the package's configs/agents/search/ALGO.yaml; "
                                   "rllib: configs/tune/ppo.yaml)")
    p.add_argument("--config", help="hyperparameter YAML the search starts from (default: configs/agents/ALGO.yaml)")
    p.add_argument("--timesteps", type=int, help="environment steps per trial (default from the config)")
    p.add_argument("--seed", type=int, default=0, help="training seed of every trial, and the sampler's seed")
    p.add_argument("--out", help="search folder (default runs/ENV_ALGO_search_sSEED_TIME; rllib "
                                 "runs/ENV_ppo_tune_sSEED_TIME); sb3: a folder with a study.db continues that search")
    p.add_argument("--quiet", action="store_true", help="sb3: no progress bar of the validation")
    p.add_argument("--max-concurrent", type=int, help="rllib: trials at once (default: as many as the CPUs allow)")
    ray_options(p, runners_default="0: sampling in each trial's own process")
    p.set_defaults(func=cmd_tune)
    p = sub.add_parser("evaluate", parents=[dbg], help="evaluate controllers on a fixed set of episodes")
    p.add_argument("env_id")
    p.add_argument("--controller", action="append", required=True,
                   help="driver, ebs, esc, unsteered, path-following, ra-feedback, lqr, a shipped model id (artic list, e.g. "
                        "ArticBrakeBend-v0_ppo), a model .zip path or the run folder of artic train --backend rllib "
                        "(repeatable)")
    p.add_argument("--label", action="append",
                   help="the name of a controller's row (repeatable: one per --controller, in the same order; default: "
                        "the controller, a model's file name, or its run folder's name for artic train's model.zip)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="write the metrics here: means, 95 %% intervals, failure rates, per-episode rows")
    p.add_argument("--csv", help="write the per-episode rows of every controller here (a controller column)")
    p.add_argument("--plot", help="write trajectories and time histories of a few episodes here, and the metric "
                                  "comparison beside it (NAME_metrics.EXT) unless --compare says where")
    p.add_argument("--compare", help="write the metric comparison here: success with intervals, failure kinds, "
                                     "distributions of off-tracking, stopping distance and the task metrics")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="environment keyword, e.g. model=spatial or vehicle=b-double (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_evaluate)
    return ap


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split()) or type(e).__name__


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    debug = bool(getattr(args, "debug", False))
    try:
        return args.func(args)
    except KeyboardInterrupt:
        if debug:
            raise
        print("artic: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # every error a user can cause ends here as one line
        if debug:
            raise
        from .roads import RouteError
        from .scenarios import ScenarioError
        from .vehicles import VehicleConfigError
        try:
            from gymnasium.error import Error as GymError
        except ImportError:  # pragma: no cover
            GymError = ()  # noqa: N806
        expected = (CliError, ScenarioError, VehicleConfigError, RouteError, GymError, ValueError, TypeError,
                    KeyError, OSError)
        if isinstance(e, expected):
            msg = _one_line(e)
            if isinstance(e, KeyError):
                msg = f"missing key {msg}"
            elif isinstance(e, OSError) and getattr(e, "filename", None) and str(e.filename) not in msg:
                msg = f"{e.filename}: {msg}"
            print(f"artic: error: {msg}", file=sys.stderr)
            return 2
        print(f"artic: error: {type(e).__name__}: {_one_line(e)} (unexpected: run with --debug for the traceback "
              "and please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
