"""Gymnasium environments: API checks, vector = single, determinism, pickling, bad input, rendering."""
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import artic_env  # noqa: F401
from artic_env.envs import ENV_IDS
from artic_env.sb3 import make_vec_env


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check
    sb3_check(gym.make(env_id).unwrapped, warn=True)


def test_module_colon_id_makes_without_import():
    import subprocess
    import sys
    code = "import gymnasium as gym; e = gym.make('artic_env:ArticBrakeBend-v0'); print(e.reset(seed=0)[0].shape)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "(19,)" in r.stdout


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_registration_has_vector_entry_point_and_time_limit(env_id):
    spec = gym.spec(env_id)
    assert spec.vector_entry_point and spec.max_episode_steps
    venv = gym.make_vec(env_id, num_envs=3)
    assert isinstance(venv, gym.vector.VectorEnv) and venv.num_envs == 3
    assert type(venv).__name__.endswith("VectorEnv") and "Sync" not in type(venv).__name__
    assert venv.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP  # Gymnasium's default


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_i_steps_like_single_env_seeded_s_plus_i(env_id):
    n, s = 3, 123
    venv = gym.make_vec(env_id, num_envs=n)
    vobs, _ = venv.reset(seed=s)
    singles = [gym.make(env_id) for _ in range(n)]
    sobs = [e.reset(seed=s + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_allclose(vobs, np.stack(sobs), rtol=0, atol=1e-6)
    rng = np.random.default_rng(0)
    for _ in range(60):
        a = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        vobs, vr, vterm, vtrunc, _ = venv.step(a)
        for i, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(a[i])
            if vterm[i] or vtrunc[i]:
                assert term == vterm[i] and trunc == vtrunc[i]
                return
            np.testing.assert_allclose(vobs[i], o, rtol=0, atol=1e-6)
            assert r == pytest.approx(vr[i], abs=1e-9)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset_is_reproducible_and_seeds_differ(env_id):
    e = gym.make(env_id)
    a = e.reset(seed=7)[0]
    b = e.reset(seed=7)[0]
    c = e.reset(seed=8)[0]
    np.testing.assert_array_equal(a, b)
    for _ in range(20):  # nothing of an old episode leaks into the next
        e.step(e.action_space.sample())
    np.testing.assert_array_equal(e.reset(seed=7)[0], a)
    e1, e2 = gym.make(env_id), gym.make(env_id)
    e1.reset(seed=5), e2.reset(seed=5)
    for _ in range(20):
        act = e1.action_space.sample()
        np.testing.assert_array_equal(e1.step(act)[0], e2.step(act)[0])
    assert e1.unwrapped.task.ep != {} and (not np.array_equal(a, c) or env_id == "ArticLaneChange-v0")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pickle_round_trip_continues_identically(env_id):
    e = gym.make(env_id)
    e.reset(seed=3)
    for _ in range(5):
        e.step(np.zeros(e.action_space.shape, np.float32))
    e2 = pickle.loads(pickle.dumps(e))
    for _ in range(10):
        act = e.action_space.sample()
        np.testing.assert_array_equal(e.step(act)[0], e2.step(act)[0])


def test_bad_actions_and_keywords():
    e = gym.make("ArticBrakeBend-v0")
    e.reset(seed=0)
    with pytest.raises(ValueError, match="ArticBrakeBend-v0.*action index 2"):
        e.unwrapped.step(np.array([0.0, 0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match="action index 0"):
        e.unwrapped.step(np.array([np.inf, 0.0, 0.0, 0.0]))
    obs, *_ = e.unwrapped.step(np.array([5.0, -7.0, 3.0, 0.0]))  # clipped, not an error
    assert np.isfinite(obs).all()
    with pytest.raises(TypeError, match="radius_mm"):
        gym.make("ArticBrakeBend-v0", radius_mm=[100, 200])
    with pytest.raises(ValueError, match="mu"):
        gym.make("ArticBrakeBend-v0", mu=[0.9, 0.2])
    v = gym.make_vec("ArticBrakeBend-v0", num_envs=3)
    v.reset(seed=0)
    a = np.zeros((3, 4))
    a[1, 3] = np.nan
    with pytest.raises(ValueError, match="environment 1, action index 3"):
        v.step(a)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_info_keys(env_id):
    e = gym.make(env_id)
    e.reset(seed=1)
    _, _, _, _, info = e.step(np.zeros(e.action_space.shape, np.float32))
    for k in ("articulation_deg", "offtracking_m", "jackknife", "rollover", "lane_error_m", "speed_kmh", "ltr",
              "is_success"):
        assert k in info
    U = e.unwrapped.task.U
    assert np.shape(info["ltr"]) == (U,) and np.shape(info["offtracking_m"]) == (U - 1,)


def test_vehicle_argument_changes_action_space():
    a = gym.make("ArticTrailerSteer-v0", vehicle="a-triple")
    b = gym.make("ArticTrailerSteer-v0")
    assert a.action_space.shape != b.action_space.shape
    c = gym.make("ArticBrakeBend-v0", vehicle="b-double")
    assert c.action_space.shape == (1 + 2 + 2,)


def test_rgb_array_render_and_record_video(tmp_path):
    from gymnasium.wrappers import RecordVideo
    e = gym.make("ArticBrakeBend-v0", render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 5  # something is drawn
    e = RecordVideo(gym.make("ArticTrailerSteer-v0", render_mode="rgb_array"), str(tmp_path),
                    episode_trigger=lambda k: True, video_length=30)
    e.reset(seed=0)
    for _ in range(30):
        e.step(e.action_space.sample())
    e.close()
    assert list(tmp_path.glob("*.mp4"))


def test_sb3_vec_env_autoresets_in_the_same_step():
    v = make_vec_env("ArticBrakeBend-v0", 4, seed=0, max_episode_steps=25)
    obs = v.reset()
    assert obs.shape == (4, 19)
    for k in range(25):
        obs, r, done, infos = v.step(np.zeros((4, 4)))
    assert done.all()
    for i in range(4):
        assert infos[i]["TimeLimit.truncated"] or infos[i]["jackknife"] is not None
        assert infos[i]["terminal_observation"].shape == (19,)
        assert not np.array_equal(infos[i]["terminal_observation"], obs[i])  # obs is the new episode's
    assert sum(i["TimeLimit.truncated"] for i in infos) >= 1
