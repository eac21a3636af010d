"""Sweep specs are validated before anything runs (one line naming file and key, exit 2);
the samples are what the spec says; a sweep row is the run's own summary."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dehb_io import InputError
from scenarios.cli import main
from scenarios.schema import SCENARIO_DIR, load_scenario
from scenarios.sweep import _LOOP_ONLY, METRIC_NAMES, _prepared, load_spec, run_row

BASE = SCENARIO_DIR / "emergency_130.yaml"


def _spec(tmp_path, body: str, name="sweep.yaml"):
    f = tmp_path / name
    f.write_text(f"base: {BASE}\n" + body)
    return f


@pytest.mark.parametrize("body,key,words", [
    ("axes:\n  tyre.mu_scal: [0.5]\n", "axes.tyre.mu_scal", "unknown key"),
    ("axes:\n  colour: [red]\n", "axes.colour", "unknown key"),
    ("axes:\n  tyre.mu_scale: [0.5, 1.7]\n", "axes.tyre.mu_scale", "above the maximum 1.5"),
    ("axes:\n  tyre.mu_scale: {range: [0.3, 1.7], n: 3}\n", "axes.tyre.mu_scale",
     "above the maximum 1.5"),
    ("axes:\n  initial_speed_kmh: [fast]\n", "axes.initial_speed_kmh", "expected a number"),
    ("axes:\n  actuator.design: [missing/design.yaml]\n", "axes.actuator.design",
     "no such file"),
    ("axes:\n  tyre.mu_scale: []\n", "axes.tyre.mu_scale", "empty axis"),
    ("axes: {}\n", "axes", "no axes"),
    ("sample: grid\n", "axes", "missing required key"),
    ("axes:\n  tyre.mu_scale: 0.5\n", "axes.tyre.mu_scale", "expected a list of values"),
    ("axes:\n  tyre.mu_scale: {range: [1.0, 0.3], n: 3}\n", "axes.tyre.mu_scale.range",
     "lo < hi"),
    ("axes:\n  tyre.mu_scale: {range: [0.3, 1.0]}\n", "axes.tyre.mu_scale.n",
     "missing required key"),
    ("axes:\n  tyre.mu_scale: {range: [0.3, 1.0], n: 3, step: 2}\n",
     "axes.tyre.mu_scale.step", "unknown key"),
    ("axes:\n  tyre.mu_scale: [.nan]\n", "axes.tyre.mu_scale[0]", "finite"),
    ("sample: lhs\naxes:\n  tyre.mu_scale: {range: [0.3, 1.0]}\n", "n", "missing required"),
    ("sample: lhs\nn: 4\naxes:\n  tyre.mu_scale: {range: [0.3, 1.0], n: 3}\n",
     "axes.tyre.mu_scale.n", "only for sample grid"),
    ("n: 4\naxes:\n  tyre.mu_scale: [0.5]\n", "n", "only for sample lhs or sobol"),
    ("sample: random\naxes:\n  tyre.mu_scale: [0.5]\n", "sample", "'grid', 'lhs' or 'sobol'"),
    ("samples: grid\naxes:\n  tyre.mu_scale: [0.5]\n", "samples", "unknown key"),
    ("axes:\n  tyre: [{mu_scale: 0.5}]\n  tyre.mu_scale: [0.5]\n", "axes.tyre.mu_scale",
     "inside axis tyre"),
    ("axes:\n  road.segments[3].mu_left: [0.5]\n", "axes.road.segments[3].mu_left",
     "no item [3]"),
    ("axes:\n  sim.t_end_s: [0.05]\n", "axes.sim.t_end_s",
     "driver.t_start_s: brake demand starts after the end"),
    ("keep_traces: yes please\naxes:\n  tyre.mu_scale: [0.5]\n", "keep_traces",
     "valid boolean"),
])
def test_bad_spec_is_rejected_naming_file_and_key(tmp_path, body, key, words):
    f = _spec(tmp_path, body)
    with pytest.raises(InputError) as exc:
        load_spec(f)
    assert exc.value.source == str(f) and exc.value.key == key
    assert words in exc.value.message


def test_a_combination_the_schema_rejects_names_the_run_and_its_values(tmp_path):
    # each value alone is valid; together the brake demand would start after the end
    f = _spec(tmp_path, "axes:\n  driver.t_start_s: [0.1, 0.5]\n  sim.t_end_s: [0.3, 1.0]\n")
    with pytest.raises(InputError) as exc:
        load_spec(f)
    assert exc.value.key == "run 2 (driver.t_start_s=0.5, sim.t_end_s=0.3)"
    assert exc.value.message.startswith("driver.t_start_s:")


def test_base_may_name_a_shipped_scenario(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("base: emergency_130_solution_a\naxes:\n  tyre.mu_scale: [0.5]\n")
    plan = load_spec(f)
    assert plan.base_path == SCENARIO_DIR / "emergency_130_solution_a.yaml"
    assert plan.runs[0].scenario.designs == ("solution-a",) * 4


def test_missing_base_is_named(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("base: nowhere.yaml\naxes:\n  tyre.mu_scale: [0.5]\n")
    with pytest.raises(InputError) as exc:
        load_spec(f)
    assert exc.value.key == "base" and "no such file" in exc.value.message


def test_cli_bad_spec_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys):
    f = _spec(tmp_path, "axes:\n  tyre.mu_scale: {range: [0.3, 1.7], n: 8}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(f), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"dehb sweep: {f}: axes.tyre.mu_scale: 1.7 is above the maximum 1.5"
    assert not out.exists()


def test_grid_is_the_product_of_its_axes_first_axis_slowest(tmp_path):
    plan = load_spec(_spec(tmp_path, "axes:\n  initial_speed_kmh: [50, 80]\n"
                                     "  tyre.mu_scale: {range: [0.3, 1.0], n: 8}\n"
                                     "  actuator.design: [optimised, solution-a]\n"))
    assert len(plan.runs) == 2 * 8 * 2
    assert [r.run_id for r in plan.runs] == list(range(32))
    assert plan.runs[0].values == {"initial_speed_kmh": 50, "tyre.mu_scale": 0.3,
                                   "actuator.design": "optimised"}
    assert plan.runs[-1].values == {"initial_speed_kmh": 80, "tyre.mu_scale": 1.0,
                                    "actuator.design": "solution-a"}
    mus = sorted({r.values["tyre.mu_scale"] for r in plan.runs})
    assert mus == pytest.approx(np.linspace(0.3, 1.0, 8), rel=0, abs=1e-15)
    # the scenario carries the values, in SI
    sc = plan.runs[-1].scenario
    assert sc.v0 == pytest.approx(80 / 3.6) and sc.mu_scale == 1.0
    assert sc.designs == ("solution-a",) * 4
    assert plan.axis_types == {"initial_speed_kmh": "int64", "tyre.mu_scale": "float64",
                               "actuator.design": "string"}


@pytest.mark.parametrize("sample", ["lhs", "sobol"])
def test_lhs_and_sobol_fill_the_ranges_and_repeat_with_the_seed(tmp_path, sample):
    body = (f"sample: {sample}\nn: 64\nseed: 7\naxes:\n"
            "  initial_speed_kmh: {range: [50, 130]}\n"
            "  actuator.design: [optimised, solution-a]\n")
    a, b = load_spec(_spec(tmp_path, body, "a.yaml")), load_spec(_spec(tmp_path, body, "b.yaml"))
    va = [r.values for r in a.runs]
    assert va == [r.values for r in b.runs] and len(va) == 64
    v = np.array([x["initial_speed_kmh"] for x in va])
    assert v.min() >= 50 and v.max() <= 130
    # stratified: each eighth of the range holds 64 / 8 points (LHS exactly, Sobol' at 2^6)
    assert np.histogram(v, bins=8, range=(50, 130))[0].tolist() == [8] * 8
    designs = [x["actuator.design"] for x in va]
    assert designs.count("optimised") == designs.count("solution-a") == 32
    other = load_spec(_spec(tmp_path, body.replace("seed: 7", "seed: 8"), "c.yaml"))
    assert [r.values for r in other.runs] != va


def test_file_values_are_relative_to_the_spec(tmp_path):
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "mine.yaml").write_text(
        "d_mc_mm: 19.3\nl_s_mm: 1.7\ntau_g: 0.334\nD_rot_mm: 17.6\nL_rot_mm: 29.9\n"
        "n_coils: 71\n")
    plan = load_spec(_spec(tmp_path, "axes:\n  actuator.design: [designs/mine.yaml]\n"))
    assert plan.runs[0].values["actuator.design"] == "designs/mine.yaml"
    assert plan.runs[0].scenario.designs == (str(tmp_path / "designs" / "mine.yaml"),) * 4


def test_a_bad_file_given_as_an_axis_value_is_the_file_named(tmp_path):
    # the vehicle file's error named neither that file nor the axis's value, and blamed the
    # base scenario ("referenced by emergency_130.yaml: vehicle"), which never names it
    from vehicle.parameters import vehicle_path

    text = vehicle_path("bev_midsize").read_text()
    assert "mass_kg: 2200.0" in text
    heavy = tmp_path / "heavy.yaml"
    heavy.write_text(text.replace("mass_kg: 2200.0", "mass_kg: 2200000.0"))
    spec = _spec(tmp_path, "axes:\n  vehicle: [bev_midsize, heavy.yaml]\n")
    with pytest.raises(InputError) as exc:
        load_spec(spec)
    line = str(exc.value)
    assert line.startswith(f"{spec}: axes.vehicle: {heavy}: mass_kg: ")
    assert "referenced by" not in line


def test_the_fields_a_prepared_set_is_shared_across_do_not_change_it():
    import dataclasses
    import pickle

    from scenarios.closed_loop import prepare
    from scenarios.schema import RoadSegment

    other = {"source": "elsewhere.yaml", "name": "other", "description": "other",
             "mu_scale": 0.5, "segments": (RoadSegment(0.0, 0.5, 0.4),), "v0": 20.0,
             "t_brake_start": 0.2, "p_demand": 1e7, "decel_demand": 5.0, "front_share": 0.5,
             "rear_share": 0.3, "ramp": 0.1, "abs_enabled": False, "t_end": 3.0, "dt": 5e-5,
             "vehicle_substeps": 20, "output_dt": 5e-4, "plots": False, "write_trace": False,
             "path_radius": 100.0, "path_offset": 0.5, "steering": "lane",
             "steering_params": (("preview_s", 0.5),)}
    assert set(other) == _LOOP_ONLY
    sc = load_scenario(BASE)
    ref = pickle.dumps(prepare(sc))
    for name, value in other.items():
        assert getattr(sc, name) != value, name
        changed = dataclasses.replace(sc, **{name: value})
        assert pickle.dumps(prepare(changed)) == ref, f"prepare() reads Scenario.{name}"
    # and one it does read is not shared
    assert pickle.dumps(prepare(dataclasses.replace(sc, relaxation_scale=1.0))) != ref


def test_a_sweep_row_is_the_runs_own_summary_and_prepared_sets_are_shared(tmp_path):
    from scenarios import simulate

    plan = load_spec(_spec(tmp_path, "axes:\n  tyre.mu_scale: [0.5, 1.0]\n"
                                     "  initial_speed_kmh: [80]\n"))
    lo, hi = (r.scenario for r in plan.runs)
    pr = _prepared(lo, "t1")
    assert _prepared(hi, "t1") is pr             # mu and speed do not touch the parameter sets
    before = {k: pr[k].copy() for k in ("pv", "cp", "gains", "ap")}
    rows = [run_row(sc, "t1") for sc in (lo, hi)]
    for k, v in before.items():                    # the loop only reads a shared set
        assert np.array_equal(pr[k], v), k
    assert _prepared(hi, "t2") is not pr            # a new sweep prepares afresh
    ref = simulate(hi).summary()
    assert rows[1]["status"] == "ok" and set(rows[1]) == {*METRIC_NAMES, "status"}
    assert rows[1]["mfdd_mps2"] == ref["mfdd_mps2"]                 # bit-identical
    assert rows[1]["stopping_distance_m"] == ref["stopping_distance_m"]
    assert rows[1]["energy_J"] == ref["energy_total_J"]
    assert rows[1]["stopped"] and math.isfinite(rows[1]["stop_time_s"])
    # physics: half the road friction, a softer stop over a longer distance
    assert rows[0]["mfdd_mps2"] < 0.7 * rows[1]["mfdd_mps2"]
    assert rows[0]["stopping_distance_m"] > 1.4 * rows[1]["stopping_distance_m"]


def test_a_run_the_schema_lets_through_but_the_run_rejects_is_a_status(tmp_path):
    design = tmp_path / "untuned.yaml"      # a valid design without PID gains in pid.yaml
    design.write_text("d_mc_mm: 19.3\nl_s_mm: 1.7\ntau_g: 0.334\nD_rot_mm: 17.6\n"
                      "L_rot_mm: 29.9\nn_coils: 71\n")
    sc = load_scenario(BASE)
    bad = type(sc)(**{**sc.__dict__, "designs": (str(design),) * 4})
    row = run_row(bad, "t3")
    assert row["status"].startswith("actuator.design: no PID gains for design 'untuned'")
    assert all(row[m] is None for m in METRIC_NAMES)


def test_a_car_that_does_not_stop_is_an_ok_row_with_the_distance_it_travelled(tmp_path):
    plan = load_spec(_spec(tmp_path, "axes:\n  sim.t_end_s: [1.0]\n"))
    row = run_row(plan.runs[0].scenario, "t4")
    assert row["status"] == "ok" and row["stopped"] is False
    assert row["stopping_distance_m"] is None and row["stop_time_s"] is None
    # 0.9 s of braking from 130 km/h at about 9 m/s^2: 36 m/s * 0.9 s - 9 * 0.9^2 / 2 ~ 29 m
    assert 25.0 < row["distance_travelled_m"] < 33.0
    assert 90.0 < row["v_end_kmh"] < 115.0
