"""Regressions of the black-box audit of tyre and vehicle files (defects 9-11): the SUV tyre
has a vehicle set it fits, a radius set for another tyre says what to do, shipped tyre
names resolve in one place, and a .tir's PROPERTY_FILE_FORMAT decides how it is read.
Library level and fast: no simulation runs."""

import re

import pytest

from dehb_io import InputError, read_yaml
from vehicle.parameters import (
    PARAMS_DIR,
    SEDAN_TIR,
    TYRE_SETS,
    check_vehicle_tyre,
    load_vehicle,
    resolve_tyre,
    tyre_file,
    vehicle_path,
    vehicle_sets,
)
from vehicle.tir import load_tyre, read_tir
from vehicle.tyre import pure_slip_curves

SUV_TIR = TYRE_SETS["suv_pac2002"][1]
SEDAN_TEXT = SEDAN_TIR.read_text()


# ---- defect 9: the SUV tyre on the shipped car ---------------------------------------------


def test_the_suv_tyre_has_a_shipped_vehicle_set_that_fits_it():
    v = load_vehicle("bev_midsize_suv_tyre")
    assert "rolling_radius_m" not in v            # left to the tyre: 0.398 m, 0.97 r0
    check_vehicle_tyre(v, load_tyre(SUV_TIR), vehicle_path("bev_midsize_suv_tyre"))
    assert "bev_midsize_suv_tyre" in vehicle_sets()     # what dehb list shows


def test_the_suv_vehicle_set_is_bev_midsize_but_for_the_radius():
    # the same car as bench/slip_abs_catalogue.py's "own radius" file for the SUV tyre:
    # bev_midsize with its rolling_radius_m line dropped
    mine = read_yaml(PARAMS_DIR / "bev_midsize_suv_tyre.yaml")
    bev = read_yaml(PARAMS_DIR / "bev_midsize.yaml")
    assert bev["rolling_radius_m"] == 0.336        # the paper's car is unchanged
    assert {k: v for k, v in mine.items() if k != "name"} == \
        {k: v for k, v in bev.items() if k not in ("name", "rolling_radius_m")}


def test_a_radius_set_for_another_tyre_says_what_to_do():
    with pytest.raises(InputError) as exc:
        check_vehicle_tyre(load_vehicle("bev_midsize"), load_tyre(SUV_TIR),
                           vehicle_path("bev_midsize"))
    e = exc.value
    assert e.key == "rolling_radius_m" and e.source.endswith("bev_midsize.yaml")
    assert "0.82 r0" in e.message and "set for another tyre" in e.message
    assert "leave it out to take the tyre's (0.398 m" in e.message
    assert "use the vehicle set bev_midsize_suv_tyre" in e.message


def test_the_sedan_tyre_still_fits_bev_midsize():
    check_vehicle_tyre(load_vehicle("bev_midsize"), load_tyre(SEDAN_TIR),
                       vehicle_path("bev_midsize"))


# ---- defect 10: one resolver for tyre references ---------------------------------------


@pytest.mark.parametrize("name", sorted(TYRE_SETS))
def test_every_shipped_tyre_set_resolves_by_name(name):
    model, ref = resolve_tyre(name)
    assert (model, ref) == (TYRE_SETS[name][0], name)
    assert tyre_file(ref) == TYRE_SETS[name][1]
    # the Python API of `dehb tyre` takes the same names as the command, and gives the
    # curves of the file the name stands for
    from vehicle.tyre_curves import tyre_curves

    by_name = tyre_curves(name, 3000.0)[2]
    assert by_name == tyre_curves(TYRE_SETS[name][1], 3000.0)[2]
    assert by_name["peak_braking_Fx_N"] < -1000.0       # a braking peak of ~1 g at 3 kN
    with pytest.raises(InputError, match="outside the tyre's load range"):
        tyre_curves(name, float("nan"))


def test_a_folder_and_a_missing_name_are_named_as_such(tmp_path):
    with pytest.raises(InputError, match="is a folder, not a file"):
        resolve_tyre(str(tmp_path))
    with pytest.raises(InputError) as exc:
        resolve_tyre("nosuch")
    assert exc.value.source == "nosuch" and "sedan_pac2002" in exc.value.message
    with pytest.raises(InputError) as exc:         # as a scenario's key
        resolve_tyre(str(tmp_path), tmp_path, "s.yaml", "tyre.file")
    assert exc.value.key == "tyre.file" and "is a folder, not a file" in exc.value.message


# ---- defect 11: PROPERTY_FILE_FORMAT ---------------------------------------------------


def _tir(tmp_path, fmt: str | None, extra: str = "") -> str:
    """The Sedan file with its PROPERTY_FILE_FORMAT line replaced (or removed)."""
    line = "" if fmt is None else f"PROPERTY_FILE_FORMAT     ={fmt}\n{extra}"
    f = tmp_path / "t.tir"
    f.write_text(re.sub(r"PROPERTY_FILE_FORMAT.*\n", line, SEDAN_TEXT, count=1))
    return str(f)


@pytest.mark.parametrize("fmt", ["'PAC2002'", "'MF_05'", "'MF_52'", "'MF-TYRE'\nFITTYP = 6"])
def test_the_mf5_family_is_read_silently(tmp_path, capsys, fmt):
    f = _tir(tmp_path, fmt)
    assert read_tir(f).coeffs == read_tir(SEDAN_TIR).coeffs
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("fmt", ["'MF_61'", "'MF_62'", "'MF-TYRE'\nFITTYP = 61"])
def test_mf6_is_read_with_one_note(tmp_path, capsys, fmt):
    f = _tir(tmp_path, fmt)
    t = read_tir(f)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"dehb: note: {f}: ")
    assert "inflation-pressure terms" in err and "not modelled" in err
    # the same equations as the PAC2002 file it was made from
    assert (pure_slip_curves(t, 4000.0)["Fx_N"]
            == pure_slip_curves(read_tir(SEDAN_TIR), 4000.0)["Fx_N"]).all()
    read_tir(f)                                    # once per process, not per read
    assert capsys.readouterr().err == ""


def test_mf6_off_its_nominal_pressure_says_so(tmp_path, capsys):
    read_tir(_tir(tmp_path, "'MF_61'", "INFLPRES = 250000\nNOMPRES = 220000\n"))
    assert "INFLPRES 250000 Pa is not its NOMPRES 220000 Pa" in capsys.readouterr().err


def test_no_format_is_read_as_pac2002_with_a_note(tmp_path, capsys):
    f = _tir(tmp_path, None)
    assert read_tir(f).coeffs == read_tir(SEDAN_TIR).coeffs
    err = capsys.readouterr().err
    assert "PROPERTY_FILE_FORMAT: missing: read as PAC2002" in err and err.count("\n") == 1


@pytest.mark.parametrize("fmt, key", [("'BOGUS'", "PROPERTY_FILE_FORMAT"),
                                      ("'PAC94'", "PROPERTY_FILE_FORMAT"),
                                      ("'MF-TYRE'\nFITTYP = 7", "FITTYP"),
                                      # no int() of inf or nan: still one line, not a crash
                                      ("'MF-TYRE'\nFITTYP = inf", "FITTYP"),
                                      ("'MF-TYRE'\nFITTYP = nan", "FITTYP")])
def test_an_unknown_format_is_refused_naming_the_key(tmp_path, capsys, fmt, key):
    f = _tir(tmp_path, fmt)
    with pytest.raises(InputError) as exc:
        read_tir(f)
    assert exc.value.source == f and exc.value.key == key
    assert "\n" not in str(exc.value) and capsys.readouterr().err == ""


@pytest.mark.parametrize("path", [*sorted(p for _, p in TYRE_SETS.values())])
def test_the_shipped_tyres_still_load_without_a_note(capsys, path):
    load_tyre(path)
    assert capsys.readouterr().err == ""


def test_the_bench_lkx_variant_still_loads(tmp_path, capsys):
    # bench/slip_abs_catalogue.py's stiffer Sedan: its one LKX line replaced
    (line,) = [x for x in SEDAN_TEXT.splitlines() if x.split("=")[0].strip() == "LKX"]
    f = tmp_path / "lkx.tir"
    f.write_text(SEDAN_TEXT.replace(line, "LKX = 1.8"))
    assert read_tir(f).coeffs["LKX"] == 1.8 and capsys.readouterr().err == ""


def test_a_word_for_a_number_is_quoted_without_its_padding(tmp_path):
    # 'PCX1 = abc      $comment': the message quotes abc, not the blanks before the comment
    f = tmp_path / "t.tir"
    f.write_text(re.sub(r"\nPCX1\s*=\s*[^$\n]*", "\nPCX1 = abc        ", SEDAN_TEXT, count=1))
    with pytest.raises(InputError) as exc:
        read_tir(str(f))
    assert exc.value.key == "PCX1" and exc.value.message == "not a number: 'abc'"
