"""One frame per step and named observation blocks (issue 10, points 1 and 2).

- What an env observes and reports after a step is that of the state it returns: the lane error, heading error
  and route position of the driver's preview point, recomputed here from the returned state with a fresh
  whole-route projection, equal the observed ones (before issue 10 they were the previous state's).
- The driver's next command is the one derived from the returned state.
- The observation is declared once, as named blocks: sizes, slices, the docstring table and the controllers'
  de-normalisation derive from the declaration, and the layout is the one the shipped models were trained on
  (ArticTrailerSteer-v0's grew in issue 12; its shipped models are of the old layout until retrained).
"""
import dataclasses
import importlib
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import artic_env  # noqa: F401
from artic_env import dynamics as dyn
from artic_env.control.driver import Driver
from artic_env.control.stability import EBS, ESC
from artic_env.envs.brake_bend import BrakeBendTask
from artic_env.envs.frame import ObsBlock, block_size, observation_section, replace_block, size_formula
from artic_env.envs.lane_change import LaneChangeTask
from artic_env.envs.reverse import ReverseTask
from artic_env.envs.shells import OBS_LIMIT
from artic_env.envs.split_brake import SplitBrakeTask
from artic_env.envs.trailer_steer import TrailerSteerTask

TASKS = (BrakeBendTask, SplitBrakeTask, TrailerSteerTask, LaneChangeTask, ReverseTask)
DRIVER_STEERED = TASKS[:4]  # the driver steers the tractor (in ArticReverse-v0 the agent does)
VEHICLES = ("tractor-semitrailer", "b-double", "a-double", "a-triple", "car-trailer")
# observation sizes of the layout before issue 10 (counted by hand then; the shipped models use these), except
# ArticTrailerSteer-v0's: issue 12 added offtracking_rate, path_curvature (U - 1 each), law_steer (S) and
# max_offtracking (1) to its 13 / 20 / 26 / 39 (2U + 2C + S + 4, the shipped ArticTrailerSteer-v0 models' layout)
OLD_SIZES = {
    "ArticBrakeBend-v0": {"tractor-semitrailer": 19, "b-double": 23, "a-double": 27, "a-triple": 35, "car-trailer": 19},
    "ArticSplitBrake-v0": {"tractor-semitrailer": 21, "b-double": 32, "a-double": 39, "a-triple": 55, "car-trailer": 19},
    "ArticTrailerSteer-v0": {"tractor-semitrailer": 19, "b-double": 31, "a-double": 41, "a-triple": 63},
    "ArticLaneChange-v0": {"tractor-semitrailer": 15, "b-double": 23, "a-double": 30, "a-triple": 45},
    "ArticReverse-v0": {"tractor-semitrailer": 9, "b-double": 11, "a-double": 13, "a-triple": 17, "car-trailer": 9},
}
MODELS = Path(__file__).resolve().parents[1] / "agents" / "models"


def _f32(obs):
    """What the shells hand out."""
    return np.clip(obs, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)


def _fresh_projection(task, i):
    """Route projection of environment i's preview point, from the returned state alone: a new geometry pass
    and a whole-route search on its own Route (no hints). Also returns the state's row i."""
    st = task.state
    fa = dyn.geometry(st, task.params)["axle"][i, 0]
    psi = st.yaw[i, 0]
    pt = fa + task.driver.gains.preview_m * np.array([math.cos(psi), math.sin(psi)])
    return task.routes.routes[i].project(pt[None]), st.select([i])


@pytest.mark.parametrize("task_cls", TASKS)
def test_observed_lane_error_heading_error_and_route_position_are_those_of_the_returned_state(task_cls):
    n = 3
    task = task_cls(n)
    task.seed([7, 8, 9])
    task.reset_envs(np.arange(n))
    sl = task.obs_slices
    rng = np.random.default_rng(1)
    lag = 0.0  # how far the previous state's lateral error is from the new one (the test must be able to fail)
    for k in range(80):
        prev_lat = np.array([_fresh_projection(task, i)[0].lateral[0] for i in range(n)])
        obs, _, term, trunc, info = task.step(rng.uniform(-0.3, 0.3, (n, task.action_size)))
        for i in range(n):
            proj, st = _fresh_projection(task, i)
            f = task.frame
            assert info["lane_error_m"][i] == pytest.approx(proj.lateral[0], abs=1e-9)
            assert f.lane_error[i] == pytest.approx(proj.lateral[0], abs=1e-9)
            herr = (proj.heading[0] - st.yaw[0, 0] + math.pi) % (2 * math.pi) - math.pi
            assert f.heading_error[i] == pytest.approx(herr, abs=1e-9)
            assert f.front_s[i] == pytest.approx(proj.s[0] - task.driver.gains.preview_m, abs=1e-9)
            if "lane_error" in sl:  # the observed blocks, through their declared scale
                assert task.obs_value(obs[i:i + 1], "lane_error")[0, 0] == pytest.approx(proj.lateral[0], abs=1e-9)
                assert task.obs_value(obs[i:i + 1], "heading_error")[0, 0] == pytest.approx(herr, abs=1e-9)
            lag = max(lag, abs(prev_lat[i] - proj.lateral[0]))
        done = term | trunc
        if done.any():
            task.reset_envs(np.nonzero(done)[0])
    assert lag > 1e-3, "the lateral error hardly moved: the test would not see a one-step lag"


@pytest.mark.parametrize("task_cls", DRIVER_STEERED)
def test_the_drivers_next_command_is_derived_from_the_returned_state(task_cls):
    n = 2
    task = task_cls(n)
    task.seed([3, 4])
    task.reset_envs(np.arange(n))
    for _ in range(40):
        task.step(np.zeros((n, task.action_size)))
        # a separate driver, on the same routes, projecting the returned state from scratch
        fresh = Driver(task.routes, task.params, task.driver.gains)
        delta, _ = fresh.steer(task.state)
        np.testing.assert_allclose(task.frame.driver_steer, delta, rtol=0, atol=1e-12)
        inputs = task.apply_action(np.zeros((n, task.action_size)))
        if task_cls is not SplitBrakeTask:  # (SplitBrake's driver holds the wheel once braking)
            np.testing.assert_allclose(inputs.steer[:, task.steer_axles_tractor[0]], delta, rtol=0, atol=1e-12)


def test_frame_is_immutable_and_a_reset_leaves_the_old_frame_alone():
    task = BrakeBendTask(3)
    task.seed([1, 2, 3])
    task.reset_envs(np.arange(3))
    for _ in range(5):
        task.step(np.zeros((3, task.action_size)))
    f = task.frame
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.lane_error = np.zeros(3)
    for arr in (f.lane_error, f.offtracking, f.geo["cg"], f.preview.s, f.group_slip):
        with pytest.raises(ValueError):
            arr[...] = 0.0
    x_before, lat_before = f.state.pos.copy(), f.lane_error.copy()
    task.reset_envs([1])
    np.testing.assert_array_equal(f.state.pos, x_before)  # the reset wrote into a new state
    np.testing.assert_array_equal(f.lane_error, lat_before)
    g = task.frame
    assert g is not f and g.reset.tolist() == [False, True, False]
    np.testing.assert_array_equal(g.lane_error[[0, 2]], f.lane_error[[0, 2]])  # the others keep their frame


@pytest.mark.parametrize("env_id,kw", [("ArticBrakeBend-v0", {}), ("ArticTrailerSteer-v0", {"max_episode_steps": 25}),
                                       ("ArticLaneChange-v0", {"max_episode_steps": 30})])
def test_vector_env_with_partial_resets_steps_like_single_envs(env_id, kw):
    """Autoreset of some environments (their frames rebuilt, the others' kept with their search hints):
    environment i still observes exactly what a single env seeded s + i does, episode after episode."""
    n, s = 4, 50
    venv = gym.make_vec(env_id, num_envs=n, autoreset_mode="same_step", **kw)  # reset in the step that ends
    vobs, _ = venv.reset(seed=s)
    singles = [gym.make(env_id, **kw) for _ in range(n)]
    sobs = np.stack([e.reset(seed=s + i)[0] for i, e in enumerate(singles)])
    np.testing.assert_array_equal(vobs, sobs)
    resets = np.zeros(n, int)
    steps = 0
    while resets.min() < 2 and steps < 1200:
        a = np.zeros(venv.action_space.shape, np.float32)
        vobs, vr, vterm, vtrunc, _ = venv.step(a)
        steps += 1
        for i, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(a[i])
            assert (term, trunc) == (vterm[i], vtrunc[i])
            assert r == vr[i]
            if term or trunc:
                o, _ = e.reset()
                resets[i] += 1
            np.testing.assert_array_equal(vobs[i], o)
    assert resets.min() >= 2, resets


# -- named observation blocks --------------------------------------------------------------------------------
@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("task_cls", TASKS)
def test_observation_size_is_derived_from_the_blocks_and_unchanged(task_cls, vehicle):
    if vehicle not in OLD_SIZES[task_cls.env_id]:
        with pytest.raises(ValueError, match="no steerable trailer axle"):
            task_cls(1, vehicle=vehicle)
        return
    task = task_cls(2, vehicle=vehicle)
    dims = task.dims()
    sizes = [block_size(b.size, dims) for b in task_cls.observation_blocks]
    assert task.observation_size == sum(sizes) == OLD_SIZES[task_cls.env_id][vehicle]
    # the size formula in the dimensions gives the same number
    assert block_size(size_formula(task_cls.observation_blocks)[len("n = "):], dims) == task.observation_size
    # slices tile the observation in declaration order, and observe fills them
    sl = list(task.obs_slices.values())
    assert sl[0].start == 0 and sl[-1].stop == task.observation_size
    assert all(a.stop == b.start for a, b in zip(sl, sl[1:]))
    task.seed([0, 1])
    task.reset_envs([0, 1])
    assert task.observe().shape == (2, task.observation_size)
    env = gym.make(task_cls.env_id, vehicle=vehicle)
    assert env.observation_space.shape == (OLD_SIZES[task_cls.env_id][vehicle],)


@pytest.mark.parametrize("task_cls", TASKS)
def test_obs_value_undoes_each_blocks_scale(task_cls):
    task = task_cls(3)
    task.seed([5, 6, 7])
    task.reset_envs(np.arange(3))
    for _ in range(30):
        obs, *_ = task.step(np.random.default_rng(0).uniform(-0.5, 0.5, (3, task.action_size)))
    for b in task_cls.observation_blocks:
        raw = getattr(task.frame, b.source)
        raw = np.asarray(raw if b.index is None else raw[..., b.index], float).reshape(3, -1)
        got = task.obs_value(obs, b.name)
        inside = np.abs(obs[:, task.obs_slices[b.name]]) < (b.clip if b.clip is not None else np.inf)
        np.testing.assert_allclose(got[inside], raw[inside], rtol=1e-12, atol=1e-12, err_msg=b.name)


@pytest.mark.parametrize("task_cls", TASKS)
def test_docstring_has_the_generated_observation_section(task_cls):
    mod = importlib.import_module(task_cls.__module__)
    section = observation_section(task_cls)
    assert section in mod.__doc__, f"{task_cls.env_id}: regenerate with artic_env.envs.frame.print_sections():\n{section}"
    # and the docstring is what gymnasium shows
    env_cls = next(v for k, v in vars(mod).items() if k.endswith("VectorEnv") and v.__module__ == mod.__name__)
    assert section in env_cls.__doc__


def test_block_declarations_are_checked():
    with pytest.raises(ValueError, match="only integers"):
        ObsBlock("x", "U ** 2", "speed", 1.0, "", "")
    with pytest.raises(ValueError, match="positive"):
        ObsBlock("x", "1", "speed", 0.0, "m/s", "")
    assert block_size("2A + U - 1", {"A": 5, "U": 2}) == 11
    assert size_formula([ObsBlock("a", "U - 1", "x", 1.0, "", ""), ObsBlock("b", "2", "y", 1.0, "", ""),
                         ObsBlock("c", "2U", "z", 1.0, "", "")]) == "n = 3U + 1"

    class Twice(BrakeBendTask):
        observation_blocks = BrakeBendTask.observation_blocks + (BrakeBendTask.observation_blocks[0],)
    with pytest.raises(ValueError, match="declared twice"):
        Twice(1)

    class NoSuchField(BrakeBendTask):
        observation_blocks = replace_block(BrakeBendTask.observation_blocks, "yaw_rate", source="yaw_rates")
    with pytest.raises(ValueError, match="no field 'yaw_rates'"):
        NoSuchField(1)

    class WrongSize(BrakeBendTask):
        observation_blocks = replace_block(BrakeBendTask.observation_blocks, "yaw_rate", size="C")
    t = WrongSize(1)
    t.seed([0])
    t.reset_envs([0])
    with pytest.raises(ValueError, match="'yaw_rate' declares 1 entries"):
        t.observe()


def _rescaled(task_cls, **scales):
    blocks = task_cls.observation_blocks
    for name, change in scales.items():
        blocks = replace_block(blocks, name, **change)
    return type(f"Rescaled{task_cls.__name__}", (task_cls,), {"observation_blocks": blocks})


@pytest.mark.parametrize("task_cls,changes", [
    (BrakeBendTask, {"speed": {"scale": 30.0}, "yaw_rate": {"scale": 1.0}, "articulation": {"scale": 0.3},
                     "articulation_rate": {"scale": 0.8}, "lane_error": {"scale": 1.0},
                     "curvature_ahead": {"gain": 40.0}, "group_slip": {"scale": 2.0, "clip": 3.0}}),
    (SplitBrakeTask, {"speed": {"scale": 30.0}, "yaw_rate": {"scale": 1.0}, "lane_error": {"scale": 1.0},
                      "wheel_slip": {"scale": 2.0, "clip": 3.0}}),
])
def test_esc_and_ebs_read_blocks_with_their_declared_scale(task_cls, changes):
    """Change block scales: the observation changes, ESC's (and EBS's) actions do not. An ESC with the old
    hard-coded constants would act differently on the rescaled observation (checked)."""
    n = 8
    task = task_cls(n)
    other = _rescaled(task_cls, **changes)(n)
    task.seed(list(range(100, 100 + n)))
    task.reset_envs(np.arange(n))
    esc, esc_other, ebs, ebs_other = ESC(task), ESC(other), EBS(task), EBS(other)
    esc_naive = ESC(task)  # reads the rescaled observation as if it had the default layout's scales
    if task_cls is BrakeBendTask:
        assert esc.drive_groups == [1] and esc.trailer_groups == list(range(2, task.G))
    else:  # a brake per wheel: slip control and steer correction only
        assert esc.drive_groups == [] and esc.trailer_groups == []
    differs = naive_differs = 0
    for _ in range(150):
        obs, obs_other = _f32(task.observe()), _f32(other.observe(task.frame))
        differs += not np.allclose(obs, obs_other)
        a = esc(obs)
        np.testing.assert_allclose(esc_other(obs_other), a, rtol=0, atol=2e-5)
        np.testing.assert_allclose(ebs_other(obs_other), ebs(obs), rtol=0, atol=2e-5)
        naive_differs += not np.allclose(esc_naive(obs_other), a, atol=1e-3)
        _, _, term, trunc, _ = task.step(a)
        done = term | trunc
        if done.any():
            task.reset_envs(np.nonzero(done)[0])
            for c in (esc, esc_other, ebs, ebs_other, esc_naive):
                c.reset(done)
    assert differs > 100 and naive_differs > 50, (differs, naive_differs)


def test_esc_and_ebs_refuse_envs_without_brake_blocks():
    with pytest.raises(ValueError, match="brake groups"):
        EBS(LaneChangeTask(1))
    with pytest.raises(ValueError, match="brake groups"):
        ESC(TrailerSteerTask(1))


@pytest.mark.parametrize("zip_path", sorted(MODELS.glob("*.zip")), ids=lambda p: p.stem)
def test_shipped_models_match_the_observation_space(zip_path):
    import json
    import zipfile
    env_id = zip_path.stem.split("_")[0]
    spec = json.loads(zipfile.ZipFile(zip_path).read("data"))["observation_space"]
    shape = tuple(spec["_shape"])
    model = "spatial" if "spatial" in zip_path.stem else "yaw-roll"
    from artic_agents.evaluate import model_config
    kw = ((model_config(zip_path) or {}).get("run") or {}).get("env_kwargs") or {}  # trained with (vehicle=...)
    env = gym.make(env_id, **{"model": model, **kw})
    if env_id == "ArticTrailerSteer-v0" and shape == (13,) and env.observation_space.shape != shape:
        pytest.skip("shipped ArticTrailerSteer-v0 model of the layout before issue 12 (13 entries): retrained in "
                    "issue 12")
    assert env.observation_space.shape == shape
