"""Scenario files are validated before anything runs: one line naming file and key."""

from __future__ import annotations

from pathlib import Path

import pytest

from dehb_io import InputError
from scenarios.cli import main
from scenarios.schema import SCENARIO_DIR, load_scenario

SHIPPED = sorted(SCENARIO_DIR.glob("*.yaml"))


def test_the_shipped_scenarios_include_the_papers_stop_and_its_twins():
    names = {p.stem for p in SHIPPED}
    assert {"emergency_130", "emergency_130_noabs", "emergency_130_solution_a"} <= names
    assert any("mu_split" in n for n in names) and any("low_mu" in n for n in names)


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_scenarios_validate(path):
    sc = load_scenario(path)
    assert sc.v0 > 0 and sc.dt <= sc.output_dt <= 1e-3


def test_emergency_130_is_the_papers_manoeuvre():
    sc = load_scenario(SCENARIO_DIR / "emergency_130.yaml")
    assert sc.v0 * 3.6 == pytest.approx(130.0)
    assert sc.abs_enabled and sc.designs == ("optimised",) * 4


BASE = (SCENARIO_DIR / "emergency_130.yaml").read_text()


@pytest.mark.parametrize("old,new,key", [
    ("initial_speed_kmh: 130.0", "initial_speed_kmh: -5", "initial_speed_kmh"),
    ("initial_speed_kmh: 130.0", "initial_speed_kmh: .nan", "initial_speed_kmh"),
    ("initial_speed_kmh: 130.0", "initial_speed_kmh: fast", "initial_speed_kmh"),
    ("  enabled: true", "  enabled: 1", "abs.enabled"),
    ("  enabled: true", "  enabled: true\n  type: fuzzy", "abs.type"),
    ("  p_demand_bar: 150.0", "  p_demand_bar: 900.0", "driver.p_demand_bar"),
    ("  p_demand_bar: 150.0", "  p_demand_psi: 150.0", "driver.p_demand_psi"),
    ("mu_left: 1.0", "mu_left: 7.0", "road.segments[0].mu_left"),
    ("  model: mf", "  model: magic", "tyre.model"),
    ("  dt_s: 1.0e-4", "  dt_s: 1.0e-2", "sim.dt_s"),
    ("  vehicle_substeps: 10", "  vehicle_substeps: 20", "sim.vehicle_substeps"),
    ("vehicle: bev_midsize", "vehicle: missing/car.yaml", "vehicle"),
    ("name: emergency_130", "colour: red", "colour"),
])
def test_bad_scenario_value_names_file_and_key(tmp_path, old, new, key):
    assert old in BASE
    f = tmp_path / "s.yaml"
    f.write_text(BASE.replace(old, new, 1))
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.key == key and exc.value.source == str(f)


def test_malformed_yaml_is_one_line_with_exit_2(tmp_path, capsys):
    f = tmp_path / "broken.yaml"
    f.write_text("name: [unclosed\n")
    assert main(["run", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "broken.yaml" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_a_bad_file_among_several_stops_before_any_run(tmp_path, capsys):
    f = tmp_path / "bad.yaml"
    f.write_text(BASE.replace("initial_speed_kmh: 130.0", "initial_speed_kmh: .inf"))
    good = str(SCENARIO_DIR / "emergency_130.yaml")
    assert main(["run", good, str(f), "--out", str(tmp_path / "o")]) == 2
    assert not (tmp_path / "o").exists()
    assert "initial_speed_kmh" in capsys.readouterr().err


def test_unknown_file_is_exit_2(tmp_path, capsys):
    assert main(["run", str(Path(tmp_path) / "nope.yaml")]) == 2
    assert "nope.yaml" in capsys.readouterr().err


def test_pressure_and_deceleration_demand_together_are_refused(tmp_path):
    f = tmp_path / "s.yaml"
    both = "  p_demand_bar: 150.0\n  decel_demand_mps2: 3.0"
    f.write_text(BASE.replace("  p_demand_bar: 150.0", both))
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.key == "driver.decel_demand_mps2"


def test_outputs_flags_must_be_booleans(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(BASE + "outputs: {plots: maybe}\n")
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.key == "outputs.plots"


@pytest.mark.parametrize("base_text, what", [("a: [\n", "malformed YAML"),
                                             ("", "expected a mapping"),
                                             ("- 1\n", "expected a mapping, got list")])
def test_a_base_that_is_not_a_scenario_mapping_names_the_file_pointing_to_it(tmp_path,
                                                                            base_text, what):
    # the base's own error named the base alone; the scenario the user ran went unsaid
    (tmp_path / "b.yaml").write_text(base_text)
    (tmp_path / "s.yaml").write_text("base: b.yaml\n")
    with pytest.raises(InputError) as exc:
        load_scenario(tmp_path / "s.yaml")
    line = str(exc.value)
    assert line.startswith(str(tmp_path / "b.yaml")) and what in line
    assert line.endswith(f"(referenced by {tmp_path / 's.yaml'}: base)")


@pytest.mark.parametrize("text, key, got", [("1: 2\nbase: emergency_130\n", None, "1 (int)"),
                                            ("base: emergency_130\ndriver: {~: 3}\n",
                                             "driver", "None (null)")])
def test_a_key_that_is_not_text_is_named_in_the_file_that_gives_it(tmp_path, text, key, got):
    # pydantic said "[1]: Keys should be strings", and blamed a base for the file's own key
    f = tmp_path / "s.yaml"
    f.write_text(text)
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.source == str(f) and exc.value.key == key
    assert exc.value.message == f"a key must be text, got {got}"
