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
