"""The difficulty claims of ArticBrakeBend-v0 (issue 9), measured with scripted controllers on seeds used
neither for tuning (0-999) nor for the README's numbers (100000-100999):

- the plain driver (pedal straight to the brakes) jack-knifes or swings the trailer in at least 35 % of
  episodes, that is its most frequent failure, and it succeeds in at most 50 %;
- EBS (slip control of every brake group) keeps jack-knife plus trailer swing at or below 5 %, and
  leaves room for learning: its stops are long against what the brakes and the road allow;
- the failure classes follow the physics: locking the tractor's drive axle under a gripping steer axle
  jack-knifes, locking an empty trailer's axles under a tractor with ABS swings the trailer, ABS on every
  unit prevents both.

The sample sizes (200 and 60 episodes) put the measured rates several binomial standard deviations from
the thresholds, so the targets are asserted as they are stated.
"""
import numpy as np

from artic_env.control.stability import EBS, PlainDriver
from artic_env.dynamics import static_loads
from artic_env.envs.brake_bend import ArticBrakeBendVectorEnv

N = 200
SEED = 300000


def first_episode_outcomes(make_ctrl, n=N, seed=SEED, **overrides):
    """success (n,), failure names (n,), final yaw departures (n, U), stop distances (n,, NaN unless
    stopped) and the capacity-limited ideal stopping distance of each episode."""
    env = ArticBrakeBendVectorEnv(n, autoreset_mode="same_step", **overrides)
    obs, _ = env.reset(seed=seed)
    task = env.task
    # the shortest stop the brakes and the road allow (static loads, every wheel at min(brake, mu Fz))
    cap = (task.params.axle_field("tbmax") / task.params.axle_field("r"))[:, :, None]
    force = np.minimum(cap, task.ep["mu"][:, None, None] * static_loads(task.params)).sum(axis=(1, 2))
    ideal = task.ep["speed"] ** 2 / (2.0 * force / task.params.total_mass())
    ctrl = make_ctrl(env)
    done = np.zeros(n, bool)
    success = np.zeros(n, bool)
    failure = np.full(n, "running", dtype=object)
    dep = np.zeros((n, task.U))
    stop = np.full(n, np.nan)
    for _ in range(task.max_steps):
        obs, _, term, trunc, infos = env.step(ctrl(obs))
        new = (term | trunc) & ~done
        if new.any():
            fi = infos["final_info"]
            success[new] = fi["is_success"][new]
            failure[new] = fi["failure"][new]
            dep[new] = fi["yaw_departure_deg"][new]
            sd = fi["stop_distance_m"][new]
            stop[new] = np.where(sd >= 0, sd, np.nan)
        done |= term | trunc
        if done.all():
            break
    assert done.all()
    return success, failure, dep, stop, ideal


def rate(failure, *kinds):
    return float(np.isin(failure, kinds).mean())


def test_plain_driver_jackknifes_or_swings_the_trailer():
    s, f, dep, _, _ = first_episode_outcomes(PlainDriver)
    folded = rate(f, "jackknife", "trailer_swing")
    assert folded >= 0.35, f"plain driver jack-knifes or swings the trailer in only {folded:.0%}"
    for other in ("plough_out", "rollover"):
        assert folded > rate(f, other), f"{other} is as frequent as jack-knife + trailer swing"
    assert s.mean() <= 0.50, f"plain driver succeeds in {s.mean():.0%}"
    # the unit whose heading left the route is the one the class names
    jk, sw = f == "jackknife", f == "trailer_swing"
    assert (np.abs(dep[jk, 0]) > np.abs(dep[jk, 1])).mean() >= 0.8
    assert (np.abs(dep[sw, 1]) > np.abs(dep[sw, 0])).mean() >= 0.8


def test_ebs_prevents_jackknife_and_leaves_room_for_learning():
    s, f, _, stop, ideal = first_episode_outcomes(EBS)
    folded = rate(f, "jackknife", "trailer_swing")
    assert folded <= 0.05, f"EBS jack-knifes or swings the trailer in {folded:.0%}"
    assert s.mean() >= 0.85, f"EBS succeeds in only {s.mean():.0%}"
    ok = np.isfinite(stop)
    ratio = float(np.mean(stop[ok] / ideal[ok]))
    assert ratio >= 1.2, f"EBS stops within {ratio:.2f} x the shortest possible distance: nothing left to learn"


def test_failure_classes_follow_the_locked_axles():
    n = 60
    # tractor without ABS, weak steer-axle brakes (the steer axle grips), trailer with ABS: jack-knife
    s, f, *_ = first_episode_outcomes(PlainDriver, n, tractor_abs_probability=0.0, trailer_abs_probability=1.0,
                                      steer_brake_factor=[0.0, 0.2], mu=[0.4, 0.9])
    assert rate(f, "jackknife") >= 0.6 and rate(f, "trailer_swing") <= 0.05, dict(zip(*np.unique(f, return_counts=True)))
    # tractor with ABS, an empty trailer braked as if laden, no trailer ABS: trailer swing
    s, f, *_ = first_episode_outcomes(PlainDriver, n, tractor_abs_probability=1.0, trailer_abs_probability=0.0,
                                      trailer_brake_weak_probability=0.0, trailer_brake_failure_probability=0.0,
                                      load_fractions=[0.0], load_probabilities=[1.0])
    assert rate(f, "trailer_swing") >= 0.6 and rate(f, "jackknife") <= 0.05, dict(zip(*np.unique(f, return_counts=True)))
    # ABS on every unit: neither
    s, f, *_ = first_episode_outcomes(PlainDriver, n, tractor_abs_probability=1.0, trailer_abs_probability=1.0)
    assert rate(f, "jackknife", "trailer_swing") <= 0.05 and s.mean() >= 0.9


def test_bad_brake_randomisation_is_an_error():
    import pytest
    for kw in (dict(load_probabilities=[0.5, 0.5, 0.5]), dict(trailer_brake_weak_probability=0.95),
               dict(steer_brake_factor=[-0.5, 0.5]), dict(locked_slip=0.2), dict(jackknife_deg=95.0)):
        with pytest.raises(ValueError):
            ArticBrakeBendVectorEnv(2, **kw)
