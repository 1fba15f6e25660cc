"""agents/evaluate.py reports what failed (issue 9 point 6): failure_rates per kind, jackknife_rate,
per-task metrics, Wilson 95 % intervals, and a console table with whole headers; and the evaluation protocol
of issue 12 point 4: bootstrap 95 % intervals of every mean (agents/stats.py, checked against known answers),
per-episode rows, the CSV, distinct labels and the metric comparison figure."""
import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from agents.evaluate import controller_labels, evaluate, print_table, run, wilson_interval
from agents.stats import bootstrap_ci, bootstrap_mean_ci, iqm

REPO = Path(__file__).resolve().parent.parent
Z95 = 1.959963984540054


def test_wilson_interval_matches_published_values():
    # Wilson score intervals at 95 % (Newcombe 1998, table I: 0/10 -> 0-0.2775, 81/263 -> 0.2553-0.3662)
    np.testing.assert_allclose(wilson_interval(0, 10), [0.0, 0.2775], atol=1e-4)
    np.testing.assert_allclose(wilson_interval(81, 263), [0.2553, 0.3662], atol=1e-4)
    np.testing.assert_allclose(wilson_interval(10, 10), [0.7225, 1.0], atol=1e-4)
    lo, hi = wilson_interval(5, 10)
    assert lo < 0.5 < hi and abs((lo + hi) / 2 - 0.5) < 1e-12
    with pytest.raises(ValueError):
        wilson_interval(3, 0)
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


def test_brake_bend_report_counts_each_failure(tmp_path):
    res, _ = evaluate("ArticBrakeBend-v0", "driver", 40, 4000)
    rates = res["failure_rates"]
    assert list(rates) == ["jackknife", "trailer_swing", "plough_out", "rollover"]
    n = res["episodes"]
    # every episode is one success, one failure kind, or unfinished (truncated): rates are counts / n
    for v in list(rates.values()) + [res["success_rate"]]:
        assert abs(v * n - round(v * n)) < 1e-9
    assert res["success_rate"] + sum(rates.values()) <= 1.0 + 1e-12
    assert rates["jackknife"] + rates["trailer_swing"] > 0  # the plain driver folds on this task
    for key, value in [("success_rate", res["success_rate"]), ("jackknife_rate", res["jackknife_rate"])]:
        lo, hi = res[f"{key}_ci95"]
        assert lo <= value <= hi
    for kind, (lo, hi) in res["failure_rates_ci95"].items():
        assert lo <= rates[kind] <= hi
    for kind, (lo, hi) in res["failure_rates_wilson95"].items():
        assert lo <= rates[kind] <= hi
    assert res["success_rate_wilson95"] == wilson_interval(round(res["success_rate"] * n), n)
    assert res["task_metrics"] == ["max_lateral_deviation_m"] and res["max_lateral_deviation_m"] > 0
    # the per-episode rows are the episodes the means are of
    rows = res["per_episode"]
    assert [r["seed"] for r in rows] == list(range(4000, 4040))
    assert np.mean([r["success"] for r in rows]) == res["success_rate"]
    for kind, rate in rates.items():
        assert sum(r["failure"] == kind for r in rows) == round(rate * n)
    assert all(r["failure"] == "none" for r in rows if r["success"])
    assert np.mean([r["jackknife"] for r in rows]) == res["jackknife_rate"]
    assert np.isclose(np.mean([r["return"] for r in rows]), res["mean_return"])
    stops = [r["stop_distance_m"] for r in rows if r["stop_distance_m"] is not None]
    assert len(stops) == sum(r["success"] for r in rows) and np.isclose(np.mean(stops), res["stop_distance_m"])
    # a 95 % interval around every mean
    for key in ("success_rate", "jackknife_rate", "rollover_rate", "mean_return", "max_offtracking_m",
                "max_articulation_deg", "stop_distance_m", "max_lateral_deviation_m"):
        lo, hi = res[f"{key}_ci95"]
        assert lo <= res[key] <= hi, key
    assert res["max_offtracking_m_ci95"][1] > res["max_offtracking_m_ci95"][0]


def test_bootstrap_known_answers():
    assert bootstrap_mean_ci(np.ones(37)) == [1.0, 1.0]  # every episode a success: no spread
    assert bootstrap_mean_ci(np.zeros(37)) == [0.0, 0.0]
    # a 50/50 sample of n: the interval holds 0.5 and is as wide as the binomial's 2 z sqrt(p (1 - p) / n)
    n = 1000
    x = np.r_[np.ones(n // 2), np.zeros(n // 2)]
    lo, hi = bootstrap_mean_ci(x, reps=20000, seed=3)
    assert lo < 0.5 < hi
    assert hi - lo == pytest.approx(2 * Z95 * np.sqrt(0.25 / n), rel=0.06)
    assert abs((lo + hi) / 2 - 0.5) < 0.005
    # strata (rliable's tasks) keep their sizes: all-success and all-failure strata give the mean exactly,
    # while the same values resampled as one stratum spread as the binomial of 100 trials does
    y = np.r_[np.ones(50), np.zeros(50)]
    assert bootstrap_mean_ci(y, strata=np.r_[np.zeros(50), np.ones(50)]) == [0.5, 0.5]
    lo, hi = bootstrap_mean_ci(y, reps=20000)
    assert hi - lo == pytest.approx(2 * Z95 * 0.05, rel=0.1)
    # columns at once; NaN (a metric some episodes lack) left out of each resample, an all-NaN column None
    both = bootstrap_mean_ci(np.c_[x, np.where(x > 0, 2.5, np.nan), np.full(n, np.nan)])
    assert both[1] == [2.5, 2.5] and both[2] is None
    assert bootstrap_mean_ci(np.c_[x, x], seed=1)[0] == bootstrap_mean_ci(x, seed=1)  # the same resamples
    with pytest.raises(ValueError):
        bootstrap_mean_ci(x, reps=0)
    with pytest.raises(ValueError):
        bootstrap_mean_ci(x, strata=[0, 1])


def test_iqm_and_bootstrap_of_a_statistic():
    assert iqm([1, 2, 3, 4, 5, 6, 7, 8]) == 4.5  # the mean of 3, 4, 5, 6
    assert iqm([0.2, 0.5, 0.8]) == pytest.approx(0.5)  # fewer than 4 values: the mean
    assert bootstrap_ci([0.7, 0.7, 0.7, 0.7]) == [0.7, 0.7]
    # 3 values give 27 equally likely resamples; the all-0.2 one alone is 1/27 = 3.7 % > 2.5 % of them (and the
    # all-0.9 one likewise), so the percentile interval of the mean is exactly [0.2, 0.9]
    assert bootstrap_ci([0.2, 0.5, 0.9], np.mean, reps=5000) == pytest.approx([0.2, 0.9])
    # 5 values: 1/3125 resamples are all-0.2, far below 2.5 %: the interval is strictly inside the range
    lo, hi = bootstrap_ci([0.2, 0.4, 0.5, 0.6, 0.9], np.mean, reps=5000)
    assert 0.2 < lo < 0.52 < hi < 0.9


def test_labels_stay_distinct():
    assert controller_labels(["runs/a/model.zip", "runs/b/model.zip", "ebs"]) == ["a", "b", "ebs"]
    assert controller_labels(["x/a/model.zip", "y/a/model.zip", "x/a/best/best_model.zip"]) == ["x/a", "y/a", "a/best"]
    assert controller_labels(["ebs", "ebs"]) == ["ebs", "ebs (2)"]
    assert controller_labels(["ebs", "driver"], ["EBS", "plain"]) == ["EBS", "plain"]
    with pytest.raises(ValueError, match="one --label per --controller"):
        controller_labels(["ebs", "driver"], ["EBS"])
    with pytest.raises(ValueError, match="more than once"):
        controller_labels(["ebs", "driver"], ["x", "x"])


def test_two_run_folders_give_two_rows(tmp_path):
    models = REPO / "agents" / "models"
    for run_name in ("a", "b"):
        d = tmp_path / "runs" / run_name
        d.mkdir(parents=True)
        shutil.copy(models / "ArticBrakeBend-v0_ppo.zip", d / "model.zip")
        shutil.copy(models / "ArticBrakeBend-v0_ppo_vecnormalize.pkl", d / "vecnormalize.pkl")
    js = tmp_path / "e.json"
    res = run("ArticBrakeBend-v0", [str(tmp_path / "runs" / r / "model.zip") for r in "ab"], 2, 7, json_path=js)
    assert [r["controller"] for r in res] == ["a", "b"]
    data = json.loads(js.read_text())["controllers"]
    assert set(data) == {"a", "b"} and data["a"]["per_episode"] == data["b"]["per_episode"]  # the same model


def test_cli_writes_csv_labels_and_the_comparison_figure(tmp_path, capsys):
    from artic_env.cli import main
    js, cs, png = tmp_path / "e.json", tmp_path / "e.csv", tmp_path / "fig" / "e.png"
    assert main(["evaluate", "ArticLaneChange-v0", "--controller", "unsteered", "--controller", "path-following",
                 "--label", "plain", "--label", "steered", "--episodes", "5", "--seed", "11", "--json", str(js),
                 "--csv", str(cs), "--plot", str(png), "--quiet"]) == 0
    data = json.loads(js.read_text())["controllers"]
    assert list(data) == ["plain", "steered"]
    with open(cs) as f:
        rows = list(csv.DictReader(f))
    assert [r["controller"] for r in rows] == ["plain"] * 5 + ["steered"] * 5
    assert [int(r["seed"]) for r in rows[:5]] == list(range(11, 16))
    for r, e in zip(rows, data["plain"]["per_episode"] + data["steered"]["per_episode"]):
        assert int(r["success"]) == e["success"] and r["failure"] == e["failure"]
        assert float(r["rearward_amplification"]) == pytest.approx(e["rearward_amplification"])
    assert np.mean([float(r["rearward_amplification"]) for r in rows[:5]]) == pytest.approx(
        data["plain"]["rearward_amplification"])
    assert png.stat().st_size > 10000
    assert (tmp_path / "fig" / "e_metrics.png").stat().st_size > 10000  # the comparison beside the trajectories
    cmp_ = tmp_path / "only.png"
    assert main(["evaluate", "ArticLaneChange-v0", "--controller", "unsteered", "--episodes", "3",
                 "--compare", str(cmp_), "--quiet"]) == 0
    assert cmp_.stat().st_size > 10000
    capsys.readouterr()
    assert main(["evaluate", "ArticLaneChange-v0", "--controller", "unsteered", "--label", "a", "--label", "b"]) == 2
    assert "--label: 2 label(s) for 1 --controller(s)" in capsys.readouterr().err


def test_lane_change_reports_rearward_amplification_and_table_headers_are_whole(tmp_path, capsys):
    js = tmp_path / "lc.json"
    run("ArticLaneChange-v0", ["unsteered", "path-following"], 4, 11, json_path=js)
    data = json.loads(js.read_text())["controllers"]
    for r in data.values():
        assert r["rearward_amplification"] > 0.5
        assert set(r["failure_rates"]) >= {"jackknife", "rollover"}
        assert "success_rate_ci95" in r and "failure_rates_ci95" in r
    header = capsys.readouterr().out.splitlines()[0].split()
    for col in ("success_rate", "fail:jackknife", "jackknife_rate", "max_offtracking_m", "max_articulation_deg",
                "stop_distance_m", "rearward_amplification"):
        assert col in header, f"{col} missing or cut in the table header {header}"


def test_table_columns_align_with_long_controller_names(capsys):
    r = {"controller": "agents/models/ArticBrakeBend-v0_ppo-spatial.zip", "success_rate": 0.5,
         "failure_rates": {"jackknife": 0.25, "plough_out": 0.25}, "jackknife_rate": 0.25, "rollover_rate": 0.0,
         "mean_return": 1.0, "max_offtracking_m": 1.0, "max_articulation_deg": 2.0, "stop_distance_m": None,
         "task_metrics": [], "episodes": 4, "seed": 0}
    print_table([r, dict(r, controller="ebs")])
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].startswith(r["controller"] + " ")  # the whole name
    assert len(lines[0]) == len(lines[1]) == len(lines[2])
    assert "fail:plough_out" in lines[0].split()
