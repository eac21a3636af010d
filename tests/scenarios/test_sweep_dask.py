"""`dehb sweep` on real Dask clusters: a 20-run sweep through a `dask scheduler` and two
`dask worker` processes on localhost gives the same table, byte for byte, as a local
cluster; a sweep interrupted half-way (SIGINT, Ctrl-C) and resumed gives it too."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from scenarios.cli import main
from scenarios.schema import SCENARIO_DIR
from scenarios.sweep import METRIC_NAMES, load_spec, simulate_many, summary_of

BASE = SCENARIO_DIR / "emergency_130.yaml"
TIMEOUT = 300          # s, a bound on any one process of these tests (a cold numba
                       # cache compiles the loop in each worker)
UNTUNED = ("d_mc_mm: 19.3\nl_s_mm: 1.7\ntau_g: 0.334\nD_rot_mm: 17.6\nL_rot_mm: 29.9\n"
           "n_coils: 71\n")   # a valid design with no PID gains: its runs are rejected by the run


def _spec_text(keep_traces: bool) -> str:
    return (f"base: {BASE}\nsample: lhs\nn: 20\nseed: 3\naxes:\n"
            "  initial_speed_kmh: {range: [60, 130]}\n"
            "  tyre.mu_scale: {range: [0.4, 1.0]}\n"
            "  actuator.design: [optimised, solution-a, untuned.yaml]\n"
            f"keep_traces: {'true' if keep_traces else 'false'}\n")


def _dehb(*args) -> list[str]:
    return [sys.executable, "-m", "scenarios", *map(str, args)]


def _live(session: int) -> list[int]:
    """Processes of a session that are still running (zombies do not count)."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[3]) == session and fields[0] != "Z":
                pids.append(int(d.name))
    return pids


def _stop(proc: subprocess.Popen) -> None:
    """End a process started in its own session and everything it started."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            pass
    if proc.poll() is None:
        proc.kill()
        proc.wait(10)
    t0 = time.monotonic()
    while _live(proc.pid) and time.monotonic() - t0 < 10:
        for pid in _live(proc.pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.1)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "untuned.yaml").write_text(UNTUNED)
    (d / "sweep.yaml").write_text(_spec_text(False))
    (d / "sweep_traces.yaml").write_text(_spec_text(True))
    return d


@pytest.fixture(scope="module")
def local_run(sweep_dir):
    """The reference: the sweep run in one go on a LocalCluster of two workers."""
    out = sweep_dir / "local"
    r = subprocess.run(_dehb("sweep", sweep_dir / "sweep.yaml", "--out", out, "--workers", 2,
                             "--no-progress"), capture_output=True, text=True, timeout=TIMEOUT)
    assert r.returncode == 0, r.stderr
    return out


def test_local_sweep_table_report_and_statuses(local_run):
    t = pq.read_table(local_run / "results.parquet")
    assert t.num_rows == 20 and t.column("run").to_pylist() == list(range(20))
    assert t.column_names[:4] == ["run", "initial_speed_kmh", "tyre.mu_scale",
                                  "actuator.design"]
    rows = t.to_pylist()
    bad = [r for r in rows if r["actuator.design"] == "untuned.yaml"]
    good = [r for r in rows if r["actuator.design"] != "untuned.yaml"]
    assert bad and good
    assert all(r["status"].startswith("actuator.design: no PID gains for design 'untuned'")
               and r["mfdd_mps2"] is None for r in bad)
    assert all(r["status"] == "ok" and r["stopped"] for r in good)
    for r in good:   # every stop decelerates within what the road allows (g = 9.81 m/s^2)
        assert 0.5 * r["tyre.mu_scale"] * 9.81 < r["mfdd_mps2"] < 1.05 * r["tyre.mu_scale"] * 9.81
    csv = (local_run / "results.csv").read_text().splitlines()
    assert len(csv) == 21 and csv[0].startswith("run,initial_speed_kmh,tyre.mu_scale,")
    md = (local_run / "report.md").read_text()
    assert "20 runs" in md and "no PID gains" in md
    for png in ("axis_tyre_mu_scale.png", "heat_initial_speed_kmh__tyre_mu_scale.png"):
        assert f"]({png})" in md and (local_run / png).stat().st_size > 1000
    assert not (local_run / "traces").exists()        # keep_traces: false


def _start(cmd, log: Path) -> subprocess.Popen:
    return subprocess.Popen(cmd, stdout=log.open("w"), stderr=subprocess.STDOUT,
                            start_new_session=True, cwd=log.parent)


def test_sweep_on_a_dask_scheduler_and_two_workers_gives_the_local_table(sweep_dir, local_run):
    d = sweep_dir / "cluster"
    d.mkdir()
    sched_file = d / "scheduler.json"
    procs = [_start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                     "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file",
                     sched_file], d / "scheduler.log")]
    try:
        t0 = time.monotonic()
        while not sched_file.is_file() and time.monotonic() - t0 < 60:
            assert procs[0].poll() is None, (d / "scheduler.log").read_text()
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for i in range(2):
            procs.append(_start([sys.executable, "-m", "distributed.cli.dask_worker",
                                 "--scheduler-file", sched_file, "--nthreads", "1",
                                 "--nworkers", "1", "--host", "127.0.0.1", "--no-dashboard",
                                 "--local-directory", d / f"w{i}"], d / f"worker{i}.log"))
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
            assert len(client.scheduler_info()["workers"]) == 2
            out = sweep_dir / "remote"
            r = subprocess.run(_dehb("sweep", sweep_dir / "sweep.yaml", "--out", out,
                                     "--scheduler", address, "--no-progress"),
                               capture_output=True, text=True, timeout=TIMEOUT)
            assert r.returncode == 0, r.stderr
            for f in ("results.parquet", "results.csv"):
                assert (out / f).read_bytes() == (local_run / f).read_bytes(), f
            # the Python API on the same cluster: one row per scenario, in their order
            plan = load_spec(sweep_dir / "sweep.yaml")
            picked = [plan.runs[i] for i in (5, 2, 0)]        # 2: the untuned design
            rows = simulate_many([p.scenario for p in picked], client=client)
            full = simulate_many([p.scenario for p in picked], client=client,
                                 extract=summary_of)
        table = pq.read_table(local_run / "results.parquet").to_pylist()
        for p, row, f in zip(picked, rows, full, strict=True):
            assert row == {k: table[p.run_id][k] for k in (*METRIC_NAMES, "status")}
            assert f["status"] == row["status"]
            if row["status"] == "ok":
                assert f["summary"]["mfdd_mps2"] == row["mfdd_mps2"]
                assert set(f["summary"]["corners"]) == {"FL", "FR", "RL", "RR"}
            else:
                assert set(f) == {"status"}
    finally:
        for p in procs:
            _stop(p)
    assert not [_live(p.pid) for p in procs if _live(p.pid)]


def _default_sigint():
    # A shell runs a background job (CI under nohup, `make test &`) with SIGINT ignored,
    # and Python installs no KeyboardInterrupt handler for an ignored SIGINT: restore the
    # default in the child so the signal means what Ctrl-C means at a terminal.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_interrupted_and_resumed_sweep_gives_the_uninterrupted_table(sweep_dir, local_run,
                                                                     capsys):
    out = sweep_dir / "interrupted"
    # the same runs with a trace per run: slower, so SIGINT lands half-way
    proc = subprocess.Popen(_dehb("sweep", sweep_dir / "sweep_traces.yaml", "--out", out,
                                  "--workers", 2, "--no-progress"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_sigint)
    try:
        t0 = time.monotonic()
        while not list((out / "parts").glob("part-*.parquet")):
            assert proc.poll() is None and time.monotonic() - t0 < TIMEOUT
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        _stop(proc)
    assert proc.returncode == 130, err
    assert not _live(proc.pid)                       # the local workers went with it
    kept = sum(pq.read_metadata(f).num_rows for f in (out / "parts").glob("part-*.parquet"))
    assert 0 < kept < 20
    assert f"interrupted: {kept} of 20 runs kept" in err and "--resume" in err
    assert not (out / "results.parquet").exists()

    # without --resume the folder is not overwritten
    assert main(["sweep", str(sweep_dir / "sweep_traces.yaml"), "--out", str(out)]) == 2
    assert "holds a sweep already: --resume finishes it" in capsys.readouterr().err
    r = subprocess.run(_dehb("sweep", sweep_dir / "sweep_traces.yaml", "--out", out,
                             "--workers", 2, "--resume", "--no-progress"),
                       capture_output=True, text=True, timeout=TIMEOUT)
    assert r.returncode == 0, r.stderr
    assert f"({20 - kept} run now" in r.stdout
    for f in ("results.parquet", "results.csv"):
        assert (out / f).read_bytes() == (local_run / f).read_bytes(), f
    ok = [r["run"] for r in pq.read_table(out / "results.parquet").to_pylist()
          if r["status"] == "ok"]
    assert sorted(int(p.stem[4:]) for p in (out / "traces").glob("run-*.csv")) == ok

    # a resume against another sweep's folder is refused
    other = sweep_dir / "other.yaml"
    other.write_text(_spec_text(False).replace("seed: 3", "seed: 4"))
    assert main(["sweep", str(other), "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "started from another spec" in err and len(err.strip().splitlines()) == 1


def test_resume_checks_the_files_the_runs_read_and_names_a_damaged_part(tmp_path, capsys):
    # An audit's three cases:
    # - a vehicle file edited between an interrupted sweep and its resume mixed rows of two
    #   cars without a word (the fingerprint held the file's path, not its content);
    # - a damaged part file ended the resume in a pyarrow traceback;
    # - a scheduler that could not be reached left sweep.json and parts/ behind, so the
    #   corrected command was refused as a second sweep.
    from vehicle.parameters import vehicle_path

    car = tmp_path / "car.yaml"
    text = vehicle_path("bev_midsize").read_text()
    assert "mass_kg: 2200.0" in text
    car.write_text(text)
    (tmp_path / "base.yaml").write_text(f"name: fp\nbase: {BASE}\nvehicle: car.yaml\n"
                                        "initial_speed_kmh: 30\nsim: {t_end_s: 2.0}\n")
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: base.yaml\naxes:\n  initial_speed_kmh: [20, 25, 30]\n")
    out = tmp_path / "o"

    missed = tmp_path / "unreachable"
    assert main(["sweep", str(spec), "--out", str(missed), "--scheduler",
                 "tcp://127.0.0.1:1", "--no-progress"]) == 2
    assert "--scheduler" in capsys.readouterr().err
    assert not missed.exists() or not any(missed.iterdir())

    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 0
    capsys.readouterr()
    junk = out / "parts" / "part-999999.parquet"
    junk.write_bytes(b"junk!")
    assert main(["sweep", str(spec), "--out", str(out), "--resume", "--workers", "1",
                 "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(junk) in err and "delete it" in err
    junk.unlink()

    # a folder that holds no sweep, but other files (a run folder): not resumed into
    other = tmp_path / "a_run"
    other.mkdir()
    (other / "summary.json").write_text("{}")
    assert main(["sweep", str(spec), "--out", str(other), "--resume", "--workers", "1",
                 "--no-progress"]) == 2
    assert "holds no sweep to resume" in capsys.readouterr().err
    assert sorted(p.name for p in other.iterdir()) == ["summary.json"]

    car.write_text(text.replace("mass_kg: 2200.0", "mass_kg: 3500.0"))
    assert main(["sweep", str(spec), "--out", str(out), "--resume", "--workers", "1",
                 "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "started from another spec" in err
