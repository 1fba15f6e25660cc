import copy

import numpy as np
import pytest
import yaml

from artic_env.vehicles import VEHICLE_DIR, vehicle_from_dict


def vehicle_dict(name: str) -> dict:
    with open(VEHICLE_DIR / f"{name}.yaml") as f:
        return yaml.safe_load(f)


def tractor_only():
    """The tractor of tractor-semitrailer on its own."""
    d = vehicle_dict("tractor-semitrailer")
    d["units"] = d["units"][:1]
    d["couplings"] = []
    return vehicle_from_dict(d, "tractor-only")


def single_axle_semitrailer():
    """tractor-semitrailer with its tri-axle group replaced by one axle at the group centre (carrying
    the same load), so low-speed kinematics are exact (no scrub)."""
    d = vehicle_dict("tractor-semitrailer")
    ax = d["units"][1]["axles"]
    mid = copy.deepcopy(ax[1])
    mid["brake_torque_max_Nm"] *= 3
    mid["roll_stiffness_Nm_per_rad"] *= 3
    d["units"][1]["axles"] = [mid]
    return vehicle_from_dict(d, "single-axle-semitrailer")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
