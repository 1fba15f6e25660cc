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
