"""Contact between units: articulation limits from the body outlines, and the contact moment of both models."""
import math

import numpy as np
import pytest

from artic_env.dynamics import Inputs, build_params, contact, initial_state, step
from artic_env.scenarios import load_scenario, run as run_scenario
from artic_env.vehicles import VehicleConfigError, list_vehicles, load_vehicle, load_vehicle_dict, vehicle_from_dict


def _closed_form_limit_deg(v, j):
    """The limit worked out by hand for the three kinds of coupling of the built-in vehicles."""
    lead, trail, c = v.units[j], v.units[j + 1], v.couplings[j]
    a = lead.rear_x_m - c.front_x_m  # leading body's rear end, from the hitch
    hl, ht = lead.width_m / 2, trail.width_m / 2
    front = trail.front_x_m
    if trail.kind == "dolly":  # the wheel set is the full-width part
        ax = max(trail.axles, key=lambda q: q.x_m)
        front = ax.x_m + v.tyres[ax.tyre].radius_m
    b = front - c.rear_x_m  # trailing body's front, from the hitch
    if a > b and a >= 0 and b < 0:
        # ball hitch behind the car: the car's rear corner (a, hl) meets the trailer's A-frame edge, which
        # leaves the hitch at atan(ht / |b|) from the trailer's axis
        return 180 - math.degrees(math.atan2(hl, a)) - math.degrees(math.atan2(ht, -b))
    if a > b:
        # dolly behind a rear overhang: its front corner (radius rho) meets the trailer's side y = hl
        rho = math.hypot(b, ht)
        return 180 - math.degrees(math.atan2(ht, -b)) - math.degrees(math.asin(hl / rho))
    # layered (fifth wheel): the leading unit's full-height part starts at the trailing front's swing radius
    # x0; its corner (x0, hl) meets the trailing body's side y = ht behind the hitch
    x0 = math.hypot(b, ht)
    rho = math.hypot(x0, hl)
    return 180 - math.degrees(math.atan2(hl, x0)) - math.degrees(math.asin(ht / rho))


@pytest.mark.parametrize("name", list_vehicles())
def test_articulation_limit_of_every_builtin_vehicle_matches_its_geometry(name):
    v = load_vehicle(name)
    p = build_params(v)
    for j in range(len(v.couplings)):
        want = _closed_form_limit_deg(v, j)
        assert math.degrees(contact.geometric_articulation_limit(v, j)) == pytest.approx(want, abs=1e-3)
        assert math.degrees(p.coupling_field("limit")[0, j]) == pytest.approx(want, abs=1e-3)
        assert 60 < want < 150


def test_car_trailer_limit_is_where_seed_000s_bodies_meet():
    # seed 000 section VI: the jack-knife ends where car and trailer meet, about 90 degrees
    assert math.degrees(build_params(load_vehicle("car-trailer")).coupling_field("limit")[0, 0]) == \
        pytest.approx(85.14, abs=0.01)


def test_articulation_limit_from_the_vehicle_file_and_its_validation():
    d, path = load_vehicle_dict("car-trailer")
    d["couplings"][0]["articulation_limit_deg"] = 60.0
    p = build_params(vehicle_from_dict(d, path))
    assert p.coupling_field("limit")[0, 0] == pytest.approx(math.radians(60.0))
    for bad in (0.0, -5.0, 190.0, "steep", float("nan")):
        d["couplings"][0]["articulation_limit_deg"] = bad
        with pytest.raises(VehicleConfigError, match="articulation_limit_deg"):
            vehicle_from_dict(d, path)


@pytest.mark.parametrize("model", ["yaw-roll", "spatial"])
def test_tractor_only_braking_on_a_bend_stops_at_the_limit(model):
    """Seed 000 section VI: the trailer pushes the tractor round until the bodies meet (about 90 degrees);
    the articulation stays at the limit, without wrapping or jumping."""
    sc = load_scenario("brake-bend", {"brake_on": "tractor", "model": model})
    res = run_scenario(sc, progress=False)
    art = res.columns["articulation0_deg"]
    lim = 85.14
    assert res.error is None
    assert np.abs(art).max() < lim + 3.0  # a few degrees of penetration at most
    assert abs(abs(art[-1]) - lim) < 2.0  # ends resting on the limit (seed: about 90 degrees)
    assert np.abs(np.diff(art)).max() < 10.0  # continuous: no wrap from +180 to -180
    m = res.columns["contact0_Nm"]
    assert (m != 0).any() and np.all(np.sign(m[m != 0]) == -np.sign(art[m != 0]))  # pushes back, never pulls


@pytest.mark.parametrize("model", ["yaw-roll", "spatial"])
def test_split_brake_without_trailer_brakes_keeps_the_trailer_out_of_the_car(model):
    sc = load_scenario("split-brake", {"trailer_brakes": False, "model": model})
    res = run_scenario(sc, progress=False)
    art = res.columns["articulation0_deg"]
    assert res.error is None and np.isfinite(art).all()
    assert np.abs(art).max() < 85.14 + 3.0
    assert np.abs(np.diff(art)).max() < 10.0


def _swing_into_limit(model, mu, damping=1.0, seconds=2.0):
    """The car-trailer standing still, its trailer turning at 1 rad/s towards the car from 5 degrees short of
    the limit. Returns (articulation deg, articulation rate, contact moment) per 0.01 s."""
    p = build_params(load_vehicle("car-trailer"), mu=mu, model=model)
    p.coupling_field("ccontact")[:] *= damping
    lim = p.coupling_field("limit")[0, 0]
    s = initial_state(p, speed=0.0)
    g0 = lim - math.radians(5.0)
    s.yaw[:, 1] = -g0
    if model == "spatial":  # the trailer turned about the hitch, turning at -1 rad/s about the vertical
        xf, xr = p.coupling_field("xf")[0, 0], p.coupling_field("xr")[0, 0]
        s.euler[:, 1, 2] = -g0
        s.xyz[:, 1, 0] = s.xyz[:, 0, 0] + xf - xr * math.cos(g0)
        s.xyz[:, 1, 1] = s.xyz[:, 0, 1] + xr * math.sin(g0)
        s.w6[:, 1, 5] = -1.0
    else:
        s.vel[:, 1, 2] = -1.0
    i = Inputs.zeros(p)
    rows = []
    for _ in range(int(round(seconds / 0.01))):
        s = step(s, i, p, 0.01, 2)
        assert np.isfinite(s.contact).all()
        rows.append((math.degrees(s.yaw[0, 0] - s.yaw[0, 1]), s.vel[0, 0, 2] - s.vel[0, 1, 2], s.contact[0, 0]))
    return np.array(rows), math.degrees(lim)


@pytest.mark.parametrize("model", ["yaw-roll", "spatial"])
def test_the_contact_takes_the_energy_of_an_impact(model):
    """On ice (the tyres take almost nothing) the trailer hits the car at about 0.9 rad/s: with the contact's
    damping it leaves at under 15 % of that (an almost plastic impact), without damping at over 90 %
    (the spring alone gives the energy back). Penetration stays a few degrees."""
    for damping, lo, hi in ((1.0, 0.0, 0.15), (0.0, 0.9, 1.01)):
        r, lim = _swing_into_limit(model, mu=0.05, damping=damping)
        on = np.nonzero(r[:, 2] != 0)[0]
        approach, rebound = r[on[0] - 1, 1], r[on[-1] + 1, 1]
        assert approach > 0.8 and lo <= -rebound / approach <= hi
        assert r[:, 0].max() < lim + 3.0


@pytest.mark.parametrize("model", ["yaw-roll", "spatial"])
def test_a_trailer_swung_into_the_limit_comes_to_rest_at_it(model):
    r, lim = _swing_into_limit(model, mu=0.8)
    assert r[:, 0].max() < lim + 1.5
    assert abs(r[-1, 1]) < 0.01 and lim - 4.0 < r[-1, 0] <= lim  # at rest, against the limit


@pytest.mark.parametrize("model", ["yaw-roll", "spatial"])
def test_a_heavy_trailer_pressed_against_the_limit_slowly_stays_there(model):
    """The b-double round the 450-degree roundabout at 10 km/h: the tight turn folds the rear trailer onto the
    lead trailer's wall (104 deg), a quasi-static press of some 0.6-0.9 MN m from its tyres. The contact holds
    it within about a degree."""
    res = run_scenario(load_scenario("roundabout-450", {"vehicle": "b-double", "model": model}), progress=False)
    lim = res.summary["articulation_limit_deg"][1]
    art = np.abs(res.columns["articulation1_deg"])
    assert res.error is None and art.max() > lim - 0.5  # it does reach the limit
    assert art.max() < lim + 1.5 and res.summary["max_abs_contact_Nm"][1] > 3e5
