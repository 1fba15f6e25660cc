"""Vehicle geometry is validated at load (issue 11), and ``artic describe`` reports the model's static loads."""
import copy
import json

import pytest

from artic_env.cli import main
from artic_env.describe import describe_vehicle
from artic_env.vehicles import VehicleConfigError, list_vehicles, load_vehicle, vehicle_from_dict
from conftest import vehicle_dict


def _ts(mutate):
    d = copy.deepcopy(vehicle_dict("tractor-semitrailer"))
    mutate(d)
    return d


def _single_axle_drawbar_trailer(cg_ahead_m):
    """car-trailer with a drawbar and one trailer axle cg_ahead_m behind the trailer's CG."""
    d = copy.deepcopy(vehicle_dict("car-trailer"))
    d["couplings"][0]["kind"] = "drawbar"
    tr = d["units"][1]
    tr["axles"] = [dict(tr["axles"][1], x_m=-cg_ahead_m)]
    return d


@pytest.mark.parametrize("data, field, reason", [
    # the cases: a fifth wheel 16.6 m behind the tractor's rear end, a coupling ahead of the trailer's
    # front, an axle behind its unit's rear end, a drawbar on a single-axle trailer with its CG 1 m ahead
    (_ts(lambda d: d["couplings"][0].update(front_x_m=-20.0)), "couplings[0].front_x_m",
     "16.61 m behind the rear end of 'tractor'"),
    (_ts(lambda d: d["couplings"][0].update(rear_x_m=8.0)), "couplings[0].rear_x_m",
     "king pin is 1.21 m ahead of the front end of 'semitrailer'"),
    (_ts(lambda d: d["units"][1]["axles"][2].update(x_m=-7.5)), "units[1].axles[2].x_m",
     "behind the unit's rear end"),
    (_ts(lambda d: d["units"][0]["axles"][0].update(x_m=2.7)), "units[0].axles[0].x_m",
     "ahead of the unit's front end"),
    (_single_axle_drawbar_trailer(1.0), "units[1]", "a drawbar carries no vertical load"),
    (_ts(lambda d: [a.update(x_m=a["x_m"] + 8.5) for a in d["units"][1]["axles"]]), "units[1].axles[0].x_m",
     "ahead of the unit's front end"),
    (_ts(lambda d: (d["units"][1].update(front_x_m=9.0),
                    [a.update(x_m=a["x_m"] + 7.0) for a in d["units"][1]["axles"]])),
     "couplings[0].rear_x_m", "must be ahead of its front axle"),
    (_ts(lambda d: d["couplings"][0].update(kind="ball", front_x_m=-5.0, roll_stiffness_Nm_per_rad=0)),
     "couplings[0].front_x_m", "at most 1 m for a ball"),
])
def test_bad_geometry_is_refused_naming_file_field_and_reason(data, field, reason):
    with pytest.raises(VehicleConfigError) as e:
        vehicle_from_dict(data, "my-truck.yaml")
    msg = str(e.value)
    assert msg.startswith(f"my-truck.yaml: {field}: "), msg
    assert reason in msg, msg


def test_a_drawbar_unit_standing_over_its_single_axle_is_accepted():
    v = vehicle_from_dict(_single_axle_drawbar_trailer(0.0), "ok.yaml")
    assert v.couplings[0].kind == "drawbar"


@pytest.mark.parametrize("name", list_vehicles())
def test_describe_loads_sum_to_the_total_and_match_the_model(name):
    from artic_env import dynamics as dyn
    from artic_env.dynamics.params import G, build_params
    v = load_vehicle(name)
    d = describe_vehicle(v)
    assert d["total_mass_kg"] == pytest.approx(v.total_mass_kg)
    assert len(d["static_axle_loads_kg"]) == v.n_axles
    assert sum(d["static_axle_loads_kg"]) == pytest.approx(v.total_mass_kg, rel=1e-9)
    fz = dyn.static_loads(build_params(v, 1))[0]
    assert d["static_axle_loads_kg"] == pytest.approx(list(fz.sum(axis=1) / G), rel=1e-12)
    for a in d["axles"]:
        assert sum(a["wheel_loads_kg"]) * a["tyres_per_side"] == pytest.approx(a["load_kg"])
    # every coupling carries the weight of the units behind it that their own axles do not
    for j, c in enumerate(d["couplings"]):
        behind = sum(u.mass_kg for u in v.units[j + 1:])
        axles = sum(a["load_kg"] for a in d["axles"] if a["unit"] > j)
        assert c["static_load_kg"] == pytest.approx(behind - axles, abs=1e-6)
        if c["kind"] == "drawbar":
            assert c["static_load_kg"] == pytest.approx(0.0, abs=1e-6)


def test_describe_tractor_semitrailer_by_hand():
    """Lever rule: the semitrailer (30 t, king pin 5.535 m ahead of its CG, tri-axle group centre 2.565 m
    behind it) puts 30000 * 2.565 / (5.535 + 2.565) kg on the fifth wheel."""
    d = describe_vehicle(load_vehicle("tractor-semitrailer"))
    kp, grp = 5.535, 2.565
    assert d["couplings"][0]["static_load_kg"] == pytest.approx(30000 * grp / (kp + grp), rel=1e-9)
    semi = d["units"][1]
    assert semi["wheelbase_m"] == pytest.approx(kp + grp)  # king pin to the axle-group centre
    assert d["units"][0]["wheelbase_m"] == pytest.approx(1.108 + 2.492)
    # rigid-vehicle bound T / 2h; the suspension's roll lowers it; laden semitrailers: 0.35-0.45 g typical
    for u, T in zip(d["units"], (1.83, 2.04)):
        assert 0.0 < u["static_rollover_threshold_g"] < T / (2 * u["cg_height_m"]) + 0.2
    assert 0.3 < semi["static_rollover_threshold_g"] < 0.6


def test_describe_cli_json_unladen_and_plot(tmp_path, capsys):
    js, png = tmp_path / "d.json", tmp_path / "d.png"
    assert main(["describe", "tractor-semitrailer", "--json", str(js), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "37.80 t" in out and "fifth-wheel" in out and "SRT" in out
    laden = json.loads(js.read_text())
    assert png.stat().st_size > 10000
    assert main(["describe", "tractor-semitrailer", "--unladen", "--json", str(js)]) == 0
    empty = json.loads(js.read_text())
    assert empty["total_mass_kg"] < laden["total_mass_kg"]
    assert sum(empty["static_axle_loads_kg"]) == pytest.approx(empty["total_mass_kg"])
    v = load_vehicle("tractor-semitrailer")
    assert empty["total_mass_kg"] == pytest.approx(sum(u.unladen.mass_kg if u.unladen else u.mass_kg for u in v.units))
    # an emptier semitrailer rolls over later (lower CG)
    assert empty["units"][1]["static_rollover_threshold_g"] > laden["units"][1]["static_rollover_threshold_g"]
    # derived where the outlines meet (artic_env/dynamics/contact.py; tests/test_contact.py checks the geometry)
    assert [round(c["articulation_limit_deg"], 1) for c in laden["couplings"]] == [109.2]
