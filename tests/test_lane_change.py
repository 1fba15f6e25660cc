"""ArticLaneChange-v0 poses rearward amplification: the PBS single lane change (one 0.4 Hz sine period of
steer-axle lateral acceleration, about 0.15 g), PBS measures, and the difficulty claims on a fixed seed set
(unsteered A-triple fails; the classical ra-feedback controller does much better)."""
import math

import gymnasium as gym
import numpy as np
import pytest

import artic_env  # noqa: F401
from artic_env.dynamics.params import A_KROLL, G, U_H, U_MS
from artic_env.envs.lane_change import (LaneChangeTask, pbs_lane_change_route, rearmost_roll_coupled_units,
                                        static_rollover_threshold)

N = 48
SEED = 5000  # neither tuning (< 1000) nor the README's measurement (100000+)


def test_route_lateral_acceleration_is_one_sine_period():
    u, f, a = 24.0, 0.4, 0.15 * G
    L, d = u / f, a / (2 * math.pi * f * f)
    r = pbs_lane_change_route(40.0, L, d, 150.0)
    x = r.xy[:, 0]
    inside = (x > 40.0) & (x < 40.0 + L)
    expected = a * np.sin(2 * math.pi * (x[inside] - 40.0) / L)
    np.testing.assert_allclose(r.curvature[inside] * u * u, expected, atol=0.002 * a)
    assert r.xy[x > 40.0 + L, 1] == pytest.approx(d, abs=1e-9)  # shifted by a / (2 pi f^2), then straight
    assert d == pytest.approx(1.46, abs=0.01)
    assert np.abs(r.heading[x > 40.0 + L]).max() < 1e-9
    # arc length of the polyline agrees with the path's
    span = (x >= 40.0) & (x <= 40.0 + L)
    length = np.trapezoid(np.sqrt(1 + np.tan(r.heading[span]) ** 2), x[span])
    assert np.interp(40.0 + L, x, r.s) - np.interp(40.0, x, r.s) == pytest.approx(length, rel=1e-3)


@pytest.mark.parametrize("vehicle, names", [("a-triple", ["dolly-2", "semitrailer-3"]),
                                            ("a-double", ["dolly", "semitrailer-2"]),
                                            ("b-double", ["lead-trailer", "rear-trailer"]),
                                            ("tractor-semitrailer", ["semitrailer"])])
def test_rearmost_roll_coupled_unit(vehicle, names):
    t = LaneChangeTask(1, vehicle=vehicle)
    assert [t.vehicle.units[i].name for i in rearmost_roll_coupled_units(t.params)] == names


def test_static_rollover_threshold_estimate():
    t = LaneChangeTask(1)
    p = t.variant_params(1.0, 0.9)
    srt = static_rollover_threshold(p, t.srt_units)
    assert 0.45 < srt < 0.6  # laden A-triple's last semitrailer and dolly (rigid limit T/2h of the trailer: 0.48 g)
    stiff = p.copy()
    stiff.axle[:, :, A_KROLL] *= 1e6  # rigid suspension: restoring moment / (sum m h)
    rigid = static_rollover_threshold(stiff, t.srt_units)
    soft = p.copy()
    soft.axle[:, :, A_KROLL] *= 0.3
    assert static_rollover_threshold(soft, t.srt_units) < srt < rigid
    assert rigid - srt < 0.1 * rigid  # the model's stiff suspensions take only a few per cent off
    part = t.variant_params(0.5, 0.9)  # half the payload: lower CG, higher threshold
    assert static_rollover_threshold(part, t.srt_units) > srt


@pytest.mark.parametrize("load", [1.0, 0.5])
def test_static_rollover_threshold_agrees_with_a_slow_ramp_steer_in_the_model(load):
    """Quasi-static turn of slowly growing lateral acceleration: the load transfer ratio of the rearmost
    roll-coupled unit's tyres grows linearly; where it would reach 1 is the model's threshold."""
    from artic_env import dynamics as dyn
    from artic_env.control.driver import Driver
    from artic_env.dynamics.yawroll import T_FZQS
    from artic_env.roads import Route
    t = LaneChangeTask(1)
    p = t.variant_params(load, np.full((t.A, 2), 1.2))
    u = 50 / 3.6
    st = dyn.initial_state(p, speed=u)
    drv = Driver(Route([{"straight": {"length_m": 10.0}}]), p)
    group = np.isin(p.axle_unit, t.rrcu)
    w = p.unit[0, t.rrcu, U_MS] * p.unit[0, t.rrcu, U_H]
    ay, ltr = [], []
    for k in range(1200):  # steer 2 -> 10 degrees over 60 s
        drive, brake = drv.speed(st, u)
        inp = dyn.Inputs(np.zeros((1, t.A)), drive, brake)
        inp.steer[:, t.steer_axles_tractor] = math.radians(2.0 + 8.0 * k / 1200)
        st = dyn.step(st, inp, p, 0.05, 10)
        fz = st.tyre[0][group][..., T_FZQS]
        ltr.append(abs(fz[:, 1].sum() - fz[:, 0].sum()) / fz.sum())
        ay.append(abs((w * st.acc[0, t.rrcu, 1]).sum() / w.sum()) / G)
    ay, ltr = np.array(ay), np.array(ltr)
    m = (ltr > 0.2) & (ltr < 0.9)
    slope, icpt = np.polyfit(ay[m], ltr[m], 1)
    assert static_rollover_threshold(p, t.srt_units) == pytest.approx((1 - icpt) / slope, rel=0.03)


def test_car_trailer_is_refused():
    with pytest.raises(ValueError, match="steerable"):
        gym.make("ArticLaneChange-v0", vehicle="car-trailer")


def _episodes(controller, vehicle="a-triple", n=N, record=0):
    from artic_env.control.stability import make_controller
    env = gym.make_vec("ArticLaneChange-v0", num_envs=n, vehicle=vehicle, autoreset_mode="same_step")
    task = env.task
    obs, _ = env.reset(seed=SEED)
    ctrl = make_controller(controller, env)
    done = np.zeros(n, bool)
    out = {k: np.zeros(n) for k in ("success", "rearward_amplification", "hsto_m", "steer_peak_g")}
    hist = []
    for _ in range(task.max_steps):
        obs, _, term, trunc, infos = env.step(ctrl(obs))
        if record:
            hist.append(task.last_steer_axle_ay[:record].copy())
        new = (term | trunc) & ~done
        if new.any():
            fi = infos["final_info"]
            out["success"][new] = fi["is_success"][new]
            for k in task.episode_metrics:
                out[k][new] = fi[k][new]
            out["steer_peak_g"][new] = fi["steer_axle_peak_g"][new]
        done |= term | trunc
        if done.all():
            break
    assert done.all()
    return out, np.array(hist)


def test_unsteered_a_triple_amplifies_and_fails_and_ra_feedback_does_much_better():
    assert LaneChangeTask.episode_metrics == ("rearward_amplification", "hsto_m")
    un, hist = _episodes("unsteered", record=4)
    # the manoeuvre of the standards: steer-axle peak about 0.15 g, its energy at 0.4 Hz
    assert 0.13 < np.median(un["steer_peak_g"]) < 0.17
    dt = LaneChangeTask(1).dt
    for k in range(hist.shape[1]):  # its first lobe lasts half a 0.4 Hz period (the return lobe is softer)
        x = hist[:, k] * np.sign(hist[np.argmax(np.abs(hist[:, k])), k])
        start = np.argmax(np.abs(x) > 0.05 * np.abs(x).max())
        cross = start + np.argmax(x[start:] < -0.05 * np.abs(x).max())
        assert 0.34 < 0.5 / ((cross - start) * dt) < 0.46, f"first lobe {(cross - start) * dt:.2f} s"
    # measured on seeds 100000+ (README): fails 100 %, mean RA 2.2
    assert 1 - un["success"].mean() >= 0.75, f"unsteered fails in only {1 - un['success'].mean():.0%}"
    assert un["rearward_amplification"].mean() >= 1.8
    ra, _ = _episodes("ra-feedback")
    assert ra["success"].mean() >= 0.75, f"ra-feedback succeeds in only {ra['success'].mean():.0%}"
    assert ra["hsto_m"].mean() <= 0.6 * un["hsto_m"].mean()
    assert ra["rearward_amplification"].mean() <= un["rearward_amplification"].mean() - 0.2


def test_a_double_amplifies_little():
    """The A-double (Ghandriz data) amplifies little at 0.4 Hz and passes unsteered: the hard case is the triple."""
    un, _ = _episodes("unsteered", vehicle="a-double", n=16)
    assert 0.9 < un["rearward_amplification"].mean() < 1.4
    assert un["success"].mean() >= 0.9
