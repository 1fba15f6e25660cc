"""Physics of the batched yaw-roll core against numbers from outside the code."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from artic_env.dynamics import (G, Inputs, NonFiniteStateError, build_params, initial_state, static_loads, step,
                                articulation, T_FX, T_FY, T_FZ)
from artic_env.dynamics import common, yawroll
from artic_env.vehicles import load_vehicle, list_vehicles

from conftest import tractor_only


def run(state, inputs, params, seconds, dt=0.05, substeps=10):
    for _ in range(int(round(seconds / dt))):
        state = step(state, inputs, params, dt, substeps)
    return state


# ---------------------------------------------------------------------------------------------
# vertical loads
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list_vehicles())
def test_static_loads_sum_to_weight(name):
    v = load_vehicle(name)
    p = build_params(v)
    fz = static_loads(p)[0]
    assert fz.sum() == pytest.approx(v.total_mass_kg * G, rel=1e-9)
    assert (fz > 0).all()


def test_static_loads_match_hand_calculation():
    """Seed 001 eqs 18-21 for the tractor-semitrailer: trailer group share m2 g d / e, kingpin the rest,
    drive axle from the tractor's moment balance, steer axle the remainder."""
    v = load_vehicle("tractor-semitrailer")
    tr, st = v.units
    cpl = v.couplings[0]
    m1, m2 = tr.mass_kg, st.mass_kg
    x_group = np.mean([a.x_m for a in st.axles])
    e = cpl.rear_x_m - x_group  # kingpin to trailer group centre
    d = cpl.rear_x_m  # kingpin to trailer CG
    trailer_axles = m2 * G * d / e
    kingpin = m2 * G - trailer_axles
    xs, xd = tr.axles[0].x_m, tr.axles[1].x_m
    wb = xs - xd
    drive = (m1 * G * xs + kingpin * (xs - cpl.front_x_m)) / wb
    steer = (m1 + m2) * G - trailer_axles - drive
    fz = static_loads(build_params(v))[0].sum(axis=1)
    assert fz[0] == pytest.approx(steer, rel=1e-9)
    assert fz[1] == pytest.approx(drive, rel=1e-9)
    np.testing.assert_allclose(fz[2:], trailer_axles / 3, rtol=1e-9)


def test_loads_sum_to_weight_while_braking_in_a_turn():
    p = build_params(load_vehicle("tractor-semitrailer"))
    s = initial_state(p, speed=20.0)
    i = Inputs.zeros(p)
    i.steer[:, 0] = math.radians(2.0)
    i.brake[:] = 6000.0
    for _ in range(40):
        s = step(s, i, p)
        total = s.fz.sum()
        assert total == pytest.approx(p.total_mass()[0] * G, rel=2e-3)
    # load moved forward on the tractor under braking, outward in the left turn
    fz0 = static_loads(p)[0]
    assert s.fz[0, 0].sum() > fz0[0].sum() * 1.03
    assert s.fz[0, 0, 1] > s.fz[0, 0, 0]


# ---------------------------------------------------------------------------------------------
# limits and symmetry
# ---------------------------------------------------------------------------------------------
def test_tyre_forces_stay_inside_friction_circle():
    p = build_params(load_vehicle("tractor-semitrailer"), 3, mu=np.array([0.3, 0.6, 0.9]))
    s = initial_state(p, speed=22.0)
    i = Inputs.zeros(p)
    i.steer[:, 0] = math.radians(4.0)
    i.brake[:, :2] = 25000.0  # tractor wheels lock
    i.brake[:, 2:] = 8000.0
    worst = 0.0
    for _ in range(80):
        s = step(s, i, p)
        f = np.hypot(s.tyre[..., T_FX], s.tyre[..., T_FY])
        fz = s.tyre[..., T_FZ]
        lim = p.mu * np.maximum(fz, 1e-9)
        worst = max(worst, float((f / lim)[fz > 100].max()))
    assert worst <= 1.0 + 1e-9
    assert worst > 0.99  # the locked wheels really are at the limit


@pytest.mark.parametrize("mu", [0.3, 0.5, 0.8])
def test_all_wheels_locked_decelerate_at_mu_g(mu):
    p = build_params(load_vehicle("tractor-semitrailer"), mu=mu)
    s = initial_state(p, speed=25.0)
    i = Inputs.zeros(p)
    i.brake[:] = 1e6  # far above capacity: clipped to each brake's maximum, which locks every wheel at these mu
    ts, us = [], []
    for _ in range(int(12 / 0.05)):
        s = step(s, i, p)
        ts.append(s.t[0]); us.append(s.vel[0, 0, 0])
    ts, us = np.array(ts), np.array(us)
    m = (us < 20) & (us > 3)
    decel = -np.polyfit(ts[m], us[m], 1)[0]
    assert decel == pytest.approx(mu * G, rel=0.02)
    assert (s.omega == 0).all()


def test_brakes_to_standstill_without_chatter_or_nan():
    p = build_params(load_vehicle("tractor-semitrailer"), mu=0.8)
    s = initial_state(p, speed=15.0)
    i = Inputs.zeros(p)
    i.brake[:] = 12000.0  # partial, then locking as the load shifts; the vehicle stops
    speeds = []
    for _ in range(int(12 / 0.05)):
        s = step(s, i, p)
        speeds.append(s.vel[0, :, 0].copy())
    speeds = np.array(speeds)
    assert abs(speeds[-1]).max() < 1e-3
    stopped = np.argmax(speeds[:, 0] < 0.01)
    assert stopped > 0
    after = speeds[stopped:]
    assert after.min() > -0.02  # no rolling backwards
    assert (np.abs(np.diff(after[:, 0])) < 0.02).all()  # no oscillation once stopped


def test_symmetric_straight_run_does_not_drift():
    p = build_params(load_vehicle("a-double") if "a-double" in list_vehicles() else load_vehicle("tractor-semitrailer"))
    s = initial_state(p, speed=25.0)
    i = Inputs.zeros(p)
    i.drive[:] = 5000.0
    s = run(s, i, p, 4.0)
    i.drive[:] = 0.0
    i.brake[:] = 15000.0
    s = run(s, i, p, 6.0)
    assert abs(s.pos[0, 1]) < 1e-9
    assert np.abs(s.yaw).max() < 1e-12
    assert np.abs(s.roll).max() < 1e-12


# ---------------------------------------------------------------------------------------------
# linear handling: single-track yaw-rate gain
# ---------------------------------------------------------------------------------------------
def test_tractor_yaw_rate_gain_matches_single_track_model():
    """r/delta = u / (L + K_us u^2), K_us = m_f/C_f - m_r/C_r (docs/references.md), within 2 %."""
    v = tractor_only()
    steer_ax, drive_ax = v.units[0].axles
    tyre_f, tyre_r = v.tyres[steer_ax.tyre], v.tyres[drive_ax.tyre]
    L = steer_ax.x_m - drive_ax.x_m
    m = v.units[0].mass_kg
    m_f = m * (-drive_ax.x_m) / L
    m_r = m * steer_ax.x_m / L
    C_f = tyre_f.cornering_coeff_per_rad * m_f * G  # cornering stiffness is normalised by load
    C_r = tyre_r.cornering_coeff_per_rad * m_r * G
    K_us = m_f / C_f - m_r / C_r
    assert K_us > 0.002  # understeer: the test is not the trivial neutral-steer case
    speeds = np.array([8.0, 15.0, 22.0, 28.0])
    p = build_params(v, len(speeds))
    s = initial_state(p, speed=speeds)
    i = Inputs.zeros(p)
    d = math.radians(0.5)
    i.steer[:, 0] = d
    s.steer[:, 0] = d
    s = run(s, i, p, 6.0)
    u = s.vel[:, 0, 0]
    gain = s.vel[:, 0, 2] / d
    expected = u / (L + K_us * u ** 2)
    np.testing.assert_allclose(gain, expected, rtol=0.02)
    # and it is not the neutral-steer gain at the higher speeds
    assert (np.abs(gain[2:] / (u[2:] / L) - 1) > 0.1).all()


# ---------------------------------------------------------------------------------------------
# integrator accuracy against a tight scipy reference
# ---------------------------------------------------------------------------------------------
def _flat(s):
    return np.concatenate([s.pos[0], s.yaw[0], s.roll[0], s.vel[0, 0, :2], s.vel[0, :, 2], s.vel[0, :, 3],
                           s.omega[0].ravel(), s.fz[0].ravel()])


def test_integrator_agrees_with_scipy_reference():
    p = build_params(load_vehicle("tractor-semitrailer"))
    U = p.n_units
    s0 = initial_state(p, speed=18.0)
    i = Inputs.zeros(p)
    d = math.radians(1.5)
    i.steer[:, 0] = d
    s0.steer[:, 0] = d
    i.brake[:] = 2500.0

    def f(t, x):
        out = np.zeros_like(x)
        yawroll.rhs_single(x, s0.steer[0], 0.0, i.brake[0], p.unit[0], p.axle[0], p.coup[0], p.mu[0], p.misc[0],
                           p.uminv[0], p.usup[0], p.axle_unit, p.front_coupling_vert, p.tyre_model, out)
        return out

    T = 4.0
    ref = solve_ivp(f, (0, T), _flat(s0), method="Radau", rtol=1e-9, atol=1e-9).y[:, -1]
    errs = []
    for nsub in (10, 40):
        x = _flat(run(s0, i, p, T, substeps=nsub))
        errs.append(np.abs(x[:2] - ref[:2]).max())
        if nsub == 10:  # default substeps: a few centimetres after 60 m of curved, braked travel
            assert errs[-1] < 0.06
            assert np.degrees(np.abs(x[2:2 + U] - ref[2:2 + U]).max()) < 0.05
            o = 2 + 2 * U
            assert np.abs(x[o:o + 2] - ref[o:o + 2]).max() < 5e-3  # u, v of the tractor
            assert np.abs(x[o + 2:o + 2 + U] - ref[o + 2:o + 2 + U]).max() < 1e-4  # yaw rates
    # first-order convergence: four times the substeps, a quarter of the error
    assert errs[1] < errs[0] / 3.0


# ---------------------------------------------------------------------------------------------
# batching
# ---------------------------------------------------------------------------------------------
def test_batch_equals_single_runs_with_per_env_parameters():
    v = load_vehicle("tractor-semitrailer")
    mus = np.array([0.3, 0.55, 0.9])
    speeds = np.array([12.0, 18.0, 24.0])
    p = build_params(v, 3, mu=mus)
    s = initial_state(p, speed=speeds)
    i = Inputs.zeros(p)
    i.steer[:, 0] = np.radians([1.0, 2.0, -1.5])
    i.brake[:] = np.array([3000.0, 9000.0, 20000.0])[:, None, None]
    batch = run(s, i, p, 3.0)
    for n in range(3):
        pn = build_params(v, 1, mu=mus[n])
        sn = initial_state(pn, speed=speeds[n])
        iN = Inputs(i.steer[n:n + 1].copy(), i.drive[n:n + 1].copy(), i.brake[n:n + 1].copy())
        single = run(sn, iN, pn, 3.0)
        for name in ("pos", "yaw", "roll", "vel", "omega", "fz"):
            np.testing.assert_array_equal(getattr(batch, name)[n], getattr(single, name)[0])
    assert len({round(float(x), 6) for x in batch.pos[:, 0]}) == 3


def test_per_env_mass_changes_the_response():
    v = load_vehicle("tractor-semitrailer")
    from artic_env.vehicles import load_vehicle as lv
    empty = lv("tractor-semitrailer", {"units.1.mass_kg": 8000, "units.1.sprung_mass_kg": 6000,
                                       "units.1.yaw_inertia_kgm2": 130000, "units.1.cg_height_m": 1.3})
    p = build_params([v, empty])
    s = initial_state(p, speed=20.0)
    i = Inputs.zeros(p)
    i.brake[:] = 8000.0
    s = run(s, i, p, 2.0)
    assert s.vel[1, 0, 0] < s.vel[0, 0, 0] - 1.0  # the empty combination stops quicker


# ---------------------------------------------------------------------------------------------
# errors
# ---------------------------------------------------------------------------------------------
def test_non_finite_state_names_env_time_and_quantity():
    p = build_params(load_vehicle("tractor-semitrailer"), 3)
    s = initial_state(p, speed=10.0)
    s.vel[2, 1, 1] = np.nan
    with pytest.raises(NonFiniteStateError) as e:
        step(s, Inputs.zeros(p), p)
    assert e.value.env == 2
    assert "environment 2" in str(e.value) and "t = 0.000" in str(e.value)


def test_non_finite_input_is_rejected():
    p = build_params(load_vehicle("tractor-semitrailer"), 2)
    s = initial_state(p, speed=10.0)
    i = Inputs.zeros(p)
    i.brake[1, 0, 1] = np.inf
    with pytest.raises(ValueError, match="brake.*environment 1"):
        step(s, i, p)


def test_step_is_pure():
    p = build_params(load_vehicle("tractor-semitrailer"), 2)
    s = initial_state(p, speed=10.0)
    before = s.copy()
    step(s, Inputs.zeros(p), p)
    for name in ("pos", "vel", "omega", "fz", "t"):
        np.testing.assert_array_equal(getattr(s, name), getattr(before, name))


def test_split_mu_braking_yaws_towards_the_high_friction_side():
    """More braking force on the left (high mu) side gives a yaw moment to the left."""
    v = load_vehicle("tractor-semitrailer")
    mu = np.full((1, v.n_axles, 2), 0.8)
    mu[:, :, 1] = 0.2
    p = build_params(v, 1, mu=mu)
    s = initial_state(p, speed=20.0)
    i = Inputs.zeros(p)
    i.brake[:] = 12000.0
    s = run(s, i, p, 1.5)
    assert s.vel[0, 0, 2] > 0.02 and s.yaw[0, 0] > 0.01
    mirrored = build_params(v, 1, mu=mu[:, :, ::-1].copy())
    s2 = run(initial_state(mirrored, speed=20.0), i, mirrored, 1.5)
    assert s2.yaw[0, 0] == pytest.approx(-s.yaw[0, 0], rel=1e-6)


def test_sliding_wheel_without_brake_spins_up_to_rolling_within_a_step():
    """A wheel turning slower than the road with no torque on it must spin up to (nearly) free rolling
    in milliseconds (I omega' = -R F_x with F_x at the friction limit), not flip-flop about it."""
    p = build_params(load_vehicle("tractor-semitrailer"), mu=0.3)
    s = initial_state(p, speed=2.25)
    s.omega[:] = 0.8 * s.omega
    s = step(s, Inputs.zeros(p), p)
    rolling = s.vel[0, p.axle_unit, 0] / p.axle_field("r")[0]  # u / R per axle
    np.testing.assert_allclose(s.omega[0], np.repeat(rolling[:, None], 2, axis=1), rtol=0.01)
    s2 = step(s, Inputs.zeros(p), p)
    np.testing.assert_allclose(s2.omega, s.omega, rtol=0.005)


def test_overbraked_wheel_locks_as_fast_as_its_inertia_allows():
    p = build_params(load_vehicle("tractor-semitrailer"), mu=0.8)
    s = initial_state(p, speed=20.0)
    i = Inputs.zeros(p)
    i.brake[:, 1] = 1e6  # drive axle: capacity 30 kN m against about 0.8 * 54 kN * 0.52 m = 22 kN m of grip
    for k in range(10):
        s = step(s, i, p, dt=0.05)
        if (s.omega[0, 1] == 0).all():
            break
    # I omega / (T_b - mu F_z R) = 24 * 38 / (30000 - 22500) ~ 0.12 s
    assert (s.omega[0, 1] == 0).all() and 0.05 <= s.t[0] <= 0.25


@pytest.mark.parametrize("model", [0, 1])  # brush, linear
def test_closed_form_wheel_update_solves_the_backward_euler_equation(model):
    """The closed-form wheel update (tyre in its linear range) is the root of the full residual and
    agrees with the iterative solver where that converged; outside its range it defers to the iterative
    solver."""
    rng = np.random.default_rng(3)
    R, Iw, h, cs, ca, vlow = 0.52, 24.0, 0.005, 8.0, 6.0, 0.5
    used = 0
    for _ in range(3000):
        u = rng.choice([rng.uniform(-30, 30), rng.uniform(-0.6, 0.6)])
        om = u / R * (1 + rng.normal(0, 0.02)) + rng.normal(0, 0.05)
        v = rng.normal(0, 0.03) * max(abs(u), vlow)
        fz = rng.uniform(0.0, 60000.0) if rng.random() > 0.02 else 0.0
        mu = rng.uniform(0.2, 1.0)
        tdrive = rng.choice([0.0, rng.uniform(-3000, 6000)])
        tb = rng.choice([0.0, rng.uniform(0, 20000)])
        fx0, fy0 = common.wheel_eval(om, u, v, R, fz, mu, cs, ca, vlow, model)
        x, fx, fy = common.wheel_update(om, tdrive, tb, u, v, R, Iw, h, fz, mu, cs, ca, vlow, model)
        xb, fxb, fyb = common.wheel_bracketed(om, tdrive, tb, fx0, fy0, u, v, R, Iw, h, fz, mu, cs, ca, vlow, model)
        tq = tdrive - tb if om > 0 else tdrive + tb
        ok = common.wheel_linear(om, tq, u, v, R, Iw, h, fz, mu, cs, ca, vlow, model)[0]
        if ok:
            used += 1
            assert (fx, fy) == common.wheel_eval(x, u, v, R, fz, mu, cs, ca, vlow, model)
            residual = Iw * (x - om) - h * (tq - R * fx)
            assert abs(residual) < 1e-9 * h * (abs(tq) + R * abs(fx) + 1.0) + 1e-12 * Iw * abs(om)
            # the iterative solver stops at its tolerance or after 6 steps: the closed form is never worse
            residual_b = Iw * (xb - om) - h * (tq - R * fxb)
            assert abs(residual) <= abs(residual_b) + 1e-12 * Iw * abs(om)
            if abs(residual_b) < 1e-6 * h * (abs(tq) + 1.0):
                assert x == pytest.approx(xb, rel=1e-6, abs=1e-6)
        else:
            assert (x, fx, fy) == (xb, fxb, fyb)
    assert 1000 < used < 2900  # both paths exercised


def test_wheel_steer_cosines_match_the_angles():
    """The kernel's algebraic cos/sin of the Ackermann wheel angles equal those of the angles themselves."""
    ax = build_params(load_vehicle("tractor-semitrailer")).axle[0]
    A = ax.shape[0]
    for d in np.radians([-30.0, -4.0, -1e-8, 0.0, 1e-8, 0.3, 4.0, 30.0]):
        dw, cw, sw = np.zeros((A, 2)), np.ones((A, 2)), np.zeros((A, 2))
        common.wheel_steer(np.full(A, d), ax, A, dw, cw, sw)
        np.testing.assert_allclose(cw, np.cos(dw), rtol=0, atol=1e-15)
        np.testing.assert_allclose(sw, np.sin(dw), rtol=0, atol=1e-15)
        if d != 0.0:
            assert (dw[0] != d).all() or abs(d) < 1e-6  # the steer axle is Ackermann
