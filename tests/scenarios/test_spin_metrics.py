"""Standstill, MFDD and stopping distance of a car that yaws or spins: the speed over ground
|(vx, vy)| and the distance along the path, not the body-frame vx and earth x.

The audit case: a split-mu stop from 100 km/h with ABS off yaws the car through ~160 deg;
read off vx it "stopped" after 45 m at 13 m/s^2 (vx crosses 0 as the car turns sideways)
while it slid on to rest 106 m on, 7.5 s after the demand.
"""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.metrics import (
    ground_speed,
    mfdd_r13,
    path_length,
    spin_check,
    stop_time,
    stopping_distance,
)

V0, A, T_ROT, DT = 30.0, 6.0, 1.0, 1e-3


def _turn_then_stop():
    """A hand-built trace: for T_ROT s the velocity turns from earth x to earth y at the
    constant speed V0 (a quarter circle, radius V0 T_ROT / (pi / 2)), the body keeping
    heading 0, so body vx = V cos(theta), vy = V sin(theta); then it decelerates at A along
    y to rest.  Returns t, x, y, vx, vy, yaw."""
    t = np.arange(0.0, T_ROT + V0 / A + 0.5, DT)
    r = V0 * T_ROT / (np.pi / 2)
    th = np.pi / 2 * np.minimum(t, T_ROT) / T_ROT
    tau = np.clip(t - T_ROT, 0.0, V0 / A)
    v = np.where(t <= T_ROT, V0, V0 - A * tau)
    x = r * np.sin(th)
    y = r * (1.0 - np.cos(th)) + V0 * tau - 0.5 * A * tau**2
    return t, x, y, v * np.cos(th), v * np.sin(th), np.zeros_like(t)


def test_turning_slide_gives_the_mfdd_and_distance_of_the_true_speed_history():
    t, x, y, vx, vy, yaw = _turn_then_stop()
    v, s = ground_speed(vx, vy), path_length(x, y)
    # by hand: the speed falls from 0.8 V0 to 0.1 V0 at the constant A, so MFDD = A; the
    # path is the quarter arc V0 T_ROT and the straight V0^2 / (2 A): 30 + 75 = 105 m.
    # Tolerances: 1e-4 relative on the MFDD (linear interpolation of the crossings, as
    # test_metrics), 1e-5 on the distance (the chords of the arc fall short of it by
    # (pi / 2 DT / T_ROT)^2 / 24 ~ 1e-7 relative)
    assert mfdd_r13(t, s, v, v0=V0) == pytest.approx(A, rel=1e-4)
    sd = stopping_distance(t, s, v, t_start=0.0, v_stop=1e-9)
    assert sd == pytest.approx(V0 * T_ROT + V0**2 / (2 * A), rel=1e-5)
    assert stop_time(t, v, 1e-9) == pytest.approx(T_ROT + V0 / A, abs=2 * DT)
    # the old reading: vx reaches 0 as the velocity turns sideways, at the arc's end, with
    # the car still at V0; its "stop" is 75 m short and an instant early
    assert stop_time(t, vx, 0.01) < T_ROT + DT
    assert stopping_distance(t, s, vx, 0.0) == pytest.approx(V0 * T_ROT, rel=1e-3)
    # sliding sideways is not a spin: heading unchanged, never backwards
    chk = spin_check(t, vx, vy, yaw, 0.0, T_ROT + V0 / A)
    assert not chk["spun"] and chk["max_yaw_change_deg"] == 0.0
    assert chk["max_sideslip_deg"] == pytest.approx(90.0, abs=1e-6)


def test_a_car_that_spins_through_180_deg_is_flagged():
    # earth velocity along x, decelerating at A; the body yaws from 0 to pi in 2 s
    t = np.arange(0.0, V0 / A + 0.5, DT)
    v = np.maximum(V0 - A * t, 0.0)
    yaw = np.pi * np.minimum(t, 2.0) / 2.0
    vx, vy = v * np.cos(yaw), -v * np.sin(yaw)
    x = V0 * np.minimum(t, V0 / A) - 0.5 * A * np.minimum(t, V0 / A) ** 2
    chk = spin_check(t, vx, vy, yaw, 0.0, stop_time(t, ground_speed(vx, vy), 1e-9))
    assert chk["spun"] and chk["max_yaw_change_deg"] == pytest.approx(180.0, abs=0.1)
    s = path_length(x, np.zeros_like(x))
    assert mfdd_r13(t, s, ground_speed(vx, vy), v0=V0) == pytest.approx(A, rel=1e-4)
    # only backwards travel (no large yaw) is a spin too
    chk = spin_check(t, -v, np.zeros_like(t), np.zeros_like(t), 0.0, 1.0)
    assert chk["spun"] and chk["max_yaw_change_deg"] == 0.0


def test_straight_stop_new_definition_equals_the_old_one_bit_for_bit():
    # a straight stop (vy exactly 0) with the body's rock after standstill (vx < 0 there)
    t = np.arange(0.0, 5.0, DT)
    tb = np.clip(t - 0.2, 0.0, 4.0)
    vx = 36.0 - 9.0 * tb - 0.1 * np.sin(7.0 * t) * (tb > 3.9)
    vx = np.where(tb >= 4.0, 0.2 * np.sin(9.0 * (t - 4.2)), vx)
    vy = np.zeros_like(t)
    x = np.cumsum(vx) * DT
    v = ground_speed(vx, vy)
    first = int(np.argmax(vx <= 0.0))
    assert np.array_equal(v[:first], vx[:first])        # |vx| = hypot(vx, 0) exactly
    s = path_length(x, vy)
    assert mfdd_r13(t, s, v) == mfdd_r13(t, s, vx)
    assert stop_time(t, v) == stop_time(t, vx)
    assert stopping_distance(t, s, v, 0.2) == stopping_distance(t, s, vx, 0.2)
    assert not spin_check(t, vx, vy, vy, 0.2, stop_time(t, v))["spun"]


def test_split_mu_stop_without_abs_is_a_spin_with_an_honest_mfdd(tmp_path):
    from scenarios import simulate
    from scenarios.schema import load_scenario

    f = tmp_path / "F.yaml"
    f.write_text("base: mu_split_100\nabs: {enabled: false}\n")
    res = simulate(load_scenario(f))
    s = res.summary(utilisation=False)
    tr = res.trace
    assert s["stopped"] and s["spun"]
    assert s["max_yaw_change_deg"] > 90.0 and s["max_heading_error_deg"] > 90.0
    # no deceleration beyond the best road's mu (1.0 under the left wheels) times g; the
    # vx reading gave 13 m/s^2
    assert s["mfdd_mps2"] < 1.0 * 9.81
    # stopping distance = path length from the demand to the standstill, within 1 %
    ts, t0, t = s["stop_time_s"], s["t_brake_start_s"], tr["t_s"]
    sp = path_length(tr["x_m"], tr["y_m"])
    assert s["stopping_distance_m"] == pytest.approx(
        np.interp(ts, t, sp) - np.interp(t0, t, sp), rel=0.01)
    # at the standstill the car is at rest over ground, and vx crossed 0 long before it
    assert np.hypot(np.interp(ts, t, tr["vx_mps"]), np.interp(ts, t, tr["vy_mps"])) < 0.02
    assert stop_time(t, tr["vx_mps"]) < ts - 1.0
    res.write(tmp_path / "out", plots=False, trace=False)
    assert "The car SPUN" in (tmp_path / "out" / "report.md").read_text()
