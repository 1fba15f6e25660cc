"""Environment arguments: each is checked at ``gym.make`` against the domain declared beside its default
in ``configs/envs/<ID>.yaml`` (a table of bad values, each refused with a ValueError naming the argument,
the value and the domain), ``max_episode_steps`` reaches the task and its TimeLimit, and a seeded random
search over every env's arguments inside their domains (edges included) and random actions finds no
NaN, no infinite value and no exception in an episode."""
import os
import re

import gymnasium as gym
import numpy as np
import pytest

import artic_env  # noqa: F401
from artic_env.envs import ENV_IDS
from artic_env.envs.base import describe_domain, load_env_config
from artic_env.vehicles import CONFIG_DIR

BB, TS, SB, LC = "ArticBrakeBend-v0", "ArticTrailerSteer-v0", "ArticSplitBrake-v0", "ArticLaneChange-v0"

# (env, argument, bad value): each must be refused at make
BAD = [
    (TS, "dt", -0.05), (TS, "dt", 1.0), (SB, "dt", 0.0), (TS, "substeps", 0), (SB, "substeps", 2.5),
    (TS, "max_episode_steps", 0), (SB, "max_episode_steps", -5),
    (TS, "mu", [-0.9, -0.2]), (TS, "mu", [0.0, 0.9]), (SB, "mu", [0.0, 0.9]), (SB, "mu_low", [0.0, 0.3]),
    (TS, "approach_m", 0.0), (TS, "approach_m", 1e9), (TS, "exit_m", 1e9),
    (TS, "roundabout_radius_m", [0.0, 0.0]), (TS, "sbend_radius_m", [0.0, 30.0]), (TS, "pbs_radius_m", 0.0),
    (TS, "random_segments", 0), (TS, "routes", []), (TS, "routes", ["roundabout", "loop"]), (TS, "routes", "s-bend"),
    (TS, "speed_kmh", [15.0, 5.0]), (TS, "speed_kmh", [float("nan"), 5.0]), (TS, "jackknife_deg", 0.0),
    (SB, "lane_half_width_m", 0.0), (SB, "brake_ramp_s", 0.0), (SB, "split_mu_probability", -0.1),
    (SB, "split_mu_probability", 1.5), (SB, "imbalance", [-0.1, 0.2]), (SB, "brake_level", 0.0),
    (SB, "reward_failure", True), (SB, "speed_kmh", 80.0),
    # the cases on ArticBrakeBend-v0 and ArticLaneChange-v0
    (BB, "dt", -0.05), (BB, "dt", 1.0), (BB, "radius_m", [0.0, 0.0]), (BB, "mu", [-0.9, -0.2]),
    (BB, "mu", [0.0, 0.9]), (BB, "lane_half_width_m", 0.0), (BB, "soft_articulation_deg", 0.0),
    (BB, "brake_ramp_s", 0.0), (BB, "approach_m", 0.0), (BB, "approach_m", 1e9), (BB, "substeps", 0),
    (BB, "load_probabilities", [-0.5, 0.5, 1.0]), (BB, "load_fractions", [0.0, 1.5]), (BB, "trailer_brake_failure_probability", -0.1), (BB, "max_episode_steps", 0),
    (LC, "dt", -0.05), (LC, "path_peak_g", [0.0, 0.0]), (LC, "unladen_semitrailer_mass_kg", -1.0), (LC, "approach_m", 1e9), (LC, "mu", [0.0, 0.9]),
]


def _case(env_id, key, value):
    return pytest.param(env_id, key, value, id=f"{env_id}-{key}={value!r}")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_argument_declares_its_domain(env_id):
    cfg = load_env_config(env_id)
    missing = sorted(set(cfg["params"]) - set(cfg["domains"]) - {"vehicle"})
    assert not missing, f"configs/envs/{env_id}.yaml: no domain for {missing}"


@pytest.mark.parametrize("env_id,key,value", [_case(*c) for c in BAD])
def test_bad_argument_is_refused_at_make_naming_argument_value_and_domain(env_id, key, value):
    cfg = load_env_config(env_id)
    domain = describe_domain(cfg["params"][key], cfg["domains"].get(key))
    for make in (lambda: gym.make_vec(env_id, num_envs=2, **{key: value}),
                 lambda: gym.make(env_id, **{key: value})):
        with pytest.raises(ValueError) as e:
            make()
        msg = str(e.value)
        if key == "max_episode_steps" and "Expect" in msg:  # gym.make's TimeLimit refuses it first
            assert "max_episode_steps" in msg and str(value) in msg
            continue
        assert f"{env_id}: argument {key!r} = {value!r}" in msg and domain in msg, msg


def test_constraints_between_arguments_are_checked():
    with pytest.raises(ValueError, match=re.escape("dt=0.1, substeps=2 are not allowed together: dt / substeps")):
        gym.make(TS, dt=0.1, substeps=2)
    gym.make(TS, dt=0.1, substeps=10)  # a 0.01 s integration step: allowed
    with pytest.raises(ValueError, match="longest route fits the route buffer"):
        gym.make(TS, random_segments=8)  # 8 arcs of up to 60 m x 120 deg: too long for the buffer
    with pytest.raises(ValueError, match="longest route fits"):
        gym.make(TS, random_segments=3, random_radius_m=[12.0, 100.0], random_angle_deg=[20.0, 180.0])
    gym.make(TS, approach_m=100.0, exit_m=100.0, roundabout_radius_m=[20.0, 50.0], roundabout_sweep_deg=720.0)
    with pytest.raises(ValueError, match="one probability per load fraction"):
        gym.make(BB, load_fractions=[0.0, 1.0], load_probabilities=[0.2, 0.3, 0.5])
    with pytest.raises(ValueError, match="one probability per load fraction"):
        gym.make(BB, load_probabilities=[0.2, 0.2, 0.2])
    gym.make(BB, load_fractions=[1.0], load_probabilities=[1.0])  # laden only: allowed
    with pytest.raises(ValueError, match="normal, weak or failed"):
        gym.make(BB, trailer_brake_weak_probability=0.6, trailer_brake_failure_probability=0.5)


def test_defaults_are_checked_against_their_own_domains(tmp_path, monkeypatch):
    from artic_env.envs import base
    (tmp_path / "X-v0.yaml").write_text("params:\n  dt: {default: 0.5, range: [0.01, 0.1]}\n")
    monkeypatch.setattr(base, "ENV_CONFIG_DIR", tmp_path)
    with pytest.raises(ValueError, match=r"X-v0.yaml: the default breaks its own domain: .*'dt' = 0.5"):
        base.load_env_config("X-v0")
    (tmp_path / "Y-v0.yaml").write_text("params:\n  dt: {default: 0.05, ragne: [0.01, 0.1]}\n")
    with pytest.raises(ValueError, match=r"params.dt: .*unknown \['ragne'\]"):
        base.load_env_config("Y-v0")
    (tmp_path / "W-v0.yaml").write_text("params:\n  dt: {range: [0.01, 0.1]}\n  weights: {a: 1}\n")
    with pytest.raises(ValueError, match=r"params.dt: a mapping needs 'default'"):
        base.load_env_config("W-v0")
    (tmp_path / "V-v0.yaml").write_text("params:\n  weights: {a: 1}\n")  # a plain mapping value
    assert base.load_env_config("V-v0")["params"] == {"weights": {"a": 1}}
    (tmp_path / "Z-v0.yaml").write_text("params:\n  dt: 0.05\nconstraints:\n  - {check: \"__import__('os')\"}\n")
    with pytest.raises(ValueError, match="Call is not allowed|not allowed"):
        base.load_env_config("Z-v0")


def test_plain_old_keys_keep_the_type_checks():
    """A YAML key without a domain (the old ``key: value`` lines) keeps the type checks."""
    with pytest.raises(ValueError, match="'mu' = \\[0.9, 0.2\\].*low <= high"):
        gym.make(BB, mu=[0.9, 0.2])
    with pytest.raises(ValueError, match="'reward_speed' = 'fast'.*finite number"):
        gym.make(BB, reward_speed="fast")


@pytest.mark.parametrize("env_id", [TS, SB])
def test_max_episode_steps_reaches_the_task_and_the_time_limit(env_id):
    n = 7
    v = gym.make_vec(env_id, num_envs=2, max_episode_steps=n)
    assert v.unwrapped.task.max_steps == n
    v.reset(seed=0)
    for k in range(n):
        *_, term, trunc, _ = v.step(np.zeros(v.action_space.shape))
    assert (term | trunc).all() and trunc.any()
    e = gym.make(env_id, max_episode_steps=n)
    assert e.spec.max_episode_steps == n
    e.reset(seed=0)
    for k in range(n):
        *_, term, trunc, _ = e.step(np.zeros(e.action_space.shape))
    assert term or trunc
    # longer than the registered limit (the YAML's): the episode runs on past it
    long = int(load_env_config(env_id)["params"]["max_episode_steps"]) + 50
    e = gym.make(env_id, max_episode_steps=long, routes=["roundabout"], roundabout_sweep_deg=720.0,
                 speed_kmh=[2.0, 2.0]) if env_id == TS else gym.make(env_id, max_episode_steps=long, brake_at_m=[200.0, 200.0], speed_kmh=[10.0, 10.0])
    e.reset(seed=0)
    steps = 0
    while True:
        *_, term, trunc, _ = e.step(np.zeros(e.action_space.shape))
        steps += 1
        if term or trunc:
            break
    assert steps == long and trunc


# -- the random search -------------------------------------------------------------------------------
VEHICLES = sorted(p.stem for p in (CONFIG_DIR / "vehicles").glob("*.yaml"))
FUZZ_CONFIGS = int(os.environ.get("ARTIC_FUZZ_CONFIGS", "12"))  # per env; more: ARTIC_FUZZ_CONFIGS=200 (and -m slow)
FUZZ_STEPS = int(os.environ.get("ARTIC_FUZZ_STEPS", "120"))
FUZZ_ENVS = 6


def _pick(rng, lo, hi, whole):
    u = rng.random()
    if u < 0.2:
        x = lo
    elif u < 0.4:
        x = hi
    else:
        x = rng.uniform(lo, hi)
    return int(round(x)) if whole else float(x)


def sample_arguments(env_id: str, rng) -> dict:
    """Arguments inside their declared domains (each end of a range with probability 0.2); keys without
    a domain keep their default."""
    cfg = load_env_config(env_id)
    out = {}
    for key, dom in cfg["domains"].items():
        default = cfg["params"][key]
        if "choices" in dom:
            ch = list(dom["choices"])
            if isinstance(default, list):
                k = int(rng.integers(1, len(ch) + 1))
                out[key] = [ch[i] for i in rng.choice(len(ch), size=k, replace=False)]
            else:
                out[key] = ch[int(rng.integers(len(ch)))]
        elif "range" in dom:
            lo, hi = dom["range"]
            if isinstance(default, list) and len(default) != 2:
                continue  # a list of another length (e.g. load fractions with their probabilities): the default
            if isinstance(default, list):
                a, b = _pick(rng, lo, hi, False), _pick(rng, lo, hi, False)
                out[key] = [min(a, b), max(a, b)]
            elif key == "max_episode_steps":  # short and long episodes (log-uniform), both ends
                out[key] = int(np.clip(round(np.exp(rng.uniform(0.0, np.log(400.0)))), lo, hi))
            else:
                out[key] = _pick(rng, lo, hi, isinstance(default, int))
    return out


def _finite(x) -> bool:
    a = np.asarray(x)
    return a.dtype.kind not in "fc" or bool(np.isfinite(a).all())


def run_random_search(env_id: str, configs: int, steps: int, seed: int) -> int:
    """``configs`` accepted argument sets: each made as a native vector env of FUZZ_ENVS environments
    (NEXT_STEP autoreset, so episode ends and resets happen), stepped with random actions; returns
    the number of resets seen. Fails on any exception, NaN or infinite value after make."""
    rng = np.random.default_rng(seed)
    resets = 0
    done_configs = tries = 0
    while done_configs < configs:
        tries += 1
        assert tries < 50 * configs, f"{env_id}: too many refused samples"
        kw = sample_arguments(env_id, rng)
        kw["vehicle"] = VEHICLES[int(rng.integers(len(VEHICLES)))]
        kw["model"] = "spatial" if rng.random() < 0.15 else "yaw-roll"
        try:
            env = gym.make_vec(env_id, num_envs=FUZZ_ENVS, **kw)
        except ValueError as e:  # refused at make (constraints between arguments, vehicle unsuitable): fine
            assert "not allowed together" in str(e) or "vehicle" in str(e), f"{env_id} {kw}: {e}"
            continue
        done_configs += 1
        where = f"{env_id} arguments {kw}"
        try:
            obs, info = env.reset(seed=int(rng.integers(2 ** 31)))
            assert _finite(obs) and all(_finite(v) for v in info.values()), where
            for t in range(steps):
                kind = rng.random()
                shape = env.action_space.shape
                a = rng.uniform(-1, 1, shape) if kind < 0.6 else (
                    rng.choice([-1.0, 1.0], size=shape) if kind < 0.8 else np.zeros(shape))
                obs, r, term, trunc, info = env.step(a)
                assert _finite(obs) and _finite(r), f"{where}, step {t}: obs or reward not finite"
                bad = [k for k, v in info.items() if not _finite(v)]
                assert not bad, f"{where}, step {t}: info {bad} not finite"
                resets += int((term | trunc).sum())
        except AssertionError:
            raise
        except Exception as e:  # any exception in an episode of accepted arguments is a defect
            raise AssertionError(f"{where}: {type(e).__name__}: {e}") from e
    return resets


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_random_arguments_inside_their_domains_never_give_nan_or_exceptions(env_id):
    resets = run_random_search(env_id, FUZZ_CONFIGS, FUZZ_STEPS, seed=ENV_IDS.index(env_id))
    if load_env_config(env_id)["domains"]:
        assert resets > 0  # short episodes were drawn: resets inside the episode loop were exercised


@pytest.mark.slow
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_random_arguments_long_search(env_id):
    run_random_search(env_id, 150, 200, seed=1000 + ENV_IDS.index(env_id))
