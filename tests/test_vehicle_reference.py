"""docs/vehicles.md is generated from the schema that loading enforces, and matches the code (issue 11)."""
import copy
import re
import dataclasses
from pathlib import Path

import pytest

from artic_env import vehicles as V
from artic_env.vehicle_reference import reference_markdown
from conftest import vehicle_dict

REPO = Path(__file__).resolve().parent.parent


def test_docs_vehicles_md_is_the_generated_reference():
    text = (REPO / "docs" / "vehicles.md").read_text()
    assert text == reference_markdown(), ("docs/vehicles.md is stale: regenerate it with "
                                          "`python -m artic_env.vehicle_reference docs/vehicles.md`")


def test_readme_links_the_reference():
    assert "docs/vehicles.md" in (REPO / "README.md").read_text()


SECTION_CLASS = {"tyre": V.Tyre, "unit": V.Unit, "axle": V.Axle, "unladen": V.Unladen, "coupling": V.Coupling}


@pytest.mark.parametrize("section", list(SECTION_CLASS) + ["vehicle"])
def test_schema_lists_every_field_of_the_file_and_whether_it_is_required(section):
    names = [f.name for f in V.SCHEMA[section]]
    assert len(names) == len(set(names))
    if section == "vehicle":
        assert set(names) == V._TOP_KEYS
        return
    fields = {f.name: f for f in dataclasses.fields(SECTION_CLASS[section])}
    assert set(names) == set(fields), "a dataclass field without a SCHEMA entry (or the reverse)"
    for spec in V.SCHEMA[section]:
        f = fields[spec.name]
        has_default = f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
        assert spec.required == (not has_default), spec.name
        if isinstance(spec.default, (int, float)) and not isinstance(spec.default, bool) and has_default:
            assert f.default == spec.default, spec.name


def _node(d, section):
    return {"vehicle": lambda: d, "tyre": lambda: d["tyres"]["trailer"], "unit": lambda: d["units"][1],
            "axle": lambda: d["units"][1]["axles"][0], "unladen": lambda: d["units"][1]["unladen"],
            "coupling": lambda: d["couplings"][0]}[section]()


WHERE = {"vehicle": "", "tyre": "tyres.trailer.", "unit": "units[1].", "axle": "units[1].axles[0].",
         "unladen": "units[1].unladen.", "coupling": "couplings[0]."}


def _bound_cases():
    for section, specs in V.SCHEMA.items():
        for f in specs:
            if f.type != "number":
                continue
            if f.lo is not None:
                yield section, f.name, f.lo if f.lo_open else f.lo - max(abs(f.lo), 1.0) * 1e-3
            if f.hi is not None:
                yield section, f.name, f.hi + max(abs(f.hi), 1.0) * 1e-3


@pytest.mark.parametrize("section, name, value", list(_bound_cases()))
def test_every_documented_range_is_enforced(section, name, value):
    """A value just outside the range docs/vehicles.md states is refused, naming the field."""
    d = copy.deepcopy(vehicle_dict("tractor-semitrailer"))
    _node(d, section)[name] = value
    with pytest.raises(V.VehicleConfigError) as e:
        V.vehicle_from_dict(d, "ranges.yaml")
    assert f"ranges.yaml: {WHERE[section]}{name}: must be" in str(e.value)


@pytest.mark.parametrize("section, name", [(s, f.name) for s, fs in V.SCHEMA.items() for f in fs if f.choices])
def test_every_documented_choice_is_enforced(section, name):
    d = copy.deepcopy(vehicle_dict("tractor-semitrailer"))
    _node(d, section)[name] = "nonsense"
    with pytest.raises(V.VehicleConfigError, match=re.escape(f"{WHERE[section]}{name}: must be")):
        V.vehicle_from_dict(d, "choices.yaml")


def test_optional_fields_take_their_documented_defaults():
    d = copy.deepcopy(vehicle_dict("tractor-semitrailer"))
    for u in d["units"]:
        u.pop("roll_yaw_product_kgm2", None)
    ax = d["units"][0]["axles"][1]
    for k in ("tyres_per_side", "ackermann", "roll_stiffness_Nm_per_rad"):
        ax.pop(k, None)
    v = V.vehicle_from_dict(d, "defaults.yaml")
    assert all(u.roll_yaw_product_kgm2 == V._spec("unit", "roll_yaw_product_kgm2").default == 0.0 for u in v.units)
    a = v.units[0].axles[1]
    assert a.tyres_per_side == 1 and a.ackermann is False and a.roll_stiffness_Nm_per_rad == 0.0
