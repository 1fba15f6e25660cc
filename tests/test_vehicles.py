"""Vehicle files: every built-in loads; bad input fails with the file, the field and the reason."""
import copy

import pytest
import yaml

from artic_env.vehicles import VehicleConfigError, list_vehicles, load_vehicle, vehicle_from_dict

from conftest import vehicle_dict

BUILT_IN = {"tractor-semitrailer", "b-double", "a-double", "a-triple", "car-trailer"}


def test_all_built_in_vehicles_exist_and_name_a_source():
    assert BUILT_IN <= set(list_vehicles())
    for name in list_vehicles():
        v = load_vehicle(name)
        assert v.name == name
        assert len(v.source) > 40
        assert v.n_units == len(v.couplings) + 1


def test_combination_structure():
    assert [u.kind for u in load_vehicle("a-triple").units].count("dolly") == 2
    assert load_vehicle("a-triple").n_units == 6
    assert load_vehicle("b-double").n_units == 3
    assert load_vehicle("a-double").n_units == 4
    assert [c.kind for c in load_vehicle("a-double").couplings] == ["fifth-wheel", "drawbar", "fifth-wheel"]


def test_car_trailer_carries_seed_000_table_1():
    v = load_vehicle("car-trailer")
    car, trailer = v.units
    assert (car.mass_kg, trailer.mass_kg) == (950, 1270)
    assert (car.yaw_inertia_kgm2, trailer.yaw_inertia_kgm2) == (1342, 2417)
    assert (car.cg_height_m, trailer.cg_height_m) == (0.5, 0.4)
    assert [a.x_m for a in car.axles] == [1.04, -1.5]
    assert [a.x_m for a in trailer.axles] == [0.5, -0.5]
    assert (v.couplings[0].front_x_m, v.couplings[0].rear_x_m) == (-2.66, 5.0)
    assert all(v.tyres[a.tyre].radius_m == 0.25 for u in v.units for a in u.axles)


def _broken(mutate):
    d = vehicle_dict("tractor-semitrailer")
    mutate(d)
    return d


@pytest.mark.parametrize("mutate, field, reason", [
    (lambda d: d["units"][0].update(masss_kg=1), "units[0].masss_kg", "unknown key"),
    (lambda d: d["units"][1].pop("yaw_inertia_kgm2"), "units[1].yaw_inertia_kgm2", "missing"),
    (lambda d: d["units"][1].update(mass_kg=-5), "units[1].mass_kg", "must be >"),
    (lambda d: d["units"][0]["axles"][0].update(steer_max_deg=95), "units[0].axles[0].steer_max_deg", "<= 90"),
    (lambda d: d["couplings"][0].update(rear_x_m=-1.0), "couplings[0].rear_x_m", "ahead"),
    (lambda d: [a.update(x_m=a["x_m"] + 6.0) for a in d["units"][1]["axles"]], "units[1]", "CG outside the wheelbase"),
    (lambda d: d["units"][0]["axles"][1].update(tyre="nope"), "units[0].axles[1].tyre", "unknown tyre"),
    (lambda d: d.update(colour="red"), "colour", "unknown key"),
    (lambda d: d["units"][1].update(sprung_mass_kg=40000), "units[1].sprung_mass_kg", "exceeds"),
])
def test_bad_vehicle_is_rejected_with_file_field_and_reason(mutate, field, reason):
    with pytest.raises(VehicleConfigError) as e:
        vehicle_from_dict(_broken(mutate), "my-truck.yaml")
    msg = str(e.value)
    assert msg.startswith("my-truck.yaml: ")
    assert field in msg
    assert reason in msg


def test_bad_file_on_disk_names_the_file(tmp_path):
    d = vehicle_dict("tractor-semitrailer")
    d["units"][0]["mass_kg"] = "heavy"
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(VehicleConfigError, match=r"bad\.yaml: units\[0\]\.mass_kg: expected a number"):
        load_vehicle(str(p))


def test_unknown_vehicle_lists_the_built_ins():
    with pytest.raises(VehicleConfigError, match="tractor-semitrailer"):
        load_vehicle("spaceship")
