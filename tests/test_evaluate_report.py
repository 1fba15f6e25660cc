"""agents/evaluate.py reports what failed (issue 9 point 6): failure_rates per kind, jackknife_rate,
per-task metrics, Wilson 95 % intervals, and a console table with whole headers."""
import json

import numpy as np
import pytest

from agents.evaluate import evaluate, print_table, run, wilson_interval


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
    assert res["task_metrics"] == ["max_lateral_deviation_m"] and res["max_lateral_deviation_m"] > 0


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
