"""Learning curves of several ``artic train`` runs in one figure: periodic-evaluation success against training
wall time, one panel per environment, one line per run (seed).

    python -m artic_agents.curves runs/ArticReverse-v0_ppo_s0 runs/ArticReverse-v0_ppo_s1 ... --out docs/learning-curves.png
                                 [--until ArticReverse-v0_ppo_s0=6000000 ...]

The periodic evaluation is the run's ``eval/evaluations.npz`` (``eval_episodes`` episodes from seed + 10000,
deterministic policy); wall time is read off the training monitor at each evaluation's step count (a resumed
run with the runs it continues, as ``artic_agents.ship`` counts them). ``--until
RUN=STEPS`` cuts a run at a step count (a run shipped at a checkpoint).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

from artic_agents.ship import _evaluations, history, run_chain, wall_time_at


def curve(run: Path, until: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steps, wall time (s) and success rate of a run's periodic evaluations."""
    chain = run_chain(run)
    ev = _evaluations(chain)
    if ev is None:  # no success column: the steps, success unknown
        ts = np.load(run / "eval" / "evaluations.npz")["timesteps"]
        ev = ts, np.full(len(ts), np.nan)
    ts, succ = ev
    keep = ts <= until if until else np.ones(len(ts), bool)
    rows, done = history(chain)
    wall = np.array([wall_time_at(rows, int(t), done) for t in ts[keep]])
    return ts[keep], wall, succ[keep]


def plot(runs: list[Path], out: Path, until: dict[str, int] | None = None) -> None:
    from matplotlib.figure import Figure
    until = until or {}
    groups: dict[str, list[Path]] = {}
    for r in runs:
        cfg = yaml.safe_load((r / "config.yaml").read_text())
        groups.setdefault(f"{cfg['env_id']} {cfg['algo'].upper()}", []).append(r)
    n = len(groups)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(4.6 * cols, 3.3 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    for ax, (title, rs) in zip(axes, groups.items()):
        for r in rs:
            _, wall, succ = curve(r, until.get(r.name))
            seed = yaml.safe_load((r / "config.yaml").read_text()).get("seed")
            ax.plot(wall / 60.0, succ, lw=1.5, label=f"seed {seed}")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("training wall time [min]")
        ax.set_ylabel("evaluation success")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(prog="python -m artic_agents.curves", description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--until", nargs="*", default=[], help="RUN_FOLDER_NAME=STEPS")
    a = p.parse_args(argv)
    until = {k: int(v) for k, v in (u.split("=", 1) for u in a.until)}
    plot([Path(r) for r in a.runs], Path(a.out), until)


if __name__ == "__main__":
    main()
