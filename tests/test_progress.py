"""The progress bar starts after numba's compilation, with a notice while that takes long (issue 11: the
first step showed an ETA of 20 minutes)."""
import time

from artic_env import scenarios
from artic_env.scenarios import load_scenario, run


def test_slow_first_step_gives_a_compile_notice_before_the_bar(monkeypatch, capsys):
    real = scenarios.dyn.step
    calls = []

    def step(*a, **k):
        if not calls:
            time.sleep(1.5)  # what a first compilation looks like to the caller
        calls.append(time.perf_counter())
        return real(*a, **k)

    monkeypatch.setattr(scenarios.dyn, "step", step)
    t0 = time.perf_counter()
    res = run(load_scenario("circle", {"duration_s": 0.5}), progress=True)
    assert res.ok and len(res.columns["t"]) == 11
    err = capsys.readouterr().err
    assert "compiling the dynamics" in err
    assert err.index("compiling the dynamics") < err.index("circle")  # the notice precedes the bar
    assert len(calls) == 1 + 10 and calls[0] - t0 > 1.4  # one throw-away step, then the run


def test_no_notice_when_the_first_step_is_fast(capsys):
    run(load_scenario("circle", {"duration_s": 0.5}), progress=True)
    assert "compiling" not in capsys.readouterr().err


def test_evaluation_bar_starts_after_a_slow_first_step_with_the_notice(monkeypatch, capsys):
    """artic evaluate follows the same convention: the first step (numba compiles there) runs before the bar,
    with the notice if it is slow; the bar then counts the remaining steps of the episodes (issue 12)."""
    from agents.evaluate import evaluate
    from artic_env.envs import base
    real = base.dyn.step
    calls = []

    def step(*a, **k):
        if not calls:
            time.sleep(1.5)
        calls.append(time.perf_counter())
        return real(*a, **k)

    monkeypatch.setattr(base.dyn, "step", step)
    res, _ = evaluate("ArticBrakeBend-v0", "ebs", 3, 5, progress=True, label="EBS")
    assert res["controller"] == "EBS" and res["episodes"] == 3
    err = capsys.readouterr().err
    assert "compiling the dynamics" in err and "EBS (3 episodes)" in err
    assert err.index("compiling the dynamics") < err.index("EBS (3 episodes)")


def test_evaluation_without_progress_is_silent(capsys):
    from agents.evaluate import evaluate
    evaluate("ArticBrakeBend-v0", "ebs", 2, 5)
    assert capsys.readouterr().err == ""
