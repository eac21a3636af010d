"""`dehb run` writes each run folder whole, inside --out, and the same bytes every time."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dehb_io import InputError
from scenarios import cli
from scenarios.schema import load_scenario

NO_STOP = "driver: {p_demand_bar: 0}\nsim: {t_end_s: 1.0}\n"


def _files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


UP_TWICE = '"' + "/".join(["..", "..", "x"]) + '"'      # a path two folders up


@pytest.mark.parametrize("name", ['".."', '"/tmp/elsewhere"', '"a\\0b"', UP_TWICE,
                                  '"' + "n" * 300 + '"', '".hidden"', '"a/b"'])
def test_an_unsafe_name_is_refused_before_anything_runs_or_is_written(tmp_path, capsys, name):
    f = tmp_path / "s.yaml"
    f.write_text(f"name: {name}\n" + NO_STOP)
    out = tmp_path / "out"
    assert cli.main(["run", str(f), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and f"{f}: name:" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_two_scenarios_of_one_name_are_refused(tmp_path, capsys):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("name: same\n" + NO_STOP)
    b.write_text("name: same\n" + NO_STOP)
    assert cli.main(["run", str(a), str(b), "--out", str(tmp_path / "o")]) == 2
    assert "same" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_a_car_that_does_not_stop_is_a_result_in_words(tmp_path, capsys):
    f = tmp_path / "coast.yaml"
    f.write_text(NO_STOP)
    out = tmp_path / "o"
    assert cli.main(["run", str(f), "--out", str(out), "--no-plots"]) == 0
    line = capsys.readouterr().out
    assert "coast: The car did not stop" in line and "km/h after" in line
    s = json.loads((out / "coast" / "summary.json").read_text(),
                   parse_constant=lambda c: pytest.fail(c))
    assert s["stopped"] is False and s["stopping_distance_m"] is None
    assert "did not stop" in s["stopping_distance_m_null_reason"]
    assert s["mfdd_mps2"] is None and "80 %" in s["mfdd_mps2_null_reason"]
    # coasting from 130 km/h for 0.9 s: ~32 m, and drag alone leaves it above 125 km/h
    assert 30.0 < s["distance_travelled_m"] < 33.0 and 125.0 < s["v_end_kmh"] < 130.0
    assert "did not stop" in (out / "coast" / "report.md").read_text()


def test_a_rerun_replaces_the_older_folder_whole_and_leaves_no_temporaries(tmp_path):
    f = tmp_path / "coast.yaml"
    f.write_text(NO_STOP)
    out = tmp_path / "o"
    (out / "coast").mkdir(parents=True)
    (out / "coast" / "stale_from_an_older_run.png").write_bytes(b"x")
    (out / ".coast.tmp-999-dead").mkdir()          # a killed run's leftover
    assert cli.main(["run", str(f), "--out", str(out), "--no-plots"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["coast"]
    assert sorted(p.name for p in (out / "coast").iterdir()) == ["report.md", "summary.json",
                                                                 "trace.csv"]


def test_two_processes_in_two_folders_write_the_same_bytes(tmp_path):
    f = tmp_path / "coast.yaml"
    f.write_text(NO_STOP)
    outs = []
    for k in (1, 2):
        cwd = tmp_path / f"cwd{k}"
        cwd.mkdir()
        subprocess.run([sys.executable, "-m", "scenarios", "run", str(f), "--out", "o"],
                       cwd=cwd, check=True, capture_output=True)
        outs.append(_files(cwd / "o"))
    assert set(outs[0]) == {"coast/" + n for n in ("report.md", "summary.json", "trace.csv",
                                                   "speeds.png", "pressures.png",
                                                   "electrical.png", "slip_loads.png")}
    assert outs[0] == outs[1]


def test_the_end_time_ceiling_covers_the_slowest_stop_and_friction_is_bounded(tmp_path):
    f = tmp_path / "ice.yaml"
    f.write_text("initial_speed_kmh: 300\nroad: {segments: [{x_from_m: 0, mu_left: 0.05, "
                 "mu_right: 0.05}]}\nsim: {t_end_s: 200}\n")
    sc = load_scenario(f)            # 300 km/h on 0.05: 170 s to stop, fits
    assert sc.t_end == 200.0
    f.write_text("road: {segments: [{x_from_m: 0, mu_left: 0.1, mu_right: 0.1}]}\n"
                 "tyre: {mu_scale: 0.1}\n")
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.key == "road.segments[0].mu_left" and "0.01" in exc.value.message


def test_a_shipped_name_still_runs_beside_the_folder_its_first_run_wrote(tmp_path,
                                                                        monkeypatch):
    # `dehb run emergency_130 --out .` writes ./emergency_130/; the second call read that
    # folder as the scenario ("is a folder, not a file")
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert cli.main(["run", "emergency_130", "--out", ".", "--no-plots"]) == 0
    assert (tmp_path / "emergency_130" / "summary.json").is_file()
    assert load_scenario("emergency_130").name == "emergency_130"
