"""The command line: CSV columns, summary keys, errors that name the bad key, rows kept on failure."""
import json
import subprocess
import sys

import numpy as np
import pytest

from artic_env.cli import main


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def test_simulate_writes_csv_summary_and_plot(tmp_path):
    csv, js, png = tmp_path / "r.csv", tmp_path / "r.json", tmp_path / "r.png"
    rc = main(["simulate", "roundabout-450", "--set", "duration_s=6", "--csv", str(csv), "--summary", str(js),
               "--plot", str(png), "--quiet"])
    assert rc == 0
    header = csv.read_text().splitlines()[0].split(",")
    required = ["t", "unit0_x", "unit0_y", "unit0_yaw", "unit0_vx", "unit0_vy", "unit0_yaw_rate", "unit0_roll",
                "unit1_rear_x", "unit1_rear_y", "hitch0_x", "hitch0_y", "articulation0_deg", "unit0_axle0_x",
                "unit0_axle0_y", "unit0_axle0_steer_deg", "offtracking1_m"]
    for S in "LR":
        required += [f"unit1_axle2{S}_{q}" for q in ("fx", "fy", "fz", "omega", "slip", "alpha_deg", "mu")]
    missing = [c for c in required if c not in header]
    assert not missing
    d = read_csv(csv)
    assert np.diff(d["t"]).max() <= 0.05 + 1e-9  # at least 20 Hz
    assert d["t"][-1] == pytest.approx(6.0)
    s = json.loads(js.read_text())
    for k in ("total_mass_kg", "max_abs_articulation_deg", "jackknife", "rollover", "max_offtracking_m", "resolved"):
        assert k in s
    assert s["total_mass_kg"] == pytest.approx(37800.0)
    assert s["resolved"]["scenario"]["params"]["duration_s"] == 6
    assert s["resolved"]["vehicle"]["units"][1]["mass_kg"] == 30000
    assert png.stat().st_size > 20000


def test_unknown_set_key_is_an_error_naming_it(capsys):
    rc = main(["simulate", "circle", "--set", "radius=3", "--quiet"])
    assert rc == 2
    assert "radius" in capsys.readouterr().err


def test_vehicle_option_and_dotted_vehicle_keys(tmp_path):
    js = tmp_path / "s.json"
    rc = main(["simulate", "circle", "--vehicle", "a-double", "--set", "duration_s=2",
               "--set", "vehicle.units.3.mass_kg=25000", "--summary", str(js), "--quiet"])
    assert rc == 0
    s = json.loads(js.read_text())
    assert s["vehicle"] == "a-double"
    assert s["total_mass_kg"] == pytest.approx(10250 + 22000 + 3700 + 25000)
    assert len(s["max_abs_articulation_deg"]) == 3


def test_non_finite_run_writes_its_rows_and_exits_non_zero(tmp_path):
    """A far too coarse step makes the explicit integrator diverge: the CLI must keep what it has."""
    csv = tmp_path / "bad.csv"
    r = subprocess.run([sys.executable, "-m", "artic_env.cli", "simulate", "turn-54kmh", "--set", "dt=0.5",
                        "--set", "substeps=1", "--csv", str(csv), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 1
    assert "non-finite state in environment 0" in r.stderr
    d = read_csv(csv)
    assert d.shape[0] >= 2 and np.isfinite(d["unit0_x"]).all()


def test_list_names_scenarios_and_vehicles(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in ("brake-bend", "roundabout-450", "pbs-low-speed-turn", "split-brake", "a-triple", "car-trailer"):
        assert name in out


def test_evaluate_takes_environment_keywords(tmp_path, capsys):
    out = tmp_path / "e.json"
    assert main(["evaluate", "ArticBrakeBend-v0", "--controller", "ebs", "--episodes", "4", "--seed", "5",
                 "--set", "model=spatial", "--json", str(out)]) == 0
    import json
    res = json.loads(out.read_text())
    assert res["controller"] == "ebs" and res["episodes"] == 4
    assert main(["evaluate", "ArticBrakeBend-v0", "--controller", "ebs", "--episodes", "2",
                 "--set", "model=rigid"]) == 2
    assert "model 'rigid'" in capsys.readouterr().err
