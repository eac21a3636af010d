"""The CLI's one error boundary: user and file-system errors are one line and exit 2; a bug
in dehb keeps its traceback."""

from __future__ import annotations

import json

import pytest

from scenarios import cli
from scenarios.schema import SCENARIO_DIR
from tests.scenarios.cli_checks import one_line as _one_line

BASE = (SCENARIO_DIR / "emergency_130.yaml").read_text()


def test_out_naming_an_existing_file_is_one_line(tmp_path, capsys):
    f = tmp_path / "taken"
    f.write_text("")
    assert cli.main(["size", "--out", str(f)]) == 2
    _one_line(capsys, str(f), "--out", "not a folder")


def test_out_below_a_file_is_one_line(tmp_path, capsys):
    (tmp_path / "taken").write_text("")
    assert cli.main(["run", "--out", str(tmp_path / "taken" / "sub")]) == 2
    _one_line(capsys, "--out")


def test_tune_write_to_a_folder_is_refused_before_tuning(tmp_path, capsys):
    assert cli.main(["tune", "--write", str(tmp_path)]) == 2
    _one_line(capsys, "--write", "is a folder")


@pytest.mark.parametrize("key, name, shipped", [
    ("--rule", "rule.yaml", "controllers/params/tuning.yaml"),
    ("--params", "corner.yaml", "actuator/params/corner.yaml")])
def test_tune_write_onto_one_of_its_inputs_is_refused_and_the_input_kept(tmp_path, capsys,
                                                                        key, name, shipped):
    # --write onto the rule (or corner) file it reads replaced that input with a gains file
    from pathlib import Path

    f = tmp_path / name
    text = (Path(__file__).parents[2] / shipped).read_text()
    f.write_text(text)
    assert cli.main(["tune", "--design", "optimised", key, str(f), "--write", str(f)]) == 2
    _one_line(capsys, "--write", f"is also the {key} input")
    assert f.read_text() == text


@pytest.mark.parametrize("args, key", [
    (["--seed", "-1"], "--seed"), (["--pop", "100000000"], "--pop"), (["--pop", "7"], "--pop"),
    (["--stall", "-5"], "--stall"), (["--generations", "0"], "--generations"),
    (["--seed", "x"], "--seed"),
])
def test_optimise_integers_out_of_bounds_are_one_line(capsys, args, key):
    code = None
    try:
        code = cli.main(["optimise", "--quiet", *args])
    except SystemExit as exc:        # argparse's own errors exit from parse_args
        code = exc.code
    assert code == 2
    _one_line(capsys, key)


def test_a_scenario_path_that_is_a_folder_is_one_line(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    _one_line(capsys, "is a folder")


@pytest.mark.parametrize("exc, needle", [
    (PermissionError(13, "Permission denied", "/x/out/run"), "/x/out/run: --out: Permission"),
    (IsADirectoryError(21, "Is a directory", "/x/in.yaml"), "/x/in.yaml: Is a directory"),
    (OSError(28, "No space left on device", "/x/out/trace.csv"), "No space left"),
    (RecursionError("maximum recursion depth exceeded"), "nested too deeply"),
    (UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"), "not UTF-8"),
])
def test_file_system_and_input_exceptions_become_one_line(monkeypatch, capsys, exc, needle):
    def boom(args):
        raise exc

    monkeypatch.setattr("scenarios.commands.compare.run", boom)
    assert cli.main(["compare", "/x/a", "/x/b", "--out", "/x/out"]) == 2
    _one_line(capsys, "dehb compare: ", needle)


def test_a_bug_in_dehb_keeps_its_traceback(monkeypatch):
    def bug(args):
        return 1 / 0

    monkeypatch.setattr("scenarios.commands.compare.run", bug)
    with pytest.raises(ZeroDivisionError):
        cli.main(["compare", "a", "b", "--out", "o"])


def test_unknown_design_in_a_scenario_names_the_scenario_and_its_key(tmp_path, capsys):
    f = tmp_path / "s.yaml"
    f.write_text(BASE.replace("design: optimised", "design: foo"))
    assert "design: foo" in f.read_text()
    assert cli.main(["run", str(f), "--out", str(tmp_path / "o")]) == 2
    _one_line(capsys, f"{f}: actuator.design: unknown design 'foo'")
    assert not (tmp_path / "o" / "emergency_130").exists()


def test_an_error_in_a_referenced_file_names_the_scenario_too(tmp_path, capsys):
    car = tmp_path / "car.yaml"
    car.write_text((SCENARIO_DIR.parent / "vehicle" / "params" / "bev_midsize.yaml").read_text()
                   .replace("mass_kg: 2200.0", "mass_kg: 100"))
    f = tmp_path / "s.yaml"
    f.write_text(BASE.replace("vehicle: bev_midsize", f"vehicle: {car}"))
    assert cli.main(["run", str(f), "--out", str(tmp_path / "o")]) == 2
    _one_line(capsys, f"{car}: mass_kg:", f"(referenced by {f}: vehicle)")


def test_tyre_load_outside_the_files_fzmin_fzmax_is_refused(capsys):
    from vehicle.parameters import SEDAN_TIR

    assert cli.main(["tyre", str(SEDAN_TIR), "--fz", "1e30"]) == 2
    _one_line(capsys, "--fz", "225 .. 10125 N")


def _fake_run(d, summary=None, trace=None):
    from scenarios.runs import TRACE_COLUMNS

    d.mkdir(parents=True)
    s = {"scenario": d.name, "mfdd_mps2": 8.0, "stopping_distance_m": 80.0,
         "stop_time_s": 5.0, "energy_total_J": 200.0, "peak_current_A": 40.0,
         "peak_power_W": 500.0}
    (d / "summary.json").write_text(summary if summary is not None else json.dumps(s))
    if trace is None:
        cols = list(TRACE_COLUMNS)
        rows = [",".join(cols)] + [",".join(str(i * 0.001 + j) for j in range(len(cols)))
                                   for i in range(5)]
        trace = "\n".join(rows) + "\n"
    (d / "trace.csv").write_text(trace)
    return d


@pytest.mark.parametrize("summary, trace, needle", [
    ("[1, 2]", None, "summary.json: expected a mapping, got list"),
    ("\x00\xff binary", None, "summary.json"),
    ('{"scenario": "b", "mfdd_mps2": "fast"}', None, "mfdd_mps2: expected a number"),
    ('{"scenario": "b", "mfdd_mps2": NaN}', None, "NaN is not JSON"),
    (None, "t_s,vx_mps\n", "column missing"),
    (None, "", "no header"),
    # a repeated key was read as its last value; a line break in the name started a
    # Markdown block of its own in compare.md's heading
    ('{"scenario": "b", "scenario": "c"}', None, "'scenario' appears twice"),
    ('{"scenario": "b\\n# injected"}', None, "scenario: expected a printable name"),
])
def test_compare_of_a_damaged_run_folder_is_one_line(tmp_path, capsys, summary, trace, needle):
    a = _fake_run(tmp_path / "a")
    b = _fake_run(tmp_path / "b", summary, trace)
    assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 2
    _one_line(capsys, needle)


def test_compare_of_a_header_only_short_or_text_trace_is_one_line(tmp_path, capsys):
    from scenarios.runs import TRACE_COLUMNS

    a = _fake_run(tmp_path / "a")
    head = ",".join(TRACE_COLUMNS)
    row = ",".join("1" for _ in TRACE_COLUMNS)
    for name, trace, needle in (
            ("header", head + "\n", "0 data rows"),
            ("short", head + "\n" + row + "\n", "1 data rows"),
            ("cut", head + "\n" + row + "\n" + row[:5] + "\n", "line 3: 3 cells"),
            ("text", head + "\n" + row + "\n" + row.replace("1", "abc", 1) + "\n",
             "line 3, column t_s: not a number: 'abc'")):
        b = _fake_run(tmp_path / name, trace=trace)
        assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 2
        _one_line(capsys, needle)


def test_compare_of_two_sound_runs_writes_valid_json(tmp_path, capsys):
    a, b = _fake_run(tmp_path / "a"), _fake_run(tmp_path / "b")
    assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 0
    json.loads((tmp_path / "c" / "compare.json").read_text(),
               parse_constant=lambda c: pytest.fail(c))


@pytest.mark.parametrize("argv, key, words", [
    (["run", "EMERGENCY_130"], "EMERGENCY_130", "nor a shipped scenario"),
    (["run", ""], "scenario", "an empty name"),
    (["catalogue", "--vehicle", "nope", "--subset", "fast"], "--vehicle", "unknown vehicle"),
    (["optimise", "--method", "de", "--pop", "2"], "--elite", "[0, --pop) = [0, 2)"),
    # options the chosen mode ignored without a word
    (["optimise", "--method", "nsga2", "--de"], "--de", "cannot be combined with --method"),
    (["optimise", "--workers", "2"], "--workers", "applies to --objective closed-loop only"),
])
def test_messages_name_what_the_user_gave(tmp_path, capsys, argv, key, words):
    # an audit's cases: a mistyped name said only "no such file", the catalogue named its
    # yaml key for a command-line option, --elite was blamed without the --pop it is held to
    assert cli.main([*argv, "--out", str(tmp_path / "o")]) == 2
    _one_line(capsys, key, words)
    assert not (tmp_path / "o").exists()


def test_ctrl_c_while_the_packages_load_is_one_line_and_exit_130(monkeypatch, capsys):
    # the console script imported the CLI (numpy, numba, the kernels) outside any handler:
    # Ctrl-C in that second printed a 40-line traceback
    import builtins

    from dehb_io import launch

    real = builtins.__import__

    def importing(name, *args, **kwargs):
        if name == "scenarios.cli":
            raise KeyboardInterrupt
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", importing)
    assert launch.main(["list"]) == 130
    assert capsys.readouterr().err == "dehb: interrupted\n"
    monkeypatch.setattr(builtins, "__import__", real)
    assert launch.main(["list"]) == 0


def test_compare_of_a_folder_or_pipe_where_the_trace_belongs_says_so(tmp_path, capsys):
    import os

    a = _fake_run(tmp_path / "a")
    b = _fake_run(tmp_path / "b")
    (b / "trace.csv").unlink()
    (b / "trace.csv").mkdir()
    assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 2
    _one_line(capsys, "trace.csv: is a folder, not a file")
    (b / "trace.csv").rmdir()
    os.mkfifo(b / "trace.csv")
    assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 2
    _one_line(capsys, "trace.csv: not a regular file (a device, socket or pipe)")
