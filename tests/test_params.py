"""The packed parameter rows: one table per row kind, the index constants and the row filling follow it."""
import math

import numpy as np
import pytest

from artic_env.dynamics import build_params, common, params as P, spatial, yawroll
from artic_env import dynamics
from artic_env.vehicles import load_vehicle, list_vehicles


def _layout_of(name):
    for lay in P.LAYOUTS:
        if name.startswith(lay.prefix) and name[len(lay.prefix):].lower() in lay.names:
            return lay
    return None


@pytest.mark.parametrize("module", [P, yawroll, spatial, common, dynamics], ids=lambda m: m.__name__)
def test_every_index_constant_agrees_with_its_table(module):
    """A constant like A_TBMAX anywhere in the dynamics package (generated, imported or written by hand)
    must be the position of its field in the table; the widths are the tables' lengths."""
    seen = 0
    for name, value in vars(module).items():
        lay = _layout_of(name)
        if lay is not None and isinstance(value, int):
            assert value == lay.index(name[len(lay.prefix):].lower()), name
            seen += 1
        for lay2 in P.LAYOUTS:
            if name == lay2.width_name:
                assert value == lay2.width, name
    if module is P:
        assert seen == sum(lay.width for lay in P.LAYOUTS)  # every field has its constant


def test_tables_have_unique_names_and_units():
    for lay in P.LAYOUTS:
        assert len(set(lay.names)) == lay.width
        for f in lay.fields:
            assert f.unit and f.source, (lay.kind, f.name)
    with pytest.raises(ValueError):
        P.RowLayout("x", "X_", "NX", (P.Field("a", "m", "default", default=0.0),) * 2)


@pytest.mark.parametrize("name", list_vehicles())
def test_rows_are_filled_from_the_schema_fields_the_tables_name(name):
    """Every field whose source is a schema attribute holds that attribute's value, in the column the
    kernels read (found by name, not by position)."""
    v = load_vehicle(name)
    p = build_params(v, 2)
    assert p.unit.shape[-1] == P.NU and p.axle.shape[-1] == P.NA and p.coup.shape[-1] == P.NC
    assert p.misc.shape[-1] == P.NM and p.usup.shape[-1] == P.NSUP
    axles = [(u, a) for u in v.units for a in u.axles]
    for f in P.UNIT_ROW.fields:
        if f.attr:
            np.testing.assert_array_equal(p.unit_field(f.name)[1], [getattr(u, f.attr[1]) for u in v.units])
    for f in P.AXLE_ROW.fields:
        if f.attr:
            src = {"axle": lambda u, a: a, "tyre": lambda u, a: v.tyres[a.tyre]}[f.attr[0]]
            np.testing.assert_array_equal(p.axle_field(f.name)[1], [getattr(src(u, a), f.attr[1]) for u, a in axles])
    for f in P.COUPLING_ROW.fields:
        if f.attr:
            np.testing.assert_array_equal(p.coupling_field(f.name)[1], [getattr(c, f.attr[1]) for c in v.couplings])
    # a few derived fields by hand
    np.testing.assert_allclose(p.axle_field("ht")[0], [0.5 * a.track_m for _, a in axles])
    np.testing.assert_allclose(p.axle_field("smax")[0], [math.radians(a.steer_max_deg) for _, a in axles])
    np.testing.assert_allclose(p.unit_field("hs")[0], [u.cg_height_m - u.roll_centre_height_m for u in v.units])
    assert p.misc_field("maxdrive")[0] == v.max_drive_torque_Nm
    assert p.misc_field("vlow")[0] == P.DEFAULT_V_LOW


def test_named_access_is_a_view_of_the_kernel_rows():
    p = build_params(load_vehicle("tractor-semitrailer"), 3)
    p.axle_field("tbmax")[1, 0] = 1234.0
    assert p.axle[1, 0, P.A_TBMAX] == 1234.0
    with pytest.raises(KeyError, match="no field 'nope'"):
        p.axle_field("nope")


def test_pack_refuses_unknown_and_missing_fields():
    with pytest.raises(KeyError):
        P.COUPLING_ROW.pack({}, bogus=1.0)
    with pytest.raises(ValueError, match="no value for field"):
        P.COUPLING_ROW.pack({})


def test_side_lifted_and_wrap_angle():
    fz = np.ones((2, 3, 2))
    fz[0, 1:, 1] = 0.0  # env 0: both axles of unit 1 lifted on the right
    fz[1, 1, 0] = 0.0  # env 1: one wheel of unit 1 only
    out = common.side_lifted(fz, np.array([0, 1, 1]))
    assert out.tolist() == [[False, True], [False, False]]
    a = np.array([-3 * math.pi + 0.1, math.pi - 1e-9, 0.5, 7.0])
    w = common.wrap_angle(a)
    assert np.all((w >= -math.pi) & (w < math.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    assert common.wrap_angle_jit(7.0) == common.wrap_angle(7.0)
