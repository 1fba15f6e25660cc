"""Training and evaluation: smoke runs of PPO and SAC on both headline envs, the expected ordering of the
classical controllers, and a save-load round trip that reproduces actions."""
import json

import numpy as np
import pytest
import yaml

from artic_agents.evaluate import LearnedPolicy, evaluate, run
from artic_agents.train import train

TINY = {
    "ppo": {"n_envs": 4, "timesteps": 256, "n_steps": 32, "batch_size": 64, "n_epochs": 1, "eval_freq": 128,
            "eval_episodes": 2, "normalize": {"norm_obs": True, "norm_reward": True}},
    "sac": {"n_envs": 2, "timesteps": 200, "learning_starts": 50, "batch_size": 32, "buffer_size": 1000,
            "train_freq": 4, "gradient_steps": 1, "eval_freq": 100, "eval_episodes": 2,
            "normalize": {"norm_obs": True, "norm_reward": False}},
}


def tiny_config(tmp_path, env_id, algo):
    p = tmp_path / f"{algo}.yaml"
    p.write_text(yaml.safe_dump({env_id: TINY[algo]}))
    return p


@pytest.mark.parametrize("env_id", ["ArticBrakeBend-v0", "ArticTrailerSteer-v0"])
@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_smoke_training_writes_a_complete_run_folder(tmp_path, env_id, algo):
    out = train(env_id, algo, config=tiny_config(tmp_path, env_id, algo), seed=1, out=tmp_path / "run",
                progress=False, command="test")
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "command.txt", "monitor.csv", "train_summary.json"):
        assert (out / name).exists(), name
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["timesteps"] >= TINY[algo]["timesteps"]
    cfg = yaml.safe_load((out / "config.yaml").read_text())
    assert cfg["algo"] == algo and cfg["run"]["n_envs"] == TINY[algo]["n_envs"]


def test_resume_continues_the_step_count(tmp_path):
    cfg = tiny_config(tmp_path, "ArticBrakeBend-v0", "ppo")
    first = train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "a", progress=False)
    second = train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "b", resume=first, progress=False)
    s1 = json.loads((first / "train_summary.json").read_text())["timesteps"]
    s2 = json.loads((second / "train_summary.json").read_text())["timesteps"]
    assert s2 >= 2 * s1 - 1


def test_save_load_round_trip_reproduces_actions(tmp_path):
    import gymnasium as gym
    from stable_baselines3 import PPO
    out = train("ArticBrakeBend-v0", "ppo", config=tiny_config(tmp_path, "ArticBrakeBend-v0", "ppo"),
                out=tmp_path / "run", progress=False)
    env = gym.make_vec("ArticBrakeBend-v0", num_envs=5)
    obs, _ = env.reset(seed=3)
    pol = LearnedPolicy(out / "model.zip", env)
    model = PPO.load(str(out / "model.zip"))
    import pickle
    with open(out / "vecnormalize.pkl", "rb") as f:
        vn = pickle.load(f)
    expected, _ = model.predict(vn.normalize_obs(obs), deterministic=True)
    np.testing.assert_allclose(pol(obs), expected, rtol=0, atol=1e-6)


def test_classical_controllers_rank_as_expected(tmp_path):
    bb = {r["controller"]: r for r in run("ArticBrakeBend-v0", ["driver", "ebs"], 64, 2000)}
    assert bb["ebs"]["success_rate"] > bb["driver"]["success_rate"] + 0.3
    js = tmp_path / "ts.json"
    ts = run("ArticTrailerSteer-v0", ["unsteered", "path-following"], 16, 2000, json_path=js,
             plot_path=tmp_path / "ts.png")
    ts = {r["controller"]: r for r in ts}
    assert ts["path-following"]["max_offtracking_m"] < 0.5 * ts["unsteered"]["max_offtracking_m"]
    data = json.loads(js.read_text())
    for k in ("success_rate", "jackknife_rate", "rollover_rate", "mean_return", "max_offtracking_m",
              "max_articulation_deg", "stop_distance_m", "episodes", "seed"):
        assert k in data["controllers"]["unsteered"]
    assert (tmp_path / "ts.png").stat().st_size > 10000


def test_evaluate_is_reproducible_and_single_controller_json_is_flat(tmp_path):
    a, _ = evaluate("ArticBrakeBend-v0", "ebs", 8, 77)
    b, _ = evaluate("ArticBrakeBend-v0", "ebs", 8, 77)
    assert a == b
    js = tmp_path / "one.json"
    run("ArticBrakeBend-v0", ["driver"], 4, 5, json_path=js)
    assert json.loads(js.read_text())["controller"] == "driver"


def test_bad_controller_names_are_errors():
    from artic_env.cli import main
    assert main(["evaluate", "ArticBrakeBend-v0", "--controller", "magic", "--episodes", "2"]) == 2
    assert main(["evaluate", "ArticBrakeBend-v0", "--controller", "nope.zip", "--episodes", "2"]) == 2
