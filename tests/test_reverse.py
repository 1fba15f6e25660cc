"""Driving backwards (issue 14): tyre slips and wheel spin for negative speeds, the speed controller's reverse
gear and gear change through zero, low-speed reversing against the kinematic trailer model, and the open-loop
instability of reversing (the articulation grows in reverse and decays forward)."""
import copy
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from artic_env import dynamics as dyn
from artic_env.control.driver import Driver, DriverGains
from artic_env.dynamics import build_params, common
from artic_env.roads import Route
from artic_env.tyres import BRUSH, LINEAR, tyre_force, wheel_slips
from artic_env.vehicles import load_vehicle, vehicle_from_dict

from conftest import vehicle_dict

MODELS = ("yaw-roll", "spatial")


def on_axle_semitrailer():
    """tractor-semitrailer with its tri-axle group replaced by one axle at the group centre and the fifth
    wheel moved onto the drive axle (c = 0): the low-speed kinematics are exactly the kinematic single-track
    model with trailer (CommonRoad's), with L1 the tractor wheelbase and L2 the kingpin-to-axle distance."""
    d = vehicle_dict("tractor-semitrailer")
    mid = copy.deepcopy(d["units"][1]["axles"][1])
    mid["brake_torque_max_Nm"] *= 3
    mid["roll_stiffness_Nm_per_rad"] *= 3
    d["units"][1]["axles"] = [mid]
    d["couplings"][0]["front_x_m"] = d["units"][0]["axles"][1]["x_m"]
    return vehicle_from_dict(d, "on-axle-semitrailer")


def hold(params, u_ref, steer_rad, seconds, articulation_deg=2.0, u0=None, dt=0.05):
    """Drive at ``u_ref`` with the front steer held at ``steer_rad``; returns times, articulation (rad), tractor
    speed and yaw rate, and the drive torques applied."""
    st = dyn.initial_state(params, speed=u_ref if u0 is None else u0, articulation=math.radians(articulation_deg))
    drv = Driver(Route([{"straight": {"length_m": 100.0}}]), params, DriverGains(speed_gain_per_s=3.0))
    inp = dyn.Inputs.zeros(params)
    inp.steer[:, 0] = steer_rad
    out = {k: [] for k in ("t", "art", "u", "r", "drive")}
    for _ in range(int(round(seconds / dt))):
        inp.drive[:], inp.brake[:] = drv.speed(st, u_ref)
        st = dyn.step(st, inp, params, dt, 10)
        out["t"].append(st.t[0])
        out["art"].append(dyn.articulation(st)[0, 0])
        out["u"].append(st.vel[0, 0, 0])
        out["r"].append(st.vel[0, 0, 2])
        out["drive"].append(inp.drive[0])
    return {k: np.array(v) for k, v in out.items()}, st


# ---------------------------------------------------------------------------------------------
# wheels and tyres: reversing is the mirror image of driving forward
# ---------------------------------------------------------------------------------------------
def test_slips_mirror_for_negative_speeds(rng):
    """(u_w, v_w, omega) -> (-u_w, v_w, -omega) flips the longitudinal slip and keeps the lateral one: the
    denominator is |omega R| regularised, never a clamped signed speed."""
    for _ in range(200):
        uw, vw = rng.uniform(0.0, 20.0), rng.uniform(-2.0, 2.0)
        om = rng.uniform(0.0, 80.0) * rng.choice([0.0, 1.0])
        sx, sy = wheel_slips(uw, vw, om, 0.5, 0.5)
        rx, ry = wheel_slips(-uw, vw, -om, 0.5, 0.5)
        assert rx == -sx and ry == sy


@pytest.mark.parametrize("tyre_model", [BRUSH, LINEAR])
def test_tyre_forces_oppose_sliding_in_reverse(tyre_model):
    """Backwards at 2 m/s: a braked wheel (|omega R| < |u|) pushes forward, a driven one backward, a rolling
    one not at all; sliding to the left gives a force to the right in either direction of travel."""
    R, fz, mu, cs, ca = 0.5, 30e3, 0.8, 15.0, 10.0
    for om, sign in ((-3.0, 1.0), (-5.0, -1.0), (-4.0, 0.0), (0.0, 1.0)):
        fx, fy = tyre_force(tyre_model, *wheel_slips(-2.0, 0.0, om, R, 0.5), fz, mu, cs, ca)
        assert np.sign(fx) == sign and fy == 0.0
    for u in (2.0, -2.0):
        fx, fy = tyre_force(tyre_model, *wheel_slips(u, 0.1, u / R, R, 0.5), fz, mu, cs, ca)
        assert fy < 0.0 and fx == 0.0


@pytest.mark.parametrize("tyre_model", [BRUSH, LINEAR])
def test_wheel_update_mirrors_in_reverse(tyre_model, rng):
    """The backward-Euler wheel spin (closed form, bracketed solver and brake lock) backwards is the forward
    update mirrored: omega' -> -omega', F_x -> -F_x, F_y unchanged, for drive, brake, lock and spin-up."""
    R, Iw, h, fz, mu, cs, ca, vlow = 0.5, 20.0, 0.005, 30e3, 0.8, 15.0, 10.0, 0.5
    for _ in range(300):
        u = rng.uniform(0.0, 15.0)
        om = u / R * rng.choice([0.0, rng.uniform(0.5, 1.2), 1.0])
        td = rng.choice([0.0, rng.uniform(0, 2e4)])
        tb = rng.choice([0.0, rng.uniform(0, 3e4)])
        vw = rng.uniform(-0.5, 0.5)
        f = common.wheel_update(om, td, tb, u, vw, R, Iw, h, fz, mu, cs, ca, vlow, tyre_model)
        b = common.wheel_update(-om, -td, tb, -u, vw, R, Iw, h, fz, mu, cs, ca, vlow, tyre_model)
        np.testing.assert_allclose(b, (-f[0], -f[1], f[2]), rtol=1e-12, atol=1e-9)


# ---------------------------------------------------------------------------------------------
# speed control: reverse gear and gear change through zero
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
def test_reverse_gear_holds_negative_speed_with_negative_drive(model):
    p = build_params(load_vehicle("tractor-semitrailer"), 1, model=model)
    out, st = hold(p, -2.0, 0.0, 6.0, articulation_deg=0.0, u0=0.0)
    assert out["u"][-1] == pytest.approx(-2.0, abs=0.02)
    assert (out["drive"] <= 0.0).all() and out["drive"].min() < 0.0
    assert abs(out["art"]).max() < 1e-9 and abs(st.pos[0, 1]) < 1e-9  # straight back, no drift
    assert st.pos[0, 0] < -8.0


@pytest.mark.parametrize("model", MODELS)
def test_gear_change_through_zero(model):
    """From 4 m/s forward with a -1.5 m/s target: the brakes stop the vehicle (no drive torque while it still
    rolls forward faster than the shift speed), then the reverse gear takes it to -1.5 m/s; and back."""
    p = build_params(load_vehicle("tractor-semitrailer"), 1, model=model)
    shift = DriverGains().shift_speed
    out, _ = hold(p, -1.5, 0.0, 8.0, articulation_deg=0.0, u0=4.0)
    assert (out["drive"][out["u"] > shift] == 0.0).all()
    assert out["u"].min() < 0.0 < out["u"][0]
    assert out["u"][-1] == pytest.approx(-1.5, abs=0.02)
    back, _ = hold(p, 1.5, 0.0, 8.0, articulation_deg=0.0, u0=-3.0)
    assert (back["drive"][back["u"] < -shift] == 0.0).all()
    assert back["u"][-1] == pytest.approx(1.5, abs=0.02)


# ---------------------------------------------------------------------------------------------
# low-speed reversing against the kinematic model; the instability of reversing
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("u, steer_deg", [(-1.5, 0.0), (-1.5, 2.0), (-1.0, -3.0), (2.0, 0.0)])
def test_reversing_follows_the_kinematic_single_track_with_trailer(model, u, steer_deg):
    """On-axle hitch, single trailer axle: the kinematic model (no tyre slip) is
    psi1' = v tan(delta) / L1, psi2' = v sin(psi1 - psi2) / L2 (REFERENCES.md with c = 0: CommonRoad's
    kinematic single-track with trailer). Over 10 s at 1-2 m/s, from 2 deg, the dynamic model's articulation
    stays within 0.5 deg and 4 % of its change (tyre slip and the steer rate limit account for the rest)."""
    p = build_params(on_axle_semitrailer(), 1, model=model)
    x = p.axle_field("x")[0]
    L1, L2 = x[0] - x[1], p.coupling_field("xr")[0, 0] - x[2]
    assert p.coupling_field("xf")[0, 0] == x[1]
    out, _ = hold(p, u, math.radians(steer_deg), 10.0)
    d = math.radians(steer_deg)

    def kin(t, G):
        r1 = u * math.tan(d) / L1
        return [r1 - u * math.sin(G[0]) / L2]

    ref = solve_ivp(kin, (0.0, out["t"][-1]), [math.radians(2.0)], t_eval=out["t"], rtol=1e-10, atol=1e-12).y[0]
    err = np.abs(out["art"] - ref)
    change = np.abs(ref - ref[0]).max()
    assert np.degrees(err.max()) < 0.5
    assert err.max() < 0.04 * change


@pytest.mark.parametrize("model", MODELS)
def test_trailer_follows_the_kinematic_law_behind_the_measured_tractor(model):
    """tractor-semitrailer as shipped (fifth wheel 0.35 m ahead of the drive axle, tri-axle group): given the
    tractor's speed v and yaw rate r1 from the dynamic run, the trailer's kinematic yaw rate
    psi2' = [v sin(Gamma) - c r1 cos(Gamma)] / L_eq, with the tri-axle's equivalent wheelbase
    L_eq = L + sum(d^2)/(n L) (REFERENCES.md), integrates to the dynamic articulation within 8 % of its change over 10 s
    reversing at 1.5 m/s with the steer straight and at 2 deg (measured: 0.71 deg of 10.6 deg; the
    equal-stiffness L_eq is approximate for the group's unequal loads and slips; the on-axle test is exact)."""
    p = build_params(load_vehicle("tractor-semitrailer"), 1, model=model)
    x = p.axle_field("x")[0]
    c = x[1] - p.coupling_field("xf")[0, 0]
    tx = x[2:]
    L = p.coupling_field("xr")[0, 0] - tx.mean()
    Leq = L + ((tx - tx.mean()) ** 2).sum() / (len(tx) * L)
    for steer_deg in (0.0, 2.0):
        out, _ = hold(p, -1.5, math.radians(steer_deg), 10.0)
        t = np.concatenate([[0.0], out["t"]])
        r1 = np.concatenate([[0.0], out["r"]])
        v = np.concatenate([[-1.5], out["u"]])

        def kin(tt, G):
            rr, vv = np.interp(tt, t, r1), np.interp(tt, t, v)
            return [rr - (vv * math.sin(G[0]) - c * rr * math.cos(G[0])) / Leq]

        ref = solve_ivp(kin, (0.0, out["t"][-1]), [math.radians(2.0)], t_eval=out["t"], rtol=1e-10, atol=1e-12,
                        max_step=0.05).y[0]
        assert np.abs(out["art"] - ref).max() < 0.08 * np.abs(ref - ref[0]).max()


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("vehicle", ["tractor-semitrailer", "car-trailer"])
def test_reversing_is_open_loop_unstable_forward_is_stable(model, vehicle):
    """Steer held straight from 2 deg of articulation: reversing at 1.5 m/s the articulation grows (towards a
    jack-knife) at about the kinematic rate exp(|v| t / L2); driving forward it decays at that rate."""
    p = build_params(load_vehicle(vehicle), 1, model=model)
    x = p.axle_field("x")[0]
    tx = x[p.axle_unit == 1]
    L2 = p.coupling_field("xr")[0, 0] - tx.mean()
    T = 8.0
    rev, _ = hold(p, -1.5, 0.0, T)
    fwd, _ = hold(p, 1.5, 0.0, T)
    kin = 2.0 * math.atan(math.tan(math.radians(1.0)) * math.exp(1.5 * T / L2))
    assert np.all(np.diff(np.abs(rev["art"])) > 0.0)
    assert abs(rev["art"][-1]) > 0.6 * kin > math.radians(2.0 * 1.5)
    assert abs(fwd["art"][-1]) < math.radians(2.0) * 1.6 * math.exp(-1.5 * T / L2)
    assert np.sign(rev["art"][-1]) == 1.0


def test_reverse_straight_scenario_grows_backwards_and_decays_forwards():
    from artic_env.scenarios import load_scenario, run
    rev = run(load_scenario("reverse-straight", {"duration_s": 10.0}))
    fwd = run(load_scenario("reverse-straight", {"duration_s": 10.0, "speed_kmh": 5.4}))
    a_rev, a_fwd = rev.columns["articulation0_deg"], fwd.columns["articulation0_deg"]
    assert a_rev[0] == pytest.approx(2.0) and a_fwd[0] == pytest.approx(2.0)
    assert a_rev[-1] > 5.0 and a_fwd[-1] < 0.5
    assert rev.columns["speed_kmh"][-1] == pytest.approx(-5.4, abs=0.2)
    assert rev.columns["s_m"][-1] < rev.columns["s_m"][0] - 10.0  # backed along the route from its end


# ---------------------------------------------------------------------------------------------
# ArticReverse-v0
# ---------------------------------------------------------------------------------------------
def test_reverse_env_starts_at_the_sampled_pose_at_rest_inside_the_bay():
    import gymnasium as gym
    import artic_env  # noqa: F401
    from artic_env.envs.reverse import unit_corners, wall_contact
    env = gym.make_vec("ArticReverse-v0", num_envs=64, autoreset_mode="same_step")
    obs, info = env.reset(seed=777)
    task = env.task
    c = task.cfg
    pose = task.rear_pose()
    np.testing.assert_allclose(pose[:, 0], info["start_distance_m"], atol=1e-9)
    np.testing.assert_allclose(pose[:, 1], info["start_lateral_m"], atol=1e-9)
    np.testing.assert_allclose(np.degrees(pose[:, 2]), info["start_heading_deg"], atol=1e-9)
    np.testing.assert_allclose(np.degrees(dyn.articulation(task.state)[:, 0]), info["start_articulation_deg"], atol=1e-9)
    assert (np.abs(task.state.vel) == 0).all()
    for key in ("start_distance_m", "start_lateral_m", "start_heading_deg", "start_articulation_deg"):
        lo, hi = c[key]
        assert lo <= info[key].min() and info[key].max() <= hi and info[key].std() > 0.2 * (hi - lo) / math.sqrt(12)
    assert not wall_contact(unit_corners(task.state, task.params), c["bay_half_width_m"], c["wall_length_m"]).any()
    np.testing.assert_allclose(obs[:, 0], pose[:, 0] / 20.0, rtol=1e-6)


def test_wall_contact_geometry():
    from artic_env.envs.reverse import wall_contact
    box = np.array([[1.0, -1.0], [1.0, 1.0], [5.0, 1.0], [5.0, -1.0]])[None, None]  # (1, 1, 4, 2)
    assert not wall_contact(box, 1.5, 10.0)[0]
    assert wall_contact(box + [0.0, 0.6], 1.5, 10.0)[0]          # past the left wall
    assert not wall_contact(box + [10.0, 0.6], 1.5, 10.0)[0]     # beyond the walls' end
    assert wall_contact(box - [1.5, 0.0], 1.5, 10.0)[0]          # behind the dock face


def test_reverse_env_docks_with_lqr_and_not_with_the_plain_driver():
    """On 100 episodes (seeds 9000..9099, not used in development): the plain driver (steer straight)
    docks in at most 10 %, the LQR reversing controller in at least 80 %; every LQR success ends within the
    dock tolerance."""
    from agents.evaluate import evaluate
    drv, _ = evaluate("ArticReverse-v0", "driver", episodes=100, seed=9000)
    lqr, _ = evaluate("ArticReverse-v0", "lqr", episodes=100, seed=9000)
    assert drv["success_rate"] <= 0.10
    assert lqr["success_rate"] >= 0.80
    assert lqr["failure_rates"]["jackknife"] == 0.0 and lqr["failure_rates"]["wall"] <= 0.05


def test_reverse_env_success_means_the_pose_tolerance_and_failures_are_named():
    import gymnasium as gym
    import artic_env  # noqa: F401
    from artic_env.control.stability import make_controller
    env = gym.make_vec("ArticReverse-v0", num_envs=16, autoreset_mode="same_step")
    ctrl = make_controller("lqr", env)
    obs, _ = env.reset(seed=31)
    c = env.task.cfg
    done = np.zeros(16, bool)
    ends = []
    for _ in range(env.task.max_steps + 1):
        obs, r, term, trunc, infos = env.step(ctrl(obs))
        new = (term | trunc) & ~done
        for i in np.nonzero(new)[0]:
            fi = infos["final_info"]
            ends.append((fi["is_success"][i], fi["failure"][i], fi["dock_x_m"][i], fi["dock_lateral_m"][i],
                         fi["dock_heading_deg"][i], bool(trunc[i])))
        done |= term | trunc
        if done.all():
            break
    assert done.all()
    for ok, fail, x, y, h, truncated in ends:
        assert fail in ("none", "jackknife", "wall", "missed_dock", "rollover")
        assert (fail == "none") == (bool(ok) or truncated)  # a time-out is neither success nor a named failure
        assert not (ok and truncated)
        if ok:
            assert x <= c["dock_reach_m"] and abs(y) <= c["dock_tolerance_m"] and abs(h) <= c["dock_heading_tolerance_deg"]
        elif fail == "missed_dock":
            assert x <= c["dock_reach_m"]
    assert sum(e[0] for e in ends) >= 12


def test_reverse_env_renders_the_bay():
    import gymnasium as gym
    import artic_env  # noqa: F401
    e = gym.make("ArticReverse-v0", render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    assert frame.ndim == 3 and frame.std() > 5
    e.close()


def test_lqr_model_is_the_kinematic_chain():
    """The linearised model's articulation dynamics for a single trailer, (y, psi0, psi1): with delta = 0
    Gamma' = -v Gamma / L2 (unstable for v < 0), and the closed loop of the LQR gain is stable."""
    from artic_env.control.reverse import chain_geometry, dlqr, reversing_model
    p = build_params(load_vehicle("tractor-semitrailer"), 1)
    L, c, _ = chain_geometry(p)
    assert c[0] == pytest.approx(-0.35) and L[1] == pytest.approx(8.1 + 2 * 1.31 ** 2 / (3 * 8.1))
    A, B = reversing_model(L, c, -1.5)
    g = np.array([0.0, 0.01, 0.0])  # psi0 - psi1 = 0.01
    dG = (A @ g)[1] - (A @ g)[2]
    assert dG == pytest.approx(1.5 * 0.01 / L[1])
    K, Ad, Bd = dlqr(A, B, 0.05, np.eye(3), 1.0)
    assert np.abs(np.linalg.eigvals(Ad - np.outer(Bd[:, 0], K))).max() < 1.0
    assert np.abs(np.linalg.eigvals(Ad)).max() > 1.0 - 1e-12


@pytest.mark.parametrize("model", MODELS)
def test_reverse_dock_scenario_docks_with_lqr_steering(model):
    from artic_env.scenarios import load_scenario, run
    for off, ang in ((1.0, 4.0), (-1.5, -3.0)):
        res = run(load_scenario("reverse-dock", {"model": model, "start_offset_m": off, "start_angle_deg": ang}))
        s = res.summary
        assert res.columns["rear_lateral_m"][0] == pytest.approx(off, abs=1e-6)
        assert res.columns["rear_heading_error_deg"][0] == pytest.approx(ang, abs=1e-6)
        assert s["docked"] and not s["jackknife"]
        assert abs(s["final_rear_lateral_m"]) <= 0.3 and abs(s["final_rear_heading_error_deg"]) <= 3.0
        assert s["final_rear_s_m"] <= 0.3


def test_reversing_parameters_are_refused_for_forward_runs():
    from artic_env.scenarios import ScenarioError, load_scenario, run
    with pytest.raises(ScenarioError, match="reversing runs"):
        run(load_scenario("reverse-dock", {"speed_kmh": 5.0}))
    with pytest.raises(ScenarioError, match="within -90 .. 90"):
        run(load_scenario("reverse-straight", {"initial_articulation_deg": 95.0}))
