"""Regressions of the black-box audit at the command line (defects 8-11): every parameter
file a scenario points to is named with the scenario file and key, ``dehb tyre`` takes the
shipped names a scenario takes, and the vehicle or tyre file at fault is one line, exit 2.
Every run here stops before the simulation (the error is found while loading), so no
numba kernel is compiled."""

import pytest

from scenarios import cli
from scenarios.schema import load_scenario

BASE = "base: emergency_130\nsim: {t_end_s: 0.2}\noutputs: {plots: false, trace: false}\n"


def _run(tmp_path, capsys, body: str, name: str = "s.yaml") -> str:
    f = tmp_path / name
    f.write_text(BASE + body)
    assert cli.main(["run", str(f), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


# ---- defect 8: params references name the scenario file and key --------------------------


@pytest.mark.parametrize("enabled", ["true", "false"])
def test_thermal_params_names_the_scenario_and_key(tmp_path, capsys, enabled):
    err = _run(tmp_path, capsys, f"thermal: {{enabled: {enabled}, params: nosuch}}\n")
    assert "nosuch: no such file (referenced by" in err and "s.yaml: thermal.params)" in err


def test_a_malformed_thermal_file_names_the_scenario_and_key(tmp_path, capsys):
    (tmp_path / "th.yaml").write_text("x: 1\n")
    err = _run(tmp_path, capsys, "thermal: {params: th.yaml}\n")
    assert "th.yaml: x: unknown key" in err and "s.yaml: thermal.params)" in err


def test_a_malformed_gains_file_is_not_a_missing_design(tmp_path, capsys):
    (tmp_path / "g.yaml").write_text("foo: [1\n")
    err = _run(tmp_path, capsys, "actuator: {gains: g.yaml}\n")
    assert "malformed YAML" in err and "s.yaml: actuator.gains)" in err


def test_a_base_in_another_folder_keeps_its_thermal_params(tmp_path):
    from actuator.thermal import THERMAL_FILE

    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "th.yaml").write_text(THERMAL_FILE.read_text())
    (sub / "base.yaml").write_text("base: emergency_130\nthermal: {params: th.yaml}\n")
    (tmp_path / "s.yaml").write_text("base: sub/base.yaml\n")
    assert load_scenario(tmp_path / "s.yaml").thermal_params == str((sub / "th.yaml").resolve())


def test_a_folder_as_a_scenario_reference_is_named_a_folder(tmp_path, capsys):
    (tmp_path / "d").mkdir()
    for body in ("tyre: {file: d/}\n", "abs: {params: d/}\n"):
        assert "is a folder, not a file: d/" in _run(tmp_path, capsys, body)


# ---- defect 9: the shipped SUV tyre -------------------------------------------------------


def test_the_suv_tyre_on_bev_midsize_says_what_to_do(tmp_path, capsys):
    err = _run(tmp_path, capsys, "tyre: {file: suv_pac2002}\n")
    assert "bev_midsize.yaml: rolling_radius_m:" in err and "0.82 r0" in err
    assert "use the vehicle set bev_midsize_suv_tyre" in err
    assert "(referenced by" in err and "s.yaml: vehicle)" in err


def test_dehb_list_shows_the_suv_vehicle_set(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert "bev_midsize_suv_tyre  bev_midsize on the SUV tyre (suv_pac2002)" in out


# ---- defect 10: dehb tyre takes shipped names ------------------------------------------


@pytest.mark.parametrize("name, model", [("sedan_pac2002", "mf"), ("suv_pac2002", "mf"),
                                         ("dugoff_dry_asphalt", "dugoff")])
def test_dehb_tyre_takes_a_shipped_name(capsys, name, model):
    assert cli.main(["tyre", name, "--fz", "4000"]) == 0
    assert capsys.readouterr().out.startswith(f"{name}: {model} tyre at Fz = 4000 N")


@pytest.mark.parametrize("arg, needle", [("{dir}", "{dir}: is a folder, not a file"),
                                         ("nosuch", "nosuch: no such file, nor a shipped "
                                          "tyre set (sedan_pac2002")])
def test_dehb_tyre_names_a_folder_and_an_unknown_name(tmp_path, capsys, arg, needle):
    arg, needle = arg.format(dir=tmp_path), needle.format(dir=tmp_path)
    assert cli.main(["tyre", arg, "--fz", "4000"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"dehb tyre: {needle}")
    assert len(err.strip().splitlines()) == 1


# ---- defect 11: a .tir of an unknown format at the command line ------------------------


def test_dehb_tyre_refuses_an_unknown_format(tmp_path, capsys):
    from vehicle.parameters import SEDAN_TIR

    f = tmp_path / "bogus.tir"
    f.write_text(SEDAN_TIR.read_text().replace("'PAC2002'", "'BOGUS'"))
    assert cli.main(["tyre", str(f), "--fz", "4000"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"dehb tyre: {f}: PROPERTY_FILE_FORMAT: 'BOGUS' is not")
    assert len(err.strip().splitlines()) == 1
