"""Fail-operational braking (issue 13): one front corner lost at the start of a full stop
from 100 km/h, the fault catalogue's rows and the faults no ECU can see."""

from __future__ import annotations

from dataclasses import replace

import pytest

from scenarios import load_scenario, simulate
from scenarios.cli import main
from scenarios.fault_catalogue import BASE, R13H_RESIDUAL_MFDD


@pytest.fixture(scope="module")
def runs():
    from controllers import blending as bl
    from scenarios.closed_loop import prepare

    base = load_scenario(BASE)
    t0 = base.t_brake_start
    fl_open = replace(base, faults=((0, "motor_open", t0, 0.0, 0.0),))
    friction_only = prepare(fl_open)
    friction_only["bp"] = friction_only["bp"].copy()
    friction_only["bp"][bl.BP_BACKUP] = 0.0
    return {"intact": simulate(base).summary(),
            "FL_open": simulate(fl_open).summary(),
            "FL_open_corners_only": simulate(fl_open, prepared=friction_only).summary(),
            "RR_open": simulate(replace(base, faults=((3, "motor_open", t0, 0.0, 0.0),)))
            .summary(),
            "bias_5": simulate(replace(base, faults=((0, "pressure_sensor_bias", t0, 5e5,
                                                       0.0),))).summary()}


def test_front_motor_open_keeps_the_lane_and_60_percent_of_the_intact_car(runs):
    s = runs["FL_open"]
    assert s["faults"][0]["detected_after_s"] <= 0.05
    assert s["max_lateral_deviation_m"] <= 0.5
    assert s["max_heading_error_deg"] < 5.0
    assert s["mfdd_mps2"] >= R13H_RESIDUAL_MFDD
    # the front axle motor backs the lost corner up (controllers/blending.py)
    assert s["mfdd_mps2"] >= 0.6 * runs["intact"]["mfdd_mps2"]
    assert "axle motor brakes FL and FR" in s["faults"][0]["reconfiguration"]


def test_with_the_friction_corners_alone_the_lane_bounds_a_lost_front_corner(runs):
    s = runs["FL_open_corners_only"]
    assert s["max_lateral_deviation_m"] <= 0.5 and s["max_heading_error_deg"] < 5.0
    # the lane-keeping driver (a preview driver with a 0.2 s delay, steering on the
    # previewed lateral error) holds the yaw moment of one lost front corner only with a
    # lane offset that grows as M v^2: quasi-static bound ~50 % of the intact car at
    # 0.45 m (README, "Fail-operational braking"); measured 49 %
    assert 0.46 * runs["intact"]["mfdd_mps2"] <= s["mfdd_mps2"] < runs["FL_open"]["mfdd_mps2"]
    assert s["energy_recovered_J"] == 0.0 < runs["FL_open"]["energy_recovered_J"]


def test_a_lost_rear_corner_keeps_60_percent_of_the_intact_deceleration(runs):
    s = runs["RR_open"]
    assert s["mfdd_mps2"] >= 0.6 * runs["intact"]["mfdd_mps2"]
    assert s["max_lateral_deviation_m"] <= 0.5


def test_the_intact_car_keeps_its_lane_to_the_centimetre(runs):
    assert runs["intact"]["max_lateral_deviation_m"] < 0.01
    assert runs["intact"]["max_heading_error_deg"] < 0.1


def test_a_5_bar_sensor_bias_goes_unnoticed(runs):
    f = runs["bias_5"]["faults"][0]
    assert not f["detected"]


def test_bad_fault_entry_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BASE.read_text() + "faults: [{corner: FX, kind: motor_open}]\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "faults[0].corner" in err


def test_a_motor_short_on_a_bldc_corner_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bldc_short.yaml"
    bad.write_text(f"base: {BASE}\nactuator: {{design: optimised-bldc}}\n"
                   "faults: [{corner: RR, kind: motor_short}]\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "faults[0].kind" in err and "BLDC" in err


def test_the_schema_offers_exactly_the_modelled_fault_kinds():
    import typing

    from actuator.faults import KINDS
    from scenarios.schema import Fault

    assert typing.get_args(Fault.model_fields["kind"].annotation) == KINDS


def _row(**over):
    row = {"kind": "motor_open", "corner": "FL", "detected": True,
           "detected_kind": "motor_open", "detected_after_s": 0.003, "pads_on_after_s": 0.14,
           "detection_delay_s": 0.003, "mfdd_mps2": 5.2, "mfdd_share_of_intact": 0.61,
           "stopping_distance_m": 70.0, "sd_increase_m": 18.0,
           "max_lateral_deviation_m": 0.4, "max_heading_error_deg": 1.0,
           "reconfiguration": "FL released"}
    return {**row, **over}


@pytest.mark.parametrize("over,failing", [
    ({}, None),
    ({"max_lateral_deviation_m": 0.51}, "lane"),
    ({"max_heading_error_deg": 5.0}, "heading"),
    ({"detected_kind": "motor_short"}, "detected"),
    ({"detection_delay_s": 0.051}, "detected_in_time"),
    ({"mfdd_share_of_intact": 0.59}, "share_of_intact"),
    ({"mfdd_mps2": 1.6}, "r13h_residual"),
])
def test_a_catalogue_row_fails_on_exactly_the_criterion_it_misses(over, failing):
    from scenarios.fault_catalogue import _judge

    r = _judge(_row(**over))
    assert [k for k, ok in r["checks"].items() if not ok] == ([failing] if failing else [])
    assert r["passed"] == (failing is None)


def test_the_catalogue_report_lists_every_row_and_the_undetectable_faults(tmp_path):
    import json

    from scenarios.fault_catalogue import _judge, write_catalogue

    cat = {"criteria": {"detect_max_s": 0.05, "lane_max_m": 0.5, "heading_max_deg": 5.0,
                        "r13h_residual_mfdd_mps2": 1.7, "share_of_intact_min": 0.6},
           "intact": {"mfdd_mps2": 8.5, "stopping_distance_m": 51.8},
           "faults": [_judge(_row()), _judge(_row(corner="RR", mfdd_share_of_intact=0.5))],
           "undetectable": [{**_row(kind="pressure_sensor_bias", detected=False), "bias_bar": 5.0,
                             "stop": "full_stop_100"}],
           "passed": 1, "total": 2}
    write_catalogue(tmp_path, cat)
    md = (tmp_path / "report.md").read_text()
    assert "**1 of 2 rows pass.**" in md and "| motor_open | RR |" in md
    assert "+5 bar" in md and json.loads((tmp_path / "catalogue.json").read_text())["total"] == 2


def test_a_bldc_corner_that_loses_its_motor_is_detected_and_released(tmp_path):
    from dehb_io import read_yaml
    from scenarios import scenario_from_dict

    d = read_yaml(BASE)
    d["actuator"] = {"design": "optimised-bldc"}
    d["faults"] = [{"corner": "FL", "kind": "motor_open"}]
    s = simulate(scenario_from_dict(d, source=BASE)).summary()
    f = s["faults"][0]
    assert f["detected_kind"] == "motor_open" and f["detected_after_s"] <= 0.05
    assert s["max_lateral_deviation_m"] <= 0.5 and f["reconfiguration"].startswith("FL released")


def test_on_packed_snow_a_lost_front_corner_keeps_the_lane_with_the_friction_it_sees():
    from dehb_io import read_yaml
    from scenarios import scenario_from_dict

    d = read_yaml(BASE)
    d["road"] = {"segments": [{"x_from_m": 0.0, "mu_left": 0.3, "mu_right": 0.3}]}
    d["sim"]["t_end_s"] = 30.0
    intact = simulate(scenario_from_dict(d, source=BASE)).summary()
    d["faults"] = [{"corner": "FL", "kind": "motor_open"}]
    s = simulate(scenario_from_dict(d, source=BASE)).summary()
    # the allocation's dry prior would spin the car out of its lane (README: 8.4 m). The
    # front motor backs the lost wheel: measured 91 % of the intact MFDD at 0.20 m (with the
    # backup ramping out at every ABS cycle of the partner past slip 0.2: 67 % at 0.35 m)
    assert s["max_lateral_deviation_m"] <= 0.3 and s["max_heading_error_deg"] < 5.0
    assert s["mfdd_mps2"] >= 0.85 * intact["mfdd_mps2"]
