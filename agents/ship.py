"""Ship a trained model from its ``artic train`` run folder into ``agents/models/`` (a maintainer's tool).

    python -m artic_agents.ship runs/ArticReverse-v0_ppo_s0 [--steps 6000000] [--name ArticReverse-v0_ppo]

Copies the model and its observation normalisation (``model.zip`` and ``vecnormalize.pkl``, or with ``--steps``
the periodic checkpoint ``checkpoints/model_<steps>_steps.zip`` and its ``model_vecnormalize_<steps>_steps.pkl``)
to ``agents/models/<name>.zip`` and ``<name>_vecnormalize.pkl``, and writes beside them:

- ``<name>_config.yaml``: the run's resolved config (``timesteps`` set to the checkpoint's step count, and
  ``shipped_from`` naming the run folder and file);
- ``<name>_train_summary.json``: ``timesteps``, ``wall_time_s`` (from the training monitor: the time of the
  first training episode that ended at or after the checkpoint's step count), ``steps_per_s``, ``seed`` and
  ``time_to_competence_s``: the wall time at the first periodic evaluation whose success rate reached 90 % of
  the final score, the final score being the mean success of the last three evaluations up to the checkpoint
  (``competence_steps`` the step count there);
- ``<name>_learning_curve.png``: training returns and success up to the checkpoint.

A resumed run (``artic train --resume EARLIER``; its ``train_summary.json`` names ``resumed_from``) is shipped with
its whole history: the monitors and periodic evaluations of every run in the chain, oldest first, each later
run's monitor times shifted by the earlier runs' wall times and its step counts continuing from theirs, so
``wall_time_s``, ``time_to_competence_s`` and the learning curve count all the training the model had; the
summary then lists the earlier runs, oldest first, with their steps and wall times, in ``resumed_from`` (a
missing earlier run folder is an error: the shipped wall time would miss its training).

A checkpoint of a longer run is the same model as a run stopped there: the shipped PPO/SAC settings have
constant learning rates and clip ranges, so nothing in training depends on the total step count.
"""
from __future__ import annotations

import argparse
import csv
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np
import yaml

from artic_env._paths import model_dir


def _monitor_rows(run: Path) -> list[dict]:
    with open(run / "monitor.csv") as f:
        next(f)  # the monitor's JSON header line
        return list(csv.DictReader(f))


def _summary(run: Path) -> dict:
    p = run / "train_summary.json"
    return json.loads(p.read_text()) if p.is_file() else {}


def run_chain(run: Path) -> list[Path]:
    """The run folders whose training ``run`` continues, oldest first, ending with ``run``: each
    ``train_summary.json``'s ``resumed_from`` (as written, else beside the run folder)."""
    chain = [run]
    while True:
        earlier = _summary(chain[0]).get("resumed_from")
        if not earlier:
            return chain
        cands = [Path(earlier), chain[0].parent / Path(earlier).name]
        found = next((c for c in cands if (c / "monitor.csv").is_file()), None)
        if found is None:
            raise FileNotFoundError(f"{chain[0]}: resumed from {earlier}, whose run folder (monitor.csv) is not "
                                    f"found; the shipped wall time would miss its training")
        if any(found.resolve() == c.resolve() for c in chain):
            raise ValueError(f"{chain[0]}: resumed_from makes a loop ({earlier})")
        chain.insert(0, found)


def history(chain: list[Path]) -> tuple[list[dict], np.ndarray]:
    """The training monitor's episode rows of every run in ``chain`` (``t`` shifted by the earlier runs' wall
    times) and the environment steps taken when each row's episode ended (continuing from the earlier runs'
    step counts)."""
    rows, steps, t_off, s_off = [], [], 0.0, 0
    for k, run in enumerate(chain):
        part = _monitor_rows(run)
        total = s_off + np.cumsum([float(r["l"]) for r in part])
        for r in part:
            rows.append({**r, "t": str(float(r["t"]) + t_off)})
        steps.extend(total.tolist())
        if k + 1 < len(chain):  # where the next run starts: this run's recorded wall time and step count
            summ = _summary(run)
            t_off += float(summ.get("wall_time_s", float(part[-1]["t"]) if part else 0.0))
            s_off = int(summ.get("timesteps", total[-1] if len(total) else s_off))
    return rows, np.asarray(steps, float)


def wall_time_at(rows: list[dict], steps: int, done: np.ndarray) -> float:
    """Training wall time (s) when ``steps`` environment steps had been taken, from the monitor's episode rows
    and the steps at each row's end (``history``)."""
    t = np.array([float(r["t"]) for r in rows])
    i = int(np.searchsorted(done, steps))
    return float(t[min(i, len(t) - 1)])


def _evaluations(chain: list[Path]) -> tuple[np.ndarray, np.ndarray] | None:
    """Periodic evaluations of the runs in ``chain``: (step counts, success rates), oldest first."""
    ts, succ = [], []
    for run in chain:
        path = run / "eval" / "evaluations.npz"
        if not path.is_file():
            continue
        z = np.load(path)
        if "successes" not in z or not len(z["timesteps"]):
            continue
        ts.append(z["timesteps"])
        succ.append(np.mean(z["successes"], axis=1))
    return (np.concatenate(ts), np.concatenate(succ)) if ts else None


def competence(chain: list[Path], steps: int, rows: list[dict], done: np.ndarray) -> dict:
    """Steps and wall time at which the periodic evaluation's success first reached 90 % of the final score
    (``chain``: the run and the runs it continues, ``run_chain``)."""
    ev = _evaluations(chain)
    if ev is None:
        return {}
    keep = ev[0] <= steps
    ts, succ = ev[0][keep], ev[1][keep]
    if not len(ts):
        return {}
    final = float(np.mean(succ[-3:]))
    hit = np.flatnonzero(succ >= 0.9 * final)
    i = int(hit[0]) if len(hit) else len(ts) - 1
    return {"final_eval_success": round(final, 3), "competence_steps": int(ts[i]),
            "time_to_competence_s": round(wall_time_at(rows, int(ts[i]), done), 1)}


def ship(run: str | Path, steps: int | None = None, name: str | None = None, dest: str | Path | None = None) -> Path:
    from artic_agents.train import plot_learning_curve
    run = Path(run)
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    env_id, algo = cfg["env_id"], cfg["algo"]
    name = name or f"{env_id}_{algo}"
    dest = Path(dest) if dest else model_dir()
    if steps is None:
        model, norm = run / "model.zip", run / "vecnormalize.pkl"
        summary = json.loads((run / "train_summary.json").read_text())
        steps = int(summary["timesteps"])
    else:
        model = run / "checkpoints" / f"model_{steps}_steps.zip"
        norm = run / "checkpoints" / f"model_vecnormalize_{steps}_steps.pkl"
    for p in (model, norm):
        if not p.is_file():
            raise FileNotFoundError(f"{p}: not found (checkpoints: "
                                    f"{sorted(q.name for q in (run / 'checkpoints').glob('model_*_steps.zip'))})")
    chain = run_chain(run)
    rows, done = history(chain)
    wall = wall_time_at(rows, steps, done)
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(model, dest / f"{name}.zip")
    shutil.copyfile(norm, dest / f"{name}_vecnormalize.pkl")
    cfg["timesteps"] = int(steps)
    if isinstance(cfg.get("run"), dict):
        cfg["run"]["timesteps"] = int(steps)
    cfg["shipped_from"] = f"{run.name}/{model.relative_to(run)}"
    (dest / f"{name}_config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    summary = {"env_id": env_id, "algo": algo, "seed": cfg.get("seed"), "timesteps": int(steps),
               "wall_time_s": round(wall, 1), "steps_per_s": round(steps / max(wall, 1e-9), 1),
               **competence(chain, steps, rows, done)}
    if len(chain) > 1:
        earlier = [(c, _summary(c)) for c in chain[:-1]]
        summary["resumed_from"] = [f"{c.name} ({int(s.get('timesteps', 0)):,} steps in "
                                   f"{float(s.get('wall_time_s', 0.0)):.0f} s)" for c, s in earlier]
    (dest / f"{name}_train_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    # learning curve of the rows up to the checkpoint (the chain's, for a resumed run)
    keep = rows[: int(np.searchsorted(done, steps)) + 1]
    with tempfile.TemporaryDirectory() as tmp, open(chain[0] / "monitor.csv") as f:
        head = f.readline()
        m = Path(tmp) / "monitor.csv"
        with open(m, "w", newline="") as g:
            g.write(head)
            w = csv.DictWriter(g, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(keep)
        plot_learning_curve(m, dest / f"{name}_learning_curve.png", f"{env_id} {algo.upper()} (seed {cfg.get('seed')})")
    print(json.dumps(summary))
    return dest / f"{name}.zip"


def main(argv=None) -> None:
    p = argparse.ArgumentParser(prog="python -m artic_agents.ship", description=__doc__.split("\n")[0])
    p.add_argument("run", help="the artic train run folder")
    p.add_argument("--steps", type=int, help="ship the periodic checkpoint at this step count")
    p.add_argument("--name", help="model id (default ENV_ID_ALGO)")
    p.add_argument("--dest", help="folder (default the package's models folder)")
    a = p.parse_args(argv)
    ship(a.run, a.steps, a.name, a.dest)


if __name__ == "__main__":
    main()
