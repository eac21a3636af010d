"""ABS ECU (controllers/abs.py) on a quarter car, and its parameter loader.

The plant lives here, not in ``vehicle/``: one wheel carrying a quarter of a 2.2 t car
(550 kg), wheel inertia 1 kg m^2 and radius 0.34 m (docs/references.md: 0.5-1.2 kg m^2, r0
0.347 m), brake torque 30 N m/bar (corner.yaml gives 32.9 N m/bar front), a first-order
pressure actuator of 25 ms, and a Magic-Formula-like mu-slip curve with peak 1.0 at 10 %
slip and 0.80 when sliding.  A 130 km/h stop with a 150 bar panic demand (the paper's
Sec. 4.2 manoeuvre; 150 bar is the panic-stop level of docs/references.md) locks this wheel
near 58 bar, so without ABS it slides.

Run ``python -m tests.controllers.test_abs`` for the figures quoted in the ABS report.
The plant is compiled without numba's cache on purpose: a cached caller keeps the
``abs_step`` it was compiled with, so after an edit of ``controllers/abs.py`` the tests
would check the old ECU (numba does not invalidate callers when a callee changes).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from controllers.abs import (
    ABS_FILE,
    AP_CYCLE_TIME,
    AP_FIRST_OUTRIGHT,
    AP_REAPPLY_PERIOD,
    AP_REAPPLY_STEP,
    AP_SLIP_THRESHOLD,
    AP_V_OFF,
    E_ACTIVE_TIME,
    E_MU_HOLD,
    E_V_REF,
    N_ABS_PARAMS,
    PH_OFF,
    S_CYCLES,
    S_PHASE,
    abs_init,
    abs_step,
    load_abs_params,
)
from dehb_io import InputError

# the quarter car of these tests has its own tuning (see the file's header)
QC_FILE = Path(__file__).resolve().parent / "abs_quarter_car.yaml"

G = 9.80665
M_Q = 550.0          # kg, quarter of a 2.2 t BEV
J_W = 1.0            # kg m^2
R_W = 0.34           # m, true rolling radius (= the ECU's nominal one)
K_B = 30.0e-5        # N m per Pa (30 N m/bar)
TAU_P = 0.025        # s, corner pressure loop
# Magic-Formula-like pure-slip curve: mu = D sin(C atan(B s - E (B s - atan(B s))))
# B, C, E fitted by a grid search to peak 1.00 at s = 0.10 and mu(1) = 0.80.
MF_B, MF_C, MF_D, MF_E = 16.0, 1.45, 1.0, -0.5
V0 = 130.0 / 3.6
P_PANIC = 150e5
DT_SIM = 5e-5


@njit(cache=False)  # a cached caller would keep a stale abs_step after edits
def _mu(s):
    x = MF_B * s
    return MF_D * math.sin(MF_C * math.atan(x - MF_E * (x - math.atan(x))))


@njit(cache=False)  # a cached caller would keep a stale abs_step after edits
def _quarter_car_stop(ap, enabled, p_demand, demand_rate, use_accel, v0, v_end,
                      mu_scale=1.0, mu_scale_after=1.0, t_mu_change=1e9):
    """Brake a quarter car from ``v0`` to ``v_end`` with the ECU in the loop.

    The driver ramps the demand to ``p_demand`` at ``demand_rate`` [Pa/s].  The road's
    friction is ``mu_scale`` times the curve, ``mu_scale_after`` from ``t_mu_change`` on
    (a step onto a wet or icy patch).  Returns one row
    per ECU cycle: t, v, x, v_wheel, slip, p_ref, p, p_driver, v_ref, phase, cycles,
    and the ECU state at the end.
    """
    dt_ecu = ap[0]
    n_sub = int(round(dt_ecu / DT_SIM))
    h = dt_ecu / n_sub
    n_max = int(30.0 / dt_ecu)
    log = np.zeros((n_max, 11))
    state = abs_init(ap, 1)
    omega = np.array([v0 / R_W])
    p_drv = np.zeros(1)
    p_ref = np.zeros(1)
    p_meas = np.zeros(1)
    v, x, p, t, ax = v0, 0.0, 0.0, 0.0, 0.0
    k = 0
    while v > v_end and k < n_max:
        p_drv[0] = min(p_demand, demand_rate * t)
        p_meas[0] = p
        abs_step(state, omega, p_drv, ax if use_accel else np.nan, p_meas, ap, dt_ecu, p_ref,
                 enabled)
        for _ in range(n_sub):
            s = (v - omega[0] * R_W) / max(v, 1.0)
            scale = mu_scale if t < t_mu_change else mu_scale_after
            fx = scale * _mu(s) * M_Q * G
            ax = -fx / M_Q
            v += h * ax
            x += h * v
            omega[0] = max(omega[0] + h * (fx * R_W - K_B * p) / J_W, 0.0)
            p += h * (p_ref[0] - p) / TAU_P
            t += h
        log[k, 0] = t
        log[k, 1] = v
        log[k, 2] = x
        log[k, 3] = omega[0] * R_W
        log[k, 4] = (v - omega[0] * R_W) / max(v, 1e-3)
        log[k, 5] = p_ref[0]
        log[k, 6] = p
        log[k, 7] = p_drv[0]
        log[k, 8] = state[1, E_V_REF]
        log[k, 9] = state[0, S_PHASE]
        log[k, 10] = state[0, S_CYCLES]
        k += 1
    return log[:k], state


def _stop(enabled=True, use_accel=True, p_demand=P_PANIC, v_end=0.05):
    ap = load_abs_params(QC_FILE)
    log, state = _quarter_car_stop(ap, enabled, p_demand, 1500e5, use_accel, V0, v_end)
    return ap, log, state


def _mfdd(log):
    """ECE R13 mean fully developed deceleration between 0.8 v0 and 0.1 v0 [m/s^2]."""
    v, x = log[:, 1], log[:, 2]
    xb = np.interp(-0.8 * V0, -v, x)
    xe = np.interp(-0.1 * V0, -v, x)
    return ((0.8 * V0) ** 2 - (0.1 * V0) ** 2) / (2.0 * (xe - xb))


def _longest_run(mask, dt):
    """Longest stretch of consecutive True samples, in seconds."""
    best = run = 0
    for m in mask:
        run = run + 1 if m else 0
        best = max(best, run)
    return best * dt


def summary():
    """The figures of the report: stopping distance, MFDD, cycles, slip, with and without."""
    out = {}
    for name, en, acc in (("no ABS", False, True), ("ABS", True, True),
                          ("ABS, no accelerometer", True, False)):
        ap, log, state = _stop(en, acc)
        dt = ap[0]
        above = log[:, 8] >= ap[AP_V_OFF]
        slip = log[above, 4]
        act = state[1, E_ACTIVE_TIME]
        out[name] = {
            "stopping distance [m]": log[-1, 2],
            "stop time [s]": log[-1, 0],
            "MFDD [m/s^2]": _mfdd(log),
            "abs cycles": state[0, S_CYCLES],
            "abs active [s]": act,
            "cycles per s": state[0, S_CYCLES] / act if act > 0 else 0.0,
            "slip mean above v_off": slip.mean(),
            "slip p95 above v_off": np.percentile(slip, 95),
            "slip max above v_off": slip.max(),
            "longest slip>0.5 above v_off [ms]": 1e3 * _longest_run(slip > 0.5, dt),
            "max |v_ref - v|/v above 5 m/s": np.max(np.abs(log[log[:, 1] > 5, 8]
                                                           - log[log[:, 1] > 5, 1])
                                                    / log[log[:, 1] > 5, 1]),
        }
    return out


# ---- claims on the quarter car -----------------------------------------------------------

@pytest.fixture(scope="module")
def stop_abs():
    return _stop(True, True)


@pytest.fixture(scope="module")
def stop_no_abs():
    return _stop(False, True)


def test_without_abs_the_wheel_locks(stop_no_abs):
    _, log, state = stop_no_abs
    locked = log[:, 3] == 0.0
    assert locked.any()
    # once locked, it stays locked to the end: above 0.5 s every sample is locked
    assert np.all(locked[log[:, 0] > 0.5])
    assert state[0, S_CYCLES] == 0


def test_with_abs_slip_stays_below_half_except_short_transients(stop_abs):
    ap, log, _ = stop_abs
    above = log[:, 8] >= ap[AP_V_OFF]
    assert _longest_run(log[above, 4] > 0.5, ap[0]) < 0.050
    assert log[above, 3].min() > 0.0   # the wheel never stops above the switch-off speed


def test_abs_deceleration_well_above_locked_wheel(stop_abs, stop_no_abs):
    mfdd_abs, mfdd_lock = _mfdd(stop_abs[1]), _mfdd(stop_no_abs[1])
    assert mfdd_lock < 0.82 * G                  # sliding mu 0.80
    assert mfdd_abs > 1.10 * mfdd_lock
    assert stop_abs[1][-1, 2] < 0.92 * stop_no_abs[1][-1, 2]


def test_abs_cycles_at_a_plausible_rate(stop_abs):
    _, _, state = stop_abs
    rate = state[0, S_CYCLES] / state[1, E_ACTIVE_TIME]
    assert 4.0 <= rate <= 12.0   # manufacturers quote 5-12 cycles per second (docs/references.md)


def test_stepped_reapply_is_5_to_10_times_slower_than_first_application(stop_abs):
    ap, log, _ = stop_abs
    i = np.argmax(log[:, 10] >= 1)            # first entry into reduction
    first_rate = log[i, 6] / log[i, 0]         # pressure reached / time to reach it
    reapply_rate = ap[AP_REAPPLY_STEP] / ap[AP_REAPPLY_PERIOD]
    assert 5.0 <= first_rate / reapply_rate <= 10.0   # docs/references.md, "ABS logic"


@pytest.mark.parametrize("enabled", [True, False])
def test_p_ref_never_exceeds_driver_demand(enabled, stop_abs, stop_no_abs):
    log = (stop_abs if enabled else stop_no_abs)[1]
    assert np.all(log[:, 5] <= log[:, 7])
    assert np.all(log[:, 5] >= 0.0)


def test_below_switch_off_speed_p_ref_equals_driver_demand(stop_abs):
    ap, log, _ = stop_abs
    below = log[:, 8] < ap[AP_V_OFF]
    assert below.sum() > 10
    assert np.all(log[below, 5] == log[below, 7])
    assert np.all(log[below, 9] == PH_OFF)


# With the accelerometer "a few %"; without it the reference is the fastest wheel, below
# the car by the wheel's working slip under ABS (module docstring, "Known limits").
@pytest.mark.parametrize("use_accel, tol", [(True, 0.04), (False, 0.10)])
def test_reference_speed_tracks_true_speed_during_abs(use_accel, tol):
    ap, log, _ = _stop(True, use_accel)
    active = (log[:, 9] != PH_OFF) & (log[:, 1] > 2 * ap[AP_V_OFF])
    assert active.sum() > 100
    err = np.abs(log[active, 8] - log[active, 1]) / log[active, 1]
    assert err.max() < tol


def test_free_rolling_wheel_at_constant_speed_gets_no_intervention():
    ap = load_abs_params(QC_FILE)
    state = abs_init(ap, 4)
    omega = np.full(4, 30.0 / R_W)
    p_drv = np.array([0.0, 20e5, 80e5, 150e5])
    p_ref = np.zeros(4)
    for _ in range(400):
        abs_step(state, omega, p_drv, 0.0, p_drv, ap, ap[0], p_ref, True)
        assert np.array_equal(p_ref, p_drv)
    assert np.all(state[:4, S_PHASE] == PH_OFF)
    assert state[:4, S_CYCLES].sum() == 0


def test_moderate_braking_below_lock_pressure_gets_no_intervention():
    ap = load_abs_params(QC_FILE)
    log, state = _quarter_car_stop(ap, True, 30e5, 300e5, True, V0, 0.05)
    assert np.all(log[:, 5] == log[:, 7])
    assert state[0, S_CYCLES] == 0


@pytest.mark.parametrize("mu_scale", [0.5, 0.3])
def test_abs_prevents_lock_on_low_friction(mu_scale):
    ap = load_abs_params(QC_FILE)
    log, state = _quarter_car_stop(ap, True, P_PANIC, 1500e5, True, V0, 0.05, mu_scale)
    above = log[:, 8] >= ap[AP_V_OFF]
    assert _longest_run(log[above, 4] > 0.5, ap[0]) < 0.050
    assert 4.0 <= state[0, S_CYCLES] / state[1, E_ACTIVE_TIME] <= 12.0


def test_wheel_recovers_after_a_step_from_dry_to_icy_road():
    # mu 1.0 -> 0.3 at 1 s, mid-cycle at 60 bar, three times the new lock pressure: the
    # wheel dives before the dump (1000 bar/s behind a 25 ms actuator) catches it
    ap = load_abs_params(QC_FILE)
    log, _ = _quarter_car_stop(ap, True, P_PANIC, 1500e5, True, V0, 0.05, 1.0, 0.3, 1.0)
    above = log[:, 8] >= ap[AP_V_OFF]
    assert log[above, 3].min() > 0.0
    assert _longest_run(log[above, 4] > 0.5, ap[0]) < 0.200
    late = above & (log[:, 0] > 1.5)
    assert log[late, 4].max() < 0.5


def _first_application(ap, car_g, wheel_g, n_roll, n_brake):
    """One wheel at 20 m/s in its first application (100 bar asked): the car decelerates
    at ``car_g`` (the accelerometer), the wheel with it for ``n_roll`` ECU cycles, then at
    ``wheel_g``.  The ECU is taken as having been in control for 1 s already, so that it
    reads the friction.  Returns the held friction and the phase after each call."""
    dt = ap[AP_CYCLE_TIME]
    state = abs_init(ap, 1)
    p_drv, p_ref, p_meas = np.array([100e5]), np.zeros(1), np.zeros(1)
    v_car = v_w = 20.0
    held, phase = [], []
    for k in range(n_roll + n_brake):
        abs_step(state, np.array([v_w / R_W]), p_drv, -car_g * G, p_meas, ap, dt, p_ref, True)
        state[1, E_ACTIVE_TIME] = 1.0
        held.append(state[1, E_MU_HOLD])
        phase.append(state[0, S_PHASE])
        v_car -= car_g * G * dt
        v_w -= (car_g if k < n_roll else wheel_g) * G * dt
        p_meas[0] = p_ref[0]
    return np.array(held), np.array(phase)


def test_minus_a_scales_with_the_friction_the_car_has_shown(tmp_path):
    # abs.yaml: -a = 1.6 g x min(max(mu_held, 0.1) / 0.8, 1), mu_held the filtered
    # deceleration in g held at its peak (1 until read) and falling at most 1 g/s. On a
    # 0.3 g road that is 0.6 g: a wheel decelerating at 0.7 g there is past its peak, and
    # the first application stops; with a fixed -a (floor = full) it runs on
    ap = load_abs_params(wheel_radius_m=R_W)
    dt = ap[AP_CYCLE_TIME]
    held, phase = _first_application(ap, 0.3, 0.7, 200, 10)
    # the hold falls from 1 by 1 g/s x dt a cycle ...
    k = np.arange(100)
    assert np.allclose(held[k], 1.0 - 1.0 * dt * k, rtol=0, atol=1e-12)
    # ... until it meets the car's filtered deceleration, 0.3 g
    assert held[199] == pytest.approx(0.3, abs=2e-3)
    assert np.all(phase[:200] == PH_OFF)          # rolling with the car: no -a
    assert np.any(phase[200:] > PH_OFF)           # 0.7 g beyond 0.6 g: -a within 50 ms
    fixed = _edited(tmp_path, "threshold_friction_floor_g", "0.8")
    _, phase = _first_application(load_abs_params(fixed, wheel_radius_m=R_W), 0.3, 0.7,
                                  200, 10)
    assert np.all(phase == PH_OFF)                # 1.6 g: not yet


def test_stop_is_deterministic():
    a = _stop(True, True)[1]
    b = _stop(True, True)[1]
    assert np.array_equal(a, b)


# ---- parameter file ----------------------------------------------------------------------

def test_shipped_parameter_file_loads_in_si():
    ap = load_abs_params(wheel_radius_m=0.336)
    assert ap.shape == (N_ABS_PARAMS,) and ap.dtype == np.float64
    assert np.all(np.isfinite(ap))
    assert 0.1 <= ap[AP_SLIP_THRESHOLD] <= 0.15


def test_the_ecu_wheel_radius_has_one_source(tmp_path):
    # the shipped file has none: a car must give it; a file with one and a car -> error
    with pytest.raises(InputError, match="wheel_radius_m"):
        load_abs_params()
    p = _edited(tmp_path, "wheel_radius_m", "0.33")
    assert load_abs_params(p)[1] == 0.33
    with pytest.raises(InputError, match="from the vehicle"):
        load_abs_params(p, wheel_radius_m=0.336)


def _edited(tmp_path, key, value):
    lines = ABS_FILE.read_text().splitlines()
    out = [f"{key}: {value}" if ln.startswith(f"{key}:") else ln for ln in lines]
    if not any(ln.startswith(f"{key}:") for ln in lines):
        out.append(f"{key}: {value}")
    p = tmp_path / "abs.yaml"
    p.write_text("\n".join(out) + "\n")
    return p


@pytest.mark.parametrize("key, value", [
    ("decel_thresold_g", "1.4"),          # unknown key (typo)
    ("slip_threshold", "high"),           # not a number
    ("reduce_rate_bar_per_s", ".nan"),    # NaN
    ("cycle_time_ms", "500"),             # out of range
    ("accel_high_threshold_g", "0.9"),    # +A not above +a
    ("threshold_friction_floor_g", "0.9"),  # floor above full (0.8)
])
def test_bad_parameter_raises_input_error_naming_file_and_key(tmp_path, key, value):
    p = _edited(tmp_path, key, value)
    with pytest.raises(InputError) as exc:
        load_abs_params(p, wheel_radius_m=0.336)
    assert exc.value.key == key
    assert str(p) in str(exc.value)


def test_missing_parameter_raises_input_error(tmp_path):
    p = tmp_path / "abs.yaml"
    p.write_text("\n".join(ln for ln in ABS_FILE.read_text().splitlines()
                           if not ln.startswith("hold_time_ms:")) + "\n")
    with pytest.raises(InputError, match="hold_time_ms"):
        load_abs_params(p, wheel_radius_m=0.336)


def test_a_wheel_hovering_deep_in_slip_at_the_floor_gets_the_lower_floor(suv_car):
    # the SUV tyre (a file the ECU was not tuned on) on ice from 50 km/h: at p_min (3 bar)
    # its wheels hovered at slip 0.25-0.35, and the 80 ms clock that lowers the floor
    # restarted each time the slip dipped under deep_slip (0.3): they sat beyond slip 0.2
    # almost all the time and the car had not stopped after 26 s (it now stops in 23 s).
    # The clock now restarts only once the wheel is back below the trip slip or off the
    # floor, so the floor gives way and the wheels cycle
    import dataclasses

    from scenarios.abs_catalogue import longest_lock
    from scenarios.closed_loop import simulate
    from scenarios.schema import RoadSegment, default_scenario_path, load_scenario

    tyre, car = suv_car
    base = load_scenario(default_scenario_path())
    sc = dataclasses.replace(
        base, v0=50 / 3.6, tyre_file=tyre, vehicle=car, mu_scale=1.0, lmuv=0.15,
        segments=(RoadSegment(0.0, 0.1, 0.1),), abs_type="threshold", t_end=6.0)
    tr = simulate(sc).trace
    lock = longest_lock(tr)                             # above 15 km/h, slip beyond 0.5
    assert lock <= 0.5                                  # measured 0.30 s (0.71 s before)
    dt = tr["t_s"][1] - tr["t_s"][0]
    deep = max(np.sum(-tr[f"slip_{c}"] > 0.2) * dt for c in ("FL", "FR"))
    assert deep < 3.5                                   # 2.4 s of the 5.9 s (5.7 s before)
    decel = (sc.v0 - tr["vx_mps"][-1]) / (tr["t_s"][-1] - sc.t_brake_start)
    assert decel > 0.55                                 # measured 0.64 m/s^2 (0.46 before)


def test_on_glare_ice_a_wheel_deep_in_slip_at_the_lower_floor_is_released(tmp_path):
    # mu 0.05 (below the catalogue's ice): the lock pressure is ~2.5 bar, and even the
    # lower floor (1 bar, ~33 N m) held the wheels near lock while ~50 N m of tyre torque
    # spun them up (from 50 km/h on the catalogue's stop file: locks of 9.8 s in all).
    # Still deep in slip after deep_slip_release_ms at that floor, a wheel is now released
    # outright; over the first 6 s here
    import dataclasses

    from scenarios.abs_catalogue import longest_lock
    from scenarios.closed_loop import simulate
    from scenarios.schema import RoadSegment, default_scenario_path, load_scenario

    base = load_scenario(default_scenario_path())
    sc = dataclasses.replace(base, v0=50 / 3.6, mu_scale=1.0, lmuv=0.15,
                             segments=(RoadSegment(0.0, 0.05, 0.05),), abs_type="threshold",
                             t_end=6.0)
    locks, deep = {}, {}
    for release in (True, False, "shipped"):
        text = ABS_FILE.read_text()
        if release != "shipped":
            # the deep-slip release alone: the first lock's outright release (2026-12-25,
            # first_release_outright_below_bar) takes this wheel's first lock away too
            text = text.replace("first_release_outright_below_bar: 20.0",
                                "first_release_outright_below_bar: 0.0")
            assert "first_release_outright_below_bar: 0.0" in text
        if release is False:
            text = text.replace("deep_slip_release_ms: 80.0", "deep_slip_release_ms: 0.0")
            assert "deep_slip_release_ms: 0.0" in text
        params = tmp_path / f"abs_{release}.yaml"
        params.write_text(text)
        tr = simulate(dataclasses.replace(sc, abs_params=str(params))).trace
        locks[release] = longest_lock(tr)
        deep[release] = np.sum(-tr["slip_FL"] > 0.3) * (tr["t_s"][1] - tr["t_s"][0])
    # measured 0.21 s and 0.80 s (on the car without its residual carcass damper 0.14 s and
    # 0.43 s); mu 0.05 lies below the catalogue, where R13-H's brief lock is not judged
    assert locks[True] <= 0.25 and locks[False] > 0.5
    assert deep[True] < 0.75 * deep[False]               # beyond slip 0.3: 2.4 s and 3.7 s
    assert locks["shipped"] <= locks[True]               # with both: 0 s (2.2 s beyond 0.3)


def test_on_ice_the_outright_release_scales_with_the_friction_as_minus_a_does(tmp_path,
                                                                               suv_car):
    # the SUV file (a tyre the ECU was not tuned on) on ice from 50 km/h: its first
    # application overshoots to ~13 bar against a lock pressure of ~3-5 bar, and the
    # reduction's slow approach to p_min left the wheel deep in slip. With the release's
    # 20 g and 15 bar scaled by min(mu_held / 0.8, 1) (on ice ~0.125: 2.5 g, 1.9 bar) the
    # wheel is released outright; fixed, the stop used 0.520 of the ideal, scaled 0.676
    import dataclasses

    from scenarios import metrics
    from scenarios.closed_loop import simulate
    from scenarios.schema import RoadSegment, default_scenario_path, load_scenario
    from vehicle.ideal_stop import tyre_limited_stop

    tyre, car = suv_car
    base = load_scenario(default_scenario_path())
    sc = dataclasses.replace(base, v0=50 / 3.6, mu_scale=1.0, lmuv=0.15, tyre_file=tyre,
                             vehicle=car, segments=(RoadSegment(0.0, 0.1, 0.1),),
                             abs_type="threshold", t_end=30.0)
    fixed = _edited(tmp_path, "release_scales_with_friction", "0.0")
    u = {}
    for params in ("default", str(fixed)):
        res = simulate(dataclasses.replace(sc, abs_params=params))
        tr = res.trace
        mfdd = metrics.mfdd_r13(tr["t_s"], tr["x_m"], tr["vx_mps"], sc.v0)
        u[params] = mfdd / tyre_limited_stop(res.prepared["pv"], [0.1] * 4, sc.v0)["mfdd_mps2"]
        assert res.summary()["stopped"]
    assert u["default"] >= 0.62 and u[str(fixed)] <= 0.56, u


def test_a_first_lock_below_20_bar_is_ice_and_is_released_outright(tmp_path, suv_car):
    # the SUV file on ice from 40 km/h: the pads' contact takes the corner to ~13 bar
    # against a lock pressure of ~5, and the reduce ramp (a multiple of that 13 bar) left
    # the wheel locked 0.271 s.  Released outright and with the memory at 0.6 x 13 bar,
    # no wheel stays locked above 15 km/h for 0.15 s (measured 0.143 s: the first lock
    # recovers, the longest is a later cycle's).  A dry stop locks its first wheel far above
    # 20 bar: bit for bit the same with the rule off
    import dataclasses

    from scenarios.abs_catalogue import longest_lock as lock_of
    from scenarios.closed_loop import simulate
    from scenarios.schema import RoadSegment, default_scenario_path, load_scenario

    tyre, car = suv_car
    base = load_scenario(default_scenario_path())
    ap = load_abs_params(wheel_radius_m=R_W)
    assert ap[AP_FIRST_OUTRIGHT] == pytest.approx(20e5)
    off = str(_edited(tmp_path, "first_release_outright_below_bar", "0.0"))

    def longest_lock(sc):
        return lock_of(simulate(sc).trace)          # above 15 km/h, the catalogue's

    ice = dataclasses.replace(base, v0=40 / 3.6, mu_scale=1.0, lmuv=0.15, tyre_file=tyre,
                              vehicle=car, segments=(RoadSegment(0.0, 0.1, 0.1),),
                              abs_type="threshold", t_end=12.0)
    on, before = longest_lock(ice), longest_lock(dataclasses.replace(ice, abs_params=off))
    assert before > 0.2 and on <= 0.15, (on, before)
    dry = dataclasses.replace(base, v0=50 / 3.6, mu_scale=1.0, lmuv=0.15,
                              segments=(RoadSegment(0.0, 1.0, 1.0),), t_end=4.0)
    a, b = simulate(dry).trace, simulate(dataclasses.replace(dry, abs_params=off)).trace
    assert np.array_equal(a["vx_mps"], b["vx_mps"]) and np.array_equal(a["p_FL_bar"],
                                                                        b["p_FL_bar"])


if __name__ == "__main__":
    for case, figures in summary().items():
        print(f"== {case}")
        for k, val in figures.items():
            print(f"   {k:38s} {val:9.3f}")
