"""PBS measures on cases with known answers (issue 13 point 3), and the level logic."""
import json
import math

import numpy as np
import pytest

from artic_env import pbs
from artic_env.cli import main
from artic_env.dynamics import build_params, static_loads
from artic_env.dynamics.params import G
from artic_env.vehicles import load_vehicle, vehicle_from_dict

from conftest import tractor_only, vehicle_dict

UNSTEERED = pbs.make_steering("unsteered")


def _cfg(**over):
    return pbs.apply_set(pbs.load_scheme(), over)


def test_rigid_truck_swept_path_matches_the_kinematic_closed_form():
    """A rigid truck (the tractor alone: one steer, one drive axle, no scrub) in a long turn settles on the
    kinematic circles: the rear axle centre on sqrt(R_f^2 - L^2) about the centre, every body point at
    sqrt((R_r - y)^2 + x^2) (x from the rear axle, y to the left). The swept width is the outermost of those
    radii minus the innermost, over the body corners and tyre outer edges."""
    v = tractor_only()
    cfg = _cfg(**{"manoeuvres.low_speed_turn.angle_deg": 180.0})
    ms, run = pbs.measure_low_speed({"laden": v}, cfg, UNSTEERED)
    got = {m.name: m.value["laden"] for m in ms}
    u = v.units[0]
    steer, drive = u.axles
    edges = pbs._edge_offsets(v, cfg)
    Rf = 12.5 - edges[0]
    L = steer.x_m - drive.x_m
    Rr = math.sqrt(Rf ** 2 - L ** 2)
    pts = [(bx - drive.x_m, by) for bx in (u.front_x_m, u.rear_x_m) for by in (u.width_m / 2, -u.width_m / 2)]
    pts += [(a.x_m - drive.x_m, s * e) for a, e in zip(u.axles, edges) for s in (1, -1)]
    radii = [math.hypot(Rr - y, x) for x, y in pts]
    expected = max(radii) - min(radii)
    assert got["low_speed_swept_path_m"] == pytest.approx(expected, abs=0.05)
    # frontal swing: the front outer corner's radius beyond the outer steer tyre's 12.5 m
    fc = math.hypot(Rr + u.width_m / 2, u.front_x_m - drive.x_m)
    assert got["frontal_swing_m"] == pytest.approx(fc - 12.5, abs=0.05)
    # low speed, no drive torque to speak of: the steer tyres use little of the friction
    assert 0.0 < got["steer_tyre_friction_demand_pct"] < 20.0


def _kinematic_rigid_truck(v, route, ds=0.005):
    """Reference: the front axle centre on the route, the rear axle dragged behind it at the wheelbase (no tyre
    slip: the tractrix, integrated by pursuit steps of ``ds``). Returns the body corners and tyre edges (T, K, 2)."""
    u = v.units[0]
    steer, drive = u.axles
    L = steer.x_m - drive.x_m
    s = np.arange(0.0, route.length, ds)
    pf = route.at(s)[0]
    pr = pf[0] - np.array([L, 0.0])
    cfg = pbs.load_scheme()
    edges = pbs._edge_offsets(v, cfg)
    local = [(bx - drive.x_m, by) for bx in (u.front_x_m, u.rear_x_m) for by in (u.width_m / 2, -u.width_m / 2)]
    local += [(a.x_m - drive.x_m, sg * e) for a, e in zip(u.axles, edges) for sg in (1, -1)]
    local = np.array(local)
    out = np.empty((len(s), len(local), 2))
    for k in range(len(s)):
        d = pf[k] - pr
        d /= np.hypot(*d)
        pr = pf[k] - L * d
        c, sn = d
        out[k, :, 0] = pr[0] + c * local[:, 0] - sn * local[:, 1]
        out[k, :, 1] = pr[1] + sn * local[:, 0] + c * local[:, 1]
    return out


def test_low_speed_turn_of_a_rigid_truck_matches_the_kinematic_reference():
    """The 90-degree turn does not reach the steady circles: swept path and tail swing against the kinematic
    (no tyre slip) reference integration, for a rigid truck with a 3 m rear overhang (so the tail does swing)."""
    d = vehicle_dict("tractor-semitrailer")
    d["units"] = d["units"][:1]
    d["couplings"] = []
    d["units"][0]["rear_x_m"] = d["units"][0]["axles"][1]["x_m"] - 3.0
    v = vehicle_from_dict(d, "long-overhang")
    cfg = _cfg()
    ms, run = pbs.measure_low_speed({"laden": v}, cfg, UNSTEERED)
    got = {m.name: m.value["laden"] for m in ms}
    route = run.extra["route"]
    ref = _kinematic_rigid_truck(v, route)
    s, lat = pbs.route_frame(route, ref[::20])
    assert got["low_speed_swept_path_m"] == pytest.approx(pbs.swept_width(s, lat), abs=0.05)
    u = v.units[0]
    tail = max(float(np.max(-ref[:, 3, 1] - u.width_m / 2)), 0.0)  # rear right corner beyond its approach line
    assert tail > 0.1  # the overhang swings out
    assert got["tail_swing_m"] == pytest.approx(tail, abs=0.02)


def _rigid_unit(h: float = 1.6):
    """The tractor made a rigid unit: equal tracks, stiff suspension (roll stiffness of each axle in proportion
    to its static load, so that every wheel of a side lifts together), nearly no unsprung mass."""
    d = vehicle_dict("tractor-semitrailer")
    d["units"] = d["units"][:1]
    d["couplings"] = []
    u = d["units"][0]
    u["cg_height_m"] = h
    u["sprung_mass_kg"] = u["mass_kg"] - 10.0
    v0 = vehicle_from_dict(d, "rigid")
    fz = static_loads(build_params(v0))[0].sum(axis=1)
    for a, f in zip(u["axles"], fz):
        a.pop("roll_centre_height_m", None)  # one roll centre: the lateral load transfer splits as the loads do
        a["track_m"] = 2.0
        a["roll_stiffness_Nm_per_rad"] = 5e7 * f / fz.sum()
        a["tyres_per_side"] = 1
    return vehicle_from_dict(d, "rigid")


def test_srt_of_a_rigid_unit_is_half_track_over_cg_height():
    """Lift-off exactly (load transfer ratio 1, which a rigid unit reaches: every wheel of the side at once);
    a_y / g = (T / 2) / h with T = 2 m, h = 1.6 m (the unsprung 10 kg aside)."""
    v = _rigid_unit(1.6)
    ms, run = pbs.measure_rollover({"laden": v}, _cfg(**{"manoeuvres.rollover.lift_ltr": 1.0}), UNSTEERED)
    srt = ms[0].value["laden"]
    assert "data-based" not in ms[0].note  # the wheels did lift in the run
    # all four wheels: the load transfer ratio reaches 1 at (T / 2) / h
    fz = run.extra["fzqs"]["laden"]
    ltr = (fz[:, :, 1].sum(1) - fz[:, :, 0].sum(1)) / fz.sum((1, 2))
    n = int(np.argmax(ltr >= 1.0))
    ay = np.abs(run.columns["laden"]["unit0_ay"]) / G
    assert n > 0 and np.interp(1.0, ltr[n - 1:n + 1], ay[n - 1:n + 1]) == pytest.approx(1.0 / 1.6, rel=0.005)
    # the measure (steer axle excluded, as PBS does): the drive axle lifts within 2 % of it (the driver's drive
    # torque, holding the speed in the turn, moves some load onto the drive axle)
    assert srt == pytest.approx(1.0 / 1.6, rel=0.02)


def test_rearward_amplification_of_a_tractor_semitrailer_is_near_one():
    """A single semitrailer barely amplifies a 0.4 Hz lane change (PBS assessments of tractor-semitrailers give
    RA about 0.9-1.2, far below the multi-trailer combinations); the steer axle's peak is about 0.15 g."""
    v = load_vehicle("tractor-semitrailer")
    ms, run = pbs.measure_lane_change({"laden": v}, _cfg(), UNSTEERED)
    got = {m.name: m.value["laden"] for m in ms}
    assert 0.85 <= got["rearward_amplification"] <= 1.15
    assert 0.0 <= got["high_speed_transient_offtracking_m"] < 0.6
    assert "0.1" in ms[0].note  # steer-axle peak printed, 0.14-0.16 g


@pytest.mark.parametrize("zeta", [0.05, 0.15, 0.3, 0.5])
def test_log_decrement_recovers_the_damping_of_a_decaying_oscillation(zeta):
    wn = 2.0 * math.pi * 0.5
    wd = wn * math.sqrt(1 - zeta ** 2)
    t = np.arange(0, 30, 0.01)
    x = np.exp(-zeta * wn * t) * np.sin(wd * t)
    z, bound = pbs.log_decrement_damping(x, 0.05)
    assert not bound
    assert z == pytest.approx(zeta, abs=0.01)


def test_log_decrement_of_a_fast_decay_is_a_lower_bound():
    t = np.arange(0, 10, 0.01)
    x = np.exp(-2.0 * t) * np.sin(2.0 * t)  # zeta 0.71: the second peak is 4 % of the first
    z, bound = pbs.log_decrement_damping(x, 0.05)
    assert bound and z == pytest.approx(math.log(20) / math.hypot(math.pi, math.log(20)))


def test_yaw_damping_of_a_rigid_truck_agrees_with_the_linear_bicycle_model():
    """The linear single-track model of the tractor at 100 km/h (cornering stiffness = coefficient x static
    axle load) has eigenvalues with zeta = 0.84: faster than the measure resolves, so the pulse steer must report
    the 5 %-peak lower bound (0.69), below the linear value; a lightly damped response would fail this."""
    v = tractor_only()
    p = build_params(v)
    fz = static_loads(p)[0].sum(axis=1)
    u = 100 / 3.6
    a, b = v.units[0].axles[0].x_m, -v.units[0].axles[1].x_m
    Cf, Cr = v.tyres["steer"].cornering_coeff_per_rad * fz[0], v.tyres["drive"].cornering_coeff_per_rad * fz[1]
    m, Iz = v.units[0].mass_kg, v.units[0].yaw_inertia_kgm2
    A = np.array([[-(Cf + Cr) / (m * u), -(a * Cf - b * Cr) / (m * u) - u],
                  [-(a * Cf - b * Cr) / (Iz * u), -(a * a * Cf + b * b * Cr) / (Iz * u)]])
    lam = np.linalg.eigvals(A)[0]
    zeta_lin = -lam.real / abs(lam)
    ms, run = pbs.measure_yaw_damping({"laden": v}, _cfg(), UNSTEERED)
    z = ms[0].value["laden"]
    assert "lower bound" in ms[0].note
    assert z == pytest.approx(0.69, abs=0.01) and z < zeta_lin


def test_level_assignment():
    lim = {"L1": 7.4, "L2": 8.7, "L3": 10.6, "L4": 13.7}
    assert pbs.level_of(7.4, lim, "max") == "L1"
    assert pbs.level_of(7.5, lim, "max") == "L2"
    assert pbs.level_of(13.7, lim, "max") == "L4"
    assert pbs.level_of(13.8, lim, "max") == "FAIL"
    start = {"L1": 15, "L2": 12, "L3": 10, "L4": 5}
    assert pbs.level_of(11, start, "min") == "L3"
    assert pbs.level_of(4.9, start, "min") == "FAIL"
    assert pbs.level_of(None, lim, "max") is None and pbs.level_of(1.0, None, "max") is None
    assert pbs.overall_level(["L1", "L3", None, "L2"]) == "L3"
    assert pbs.overall_level(["L1", "FAIL"]) == "FAIL"
    cfg = _cfg()
    assert pbs.round_value("low_speed_swept_path_m", 7.41, cfg) == 7.5  # up to 0.1 m
    assert pbs.round_value("static_rollover_threshold_g", 0.359, cfg) == 0.35  # down to 0.01 g
    assert pbs.limits_for("rearward_amplification", cfg, 0.4)["L1"] == pytest.approx(2.28)  # 5.7 x SRT


def test_card_levels_and_json(tmp_path):
    """Card of a made-up set of measures: the overall level is the lowest over both loads."""
    cfg = _cfg()
    ms = [pbs.Measure("low_speed_swept_path_m", "m", {"laden": 8.0, "unladen": 7.0}),
          pbs.Measure("static_rollover_threshold_g", "g", {"laden": 0.40, "unladen": 0.60}),
          pbs.Measure("rearward_amplification", "-", {"laden": 2.0, "unladen": 3.0}),
          pbs.Measure("gradeability_speed_kmh", "km/h", {"laden": None, "unladen": None}, reason="n/a")]
    c = pbs.card(load_vehicle("tractor-semitrailer"), "both", UNSTEERED, ms, cfg)
    m = c["measures"]
    assert m["low_speed_swept_path_m"]["level"] == {"laden": "L2", "unladen": "L1"}
    assert m["rearward_amplification"]["limits"]["laden"]["L1"] == pytest.approx(2.28)
    assert m["rearward_amplification"]["level"] == {"laden": "L1", "unladen": "L1"}
    assert m["gradeability_speed_kmh"]["level"] == {"laden": None, "unladen": None}
    assert c["level"] == "L2"
    json.dumps(c)


def test_set_refuses_unknown_keys_and_bad_values():
    with pytest.raises(pbs.PbsError, match="no 'speed'"):
        _cfg(**{"manoeuvres.lane_change.speed": 80})
    with pytest.raises(pbs.PbsError, match="expected a number"):
        _cfg(**{"manoeuvres.lane_change.speed_kmh": "fast"})
    # manoeuvre numbers are checked before any run, naming the argument
    for key, val, msg in (("manoeuvres.lane_change.speed_kmh", -80.0, r"speed_kmh: must be in \(0, 150\] km/h"),
                          ("manoeuvres.low_speed_turn.speed_kmh", 1e6, r"speed_kmh: must be in \(0, 150\]"),
                          ("manoeuvres.lane_change.frequency_hz", 0.0, r"frequency_hz: must be in \(0, 5\] Hz"),
                          ("manoeuvres.straight.length_m", float("inf"), "length_m: expected a finite number"),
                          ("manoeuvres.rollover.steer_rate_deg_s", 500.0, r"must be in \(0, 90\] deg/s"),
                          ("manoeuvres.straight.crossfall_pct", -1.0, "crossfall_pct: must be >= 0")):
        with pytest.raises(pbs.PbsError, match=msg):
            _cfg(**{key: val})
    _cfg(**{"manoeuvres.straight.crossfall_pct": 0.0, "manoeuvres.lane_change.speed_kmh": 80.0})  # allowed


def test_cli_errors_before_the_run(tmp_path, capsys):
    assert main(["pbs", "tractor-semitrailer", "--report", str(tmp_path / "r.txt")]) == 2
    assert "HTML" in capsys.readouterr().err
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["pbs", "tractor-semitrailer", "--csv-dir", str(f)]) == 2
    assert "is a file" in capsys.readouterr().err
    assert main(["pbs", "tractor-semitrailer", "--trailer-steering", "magic"]) == 2
    assert "--trailer-steering" in capsys.readouterr().err
    assert main(["pbs", "tractor-semitrailer", "--set", "nope=1"]) == 2
    assert "nope" in capsys.readouterr().err


def test_cli_card_json_csv_and_report(tmp_path, capsys):
    out = tmp_path / "card.json"
    rc = main(["pbs", "tractor-semitrailer", "--load", "laden", "--quiet", "--json", str(out), "--csv-dir",
               str(tmp_path / "csv"), "--report", str(tmp_path / "r.html")])
    assert rc == 0
    c = json.loads(out.read_text())
    assert set(c) >= {"vehicle", "load", "trailer_steering", "measures", "level"}
    assert c["load"] == "laden" and c["trailer_steering"] == "unsteered"
    for name in ("low_speed_swept_path_m", "frontal_swing_m", "tail_swing_m", "steer_tyre_friction_demand_pct",
                 "static_rollover_threshold_g", "rearward_amplification", "high_speed_transient_offtracking_m",
                 "yaw_damping_ratio", "high_speed_steady_offtracking_m", "tracking_ability_m", "startability_pct",
                 "gradeability_pct", "acceleration_capability_s"):
        e = c["measures"][name]
        assert set(e) >= {"value", "unit", "limits", "level"}
    ra = c["measures"]["rearward_amplification"]
    srt = c["measures"]["static_rollover_threshold_g"]
    assert srt["value"] == min(srt["per_roll_coupled_unit_g"]) - (min(srt["per_roll_coupled_unit_g"]) % 0.01) \
        or srt["value"] == pytest.approx(math.floor(min(srt["per_roll_coupled_unit_g"]) * 100) / 100)
    rrcu = math.floor(srt["rearmost_roll_coupled_unit_g"] * 100) / 100  # PBS rounds the SRT down to 0.01 g
    assert ra["limits"]["L1"] == pytest.approx(5.7 * rrcu)
    assert c["measures"]["gradeability_speed_kmh"]["value"] is None and "reason" in c["measures"]["gradeability_speed_kmh"]
    levels = [e["level"] for e in c["measures"].values() if e["level"] is not None]
    assert c["level"] == pbs.overall_level(levels)
    for f in ("low-speed-turn", "lane-change", "pulse-steer", "steady-turn", "rollover", "straight"):
        head = (tmp_path / "csv" / f"{f}.csv").read_text().splitlines()[0].split(",")
        assert head[0] == "t" and "unit1_ay" in head
    page = (tmp_path / "r.html").read_text()
    assert page.count("data:image/png;base64,") == 3 and "rearward_amplification" in page
    assert "overall level" in capsys.readouterr().out


def _skip_if_shipped_trailer_steer_model_predates_issue_12():
    """The shipped ArticTrailerSteer-v0 PPO model observes the layout before issue 12 (13 entries on the
    tractor-semitrailer); until it is retrained on the current one it cannot steer (skip, not fail)."""
    import zipfile
    from artic_agents.evaluate import model_path
    from artic_env.envs.trailer_steer import TrailerSteerTask
    spec = json.loads(zipfile.ZipFile(model_path("ArticTrailerSteer-v0_ppo")).read("data"))["observation_space"]
    if tuple(spec["_shape"]) == (13,) and TrailerSteerTask(1).observation_size != 13:
        pytest.skip("shipped ArticTrailerSteer-v0_ppo has the observation layout before issue 12: retrained in issue 12")


def test_a_trained_policy_steers_the_trailer_in_the_manoeuvres():
    """The shipped ArticTrailerSteer-v0 PPO model (tractor-semitrailer) as the trailer-steering law: its
    observation comes from the environment's own observe(); in the low-speed turn it steers the trailer axles
    (the commands reach the CSV columns) and keeps the trailer closer to the tractor's path than no steering."""
    pytest.importorskip("stable_baselines3")
    _skip_if_shipped_trailer_steer_model_predates_issue_12()
    v = load_vehicle("tractor-semitrailer")
    st = pbs.make_steering("ArticTrailerSteer-v0_ppo")
    assert st.name == "ArticTrailerSteer-v0_ppo.zip"
    ms, run = pbs.measure_low_speed({"laden": v}, _cfg(), st)
    steer = np.abs(run.columns["laden"]["unit1_axle2_steer_deg"])
    assert steer.max() > 2.0
    ms0, _ = pbs.measure_low_speed({"laden": v}, _cfg(), UNSTEERED)
    got = {m.name: m.value["laden"] for m in ms}
    ref = {m.name: m.value["laden"] for m in ms0}
    assert got["low_speed_swept_path_m"] < ref["low_speed_swept_path_m"] - 0.3
    with pytest.raises(ValueError, match="observations of shape"):  # trained on another vehicle
        pbs.measure_low_speed({"laden": load_vehicle("a-double")}, _cfg(), st)
    with pytest.raises(pbs.PbsError, match="trained on ArticBrakeBend-v0|cannot tell"):
        pbs.make_steering("ArticBrakeBend-v0_ppo")


def test_swedish_scheme_runs_its_own_measures():
    """--scheme se-hct: yaw-rate RA, HSTO, tracking deviation and braking in a turn, one requirement each; a
    tractor-semitrailer's last unit yaws about as much as the tractor (yaw-rate RA near 1), and on the 8.75 %
    crossfall its trailer runs downhill of the tractor by less than the trailer's half track."""
    c = pbs.assess("tractor-semitrailer", "laden", "unsteered", "se-hct")
    m = c["measures"]
    assert set(m) == {"rearward_amplification_yaw_rate", "high_speed_transient_offtracking_m",
                      "tracking_deviation_m", "braking_in_a_turn_deviation_m"}
    assert 0.7 < m["rearward_amplification_yaw_rate"]["value"] < 1.3
    assert 0.0 < m["tracking_deviation_m"]["value"] < 1.0
    assert m["braking_in_a_turn_deviation_m"]["limits"] == {"L1": 4.0}
    assert c["level"] in ("L1", "FAIL")


def test_yaw_damping_of_a_tractor_semitrailer_matches_its_linearised_yaw_mode():
    """The model linearised about straight running at 100 km/h (numerical Jacobian of one step) has one
    lightly damped yaw-articulation mode in 0.1-1 Hz (0.36 Hz, zeta 0.41); the pulse steer's log decrement of the
    yaw-rate peaks, the lowest over the units, must find its damping. (With several trailers the modes beat and
    the log decrement falls below the least damped mode: A-double 0.35 against 0.52, A-triple 0.19 against
    0.36; the standard's measure is the log decrement.)"""
    v = load_vehicle("tractor-semitrailer")
    modes = [(f, z) for f, z in pbs.linear_modes(v, 100.0) if 0.1 <= f <= 1.0]
    f_yaw, z_yaw = min(modes, key=lambda m: m[1])
    assert 0.2 < f_yaw < 0.6
    ms, _ = pbs.measure_yaw_damping({"laden": v}, _cfg(), UNSTEERED)
    assert ms[0].value["laden"] == pytest.approx(z_yaw, abs=0.05)
