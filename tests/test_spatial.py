"""The spatial model (seed 000): analytic checks, cross-validation against the yaw-roll model, drift."""
import math

import gymnasium as gym
import numpy as np
import pytest

from artic_env import dynamics as dyn
from artic_env.dynamics.params import SU_H, SW_F0
from artic_env.scenarios import load_scenario, run
from artic_env.vehicles import load_vehicle, vehicle_from_dict

from conftest import vehicle_dict

G = 9.81
# seed 000 Table I, tractor
M_CAR, H_CAR, R_W, A_F, B_R = 950.0, 0.50, 0.25, 1.04, 1.50
K_F, K_R, C_F, C_R = 9970.0, 6790.0, 897.28, 611.01


def car_only():
    d = vehicle_dict("car-trailer")
    d["units"] = d["units"][:1]
    d["couplings"] = []
    return vehicle_from_dict(d, "car-only")


def run_steps(s, inp, p, n, **kw):
    for _ in range(n):
        s = dyn.step(s, inp, p, **kw)
    return s


def steady_turns(vehicle, steer_deg, steps, mu=0.7, speed=15.0):
    """The same fixed-steer run with both models: {model: final state}."""
    out = {}
    for model in dyn.MODELS:
        p = dyn.build_params(vehicle, mu=mu, model=model)
        inp = dyn.Inputs.zeros(p)
        inp.steer[0, 0] = math.radians(steer_deg)
        out[model] = run_steps(dyn.initial_state(p, speed=speed), inp, p, steps)
    return out


def test_static_wheel_loads_match_table_i_hand_calculation():
    p = dyn.build_params(load_vehicle("car-trailer"), mu=0.7, model="spatial")
    f0 = p.swheel[0, :, :, SW_F0].sum(axis=1)  # per axle
    # tractor: lever rule over its axles 1.04 m and 1.50 m from the CG; trailer CG midway between its axles
    # and the ball: no hitch load, half the trailer's weight per axle
    front = M_CAR * G * B_R / (A_F + B_R)
    rear = M_CAR * G * A_F / (A_F + B_R)
    np.testing.assert_allclose(f0, [front, rear, 1270 * G / 2, 1270 * G / 2], rtol=1e-9)
    # standing still the model stays at these loads and at Table I's CG heights
    s = run_steps(dyn.initial_state(p), dyn.Inputs.zeros(p), p, 40)
    np.testing.assert_allclose(s.fz[0].sum(axis=1), f0, rtol=1e-6)
    np.testing.assert_allclose(s.z[0], [0.50, 0.40], atol=1e-6)


def test_dropped_car_bounces_at_the_suspension_frequency_and_settles_at_its_weight():
    car = car_only()
    p = dyn.build_params(car, mu=0.7, model="spatial")
    s = dyn.initial_state(p)
    s.xyz[0, 0, 2] -= 0.03
    z = []
    for _ in range(120):
        s = dyn.step(s, dyn.Inputs.zeros(p), p)
        z.append(s.z[0, 0] - H_CAR)
    z = np.array(z)
    t = 0.05 * np.arange(1, z.size + 1)
    k = np.nonzero(np.diff(np.sign(z)))[0][:4]
    tc = t[k] - z[k] * (t[k + 1] - t[k]) / (z[k + 1] - z[k])
    half_period = np.diff(tc).mean()
    # heave of a body on four spring-dampers: omega_d = sqrt(K/m) sqrt(1 - zeta^2); the car's k_f a ~ k_r b,
    # so heave and pitch barely couple
    K = 2 * (K_F + K_R)
    w = math.sqrt(K / M_CAR)
    zeta = 2 * (C_F + C_R) / (2 * M_CAR * w)
    assert half_period == pytest.approx(math.pi / (w * math.sqrt(1 - zeta ** 2)), rel=0.01)
    assert s.fz[0].sum() == pytest.approx(M_CAR * G, rel=1e-4)  # normal loads sum to the weight (decayed bounce)
    assert s.z[0, 0] == pytest.approx(H_CAR, abs=1e-4)


def test_steady_turn_matches_the_yaw_roll_model_and_the_roll_formula():
    out = steady_turns(car_only(), 1.5, 160)
    sp, yr = out["spatial"], out["yaw-roll"]
    assert sp.vel[0, 0, 2] == pytest.approx(yr.vel[0, 0, 2], rel=0.01)  # yaw rate
    assert sp.acc[0, 0, 1] == pytest.approx(yr.acc[0, 0, 1], rel=0.01)  # lateral acceleration
    ay = sp.acc[0, 0, 1]
    assert ay > 2.0
    k_roll = (K_F + K_R) * 1.41 ** 2 / 2
    # the body rolls over its wheel centres (seed 000 eq 6): gravity acts on the arm h - r_w, the lateral
    # tyre forces on h; the yaw-roll model's roll axis (at ground here) takes h for both
    assert sp.roll[0, 0] == pytest.approx(M_CAR * ay * H_CAR / (k_roll - M_CAR * G * (H_CAR - R_W)), rel=0.03)
    assert yr.roll[0, 0] == pytest.approx(M_CAR * ay * H_CAR / (k_roll - M_CAR * G * H_CAR), rel=0.03)


def test_steady_turn_roll_equals_the_yaw_roll_model_with_the_same_roll_axis():
    """With the roll centre at wheel-centre height in both models their roll mechanics coincide."""
    d = vehicle_dict("car-trailer")
    for u in d["units"]:
        u["roll_centre_height_m"] = R_W
    res = steady_turns(vehicle_from_dict(d, "car-trailer-rc"), 1.5, 160)
    sp, yr = res["spatial"], res["yaw-roll"]
    np.testing.assert_allclose(sp.vel[0, :, 2], yr.vel[0, :, 2], rtol=0.005)
    np.testing.assert_allclose(sp.acc[0, :, 1], yr.acc[0, :, 1], rtol=0.005)
    np.testing.assert_allclose(sp.roll[0], yr.roll[0], rtol=0.02)
    np.testing.assert_allclose(dyn.articulation(sp), dyn.articulation(yr), rtol=0.005)
    assert sp.roll[0, 0] > math.radians(2)
    # lateral load transfer per axle, (F_z,outer - F_z,inner) / 2, through springs and roll-centre links
    np.testing.assert_allclose(sp.fz[0, :, 1] - sp.fz[0, :, 0], yr.fz[0, :, 1] - yr.fz[0, :, 0], rtol=0.02)


def test_truck_steady_turn_load_transfer_matches_the_yaw_roll_model():
    """tractor-semitrailer (roll centres 0.55-0.8 m, unsprung masses): the spatial model's links carry the
    F_y h_rc / T share of the load transfer and its body holds the unsprung mass at wheel-centre height, so
    per-axle load transfer and roll agree with the yaw-roll model; the loads sum to the weight."""
    v = load_vehicle("tractor-semitrailer")
    res = steady_turns(v, 1.0, 200, mu=0.8)
    sp, yr = res["spatial"], res["yaw-roll"]
    dsp = sp.fz[0, :, 1] - sp.fz[0, :, 0]
    dyr = yr.fz[0, :, 1] - yr.fz[0, :, 0]
    assert (dyr > 5000).all()
    np.testing.assert_allclose(dsp, dyr, rtol=0.02)
    np.testing.assert_allclose(sp.roll[0], yr.roll[0], rtol=0.03)
    np.testing.assert_allclose(sp.acc[0, :, 1], yr.acc[0, :, 1], rtol=0.005)
    assert sp.fz[0].sum() == pytest.approx(v.total_mass_kg * G, rel=1e-6)


def test_braking_decelerates_at_mu_g_pitches_nose_down_and_loads_the_front_axle():
    car = car_only()
    res = {}
    for model in dyn.MODELS:
        p = dyn.build_params(car, mu=0.7, model=model)
        inp = dyn.Inputs.zeros(p)
        inp.brake[:] = 1e5  # every wheel locked
        s0 = dyn.initial_state(p, speed=30.0)
        res[model] = (s0, run_steps(s0, inp, p, 70))  # 3.5 s: the pitch oscillation has decayed
    s0, sp = res["spatial"]
    ax = sp.acc[0, 0, 0]
    assert ax == pytest.approx(-0.7 * G, rel=0.01)
    assert ax == pytest.approx(res["yaw-roll"][1].acc[0, 0, 0], rel=0.01)
    assert (sp.omega[0] == 0).all() and sp.vel[0, 0, 0] > 3.0
    # pitch from the spring deflections under the rigid-body load transfer m a h / L (positive: nose down)
    L = A_F + B_R
    dF = -M_CAR * ax * H_CAR / L
    pitch = (dF / (2 * K_F) + dF / (2 * K_R)) / L
    th = sp.pitch[0, 0]
    assert th > 0.0
    assert th == pytest.approx(pitch, rel=0.05)
    # the front load rises by the moment balance about the pitched body: m a z_cg / L plus the CG's shift
    # ahead of the wheel centres, m g (h - r_w) sin(theta) / L
    dfz = sp.fz[0, 0].sum() - s0.fz[0, 0].sum()
    assert dfz > dF
    assert dfz == pytest.approx(-M_CAR * ax * sp.z[0, 0] / L + M_CAR * G * (H_CAR - R_W) * math.sin(th) / L, rel=0.03)


def test_symmetric_straight_run_does_not_drift():
    v = load_vehicle("tractor-semitrailer")
    p = dyn.build_params(v, mu=0.8, model="spatial")
    s = dyn.initial_state(p, speed=20.0)
    inp = dyn.Inputs.zeros(p)
    inp.drive[:] = 3000.0
    s = run_steps(s, inp, p, 100)
    assert s.vel[0, 0, 0] > 20.0
    assert np.abs(s.xyz[0, :, 1]).max() < 1e-9
    assert np.abs(s.euler[0, :, 0]).max() < 1e-12 and np.abs(s.euler[0, :, 2]).max() < 1e-12
    # driving pitches the tractor nose up a little; the weight stays on the wheels
    assert s.fz[0].sum() == pytest.approx(v.total_mass_kg * G, rel=1e-3)


def test_constraint_drift_is_small_and_shrinks_with_the_substep():
    v = load_vehicle("car-trailer")
    gaps = {}
    for nsub in (10, 40):
        p = dyn.build_params(v, mu=0.7, model="spatial")
        s = dyn.initial_state(p, speed=15.0)
        inp = dyn.Inputs.zeros(p)
        inp.steer[0, 0] = math.radians(3.0)
        worst = 0.0
        for k in range(60):
            if k == 20:
                inp.brake[:, :2] = 1e4  # tractor-only braking in the turn: a violent jack-knife
            s = dyn.step(s, inp, p, substeps=nsub)
            worst = max(worst, float(s.drift[0]))
        gaps[nsub] = worst
        assert abs(dyn.articulation(s)[0, 0]) > math.radians(60)
    assert gaps[10] < 1e-3
    assert gaps[40] < gaps[10] / 4


def _rot(e):
    phi, th, psi = e
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
    return np.array([[cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
                     [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
                     [-st, ct * sf, ct * cf]])


def test_fixed_step_converges_to_a_fine_step_solution():
    """4 s braked turn: 10 substeps against 160 substeps (first-order method: error falls with the substep)."""
    v = load_vehicle("tractor-semitrailer")
    ends = {}
    for nsub in (10, 40, 160):
        p = dyn.build_params(v, mu=0.8, model="spatial")
        s = dyn.initial_state(p, speed=18.0)
        inp = dyn.Inputs.zeros(p)
        inp.steer[0, 0] = math.radians(3.0)
        inp.brake[:] = 4000.0
        ends[nsub] = run_steps(s, inp, p, 80, substeps=nsub)
    e10 = np.linalg.norm(ends[10].xyz[0, :, :2] - ends[160].xyz[0, :, :2])
    e40 = np.linalg.norm(ends[40].xyz[0, :, :2] - ends[160].xyz[0, :, :2])
    assert e10 < 0.1  # 6.8 cm after 54 m
    assert e40 < e10 / 3  # 1.4 cm
    assert abs(ends[10].yaw[0, 1] - ends[160].yaw[0, 1]) < math.radians(0.2)


def test_batched_spatial_runs_equal_single_runs():
    v = load_vehicle("car-trailer")
    mus, speeds = np.array([0.4, 0.7, 0.9]), np.array([10.0, 15.0, 20.0])
    p = dyn.build_params(v, 3, mu=mus, model="spatial")
    s = dyn.initial_state(p, speed=speeds)
    inp = dyn.Inputs.zeros(p)
    inp.steer[:, 0] = [0.02, 0.04, -0.03]
    inp.brake[:] = 300.0
    s = run_steps(s, inp, p, 30)
    for n in range(3):
        pn = dyn.build_params(v, 1, mu=mus[n], model="spatial")
        sn = dyn.initial_state(pn, speed=speeds[n])
        i1 = dyn.Inputs(inp.steer[n:n + 1].copy(), inp.drive[n:n + 1].copy(), inp.brake[n:n + 1].copy())
        sn = run_steps(sn, i1, pn, 30)
        np.testing.assert_array_equal(sn.xyz[0], s.xyz[n])
        np.testing.assert_array_equal(sn.w6[0], s.w6[n])


def test_seed_000_braking_on_a_bend_spatial():
    """Seed 000 section VI with the spatial model: tractor-only braking jack-knifes, all-axle braking does not."""
    all_axles = run(load_scenario("brake-bend", {"model": "spatial"}))
    tractor = run(load_scenario("brake-bend", {"model": "spatial", "brake_on": "tractor"}))
    assert all_axles.ok and tractor.ok
    assert not all_axles.summary["jackknife"] and all_axles.summary["max_abs_articulation_deg"][0] < 10
    lim = tractor.summary["articulation_limit_deg"][0]  # where car and trailer meet (the seed: about 90 deg)
    assert tractor.summary["jackknife"] and lim - 1 < tractor.summary["max_abs_articulation_deg"][0] < lim + 3
    assert {"unit0_z", "unit1_pitch", "hitch0_fz"} <= set(all_axles.columns)


def test_models_and_states_do_not_mix():
    v = load_vehicle("car-trailer")
    with pytest.raises(ValueError, match="unknown dynamics model 'rigid'"):
        dyn.build_params(v, model="rigid")
    sp = dyn.build_params(v, model="spatial")
    yr = dyn.build_params(v)
    with pytest.raises(TypeError, match="SpatialState"):
        dyn.step(dyn.initial_state(yr), dyn.Inputs.zeros(yr), sp)
    with pytest.raises(TypeError, match="model='spatial'"):
        dyn.step(dyn.initial_state(sp), dyn.Inputs.zeros(sp), yr)
    with pytest.raises(ValueError, match="model"):
        yr.assign(0, sp)


def test_spatial_model_needs_suspension_data():
    d = vehicle_dict("car-trailer")
    for a in d["units"][1]["axles"]:
        a.pop("spring_N_per_m")
        a["roll_stiffness_Nm_per_rad"] = 0
    v = vehicle_from_dict(d, "no-springs")
    dyn.build_params(v)  # the yaw-roll model does not need them
    with pytest.raises(ValueError, match=r"units\[1\].axles\[0\]: the spatial model needs spring_N_per_m"):
        dyn.build_params(v, model="spatial")


@pytest.mark.parametrize("env_id", ["ArticBrakeBend-v0", "ArticTrailerSteer-v0", "ArticSplitBrake-v0",
                                    "ArticLaneChange-v0"])
def test_envs_run_the_spatial_model(env_id):
    from gymnasium.utils.env_checker import check_env
    env = gym.make(env_id, model="spatial")
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=3)
    assert isinstance(env.unwrapped.task.state, dyn.SpatialState)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert np.isfinite(obs).all() and np.isfinite(r)
    vec = gym.make_vec(env_id, num_envs=4, model="spatial")
    o, _ = vec.reset(seed=3)
    np.testing.assert_array_equal(o[0], env.reset(seed=3)[0])


@pytest.mark.parametrize("vehicle", ["a-double", "b-double"])
def test_multi_unit_offtracking_agrees_with_the_yaw_roll_model(vehicle):
    """Drawbar dolly (a-double) and B-link (b-double) chains: steady circle at 10 km/h, both models."""
    res = {m: run(load_scenario("circle", {"model": m, "vehicle": vehicle, "duration_s": 60.0})) for m in dyn.MODELS}
    a = np.array(res["spatial"].summary["final_offtracking_m"])
    b = np.array(res["yaw-roll"].summary["final_offtracking_m"])
    assert np.all(np.abs(b) > 0.3)
    np.testing.assert_allclose(a, b, rtol=0.05, atol=0.02)


def _flat(s):
    return np.concatenate([s.xyz[0].ravel(), s.euler[0].ravel(), s.w6[0].ravel(), s.omega[0].ravel()])


def test_stepping_agrees_with_a_tight_scipy_reference():
    """4 s braked, steered run of the tractor-semitrailer: the fixed-step kernel against solve_ivp (Radau,
    rtol 1e-9) of the continuous right-hand side; first-order convergence."""
    from scipy.integrate import solve_ivp
    from artic_env.dynamics import spatial
    v = load_vehicle("tractor-semitrailer")
    p = dyn.build_params(v, mu=0.8, model="spatial")
    s0 = dyn.initial_state(p, speed=18.0)
    s0.steer[0, 0] = math.radians(2.0)  # steering held (the reference has no rate limit)
    i = dyn.Inputs.zeros(p)
    i.steer[0, 0] = math.radians(2.0)
    i.brake[:] = 3000.0  # rolling: no wheel locks

    def f(t, x):
        out = np.zeros_like(x)
        spatial.rhs_single(x, s0.steer[0], 0.0, i.brake[0], p.unit[0], p.axle[0], p.coup[0], p.mu[0], p.misc[0],
                           p.sunit[0], p.siinv[0], p.swheel[0], p.axle_unit, p.tyre_model, out)
        return out

    T = 4.0
    ref = solve_ivp(f, (0, T), _flat(s0), method="Radau", rtol=1e-9, atol=1e-9).y[:, -1]
    U = p.n_units
    errs = []
    for nsub in (10, 40):
        x = _flat(run_steps(s0, i, p, int(T / 0.05), substeps=nsub))
        pos_err = max(np.abs(x[3 * k:3 * k + 2] - ref[3 * k:3 * k + 2]).max() for k in range(U))
        errs.append(pos_err)
        if nsub == 10:
            assert pos_err < 0.06  # after 60 m of curved, braked travel
            assert np.degrees(np.abs(x[3 * U:6 * U] - ref[3 * U:6 * U]).max()) < 0.05  # roll, pitch, yaw
            assert np.abs(x[6 * U:12 * U] - ref[6 * U:12 * U]).max() < 5e-3  # body velocities
    assert errs[1] < errs[0] / 3.0
    # the reference keeps the joint closed without any projection: the constraint solve is consistent
    xyz = ref[:3 * U].reshape(U, 3)
    eul = ref[3 * U:6 * U].reshape(U, 3)
    hb = p.sunit[0, :, SU_H]  # body CG heights
    g0 = xyz[0] + _rot(eul[0]) @ np.array([v.couplings[0].front_x_m, 0, v.couplings[0].height_m - hb[0]])
    g1 = xyz[1] + _rot(eul[1]) @ np.array([v.couplings[0].rear_x_m, 0, v.couplings[0].height_m - hb[1]])
    assert np.linalg.norm(g0 - g1) < 1e-5


def test_combined_slip_tyre_option_with_the_spatial_model():
    """The linear tyre is car-trailer's own; the brush (combined-slip) tyre is one vehicle key away."""
    sc = load_scenario("brake-bend", {"model": "spatial", "brake_on": "tractor", "vehicle.tyre_model": "brush"})
    assert sc.vehicle.tyre_model == "brush"
    res = run(sc)
    assert res.ok and res.summary["jackknife"]
    p = dyn.build_params(sc.vehicle, mu=0.7, model="spatial")
    assert p.tyre_model == 0
    slip = res.columns["unit0_axle0L_slip"]
    assert slip.min() < -0.99  # the tractor's wheels lock


def test_a_spatial_rollover_lifts_the_wheels_then_stops_with_a_clear_error(tmp_path):
    """A semitrailer with its CG raised to 2.6 m in a 50 m circle at 55 km/h capsizes in the spatial model
    (the yaw-roll model only lifts its wheels). The run keeps its rows and names the cause."""
    res = run(load_scenario("circle", {"model": "spatial", "radius_m": 50.0, "speed_kmh": 55.0, "mu": 0.9,
                                       "duration_s": 40.0, "vehicle.units.1.cg_height_m": 2.6}))
    assert isinstance(res.error, dyn.TippedOverError)
    assert "tipped over" in str(res.error) and res.error.env == 0
    assert res.summary["rollover"]
    t_roll = dict(res.events)["rollover"]
    assert t_roll < res.columns["t"][-1]  # the wheels lifted before the body tipped
    assert abs(np.degrees(res.columns["unit1_roll"][-1])) > 30
    assert np.isfinite(np.column_stack(list(res.columns.values()))).all()
    from artic_env.cli import main
    assert main(["simulate", "circle", "--quiet", "--set", "model=spatial", "--set", "radius_m=50", "--set",
                 "speed_kmh=55", "--set", "mu=0.9", "--set", "vehicle.units.1.cg_height_m=2.6",
                 "--csv", str(tmp_path / "r.csv")]) == 1
    assert (tmp_path / "r.csv").read_text().count("\n") > 50


def test_a_numerical_blow_up_is_not_reported_as_a_capsize():
    """One substep per 0.05 s is unstable for the truck's suspension: that must read as divergence, with the
    hint to refine the step, not as a rollover."""
    p = dyn.build_params(load_vehicle("tractor-semitrailer"), model="spatial")
    s = dyn.initial_state(p, speed=20.0)
    inp = dyn.Inputs.zeros(p)
    inp.steer[:, 0] = 0.02
    with pytest.raises(dyn.NonFiniteStateError, match="more substeps") as e:
        run_steps(s, inp, p, 100, substeps=1)
    assert not isinstance(e.value, dyn.TippedOverError)


@pytest.mark.parametrize("name", ["car-trailer", "tractor-semitrailer", "b-double", "a-double", "a-triple"])
def test_every_vehicle_stands_in_equilibrium(name):
    """Spring preloads balance every unit (drawbar dollies over their own axles): standing still nothing moves,
    and a drawbar carries no vertical force."""
    v = load_vehicle(name)
    p = dyn.build_params(v, mu=0.8, model="spatial")
    s0 = dyn.initial_state(p)
    s = run_steps(s0, dyn.Inputs.zeros(p), p, 100)
    np.testing.assert_allclose(s.fz, p.swheel[..., SW_F0], atol=1.0)
    np.testing.assert_allclose(s.xyz, s0.xyz, atol=1e-6)
    assert s.fz.sum() == pytest.approx(v.total_mass_kg * G, rel=1e-9)
    for j, c in enumerate(v.couplings):
        if c.kind == "drawbar":
            assert abs(s.hitch3[0, j, 2]) < 1e-6


def test_left_and_right_turns_mirror_exactly():
    v = load_vehicle("a-double")
    out = []
    for sign in (1.0, -1.0):
        p = dyn.build_params(v, mu=0.8, model="spatial")
        inp = dyn.Inputs.zeros(p)
        inp.steer[0, 0] = sign * math.radians(2.0)
        inp.brake[:] = 2000.0
        out.append(run_steps(dyn.initial_state(p, speed=15.0), inp, p, 60))
    a, b = out
    np.testing.assert_allclose(a.xyz[0, :, 1], -b.xyz[0, :, 1], atol=1e-9)
    np.testing.assert_allclose(a.xyz[0, :, [0, 2]], b.xyz[0, :, [0, 2]], atol=1e-9)
    np.testing.assert_allclose(a.euler[0, :, [0, 2]], -b.euler[0, :, [0, 2]], atol=1e-12)
    np.testing.assert_allclose(a.fz[0], b.fz[0, :, ::-1], rtol=1e-9)
    assert abs(a.yaw[0, 0]) > 0.15


def test_standing_on_a_grade_and_on_camber():
    """Braked on a 10 % grade: the tyres hold m g sin(grade) along the road, carry m g cos(grade), and the load
    moves to the rear; on a 5 % camber the body rolls towards the low side as in the yaw-roll model."""
    v = load_vehicle("tractor-semitrailer")
    gr = math.atan(0.10)
    p = dyn.build_params(v, mu=0.8, model="spatial").with_road(grade_rad=gr)
    inp = dyn.Inputs.zeros(p)
    inp.brake[:] = 1e5
    s = run_steps(dyn.initial_state(p), inp, p, 100)
    W = v.total_mass_kg * G
    assert s.fz.sum() == pytest.approx(W * math.cos(gr), rel=2e-3)
    assert s.tyre[0, :, :, dyn.T_FX].sum() == pytest.approx(W * math.sin(gr), rel=2e-3)
    assert abs(s.vel[0, 0, 0]) < 0.02  # locked wheels creep a little: slip is regularised below v_low
    # uphill: the tyres hold the vehicle at ground level, below the CG: load moves to the rear, nose up
    assert s.pitch[0, 0] < 0
    f0 = p.swheel[0, :, :, SW_F0].sum(axis=1) * math.cos(gr)
    assert s.fz[0, 0].sum() < f0[0] - 500 and s.fz[0, 2:].sum() > f0[2:].sum() + 500
    cb = math.atan(0.05)
    roll = {}
    for model in dyn.MODELS:
        p = dyn.build_params(v, mu=0.8, model=model).with_road(camber_rad=cb)
        roll[model] = run_steps(dyn.initial_state(p), inp, p, 100).roll[0]
    assert (roll["spatial"] > 0).all() == (roll["yaw-roll"] > 0).all()
    np.testing.assert_allclose(roll["spatial"], roll["yaw-roll"], rtol=0.1)


def test_fifth_wheel_couples_roll_about_the_tractor_axis_only():
    """At 90 degrees articulation a trailer roll offset is a pitch of the kingpin, which a fifth wheel leaves
    free: the tractor must not be rolled by it (a roll-difference coupling would tilt it by about 2 deg)."""
    v = load_vehicle("tractor-semitrailer")
    p = dyn.build_params(v, mu=0.8, model="spatial")
    s = dyn.initial_state(p)
    c = v.couplings[0]
    hb = p.sunit[0, :, SU_H]
    hitch = s.xyz[0, 0] + _rot(s.euler[0, 0]) @ np.array([c.front_x_m, 0, c.height_m - hb[0]])
    s.euler[0, 1] = [math.radians(0.5), 0.0, math.pi / 2]
    s.xyz[0, 1] = hitch - _rot(s.euler[0, 1]) @ np.array([c.rear_x_m, 0, c.height_m - hb[1]])
    inp = dyn.Inputs.zeros(p)
    inp.brake[:] = 1e5
    s = run_steps(s, inp, p, 20)
    assert abs(s.roll[0, 0]) < math.radians(0.05)
    assert abs(s.roll[0, 1]) < math.radians(0.5)  # the trailer's own springs bring it back
