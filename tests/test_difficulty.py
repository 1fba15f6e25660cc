"""The difficulty claims of ArticBrakeBend-v0, measured with scripted controllers on a fixed seed set:
the plain driver (pedal straight to the brakes) fails in at least 40 % of episodes, a good stability
controller (EBS slip control) succeeds in at least 90 %."""
import numpy as np

from artic_env.control.stability import EBS, PlainDriver
from artic_env.envs.brake_bend import ArticBrakeBendVectorEnv

N = 200


def first_episode_outcomes(make_ctrl, seed=1000):
    env = ArticBrakeBendVectorEnv(N, autoreset_mode="same_step")
    obs, _ = env.reset(seed=seed)
    ctrl = make_ctrl(env)
    done = np.zeros(N, bool)
    success = np.zeros(N, bool)
    failure = np.full(N, "running", dtype=object)
    for _ in range(env.task.max_steps):
        obs, _, term, trunc, infos = env.step(ctrl(obs))
        new = (term | trunc) & ~done
        if new.any():
            fi = infos["final_info"]
            success[new] = fi["is_success"][new]
            failure[new] = fi["failure"][new]
        done |= term | trunc
        if done.all():
            break
    assert done.all()
    return success, failure


def test_plain_driver_fails_often_and_ebs_succeeds():
    s_driver, f_driver = first_episode_outcomes(PlainDriver)
    s_ebs, f_ebs = first_episode_outcomes(EBS)
    assert 1.0 - s_driver.mean() >= 0.40, f"plain driver fails in only {1 - s_driver.mean():.0%}"
    assert s_ebs.mean() >= 0.90, f"EBS succeeds in only {s_ebs.mean():.0%}"
    # the failures are the ones the task is about
    kinds = set(f_driver[~s_driver])
    assert kinds & {"jackknife", "trailer_swing", "left_lane"}
