"""Steering activity of a controller on ArticBrakeBend-v0 (a maintainer's diagnostic, docs/training.md), over the
live steps of ``episodes`` episodes from ``seed``:

- ``steer_cruise``, ``steer_braking``: the mean |steer correction| (action 0, as a fraction of its maximum) over
  the steps before and during braking;
- ``steer_steady``: the steady part before braking, the mean over the episodes of |the episode's mean correction|
  (an episode mean, so not a share of ``steer_cruise``, which is a mean over steps);
- ``into_bend``: the share of episodes, among those with a nonzero steady part, whose steady part steers into
  the bend (NaN when none steers);
- ``sign_changes_per_s``: sign changes of the correction before braking, skipping steps of zero correction, per
  second of consecutive steps before braking (a side-to-side weave changes sign often, a steady correction
  seldom; NaN when no episode has two steps before braking);
- ``articulation_deg``, ``articulation_rate``: the mean |articulation| and |articulation rate| of the first
  coupling.

    python -m artic_agents.steering ebs ArticBrakeBend-v0_ppo runs/RUN/model.zip --episodes 64 --seed 50000
"""
import argparse

import numpy as np

ENV_ID = "ArticBrakeBend-v0"


def steering_activity(controller, episodes: int = 64, seed: int = 50000, env_kwargs: dict | None = None) -> dict:
    """``controller``: a built-in controller's name, a model path or id, or a function of the observations."""
    import gymnasium as gym

    import artic_env  # noqa: F401
    from .evaluate import make
    env = gym.make_vec(ENV_ID, num_envs=episodes, **(env_kwargs or {}))
    policy = controller if callable(controller) else make(controller, env)  # a name, a model path or a function
    obs, _ = env.reset(seed=seed)
    task = env.unwrapped.task
    done = np.zeros(episodes, bool)
    steer, cruising, art, rate = [], [], [], []
    bend = np.zeros(episodes)  # the curvature seen ahead before braking, summed: its sign is the bend's (left +)
    for _ in range(int(task.max_steps)):
        a = np.clip(np.asarray(policy(obs), dtype=float).reshape(episodes, -1), -1.0, 1.0)
        live = ~done
        cruise = live & ~(np.ravel(task.obs_value(obs, "brake_demand")) > 0)
        bend += np.where(cruise, task.obs_value(obs, "curvature_ahead").sum(axis=1), 0.0)
        steer.append(np.where(live, a[:, 0], np.nan))
        cruising.append(cruise)
        obs, _, term, trunc, _ = env.step(a)
        art.append(np.abs(np.degrees(task.obs_value(obs, "articulation")[:, 0]))[live])
        rate.append(np.abs(task.obs_value(obs, "articulation_rate")[:, 0])[live])
        done |= term | trunc
        if done.all():
            break
    env.close()
    steer, cruising = np.array(steer), np.array(cruising)  # (steps, episodes)
    braking = ~np.isnan(steer) & ~cruising
    steer_before = np.where(cruising, steer, np.nan)
    seen = cruising.any(axis=0)  # episodes with a step before the brakes
    with np.errstate(invalid="ignore"):
        steady = np.nanmean(steer_before[:, seen], axis=0)  # each episode's mean correction before braking
    # sign changes before braking, across steps of zero correction (a weave with a dead band still weaves), per
    # second of consecutive steps before braking
    flips = 0
    for seq in steer_before.T:
        signs = np.sign(seq[~np.isnan(seq)])
        signs = signs[signs != 0]
        flips += int((signs[1:] != signs[:-1]).sum())
    pairs = int((cruising[1:] & cruising[:-1]).sum())
    into = np.sign(steady) == np.sign(bend[seen])

    def mean(values):
        return float(values.mean()) if values.size else float("nan")
    return {"controller": getattr(controller, "__name__", controller),
            "steer_cruise": mean(np.abs(steer[cruising])), "steer_braking": mean(np.abs(steer[braking])),
            "steer_steady": mean(np.abs(steady)), "into_bend": mean(into[steady != 0]),
            "sign_changes_per_s": flips / (pairs * task.dt) if pairs else float("nan"),
            "articulation_deg": mean(np.concatenate(art)), "articulation_rate": mean(np.concatenate(rate))}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m artic_agents.steering", description=__doc__.split("\n\n")[0])
    ap.add_argument("controllers", nargs="+")
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--seed", type=int, default=50000)
    args = ap.parse_args(argv)
    print("controller | mean |steer| before braking | while braking | steady part before braking | share into the bend "
          "| sign changes per s before braking | mean |articulation| [deg] | mean |articulation rate| [rad/s]")
    for c in args.controllers:
        r = steering_activity(c, args.episodes, args.seed)
        print(f"{c} | {r['steer_cruise']:.2f} | {r['steer_braking']:.2f} | {r['steer_steady']:.2f} | {r['into_bend']:.2f} | "
              f"{r['sign_changes_per_s']:.2f} | {r['articulation_deg']:.1f} | {r['articulation_rate']:.3f}")


if __name__ == "__main__":
    main()
