"""Regressions of a black-box audit of the command line's input checks: each bad input is
one line naming the flag or file and key, exit status 2, no traceback, and nothing already
written is lost or half-written.  Every test fails before anything simulates long (at
argument parsing, in validation) or uses the catalogue's fast subset."""

from __future__ import annotations

from pathlib import Path

import pytest

from dehb_io import InputError
from scenarios import cli
from tests.scenarios.cli_checks import one_line as _one_line

NO_STOP = "driver: {p_demand_bar: 0}\nsim: {t_end_s: 1.0}\n"   # a second of coasting


def _files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


# ------------------------------------------------------------ 2: catalogue --abs, its folder

def test_catalogue_abs_is_checked_at_argument_parsing(tmp_path, capsys):
    out = tmp_path / "cat"
    (out / "scenarios").mkdir(parents=True)
    (out / "scenarios" / "sudden_low_40.yaml").write_text("an earlier run's\n")
    before = _files(out)
    with pytest.raises(SystemExit) as e:
        cli.main(["catalogue", "--subset", "fast", "--out", str(out), "--workers", "1",
                  "--no-plots", "--abs", "foo"])
    assert e.value.code == 2
    _one_line(capsys, "--abs", "foo", "threshold", "slip")
    assert _files(out) == before


def test_a_bad_generated_scenario_writes_no_scenario_file(tmp_path):
    import scenarios.abs_catalogue as cat

    out = tmp_path / "cat"
    (out / "scenarios").mkdir(parents=True)
    (out / "scenarios" / "sudden_low_40.yaml").write_text("an earlier run's\n")
    before = _files(out)
    with pytest.raises(InputError, match="abs.type"):
        cat.run_catalogue(out, abs_type="foo", subset="fast", workers=1)
    assert _files(out) == before
    assert sorted(p.name for p in out.iterdir()) == ["scenarios"]    # no temporaries


def test_a_finished_catalogue_holds_only_its_own_scenarios(tmp_path, capsys):
    out = tmp_path / "cat"
    (out / "scenarios").mkdir(parents=True)
    (out / "scenarios" / "k_front_high__002.00bar.yaml").write_text("another subset's\n")
    (out / "scenarios" / "notes.txt").write_text("mine\n")
    assert cli.main(["catalogue", "--subset", "fast", "--out", str(out), "--workers", "1",
                     "--no-plots"]) == 0
    names = sorted(p.name for p in (out / "scenarios").iterdir())
    assert names == ["notes.txt", "stop_dry_50.yaml", "stop_dry_50__locked.yaml",
                     "sudden_low_40.yaml"]
    assert (out / "scenarios" / "notes.txt").read_text() == "mine\n"
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


# ------------------------------------------------------------------ 3: --scheduler's form

def test_a_report_that_cannot_be_written_keeps_the_earlier_runs_scenarios(
        tmp_path, capsys, monkeypatch):
    # the new scenarios/ is swapped in only after the report is written: a full disk while
    # writing it left the new scenario files beside the earlier report
    import scenarios.abs_catalogue as cat

    out = tmp_path / "cat"
    (out / "scenarios").mkdir(parents=True)
    (out / "scenarios" / "sudden_low_40.yaml").write_text("an earlier run's\n")
    (out / "report.md").write_text("the earlier report\n")
    before = _files(out)

    def full_disk(*a, **k):
        raise OSError(28, "No space left on device", str(out / "report.md"))

    monkeypatch.setattr(cat, "write_report", full_disk)
    assert cli.main(["catalogue", "--subset", "fast", "--out", str(out), "--workers", "1",
                     "--no-plots"]) == 2
    _one_line(capsys, "No space left on device")
    assert _files(out) == before
    assert sorted(p.name for p in out.iterdir()) == ["report.md", "scenarios"]


@pytest.mark.parametrize("address", ["notanaddress", "nope", "http://127.0.0.1:8786",
                                     "tcp://127.0.0.1:99999"])
def test_catalogue_malformed_scheduler_writes_nothing(tmp_path, capsys, address):
    out = tmp_path / "X"
    assert cli.main(["catalogue", "--subset", "fast", "--out", str(out),
                     "--scheduler", address]) == 2
    _one_line(capsys, "--scheduler", "not a scheduler address")
    assert not out.exists()


def test_optimise_closed_loop_malformed_scheduler(tmp_path, capsys):
    out = tmp_path / "o"
    assert cli.main(["optimise", "--objective", "closed-loop", "--designs", "1",
                     "--scheduler", "notanaddress", "--out", str(out)]) == 2
    _one_line(capsys, "--scheduler", "notanaddress")
    assert not out.exists()


@pytest.mark.parametrize("option, value, message", [
    ("--scheduler", "nope", "nope"), ("--workers", "0", "outside 1 .. 256"),
    # distributed's other schemes failed with a traceback deep in distributed
    ("--scheduler", "inproc://x", "inproc:// scheme is not supported"),
    ("--scheduler", "tls://localhost:1", "tls:// scheme is not supported"),
    ("--scheduler", "ucx://localhost:1", "ucx:// scheme is not supported")])
def test_sweep_cluster_options_are_checked_before_anything_is_written(tmp_path, capsys, option,
                                                                      value, message):
    # the sweep engine's bound and address form, checked by the same function as catalogue
    # and optimise (scenarios.sweep.check_cluster_options)
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: emergency_130\naxes: {initial_speed_kmh: [50, 80]}\n")
    out = tmp_path / "s"
    assert cli.main(["sweep", str(spec), "--out", str(out), option, value]) == 2
    _one_line(capsys, option, message)
    assert not out.exists()


# ------------------------------------------------------------------------ 4: --workers

@pytest.mark.parametrize("n", ["0", "-1", "100000"])
def test_catalogue_workers_are_range_checked(tmp_path, capsys, n):
    out = tmp_path / "X"
    assert cli.main(["catalogue", "--subset", "fast", "--out", str(out), "--workers", n]) == 2
    _one_line(capsys, "--workers", "outside 1 .. 256")
    assert not out.exists()


def test_closed_loop_codesign_workers_have_the_sweep_engines_bound(tmp_path, capsys):
    # the same local cluster as catalogue and sweep: one bound (it was 1 .. 1024 here)
    out = tmp_path / "X"
    assert cli.main(["optimise", "--objective", "closed-loop", "--designs", "2", "--out",
                     str(out), "--workers", "300"]) == 2
    _one_line(capsys, "--workers", "outside 1 .. 256")
    assert not out.exists()


# ------------------------------------------------------------------ 5: empty NSGA-II front

def test_nsga2_empty_front_is_reported_not_a_crash(tmp_path, capsys):
    out = tmp_path / "op3"
    assert cli.main(["optimise", "--method", "nsga2", "--pop", "20", "--generations", "3",
                     "--seed", "3", "--quiet", "--out", str(out)]) == 0
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    assert "no feasible design found" in cap.out
    import json

    rep = json.loads((out / "pareto.json").read_text())
    assert rep["n_front"] == 0
    header = (out / "pareto.csv").read_text().splitlines()
    assert len(header) == 1 and "P_el_W" in header[0]


# ------------------------------------------------------------ 6: name-valued sweep axes

@pytest.mark.parametrize("axis, values, needle", [
    ("actuator.design", "[optimised, warp]", "warp"),
    ("vehicle", "[bev_midsize, nocar]", "nocar"),
])
def test_sweep_unknown_name_on_an_axis_is_the_specs_error(tmp_path, capsys, axis, values,
                                                         needle):
    spec = tmp_path / "spec.yaml"
    spec.write_text(f"base: emergency_130\naxes:\n  {axis}: {values}\n")
    out = tmp_path / "s"
    assert cli.main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 2
    _one_line(capsys, str(spec), f"axes.{axis}", needle)
    assert not out.exists()


# ------------------------------------------------------------------- 7: run folders

def test_a_plain_file_where_the_run_folder_goes_is_kept(tmp_path, capsys):
    f = tmp_path / "small.yaml"
    f.write_text(NO_STOP)
    out = tmp_path / "o3"
    out.mkdir()
    (out / "small").write_text("x\n")
    assert cli.main(["run", str(f), "--out", str(out), "--no-plots"]) == 2
    _one_line(capsys, str(out / "small"), "not a folder")
    assert (out / "small").read_text() == "x\n"
    assert sorted(p.name for p in out.iterdir()) == ["small"]


def test_a_rerun_keeps_the_users_files_and_replaces_the_tools(tmp_path):
    f = tmp_path / "small.yaml"
    f.write_text(NO_STOP)
    out = tmp_path / "o3"
    (out / "small").mkdir(parents=True)
    (out / "small" / "notes.txt").write_text("mine\n")
    (out / "small" / "speeds.png").write_bytes(b"an older run's plot")
    (out / "small" / "summary.json").write_text("{}\n")
    assert cli.main(["run", str(f), "--out", str(out), "--no-plots"]) == 0
    names = sorted(p.name for p in (out / "small").iterdir())
    assert names == ["notes.txt", "report.md", "summary.json", "trace.csv"]
    assert (out / "small" / "notes.txt").read_text() == "mine\n"
    assert (out / "small" / "summary.json").read_text() != "{}\n"
    assert sorted(p.name for p in out.iterdir()) == ["small"]


# --------------------------------------------------- 12: every file checked before any run

@pytest.mark.parametrize("bad", ["tyre: {file: nosuch.tir}\n",
                                 "actuator: {design: warp}\n"])
def test_a_bad_second_scenario_runs_nothing(tmp_path, capsys, bad):
    good, badf = tmp_path / "good.yaml", tmp_path / "bad.yaml"
    good.write_text(NO_STOP)
    badf.write_text(bad)
    out = tmp_path / "outmix"
    assert cli.main(["run", str(good), str(badf), "--out", str(out)]) == 2
    _one_line(capsys, str(badf))
    assert not out.exists()


# ------------------------------------------------------------------------------ minor

def test_sensitivity_unknown_base_names_base(tmp_path, capsys):
    assert cli.main(["sensitivity", "--base", "warp", "--out", str(tmp_path / "s")]) == 2
    err = _one_line(capsys, "--base", "warp")
    assert "--design" not in err


def test_de_honours_generations(monkeypatch, capsys):
    import scenarios.commands.optimise as opt

    seen = {}

    def fake_de(params, seed, **kw):
        seen.update(kw)
        raise KeyboardInterrupt     # stop here: the call's arguments are the test

    monkeypatch.setattr(opt, "run_de", fake_de)
    assert cli.main(["optimise", "--method", "de", "--generations", "3"]) == 130
    assert seen["maxiter"] == 3


def test_catalogue_refuses_a_plain_file_where_its_scenario_folder_goes(tmp_path, capsys):
    out = tmp_path / "cat"
    out.mkdir()
    (out / "scenarios").write_text("mine\n")
    assert cli.main(["catalogue", "--subset", "fast", "--out", str(out), "--workers", "1",
                     "--no-plots"]) == 2
    _one_line(capsys, str(out / "scenarios"), "not a folder")
    assert (out / "scenarios").read_text() == "mine\n"
    assert sorted(p.name for p in out.iterdir()) == ["scenarios"]


@pytest.mark.parametrize("text, key, needle", [
    # a trace spacing that is no whole number of steps is the spacing's fault, not dt_s's
    ("base: emergency_130\nsim: {output_dt_s: 0.00025, dt_s: 0.0001}\n", "sim.output_dt_s",
     "whole number of steps"),
    # a fault whose onset lies after the run's end would never fire (as a brake demand
    # after the end, which is refused too)
    ("base: emergency_130\nfaults: [{corner: FL, kind: motor_open, t_s: 100}]\n",
     "faults[0].t_s", "after the end"),
    # an empty file says so, not 'got NoneType'
    ("", None, "got nothing (empty)"),
])
def test_messages_name_the_key_at_fault(tmp_path, capsys, text, key, needle):
    f = tmp_path / "s.yaml"
    f.write_text(text)
    out = tmp_path / "out"
    assert cli.main(["run", str(f), "--out", str(out), "--no-plots"]) == 2
    err = _one_line(capsys, "s.yaml", needle)
    assert "NoneType" not in err
    if key is not None:
        assert f": {key}: " in err
    assert not (out / "s").exists()


@pytest.mark.parametrize("argv", [["run"], ["size"]])
def test_an_empty_out_is_refused_not_taken_as_the_current_folder(tmp_path, capsys,
                                                                 monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    assert cli.main([*argv, "--out", ""]) == 2
    _one_line(capsys, "--out", "is empty")
    assert list(tmp_path.iterdir()) == []


def test_a_value_a_file_takes_from_its_base_is_the_bases_error(tmp_path, capsys):
    # the base's road is out of range: the base is named, with the file whose base: names
    # it (through a chain of two); a value the child gives itself stays the child's
    (tmp_path / "b.yaml").write_text(
        "base: emergency_130\nroad:\n  segments:\n    - {x_from_m: 0, mu_left: 1.0, "
        "mu_right: 1.0}\n    - {x_from_m: 50, mu_left: 7.0, mu_right: 1.0}\n")
    (tmp_path / "c.yaml").write_text("base: b.yaml\ninitial_speed_kmh: 100\n")
    (tmp_path / "d.yaml").write_text("base: c.yaml\nabs: {enabled: false}\n")
    (tmp_path / "e.yaml").write_text(
        "base: b.yaml\nroad: {segments: [{x_from_m: 0, mu_left: 9.0, mu_right: 1.0}]}\n")
    out = tmp_path / "out"
    for child, pointer in (("c", "c.yaml"), ("d", "c.yaml")):
        assert cli.main(["run", str(tmp_path / f"{child}.yaml"), "--out", str(out)]) == 2
        err = _one_line(capsys, "b.yaml: road.segments[1].mu_left: 7.0 is above the maximum",
                        f"(referenced by {tmp_path / pointer}: base)")
        assert f"{child}.yaml: road" not in err
    assert cli.main(["run", str(tmp_path / "e.yaml"), "--out", str(out)]) == 2
    err = _one_line(capsys, "e.yaml: road.segments[0].mu_left: 9.0")
    assert "referenced by" not in err
    assert not out.exists()


@pytest.mark.parametrize("value", ["-1e-3", "-2.5E-4", "-1e+2"])
def test_a_negative_number_in_exponent_form_is_a_value_not_an_option(capsys, value):
    # argparse's own pattern (before Python 3.13) reads -1e-3 as an option, so the range
    # check never saw it: "--cycle: expected one argument"
    assert cli.main(["tune", "--cycle", value]) == 2
    assert str(float(value)) in _one_line(capsys, "--cycle", "s is outside 1e-5 .. 0.1 s")
