"""Steering activity of a controller on ArticBrakeBend-v0 (a maintainer's diagnostic, docs/training.md): the mean
|steer correction| (action 0, as a fraction of its maximum) before and during braking, and the mean |articulation|
and |articulation rate| of the first coupling, over the live steps of ``episodes`` episodes from ``seed``.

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
    cruise, braking, art, rate = [], [], [], []
    for _ in range(int(task.max_steps)):
        a = np.clip(np.asarray(policy(obs), dtype=float).reshape(episodes, -1), -1.0, 1.0)
        live = ~done
        brakes = np.ravel(task.obs_value(obs, "brake_demand")) > 0
        cruise.append(np.abs(a[live & ~brakes, 0]))
        braking.append(np.abs(a[live & brakes, 0]))
        obs, _, term, trunc, _ = env.step(a)
        art.append(np.abs(np.degrees(task.obs_value(obs, "articulation")[:, 0]))[live])
        rate.append(np.abs(task.obs_value(obs, "articulation_rate")[:, 0])[live])
        done |= term | trunc
        if done.all():
            break
    env.close()

    def mean(parts):
        values = np.concatenate(parts)
        return float(values.mean()) if values.size else float("nan")
    return {"controller": getattr(controller, "__name__", controller), "steer_cruise": mean(cruise), "steer_braking": mean(braking),
            "articulation_deg": mean(art), "articulation_rate": mean(rate)}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m artic_agents.steering", description=__doc__.split("\n\n")[0])
    ap.add_argument("controllers", nargs="+")
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--seed", type=int, default=50000)
    args = ap.parse_args(argv)
    print("controller | mean |steer| before braking | while braking | mean |articulation| [deg] | mean |articulation rate| [rad/s]")
    for c in args.controllers:
        r = steering_activity(c, args.episodes, args.seed)
        print(f"{c} | {r['steer_cruise']:.2f} | {r['steer_braking']:.2f} | {r['articulation_deg']:.1f} | "
              f"{r['articulation_rate']:.3f}")


if __name__ == "__main__":
    main()
