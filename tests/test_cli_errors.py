"""Everything a user can type that is wrong gets one line ``artic: error: ...`` naming the argument and a
non-zero exit status, never a traceback (issue 11); ``--debug`` shows the traceback."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from artic_env.cli import main
from artic_env.scenarios import load_scenario, parse_set

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture
def files(tmp_path):
    (tmp_path / "a-file.txt").write_text("not a folder\n")
    (tmp_path / "binary.yaml").write_bytes(bytes(range(256)) * 4)
    (tmp_path / "params-number.yaml").write_text("name: x\nparams: 5\nroute: [{straight: {length_m: 10}}]\n")
    (tmp_path / "route-number.yaml").write_text("name: x\nparams: {}\nroute: 5\n")
    (tmp_path / "route-no-segments.yaml").write_text("name: x\nparams: {}\nroute: {heading_deg: 3}\n")
    (tmp_path / "a-list.yaml").write_text("- 1\n- 2\n")
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n")
    (tmp_path / "out").mkdir()
    (tmp_path / "space-n-steps.yaml").write_text("default: {n_steps: {choice: [64, 128]}}\n")
    (tmp_path / "space-normal.yaml").write_text("default: {learning_rate: {normal: [0.0003, 0.0001]}}\n")
    models = REPO / "agents" / "models"
    shutil.copy(models / "ArticBrakeBend-v0_ppo.zip", tmp_path / "m.zip")
    (tmp_path / "m_vecnormalize.pkl").write_bytes(b"\x80\x04corrupt")
    (tmp_path / "not-a-model.zip").write_text("text")
    return tmp_path


SIM = ["simulate", "circle", "--quiet", "--set", "duration_s=1"]
EVAL = ["evaluate", "ArticBrakeBend-v0", "--episodes", "2"]

# (argv with {t} for the temporary folder, a fragment the one-line message must contain)
CASES = [
    # output paths, checked before the run
    (SIM + ["--csv", "{t}/a-file.txt/o.csv"], "--csv {t}/a-file.txt/o.csv: {t}/a-file.txt is a file"),
    (SIM + ["--csv", "{t}/out"], "--csv {t}/out: is a folder"),
    (SIM + ["--csv", "/proc/artic-no-such/o.csv"], "--csv /proc/artic-no-such/o.csv: cannot create the folder"),
    (SIM + ["--summary", "{t}/out"], "--summary {t}/out: is a folder"),
    (SIM + ["--summary", "{t}/a-file.txt/s.json"], "--summary"),
    (SIM + ["--plot", "{t}/a-file.txt/p.png"], "--plot"),
    (SIM + ["--plot", "/proc/artic-no-such/p.png"], "--plot /proc/artic-no-such/p.png: cannot create"),
    (SIM + ["--plot", "{t}/p.xyz"], "unknown image format '.xyz'"),
    (SIM + ["--plot", "{t}/p"], "unknown image format '(no extension)'"),
    # vehicle and scenario files
    (SIM + ["--vehicle", str(REPO / "configs" / "vehicles") + "/"], "is a folder, not a vehicle file"),
    (SIM + ["--vehicle", "{t}/binary.yaml"], "binary.yaml: not a vehicle file"),
    (SIM + ["--vehicle", "{t}/a-list.yaml"], "a-list.yaml: (top): expected a mapping"),
    (SIM + ["--vehicle", "{t}/missing.yaml"], "missing.yaml: no such vehicle file"),
    (SIM + ["--vehicle", "spaceship"], "unknown vehicle 'spaceship'"),
    (["simulate", "{t}/binary.yaml", "--quiet"], "binary.yaml: not a scenario file"),
    (["simulate", "{t}/broken.yaml", "--quiet"], "broken.yaml: not valid YAML"),
    (["simulate", "{t}/params-number.yaml", "--quiet"], "params: expected a mapping"),
    (["simulate", "{t}/route-number.yaml", "--quiet"], "route"),
    (["simulate", "{t}/route-no-segments.yaml", "--quiet"], "route"),
    (["simulate", "{t}/a-list.yaml", "--quiet"], "expected a mapping"),
    (["simulate", "{t}", "--quiet"], "is a folder, not a scenario file"),
    # --set
    (SIM + ["--set", "brake_factors.unit9_axle0R=0.5"], "brake_factors.unit9_axle0R: no such wheel"),
    (SIM + ["--set", "brake_factors.front=0.5"], "brake_factors.front: not a wheel name"),
    (SIM + ["--set", "brake_factors.unit0_axle0R=2"], "brake_factors.unit0_axle0R: must be a number within 0..1"),
    (SIM + ["--set", "initial_speed_kmh=fast"], "initial_speed_kmh: expected a finite number"),
    (SIM + ["--set", "brake_start_s=soon"], "brake_start_s: expected a finite number"),
    (SIM + ["--set", "dt=[1,"], "--set dt=[1,: the value is not valid YAML"),
    (SIM + ["--set", "dt"], "--set expects KEY=VALUE"),
    (SIM + ["--set", "=3"], "--set expects KEY=VALUE"),
    (SIM + ["--set", "radius_m=1e9"], "route: 1.88e+10 m long; at most"),
    (SIM + ["--set", "radius_m=1000000000"], "route: 1.88e+10 m long; at most"),
    (SIM + ["--set", "duration_s=1e9"], "duration_s / dt"),
    (SIM + ["--set", "substeps=100000000"], "substeps: must be an integer within"),
    (SIM + ["--set", "speed_kmh=fast"], "speed_kmh: expected a finite number"),
    (SIM + ["--set", "radius=3"], "unknown scenario parameter 'radius'"),
    (SIM + ["--set", "vehicle.units.9.mass_kg=1"], "units.9: no such list index"),
    (SIM + ["--set", "vehicle.units.1.mass_kg=heavy"], "units[1].mass_kg: expected a number"),
    (SIM + ["--set", "vehicle=[1, 2]"], "vehicle: expected"),
    (SIM + ["--set", "model=rigid"], "model: must be one of"),
    # evaluate
    (["evaluate", "ArticNope-v0", "--controller", "driver"], "unknown environment 'ArticNope-v0'"),
    (EVAL + ["--controller", "magic"], "--controller 'magic': unknown"),
    (EVAL + ["--controller", "{t}/nope.zip"], "nope.zip: no such model file"),
    (EVAL + ["--controller", "{t}/not-a-model.zip"], "not an SB3 model zip"),
    (EVAL + ["--controller", "{t}/m.zip"], "m_vecnormalize.pkl beside it cannot be read"),
    (EVAL + ["--controller", "path-following"], "--controller path-following steers the trailer axles (3 actions"),
    (EVAL + ["--set", "vehicle=car-trailer", "--controller", "ArticBrakeBend-v0_ppo"],
     "the model was trained on vehicle 'tractor-semitrailer', the environment runs 'car-trailer'"),
    (["evaluate", "ArticReverse-v0", "--episodes", "2", "--controller", "ArticReverse-v0_ppo-b-double"],
     "trained on vehicle 'b-double', the environment runs 'tractor-semitrailer': add --set vehicle=b-double"),
    (EVAL + ["--controller", "ebs", "--episodes", "0"], "--episodes: must be within"),
    (EVAL + ["--controller", "ebs", "--episodes", "100000000"], "--episodes: must be within"),
    (EVAL + ["--controller", "ebs", "--seed", "-1"], "--seed: must be >= 0"),
    (EVAL + ["--controller", "ebs", "--json", "{t}/out"], "--json {t}/out: is a folder"),
    (EVAL + ["--controller", "ebs", "--plot", "{t}/e.xyz"], "unknown image format"),
    (EVAL + ["--controller", "ebs", "--set", "colour=red"], "colour"),
    (["evaluate", "ArticTrailerSteer-v0", "--episodes", "2", "--controller", "ebs"], "--controller ebs: ebs needs"),
    (EVAL + ["--controller", "ebs", "--label", "a", "--label", "b"], "--label: 2 label(s) for 1 --controller(s)"),
    (EVAL + ["--controller", "ebs", "--controller", "driver", "--label", "a", "--label", "a"],
     "--label: 'a' given more than once"),
    (EVAL + ["--controller", "ebs", "--csv", "{t}/out"], "--csv {t}/out: is a folder"),
    (EVAL + ["--controller", "ebs", "--compare", "{t}/c.xyz"], "--compare {t}/c.xyz: unknown image format"),
    # train
    (["train", "ArticNope-v0"], "unknown environment 'ArticNope-v0'"),
    (["train", "ArticBrakeBend-v0", "--config", "{t}/none.yaml"], "--config {t}/none.yaml: no such file"),
    (["train", "ArticBrakeBend-v0", "--config", "{t}/a-list.yaml"], "a-list.yaml: expected a mapping of environment ids"),
    (["train", "ArticBrakeBend-v0", "--timesteps", "0"], "--timesteps: must be >= 1"),
    (["train", "ArticBrakeBend-v0", "--max-minutes", "-1"], "--max-minutes: must be > 0"),
    (["train", "ArticBrakeBend-v0", "--resume", "{t}/out"], "--resume {t}/out: no model.zip"),
    (["train", "ArticBrakeBend-v0", "--out", "{t}/a-file.txt"], "--out {t}/a-file.txt: is a file"),
    (["train", "ArticBrakeBend-v0", "--seed", "1", "--seeds", "2", "3"], "--seed and --seeds: give one of them"),
    (["train", "ArticBrakeBend-v0", "--seeds", "2", "2"], "--seeds: seed 2 given more than once"),
    (["train", "ArticBrakeBend-v0", "--seeds", "0", "--resume", "{t}/out"], "--seeds and --resume"),
    (["train", "ArticBrakeBend-v0", "--seeds", "0", "-1"], "--seeds: must be >= 0"),
    (["train", "ArticBrakeBend-v0", "--seeds", "0", "--final-eval-episodes", "0"], "--final-eval-episodes:"),
    (["train", "ArticBrakeBend-v0", "--final-eval-episodes", "-3"], "--final-eval-episodes: must be within"),
    # train --backend rllib and tune (checked before Ray is imported)
    (["train", "ArticBrakeBend-v0", "--num-env-runners", "2"], "--num-env-runners: only with --backend rllib"),
    (["train", "ArticBrakeBend-v0", "--address", "auto"], "--address: only with --backend rllib"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--algo", "sac"], "--backend rllib: trains ppo only"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--num-env-runners", "-1"], "--num-env-runners: must be >= 0"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--envs-per-runner", "0"], "--envs-per-runner: must be >= 1"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--address", "nowhere"], "--address nowhere: give ray://"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--resume", "{t}/out"], "--resume: not available"),
    (["train", "ArticBrakeBend-v0", "--backend", "rllib", "--timesteps", "0"], "--timesteps: must be >= 1"),
    (["tune", "ArticNope-v0", "--samples", "2"], "unknown environment 'ArticNope-v0'"),
    (["tune", "ArticBrakeBend-v0", "--samples", "0"], "--samples: must be >= 1"),
    (["tune", "ArticBrakeBend-v0", "--samples", "2", "--max-concurrent", "0"], "--max-concurrent: must be >= 1"),
    (["tune", "ArticBrakeBend-v0", "--samples", "2", "--space", "{t}/none.yaml"], "--space {t}/none.yaml: no such file"),
    (["tune", "ArticBrakeBend-v0", "--samples", "2", "--space", "{t}/space-n-steps.yaml"], "n_steps cannot be swept"),
    (["tune", "ArticBrakeBend-v0", "--samples", "2", "--space", "{t}/space-normal.yaml"],
     "learning_rate must be one of {uniform|loguniform|choice|randint|grid"),
    (EVAL + ["--controller", "{t}/out"], "a folder without checkpoint/"),
    # describe
    (["describe", "spaceship"], "unknown vehicle 'spaceship'"),
    (["describe", "{t}/binary.yaml"], "not a vehicle file"),
    (["describe", "car-trailer", "--unladen"], "--unladen: car-trailer has no unladen data"),
    (["describe", "car-trailer", "--json", "{t}/out"], "--json {t}/out: is a folder"),
    (["describe", "car-trailer", "--plot", "{t}/d.xyz"], "unknown image format"),
]


@pytest.mark.parametrize("argv, fragment", CASES, ids=[" ".join(a[:2] + a[-2:]) for a, _ in CASES])
def test_bad_input_is_one_line_naming_the_argument(files, capsys, argv, fragment):
    t = str(files)
    rc = main([a.replace("{t}", t) for a in argv])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and lines[0].startswith("artic: error: "), err
    assert "Traceback" not in err and "unexpected" not in err
    assert fragment.replace("{t}", t) in lines[0]


def test_nothing_is_written_or_run_when_an_output_path_is_bad(files, capsys):
    """The check comes before the run: the valid outputs of the same command are not written either."""
    rc = main(SIM + ["--summary", str(files / "s.json"), "--csv", str(files / "a-file.txt" / "o.csv")])
    assert rc == 2
    assert not (files / "s.json").exists()


def test_e_notation_is_a_number():
    assert parse_set(["speed_kmh=1e6", "mu=8E-1", "x=-2.5e-3", "n=12", "s=fast"]) == {
        "speed_kmh": 1e6, "mu": 0.8, "x": -2.5e-3, "n": 12, "s": "fast"}
    sc = load_scenario("circle", parse_set(["speed_kmh=3.6e1", "vehicle.units.1.mass_kg=2.9e4"]))
    assert sc.params["speed_kmh"] == 36.0
    assert sc.vehicle.units[1].mass_kg == 29000.0


def test_every_null_default_has_a_type():
    """A runner parameter that defaults to null is still type-checked when set (initial_speed_kmh=fast)."""
    from artic_env.scenarios import NULLABLE_NUMBERS, defaults
    nulls = {k for k, v in defaults().items() if v is None}
    assert nulls <= set(NULLABLE_NUMBERS)


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_shows_the_traceback(where):
    cmd = ["simulate", "spaceship", "--quiet"]
    cmd = ["--debug"] + cmd if where == "before" else cmd + ["--debug"]
    r = subprocess.run([sys.executable, "-m", "artic_env.cli"] + cmd, capture_output=True, text=True, timeout=120)
    assert r.returncode != 0
    assert "Traceback" in r.stderr and "ScenarioError" in r.stderr
    r = subprocess.run([sys.executable, "-m", "artic_env.cli", "simulate", "spaceship", "--quiet"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
