"""Claims about the corner cascade (controllers/pid.py, controllers/tuning.py)."""

import numpy as np
import pytest
from numba import njit

from actuator.corner import N_CO, N_CS, O_P, V_MC, X_MC, P, corner_step, pack_corners, rest_state
from actuator.params import get_design, load_corner_params
from actuator.sizing import size
from controllers.pid import (
    N_CC,
    CascadePID,
    controller_step,
    load_pid_gains,
    pack_gains4,
)
from controllers.steps import step_metrics, step_response
from controllers.tuning import margins_report
from dehb_io import InputError

PARAMS = load_corner_params()
DESIGNS = ("optimised", "solution-a")


@pytest.mark.parametrize("name", DESIGNS)
def test_pid_holds_100bar_within_1pct_in_steady_state(name):
    r = step_response(get_design(name), PARAMS, load_pid_gains(name), 100.0, t_end=1.2)
    tail = r.t >= 0.9
    assert np.max(np.abs(r.p[tail] / 100e5 - 1.0)) < 0.01
    m = step_metrics(r, 100.0)
    assert abs(m["final_error_pct"]) < 1.0


@pytest.mark.parametrize("name", DESIGNS)
def test_cascade_keeps_the_12V_supply_and_the_drive_current_limit(name):
    d = get_design(name)
    g = load_pid_gains(name)
    r = step_response(d, PARAMS, g, 150.0, t_end=0.8)
    I_lim = g.current_limit_over_I_max * float(size(d, PARAMS)["I_max_A"])
    assert np.abs(r.V).max() <= 12.0 + 1e-12
    assert np.abs(r.I).max() <= 1.05 * I_lim      # a limit on voltage, so +-5 % dynamics


@pytest.mark.parametrize("name", DESIGNS)
def test_stored_gains_meet_6dB_45deg_at_every_operating_point(name):
    d = get_design(name)
    g = load_pid_gains(name)
    gx = {"Kp": g.position["Kp_V_per_m"], "Ki": g.position["Ki_V_per_m_s"],
          "Kd": g.position["Kd_V_s_per_m"], "Tf": g.position["Tf_s"]}
    gp = {"Kp": g.pressure["Kp"], "Ki": g.pressure["Ki_per_s"], "Kd": g.pressure["Kd_s"],
          "Tf": g.pressure["Tf_s"]}
    rep = margins_report(d, PARAMS, gx, gp, g.cycle)
    assert len(rep) == 8
    for op in rep.values():
        for m in op.values():
            assert m["targets_met"], (op, m)


@njit  # no cache: numba would not see changes in the kernels it calls
def _closed_loop(xc, cp, cs, gains, p_ref, n, dt, every):
    n_c = xc.shape[0]
    V = np.zeros(n_c)
    out = np.zeros((n_c, N_CO))
    meas_p, meas_x, meas_v = np.zeros(n_c), np.zeros(n_c), np.zeros(n_c)
    for k in range(n):
        if k % every == 0:
            for j in range(n_c):
                meas_p[j], meas_x[j], meas_v[j] = xc[j, P], xc[j, X_MC], xc[j, V_MC]
            controller_step(cs, p_ref, meas_p, meas_x, meas_v, gains, every * dt, V)
        corner_step(xc, V, cp, dt, out)
    return out


def test_four_corner_cascade_runs_inside_an_njit_loop_and_tracks_each_reference():
    d = get_design("optimised")
    g = load_pid_gains("optimised")
    cp, gains = pack_corners(d, PARAMS), pack_gains4(d, PARAMS, g)
    xc, cs = rest_state(4), np.zeros((4, N_CC))
    p_ref = np.array([20e5, 60e5, 100e5, 0.0])
    out = _closed_loop(xc, cp, cs, gains, p_ref, 12000, 1e-4, 10)
    assert xc.shape == (4, N_CS)
    assert out[:3, O_P] == pytest.approx(p_ref[:3], rel=0.01)
    assert out[3, O_P] == 0.0 and xc[3, X_MC] == 0.0
    # and the same as the Python-level controller for one corner
    r = simulate_corner_once(d, g, 60e5)
    assert r == pytest.approx(out[1, O_P], rel=1e-9)


def simulate_corner_once(d, g, p):
    from actuator.corner import simulate_corner
    return simulate_corner(d, PARAMS, CascadePID(d, PARAMS, g, lambda t: p), 1.2).p[-1]


def test_gains_file_with_unknown_key_is_an_input_error(tmp_path):
    f = tmp_path / "pid.yaml"
    f.write_text("cycle_s: 0.001\ncurrent_limit_over_I_max: 1.1\n"
                 "generator_accel_fraction: 0.8\ngenerator_bandwidth_rad_s: 30\n"
                 "designs: {optimised: {position: {Kp: 1}, pressure: {}}}\n")
    with pytest.raises(InputError, match="Kp"):
        load_pid_gains("optimised", f)
    with pytest.raises(InputError, match="no gains"):
        load_pid_gains("solution-b", f)


def test_reference_generator_dumps_faster_away_from_the_disc_and_brakes_as_before():
    from controllers.pid import CS_XR, _reference_step

    def run(a_out, x0, x_t, n=400, dt=1e-3):
        s = np.zeros(N_CC)
        s[CS_XR] = x0
        acc = [_reference_step(s, x_t, 1.0, 0.1, 30.0, dt, a_out) for _ in range(n)]
        return s, np.array(acc)

    # toward a lower target: the dump's acceleration (2 m/s^2) instead of a_max (1 m/s^2)
    _s, acc = run(2.0, 0.008, 0.0)
    assert acc.min() == pytest.approx(-2.0) and acc.max() <= 1.0 + 1e-12
    _s, acc = run(-1.0, 0.008, 0.0)           # the defaults: symmetric
    assert acc.min() == pytest.approx(-1.0)
    # toward a higher target the dump limits do nothing (the same steps, until the linear
    # zone's discrete approach steps past the target, where the target lies below)
    s1, a1 = run(2.0, 0.0, 0.008, n=150)
    s2, a2 = run(-1.0, 0.0, 0.008, n=150)
    assert s2[CS_XR] < 0.008
    assert np.array_equal(a1, a2) and s1[CS_XR] == s2[CS_XR]


def test_a_dump_from_80_bar_reaches_15_bar_within_46_ms_inside_the_drive_limits():
    # the fluid's push on the MC piston (eta_rev A_mc p / m*_A, 0.6 m/s^2 at 80 bar on the
    # optimised corner's 3800 kg) adds to the generator's 0.92 m/s^2; with a_max alone the
    # same dump took 52.6 ms
    from actuator.corner import simulate_corner
    from controllers.pid import CascadePID

    d, g = get_design("optimised"), load_pid_gains("optimised")
    r = simulate_corner(d, PARAMS, CascadePID(d, PARAMS, g, lambda t: 80e5 if t < 0.8 else 0.0),
                        1.1, 1e-4)
    k0 = np.flatnonzero(r.t >= 0.8)[0]
    assert r.p[k0] == pytest.approx(80e5, rel=0.01)
    t15 = r.t[k0 + np.flatnonzero(r.p[k0:] <= 15e5)[0]] - r.t[k0]
    assert t15 < 0.046
    I_lim = g.current_limit_over_I_max * float(size(d, PARAMS)["I_max_A"])
    assert np.abs(r.I).max() <= 1.05 * I_lim and np.abs(r.V).max() <= 12.0 + 1e-12
