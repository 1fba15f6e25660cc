"""The Ray backend (issue 15): nothing of the default install imports Ray; RLlib env runners step the
native vector env with the autoreset rule RLlib expects; the configs/agents hyperparameters reach RLlib
under its names; a local Ray with 2 env runners trains a few thousand steps and its checkpoint evaluates
as a controller; a Tune sweep reports the success metric per trial.

``make test`` installs the ray extra, so in CI (``CI`` set) a missing Ray fails these tests instead of
skipping them."""
import json
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import artic_env  # noqa: F401
from artic_agents.rllib import PPO_NAMES, SB3_PPO_DEFAULTS, make_vector_env, translate
from artic_agents.train import RUN_KEYS, load_hyperparameters

REPO = Path(__file__).resolve().parent.parent

try:
    import ray  # noqa: F401
    HAVE_RAY = True
except ImportError:
    if os.environ.get("CI"):
        raise  # make test installs the ray extra: its tests must run in CI, not skip
    HAVE_RAY = False
needs_ray = pytest.mark.skipif(not HAVE_RAY, reason="the ray extra is not installed")


def test_default_install_never_imports_ray():
    """Importing the package, its agents (train, evaluate, even artic_agents.rllib) and running
    ``artic list`` and ``artic train --help`` leave Ray unimported (it is installed here when the extra is)."""
    code = "\n".join([
        "import sys",
        "import artic_env, artic_agents.train, artic_agents.evaluate, artic_agents.rllib",
        "from artic_env.cli import main",
        "rc = [main(['list'])]",
        "try:",
        "    main(['train', '--help'])",
        "except SystemExit as e:",
        "    rc.append(e.code)",
        "print(rc, sorted(m for m in sys.modules if m == 'ray' or m.startswith('ray.')))"])
    r = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=300,
                       env={**os.environ, "PYTHONPATH": str(REPO)})
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip().splitlines()[-1] == "[0, 0] []"


def test_the_env_runner_env_is_the_native_vector_env_with_next_step_autoreset_and_disjoint_seeds():
    env = make_vector_env({"env_id": "ArticBrakeBend-v0", "num_envs": 3, "env_kwargs": {"max_episode_steps": 5}})
    assert type(env.unwrapped).__name__ == "ArticBrakeBendVectorEnv" and env.num_envs == 3
    assert env.unwrapped.autoreset_mode == gym.vector.AutoresetMode.NEXT_STEP
    obs, _ = env.reset(seed=2)
    ref = gym.make_vec("ArticBrakeBend-v0", num_envs=6)
    ref_obs, _ = ref.reset(seed=[6, 7, 8, 9, 10, 11])  # runner seeds 2 and 3: environments 6..8 and 9..11
    np.testing.assert_array_equal(obs, ref_obs[:3])
    assert not np.array_equal(obs, ref_obs[3:])
    # NEXT_STEP: the step after the 5th (truncating) one returns the reset observation with reward 0
    a = np.zeros((3, env.single_action_space.shape[0]), np.float32)
    for _ in range(4):
        *_, trunc, _ = env.step(a)
        assert not trunc.any()
    _, _, _, trunc, _ = env.step(a)
    assert trunc.all()
    obs2, r, term, trunc, _ = env.step(a)
    assert not (term | trunc).any() and np.all(r == 0)
    env2 = make_vector_env({"env_id": "ArticBrakeBend-v0", "num_envs": 3})
    first, _ = env2.reset(seed=2)
    np.testing.assert_array_equal(first, obs)  # the same seeds draw the same first episodes


def test_hyperparameters_reach_rllib_under_its_names():
    hp = load_hyperparameters("ArticReverse-v0", "ppo")
    hp = {k: v for k, v in hp.items() if k not in RUN_KEYS}
    training, model, untranslated = translate(hp)
    assert training["lr"] == hp["learning_rate"] == 3.0e-4
    assert training["gamma"] == 0.995  # the env section overrides the default one
    assert training["lambda_"] == hp["gae_lambda"] and training["clip_param"] == hp["clip_range"]
    assert training["num_epochs"] == hp["n_epochs"] and training["minibatch_size"] == hp["batch_size"]
    assert training["entropy_coeff"] == hp["ent_coef"]
    assert model["fcnet_hiddens"] == [128, 128] and model["fcnet_activation"] == "tanh"
    # SB3's own defaults where RLlib's differ: no KL term, value loss 0.5, gradient norm 0.5, no value clipping
    assert {k: training[k] for k in SB3_PPO_DEFAULTS} == SB3_PPO_DEFAULTS
    assert untranslated == []
    t2, _, _ = translate({"vf_coef": 0.7, "max_grad_norm": 1.5, "target_kl": 0.02})
    assert t2["vf_loss_coeff"] == 0.7 and t2["grad_clip"] == 1.5
    _, _, un = translate({"target_kl": 0.02})
    assert un == ["target_kl"]
    assert set(PPO_NAMES) <= set(load_hyperparameters("ArticBrakeBend-v0", "ppo")) | {"vf_coef", "max_grad_norm"}


@needs_ray
def test_the_extra_installs_everything_ray_rllib_requires_but_its_gymnasium_pin():
    """The ray extra lists ray[rllib]'s requirements itself (that extra pins an older gymnasium): each one
    but gymnasium is installed in a version it accepts, so an update of Ray within the extra's range that
    adds one fails here."""
    from importlib.metadata import PackageNotFoundError, requires, version

    from packaging.requirements import Requirement
    missing = []
    for line in requires("ray"):
        req = Requirement(line)
        if req.name == "gymnasium" or req.marker is None or not req.marker.evaluate({"extra": "rllib"}):
            continue
        try:
            if not req.specifier.contains(version(req.name), prereleases=True):
                missing.append(f"{req} (have {version(req.name)})")
        except PackageNotFoundError:
            missing.append(str(req))
    assert not missing, f"add to the ray extra in pyproject.toml: {missing}"


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray for the tests of this module (3 logical CPUs: the driver and 2 env runners)."""
    from artic_agents.rllib import init_ray
    ray_mod, started = init_ray(None, 3)
    yield ray_mod
    if started:
        ray_mod.shutdown()


TINY = {"n_envs": 16, "n_steps": 64, "batch_size": 256, "n_epochs": 2, "policy_kwargs": {"net_arch": [32, 32]},
        "normalize": {"norm_obs": True}, "env_kwargs": {"max_episode_steps": 25}}


@needs_ray
def test_two_env_runners_train_and_the_checkpoint_evaluates(local_ray, tmp_path):
    """A few thousand steps on 2 env runners of 8 environments each; the run folder as the issue lists it;
    every episode lasts at most the 25 steps set (an autoreset step counted as a step would make it 26);
    the checkpoint acts like RLlib's own inference path and scores as a controller of artic evaluate."""
    from artic_agents.evaluate import evaluate
    from artic_agents.rllib import RLlibPolicy, train
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": TINY}))
    out = train("ArticBrakeBend-v0", config=cfg, timesteps=2500, seed=1, out=tmp_path / "run", num_env_runners=2,
                envs_per_runner=8, progress=False, command="test")
    for name in ("checkpoint", "config.yaml", "command.txt", "train_summary.json", "learning_curve.csv",
                 "learning_curve.png"):
        assert (out / name).exists(), name
    s = json.loads((out / "train_summary.json").read_text())
    assert s["timesteps"] >= 2500 and s["num_env_runners"] == 2 and s["envs_per_runner"] == 8
    assert s["steps_per_s"] == pytest.approx(s["timesteps"] / s["wall_time_s"], rel=0.05)
    assert s["env_runner_envs"] == ["ArticBrakeBendVectorEnv x 8"] * 2
    c = yaml.safe_load((out / "config.yaml").read_text())
    assert c["backend"] == "rllib" and c["rllib"]["training"]["train_batch_size_per_learner"] == 64 * 2 * 8
    import csv
    rows = list(csv.DictReader(open(out / "learning_curve.csv")))
    assert len(rows) == s["iterations"] >= 2
    assert int(rows[-1]["episodes"]) >= 2500 // 25 - 16  # truncated every 25 steps (or sooner)
    assert 1 <= float(rows[-1]["episode_len_mean"]) <= float(rows[-1]["episode_len_max"]) == 25

    env = gym.make_vec("ArticBrakeBend-v0", num_envs=6)
    obs, _ = env.reset(seed=5)
    pol = RLlibPolicy(out, env)
    mean, std, clip, eps = pol.filter
    assert clip == 10.0 and not np.allclose(std, 1.0)  # the runners' statistics reached the checkpoint
    # RLlib's own filter object and action distribution, from the same checkpoint
    import torch
    from ray.rllib.connectors.connector_pipeline_v2 import ConnectorPipelineV2
    pipe = ConnectorPipelineV2.from_checkpoint(str(out / "checkpoint" / "env_runner" / "env_to_module_connector"))
    (flt,) = [c for c in pipe.connectors if type(c).__name__ == "MeanStdFilter"]
    (f,) = flt._filters.values()
    o = f(obs, update=False)
    with torch.no_grad():
        logits = pol.module.forward_inference({"obs": torch.as_tensor(o)})["action_dist_inputs"].numpy()
    k = env.single_action_space.shape[0]
    np.testing.assert_allclose(pol(obs), np.clip(logits[:, :k], -1, 1), rtol=1e-5, atol=1e-6)

    res, _ = evaluate("ArticBrakeBend-v0", str(out), episodes=4, seed=0)
    assert res["controller"] == "run" and res["episodes"] == 4 and 0 <= res["success_rate"] <= 1
    assert np.isfinite(res["mean_return"])


@needs_ray
def test_tune_sweep_reports_the_success_rate_of_every_trial(local_ray, tmp_path):
    from artic_agents.rllib import tune_ppo
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {**TINY, "n_steps": 32}}))
    space = tmp_path / "space.yaml"
    space.write_text(yaml.safe_dump({"default": {"learning_rate": {"grid": [1.0e-4, 1.0e-3]}}}))
    s = tune_ppo("ArticBrakeBend-v0", 1, space=space, config=cfg, timesteps=100, out=tmp_path / "sweep",
                 num_env_runners=0, envs_per_runner=4, command="test")
    assert sorted(t["values"]["learning_rate"] for t in s["trials"]) == [1.0e-4, 1.0e-3]
    for t in s["trials"]:
        assert t["timesteps"] >= 100 and t["success_rate"] is not None and 0 <= t["success_rate"] <= 1
    assert s["best"] in s["trials"]
    assert json.loads((tmp_path / "sweep" / "tune_summary.json").read_text())["metric"] == "env_runners/is_success"
