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


# -- what the policy sees of the law's inputs (issue 12) ---------------------------------------------------
from artic_env.envs.trailer_steer import TrailerSteerTask  # noqa: E402
from artic_env.metrics import PathHistory  # noqa: E402


def test_trail_curvature_on_a_circle_is_one_over_its_radius():
    """PathHistory.curvature on trails recorded along circles (left and right, points irregularly spaced as the
    environments record them) is +-1/R; on a straight it is 0."""
    R = np.array([8.0, 15.0, 40.0, np.inf])
    side = np.array([1.0, -1.0, 1.0, 1.0])
    tr = PathHistory(4, ds=0.25, max_points=512)
    tr.reset(np.zeros((4, 2)), np.zeros(4), back_m=1.0)
    rng = np.random.default_rng(0)
    s = np.zeros(4)
    for _ in range(300):
        s = s + rng.uniform(0.26, 0.42, 4)
        phi = s[:3] / R[:3]
        circle = np.stack([R[:3] * np.sin(phi), side[:3] * R[:3] * (1.0 - np.cos(phi))], -1)
        tr.append(np.concatenate([circle, [[s[3], 0.0]]]))
    assert (tr.count > 250).all()
    k = tr.curvature(np.array([[60, 150], [60, 150], [60, 150], [60, 150]]))
    np.testing.assert_allclose(k[:3], np.repeat((side / R)[:3, None], 2, 1), rtol=2e-4)
    assert np.abs(k[3]).max() < 1e-12


def _circumradius(a, b, c):
    ab, bc, ca = np.linalg.norm(a - b), np.linalg.norm(b - c), np.linalg.norm(c - a)
    cross = (b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0]
    return ab * bc * ca / (2.0 * abs(cross)), np.sign(cross)


@pytest.mark.parametrize("vehicle", ["tractor-semitrailer", "a-double"])
def test_path_curvature_at_each_follow_point_is_the_fifth_wheel_circle_in_a_roundabout(vehicle):
    """Steady in a roundabout (path-following), the fifth wheel runs on a circle (radius from three of its
    positions 5 s apart, its no-slip radius within 0.1 m); the curvature observed at every trailing unit's follow point is 1/that radius, signed
    with the turn."""
    env = gym.make("ArticTrailerSteer-v0", vehicle=vehicle, routes=["roundabout"], roundabout_radius_m=[15.0, 15.0],
                   speed_kmh=[10.0, 10.0], max_episode_steps=2000)
    ctrl = make_controller("path-following", env)
    obs, _ = env.reset(seed=2)
    task = env.unwrapped.task
    hitch, kappa = [], []
    for _ in range(700):  # the front axle enters the 15 m circle after 20 m (7 s) and leaves it after 49 s
        obs, *_ = env.step(ctrl(obs[None])[0])
        hitch.append(task.frame.geo["hitch"][0, 0].copy())
        kappa.append(task.obs_value(obs[None], "path_curvature")[0])
    R, turn = _circumradius(hitch[400], hitch[500], hitch[600])
    assert abs(R - hitch0_radius(load_vehicle(vehicle), 15.0)) < 0.1 and turn == task.ep["side"][0]
    np.testing.assert_allclose(kappa[600], turn / R, rtol=5e-3)
    np.testing.assert_allclose(task.frame.trail_curvature[0], kappa[-1], rtol=1e-6)


@pytest.mark.parametrize("vehicle", ["tractor-semitrailer", "a-double"])
def test_offtracking_rate_is_the_rate_of_the_offtracking(vehicle):
    """The observed off-tracking rate (from the velocities of the returned state) against the off-tracking's
    change over each 0.01 s step, on S-bends with the trailer axles swinging: within 0.02 m/s at every step
    (the trail's 0.25 m chords make the differenced one wobble by about that), and over 0.5 s its integral
    matches the change of the off-tracking within 5 mm; steps where the path's turn changes side (the
    off-tracking's sign convention flips) are left out."""
    n = 3
    task = TrailerSteerTask(n, vehicle=vehicle, dt=0.01, substeps=1, routes=["s-bend"])
    task.seed([1, 2, 3])
    task.reset_envs(np.arange(n))
    U = task.U
    off, rate, turn = [], [], []

    def record():
        f = task.frame
        off.append(f.offtracking.copy())
        rate.append(task.obs_value(task.observe(), "offtracking_rate"))
        hint = task.rear_trail_index()
        turn.append(np.stack([task.trail.closest(f.geo["rear"][:, i], hint[:, i - 1])[2] for i in range(1, U)], 1))
    record()
    for k in range(1500):
        task.step(np.full((n, task.action_size), 0.6 * math.sin(0.01 * k)))
        record()
    off, rate, turn = np.array(off), np.array(rate), np.array(turn)
    fd = np.diff(off, axis=0) / task.dt
    mid = 0.5 * (rate[1:] + rate[:-1])
    same = turn[1:] == turn[:-1]
    assert same.mean() > 0.95 and np.sqrt((mid[same] ** 2).mean()) > 0.1  # the rates are not small
    assert np.abs(fd - mid)[same].max() < 0.02
    W = 50
    integral = np.cumsum(np.concatenate([np.zeros((1, n, U - 1)), mid * task.dt]), axis=0)
    steady = np.stack([same[k:k + W].all(axis=0) for k in range(len(same) - W + 1)])
    err = np.abs((integral[W:] - integral[:-W]) - (off[W:] - off[:-W]))[steady]
    change = np.abs(off[W:] - off[:-W])[steady]
    assert change.max() > 0.2 and err.max() < 5e-3, (change.max(), err.max())


@pytest.mark.parametrize("vehicle, sat_start", [("tractor-semitrailer", None), ("a-triple", None), ("a-triple", 0.0)])
def test_law_steer_is_the_path_following_controllers_command(vehicle, sat_start):
    """The observed law command equals what the path-following controller (its own law, called once per step)
    commands in the same state, at every step, through partial resets. The law remembers each unit's saturation
    level from its last call (it feeds the unit ahead of the one that tows it); a partial reset's frame calls the
    task's law once more, which must leave the other environments' memory as it was (checked exactly, with
    sat_start 0 so that every unit's level is non-zero and the extra call would change it)."""
    from artic_env.control.trailer_steering import PathFollowing
    n = 3
    task = TrailerSteerTask(n, vehicle=vehicle, routes=["roundabout", "pbs-turn"], max_episode_steps=100000)
    task.seed([4, 5, 6])
    ctrl = make_controller("path-following", task)
    if sat_start is not None:
        task.law, ctrl.law = (PathFollowing(task.params, sat_start=sat_start) for _ in range(2))
    task.reset_envs(np.arange(n))
    worst = 0.0
    saturated = False
    for k in range(450):
        a = ctrl(None)
        seen = task.observe()[:, task.obs_slices["law_steer"]]  # relative to each axle's limit, as the action
        worst = max(worst, float(np.abs(a - seen).max()))
        saturated |= bool((np.abs(a) > 0.999).any())
        task.step(a)
        if k in (150, 300):  # partial resets: the other environments go on
            rows = [1] if k == 150 else [0, 2]
            keep = ~np.isin(np.arange(n), rows)
            before = {u: v.copy() for u, v in task.law._sat.items()}
            task.reset_envs(rows)
            assert any(v[keep].any() for v in before.values()) or sat_start is None
            for u, v in before.items():
                np.testing.assert_array_equal(task.law._sat[u][keep], v[keep])
    assert worst < 1e-6, worst
    assert saturated == (vehicle == "a-triple")


def test_reward_peak_term_sums_to_the_episode_maximum_offtracking():
    """With only the peak term, an episode's return is -reward_max_offtracking x its maximum off-tracking (the
    task's metric), and the observed max_offtracking is the info's maximum at every step."""
    w = 7.0
    env = gym.make("ArticTrailerSteer-v0", routes=["pbs-turn"], reward_offtracking=0.0, reward_effort=0.0,
                   reward_failure=0.0, reward_max_offtracking=w, max_episode_steps=400)
    env.reset(seed=3)
    total = 0.0
    task = env.unwrapped.task
    for _ in range(400):
        obs, r, term, trunc, info = env.step(np.zeros(env.action_space.shape, np.float32))
        total += r
        assert task.obs_value(obs[None], "max_offtracking")[0, 0] == pytest.approx(info["max_offtracking_m"], abs=1e-6)
        if term or trunc:
            break
    assert info["max_offtracking_m"] > 0.1
    assert total == pytest.approx(-w * info["max_offtracking_m"], rel=1e-9)
