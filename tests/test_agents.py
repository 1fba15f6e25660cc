"""Training and evaluation: smoke runs of PPO and SAC on both headline envs, the expected ordering of the
classical controllers, and a save-load round trip that reproduces actions."""
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from artic_agents.evaluate import LearnedPolicy, evaluate, run
from artic_agents.train import aggregate_seeds, evaluation_count, task_episode_values, train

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
    # periodic evaluations as predicted (PPO: 2 rollouts of 32 steps, one every 128 // 4 = 32 steps; SAC: 100
    # steps of 2 envs, one every 50), no warning; the monitor file names the env
    hp = {k: v for k, v in TINY[algo].items() if k not in ("n_envs", "timesteps", "eval_freq")}
    n = evaluation_count(algo, TINY[algo]["timesteps"], TINY[algo]["n_envs"], TINY[algo]["eval_freq"], hp)
    assert n == 2 and summary["evaluations"] == n and summary["warnings"] == []
    assert json.loads((out / "monitor.csv").read_text().splitlines()[0][1:])["env_id"] == env_id


def test_resume_continues_the_step_count(tmp_path):
    cfg = tmp_path / "ppo.yaml"  # (episodes of 30 steps: both runs' monitors have rows)
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {**TINY["ppo"], "env_kwargs": {"max_episode_steps": 30}}}))
    first = train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "a", progress=False)
    second = train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "b", resume=first, progress=False,
                   max_minutes=5)
    run_cfg = yaml.safe_load((second / "config.yaml").read_text())["run"]  # the options in effect are recorded
    assert run_cfg["max_minutes"] == 5 and run_cfg["timesteps"] == TINY["ppo"]["timesteps"]
    s1 = json.loads((first / "train_summary.json").read_text())["timesteps"]
    s2 = json.loads((second / "train_summary.json").read_text())["timesteps"]
    assert s2 >= 2 * s1 - 1
    # shipping the resumed run counts both runs' training: wall time, the learning curve's episodes, the chain
    from artic_agents.ship import history, run_chain, ship
    assert run_chain(second) == [first, second]
    rows, done = history([first, second])
    n1 = len((first / "monitor.csv").read_text().splitlines()) - 2
    assert done[n1 - 1] <= s1 < done[n1] and done[-1] <= s2  # the second run's steps continue from the first's
    w1 = json.loads((first / "train_summary.json").read_text())["wall_time_s"]
    own = float((second / "monitor.csv").read_text().splitlines()[-1].split(",")[2])  # the second monitor's last t
    ship(second, dest=tmp_path / "models", name="m")
    summ = json.loads((tmp_path / "models" / "m_train_summary.json").read_text())
    assert summ["timesteps"] == s2 and summ["resumed_from"][0].startswith(f"a ({s1:,} steps")
    assert summ["wall_time_s"] == pytest.approx(w1 + own, abs=0.11)
    assert (tmp_path / "models" / "m_learning_curve.png").is_file()


def test_a_config_without_a_default_section_warns_about_the_run_settings_it_lacks(tmp_path):
    from artic_agents.train import load_hyperparameters
    p = tmp_path / "ppo.yaml"
    p.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {"learning_rate": 1e-4}}))
    with pytest.warns(UserWarning, match="eval_freq, n_envs, normalize take artic train's own defaults"):
        hp = load_hyperparameters("ArticBrakeBend-v0", "ppo", p)
    assert hp == {"learning_rate": 1e-4}
    p.write_text(yaml.safe_dump({"default": {"n_envs": 4}, "ArticBrakeBend-v0": {"learning_rate": 1e-4}}))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_hyperparameters("ArticBrakeBend-v0", "ppo", p) == {"n_envs": 4, "learning_rate": 1e-4}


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


def test_task_episode_values_are_the_final_infos_results():
    infos = [  # three ended episodes as the SB3 adapter reports them
        {"is_success": True, "failure": "none", "max_offtracking_m": 0.5, "max_articulation_deg": 3.0,
         "stop_distance_m": 60.0, "max_lateral_deviation_m": 0.4, "TimeLimit.truncated": False},
        {"is_success": False, "failure": "jackknife", "max_offtracking_m": 1.5, "max_articulation_deg": 31.0,
         "stop_distance_m": -1.0, "max_lateral_deviation_m": 1.0, "TimeLimit.truncated": False},
        {"is_success": False, "failure": "none", "max_offtracking_m": 1.0, "max_articulation_deg": 5.0,
         "stop_distance_m": -1.0, "max_lateral_deviation_m": float("nan"), "TimeLimit.truncated": True},
    ]
    v = task_episode_values(infos, ["jackknife", "plough_out"], ["max_lateral_deviation_m"])
    np.testing.assert_array_equal(v["task/success_rate"], [1, 0, 0])
    np.testing.assert_array_equal(v["task/failure_jackknife"], [0, 1, 0])
    np.testing.assert_array_equal(v["task/failure_plough_out"], [0, 0, 0])
    np.testing.assert_array_equal(v["task/stop_distance_m"], [60.0])  # successful stops only
    np.testing.assert_array_equal(v["task/max_lateral_deviation_m"], [0.4, 1.0])  # NaN left out
    assert v["task/max_offtracking_m"].mean() == 1.0
    # a task without info['failure']: jack-knife and rollover from the flags, a jack-knife only on termination
    flags = [{"is_success": False, "jackknife": True, "rollover": False, "max_offtracking_m": 0.1,
              "max_articulation_deg": 40.0, "TimeLimit.truncated": t} for t in (False, True)]
    v = task_episode_values(flags, ["jackknife", "rollover"], [])
    np.testing.assert_array_equal(v["task/failure_jackknife"], [1, 0])
    assert task_episode_values([], ["jackknife"], []) == {}


def test_ppo_training_says_when_the_steps_asked_for_are_not_whole_rollouts(tmp_path, capsys):
    """SB3's PPO trains whole rollouts (n_steps x n_envs): 200 steps with rollouts of 32 x 4 = 128 train 256, and
    artic train says so up front and in the summary, which records the 256 trained."""
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {**TINY["ppo"], "env_kwargs": {"max_episode_steps": 20}}}))
    out = train("ArticBrakeBend-v0", "ppo", config=cfg, timesteps=200, out=tmp_path / "run", progress=False)
    note = "--timesteps 200 is not a whole number of PPO rollouts (n_steps 32 x 4 envs = 128 steps): it trains 256 steps"
    assert f"artic train: note: {note}" in capsys.readouterr().err
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["timesteps"] == 256 and note in summary["warnings"]
    train("ArticBrakeBend-v0", "ppo", config=cfg, timesteps=256, out=tmp_path / "whole", progress=False)
    assert "whole number of PPO rollouts" not in capsys.readouterr().err


def test_training_logs_task_metrics_warns_when_no_evaluation_runs_and_evaluates_at_the_end(tmp_path, capsys):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {
        **TINY["ppo"], "eval_freq": 100_000, "final_eval_episodes": 3, "env_kwargs": {"max_episode_steps": 20}}}))
    out = train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "run", progress=False)
    err = capsys.readouterr().err
    assert "warning: --timesteps 256 is below the evaluation frequency" in err
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["evaluations"] == 0 and "below the evaluation frequency" in summary["warnings"][0]
    assert not (out / "best" / "best_model.zip").exists()
    fe = summary["final_eval"]
    assert fe["episodes"] == 3 and fe["seed"] == 50000 and "success_rate_ci95" in fe
    ea = EventAccumulator(str(next((out / "tb").rglob("events.out.tfevents*"))))
    ea.Reload()
    tags = set(ea.Tags()["scalars"])
    from artic_env.envs.brake_bend import BrakeBendTask
    want = {"task/success_rate", "task/max_offtracking_m", "task/max_articulation_deg",
            *(f"task/failure_{k}" for k in BrakeBendTask.failure_kinds),
            *(f"task/{k}" for k in BrakeBendTask.episode_metrics)}
    assert want <= tags, want - tags
    # 20-step episodes end by truncation: no success and no failure, and some off-tracking logged
    assert all(e.value == 0.0 for e in ea.Scalars("task/success_rate"))
    assert all(e.value > 0.0 for e in ea.Scalars("task/max_offtracking_m"))


def test_aggregate_of_seeds_iqm_interval_and_median():
    rows = [{"seed": s, "run": f"r{s}", "success_rate": v, "mean_return": 0.0}
            for s, v in zip((0, 1, 2, 3), (0.1, 0.6, 0.4, 0.9))]
    agg = aggregate_seeds(rows)
    assert agg["success_iqm"] == pytest.approx(0.5)  # the mean of the middle two, 0.4 and 0.6
    assert agg["median_seed"] == 2  # the lower of the two middle ones
    lo, hi = agg["success_iqm_ci95"]
    assert 0.1 <= lo < 0.5 < hi <= 0.9
    same = aggregate_seeds([dict(r, success_rate=0.8) for r in rows[:3]])
    assert same["success_iqm"] == pytest.approx(0.8) and same["success_iqm_ci95"] == pytest.approx([0.8, 0.8])


def test_train_seeds_from_the_command_line(tmp_path, capsys):
    from artic_env.cli import main
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {**TINY["ppo"], "env_kwargs": {"max_episode_steps": 20}}}))
    grp = tmp_path / "grp"
    assert main(["train", "ArticBrakeBend-v0", "--config", str(cfg), "--seeds", "3", "4", "--out", str(grp),
                 "--final-eval-episodes", "2", "--quiet"]) == 0
    data = json.loads((grp / "seeds_summary.json").read_text())
    assert [r["seed"] for r in data["runs"]] == [3, 4] and data["median_seed"] in (3, 4)
    for r in data["runs"]:
        run_dir = grp / r["run"]
        assert (run_dir / "model.zip").is_file()
        assert json.loads((run_dir / "train_summary.json").read_text())["seed"] == r["seed"]
        assert r["episodes"] == 2 and r["eval_seed"] == 50000
    assert data["success_iqm"] == pytest.approx(np.mean([r["success_rate"] for r in data["runs"]]))
    md = (grp / "seeds_summary.md").read_text()
    assert "| seed | run | success |" in md and "IQM" in md and "(median)" in md
    assert "IQM" in capsys.readouterr().out


def test_demonstrations_fill_the_replay_buffer_as_sb3_stores_its_own_transitions():
    """add_demonstrations stores what an independent rollout of the same controller on the same seeds sees:
    raw observations and rewards, actions rescaled to [-1, 1], the final observation (not the reset one) as
    the next observation of an episode's last step, and time-outs marked as truncations."""
    import gymnasium as gym
    from stable_baselines3 import SAC
    from stable_baselines3.common.vec_env import VecNormalize

    from artic_agents.evaluate import make
    from artic_agents.train import add_demonstrations, make_training_env
    kw = {"max_episode_steps": 15}
    venv = VecNormalize(make_training_env("ArticBrakeBend-v0", 2, 0, kw), norm_obs=True, norm_reward=False)
    model = SAC("MlpPolicy", venv, buffer_size=100, learning_starts=0, seed=0)
    summary = add_demonstrations(model, venv, "ArticBrakeBend-v0", kw, "ebs", 40, seed=123)
    assert summary["steps"] == 40 and summary["episodes"] == 2 * (20 // 15) and summary["seed"] == 123
    buf = model.replay_buffer
    assert buf.pos == 20 and not buf.full
    env = gym.make_vec("ArticBrakeBend-v0", num_envs=2,
                       vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}, **kw)
    ctrl = make("ebs", env)
    obs, _ = env.reset(seed=123)
    ctrl.reset()
    space = env.single_action_space
    for t in range(20):
        a = np.clip(np.asarray(ctrl(obs), np.float32), space.low, space.high)
        nobs, r, term, trunc, infos = env.step(a)
        np.testing.assert_allclose(buf.observations[t], obs, rtol=0, atol=1e-6)
        np.testing.assert_allclose(buf.actions[t], 2.0 * (a - space.low) / (space.high - space.low) - 1.0, atol=1e-6)
        np.testing.assert_allclose(buf.rewards[t], r, rtol=1e-6, atol=1e-6)
        done = term | trunc
        np.testing.assert_array_equal(buf.dones[t], done)
        np.testing.assert_array_equal(buf.timeouts[t], trunc & ~term)
        for i in range(2):
            want = infos["final_obs"][i] if done[i] else nobs[i]
            np.testing.assert_allclose(buf.next_observations[t, i], want, rtol=0, atol=1e-6)
        if done.any():
            ctrl.reset(done)
            assert t == 14 and not np.allclose(buf.next_observations[t], nobs)  # the reset obs is not stored
        obs = nobs
    # the observation statistics saw the demonstrations
    assert venv.obs_rms.count > 20



def test_demonstrations_are_refused_for_ppo(tmp_path):
    cfg = tmp_path / "ppo.yaml"
    cfg.write_text(yaml.safe_dump({"ArticBrakeBend-v0": {**TINY["ppo"],
                                                         "demonstrations": {"controller": "ebs", "steps": 8}}}))
    with pytest.raises(ValueError, match="only SAC"):
        train("ArticBrakeBend-v0", "ppo", config=cfg, out=tmp_path / "run", progress=False)


def test_train_set_overrides_env_keywords_and_checks_them_before_training(tmp_path, capsys):
    from artic_env.cli import main
    cfg = tiny_config(tmp_path, "ArticReverse-v0", "ppo")
    assert main(["train", "ArticReverse-v0", "--config", str(cfg), "--set", "vehicle=nope", "--out",
                 str(tmp_path / "bad"), "--quiet"]) == 2
    assert "--set: unknown vehicle 'nope'" in capsys.readouterr().err and not (tmp_path / "bad").exists()
    assert main(["train", "ArticReverse-v0", "--config", str(cfg), "--set", "vehicle=car-trailer", "--out",
                 str(tmp_path / "run"), "--quiet"]) == 0
    run_cfg = yaml.safe_load((tmp_path / "run" / "config.yaml").read_text())
    assert run_cfg["run"]["env_kwargs"] == {"vehicle": "car-trailer"}
    # the model was trained on the car and trailer: evaluating it on the default vehicle is refused
    with pytest.raises(ValueError, match="trained on vehicle 'car-trailer'"):
        evaluate("ArticReverse-v0", str(tmp_path / "run" / "model.zip"), episodes=2)


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_shipped_configs_have_a_section_for_every_env_that_the_algorithm_accepts(algo):
    """configs/agents/{ppo,sac}.yaml load for every registered env (a section that is only comments would be
    null and make the whole file unreadable), and every key is a run key or an argument of the SB3 class."""
    import inspect

    from stable_baselines3 import PPO, SAC

    from artic_agents.train import RUN_KEYS, load_hyperparameters
    from artic_env.envs import ENV_IDS
    accepted = set(inspect.signature((PPO if algo == "ppo" else SAC).__init__).parameters) | RUN_KEYS
    data = yaml.safe_load(open(Path(__file__).parents[1] / "configs" / "agents" / f"{algo}.yaml"))
    for env_id in ENV_IDS:
        assert isinstance(data.get(env_id), dict), f"{algo}.yaml: no mapping for {env_id}"
        hp = load_hyperparameters(env_id, algo)
        assert set(hp) <= accepted, (env_id, set(hp) - accepted)
        assert hp["timesteps"] > 0 and hp["n_envs"] >= 1


def test_steering_activity_measures_the_steer_correction_and_the_fold():
    """agents/steering.py (the weave diagnostic of docs/training.md): EBS never steers; a constant correction of
    half the maximum measures 0.5 before and during braking, all of it steady, and rocks the combination more than EBS
    does; a correction flipping sign every step changes sign 20 times a second with no steady part (10 with a step of
    no correction between); one that follows the bend's curvature steers into the bend in every episode, its
    opposite in none."""
    import gymnasium as gym
    import numpy as np

    import artic_env  # noqa: F401
    from artic_agents.steering import steering_activity
    slice_curv = gym.make("ArticBrakeBend-v0").unwrapped.task.obs_slices["curvature_ahead"]

    def half_left(obs):
        a = np.zeros((obs.shape[0], 4), np.float32)
        a[:, 0] = 0.5
        return a
    flip = np.array([0.5])

    def weave(obs):  # half left, half right, step by step
        flip[0] = -flip[0]
        a = np.zeros((obs.shape[0], 4), np.float32)
        a[:, 0] = flip[0]
        return a

    def into_bend(obs):  # a fifth of the maximum towards the curvature the driver sees ahead (left +)
        a = np.zeros((obs.shape[0], 4), np.float32)
        a[:, 0] = 0.2 * np.sign(obs[:, slice_curv].sum(axis=1))
        return a
    ebs = steering_activity("ebs", episodes=6, seed=50000)
    assert ebs["steer_cruise"] == 0.0 and ebs["steer_braking"] == 0.0 and ebs["steer_steady"] == 0.0
    assert ebs["sign_changes_per_s"] == 0.0
    const = steering_activity(half_left, episodes=6, seed=50000)
    assert const["steer_cruise"] == pytest.approx(0.5) and const["steer_braking"] == pytest.approx(0.5)
    assert const["steer_steady"] == pytest.approx(0.5) and const["sign_changes_per_s"] == 0.0
    assert const["articulation_deg"] > ebs["articulation_deg"] > 0
    w = steering_activity(weave, episodes=6, seed=50000)  # one change per step of 0.05 s
    assert w["steer_cruise"] == pytest.approx(0.5) and w["steer_steady"] < 0.05
    assert w["sign_changes_per_s"] == pytest.approx(20.0)
    b = steering_activity(into_bend, episodes=6, seed=50000)
    assert b["into_bend"] == 1.0 and 0.0 < b["steer_steady"] <= 0.2 + 1e-6
    out = steering_activity(lambda obs: -into_bend(obs), episodes=6, seed=50000)
    assert out["into_bend"] == 0.0

    phase = [0]

    def weave_dead_band(obs):  # +, 0, -, 0, ...: two sign changes every four steps
        phase[0] = (phase[0] + 1) % 4
        a = np.zeros((obs.shape[0], 4), np.float32)
        a[:, 0] = (0.5, 0.0, -0.5, 0.0)[phase[0]]
        return a
    assert steering_activity(weave_dead_band, episodes=6, seed=50000)["sign_changes_per_s"] == pytest.approx(10.0, rel=0.05)  # less the ends of each run of steps
