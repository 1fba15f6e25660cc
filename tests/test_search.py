"""The Optuna search of SB3 hyperparameters (agents/search.py, ``artic tune --backend sb3``): a short search
writes its outputs, samples inside the space, reports the best trial with the value its model scores again,
resumes into the same study; bad spaces and options are refused in one line."""
import csv
import json
import math

import pytest
import yaml

from artic_agents.evaluate import evaluate
from artic_agents.search import VALIDATION_SEED, load_space, objective_value, search
from artic_env.cli import main

ENV = "ArticBrakeBend-v0"
# tests/test_agents.py's tiny PPO, one periodic evaluation (reported to the pruner) per trial
TINY = {"n_envs": 4, "timesteps": 256, "n_steps": 32, "batch_size": 64, "n_epochs": 1, "eval_freq": 256,
        "eval_episodes": 2, "normalize": {"norm_obs": True, "norm_reward": True}, "learning_rate": 3.0e-4,
        "policy_kwargs": {"net_arch": [16, 16]}}
SPACE = {"default": {
    "objective": {"metric": "success_rate", "direction": "maximize", "episodes": 3},
    "learning_rate": {"low": 1.0e-4, "high": 1.0e-3, "log": True},
    "n_epochs": {"low": 1, "high": 2, "int": True},
    "clip_range": {"choices": [0.1, 0.2]},
    "net_arch": {"choices": {"tiny": [16, 16], "small": [32, 32]}},
    "reward_failure": {"low": -200.0, "high": -50.0},
}}


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("search")
    # the run settings in a default: section, the rest in the env's (as configs/agents/ppo.yaml has them)
    run_keys = ("n_envs", "eval_freq", "eval_episodes", "normalize")
    cfg = _write(d / "cfg.yaml", {"default": {k: TINY[k] for k in run_keys},
                                  ENV: {k: v for k, v in TINY.items() if k not in run_keys}})
    space = _write(d / "space.yaml", SPACE)
    search(ENV, "ppo", 2, space=space, config=cfg, out=d / "out", progress=False, command="test")
    return d


def _in_space(name, value):
    spec = SPACE["default"][name]
    if "choices" in spec:
        return value in spec["choices"]
    ok = spec["low"] <= value <= spec["high"]
    return ok and (not spec.get("int") or isinstance(value, int))


def test_a_search_writes_its_outputs_and_samples_inside_the_space(study_dir):
    out = study_dir / "out"
    for name in ("study.db", "trials.csv", "best.yaml", "best.json", "optimization_history.png", "command.txt"):
        assert (out / name).is_file(), name
    rows = list(csv.DictReader(open(out / "trials.csv")))
    assert [r["number"] for r in rows] == ["0", "1"] and all(r["state"] == "COMPLETE" for r in rows)
    for r in rows:
        assert float(r["wall_time_s"]) > 0 and int(r["timesteps"]) >= TINY["timesteps"]
    import optuna
    study = optuna.load_study(study_name=f"{ENV}_ppo", storage=f"sqlite:///{out / 'study.db'}")
    for t in study.trials:
        assert set(t.params) == set(SPACE["default"]) - {"objective"}
        assert all(_in_space(n, v) for n, v in t.params.items()), t.params
        assert t.intermediate_values, "the periodic evaluation was not reported to the pruner"
        # the trial folder is an artic train run of its own one-section config
        section = yaml.safe_load(open(f"{t.user_attrs['run']}/trial.yaml"))[ENV]
        assert section["learning_rate"] == t.params["learning_rate"]
        assert section["policy_kwargs"]["net_arch"] == SPACE["default"]["net_arch"]["choices"][t.params["net_arch"]]
        assert section["env_kwargs"]["reward_failure"] == t.params["reward_failure"]
        assert section["n_steps"] == TINY["n_steps"]  # not searched: the config's value
        assert row_value(rows, t.number) == t.value
    # a new study starts with the config's own values, where the space holds them
    base = study.trials[0]
    assert base.user_attrs.get("baseline") and base.params["learning_rate"] == 3.0e-4
    assert base.params["net_arch"] == "tiny" and base.params["n_epochs"] == 1
    # ... and says which searched parameters the config does not set (sampled, so not the config's values)
    from artic_agents.search import progress_line
    line = progress_line(study, base, 2, 1)
    assert "[the config's values; sampled, the config does not set them: clip_range, reward_failure]" in line, line
    assert "config" not in progress_line(study, study.trials[1], 2, 2)


def row_value(rows, number):
    return float(next(r["value"] for r in rows if r["number"] == str(number)))


def test_best_yaml_is_the_best_trial_and_its_value_is_what_the_model_scores(study_dir):
    import optuna
    out = study_dir / "out"
    study = optuna.load_study(study_name=f"{ENV}_ppo", storage=f"sqlite:///{out / 'study.db'}")
    best = study.best_trial
    assert best.value == max(t.value for t in study.trials)
    text = (out / "best.yaml").read_text()
    assert f"trial {best.number} of 2" in text and "success_rate" in text and f"seed {VALIDATION_SEED}" in text
    section = yaml.safe_load(text)[ENV]
    assert section["learning_rate"] == best.params["learning_rate"]
    assert section["n_epochs"] == best.params["n_epochs"] and section["clip_range"] == best.params["clip_range"]
    assert section["policy_kwargs"]["net_arch"] == SPACE["default"]["net_arch"]["choices"][best.params["net_arch"]]
    assert section["env_kwargs"]["reward_failure"] == best.params["reward_failure"]
    assert section["timesteps"] == TINY["timesteps"]  # the file's other settings stay
    info = json.loads((out / "best.json").read_text())
    assert info["trial"] == best.number and info["value"] == best.value
    # --config best.yaml trains with the best trial's settings, the default: section's included
    from artic_agents.train import load_hyperparameters
    trial = yaml.safe_load(open(f"{best.user_attrs['run']}/trial.yaml"))[ENV]
    again = load_hyperparameters(ENV, "ppo", out / "best.yaml")
    assert again["n_envs"] == TINY["n_envs"] and again["normalize"] == TINY["normalize"]
    assert {k: v for k, v in again.items() if k != "max_minutes"} == \
        {k: v for k, v in trial.items() if k != "max_minutes"}
    # scored again: the trial's model on the same validation episodes, validated on the config's env keywords
    res, _ = evaluate(ENV, f"{best.user_attrs['run']}/model.zip", 3, VALIDATION_SEED, {})
    assert res["success_rate"] == best.value


def test_resuming_adds_trials_to_the_same_study(study_dir):
    import optuna
    out = study_dir / "out"
    search(ENV, "ppo", 1, space=study_dir / "space.yaml", config=study_dir / "cfg.yaml", out=out, progress=False,
           seed=0)
    study = optuna.load_study(study_name=f"{ENV}_ppo", storage=f"sqlite:///{out / 'study.db'}")
    assert [t.number for t in study.trials] == [0, 1, 2]
    assert not study.trials[2].user_attrs.get("baseline")
    assert len(list(csv.DictReader(open(out / "trials.csv")))) == 3
    assert "of 3" in (out / "best.yaml").read_text()
    # another objective in the same folder would not compare
    other = {"default": {**SPACE["default"], "objective": {**SPACE["default"]["objective"], "episodes": 5}}}
    with pytest.raises(ValueError, match="objective"):
        search(ENV, "ppo", 1, space=_write(study_dir / "other.yaml", other), config=study_dir / "cfg.yaml", out=out,
               progress=False)


def test_the_objective_counts_failed_episodes_at_the_failure_value():
    rows = [{"failure": "none", "max_offtracking_m": 0.1, "success": True},
            {"failure": "jackknife", "max_offtracking_m": 0.02, "success": False},
            {"failure": "none", "max_offtracking_m": 0.4, "success": True}]
    obj = {"metric": "max_offtracking_m", "direction": "minimize", "episodes": 3}
    assert math.isclose(objective_value(rows, obj), (0.1 + 0.02 + 0.4) / 3)
    assert math.isclose(objective_value(rows, {**obj, "failure_value": 2.0}), (0.1 + 2.0 + 0.4) / 3)
    assert math.isclose(objective_value(rows, {**obj, "metric": "success_rate"}), 2 / 3)
    # the shipped trailer-steering space scores that way, minimised
    _, _, ts = load_space("ArticTrailerSteer-v0", "ppo")
    assert ts["metric"] == "max_offtracking_m" and ts["direction"] == "minimize" and ts["failure_value"] > 1.52


def test_every_env_has_a_valid_space_for_both_algorithms():
    from artic_env.envs import ENV_IDS
    for env_id in ENV_IDS:
        for algo in ("ppo", "sac"):
            params, places, _ = load_space(env_id, algo)
            assert params and places["net_arch"] == ("policy_kwargs", "net_arch")
    _, places, _ = load_space("ArticTrailerSteer-v0", "ppo")
    assert places["log_std_init"] == ("policy_kwargs", "log_std_init")


BAD = [
    ({"default": {"lr": {"low": 1e-4, "high": 1e-3}}}, "unknown parameter 'lr'"),
    ({"default": {"objective": SPACE["default"]["objective"]}}, "is empty"),
    ({"default": {"learning_rate": None}}, "is empty"),
    ({"default": {"gamma": {"low": 0.99, "high": 0.9}}}, "gamma: low must be below high"),
    ({"default": {"learning_rate": {"low": 0.0, "high": 1e-3, "log": True}}}, "a log scale needs low > 0"),
    ({"default": {"n_steps": {"choices": []}}}, "n_steps: choices must be a non-empty"),
    ({"default": {"net_arch": {"choices": [[64, 64], [128, 128]]}}}, "name such choices"),
    ({"default": {"gamma": {"low": 0.9}}}, "a range needs low and high"),
    ({"default": {"timesteps": {"choices": [1, 2]}}}, "'timesteps' cannot be searched"),
    ({"default": {"env_kwargs.nope": {"low": 1, "high": 2}}}, "'nope' is not a keyword of env_kwargs"),
    ({"default": {"gamma": {"choices": [0.9, 0.99]}, "objective": {"metric": "speed", "direction": "maximize",
                                                                 "episodes": 5}}}, "unknown metric 'speed'"),
    ({"default": {"gamma": {"choices": [0.9, 0.99]}, "objective": {"metric": "success_rate", "direction": "up",
                                                                 "episodes": 5}}}, "direction must be"),
]


@pytest.mark.parametrize("space, fragment", BAD, ids=[f for _, f in BAD])
def test_bad_spaces_are_refused(tmp_path, space, fragment):
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(")):
        load_space(ENV, "ppo", _write(tmp_path / "space.yaml", space))


def test_trials_below_one_are_refused(tmp_path):
    with pytest.raises(ValueError, match="--trials: must be >= 1"):
        search(ENV, "ppo", 0, out=tmp_path / "out")


CLI_BAD = [
    (["tune", ENV], "--trials: required"),
    (["tune", ENV, "--trials", "0"], "--trials: must be >= 1"),
    (["tune", ENV, "--trials", "2", "--trial-minutes", "0"], "--trial-minutes: must be > 0"),
    (["tune", ENV, "--backend", "sb3", "--samples", "2"], "--samples: the rllib backend's trial count"),
    (["tune", ENV, "--trials", "2", "--num-env-runners", "2"], "--num-env-runners: only with --backend rllib"),
    (["tune", ENV, "--trials", "2", "--space", "{t}/none.yaml"], "--space {t}/none.yaml: no such file"),
    (["tune", ENV, "--trials", "2", "--space", "{t}/bad.yaml"], "unknown parameter 'lr'"),
    (["tune", ENV, "--trials", "2", "--space", "{t}/empty.yaml"], "is empty"),
    (["tune", ENV, "--algo", "sac", "--samples", "2"], "the rllib backend of artic tune sweeps ppo only"),
    (["tune", ENV, "--samples", "2", "--trial-minutes", "2"], "--trial-minutes: only with --backend sb3"),
    (["tune", ENV, "--backend", "rllib"], "--samples: required with --backend rllib"),
]


@pytest.mark.parametrize("argv, fragment", CLI_BAD, ids=[" ".join(a[2:]) for a, _ in CLI_BAD])
def test_cli_errors_are_one_line(tmp_path, capsys, argv, fragment):
    _write(tmp_path / "bad.yaml", BAD[0][0])
    _write(tmp_path / "empty.yaml", {"default": {}})
    t = str(tmp_path)
    rc = main([a.replace("{t}", t) for a in argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("artic: error: "), err
    assert fragment.replace("{t}", t) in err[0]


def test_pruning_starts_at_the_second_evaluation_after_three_complete_trials():
    import optuna

    from artic_agents.search import PRUNE_AFTER_TRIALS, PRUNE_FROM_EVALUATION, make_pruner
    assert (PRUNE_AFTER_TRIALS, PRUNE_FROM_EVALUATION) == (3, 2)  # as the docs say
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    study = optuna.create_study(direction="maximize", pruner=make_pruner({"metric": "success_rate"}))
    for n in range(PRUNE_AFTER_TRIALS + 1):
        t = study.ask()
        t.report(0.0 if n == PRUNE_AFTER_TRIALS else 1.0, 1)  # evaluations are reported as steps 1, 2, ...
        if n < PRUNE_AFTER_TRIALS:
            assert not t.should_prune()  # too few complete trials
            t.report(1.0, 2)
            study.tell(t, 1.0)
    assert not t.should_prune()  # a bad first evaluation is not enough
    t.report(0.0, 2)
    assert t.should_prune()  # below the median at the second
    assert isinstance(make_pruner({"metric": "max_offtracking_m"}), optuna.pruners.NopPruner)
