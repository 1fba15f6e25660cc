"""Every environment with every built-in vehicle: it runs (reset, a few random steps, finite observations
inside the space, finite rewards), or ``gymnasium.make`` refuses it with an error that says why."""
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import artic_env  # noqa: F401  (registers the environments)
from artic_env.envs import ENV_IDS
from artic_env.envs.lane_change import LaneChangeTask
from artic_env.vehicles import list_vehicles, load_vehicle

VEHICLES = ("tractor-semitrailer", "b-double", "a-double", "a-triple", "car-trailer")
# environments whose action steers trailer axles: refused for a vehicle without any
STEERS_TRAILERS = {"ArticTrailerSteer-v0", "ArticLaneChange-v0"}


def has_steerable_trailer_axle(name):
    v = load_vehicle(name)
    return any(a.steerable for u in v.units[1:] for a in u.axles)


def test_the_matrix_covers_every_built_in_vehicle():
    assert set(VEHICLES) == set(list_vehicles())
    assert [has_steerable_trailer_axle(v) for v in VEHICLES] == [True, True, True, True, False]


@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_env_runs_or_is_refused_with_a_reason(env_id, vehicle):
    refuse = env_id in STEERS_TRAILERS and not has_steerable_trailer_axle(vehicle)
    if refuse and env_id == "ArticLaneChange-v0" and not LaneChangeTask.requires_steerable_trailer_axles:
        pytest.xfail("lane_change.py declares requires_steerable_trailer_axles in the lane-change rewrite")
    if refuse:
        with pytest.raises(ValueError, match=rf"{env_id}.*{vehicle}.*has no steerable trailer axle"):
            gym.make(env_id, vehicle=vehicle)
        with pytest.raises(ValueError, match="has no steerable trailer axle"):
            gym.make_vec(env_id, num_envs=2, vehicle=vehicle)
        return
    env = gym.make(env_id, vehicle=vehicle)
    try:
        task = env.unwrapped.task
        assert task.vehicle.name == vehicle
        if env_id in STEERS_TRAILERS:  # one action per steerable trailer or dolly axle
            assert env.action_space.shape == (len(task.trailer_steer_axles),)
        env.action_space.seed(3)
        obs, info = env.reset(seed=11)
        assert env.observation_space.contains(obs)
        for _ in range(6):
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            assert np.isfinite(task.observe()).all()  # before the shell's clipping
            assert env.observation_space.contains(obs)
            assert np.isfinite(reward)
            if term or trunc:
                obs, info = env.reset()
    finally:
        env.close()


@pytest.mark.parametrize("env_id, vehicle", [("ArticTrailerSteer-v0", "a-triple"), ("ArticBrakeBend-v0", "car-trailer"),
                                             ("ArticSplitBrake-v0", "b-double"), ("ArticLaneChange-v0", "a-double")])
def test_gymnasium_check_env_on_other_vehicles(env_id, vehicle):
    env = gym.make(env_id, vehicle=vehicle)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("env_id", ["ArticTrailerSteer-v0", "ArticBrakeBend-v0"])
def test_vector_env_with_a_multi_trailer_vehicle(env_id):
    venv = gym.make_vec(env_id, num_envs=2, vehicle="a-triple")
    venv.action_space.seed(0)
    obs, _ = venv.reset(seed=5)
    for _ in range(3):
        obs, r, term, trunc, _ = venv.step(venv.action_space.sample())
        assert venv.observation_space.contains(obs) and np.isfinite(r).all()
    venv.close()
