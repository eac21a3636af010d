"""Closed-loop co-design (scenarios/codesign.py, `dehb optimise --objective closed-loop`):
the per-candidate gain fit reproduces the shipped gains, and a tiny budget (the reference
and one sampled design, two stops each, on a one-worker LocalCluster) ranks candidates by
their stops."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from actuator.params import get_design, load_corner_params
from actuator.sizing import constraint_margins, size
from controllers.tuning import tune_at_crossovers
from dehb_io import InputError, read_yaml
from scenarios import scenario_from_dict, simulate
from scenarios.cli import main
from scenarios.codesign import (
    STOPS,
    _status,
    reference_crossovers,
    run_codesign,
    sample_designs,
    stop_row,
)
from scenarios.schema import SCENARIO_DIR

PID = read_yaml(SCENARIO_DIR.parent / "controllers" / "params" / "pid.yaml")


@pytest.mark.parametrize("name", ["optimised", "solution-a"])
def test_gain_fit_at_the_tuned_crossovers_gives_the_shipped_gains(name):
    # at the crossovers the full search chose, the fit is the full rule's own gain formula
    t = PID["designs"][name]["tuning"]
    g = tune_at_crossovers(get_design(name), load_corner_params(),
                           [(t["wc_position_rad_s"], t["td_position"], t["wc_pressure_rad_s"])])
    assert g is not None
    for loop in ("position", "pressure"):
        for k, v in PID["designs"][name][loop].items():
            assert g[loop][k] == pytest.approx(v, rel=1e-9), (loop, k)


def test_a_crossover_near_nyquist_cannot_be_tuned():
    # the zero-order hold and the 1 kHz cycle delay the loop by ~1.5 samples: at 90 % of
    # the Nyquist frequency that alone is ~240 deg of lag, no 50 deg phase margin is left
    wc = 0.9 * np.pi / 1e-3
    assert tune_at_crossovers(get_design("optimised"), load_corner_params(),
                              [(wc, 0.5, wc / 3.0)]) is None


def test_sampled_designs_are_feasible_and_reproducible():
    p = load_corner_params()
    X = sample_designs(5, 7, p)
    assert X.shape == (5, 6) and np.array_equal(X, sample_designs(5, 7, p))
    m = constraint_margins(size({k: X[:, i] for i, k in enumerate(
        ("d_mc", "l_s", "tau_g", "D_rot", "L_rot", "n_coils"))}, p), p)
    assert all(np.all(v >= 0) for v in m.values())
    assert np.array_equal(X[:, 5], np.round(X[:, 5]))


def test_tiny_closed_loop_budget(tmp_path, monkeypatch):
    # a relative out folder, as `dehb optimise --out DIR` is mostly given: the candidates'
    # scenarios must still find their design files (they resolved against the folder of
    # codesign.yaml once)
    monkeypatch.chdir(tmp_path.parent)
    rep = run_codesign(load_corner_params(), 1, 0, tmp_path.name, workers=1)
    tuned = rep["n_designs"] - rep["n_untunable"]
    assert rep["n_designs"] == 2 and rep["n_evaluations"] == 2 * tuned
    ref = rep["reference"]
    assert ref["cost"] == 1.0          # the cost is normalised by the reference's stops
    assert rep["best"]["cost"] <= 1.0  # the reference is a candidate
    e130, snow = ref["stops"]["emergency_130"], ref["stops"]["low_mu_80"]
    # paper Sec. 4.2: 82.21 m and MFDD 8.986 m/s^2 from 130 km/h (3 %)
    assert e130["stopping_distance_m"] == pytest.approx(82.21, rel=0.03)
    assert e130["mfdd_mps2"] == pytest.approx(8.986, rel=0.03)
    # 80 km/h at mu 0.35 cannot stop shorter than v^2 / (2 mu g), nor at half that grip
    v = 80 / 3.6
    assert v**2 / (2 * 0.35 * 9.81) < snow["stopping_distance_m"] < v**2 / (0.35 * 9.81)
    rows = list(csv.DictReader((tmp_path / "codesign.csv").open()))
    assert [r["candidate"] for r in rows] == ["c000000", "c000001"]
    assert rows[0]["status"] == "ok" and float(rows[0]["cost"]) == 1.0
    assert json.loads((tmp_path / "codesign.json").read_text())["stops"] == list(STOPS)
    best = get_design(str(tmp_path / "best_design.yaml"))
    assert best.d_mc == pytest.approx(rep["best"]["design_variables"]["d_mc_mm"] * 1e-3)
    assert (tmp_path / "candidates" / "c000000.gains.yaml").is_file()


def test_reference_crossovers_start_at_the_shipped_ones():
    t = PID["designs"]["optimised"]["tuning"]
    assert reference_crossovers()[0] == (t["wc_position_rad_s"], t["td_position"],
                                         t["wc_pressure_rad_s"])


def test_bad_budget_and_bad_gains_reference(capsys):
    assert main(["optimise", "--objective", "closed-loop", "--designs", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--designs" in err[0]
    with pytest.raises(InputError, match="actuator.gains"):
        scenario_from_dict({"actuator": {"gains": "tuned"}}, source="x.yaml")


def _row(stopped=True, alarms=(), status="ok", v_end=0.0):
    return {"status": status, "stopped": stopped, "false_alarms": list(alarms),
            "v_end_kmh": v_end}


def test_candidate_status_separates_run_errors_false_alarms_and_stops_not_made():
    ok = _row()
    assert _status({"emergency_130": ok, "low_mu_80": ok}) == ("ok", None)
    err = _row(status="abs.params: unknown key")
    assert _status({"emergency_130": err, "low_mu_80": ok})[1] == "error"
    alarm = _row(stopped=False, alarms=["FL actuator_stuck at 0.278 s"], v_end=119.1)
    st, cause = _status({"emergency_130": ok, "low_mu_80": alarm})
    assert cause == "supervisor_false_alarm" and "FL actuator_stuck" in st
    # a false alarm fails the candidate even when the other corners still stop the car
    assert _status({"emergency_130": _row(alarms=["RL actuator_stuck at 5.4 s"]),
                    "low_mu_80": ok})[1] == "supervisor_false_alarm"
    weak = _row(stopped=False, v_end=30.0)
    assert _status({"emergency_130": ok, "low_mu_80": weak})[1] == "did_not_stop"


def test_a_supervisor_alarm_on_a_healthy_corner_is_reported_as_a_false_alarm(monkeypatch):
    # a supervisor whose current residual allows no model error at all trips on a healthy
    # corner (the ECU's 1 ms armature model against the kernel's 0.1 ms steps); the stall
    # test can no longer be made to: it allows what the MC's own inertia carries
    from controllers import supervisor as sv

    settings = sv.load_supervisor_params()
    touchy = {**settings, "current_residual_A": 0.0, "current_residual_rel": 0.0,
              "current_persist_ms": 1.0}
    monkeypatch.setattr(sv, "load_supervisor_params", lambda *a, **k: touchy)
    base = read_yaml(SCENARIO_DIR / "emergency_130.yaml")
    base["initial_speed_kmh"], base["sim"]["t_end_s"] = 40.0, 2.0
    res = simulate(scenario_from_dict(base))
    alarms = [f for f in res.summary()["faults"] if f.get("false_alarm")]
    assert alarms and all(f["kind"] == "none"
                          and f["detected_kind"] in ("motor_open", "motor_short")
                          for f in alarms)
    assert all("released" in f["reconfiguration"] for f in alarms)
    row = stop_row(res)
    assert len(row["false_alarms"]) == len(alarms)
    assert row["false_alarms"][0].startswith(
        f"{alarms[0]['corner']} {alarms[0]['detected_kind']} at ")


def test_an_unreachable_scheduler_leaves_no_candidates_behind(tmp_path):
    # the candidates were written before the cluster was dialled: the corrected command
    # then found a half-made out folder
    from dehb_io import InputError

    out = tmp_path / "cl"
    with pytest.raises(InputError, match="cannot reach"):
        run_codesign(load_corner_params(), 1, 0, out, scheduler="tcp://127.0.0.1:1")
    assert not out.exists()
