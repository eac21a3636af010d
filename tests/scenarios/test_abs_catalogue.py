"""The ABS catalogue: the regulation's arithmetic (hand-worked numbers) and a fast subset."""

import json

import numpy as np
import pytest

from scenarios import abs_catalogue as cat


def test_braking_rates_are_the_regulations_speed_bands_over_its_g():
    # 20 km/h in t seconds is 5.556 / (9.81 t) g; R13-H rounds it to 0.566 / t
    assert cat.braking_rate_40_20(1.0) == pytest.approx(20 / 3.6 / 9.81, rel=1e-3)
    assert cat.braking_rate_45_15(1.0) == pytest.approx(30 / 3.6 / 9.81, rel=1e-3)


def test_mean_of_the_three_shortest_times_within_5_percent_of_the_shortest():
    assert cat.mean_of_shortest_times([1.0, 1.02, 1.04, 1.2]) == pytest.approx(1.02)
    # fewer than three within 1.05 t_min: t_min itself (App. 2 1.1.3.2)
    assert cat.mean_of_shortest_times([1.0, 1.2, 1.3]) == 1.0
    assert cat.mean_of_shortest_times([np.nan, 2.0, 2.05, 2.08]) == pytest.approx(6.13 / 3)


def test_axle_and_vehicle_adhesion_by_hand():
    # P = 1000 kg, g = 9.81: F_f = F_r = 4905 N, h / E = 0.2, z_m = 0.5
    m, ff, fr, h, e = 1000.0, 4905.0, 4905.0, 0.5, 2.5
    k_f = cat.axle_adhesion(0.5, "front", m, ff, fr, h, e)
    # (4905 - 0.015 * 4905) / (4905 + 0.2 * 4905) = 0.985 / 1.2
    assert k_f == pytest.approx(0.985 / 1.2, rel=1e-12)
    k_r = cat.axle_adhesion(0.5, "rear", m, ff, fr, h, e)
    assert k_r == pytest.approx(0.985 / 0.8, rel=1e-12)
    # k_M at z_AL = 0.5: (k_f 1.2 + k_r 0.8) 4905 / 9810
    k_m = cat.vehicle_adhesion(k_f, k_r, 0.5, m, ff, fr, h, e)
    assert k_m == pytest.approx(0.985, rel=1e-12)


def test_split_braking_rate_asked_by_appendix_3():
    assert cat.z_mals_limit(0.8, 0.2) == pytest.approx(0.75 * 1.6 / 5)
    # k_L itself when it is the larger (k_H close to k_L)
    assert cat.z_mals_limit(0.5, 0.45) == pytest.approx(0.45)


def test_steering_correction_counts_from_the_angle_at_the_brake_start():
    t = np.linspace(0.0, 5.0, 501)
    sw = np.radians(np.where(t < 1.0, 10.0, 10.0 + 60.0 * (t - 1.0)))
    first, total = cat.steering_correction(t, sw, 1.0)
    assert first == pytest.approx(120.0) and total == pytest.approx(240.0)


def test_boundary_margin_is_the_inner_tyre_edge_distance_to_the_split_line():
    xw, yw = [1.3, 1.3, -1.4, -1.4], [0.77, -0.77, 0.755, -0.755]
    assert cat.boundary_margin([0.0], [0.0], xw, yw, 0.12) == pytest.approx(0.755 - 0.12)
    # 0.7 m to the left: the right tyres cross the line
    assert cat.boundary_margin([0.7], [0.0], xw, yw, 0.12) < 0.0


def test_fast_catalogue_writes_one_row_per_criterion(tmp_path):
    rows, res = cat.run_catalogue(tmp_path, subset="fast", workers=1)
    cat.write_report(tmp_path, rows, res, None, plots=False)
    data = json.loads((tmp_path / "catalogue.json").read_text())
    assert {r["test"] for r in data} == {"sudden_low_40", "stop_dry_50"}
    for r in data:
        assert set(r) >= {"test", "criterion", "value", "limit", "unit", "pass"}
    ideal = next(r["value"] for r in data if "ideal" in r["criterion"])
    sd = res["stop_dry_50"]["summary"]["stopping_distance_m"]
    locked = res["stop_dry_50__locked"]["summary"]["stopping_distance_m"]
    # physics, not tuning: nothing beats every wheel at its peak, and v0^2 / (2 mu g) with
    # mu ~1.2 bounds the ideal from below
    assert (50 / 3.6) ** 2 / (2 * 1.25 * 9.81) < ideal < min(sd, locked)
    assert "| stop_dry_50 |" in (tmp_path / "report.md").read_text()
    # each run's scenario file is written and loads alone
    from scenarios.schema import load_scenario

    assert load_scenario(tmp_path / "scenarios" / "stop_dry_50__locked.yaml").abs_enabled is False


def test_catalogue_runs_on_another_vehicle_file_and_refuses_a_bad_one(tmp_path, capsys):
    from scenarios import cli
    from scenarios.schema import load_scenario
    from vehicle.parameters import vehicle_path

    car = tmp_path / "car.yaml"
    shipped = vehicle_path("bev_midsize").read_text()
    assert "\ncarcass_damping_residual_long_s: 0.002\n" in shipped
    car.write_text(shipped.replace("\ncarcass_damping_residual_long_s: 0.002\n",
                                   "\ncarcass_damping_residual_long_s: 0.0\n"))
    out = tmp_path / "out"
    assert cli.main(["catalogue", "--vehicle", str(car), "--out", str(out), "--subset",
                     "fast", "--workers", "1", "--no-plots"]) == 0
    # every run, the locked-wheel twin too, is on the car given, by its absolute path
    for key in ("sudden_low_40", "stop_dry_50", "stop_dry_50__locked"):
        assert load_scenario(out / "scenarios" / f"{key}.yaml").vehicle == str(car.resolve())
    data = json.loads((out / "catalogue.json").read_text())
    assert {r["test"] for r in data} == {"sudden_low_40", "stop_dry_50"}
    assert f"Vehicle: `{car.resolve()}`" in (out / "report.md").read_text()
    # a set that does not exist: one line naming it, exit 2, nothing written
    bad = tmp_path / "bad"
    assert cli.main(["catalogue", "--vehicle", "no_such_car", "--out", str(bad),
                     "--subset", "fast", "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "no_such_car" in err
    assert "Traceback" not in err and not bad.exists()


def test_catalogue_on_the_sweep_engine_judges_as_in_one_process(tmp_path):
    # issue 12: dehb catalogue runs on the Dask sweep engine; the same runs on a
    # two-worker LocalCluster give the same criteria rows, value for value
    local, _ = cat.run_catalogue(tmp_path / "local", subset="fast", workers=1)
    dask, res = cat.run_catalogue(tmp_path / "dask", subset="fast", workers=2)
    assert dask == local
    assert all(r["status"] == "ok" for r in res.values())


@pytest.mark.parametrize("test", ["stop_ice_30", "stop_snow_30", "high_to_low_40", "split_50"])
def test_threshold_abs_keeps_every_wheel_from_locking_longer_than_brief(tmp_path, test):
    # Annex 6 5.3 / issue 11: no wheel locked (|slip| > 0.5) longer than 0.15 s above
    # 15 km/h; the four cases that locked 0.16-0.41 s before the ECU's first-application and
    # release rework (the first lock on ice and snow, the mu drop, the split)
    res = cat.run_one(cat.Run(test, f"{test}.yaml", {"abs": {"type": "threshold"}}),
                      str(tmp_path))
    assert cat.longest_lock(res["trace"]) <= cat.LOCK_BRIEF_S
    if test.startswith("high_to_low"):
        # the regulation's condition of the test: the ABS is cycling at the passage
        assert cat._cycling_row(test, res, "")["pass"]


def test_slip_abs_on_split_adhesion_keeps_the_drivers_correction_within_r13h(tmp_path):
    # Annex 6 5.3.4-5.3.6 with the slip-control ECU: its yaw-moment build-up delay and
    # split select-low keep the steering within 120 deg in 2 s and 240 deg in all, no tyre
    # across the boundary, no lock, and z_MALS at least App. 3's 0.75 (4 k_L + k_H) / 5
    # (k from the catalogue's own k tests: 0.265 low, 1.00 high)
    from vehicle import chassis as ch

    r = cat.run_one(cat.Run("split_50", "split_50.yaml", {"abs": {"type": "slip"}}),
                    str(tmp_path))
    tr, pv = r["trace"], r["pv"]
    first, total = cat.steering_correction(tr["t_s"], tr["steer_sw_rad"], r["t0"])
    assert first <= 120.0 and total <= 240.0
    assert cat.boundary_margin(tr["y_m"], tr["yaw_rad"], pv[ch.P_XW:ch.P_XW + 4],
                               pv[ch.P_YW:ch.P_YW + 4], 0.5 * r["width"]) >= 0.0
    assert cat.longest_lock(tr) <= cat.LOCK_BRIEF_S
    assert cat._z45_15(r) >= cat.z_mals_limit(1.00, 0.265)
    # select-low: both rear wheels brake at the pressure the low side's slip asks, the same
    # on both, never held at p_min by each other (that ratchet left the rear axle at 0.5 bar
    # for the whole stop)
    t = tr["t_s"]
    mid = (t > 1.0) & (tr["vx_mps"] > 15 / 3.6)
    for c in ("RL", "RR"):
        assert np.median(tr[f"p_{c}_bar"][mid]) > 5.0
    assert np.median(np.abs(tr["p_RL_bar"][mid] - tr["p_RR_bar"][mid])) < 1.0


@pytest.mark.parametrize("abs_type", ["threshold", "slip"])
@pytest.mark.parametrize("test, boundaries", [("high_to_low_40", (10.0, 11.0, 13.0)),
                                              ("high_to_low_120", (41.0, 43.0, 47.0))])
def test_high_to_low_locks_briefly_wherever_the_cycle_meets_the_boundary(abs_type, test,
                                                                        boundaries):
    # Annex 6 5.3.2 with either ECU, the boundary moved so that the passage meets the ABS
    # cycle at other phases (the catalogue's own files put it at 12 m and 45 m). Before the
    # corner's dump used the fluid's push and the build phase its lead cap, these locked
    # 0.14-0.27 s (threshold at 11 m: 0.19 s, a second lock after a blind re-apply)
    import yaml

    from scenarios import scenario_from_dict, simulate

    src = cat.CATALOGUE_DIR / f"{test}.yaml"
    for xb in boundaries:
        d = yaml.safe_load(src.read_text())
        d["abs"]["type"] = abs_type
        d["road"]["segments"][1]["x_from_m"] = xb
        tr = simulate(scenario_from_dict(d, source=src)).trace
        assert cat.longest_lock(tr) <= cat.LOCK_BRIEF_S, (xb, cat.longest_lock(tr))


def test_slip_abs_first_application_on_ice_does_not_lock_longer_than_brief(tmp_path):
    # the first lock on ice at 30 km/h held 0.27 s with the release to p_min alone
    res = cat.run_one(cat.Run("stop_ice_30", "stop_ice_30.yaml", {"abs": {"type": "slip"}}),
                      str(tmp_path))
    assert cat.longest_lock(res["trace"]) <= cat.LOCK_BRIEF_S


@pytest.mark.parametrize("abs_type", ["threshold", "slip"])
def test_iso7975_stop_from_a_steady_turn_keeps_the_car_within_half_a_metre_of_its_lane(
        tmp_path, abs_type):
    # the catalogue's ISO 7975 criterion: from a settled R 100 m / 80 km/h turn (the
    # accelerator held the speed, the driver's feed-forward the understeering car's angle)
    # a full ABS stop stays within 0.5 m of the lane. Braking at 2 s, inside the driver's
    # transient from the circle's tangent, it was 0.70 m
    r = cat.run_one(cat.Run("turn_iso7975", "turn_iso7975.yaml", {"abs": {"type": abs_type}}),
                    str(tmp_path))
    tr = r["trace"]
    t0 = r["t0"]
    assert abs(np.interp(t0, tr["t_s"], tr["vx_mps"]) * 3.6 - 80.0) < 0.1   # speed held
    assert np.abs(tr["path_error_m"][tr["t_s"] >= t0]).max() <= 0.5
    assert cat.longest_lock(tr) <= cat.LOCK_BRIEF_S
    # the stopping distance runs along the arc (earth x alone would make it shorter)
    assert 25.0 < r["summary"]["stopping_distance_m"] < 40.0


def test_slip_abs_tells_a_turn_from_a_split_road_by_the_yaw_rate(tmp_path):
    # ISO 7975's 0.5 g turn puts the inner front reference below 0.6 of the outer's, which
    # the split logic read as a split road and held the outer front wheel back by the
    # yaw-moment delay; with the yaw-rate sensor it is a turn (the low side is inside the
    # yaw): the outer front brakes to its own slip and the stop is shorter.  Counted as a
    # split always (split_ignore_lateral_g 2 g), the stop is 0.91 m longer (34.57 m against
    # 33.67 m; 1.07 m before slip_rate_lead_ms, which shortens the held-back stop by 0.15 m
    # and leaves the turn's within 0.02 m)
    from controllers import slip_abs as sa

    never = tmp_path / "never_a_turn.yaml"
    never.write_text(sa.SLIP_ABS_FILE.read_text().replace("split_ignore_lateral_g: 0.2",
                                                          "split_ignore_lateral_g: 2.0"))
    assert "split_ignore_lateral_g: 2.0" in never.read_text()
    sd = {}
    for key, params in (("turn", None), ("split", str(never))):
        ov = {"abs": {"type": "slip", **({"params": params} if params else {})}}
        r = cat.run_one(cat.Run("turn_iso7975", "turn_iso7975.yaml", ov), str(tmp_path))
        sd[key] = r["summary"]["stopping_distance_m"]
        if key == "turn":
            tr = r["trace"]
            m = (tr["t_s"] > r["t0"] + 0.3) & (tr["vx_mps"] > 15 / 3.6)
            # a left turn: FR is the outer, more loaded front wheel
            assert np.median(tr["p_FR_bar"][m]) > np.median(tr["p_FL_bar"][m]) + 5.0
            assert np.abs(tr["path_error_m"][tr["t_s"] >= r["t0"]]).max() <= 0.5
    assert sd["turn"] < sd["split"] - 0.6


def test_a_stop_that_does_not_end_within_its_run_fails_its_rows_instead_of_crashing(tmp_path):
    # a controller that never brings the car to rest (here: a 1 s run from 80 km/h on
    # snow) has no stopping distance or MFDD; the catalogue must judge that as failed
    cut = {"sim": {"t_end_s": 1.0}}
    r = cat.run_one(cat.Run("stop_snow_80", "stop_snow_80.yaml", cut), str(tmp_path))
    locked = cat.run_one(cat.Run("stop_snow_80__locked", "stop_snow_80.yaml",
                                 {**cut, "abs": {"enabled": False}}), str(tmp_path))
    assert r["summary"]["stopping_distance_m"] is None
    rows = cat._stop_rows("stop_snow_80", r, locked)
    judged = {x["criterion"]: x for x in rows}
    assert judged["stopping distance ABS / locked wheels"]["pass"] is False
    util = judged["friction utilisation MFDD / ideal MFDD"]
    assert util["value"] is None and util["pass"] is False
    json.dumps(rows, allow_nan=False)              # catalogue.json stays valid JSON
    # and the console names it (it crashed formatting None before)
    from scenarios.commands.catalogue import fail_line

    assert fail_line(util) == ("FAIL stop_snow_80: friction utilisation MFDD / ideal MFDD = "
                               f"not measured (limit {util['limit']})")
    assert fail_line({**util, "value": 0.8466}).endswith("= 0.8466 (limit >= 0.9)")


def test_a_car_that_spins_fails_a_row_of_its_own(tmp_path):
    # split adhesion from 50 km/h with the ABS off: the front wheels lock and the car turns
    # 140 deg (the audit's split-mu run spun the same way); its stopping-distance rows
    # alone would not say so.  A car that keeps its heading adds no row, and the locked
    # twins and the k tests (no ABS by the regulation's method) are not judged
    spun = cat.run_one(cat.Run("split_50", "split_50.yaml", {"abs": {"enabled": False}}),
                       str(tmp_path))
    assert spun["summary"]["spun"] and spun["summary"]["max_yaw_change_deg"] > 90.0
    straight = {"summary": {"spun": False, "max_yaw_change_deg": 0.1}}
    rows = cat._spin_rows({"split_50": spun, "split_50__locked": spun,
                           "k_front_high__002.00bar": spun, "stop_dry_50": straight})
    assert [(r["test"], r["pass"], r["unit"]) for r in rows] == [("split_50", False, "deg")]
    assert rows[0]["value"] == spun["summary"]["max_yaw_change_deg"]
    json.dumps(rows, allow_nan=False)


def test_k_test_applies_the_pedal_in_0_3_s_so_k_is_the_road_not_the_step(tmp_path):
    # App. 2 1.1: k is the largest braking force without lock at a constant input held
    # 40 -> 20 km/h.  The catalogue's k tests press the pedal in 0.3 s (ramp_s): a step input
    # locked the front wheels on the low surface in the onset transient at 15 bar, where the
    # ramped pedal keeps them rolling up to 16 bar and brakes harder (z 0.144 against the
    # step's best 0.135 at 14 bar)
    def run(p, ramp):
        r = cat.run_one(cat.Run(f"k_front_low__{p}_{ramp}", "k_front_low.yaml",
                                {"driver": {"p_demand_bar": p, "ramp_s": ramp}}), str(tmp_path))
        return cat._k_locked(r, "front"), cat.braking_rate_40_20(cat._k_time(r))

    locked_step, _ = run(15.0, 0.0)
    locked_ramp, z_ramp = run(15.0, 0.3)
    locked_14, z_14 = run(14.0, 0.0)
    assert locked_step and not locked_ramp and not locked_14
    assert z_ramp > 1.05 * z_14


def _z_al_share(surface, v0_kmh, abs_type=None, params=None):
    """The catalogue's zal file started at ``v0_kmh``: z_AL over the tyre-limited ideal's
    over the same 45 -> 15 km/h band (every wheel at its own peak, vehicle/ideal_stop.py:
    the road's physics, not the ECU), and the trace."""
    import yaml
    from scipy.integrate import trapezoid

    from scenarios import scenario_from_dict, simulate
    from vehicle.ideal_stop import tyre_limited_deceleration

    src = cat.CATALOGUE_DIR / f"zal_{surface}.yaml"
    kmh = 1 / 3.6
    band = np.linspace(15 * kmh, 45 * kmh, 61)
    d = yaml.safe_load(src.read_text())
    d["initial_speed_kmh"] = v0_kmh
    if abs_type:
        d["abs"]["type"] = abs_type
    if params:
        d["abs"]["params"] = str(params)
    res = simulate(scenario_from_dict(d, source=src))
    tr = res.trace
    z_al = cat.braking_rate_45_15(cat.crossing_time(tr["t_s"], tr["vx_mps"], 45 * kmh,
                                                    15 * kmh))
    mu = d["road"]["segments"][0]["mu_left"]
    a = np.array([tyre_limited_deceleration(res.prepared["pv"], [mu] * 4, float(v))
                  for v in band])
    return z_al / cat.braking_rate_45_15(trapezoid(1.0 / a, band)), tr


@pytest.mark.parametrize("surface", ["high", "low"])
def test_slip_abs_z_al_holds_wherever_the_stop_starts(surface):
    # App. 2 1.2's z_AL = 0.849 / t(45 -> 15 km/h) with the slip-control ECU, the
    # catalogue's zal file (from 55 km/h) started at 52, 55 and 58 km/h: so the ABS cycle
    # meets the 45 km/h mark at other phases. Each z_AL is within 5 % of the tyre-limited
    # ideal's over the same band (every wheel at its own peak, vehicle/ideal_stop.py: the
    # road's physics, not the ECU), and the three within 2 % of each other. Measured
    # 2026-12-13 (the car with its residual carcass damper): 0.976-0.984 of the ideal on the
    # high surface, 0.984-0.993 on the low
    share = [_z_al_share(surface, v0, "slip")[0] for v0 in (52.0, 55.0, 58.0)]
    assert min(share) >= 0.95, share
    assert max(share) / min(share) - 1.0 <= 0.02, share


def test_threshold_abs_z_al_on_the_high_surface_holds_wherever_the_stop_starts():
    # the same with the threshold ECU on the high surface. Without the car's residual
    # carcass damper it was bimodal, 0.918 / 0.801 / 0.922 of the ideal from 52 / 55 / 58
    # km/h (epsilon 0.84 from 55 km/h): the wheel's ringing on its carcass after the first
    # release read as a lock at 29 bar. Measured with it: 0.928 / 0.938 / 0.965 (epsilon
    # 0.974-1.015 from 52-60 km/h, README)
    share = [_z_al_share("high", v0, "threshold")[0] for v0 in (52.0, 55.0, 58.0)]
    assert min(share) >= 0.90, share
    assert max(share) / min(share) - 1.0 <= 0.05, share


def test_threshold_abs_on_the_low_surface_turns_back_near_the_peak(tmp_path):
    # R13-H's low surface (k 0.27): -a scales with the friction the car has shown
    # (abs.yaml, threshold_friction_*). With the fixed 1.6 g a front wheel running past its
    # peak (~0.04) never reached -a, each reduction ended early and the wheel cycled to slip
    # 0.26-0.28; z_AL was 0.77 of the tyre-limited ideal's over the same band (every wheel
    # at its own peak, vehicle/ideal_stop.py). From 52, 55 and 58 km/h, measured
    # 2026-12-13: 0.89-0.90 of the ideal, front slip at most 0.088-0.097 (fixed -a from
    # 55 km/h: 0.767, 0.257)
    from controllers.abs import ABS_FILE

    fixed = tmp_path / "abs_fixed.yaml"
    text = ABS_FILE.read_text()
    assert "threshold_friction_floor_g: 0.1 " in text
    fixed.write_text(text.replace("threshold_friction_floor_g: 0.1 ",
                                  "threshold_friction_floor_g: 0.8 "))   # = full: fixed -a
    kmh = 1 / 3.6

    def run(v0_kmh, params=None):
        share, tr = _z_al_share("low", v0_kmh, params=params)
        m = (tr["vx_mps"] < 45 * kmh) & (tr["vx_mps"] > 15 * kmh)
        return share, max(float(np.max(-tr[f"slip_{c}"][m])) for c in ("FL", "FR"))

    for v0 in (52.0, 55.0, 58.0):
        share, slip = run(v0)
        assert share >= 0.87 and slip <= 0.12, (v0, share, slip)
    share, slip = run(55.0, fixed)
    assert share < 0.80 and slip > 0.2, (share, slip)


@pytest.mark.parametrize("abs_type, mu_low, sd_max", [("slip", 0.25, 95.0),
                                                      ("slip", 0.1, 135.0),
                                                      ("threshold", 0.1, 140.0)])
def test_either_ecu_takes_the_split_yaw_moment_back_by_the_yaw_rate_from_100_kmh(
        tmp_path, abs_type, mu_low, sd_max):
    # Beyond R13-H's 50 km/h: split adhesion from 100 km/h with the preview driver.  The
    # GMA's bound alone holds the high front wheel back for 1-2 s; then the full split yaw
    # moment spun the car (slip ECU: yaw 153 deg, 17 m off the lane, the wheel at -525 deg;
    # threshold ECU on 0.1: 158 deg) with the front wheels at their longitudinal peak.  The
    # yaw-rate sensor's integral toward the high side takes the lead back
    # (yaw_moment_cut_bar_per_rad): no spin, the heading within 15 deg and the car within 5
    # m of its lane (measured: slip 7.9 / 11.6 deg, 2.1 / 4.0 m, 89.5 / 126.7 m; threshold
    # 7.4 deg, 4.1 m, 134.8 m).  With the cut off the same stop spins
    import yaml

    from controllers import abs as ab
    from controllers import slip_abs as sa
    from scenarios import scenario_from_dict, simulate

    shipped = sa.SLIP_ABS_FILE if abs_type == "slip" else ab.ABS_FILE
    text = shipped.read_text()
    assert "\nyaw_moment_cut_bar_per_rad: 3000.0 " in text
    off = tmp_path / "no_yaw_cut.yaml"
    off.write_text(text.replace("\nyaw_moment_cut_bar_per_rad: 3000.0 ",
                                "\nyaw_moment_cut_bar_per_rad: 0.0 "))
    src = cat.CATALOGUE_DIR.parent / "mu_split_100.yaml"
    out = {}
    for key, params in (("cut", None), ("off", str(off))):
        d = yaml.safe_load(src.read_text())
        d["road"]["segments"][0]["mu_right"] = mu_low
        d["driver"]["steering"] = "preview"
        d["abs"] = {"enabled": True, "type": abs_type,
                    **({"params": params} if params else {})}
        d["sim"]["t_end_s"] = 20.0
        out[key] = simulate(scenario_from_dict(d, source=src)).summary()
    cut = out["cut"]
    assert not cut["spun"] and cut["max_yaw_change_deg"] < 15.0
    assert cut["max_lateral_deviation_m"] < 5.0
    assert cut["stopping_distance_m"] < sd_max
    assert out["off"]["spun"]
