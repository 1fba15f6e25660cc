"""The native vector env under Gymnasium's three autoreset modes: each gives what N single environments
give under ``SyncVectorEnv`` with the same mode (observations, rewards, flags and infos, across episode
ends), and Gymnasium's vector wrappers work on it exactly as on the ``SyncVectorEnv``."""
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from gymnasium.wrappers import vector as vw

import artic_env  # noqa: F401
from artic_env.envs import ENV_IDS

N = 3
STEPS = 70
LIMIT = 25  # short episodes: several truncations (and the envs' own terminations) within STEPS


def make_pair(env_id, mode, **kw):
    native = gym.make_vec(env_id, num_envs=N, vector_kwargs={"autoreset_mode": mode}, max_episode_steps=LIMIT, **kw)
    sync = gym.make_vec(env_id, num_envs=N, vectorization_mode="sync", vector_kwargs={"autoreset_mode": mode},
                        max_episode_steps=LIMIT, **kw)
    assert "Sync" not in type(native).__name__ and isinstance(sync, gym.vector.SyncVectorEnv)
    return native, sync


def assert_same_value(a, b, where):
    if isinstance(a, dict) or isinstance(b, dict):
        assert isinstance(a, dict) and isinstance(b, dict), where
        assert set(a) == set(b), f"{where}: keys {sorted(set(a) ^ set(b))} differ"
        for k in a:
            assert_same_value(a[k], b[k], f"{where}[{k!r}]")
        return
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, f"{where}: shapes {a.shape} and {b.shape}"
    if a.dtype == object or b.dtype == object:
        for i, (x, y) in enumerate(zip(a.ravel(), b.ravel())):
            if x is None or y is None or isinstance(x, str) or isinstance(y, str):
                assert x == y, f"{where}[{i}]: {x!r} != {y!r}"
            else:
                np.testing.assert_allclose(np.asarray(x, float), np.asarray(y, float), rtol=0, atol=1e-6,
                                           err_msg=f"{where}[{i}]")
    else:
        np.testing.assert_allclose(a.astype(float), b.astype(float), rtol=0, atol=1e-6, err_msg=where)


def same_step_expected(sync_infos, done):
    """SyncVectorEnv's SAME_STEP infos in the native layout: a finished environment's top-level info is
    its last step's (``final_info``), not the new episode's reset info."""
    if not done.any():
        return sync_infos
    fi = sync_infos["final_info"]
    out = {k: v for k, v in sync_infos.items() if k.startswith("final") or k.startswith("_final")}
    for k in fi:
        if k.startswith("_"):
            continue
        top, mask = sync_infos.get(k), sync_infos.get(f"_{k}")
        arr = np.array(fi[k], copy=True)
        m = fi[f"_{k}"].copy()
        if top is not None:
            keep = mask & ~done
            arr[keep] = np.asarray(top)[keep]
            m |= keep
        out[k], out[f"_{k}"] = arr, m
    return out


@pytest.mark.parametrize("mode", list(AutoresetMode))
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_native_vector_env_equals_sync_vector_env_of_single_envs(env_id, mode):
    native, sync = make_pair(env_id, mode)
    assert native.metadata["autoreset_mode"] == mode == sync.metadata["autoreset_mode"]
    o1, i1 = native.reset(seed=11)
    o2, i2 = sync.reset(seed=11)
    np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-6)
    assert_same_value(i1, i2, "reset info")
    rng = np.random.default_rng(5)
    ends = resets = 0
    for t in range(STEPS):
        a = rng.uniform(-1, 1, native.action_space.shape).astype(np.float32)
        o1, r1, te1, tr1, i1 = native.step(a)
        o2, r2, te2, tr2, i2 = sync.step(a)
        where = f"{env_id} {mode.name} step {t}"
        np.testing.assert_array_equal(te1, te2, err_msg=where)
        np.testing.assert_array_equal(tr1, tr2, err_msg=where)
        np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-6, err_msg=where)
        np.testing.assert_allclose(r1, r2, rtol=0, atol=1e-6, err_msg=where)
        done = te1 | tr1
        assert_same_value(i1, same_step_expected(i2, done) if mode == AutoresetMode.SAME_STEP else i2, where)
        ends += int(done.sum())
        if mode == AutoresetMode.DISABLED and done.any():
            o1, i1 = native.reset(options={"reset_mask": done.copy()})
            o2, i2 = sync.reset(options={"reset_mask": done.copy()})
            np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-6, err_msg=where)
            assert_same_value(i1, i2, where + " reset_mask")
            resets += 1
    assert ends >= N  # every environment went through at least one episode end
    assert mode != AutoresetMode.DISABLED or resets >= 1


def test_modes_by_name_and_default_and_refusals():
    v = gym.make_vec("ArticSplitBrake-v0", num_envs=2)
    assert v.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP  # Gymnasium's default
    for name, mode in (("next_step", AutoresetMode.NEXT_STEP), ("SAME_STEP", AutoresetMode.SAME_STEP),
                       ("Disabled", AutoresetMode.DISABLED)):
        assert gym.make_vec("ArticSplitBrake-v0", num_envs=2, autoreset_mode=name).metadata["autoreset_mode"] == mode
        assert gym.make_vec("ArticSplitBrake-v0", num_envs=2,
                            vector_kwargs={"autoreset_mode": name}).metadata["autoreset_mode"] == mode
    # per instance: one env's mode does not change another's or the class's
    assert gym.make_vec("ArticSplitBrake-v0", num_envs=2).metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    with pytest.raises(ValueError, match="autoreset_mode must be one of"):
        gym.make_vec("ArticSplitBrake-v0", num_envs=2, autoreset_mode="sometimes")
    with pytest.raises(gym.error.Error, match="copy"):  # other vector kwargs stay Gymnasium's to refuse
        gym.make_vec("ArticSplitBrake-v0", num_envs=2, vector_kwargs={"autoreset_mode": "next_step", "copy": False})


def test_disabled_refuses_to_step_a_finished_env_and_next_step_ignores_its_action():
    v = gym.make_vec("ArticBrakeBend-v0", num_envs=2, autoreset_mode="disabled", max_episode_steps=3)
    v.reset(seed=0)
    for _ in range(3):
        *_, trunc, _ = v.step(np.zeros((2, 4)))
    assert trunc.all()
    with pytest.raises(RuntimeError, match=r"environments \[0, 1\].*reset_mask"):
        v.step(np.zeros((2, 4)))
    v = gym.make_vec("ArticBrakeBend-v0", num_envs=2, max_episode_steps=3)
    first, _ = v.reset(seed=0)
    for _ in range(3):
        v.step(np.zeros((2, 4)))
    a = np.zeros((2, 4))
    a[1, 2] = np.nan  # the action of an environment being reset is ignored
    obs, r, term, trunc, info = v.step(a)
    np.testing.assert_array_equal(r, 0.0)
    assert not (term | trunc).any()
    assert info["_speed_kmh"].all() and "_articulation_deg" not in info  # reset infos only


def _wrappers():
    return {
        "NormalizeObservation": vw.NormalizeObservation,
        "NormalizeReward": vw.NormalizeReward,
        "RecordEpisodeStatistics": vw.RecordEpisodeStatistics,
        "FlattenObservation": vw.FlattenObservation,
        "ClipAction": vw.ClipAction,
        "RescaleAction": lambda e: vw.RescaleAction(e, min_action=-2.0, max_action=2.0),
    }


@pytest.mark.parametrize("mode", list(AutoresetMode))
@pytest.mark.parametrize("wrapper", list(_wrappers()))
def test_gymnasium_vector_wrappers_work_as_on_sync(wrapper, mode):
    """Where Gymnasium's wrapper accepts the mode on a SyncVectorEnv, it accepts it on the native env and
    gives the same results across episode ends; where it refuses the mode, it refuses it on both."""
    wrap = _wrappers()[wrapper]
    native, sync = make_pair("ArticBrakeBend-v0", mode)
    try:
        ws = wrap(sync)
    except (ValueError, AssertionError) as e:
        with pytest.raises(type(e)):
            wrap(native)
        return
    wn = wrap(native)
    np.testing.assert_allclose(wn.reset(seed=3)[0], ws.reset(seed=3)[0], rtol=0, atol=1e-5)
    rng = np.random.default_rng(0)
    episodes = 0
    for t in range(2 * LIMIT + 5):
        a = rng.uniform(-2.5, 2.5, wn.action_space.shape).astype(np.float32)
        o1, r1, te1, tr1, i1 = wn.step(a)
        o2, r2, te2, tr2, i2 = ws.step(a)
        np.testing.assert_array_equal(te1 | tr1, te2 | tr2)
        np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-5, err_msg=f"{wrapper} step {t}")
        np.testing.assert_allclose(r1, r2, rtol=0, atol=1e-5, err_msg=f"{wrapper} step {t}")
        assert np.isfinite(o1).all() and np.isfinite(r1).all()
        if "episode" in i2:
            ep1, ep2 = dict(i1["episode"]), dict(i2["episode"])
            ep1.pop("t"), ep2.pop("t")  # wall time
            assert_same_value(ep1, ep2, "episode statistics")
            episodes += int(i2["_episode"].sum())
        if mode == AutoresetMode.DISABLED and (te1 | tr1).any():
            m = (te1 | tr1).copy()
            wn.reset(options={"reset_mask": m.copy()})
            ws.reset(options={"reset_mask": m.copy()})
    if wrapper == "RecordEpisodeStatistics":
        assert episodes >= N


def test_sb3_adapter_keeps_same_step():
    from artic_env.sb3 import make_vec_env
    v = make_vec_env("ArticTrailerSteer-v0", 2, seed=0, max_episode_steps=5)
    v.reset()
    for _ in range(5):
        obs, r, done, infos = v.step(np.zeros((2, v.action_space.shape[0])))
    assert done.all() and all(i["TimeLimit.truncated"] for i in infos)
    assert all(not np.array_equal(i["terminal_observation"], o) for i, o in zip(infos, obs))
