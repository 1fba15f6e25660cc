"""The compiled episode logic (issue 10, point 5) gives the numbers of the numpy reference, bit for bit.

Every environment runs twice from the same seeds and random actions, once on the compiled path (the default)
and once with ``compiled=False`` (the batched numpy definition of each frame quantity, observation, reward and
termination), through several hundred steps with episodes ending at different times and partial resets. The
observations, rewards, flags, infos and every field of every frame (the state, geometry, route projections,
trail off-tracking, the task's own fields) must be identical in every bit; so must the native vector env
built on each path, in each of its autoreset modes.
"""
import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import artic_env  # noqa: F401
from artic_env.envs.brake_bend import BrakeBendTask
from artic_env.envs.lane_change import LaneChangeTask
from artic_env.envs.reverse import ReverseTask
from artic_env.envs.split_brake import SplitBrakeTask
from artic_env.envs.trailer_steer import TrailerSteerTask

N = 5
CASES = [  # (task, vehicle, steps, episode limit): limits short enough for several partial resets
    (BrakeBendTask, None, 300, 70), (BrakeBendTask, "a-triple", 120, 40), (BrakeBendTask, "car-trailer", 120, 40),
    (SplitBrakeTask, None, 200, 60), (SplitBrakeTask, "a-double", 100, 40),
    (TrailerSteerTask, None, 200, 60), (TrailerSteerTask, "b-double", 100, 40),
    (LaneChangeTask, None, 200, 60), (ReverseTask, None, 200, 60), (ReverseTask, "a-double", 100, 40),
]


def assert_identical(a, b, where):
    """Equal in every bit (NaN where NaN), of the same type, dtype and shape, recursively."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            assert_identical(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
        return
    if isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b), f"{where}: {a!r} != {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_identical(x, y, f"{where}[{i}]")
        return
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), f"{where}: keys {list(a)} != {list(b)}"
        for k in a:
            assert_identical(a[k], b[k], f"{where}[{k!r}]")
        return
    if a is None or isinstance(a, (bool, int, float, str)):
        assert type(a) is type(b) and (a == b or (a != a and b != b)), f"{where}: {a!r} != {b!r}"
        return
    assert isinstance(a, np.ndarray) and isinstance(b, np.ndarray), f"{where}: {type(a)} / {type(b)}"
    assert a.shape == b.shape and a.dtype == b.dtype, f"{where}: {a.shape} {a.dtype} != {b.shape} {b.dtype}"
    if a.dtype == object:
        for i, (x, y) in enumerate(zip(a.ravel(), b.ravel())):
            assert_identical(x, y, f"{where}[{i}]")
    elif a.dtype.kind == "f":
        bits = np.dtype(f"u{a.itemsize}")
        same = (a.view(bits) == b.view(bits)) | (np.isnan(a) & np.isnan(b))
        assert same.all(), f"{where}: {int((~same).sum())} entries differ, first at {np.argwhere(~same)[0].tolist()}: " \
                           f"{a[tuple(np.argwhere(~same)[0])]!r} != {b[tuple(np.argwhere(~same)[0])]!r}"
    else:
        np.testing.assert_array_equal(a, b, err_msg=where)


@pytest.mark.parametrize("task_cls,vehicle,steps,limit", CASES,
                         ids=[f"{c[0].env_id}-{c[1] or 'default'}" for c in CASES])
def test_compiled_task_equals_numpy_reference(task_cls, vehicle, steps, limit):
    kw = {"max_episode_steps": limit} | ({"vehicle": vehicle} if vehicle else {})
    ref, fast = task_cls(N, compiled=False, **kw), task_cls(N, **kw)
    assert fast.compiled and not ref.compiled
    for t in (ref, fast):
        t.seed(list(range(100, 100 + N)))
        t.reset_envs(np.arange(N))
    assert_identical(ref.frame, fast.frame, "first frame")
    assert_identical(ref.observe(), fast.observe(), "first observation")
    rng = np.random.default_rng(7)
    ends = 0
    for k in range(steps):
        a = rng.uniform(-1.2, 1.2, (N, ref.action_size))  # beyond the limits too: the task clips
        out_ref, out_fast = ref.step(a), fast.step(a)
        for name, x, y in zip(("observation", "reward", "terminated", "truncated", "info"), out_ref, out_fast):
            assert_identical(x, y, f"step {k}: {name}")
        assert_identical(ref.frame, fast.frame, f"step {k}: frame")
        done = out_ref[2] | out_ref[3]
        if done.any():
            ends += int(done.sum())
            idx = np.flatnonzero(done)
            ref.reset_envs(idx)
            fast.reset_envs(idx)
            assert_identical(ref.frame, fast.frame, f"step {k}: frame after resetting {idx.tolist()}")
            assert_identical(ref.observe(), fast.observe(), f"step {k}: observation after resetting {idx.tolist()}")
            for i in idx:
                assert_identical(ref.reset_info(int(i)), fast.reset_info(int(i)), f"step {k}: reset info {i}")
    assert ends >= N  # partial resets happened


@pytest.mark.parametrize("mode", list(AutoresetMode))
def test_compiled_vector_env_equals_numpy_reference(mode):
    envs = [gym.make_vec("ArticBrakeBend-v0", num_envs=4, vector_kwargs={"autoreset_mode": mode}, max_episode_steps=30,
                         compiled=c) for c in (False, True)]
    outs = [e.reset(seed=3) for e in envs]
    assert_identical(*outs, "reset")
    rng = np.random.default_rng(1)
    ends = 0
    for k in range(100):
        a = rng.uniform(-1, 1, envs[0].action_space.shape).astype(np.float32)
        outs = [e.step(a) for e in envs]
        for name, x, y in zip(("observation", "reward", "terminated", "truncated", "info"), *outs):
            assert_identical(x, y, f"{mode.name} step {k}: {name}")
        done = outs[0][2] | outs[0][3]
        ends += int(done.sum())
        if mode == AutoresetMode.DISABLED and done.any():
            outs = [e.reset(options={"reset_mask": done.copy()}) for e in envs]
            for name, x, y in zip(("observation", "info"), *outs):
                assert_identical(x, y, f"{mode.name} step {k}: reset {name}")
    assert ends >= 4


def test_compiled_argument_is_checked():
    with pytest.raises(ValueError, match="compiled must be true or false"):
        BrakeBendTask(2, compiled="yes")


ROUTES = [
    ([{"straight": {"length_m": 40.0}}, {"arc": {"radius_m": 200.0, "angle_deg": 90.0}}], dict(ds=0.5, tail_m=100.0, lead_m=80.0)),
    ([{"straight": {"length_m": 33.3}}, {"arc": {"radius_m": 12.5, "angle_deg": -450.0}}, {"straight": {"length_m": 7}}],
     dict(ds=0.25, tail_m=60.0, lead_m=0.0, start=(3, -2.5), heading=1.1)),
    ([{"arc": {"radius_m": 150.7, "angle_deg": 0.0}}, {"arc": {"radius_m": 31.0, "angle_deg": 12.3}},
      {"arc": {"radius_m": 31.0, "angle_deg": -12.3}}], dict(ds=0.5, tail_m=10.0, lead_m=20.2, heading=-3.0)),
    ([{"straight": {"length_m": 500.0}}], dict(ds=0.5, tail_m=100.0, lead_m=80.0)),
]


@pytest.mark.parametrize("segments,kw", ROUTES)
def test_compiled_route_sampling_equals_numpy_construction(segments, kw, monkeypatch):
    from artic_env import roads
    fast = roads.Route(segments, **kw)
    monkeypatch.setattr(roads, "_NUMPY_ROUTES", True)
    ref = roads.Route(segments, **kw)
    for name in ("xy", "heading", "curvature", "s", "end_xy", "length", "segment_start_s", "segments", "lead_m"):
        assert_identical(getattr(ref, name), getattr(fast, name), name)


def test_compiled_route_lookups_equal_numpy():
    """``Route.at`` of one distance (np.interp's arithmetic, compiled) and ``RouteBatch.set``'s padding."""
    from artic_env import roads
    rng = np.random.default_rng(0)
    for _ in range(300):  # np.interp at random points, at the samples and beyond the ends
        m = int(rng.integers(2, 40))
        xp = np.cumsum(rng.uniform(0.01, 2.0, m)) - rng.uniform(0.0, 20.0)
        fp = rng.standard_normal(m) * 10.0 ** rng.uniform(-3, 3)
        for x in [*rng.uniform(xp[0] - 1.0, xp[-1] + 1.0, 10), *xp, 0.0]:
            assert_identical(np.float64(np.interp(x, xp, fp)), np.float64(roads.interp_scalar(float(x), xp, fp)), "interp")
    route = roads.Route(*ROUTES[1][:1], **ROUTES[1][1])
    for s in (0.0, 13.37, -5.0, 1e9, -1e9):
        assert_identical(route.at(np.asarray(s)), route.at(float(s)), f"at({s})")
    batch = roads.RouteBatch([route, roads.Route(*ROUTES[0][:1], **ROUTES[0][1])], capacity=4000)
    k = route.xy.shape[0]
    extra = np.arange(1, batch.K - k + 1) * route.ds
    h = route.heading[-1]
    assert_identical(batch.xy[0, k:], route.xy[-1] + extra[:, None] * np.array([np.cos(h), np.sin(h)]), "padding xy")
    assert_identical(batch.s[0, k:], route.s[-1] + extra, "padding s")


def test_threads_give_the_same_numbers_and_are_checked(monkeypatch):
    """The opt-in multi-core kernel (``threads``) steps every environment as the one-thread kernel does."""
    from artic_env import dynamics as dyn
    one, two = BrakeBendTask(9, threads=1), BrakeBendTask(9, threads=2)
    assert (one.threads, two.threads) == (1, 2)
    for t in (one, two):
        t.seed(list(range(9)))
        t.reset_envs(np.arange(9))
    rng = np.random.default_rng(2)
    for k in range(40):
        a = rng.uniform(-1, 1, (9, one.action_size))
        for name, x, y in zip(("observation", "reward", "terminated", "truncated", "info"), one.step(a), two.step(a)):
            assert_identical(x, y, f"step {k}: {name}")
        assert_identical(one.state, two.state, f"step {k}: state")
    monkeypatch.setenv("ARTIC_THREADS", "2")
    assert BrakeBendTask(2).threads == 2 and dyn.resolve_threads() == 2
    for bad in ("0", "two", "1.5"):
        monkeypatch.setenv("ARTIC_THREADS", bad)
        with pytest.raises(ValueError, match="ARTIC_THREADS environment variable must be a whole number"):
            BrakeBendTask(2)
    monkeypatch.delenv("ARTIC_THREADS")
    with pytest.raises(ValueError, match="threads must be a whole number"):
        BrakeBendTask(2, threads=0)


def test_pruned_polyline_search_equals_the_full_one():
    """``kernels.closest_pruned`` skips segments that cannot be the closest: the same answer as
    ``roads.closest_on_polyline`` over the same window, on wiggly and looping polylines, near and far points."""
    from artic_env.envs.kernels import closest_pruned
    from artic_env.roads import closest_on_polyline
    rng = np.random.default_rng(3)
    for trial in range(200):
        K = int(rng.integers(3, 300))
        steps = rng.uniform(0.05, 1.0, (K, 1)) * np.stack([np.cos(np.cumsum(rng.normal(0, 0.5, K))),
                                                           np.sin(np.cumsum(rng.normal(0, 0.5, K)))], axis=1)
        xy = (np.cumsum(steps, axis=0) + rng.uniform(-1e3, 1e3, 2))[None]
        if trial % 7 == 0:
            xy[0, K // 2] = xy[0, K // 3]  # a repeated point (a zero-length chord)
        lmax = float(np.hypot(*np.diff(xy[0], axis=0).T).max()) * (1 + 1e-9) + 1e-9
        for _ in range(20):
            lo = int(rng.integers(0, K - 1))
            hi = int(rng.integers(lo + 1, K))
            p = xy[0, int(rng.integers(0, K))] + rng.normal(0, [0.01, 1.0, 30.0][int(rng.integers(3))], 2)
            assert_identical(closest_on_polyline(xy, 0, lo, hi, p[0], p[1]), closest_pruned(xy, 0, lo, hi, p[0], p[1], lmax),
                             f"trial {trial}, window {lo}..{hi}")


def test_sb3_infos_done_keeps_finished_environments_infos():
    """``make_vec_env(infos="done")``: the same observations, rewards and dones; finished environments get the full
    info (terminal observation, TimeLimit.truncated), the others an empty dict."""
    from artic_env.sb3 import make_vec_env
    full, lean = (make_vec_env("ArticBrakeBend-v0", 4, seed=1, infos=m, max_episode_steps=20) for m in ("all", "done"))
    assert_identical(full.reset(), lean.reset(), "reset")
    rng = np.random.default_rng(0)
    ends = 0
    for k in range(45):
        a = rng.uniform(-1, 1, (4, full.action_space.shape[0])).astype(np.float32)
        full.step_async(a)
        lean.step_async(a)
        (o1, r1, d1, i1), (o2, r2, d2, i2) = full.step_wait(), lean.step_wait()
        assert_identical((o1, r1, d1), (o2, r2, d2), f"step {k}")
        for i in range(4):
            if d1[i]:
                assert_identical(i1[i], i2[i], f"step {k} env {i}")
            else:
                assert i2[i] == {}, f"step {k} env {i}: {i2[i]}"
        ends += int(d1.sum())
    assert ends >= 4
    with pytest.raises(ValueError, match="infos must be one of"):
        make_vec_env("ArticBrakeBend-v0", 2, infos="some")


@pytest.mark.parametrize("compiled", [True, False])
def test_brake_bend_steering_effort_is_charged_as_documented(compiled):
    """``reward_steer`` subtracts w x (steer correction / its maximum)^2 per step (the action is clipped to
    +-1 first) and changes nothing else: same states, observations, flags, on both paths."""
    w = 0.3
    plain, charged = (BrakeBendTask(N, compiled=compiled, **kw) for kw in ({}, {"reward_steer": w}))
    for t in (plain, charged):
        t.seed(list(range(200, 200 + N)))
        t.reset_envs(np.arange(N))
    rng = np.random.default_rng(3)
    for k in range(40):
        a = rng.uniform(-1.5, 1.5, (N, plain.action_size))
        (o1, r1, te1, tr1, _), (o2, r2, te2, tr2, _) = plain.step(a), charged.step(a)
        assert_identical(o1, o2, f"step {k}: observation")
        assert_identical(te1, te2, f"step {k}: terminated")
        np.testing.assert_allclose(r1 - r2, w * np.clip(a[:, 0], -1, 1) ** 2, rtol=1e-12, atol=1e-12)
        if (te1 | tr1).any():
            break
