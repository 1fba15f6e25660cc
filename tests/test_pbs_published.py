"""The built-in vehicles' PBS measures against published assessments (issue 13, point 3).

configs/pbs/published.yaml holds the published values (South African baseline fleets from the Wits pbs-assess
tool; the NHVR's PBS network levels), the band rule and the expected result of every comparison, each
disagreement with its cause; docs/pbs-published.md has the table. These tests check that every stated result
still holds: the agreements are asserted inside their bands, the known disagreements on their stated side
(no expected failures: a model change that moves a measure across a band edge fails here until the file and
the doc say so).

Speed: the laden manoeuvres of two vehicles (tractor-semitrailer, b-double: about 25 s, mostly the low-speed
turn's swept-path geometry) in one session fixture; the road trains' low-speed turns (about 2 min) are
``slow``, their lane changes are not.
"""
import pytest

from artic_env import pbs
from artic_env import pbs_published as pp
from artic_env.vehicles import load_vehicle

PUB = pp.load_published()
CFG = pbs.load_scheme("au-pbs")
UNSTEERED = pbs.make_steering("unsteered")
COMPARED = sorted({c["vehicle"] for c in PUB["comparisons"]})


def _measures(name: str, fns) -> dict:
    v = load_vehicle(name)
    out = {}
    for fn in fns:
        ms, _ = fn({"laden": v}, CFG, UNSTEERED)
        out.update({m.name: m.value["laden"] for m in ms})
    return out


@pytest.fixture(scope="session")
def laden_measures():
    """Laden values (raw, unrounded) of the compared vehicles' measures, computed once."""
    fns = (pbs.measure_low_speed, pbs.measure_rollover, pbs.measure_lane_change, pbs.measure_yaw_damping,
           pbs.measure_tracking)
    return {name: _measures(name, fns) for name in COMPARED}


def test_the_published_file_is_complete_and_traceable():
    """Every fleet value has a source that was read, every comparison a known measure, fleet and result, every
    disagreement a cause and an explanation."""
    for key, src in PUB["sources"].items():
        for field in ("title", "authors", "year", "url", "read", "what"):
            assert src.get(field), f"source {key}: no {field}"
    for name, fleet in PUB["fleets"].items():
        assert fleet["source"] in PUB["sources"] and fleet.get("where")
        assert len(fleet["vehicles"]) >= 5, name  # a fleet range, not one vehicle's figure
    for comp in PUB["comparisons"]:
        assert comp["fleet"] in PUB["fleets"] and comp["load"] == "laden"
        for measure, exp in comp["expect"].items():
            assert measure in PUB["measures"] and measure in CFG["measures"], measure
            assert exp["result"] in pp.RESULTS, (comp["vehicle"], measure)
            if exp["result"] != "agrees":
                assert exp.get("cause") and exp.get("why"), (comp["vehicle"], measure)
    for lv in PUB["levels"]:
        assert lv["source"] in PUB["sources"] and lv["level"] in pbs.LEVELS and lv.get("where")
        if lv["result"] != "agrees":
            assert lv.get("cause") and lv.get("why"), lv["vehicle"]


def test_band_rule_and_source_rounding():
    """The band is [min - d, max + d], d = max(range / (n - 1), step); ours is rounded as the source rounds."""
    b = pp.fleet_band(PUB, "za-tractor-semitrailer", "rearward_amplification")
    assert (b.fleet_min, b.fleet_max, b.n) == (0.93, 1.32, 7)
    assert b.d == pytest.approx(0.39 / 6) and b.lo == pytest.approx(0.93 - 0.065)
    b = pp.fleet_band(PUB, "za-b-double", "high_speed_transient_offtracking_m")
    assert b.d == pytest.approx(0.1)  # range / (n - 1) = 0.0125 is below the 0.1 m reporting step
    assert pp.round_as_source(0.325, PUB["measures"]["high_speed_transient_offtracking_m"]) == 0.4  # up to 0.1 m
    assert pp.round_as_source(0.3927, PUB["measures"]["yaw_damping_ratio"]) == 0.39  # down to 0.01
    assert pp.compare(PUB, "za-b-double", "high_speed_transient_offtracking_m", 0.55)[0] == "agrees"
    assert pp.compare(PUB, "za-b-double", "high_speed_transient_offtracking_m", 0.29)[0] == "below"
    assert pp.compare(PUB, "za-b-double", "high_speed_transient_offtracking_m", 0.71)[0] == "above"


@pytest.mark.parametrize("comp", PUB["comparisons"], ids=[c["vehicle"] for c in PUB["comparisons"]])
def test_measures_against_the_published_fleet(comp, laden_measures):
    """Agreements inside the fleet band, known disagreements on their stated side (all measures of the vehicle
    checked, then reported together)."""
    got = laden_measures[comp["vehicle"]]
    wrong = []
    for measure, exp in comp["expect"].items():
        res, v, b = pp.compare(PUB, comp["fleet"], measure, got[measure])
        if res != exp["result"]:
            wrong.append(f"{measure}: ours {v:g} (raw {got[measure]:.4g}) is {res} the band "
                         f"{b.lo:.3g}-{b.hi:.3g}, the file expects {exp['result']}")
    assert not wrong, f"{comp['vehicle']} against {comp['fleet']}:\n" + "\n".join(wrong)


def test_agreements_of_the_tractor_semitrailer(laden_measures):
    """The explicit agreements: RA, HSTO, yaw damping and frontal swing of the tractor-semitrailer lie within the
    South African tractor-semitrailer fleet's bands."""
    got = laden_measures["tractor-semitrailer"]
    for m in ("rearward_amplification", "high_speed_transient_offtracking_m", "yaw_damping_ratio",
              "frontal_swing_m"):
        res, v, b = pp.compare(PUB, "za-tractor-semitrailer", m, got[m])
        assert b.lo <= v <= b.hi, (m, v, b)


def test_agreements_of_the_b_double(laden_measures):
    """The explicit agreements: HSTO, tail swing and steer-tyre friction demand of the B-double (a 6x4 prime
    mover like the fleet's) lie within the South African B-double fleet's bands."""
    got = laden_measures["b-double"]
    for m in ("high_speed_transient_offtracking_m", "tail_swing_m", "steer_tyre_friction_demand_pct"):
        res, v, b = pp.compare(PUB, "za-b-double", m, got[m])
        assert b.lo <= v <= b.hi, (m, v, b)


def _level_result(ours: str, published: str) -> str:
    if ours == published:
        return "agrees"
    order = list(pbs.LEVELS) + ["FAIL"]
    return "better" if order.index(ours) < order.index(published) else "worse"


@pytest.mark.parametrize("name", ["tractor-semitrailer", "b-double"])
def test_network_level_of_the_semitrailer_and_the_b_double(name, laden_measures):
    """The NHVR's levels: general access (L1) for a semitrailer, B-double routes (L2) for a B-double."""
    lv = next(x for x in PUB["levels"] if x["vehicle"] == name)
    ours = pp.network_level(laden_measures[name], PUB, CFG)
    assert _level_result(ours, lv["level"]) == lv["result"], (name, ours, lv["level"])


def test_a_triple_high_speed_offtracking_sets_road_train_level_4():
    """The A-triple's HSTO alone already puts it at level 4, the NHVR's level for triple road trains (its
    low-speed turn, which could only lower it to FAIL, is in the slow test below)."""
    got = _measures("a-triple", (pbs.measure_lane_change,))
    h = got["high_speed_transient_offtracking_m"]
    lim = pbs.limits_for("high_speed_transient_offtracking_m", CFG)
    assert pbs.level_of(h, lim, "max") == "L4"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["a-double", "a-triple"])
def test_network_level_of_the_road_trains(name):
    """Full network level of the road trains (low-speed turn included, about a minute each)."""
    lv = next(x for x in PUB["levels"] if x["vehicle"] == name)
    got = _measures(name, (pbs.measure_low_speed, pbs.measure_lane_change))
    ours = pp.network_level(got, PUB, CFG)
    assert _level_result(ours, lv["level"]) == lv["result"], (name, ours, lv["level"])


def test_table_from_cards():
    """``python -m artic_env.pbs_published`` tabulates cards; results computed by the same rule."""
    card = {"vehicle": "b-double", "measures": {m: {"value": {"laden": v}} for m, v in {
        "static_rollover_threshold_g": 0.30, "rearward_amplification": 1.0, "high_speed_transient_offtracking_m": 0.55,
        "yaw_damping_ratio": 0.3, "low_speed_swept_path_m": 7.5, "tail_swing_m": 0.02, "frontal_swing_m": 0.33,
        "steer_tyre_friction_demand_pct": 29.5, "tracking_ability_m": 2.8}.items()}}
    t = pp.table([card], PUB)
    lines = t.splitlines()
    assert len(lines) == 2 + len(next(c for c in PUB["comparisons"] if c["vehicle"] == "b-double")["expect"])
    assert all("| agrees |" in ln for ln in lines[2:])
    assert "| 0.6 |" in t  # HSTO 0.55 reported as the source rounds it: up to 0.6 m
