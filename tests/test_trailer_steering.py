"""Path-following trailer steering (seed 001 section 5) on every multi-trailer combination: the seed's
roundabout per unit, what the steer limits allow, and ArticTrailerSteer-v0 success."""
import math

import gymnasium as gym
import numpy as np
import pytest

import artic_env  # noqa: F401
from artic_env.control.stability import make_controller
from artic_env.control.trailer_steering import PathFollowing
from artic_env.scenarios import load_scenario, run
from artic_env.vehicles import load_vehicle

MULTI = ("b-double", "a-double", "a-triple")
# seed 001 section 5: dollies and B-trailers 33.5 deg, A-trailer (semitrailer) axles 16.7/16.7/23.5 deg
LIMITS = {"dolly": [33.5, 33.5], "b-trailer": [33.5, 33.5, 33.5], "semitrailer": [16.7, 16.7, 23.5]}


def roundabout(vehicle, law, meet=True):
    sc = load_scenario("roundabout-450", {"trailer_steering": law})
    sc.vehicle = load_vehicle(vehicle)
    if not meet:  # the law without meeting a saturated towed unit half-way
        orig = PathFollowing.__init__

        def init(self, params, **kw):
            orig(self, params, **kw)
            self.meet = False
        PathFollowing.__init__ = init
        try:
            return sc, run(sc)
        finally:
            PathFollowing.__init__ = orig
    return sc, run(sc)


def per_unit(sc, res):
    """Per trailing unit: steady off-tracking of its rear end (median over the samples with the rear end
    at least 90 degrees into the circle and the tractor's front axle not yet out of it; None when the
    rear end never gets there, i.e. the unsteered unit spirals in), and its peak over the run."""
    p, c = sc.params, res.columns
    arc_end = p["approach_m"] + math.radians(p["sweep_deg"]) * p["radius_m"]
    steady, peak = [], []
    for i in range(1, sc.vehicle.n_units):
        phi = np.unwrap(np.arctan2(c[f"unit{i}_rear_y"] - p["radius_m"], c[f"unit{i}_rear_x"] - p["approach_m"]))
        m = (phi + math.pi / 2 >= math.radians(90.0)) & (c["s_m"] <= arc_end)
        off = c[f"offtracking{i}_m"]
        steady.append(float(np.median(off[m])) if m.sum() > 40 else None)
        peak.append(float(np.max(np.abs(off))))
    return steady, peak


@pytest.mark.parametrize("name", MULTI + ("tractor-semitrailer",))
def test_every_trailing_unit_steers_within_seed_001_limits(name):
    v = load_vehicle(name)
    for u in v.units[1:]:
        assert all(a.steerable for a in u.axles), f"{name}: {u.name} has fixed axles"
        assert [a.steer_max_deg for a in u.axles] == LIMITS[u.kind], (name, u.name)


def test_zero_command_is_the_unsteered_vehicle():
    """A steerable axle commanded zero is a fixed axle: the unsteered run of a vehicle equals the run of
    the same vehicle with its trailer axles made non-steerable."""
    sc, res = roundabout("a-double", "unsteered")
    import dataclasses
    v = load_vehicle("a-double")
    units = [v.units[0]] + [dataclasses.replace(u, axles=[dataclasses.replace(a, steer_max_deg=0.0, steer_rate_max_dps=0.0)
                                                        for a in u.axles]) for u in v.units[1:]]
    sc2 = load_scenario("roundabout-450", {"trailer_steering": "unsteered"})
    sc2.vehicle = dataclasses.replace(v, units=units)
    assert not any(a.steerable for u in sc2.vehicle.units[1:] for a in u.axles)
    res2 = run(sc2)
    for i in range(1, 4):
        np.testing.assert_allclose(res.columns[f"offtracking{i}_m"], res2.columns[f"offtracking{i}_m"], atol=1e-9)


# largest steady |off-tracking| of any trailing unit in roundabout-450 with path-following; the brief's
# 0.3 m is met by the tractor-semitrailer and the A-double; for the B-double and the A-triple the
# seed's A-trailer limits do not allow it in a 12.5 m roundabout (see test_b_double_rear_trailer_...
# and the trailer_steering docstring): measured 0.47 m and 0.34 m
BOUND = {"tractor-semitrailer": 0.05, "a-double": 0.05, "b-double": 0.5, "a-triple": 0.38}


@pytest.mark.parametrize("name", MULTI + ("tractor-semitrailer",))
def test_roundabout_path_following_keeps_every_unit_on_the_fifth_wheel_path(name):
    sc, unst = roundabout(name, "unsteered")
    sc, pf = roundabout(name, "path-following")
    u_steady, u_peak = per_unit(sc, unst)
    steady, peak = per_unit(sc, pf)
    assert all(s is not None for s in steady)
    for i, (s, p, us, up) in enumerate(zip(steady, peak, u_steady, u_peak), start=1):
        assert abs(s) <= BOUND[name], (name, i, s)
        if us is None:
            # unsteered, this unit has no steady state: the chain spirals in and folds onto the contact
            # limits (a jack-knife), so there is no steady value to compare with
            assert unst.summary["jackknife"], (name, i)
            continue
        assert abs(us) > 2.0, (name, i, us)
        assert abs(s) <= 0.2 * abs(us), (name, i, s, us)
        assert p <= BOUND[name] + 0.1, (name, i, p)  # no entry or exit transient beyond the steady error
    assert not pf.summary["jackknife"]


def test_b_double_rear_trailer_cannot_track_within_its_a_trailer_limits():
    """With the B-trailer on the path (no meeting half-way) the rear trailer's axles sit at their seed 001
    limits and its rear end stays far inside: 0.3 m is out of reach; meeting half-way splits the error."""
    sc, res = roundabout("b-double", "path-following", meet=False)
    steady, _ = per_unit(sc, res)
    assert abs(steady[0]) < 0.06 and steady[1] > 0.8
    steer = [res.columns[f"unit2_axle{k}_steer_deg"][-600:-300] for k in range(3)]
    for s, lim in zip(steer, (16.7, 16.7, 23.5)):
        assert np.all(np.abs(s) > lim - 0.05)
    sc, met = roundabout("b-double", "path-following")
    s2, _ = per_unit(sc, met)
    assert max(abs(x) for x in s2) < 0.6 * steady[1]
    assert abs(abs(s2[0]) - abs(s2[1])) < 0.1  # settled at e_lead = -e_rear


def episodes(vehicle, controller, n, seed, steps):
    env = gym.make_vec("ArticTrailerSteer-v0", num_envs=n, vehicle=vehicle, max_episode_steps=steps,
                       autoreset_mode="same_step")
    ctrl = make_controller(controller, env)
    obs, _ = env.reset(seed=seed)
    done = np.zeros(n, bool)
    success = np.zeros(n, bool)
    for _ in range(steps + 1):
        obs, r, term, trunc, info = env.step(ctrl(obs))
        new = (term | trunc) & ~done
        if new.any():
            success[new] = info["final_info"]["is_success"][new]
        done |= term | trunc
        if done.all():
            break
    env.close()
    return success


@pytest.mark.parametrize("name", MULTI)
def test_trailer_steer_env_path_following_succeeds_on_every_combination(name):
    # 10 episodes of at most 25 s on unseen seeds: measured (100 episodes of 60 s, seeds 100000+)
    # 100 % with path-following and 0 % unsteered on each vehicle
    pf = episodes(name, "path-following", 10, 100000, 500)
    assert pf.sum() >= 9, pf
    un = episodes(name, "unsteered", 10, 100000, 500)
    assert un.sum() <= 3, un


def no_slip_angles(unit, x_h, R_k, R_e):
    """Steady turn without tyre slip, unit's coupling (at x_h) on radius R_k and rear end on R_e about
    the centre: the unit turns about the point d behind the coupling and y to the side,
    d = (L^2 + R_k^2 - R_e^2) / (2 L), y = sqrt(R_k^2 - d^2), and axle a needs
    tan(delta_a) = (x_h - d - x_a) / y. Returns the angles (deg) and the turn centre (x, y) in the unit frame."""
    L = x_h - unit.rear_x_m
    d = (L ** 2 + R_k ** 2 - R_e ** 2) / (2 * L)
    y = math.sqrt(R_k ** 2 - d ** 2)
    return [math.degrees(math.atan((x_h - d - a.x_m) / y)) for a in unit.axles], (x_h - d, y)


def hitch0_radius(v, R_front):
    tr = v.units[0]
    x_rear = float(np.mean([a.x_m for a in tr.axles if not a.steerable]))
    R_rear = math.sqrt(R_front ** 2 - (tr.axles[0].x_m - x_rear) ** 2)
    return math.hypot(R_rear, v.couplings[0].front_x_m - x_rear)


def test_no_slip_steer_angles_show_which_semitrailers_the_seed_limits_can_hold_on_the_path():
    """The docstring's argument, from geometry alone (roundabout-450: front axle on 11.475 m). The
    tractor-semitrailer's trailer needs angles inside 16.7/16.7/23.5; the A-triple's first semitrailer
    (kingpin 9.33 m ahead of its tri-axle) and the B-double's rear trailer (kingpin on the B-trailer's
    fifth wheel, inside the path) need more, so their rear ends can only be held near the path by tyre
    scrub (and the unit ahead meeting them half-way), not kinematically."""
    R = load_scenario("roundabout-450").params["radius_m"]
    ts = load_vehicle("tractor-semitrailer")
    Rh = hitch0_radius(ts, R)
    ang, _ = no_slip_angles(ts.units[1], ts.couplings[0].rear_x_m, Rh, Rh)
    assert all(abs(d) < a.steer_max_deg for d, a in zip(ang, ts.units[1].axles)), ang
    at = load_vehicle("a-triple")
    Rh = hitch0_radius(at, R)
    ang, _ = no_slip_angles(at.units[1], at.couplings[0].rear_x_m, Rh, Rh)
    assert ang[2] > at.units[1].axles[2].steer_max_deg + 3.0 and ang[1] > at.units[1].axles[1].steer_max_deg, ang
    bd = load_vehicle("b-double")
    Rh = hitch0_radius(bd, R)
    lead, rear = bd.units[1], bd.units[2]
    ang1, (xo, yo) = no_slip_angles(lead, bd.couplings[0].rear_x_m, Rh, Rh)
    assert all(abs(d) < a.steer_max_deg for d, a in zip(ang1, lead.axles))  # the B-trailer can track
    R_fw = math.hypot(bd.couplings[1].front_x_m - xo, yo)  # its fifth wheel rides inside the path
    assert 0.5 < Rh - R_fw < 1.2
    ang2, _ = no_slip_angles(rear, bd.couplings[1].rear_x_m, R_fw, Rh)
    assert ang2[1] > rear.axles[1].steer_max_deg + 5.0 and ang2[2] > rear.axles[2].steer_max_deg + 5.0, ang2
