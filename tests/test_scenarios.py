"""Scenario-level validation: kinematic off-tracking, the seed 001 roundabout, the seed 000 jack-knife."""
import math

import numpy as np
import pytest

from artic_env.scenarios import ScenarioError, list_scenarios, load_scenario, run
from artic_env.vehicles import load_vehicle

from conftest import single_axle_semitrailer


def kinematic_offtracking(v, R_front):
    """docs/references.md: R_rear = sqrt(R_f^2 - L1^2), R_hitch = sqrt(R_rear^2 + c^2), trailer axle on
    sqrt(R_hitch^2 - L2^2); the rear end, (L_e - L2) behind the axle, on sqrt(R_t^2 + (L_e - L2)^2).
    Off-tracking of the rear end from the hitch path: R_hitch - R_end. Axle groups at their centre."""
    tr, st = v.units
    cp = v.couplings[0]
    fixed = [a.x_m for a in tr.axles if not a.steerable]
    x_rear = float(np.mean(fixed))
    L1 = tr.axles[0].x_m - x_rear
    c = cp.front_x_m - x_rear
    L2 = cp.rear_x_m - float(np.mean([a.x_m for a in st.axles]))
    Le = cp.rear_x_m - st.rear_x_m
    Rr = math.sqrt(R_front ** 2 - L1 ** 2)
    Rh = math.sqrt(Rr ** 2 + c ** 2)
    Rt = math.sqrt(Rh ** 2 - L2 ** 2)
    return Rh - math.sqrt(Rt ** 2 + (Le - L2) ** 2)


def steady(res, lo, hi, name="offtracking1_m"):
    s = res.columns["s_m"]
    m = (s > lo) & (s < hi)
    assert m.sum() > 20
    return float(np.median(res.columns[name][m]))


@pytest.mark.parametrize("R", [25.0, 40.0])
def test_steady_low_speed_offtracking_equals_kinematic_formula(R):
    v = single_axle_semitrailer()
    arc = 160.0
    u = 5.0 / 3.6
    sc = load_scenario("circle", {"radius_m": R, "speed_kmh": 5.0, "sweep_deg": math.degrees(arc / R),
                                  "duration_s": (30.0 + arc) / u})
    sc.vehicle = v
    res = run(sc)
    off = steady(res, 30 + 0.6 * arc, 30 + 0.95 * arc)
    kin = kinematic_offtracking(v, R)
    assert off == pytest.approx(kin, abs=0.03, rel=0.03)
    assert kin > 0.5


def test_roundabout_unsteered_offtracking_is_kinematic_and_path_following_removes_it():
    sc = load_scenario("roundabout-450")
    v = sc.vehicle
    p = sc.params
    arc = math.radians(p["sweep_deg"]) * p["radius_m"]
    lo, hi = p["approach_m"] + 0.6 * arc, p["approach_m"] + 0.95 * arc
    unsteered = steady(run(sc), lo, hi)
    kin = kinematic_offtracking(v, p["radius_m"])
    # tri-axle scrub lengthens the effective wheelbase slightly: within 5 % of the group-centre value
    assert unsteered == pytest.approx(kin, rel=0.05)
    assert 2.0 < unsteered < 3.2  # the seed's vehicle: 2.6 m
    pf = run(load_scenario("roundabout-450", {"trailer_steering": "path-following"}))
    assert abs(steady(pf, lo, hi)) < 0.2  # the seed: 0.13 m
    assert max(abs(x) for x in pf.summary["max_offtracking_m"]) < 0.3


def test_braking_on_a_bend_tractor_only_jackknifes_all_axles_do_not():
    all_axles = run(load_scenario("brake-bend", {"brake_on": "all"}))
    tractor = run(load_scenario("brake-bend", {"brake_on": "tractor"}))
    assert not all_axles.summary["jackknife"]
    assert all_axles.summary["max_abs_articulation_deg"][0] < 20
    assert all_axles.summary["stop_distance_m"] is not None
    assert tractor.summary["jackknife"]
    # the seed: the trailer pushes the tractor to 90 deg, where the bodies meet (here at 85.1 deg)
    lim = tractor.summary["articulation_limit_deg"][0]
    assert 80 < lim < 90 and lim - 1 < tractor.summary["max_abs_articulation_deg"][0] < lim + 3
    assert abs(abs(tractor.columns["articulation0_deg"][-1]) - lim) < 2
    # it ran its full duration through the jack-knife and stayed finite
    assert tractor.columns["t"][-1] == pytest.approx(tractor.scenario.params["duration_s"])
    assert all(np.isfinite(v).all() for v in tractor.columns.values())


def test_split_brake_trailer_brakes_keep_it_straighter():
    """Seed 000 section V: with trailer brakes the trailer drifts without jack-knife; without them the
    combination jack-knifes and deviates further (the seed: up to 10 m over 100 m)."""
    with_tb = run(load_scenario("split-brake", {"trailer_brakes": True}))
    without = run(load_scenario("split-brake", {"trailer_brakes": False}))
    dev_with = np.abs(with_tb.columns["unit0_y"]).max()
    dev_without = np.abs(without.columns["unit0_y"]).max()
    assert not with_tb.summary["jackknife"]
    assert without.summary["jackknife"]
    assert dev_with > 1.0  # the 20 % imbalance does pull the vehicle off line
    assert dev_without > dev_with


def test_every_scenario_runs_with_every_vehicle_briefly():
    from artic_env.vehicles import list_vehicles
    for name in list_scenarios():
        for veh in list_vehicles():
            res = run(load_scenario(name, {"vehicle": veh, "duration_s": 1.0}))
            assert res.ok, (name, veh, res.error)


def test_unknown_parameter_is_an_error_naming_it():
    with pytest.raises(ScenarioError, match="radius_mm"):
        load_scenario("circle", {"radius_mm": 3})
    with pytest.raises(ScenarioError, match="mu"):
        load_scenario("circle", {"mu": "high"})
    with pytest.raises(Exception, match=r"units\[0\]\.mass_kgs: unknown key"):
        load_scenario("circle", {"vehicle.units.0.mass_kgs": 3})
    with pytest.raises(ScenarioError, match="trailer_steering"):
        load_scenario("roundabout-450", {"trailer_steering": "magic"})


def test_vehicle_override_reaches_the_vehicle():
    sc = load_scenario("circle", {"vehicle.units.1.mass_kg": 28000.0})
    assert sc.vehicle.units[1].mass_kg == 28000.0


def test_dotted_set_reaches_into_mapping_parameters():
    sc = load_scenario("split-brake", {"brake_factors.unit0_axle0L": 0.5})
    assert sc.params["brake_factors"] == {"unit0_axle0R": 0.8, "unit0_axle0L": 0.5}
    with pytest.raises(ScenarioError, match="unit0_axle9L"):
        run(load_scenario("split-brake", {"brake_factors.unit0_axle9L": 0.5, "duration_s": 0.5}))


def test_route_segment_start_s_is_each_segments_distance_from_the_start():
    from artic_env.roads import Route
    r = Route([{"straight": {"length_m": 30.0}}, {"arc": {"radius_m": 20.0, "angle_deg": 90.0}},
               {"straight": {"length_m": 10.0}}], ds=0.5, tail_m=50.0, lead_m=20.0)
    arc = 20.0 * math.pi / 2
    np.testing.assert_allclose(r.segment_start_s, [0.0, 30.0, 30.0 + arc, 40.0 + arc], atol=0.01)
