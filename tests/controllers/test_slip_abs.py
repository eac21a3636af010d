"""The slip-control ABS (controllers/slip_abs.py) and its yardstick, the tyre-limited ideal
stop (vehicle/ideal_stop.py).

Targets (issue 11): friction utilisation (MFDD over the tyre-limited MFDD of the same car,
tyre and road) >= 0.95 on dry and wet roads, >= 0.90 on snow and ice; the ideal is computed
without any controller, each wheel at the peak of its own curve at the loads of a steady
stop.  The full table over speeds, roads, tyres and relaxation lengths is
bench/slip_abs_catalogue.py; these are its fast cases.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from controllers import slip_abs as sa
from dehb_io import InputError
from scenarios import metrics
from scenarios.closed_loop import prepare, simulate
from scenarios.schema import RoadSegment, default_scenario_path, load_scenario
from vehicle import chassis as ch
from vehicle.ideal_stop import peak_braking_force, tyre_limited_deceleration, tyre_limited_stop

SUV = "vehicle/params/tyres/suv_pac2002.tir"
CORNERS = ("FL", "FR", "RL", "RR")


def _scenario(kmh, mu, abs_type="slip", **changes):
    base = load_scenario(default_scenario_path())
    # the catalogue's road (the Sedan tyre's own friction, LMUV 0.15), not the paper's
    # calibrated one (emergency_130.yaml: mu_scale 0.90, LMUV 0.03)
    road = {"mu_scale": 1.0, "lmuv": 0.15, **changes}
    return dataclasses.replace(base, v0=kmh / 3.6, segments=(RoadSegment(0.0, mu, mu),),
                               abs_type=abs_type, t_end=max(10.0, 2.0 * kmh / 3.6 / (9.81 * mu)),
                               **road)


def _utilisation(sc):
    res = simulate(sc)
    tr = res.trace
    mfdd = metrics.mfdd_r13(tr["t_s"], tr["x_m"], tr["vx_mps"], sc.v0)
    ideal = tyre_limited_stop(res.prepared["pv"], [sc.segments[0].mu_left] * 4, sc.v0)
    return mfdd / ideal["mfdd_mps2"], res


# ---- parameters ------------------------------------------------------------------------------

def test_parameter_file_loads_in_si():
    sp = sa.load_slip_abs_params()
    assert sp[sa.SP_CYCLE_TIME] == pytest.approx(0.005)
    assert sp[sa.SP_LAM_MIN] < sp[sa.SP_LAM_INIT] < sp[sa.SP_LAM_MAX]


def test_bad_parameter_names_file_and_key(tmp_path):
    text = sa.SLIP_ABS_FILE.read_text().replace("dither_relative: 0.15", "dither_relative: 7")
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(InputError) as exc:
        sa.load_slip_abs_params(f)
    assert exc.value.key == "dither_relative"


def test_free_rolling_and_disabled_pass_the_driver_demand():
    sp = sa.code_vehicle(sa.load_slip_abs_params(), 0.336, 1.2, np.full(4, 3e-4))
    demand = np.array([80e5, 80e5, 36e5, 36e5])
    for enabled in (True, False):
        st = sa.slip_abs_init(sp, 4)
        out = np.zeros(4)
        p_corner = np.zeros(4)
        for _ in range(200):
            sa.slip_abs_step(st, np.full(4, 25.0 / 0.336), demand, 0.0, 0.0, p_corner, sp,
                             0.005, out, enabled)
            p_corner[:] = out            # a corner that follows its reference at once
        # a wheel at zero slip is far below any target: the ECU takes nothing away once the
        # first application has ramped up
        assert np.array_equal(out, demand)


def test_regulator_inverts_the_wheel_spin_equation():
    # I_w domega/dt = F R - T_b and lambda = 1 - omega R / v give
    # dlambda/dt = (R (T_b - F R) / I_w - (1 - lambda) a) / v: the torque the regulator
    # asks makes that rate w_c (lambda_cmd - lambda), whatever the force (before, at and
    # past the peak of the curve)
    sp, r, iw, kb = _coded_wheel()
    for force, lam, lam_cmd, v, a in ((6000.0, 0.05, 0.12, 25.0, 9.0),
                                      (600.0, 0.06, 0.015, 8.0, 1.0),
                                      (3000.0, 0.10, 0.10, 15.0, 5.0)):
        row = _regulated_row(sp, lam_cmd, lam_cmd, force=force)  # past the climb (step 5)
        p = sa._regulate(row, lam, v, a, 200e5, kb, r, iw, sp, 0.005)
        lam_dot = _slip_rate(p, force, lam, v, a, r, iw, kb)
        assert lam_dot == pytest.approx(sp[sa.SP_W_C] * (lam_cmd - lam), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("lam, lam_dot, slow, leads", [
    (0.15, 1.0, 0.12, True),      # past, rising, 0.15 + 0.08 x 1.0 = 0.23 > 2 x 0.10: a dive
    (0.15, 0.5, 0.12, False),     # ... but 0.19 one lead ahead: not running away
    (0.15, 1.0, 0.09, False),     # the slow slip below the command: the carcass ringing
    (0.15, -2.0, 0.12, False),    # past, coming back
    (0.08, 2.0, 0.12, True)])     # a ringing trough under the command: the slow slip rules
def test_a_diving_wheel_is_regulated_on_its_slip_one_lead_ahead(lam, lam_dot, slow, leads):
    # slip_rate_lead_ms t = 80 ms: a wheel whose slow slip is past its command, whose slip
    # rises and whose slip one lead ahead is beyond friction_cap_slip_ratio (2) x the command
    # is regulated on lambda + t dlambda/dt, so the commanded slip rate is
    # w_c (lambda_cmd - lambda - t dlambda/dt); otherwise w_c (lambda_cmd - lambda)
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_RATE_LEAD] == pytest.approx(0.08) and sp[sa.SP_CAP_TRIGGER] == 2.0
    force, lam_cmd, v, a = 4000.0, 0.10, 25.0, 7.0      # 25 m/s, 5 bar: w_c stays 20 rad/s
    row = _regulated_row(sp, lam_cmd, lam_cmd, force=force, p_f=5e5)
    row[sa.S_LAM_SLOW] = slow
    p = sa._regulate(row, lam, v, a, 200e5, kb, r, iw, sp, 0.005, 0.0, lam_dot)
    ahead = lam + (0.08 * lam_dot if leads else 0.0)
    assert _slip_rate(p, force, lam, v, a, r, iw, kb) == pytest.approx(
        20.0 * (lam_cmd - ahead), rel=1e-9)


@pytest.mark.parametrize("v, w_expect", [(5.0, 30.0), (277.2 / 30.0, 25.0), (25.0, 20.0)])
def test_regulator_keeps_an_authority_in_proportion_to_the_held_pressure(v, w_expect):
    # authority I_w v w_c / (R k_b) >= 0.5 x the held pressure: with 55 bar held,
    # k_b 3e-4 N m/Pa, R 0.336 m, I_w 1.2 kg m^2 the bandwidth that gives it is
    # 0.5 x 55e5 x 3e-4 x 0.336 / (1.2 v) = 277.2 / (1.2 v) 1/s: 46.2 at 5 m/s (capped at
    # 30), 25 at 9.24 m/s, and at 25 m/s 9.24, below the 20 the loop keeps anyway
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_AUTH] == 0.5 and sp[sa.SP_W_C] == 20.0 and sp[sa.SP_W_C_MAX] == 30.0
    force, lam, lam_cmd, a = 5000.0, 0.15, 0.10, 7.0
    row = _regulated_row(sp, lam_cmd, lam_cmd, force=force, p_f=55e5)
    p = sa._regulate(row, lam, v, a, 200e5, kb, r, iw, sp, 0.005)
    lam_dot = _slip_rate(p, force, lam, v, a, r, iw, kb)
    assert lam_dot == pytest.approx(w_expect * (lam_cmd - lam), rel=1e-9)


@pytest.mark.parametrize("v, relaxed, expect", [
    (4.0, 0.02, 0.08 + (0.5 * 20.0 * 0.8 / 4.0 - 1.0) * (0.08 - 0.02)),  # led: 0.14
    (4.0, 0.0, 1.8 * 0.08),       # at most relaxed_slip_lead_max x the target
    (4.0, 0.11, 0.08),            # a relaxed slip past the target: never below it
    (10.0, 0.02, 0.08)])          # v / sigma 12.5 /s, faster than 0.5 w_c: no lead
def test_the_command_leads_the_relaxed_slip_to_the_target(v, relaxed, expect):
    # the tyre's force follows the slip at v / sigma; where that is slower than half the
    # loop's bandwidth (20 rad/s here: 5 bar held, no authority rise) the regulator drives
    # the wheel's slip toward lambda_cmd + (0.5 w_c sigma / v - 1)(lambda_cmd - kappa), so
    # that the relaxed slip kappa reaches the target at 0.5 w_c
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_LEAD] == 0.5 and sp[sa.SP_LEAD_MAX] == 1.8 and sp[sa.SP_W_C] == 20.0
    force, lam, a, sigma = 2000.0, 0.05, 6.0, 0.8
    row = _regulated_row(sp, 0.08, 0.08, force=force, p_f=5e5)
    row[sa.S_LAM_RELAX] = relaxed
    p = sa._regulate(row, lam, v, a, 200e5, kb, r, iw, sp, 0.005, sigma)
    lam_dot = _slip_rate(p, force, lam, v, a, r, iw, kb)
    assert lam_dot == pytest.approx(20.0 * (expect - lam), rel=1e-9)
    plain = _regulated_row(sp, 0.08, 0.08, force=force, p_f=5e5)
    plain[sa.S_LAM_RELAX] = relaxed
    p0 = sa._regulate(plain, lam, v, a, 200e5, kb, r, iw, sp, 0.005)   # sigma not coded
    assert _slip_rate(p0, force, lam, v, a, r, iw, kb) == pytest.approx(
        20.0 * (0.08 - lam), rel=1e-9)


def test_slip_integral_runs_only_while_the_error_is_inside_its_band():
    # the band is 0.5 x the target: an error of the target's size (a wheel past its peak)
    # leaves the integral as it was, an error of a fifth of it adds w_i x error x dt
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_INT_BAND] == 0.5
    for lam, expect in ((0.20, 0.3), (0.08, 0.3 + sp[sa.SP_W_I] * 0.02 * 0.005)):
        row = _regulated_row(sp, 0.10, 0.10, force=3000.0, p_f=30e5)
        row[sa.S_INT] = 0.3
        p = sa._regulate(row, lam, 10.0, 5.0, 200e5, kb, r, iw, sp, 0.005)
        assert sp[sa.SP_P_MIN] < p < 200e5           # not at a bound
        assert row[sa.S_INT] == pytest.approx(expect, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("drift", [0.0, 0.02, -0.05])
def test_peak_search_reads_the_slope_through_a_force_that_drifts_over_the_stop(drift):
    # three halves (upper, lower, upper) of a curve ln F = e ln lambda + c + drift x half:
    # averaging the two uppers against the lower between them cancels the drift, the last
    # two alone read e + drift / d ln lambda
    sp = sa.load_slip_abs_params()
    e, lam_c, d = 0.4, 0.08, sp[sa.SP_DITHER]
    lnl = {+1: np.log(lam_c * (1 + d)), -1: np.log(lam_c * (1 - d))}
    halves = [(+1, 0), (-1, 1), (+1, 2)]
    row = np.zeros(sa.N_SLIP_STATE)
    row[sa.S_LAM_C] = lam_c
    for sign, k in halves:
        lnf = e * lnl[sign] + 8.0 + drift * k
        if sign > 0:
            row[sa.S_LNF_HI2], row[sa.S_LNL_HI2] = row[sa.S_LNF_HI], row[sa.S_LNL_HI]
            row[sa.S_LNF_HI], row[sa.S_LNL_HI] = lnf, lnl[sign]
        else:
            row[sa.S_LNF_LO], row[sa.S_LNL_LO] = lnf, lnl[sign]
    two = row.copy()
    sa._search_update(row, sp, True, True)
    assert row[sa.S_ELAST] == pytest.approx(e, rel=1e-12)
    sa._search_update(two, sp, True, False)
    assert two[sa.S_ELAST] == pytest.approx(e + drift / (lnl[1] - lnl[-1]), rel=1e-12)
    # and the centre moved by gain (e - target) in log terms
    step = sp[sa.SP_ES_GAIN] * (e - sp[sa.SP_E_TARGET])
    assert np.log(row[sa.S_LAM_C] / lam_c) == pytest.approx(
        min(step, sp[sa.SP_ES_STEP_MAX]), rel=1e-12)


def test_peak_search_moves_up_where_the_slip_cannot_follow_the_dither_but_the_force_rose():
    # two halves whose slips differ by a fifth of the dither: no slope is read from them;
    # with the force higher in the upper half (a stiff stable side) the centre moves up as
    # on an elasticity of stiff_elasticity, with it lower (past the peak) it stays.  The
    # shipped file has the rule off (0, slip_abs.yaml); 0.3 here turns it on
    sp = sa.load_slip_abs_params()
    assert sp[sa.SP_STIFF_E] == 0.0
    sp[sa.SP_STIFF_E] = 0.3
    lam_c, d = 0.08, sp[sa.SP_DITHER]
    row = np.zeros(sa.N_SLIP_STATE)
    row[sa.S_LAM_C] = lam_c
    row[sa.S_LNL_HI] = np.log(lam_c * (1 + 0.1 * d))
    row[sa.S_LNL_LO] = np.log(lam_c * (1 - 0.1 * d))
    row[sa.S_LNF_HI], row[sa.S_LNF_LO] = 8.001, 8.0
    up = row.copy()
    sa._search_update(up, sp, True, False)
    step = sp[sa.SP_ES_GAIN] * (sp[sa.SP_STIFF_E] - sp[sa.SP_E_TARGET])
    assert step > 0.0
    assert np.log(up[sa.S_LAM_C] / lam_c) == pytest.approx(step, rel=1e-12)
    row[sa.S_LNF_HI] = 7.999
    down = row.copy()
    sa._search_update(down, sp, True, False)
    assert down[sa.S_LAM_C] == lam_c


def test_stiff_tyre_at_speed_the_search_leaves_its_start_and_finds_the_peak(tmp_path, suv_car):
    # the SUV tyre (a file the ECU was not tuned on, peak slip 0.16) on dry from 100 km/h:
    # the regulator moved the slip 0.001 for a 0.012 dither and the search stayed at its
    # initial 0.08 (utilisation 0.894); stiff_elasticity lets it climb where the force
    # shows a slope (0.909).  Since elasticity_target is 0.2 the shipped file has the rule
    # off (0.2 moved nothing); turned on at 0.3 it still climbs: 0.906 against 0.890
    # (both without the friction floor, step 3b, which since lifts the centre from below
    # and hides the search's own climb: 0.978 with the floor and the rule), and with the
    # first application's lead off (first_apply_lead_bar 0: its faster rise lifts both
    # runs, 0.924 and 0.906, above the 0.90 that tells them apart here)
    tyre, car = suv_car
    text = sa.SLIP_ABS_FILE.read_text().replace("friction_floor_factor: 0.8",
                                                 "friction_floor_factor: 0.0")
    text = text.replace("first_apply_lead_bar: 80.0", "first_apply_lead_bar: 0.0")
    assert "friction_floor_factor: 0.0" in text and "stiff_elasticity: 0.0" in text
    assert "first_apply_lead_bar: 0.0" in text
    on = tmp_path / "no_floor.yaml"
    on.write_text(text.replace("stiff_elasticity: 0.0", "stiff_elasticity: 0.3"))
    sc = dataclasses.replace(_scenario(100, 1.0), tyre_file=tyre, vehicle=car,
                             abs_params=str(on))
    u_on, res = _utilisation(sc)
    off = tmp_path / "no_stiff.yaml"
    off.write_text(text)
    u_off, res_off = _utilisation(dataclasses.replace(sc, abs_params=str(off)))
    assert u_on >= 0.90 and u_off < 0.90                 # measured 0.906 and 0.890
    # the rear wheels' target leaves its start toward the peak (0.12 against 0.06 after
    # 1.5 s); the fronts, at 8 kN, still hold near 0.08 (README: not met)
    late = res.trace["t_s"] > 1.5
    assert np.median(res.trace["slip_target_RL"][late]) > 0.10
    assert np.median(res_off.trace["slip_target_RL"][res_off.trace["t_s"] > 1.5]) < 0.08


def test_first_climb_rises_in_log_pressure_by_the_log_slip_shortfall_until_reached():
    # d ln p / dt = k ln(lambda_lo / lambda), lambda_lo = climb_until_fraction x target,
    # from the ECU's own last reference; it ends for good once the slip reaches lambda_lo
    sp = sa.load_slip_abs_params()
    k, f, dt = sp[sa.SP_CLIMB_RATE], sp[sa.SP_CLIMB_UNTIL], 0.005
    row = np.zeros(sa.N_SLIP_STATE)
    row[sa.S_LAM_C], row[sa.S_P_REF] = 0.10, 40e5
    lam_lo = 0.10 * f
    for lam in (0.02, 0.05, 0.08):
        expect = 40e5 * np.exp(k * np.log(lam_lo / lam) * dt)
        assert sa._climb(row, lam, sp, dt) == pytest.approx(expect, rel=1e-12)
    # a slip near zero (or negative) counts as a tenth of lambda_lo: the rate is bounded
    assert sa._climb(row, -0.01, sp, dt) == pytest.approx(40e5 * np.exp(k * np.log(10) * dt))
    # the end is judged on the slower-filtered slip: a crest of the carcass ringing past
    # lambda_lo makes the climb give way (0: the regulator acts) without ending it
    row[sa.S_LAM_SLOW] = 0.5 * lam_lo
    assert sa._climb(row, 2.0 * lam_lo, sp, dt) == 0.0 and row[sa.S_REACHED] == 0.0
    expect = 40e5 * np.exp(k * np.log(lam_lo / 0.05) * dt)
    assert sa._climb(row, 0.05, sp, dt) == pytest.approx(expect, rel=1e-12)
    row[sa.S_LAM_SLOW] = lam_lo
    assert sa._climb(row, lam_lo, sp, dt) == 0.0 and row[sa.S_REACHED] == 1.0
    assert sa._climb(row, 0.02, sp, dt) == 0.0          # after a release: the regulator alone


def test_first_climb_before_any_peak_reads_the_slip_the_corner_is_about_to_give():
    # a Smith predictor on the corner's lag: the slip scaled by the ECU's last reference over
    # the measured pressure, lambda p_ref / p, at climb_predicted_rate_per_s; once a peak has
    # been found (S_LAM_PAST below slip_target_max) the plain climb at climb_rate_per_s
    sp = sa.load_slip_abs_params()
    k1, k, f, dt = sp[sa.SP_CLIMB_PRED], sp[sa.SP_CLIMB_RATE], sp[sa.SP_CLIMB_UNTIL], 0.005
    assert k1 > k > 0.0
    row = np.zeros(sa.N_SLIP_STATE)
    row[sa.S_LAM_C], row[sa.S_P_REF], row[sa.S_P_F] = 0.10, 40e5, 20e5
    row[sa.S_LAM_PAST] = sp[sa.SP_LAM_MAX]
    lam_lo = 0.10 * f
    # the corner holds half its reference: slip 0.02 predicts 0.04
    expect = 40e5 * np.exp(k1 * np.log(lam_lo / 0.04) * dt)
    assert sa._climb(row, 0.02, sp, dt) == pytest.approx(expect, rel=1e-12)
    # a prediction past lambda_lo (0.05 -> 0.10) brings the reference down
    expect = 40e5 * np.exp(k1 * np.log(lam_lo / 0.10) * dt)
    assert sa._climb(row, 0.05, sp, dt) == pytest.approx(expect, rel=1e-12) and expect < 40e5
    # ... at most by the same bound as the rise (a tenth of lambda_lo or ten times it)
    row[sa.S_P_F] = 1e5
    assert sa._climb(row, 0.08, sp, dt) == pytest.approx(40e5 * np.exp(-k1 * np.log(10) * dt))
    # with the corner at its reference the prediction is the slip itself
    row[sa.S_P_F] = 40e5
    expect = 40e5 * np.exp(k1 * np.log(lam_lo / 0.02) * dt)
    assert sa._climb(row, 0.02, sp, dt) == pytest.approx(expect, rel=1e-12)
    # after a run past the peak: the plain climb, on the slip
    row[sa.S_P_F], row[sa.S_LAM_PAST] = 20e5, 0.05
    expect = 40e5 * np.exp(k * np.log(lam_lo / 0.02) * dt)
    assert sa._climb(row, 0.02, sp, dt) == pytest.approx(expect, rel=1e-12)
    # switched off: the plain climb before any peak too
    off = sp.copy()
    off[sa.SP_CLIMB_PRED] = 0.0
    row[sa.S_LAM_PAST] = sp[sa.SP_LAM_MAX]
    assert sa._climb(row, 0.02, off, dt) == pytest.approx(expect, rel=1e-12)


def _first_application(sp, p_meas_bar, slip0, cycles=40):
    """The references after ``cycles`` ECU cycles of the first application: every corner
    holding ``p_meas_bar``, the driver asking 150 bar, wheel 0 at slip ``slip0`` and the
    others rolling at the car's 25 m/s (no deceleration, so no predicted slip rate)."""
    r = sp[sa.SP_R_W]
    omega = np.full(4, 25.0 / r)
    omega[0] *= 1.0 - slip0
    st = sa.slip_abs_init(sp, 4)
    out = np.zeros(4)
    for _ in range(cycles):
        sa.slip_abs_step(st, omega, np.full(4, 150e5), 0.0, 0.0, np.full(4, p_meas_bar * 1e5),
                         sp, 0.005, out, True)
    assert np.all(st[:4, sa.S_MODE] == 0.0)       # none has handed over
    return out / 1e5


def test_in_contact_the_first_application_leads_the_corner_by_the_way_left_to_the_target():
    # the reference leads the measured pressure by first_apply_lead_bar x (1 - slip /
    # target), at least one ramp step (2000 bar/s x 5 ms = 10 bar), once the corner holds
    # more than first_apply_start_bar; by hand: 30 + 80 = 110 bar at zero slip, 30 + 80 x
    # (1 - 0.04 / 0.08) = 70 bar at half the 0.08 start, and 30 + 10 bar with no lead
    sp, _, _, _ = _coded_wheel()
    lead = sp[sa.SP_FIRST_LEAD] / 1e5
    target = sp[sa.SP_LAM_INIT]
    assert (lead, target) == (80.0, 0.08)
    ref = _first_application(sp, 30.0, 0.04)
    assert ref[1:] == pytest.approx(30.0 + lead, abs=1e-6)
    assert ref[0] == pytest.approx(30.0 + lead * (1.0 - 0.04 / target), abs=0.05)
    # during the pad-gap closure (2 bar measured) it waits one step above the start level
    assert _first_application(sp, 2.0, 0.04) == pytest.approx(20.0, abs=1e-6)
    off = sp.copy()
    off[sa.SP_FIRST_LEAD] = 0.0
    assert _first_application(off, 30.0, 0.0) == pytest.approx(40.0, abs=1e-6)


def test_the_first_applications_lead_shortens_the_catalogues_dry_100_kmh_stop():
    # the catalogue's stop_dry_100 with and without the lead: 43.96 against 44.93 m
    # (2026-12-25; the actuator's ceiling on these corners is 41.49 m), no wheel locked
    from dehb_io import read_yaml
    from scenarios.abs_catalogue import deep_merge, longest_lock
    from scenarios.schema import scenario_from_dict
    path = Path(__file__).resolve().parents[2] / "scenarios" / "catalogue" / "stop_dry_100.yaml"
    base = read_yaml(path)
    sc = scenario_from_dict(deep_merge(base, {"abs": {"type": "slip"}}), path)
    sd = {}
    for name in ("lead", "off"):
        prepared = prepare(sc)
        assert prepared["ap"][sa.SP_FIRST_LEAD] == 80e5     # the shipped slip_abs.yaml
        if name == "off":
            prepared["ap"][sa.SP_FIRST_LEAD] = 0.0          # one ramp step, as before
        res = simulate(sc, prepared=prepared)
        sd[name] = res.summary()["stopping_distance_m"]
        assert longest_lock(res.trace) == 0.0
    assert sd["lead"] < sd["off"] - 0.5


def test_the_predicted_first_climb_stops_a_dry_30_kmh_car_shorter_than_locked_wheels(tmp_path):
    # the catalogue's stop_dry_30 criterion (ABS no longer than locked wheels), on the
    # catalogue's own scenario: 5.646 m without the prediction against 5.583 m locked; with
    # it 5.561 m (2026-12-25; since the vehicle step's fix that day 5.635, 5.584 and
    # 5.553 m).  The locked twin as the catalogue runs it (rear_share 1: all four wheels
    # locked).  No wheel locks under the ABS
    from dehb_io import read_yaml
    from scenarios.abs_catalogue import deep_merge
    from scenarios.schema import scenario_from_dict
    path = Path(__file__).resolve().parents[2] / "scenarios" / "catalogue" / "stop_dry_30.yaml"
    base = read_yaml(path)
    off = tmp_path / "no_prediction.yaml"
    text = sa.SLIP_ABS_FILE.read_text()
    off.write_text(text.replace("climb_predicted_rate_per_s: 7.5",
                                "climb_predicted_rate_per_s: 0.0"))
    assert "climb_predicted_rate_per_s: 0.0" in off.read_text()
    runs = {}
    for name, over in (("locked", {"abs": {"enabled": False}, "driver": {"rear_share": 1.0}}),
                       ("slip", {"abs": {"type": "slip"}}),
                       ("off", {"abs": {"type": "slip", "params": str(off)}})):
        sc = scenario_from_dict(deep_merge(base, over), path)
        runs[name] = simulate(sc)
    sd = {k: r.summary()["stopping_distance_m"] for k, r in runs.items()}
    assert sd["slip"] < sd["locked"] < sd["off"]          # measured 5.553 < 5.584 < 5.635
    tr = runs["slip"].trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            15 / 3.6) == 0.0


def test_regulating_down_to_walking_pace_keeps_an_icy_stops_last_metres_on_the_peak(
        tmp_path):
    # below switch_off_speed_m_per_s the driver's demand passes and the wheels lock: on ice
    # the locked tyre slides well below its peak, and from 16 km/h the MFDD window reaches
    # down to 1.6 km/h.  At 1.0 m/s (shipped) against 1.5 m/s: 0.951 against 0.891 (Sedan
    # file, 2026-12-25); on dry the locked tyre at walking pace gives nearly the peak, so
    # there the two are within 0.02 (0.819 against 0.829).  The first application's lock
    # on ice (0.10 s) is the same either way, inside R13-H's 0.15 s
    sp = sa.load_slip_abs_params()
    assert sp[sa.SP_V_OFF] == pytest.approx(1.0)
    old = _variant(tmp_path, "switch_off_1p5", switch_off_speed_m_per_s=1.5)
    u_on, res = _utilisation(_scenario(16, 0.1))
    u_off, _ = _utilisation(dataclasses.replace(_scenario(16, 0.1), abs_params=old))
    assert u_on >= u_off + 0.03
    tr = res.trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            15 / 3.6) <= 0.15
    u_dry, _ = _utilisation(_scenario(16, 1.0))
    u_dry_old, _ = _utilisation(dataclasses.replace(_scenario(16, 1.0), abs_params=old))
    assert abs(u_dry - u_dry_old) < 0.02


def test_carcass_ringing_does_not_end_the_first_climb_of_a_15_kmh_stop(tmp_path,
                                                                      undamped_car):
    # from 15 km/h the wheel rings on the tyre carcass at ~28 Hz after the pads touch, by
    # +-0.15 of kinematic slip while the tyre slips 0.02: judged on the regulator's 10 ms
    # slip a crest ended the climb at contact and the stop wasted a third of the road.
    # The residual carcass damper takes most of that ringing out; without it (a tyre whose
    # data carry none) the slow-filtered end is what holds the climb
    off = tmp_path / "end_on_fast_slip.yaml"
    text = sa.SLIP_ABS_FILE.read_text()
    off.write_text(text.replace("climb_end_filter_ms: 50.0", "climb_end_filter_ms: 0.0"))
    assert "climb_end_filter_ms: 0.0" in off.read_text()
    bare = dataclasses.replace(_scenario(15, 1.0), vehicle=undamped_car())
    u_on, _ = _utilisation(bare)
    u_off, _ = _utilisation(dataclasses.replace(bare, abs_params=str(off)))
    assert u_on >= 0.65 and u_off <= 0.60                 # measured 0.70 and 0.52
    u_on, res = _utilisation(_scenario(15, 1.0))
    u_off, _ = _utilisation(dataclasses.replace(_scenario(15, 1.0), abs_params=str(off)))
    assert u_on >= 0.75 and u_on > u_off                  # measured 0.79 and 0.73
    tr = res.trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            5 / 3.6) == 0.0


@pytest.mark.parametrize("kmh, floor_on, ceiling_off", [(30, 0.90, 0.80), (50, 0.95, 0.94)])
def test_first_climb_takes_a_short_dry_stop_up_the_stiff_part_of_the_curve(
        tmp_path, kmh, floor_on, ceiling_off):
    # at low speed the hand-over comes at the pads' contact with the slip at ~0.02; the
    # regulator alone then climbs at ~40 bar/s (its lead over the measured pressure is
    # I_w v u / (R k_b), ~1 bar), the climb in log pressure reaches the target in ~0.2 s
    u_on, res = _utilisation(_scenario(kmh, 1.0))
    off = tmp_path / "no_climb.yaml"
    text = sa.SLIP_ABS_FILE.read_text()
    off.write_text(text.replace("climb_rate_per_s: 5.0", "climb_rate_per_s: 0.0"))
    assert "climb_rate_per_s: 0.0" in off.read_text()
    u_off, _ = _utilisation(dataclasses.replace(_scenario(kmh, 1.0), abs_params=str(off)))
    assert u_on >= floor_on and u_off <= ceiling_off
    tr = res.trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            15 / 3.6) <= 0.15


# ---- the ideal stop --------------------------------------------------------------------------

def test_peak_force_matches_a_dense_scan_of_the_curve():
    pv = prepare(_scenario(100, 1.0))["pv"]
    from vehicle.tyre import tyre_forces
    tp = pv[ch.P_TYRE:ch.P_TYRE + ch.N_TYRE]
    for fz, mu, v in ((3000.0, 1.0, 20.0), (7000.0, 0.3, 5.0), (5000.0, 0.1, 30.0)):
        ks = np.linspace(1e-4, 1.0, 100001)
        dense = max(-tyre_forces(-k, 0.0, fz, mu, tp, False, 1.0, v)[0] for k in ks[::10])
        f, k = peak_braking_force(fz, mu, tp, v)
        assert f == pytest.approx(dense, rel=1e-4) and 0.0 < k < 0.3


def test_ideal_stop_from_100_kmh_is_the_issues_37_6_m():
    # issue 11: "100 km/h, dry ... tyre-limited (ideal) 37.6 m"; the same car and tyre
    pv = prepare(_scenario(100, 1.0))["pv"]
    ideal = tyre_limited_stop(pv, [1.0] * 4, 100 / 3.6)
    assert ideal["distance_m"] == pytest.approx(37.6, abs=0.3)


def test_ideal_deceleration_balances_the_peak_forces_at_the_transferred_loads():
    pv = prepare(_scenario(100, 1.0))["pv"]
    a, fz, _ = tyre_limited_deceleration(pv, [1.0] * 4, 20.0, detail=True)
    m, g, h = pv[ch.P_M], pv[ch.P_G], pv[ch.P_H]
    assert fz.sum() == pytest.approx(m * g, rel=1e-9)                 # loads carry the car
    xf, xr = pv[ch.P_XW], pv[ch.P_XW + 2]
    wb = xf - xr
    assert fz[0] + fz[1] - m * g * (-xr) / wb == pytest.approx(m * a * h / wb, rel=1e-9)


# ---- closed loop -----------------------------------------------------------------------------

@pytest.mark.parametrize("kmh, mu, floor", [(100, 1.0, 0.95), (80, 0.3, 0.90),
                                            (50, 0.1, 0.90)])
def test_slip_abs_uses_the_road(kmh, mu, floor):
    u, res = _utilisation(_scenario(kmh, mu))
    assert u >= floor
    # and no wheel stays locked above 15 km/h for more than 0.15 s
    tr = res.trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            15 / 3.6) <= 0.15


def test_slip_and_retuned_threshold_abs_both_use_over_93_percent_of_dry_friction():
    # the slip ECU beat the threshold one by 0.12 here until the threshold ECU was retuned
    # on the whole catalogue (issue 11); now both sit at ~0.95 (README, ABS catalogue)
    u_slip, _ = _utilisation(_scenario(100, 1.0, "slip"))
    u_thr, _ = _utilisation(_scenario(100, 1.0, "threshold"))
    assert u_slip > 0.93 and u_thr > 0.93


def test_slip_target_is_in_the_trace_and_follows_the_road():
    _, dry = _utilisation(_scenario(100, 1.0))
    _, snow = _utilisation(_scenario(80, 0.3))
    # the friction-peak estimate moves down with the road: on the MF curves the peak slip
    # on mu 0.3 is about a third of the dry one (0.04-0.05 against 0.14-0.16)
    def mid(r):
        n = len(r.trace["t_s"])
        return np.median(r.trace["slip_target_FL"][n // 3:2 * n // 3])

    assert mid(snow) < 0.6 * mid(dry)
    # on dry asphalt the target sits on the rising side of the peak (0.13-0.16 at these
    # loads), not past it and not on the linear part; the relaxation lag of the force
    # makes the measured elasticity read low, so the search stops short of the peak
    assert 0.06 < mid(dry) < 0.16


# ---- friction bounds on the peak estimate (step 3b) and the speed estimate ----------------

def _variant(tmp_path, name, **values):
    """The shipped parameter file with ``key: value`` lines replaced (asserted present)."""
    text = sa.SLIP_ABS_FILE.read_text()
    for key, value in values.items():
        lines = [x for x in text.splitlines() if x.startswith(f"{key}:")]
        assert len(lines) == 1, key
        text = text.replace(lines[0], f"{key}: {value}")
    f = tmp_path / f"{name}.yaml"
    f.write_text(text)
    return str(f)


def _sedan_with_stiffness(tmp_path, lkx):
    """The Sedan .tir with its slip-stiffness scaling LKX set (a stiffer tyre whose peak
    lies at a lower slip)."""
    from vehicle.parameters import TYRE_SETS
    text = Path(TYRE_SETS["sedan_pac2002"][1]).read_text()
    lines = [x for x in text.splitlines() if x.split("=")[0].strip() == "LKX"]
    assert len(lines) == 1
    f = tmp_path / f"sedan_lkx_{lkx}.tir"
    f.write_text(text.replace(lines[0], f"LKX = {lkx}"))
    return str(f)


def test_coded_peak_slip_per_friction_is_the_curves_and_hardly_moves_with_the_road(tmp_path):
    from vehicle.ideal_stop import tyre_peak_slip_per_friction
    from vehicle.tyre import tyre_forces
    pv = prepare(_scenario(100, 1.0))["pv"]
    tp = pv[ch.P_TYRE:ch.P_TYRE + ch.N_TYRE]
    coded = tyre_peak_slip_per_friction(pv, v=20.0, decel_g=0.8)
    # hand calculation: the front wheel's load in a 0.8 g stop, a dense scan of its curve
    m, g, h = pv[ch.P_M], pv[ch.P_G], pv[ch.P_H]
    xf, xr = pv[ch.P_XW], -pv[ch.P_XW + 2]
    fz = m * g * xr / (xf + xr) / 2 + m * 0.8 * g * h / (xf + xr) / 2
    ks = np.linspace(1e-3, 0.4, 4000)
    fx = np.array([-tyre_forces(-k, 0.0, fz, 1.0, tp, False, 1.0, 20.0)[0] for k in ks])
    j = int(fx.argmax())
    assert coded[0] == pytest.approx(ks[j] / (fx[j] / fz), rel=2e-3)
    assert coded[0] == coded[1] and coded[2] == coded[3]          # left and right alike
    # from mu 1.2 to 0.1 the peak slip moves tenfold (0.15 -> 0.015), the ratio by less
    # than a quarter, and upward on low roads (0.119 -> 0.140 at this load): read from the
    # dry curve, it puts the floor lower, not higher, on ice
    for mu in (0.1, 0.3, 0.7, 1.0, 1.2):
        f, k = peak_braking_force(fz, mu, tp, 20.0)
        assert 0.95 * coded[0] <= k / (f / fz) <= 1.25 * coded[0]
    # a tyre 1.8x as stiff in slip puts its peak at ~1 / 1.8 of the slip: so does the ratio
    stiff = prepare(dataclasses.replace(_scenario(100, 1.0),
                                        tyre_file=_sedan_with_stiffness(tmp_path, 1.8)))["pv"]
    assert tyre_peak_slip_per_friction(stiff, 20.0, 0.8)[0] / coded[0] == pytest.approx(
        1 / 1.8, rel=0.1)


def _coded_wheel():
    """The shipped slip_abs.yaml coded for four like corners, and the corner: rolling radius
    ``r`` [m], wheel inertia ``iw`` [kg m^2], brake gain ``kb`` [N m/Pa]."""
    r, iw, kb = 0.336, 1.2, 3e-4
    return sa.code_vehicle(sa.load_slip_abs_params(), r, iw, np.full(4, kb)), r, iw, kb


def _regulated_row(sp, lam_c, lam_cmd=None, force=None, p_f=0.0):
    """A regulated wheel's row with its centre at ``lam_c`` and its target at ``lam_cmd``
    (default: the upper dither, ``lam_c (1 + d)``).  With ``force`` [N] the wheel is past
    its first climb (step 5), holding that tyre force at the filtered pressure ``p_f`` [Pa]."""
    st = sa.slip_abs_init(sp, 4)
    row = st[0]
    row[sa.S_MODE], row[sa.S_LAM_C] = 1.0, lam_c
    row[sa.S_LAM_CMD] = lam_c * (1 + sp[sa.SP_DITHER]) if lam_cmd is None else lam_cmd
    if force is not None:
        row[sa.S_REACHED], row[sa.S_FORCE], row[sa.S_P_F] = 1.0, force, p_f
    return row


def _slip_rate(p, force, lam, v, a, r, iw, kb):
    """dlambda/dt of a wheel braked at pressure ``p`` against the tyre force ``force``:
    I_w domega/dt = F R - T_b with lambda = 1 - omega R / v, by hand."""
    return (r * (kb * p - force * r) / iw - (1.0 - lam) * a) / v


def test_friction_cap_waits_for_the_deceleration_then_caps_the_centre():
    sp = sa.load_slip_abs_params()
    k_mu, dt = 0.12, 0.005
    row = _regulated_row(sp, 0.08)
    row[sa.S_HAVE] = 3.0
    lam = 2.5 * row[sa.S_LAM_CMD]                  # the wheel runs far past its target
    decels = np.linspace(0.5, 1.0, 60)             # the car's deceleration still rising
    for i, a in enumerate(decels):
        sa._friction_bounds(row, k_mu, lam, a, False, sp, dt)
        if i * dt < sp[sa.SP_CAP_WINDOW] - 1e-9:
            assert row[sa.S_LAM_C] == 0.08         # waits out the window
        elif row[sa.S_CAP_T] < 0.0:
            break
    # capped at factor x ratio x the largest deceleration of the window, halves dropped
    a_max = decels[int(round(sp[sa.SP_CAP_WINDOW] / dt))]
    # (the window's end falls on its 20th or 21st cycle: the decelerations differ by 0.9 %)
    assert row[sa.S_LAM_C] == pytest.approx(sp[sa.SP_CAP_FACTOR] * k_mu * a_max / sa.G,
                                            rel=0.01)
    assert row[sa.S_HAVE] == 0.0 and row[sa.S_CAP_T] == -1.0
    # a centre already below the cap stays where it is
    row = _regulated_row(sp, 0.01)
    for a in decels:
        sa._friction_bounds(row, k_mu, 2.5 * row[sa.S_LAM_CMD], a, False, sp, dt)
    assert row[sa.S_LAM_C] == 0.01


def test_friction_floor_lifts_the_centre_but_never_past_a_peak_it_found():
    sp = sa.load_slip_abs_params()
    k_mu, a = 0.122, 9.5
    floor = sp[sa.SP_FLOOR_FACTOR] * k_mu * a / sa.G
    row = _regulated_row(sp, 0.08)
    sa._friction_bounds(row, k_mu, row[sa.S_LAM_CMD], a, False, sp, 0.005)
    assert row[sa.S_LAM_C] == pytest.approx(floor)                   # 0.0946 > 0.08
    # found past the peak at 0.09: the floor stays below 0.09 / (1 + dither)
    row = _regulated_row(sp, 0.07)
    row[sa.S_LAM_PAST] = 0.09
    sa._friction_bounds(row, k_mu, row[sa.S_LAM_CMD], a, False, sp, 0.005)
    assert row[sa.S_LAM_C] == pytest.approx(0.09 / (1 + sp[sa.SP_DITHER]))
    # not on a split road, not while the wheel runs away, not uncoded
    for split, lam, k in ((True, 0.09, k_mu), (False, 0.3, k_mu), (False, 0.09, 0.0)):
        row = _regulated_row(sp, 0.08)
        sa._friction_bounds(row, k, lam, a, split, sp, 0.005)
        assert row[sa.S_LAM_C] == 0.08


def test_above_50_kmh_a_slip_past_0_3_releases_outright_and_marks_the_centre():
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_RELEASE_MAX] == pytest.approx(0.3)
    for v, released in ((20.0, True), (10.0, False)):       # 72 and 36 km/h
        row = _regulated_row(sp, 0.09, force=3000.0, p_f=60e5)
        # 0.35 is below release_factor x target (0.52) but beyond release_slip_max
        p = sa._regulate(row, 0.35, v, 8.0, 150e5, kb, r, iw, sp, 0.005)
        if released:
            assert p == 0.0 and row[sa.S_LAM_PAST] == 0.09      # outright, past its peak
        else:
            assert p > 10e5 and row[sa.S_LAM_PAST] == sp[sa.SP_LAM_MAX]


def test_above_50_kmh_a_wheel_past_its_target_diving_beyond_20_g_releases_outright():
    # a high -> low change: the wheel dives at 35-57 g while its slip is still 0.12, far
    # below release_slip_max (0.3); the threshold ECU's 20 g, the same reasoning
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_RELEASE_DECEL] == pytest.approx(20.0 * sa.G)
    for v, lam, acc_g, released in ((20.0, 0.12, -25.0, True),     # 72 km/h, diving
                                    (20.0, 0.12, -15.0, False),    # below 20 g
                                    (20.0, 0.07, -25.0, False),    # not past the target
                                    (10.0, 0.12, -25.0, False)):   # 36 km/h: slip alone
        row = _regulated_row(sp, 0.09, force=3000.0, p_f=60e5)
        row[sa.S_ACC] = acc_g * sa.G
        p = sa._regulate(row, lam, v, 8.0, 150e5, kb, r, iw, sp, 0.005)
        if released:
            assert p == 0.0 and row[sa.S_LAM_PAST] == 0.09      # outright, past its peak
        else:
            assert p > 10e5 and row[sa.S_LAM_PAST] == sp[sa.SP_LAM_MAX]


def test_speed_estimate_comes_down_to_a_wheel_that_rolls_free():
    # the estimate 3 % above four wheels at 10 m/s with their targets at 0.005: every
    # slip reads 0.03, every reference goes to p_min, and the estimate falls only as fast
    # as the car (here not at all): without the rule it stays there
    sp0 = sa.code_vehicle(sa.load_slip_abs_params(), 0.336, 1.2, np.full(4, 3e-4), 0.12)
    for t_free, stuck in ((sp0[sa.SP_FREE_T], False), (0.0, True)):
        sp = sp0.copy()
        sp[sa.SP_FREE_T] = t_free
        st = sa.slip_abs_init(sp, 4)
        out, p_corner = np.zeros(4), np.full(4, 0.5e5)
        omega = np.full(4, 10.0 / 0.336)
        sa.slip_abs_step(st, omega, np.full(4, 80e5), 0.0, 0.0, p_corner, sp, 0.005, out,
                         True)
        st[4, sa.E_V_REF] = 10.3
        for i in range(4):
            st[i, sa.S_MODE], st[i, sa.S_LAM_C], st[i, sa.S_REACHED] = 1.0, 0.005, 1.0
        for _ in range(40):                          # 0.2 s
            sa.slip_abs_step(st, omega, np.full(4, 80e5), 0.0, 0.0, p_corner, sp, 0.005,
                             out, True)
            p_corner[:] = out
        if stuck:
            assert st[4, sa.E_V_REF] > 10.29 and np.all(out == sp[sa.SP_P_MIN])
        else:
            assert st[4, sa.E_V_REF] == pytest.approx(10.0, abs=1e-9)


@pytest.mark.parametrize("kmh, mu, key, on_min, gain_min", [
    (30, 1.0, "friction_floor_factor", 0.95, 0.015),     # measured 0.963 and 0.944
    (30, 0.1, "friction_cap_factor", 0.90, 0.10),        # measured 0.969 and 0.789
])
def test_friction_bounds_use_the_road_in_short_stops(tmp_path, undamped_car, kmh, mu, key,
                                                    on_min, gain_min):
    # what each bound buys is measured on the car without its residual carcass damper
    # (the figures beside the cases: with the bound, without it; before the vehicle
    # step's fix of 2026-12-25, "A braked wheel turning slowly" in README.md, 0.955 and
    # 0.931, 0.963 and 0.799); on the shipped car it must meet the same bar
    off = _variant(tmp_path, "off", **{key: 0.0})
    bare = dataclasses.replace(_scenario(kmh, mu), vehicle=undamped_car())
    u_on, _ = _utilisation(bare)
    u_off, _ = _utilisation(dataclasses.replace(bare, abs_params=off))
    assert u_on >= on_min and u_on - u_off >= gain_min
    sc = _scenario(kmh, mu)
    u_on, res = _utilisation(sc)
    assert u_on >= on_min                                # measured 0.961 and 0.983
    tr = res.trace
    for c in CORNERS:
        assert metrics.wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], tr["vx_mps"],
                                            15 / 3.6) <= 0.15


@pytest.mark.parametrize("kmh", [100, 44])
def test_a_stiffer_tyre_than_coded_keeps_its_utilisation(tmp_path, kmh):
    # the ECU is coded with the fitted tyre's own ratio, so the floor follows a tyre whose
    # peak lies at a lower slip: the Sedan file at LKX 1.8 (peak slip 0.075 on dry, against
    # 0.13; from 100 km/h an absolute floor of 0.10 a / g, the Sedan tyre's, held it past
    # its peak: 0.87).  From 44 km/h, with a start of 0.08 above that peak, the first climb
    # ran past it and the stop used 0.475 of the ideal (32-52 km/h: 0.47-0.75); the start
    # now follows the coded peak too.  Measured 0.987 (100 km/h) and 0.983 (44 km/h)
    sc = dataclasses.replace(_scenario(kmh, 1.0),
                             tyre_file=_sedan_with_stiffness(tmp_path, 1.8))
    u, _ = _utilisation(sc)
    assert u >= 0.95


def test_the_search_starts_at_most_the_sedans_share_of_the_coded_peak():
    sp = sa.load_slip_abs_params()
    f, lam0 = sp[sa.SP_INIT_PEAK], sp[sa.SP_LAM_INIT]
    assert f * 0.122 >= lam0              # the fitted Sedan file's ratio: its start stays
    for k_mu, expect in ((0.0, lam0),                      # not coded: the plain start
                         (0.122, lam0), (0.133, lam0),     # Sedan, SUV: capped at 0.08
                         (0.071, f * 0.071),               # LKX 1.8: 0.047, below its 0.075
                         (1e-4, sp[sa.SP_LAM_MIN])):       # never below the search's bound
        st = sa.slip_abs_init(sa.code_vehicle(sp, 0.336, 1.2, np.full(4, 3e-4), k_mu), 4)
        assert st[:4, sa.S_LAM_C] == pytest.approx(expect, rel=1e-12)
        assert st[:4, sa.S_LAM_CMD] == pytest.approx(expect, rel=1e-12)


def test_coded_relaxation_length_is_the_tyre_models_at_the_stops_loads():
    # hand calculation (PAC2002, vehicle/tyre.py): sigma_k = Fz (PTX1 + PTX2 dfz)
    # exp(-PTX3 dfz) R0 / Fz0' LSGKP at each wheel's load in a steady stop, linear in the
    # scenario's relaxation_scale; code_vehicle takes it at rest and its change per m/s^2
    from vehicle.ideal_stop import tyre_relaxation_length
    from vehicle.parameters import TYRE_SETS
    from vehicle.tir import read_tir
    c = read_tir(TYRE_SETS["sedan_pac2002"][1]).coeffs
    for relax in (0.3, 1.0):
        pv = prepare(_scenario(100, 1.0, relaxation_scale=relax))["pv"]
        m, g, h = pv[ch.P_M], pv[ch.P_G], pv[ch.P_H]
        xf, xr = pv[ch.P_XW], -pv[ch.P_XW + 2]
        fz0 = c["FNOMIN"] * c.get("LFZO", 1.0)
        for decel_g in (0.0, 0.8):
            fz = m * g * xr / (xf + xr) / 2 + m * decel_g * g * h / (xf + xr) / 2
            dfz = (fz - fz0) / fz0
            hand = (fz * (c["PTX1"] + c["PTX2"] * dfz) * np.exp(-c["PTX3"] * dfz)
                    * c["UNLOADED_RADIUS"] / fz0 * relax)
            assert tyre_relaxation_length(pv, decel_g)[0] == pytest.approx(hand, rel=1e-9)
    # the front wheels' length grows with the load the stop moves onto them, the rears'
    # shrinks; left and right alike
    s0, s8 = tyre_relaxation_length(pv), tyre_relaxation_length(pv, 0.8)
    assert s8[0] > s0[0] and s8[2] < s0[2] and s0[0] == s0[1] and s8[2] == s8[3]
    ap = prepare(dataclasses.replace(_scenario(100, 1.0, relaxation_scale=1.0),
                                     abs_type="slip"))["ap"]
    sigma = ap[sa.SP_SIGMA:sa.SP_SIGMA + 4] + ap[sa.SP_SIGMA_SLOPE:sa.SP_SIGMA_SLOPE + 4] \
        * 0.8 * pv[ch.P_G]
    assert ap[sa.SP_SIGMA:sa.SP_SIGMA + 4] == pytest.approx(s0, rel=1e-12)
    assert sigma == pytest.approx(s8, rel=1e-12)


def test_the_search_reads_the_slip_the_tyre_has_relaxed_to():
    # the tyre's force follows the wheel's slip through sigma / v (vehicle/chassis.py:
    # sigma dkappa/dt = v (lambda - kappa)); the ECU relaxes the slip it regulates on the
    # same way, with the coded length, and its search reads the force against that
    sp0 = sa.load_slip_abs_params()
    r, iw, v, sigma = 0.336, 1.2, 10.0, 0.8
    for coded in (sigma, 0.0):
        sp = sa.code_vehicle(sp0, r, iw, np.full(4, 3e-4), 0.12, 0.0, coded, 0.0)
        st = sa.slip_abs_init(sp, 4)
        out = np.zeros(4)
        omega = np.full(4, v / r)
        sa.slip_abs_step(st, omega, np.full(4, 80e5), 0.0, 0.0, out, sp, 0.005, out, True)
        omega[0] = 0.9 * v / r                   # FL steps to a slip of 0.1
        relaxed = st[0, sa.S_LAM_RELAX]
        n = int(round(sigma / v / 0.005))        # the time the car takes to travel sigma
        for _ in range(n):
            sa.slip_abs_step(st, omega, np.full(4, 80e5), 0.0, 0.0, out, sp, 0.005, out,
                             True)
            vh = st[4, sa.E_V_REF]
            if coded > 0.0:
                relaxed += (1 - np.exp(-vh * 0.005 / coded)) * (st[0, sa.S_SLIP] - relaxed)
            else:
                relaxed = st[0, sa.S_SLIP]
            assert st[0, sa.S_LAM_RELAX] == pytest.approx(relaxed, rel=1e-12, abs=1e-15)
        slip = st[0, sa.S_SLIP]
        if coded > 0.0:
            # one relaxation length travelled: 1 - 1/e of the step, a little less for the
            # regulator's 10 ms slip filter in series
            assert 0.55 * slip < st[0, sa.S_LAM_RELAX] < (1 - np.exp(-1.0)) * slip
        else:
            assert st[0, sa.S_LAM_RELAX] == slip             # not coded: the slip itself


def test_reading_the_relaxed_slip_keeps_the_peak_with_the_tyres_own_relaxation(tmp_path,
                                                                                suv_car,
                                                                                undamped_car):
    # the SUV file with its own relaxation lengths (0.63 m at the front at rest), dry, from
    # 52 km/h: the force lags the dither's slip by ~0.04 s, the half periods are 0.07 s, so
    # against the slip itself the force's elasticity read too low and the search held the
    # centre down the linear part of the curve (0.782 of the ideal)
    # (measured on the car without its residual carcass damper; with it, the search holds
    # the peak either way, 0.949 and 0.945, and reading the relaxed slip must not cost)
    tyre, car = suv_car
    off = _variant(tmp_path, "no_relax", search_relaxation_factor=0.0)
    u = []
    for vehicle in (undamped_car(keep_radius=False), car):
        sc = dataclasses.replace(_scenario(52, 1.0, relaxation_scale=1.0), tyre_file=tyre,
                                 vehicle=vehicle)
        u.append((_utilisation(sc)[0],
                  _utilisation(dataclasses.replace(sc, abs_params=off))[0]))
    (bare_on, bare_off), (on, no_relax) = u
    assert bare_on >= 0.90 and bare_off < 0.85          # measured 0.939 and 0.782
    assert on >= 0.94 and on >= no_relax - 0.005        # measured 0.949 and 0.945


def test_leading_the_relaxed_slip_shortens_a_stop_on_the_tyres_own_relaxation(tmp_path,
                                                                              undamped_car):
    # the Sedan file's own relaxation length (1.16 m at the front at rest), dry, 40 km/h:
    # the force followed the regulated slip at v / sigma ~ 8 /s, and the wheels used 0.866
    # of the ideal; led to the target at half the loop's bandwidth, 0.932 (on the car
    # without its residual carcass damper).  With it, and since 2026-12-25 the predicted
    # first climb: 0.946 led, 0.920 not (before the predicted climb 0.968 and 0.951: on this
    # tyre the faster first climb costs 0.01-0.02 at 36-44 km/h, README)
    off = _variant(tmp_path, "no_lead", relaxed_slip_lead_fraction=0.0)
    for vehicle, on_min, gain in ((undamped_car(), 0.90, 0.03), (None, 0.94, 0.015)):
        sc = _scenario(40, 1.0, relaxation_scale=1.0)
        if vehicle is not None:
            sc = dataclasses.replace(sc, vehicle=vehicle)
        u_on, _ = _utilisation(sc)
        u_off, _ = _utilisation(dataclasses.replace(sc, abs_params=off))
        assert u_on >= on_min and u_on >= u_off + gain


def test_free_rolling_rule_ignores_a_locked_wheel():
    # a wheel locked at standstill on glare ice moves with the car's 0.2 m/s^2 too, but its
    # slip is 1: it must not pull the estimate down (it took it to 0, the ECU switched off
    # and handed the driver's 150 bar back)
    sp = sa.code_vehicle(sa.load_slip_abs_params(), 0.336, 1.2, np.full(4, 3e-4), 0.12)
    st = sa.slip_abs_init(sp, 4)
    out, p_corner = np.zeros(4), np.full(4, 0.5e5)
    sa.slip_abs_step(st, np.full(4, 10.0 / 0.336), np.full(4, 80e5), 0.0, 0.0, p_corner, sp,
                     0.005, out, True)
    for i in range(4):
        st[i, sa.S_MODE], st[i, sa.S_REACHED] = 1.0, 1.0
    for _ in range(60):                                     # 0.3 s, all four locked
        sa.slip_abs_step(st, np.zeros(4), np.full(4, 80e5), -0.2, 0.0, p_corner, sp,
                         0.005, out, True)
        p_corner[:] = out
    assert st[4, sa.E_V_REF] == pytest.approx(10.0 - 0.3 * (0.2 + sp[sa.SP_RAMP_MARGIN]),
                                              abs=0.01)


def test_a_wheel_that_does_not_spin_up_at_p_min_is_released_outright():
    sp, r, iw, kb = _coded_wheel()
    t_deep = sp[sa.SP_REL_DEEP_T]
    for acc, t_past, expect in ((-2.0, t_deep + 0.01, 0.0),          # stuck: pads off
                                (-2.0, t_deep - 0.01, sp[sa.SP_P_MIN]),  # not yet
                                (40.0, t_deep + 0.01, sp[sa.SP_P_MIN])):  # spinning up
        row = _regulated_row(sp, 0.01, force=80.0, p_f=0.6e5)
        row[sa.S_ACC], row[sa.S_REL_T] = acc, t_past - 0.005
        # 36 km/h: below the outright release's 15 bar, a slip of 0.9 past 5 x 0.0115
        assert sa._regulate(row, 0.9, 10.0, 0.2, 150e5, kb, r, iw, sp, 0.005) == expect


def test_suv_tyre_on_glare_ice_stops(tmp_path, suv_car):
    # mu 0.05 from 50 km/h: all four wheels locked at the first application and, held at
    # p_min (19.5 N m of pad drag against ~32 N m of tyre torque), never came back
    tyre, car = suv_car
    sc = dataclasses.replace(_scenario(50, 0.05), tyre_file=tyre, vehicle=car, t_end=60.0)
    tr = simulate(sc).trace
    assert tr["vx_mps"][-1] < 0.1                            # stopped: measured 250 m
    off = _variant(tmp_path, "no_deep_release", release_outright_after_ms=0.0)
    tr_off = simulate(dataclasses.replace(sc, abs_params=off)).trace
    assert tr_off["vx_mps"][-1] > 3.0                        # 13.9 -> 4.2 m/s in 60 s


def test_in_a_turn_each_wheel_rolling_free_reads_no_slip_and_the_estimate_is_the_cars():
    # 22 m/s in a 0.22 rad/s left turn: the left wheels roll 0.17 m/s slower than the car's
    # centre, the right ones faster; against one speed the inner slip read 0.8 % and the
    # outer wheel set the estimate 0.8 % high
    r, v, yaw = 0.336, 22.0, 0.22
    y = np.array([0.77, -0.77, 0.755, -0.755])
    sp = sa.code_vehicle(sa.load_slip_abs_params(), r, 1.2, np.full(4, 3e-4), 0.12, y)
    st = sa.slip_abs_init(sp, 4)
    out = np.zeros(4)
    omega = (v - yaw * y) / r
    for _ in range(40):
        sa.slip_abs_step(st, omega, np.zeros(4), 0.0, yaw, np.zeros(4), sp, 0.005, out, True)
    assert st[4, sa.E_V_REF] == pytest.approx(v, rel=1e-9)
    assert np.abs(st[:4, sa.S_SLIP]).max() < 1e-9


def test_in_a_turn_the_regulator_inverts_each_wheels_spin_equation_at_its_hub_speed():
    # 22 m/s in a 0.22 rad/s left turn: each hub moves at v - yaw y (the inner wheels
    # 0.8 % slower), and the slip is taken against it, so the inversion of
    # test_regulator_inverts_the_wheel_spin_equation must use that speed too: with the
    # car's centre speed the inner wheels' slip rate came out 0.8 % off w_c (cmd - lambda)
    r, iw, kb, v, yaw = 0.336, 1.2, 3e-4, 22.0, 0.22
    y = np.array([0.77, -0.77, 0.755, -0.755])
    sp = sa.code_vehicle(sa.load_slip_abs_params(), r, iw, np.full(4, kb), 0.12, y)
    st = sa.slip_abs_init(sp, 4)
    st[:4, sa.S_MODE] = 1.0
    st[:4, sa.S_REACHED] = 1.0                         # past the first climb (step 5)
    st[:4, sa.S_LAM_C] = 0.10
    v_hub = v - yaw * y
    # FL rolls free (it gives the estimate the car's speed), the others slip
    omega = v_hub * (1.0 - np.array([0.0, 0.08, 0.06, 0.09])) / r
    p_meas = np.array([40e5, 45e5, 20e5, 22e5])
    out = np.zeros(4)
    a = 6.0                                            # the car's deceleration
    sa.slip_abs_step(st, omega, np.full(4, 150e5), -a, yaw, p_meas, sp, 0.005, out, True)
    assert st[4, sa.E_V_REF] == pytest.approx(v, rel=1e-12)
    for i in range(1, 4):
        lam, force = st[i, sa.S_SLIP], st[i, sa.S_FORCE]
        assert sp[sa.SP_P_MIN] < out[i] < 150e5            # regulated, not at a bound
        lam_dot = _slip_rate(out[i], force, lam, v_hub[i], a, r, iw, kb)
        assert lam_dot == pytest.approx(sp[sa.SP_W_C] * (st[i, sa.S_LAM_CMD] - lam),
                                        rel=1e-9)


def test_at_low_speed_a_ringing_crest_does_not_release_a_wheel_past_its_peak_before():
    # release_slow_slip_below_m_per_s: below it a wheel that has run past its peak before
    # is released on the slow slip (the climb's 50 ms low-pass), not on a crest of the
    # carcass ringing; at its first lock, or above the speed, the regulator's slip releases
    sp, r, iw, kb = _coded_wheel()
    v_slow = sp[sa.SP_REL_SLOW_V]
    assert v_slow == pytest.approx(4.0)
    lam_c = 0.01
    for v, past_before, released in ((0.75 * v_slow, True, False),    # a crest: held
                                     (0.75 * v_slow, False, True),    # first lock
                                     (1.25 * v_slow, True, True)):    # above the speed
        row = _regulated_row(sp, lam_c, force=500.0, p_f=6e5)
        row[sa.S_LAM_SLOW] = row[sa.S_LAM_CMD]           # the slow slip sits on the target
        if past_before:
            row[sa.S_LAM_PAST] = lam_c
        crest = 1.5 * sp[sa.SP_RELEASE] * row[sa.S_LAM_CMD]
        p = sa._regulate(row, crest, v, 1.0, 150e5, kb, r, iw, sp, 0.005)
        # released: the floor (6 bar is below the outright release's 15 bar); held: the
        # inversion's pressure, the tyre's 500 N x R less the feedback on the crest
        assert (p == sp[sa.SP_P_MIN]) == released, (v, past_before, p)
        assert (row[sa.S_REL_T] > 0.0) == released


def _bench():
    """``bench/slip_abs_catalogue.py`` as a module (the bench is a script, not a package)."""
    import importlib.util

    path = Path(__file__).resolve().parents[2] / "bench" / "slip_abs_catalogue.py"
    spec = importlib.util.spec_from_file_location("slip_abs_catalogue", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("mu", [1.0, 0.3])
def test_known_peak_aim_lies_where_the_true_curve_has_the_target_elasticity(mu, tmp_path):
    """``--known-peak``'s aim (bench/slip_abs_catalogue.py): on each wheel's true MF curve at
    the steady stop's load, the slip where d ln F / d ln slip has fallen to the ECU's
    elasticity_target (0.2), so below the force peak; with a target near 0 the aim is the
    peak itself (to 2 %), and its parameter file loads as an ECU file."""
    from vehicle.ideal_stop import _fx_brake, _steady_wheel_load

    b = _bench()
    sc = _scenario(50, mu)
    pv = prepare(sc)["pv"]
    v = 0.5 * sc.v0
    tp = pv[ch.P_TYRE:]
    a = tyre_limited_deceleration(pv, [mu] * 4, v)
    aim = b.aim_slip(pv, mu, v, 0.2)
    fz = [_steady_wheel_load(pv, i, a) for i in range(4)]
    peaks = [peak_braking_force(f, mu, tp, v)[1] for f in fz]
    h = 1e-3
    e = np.mean([(np.log(_fx_brake(aim * (1 + h), f, mu, tp, v))
                  - np.log(_fx_brake(aim * (1 - h), f, mu, tp, v))) / (2 * h) for f in fz])
    assert e == pytest.approx(0.2, abs=0.02)
    assert aim < 0.8 * min(peaks)
    assert b.aim_slip(pv, mu, v, 1e-4) == pytest.approx(np.mean(peaks), rel=0.02)
    path, lam = b.known_peak_params(sc, f"test_{mu:g}", tmp_path)
    sp = sa.load_slip_abs_params(path)
    assert sp[sa.SP_LAM_INIT] == lam == aim
    assert sp[sa.SP_ES_GAIN] == 0.0 and sp[sa.SP_FLOOR_FACTOR] == 0.0


def test_the_actuator_ceiling_is_the_ideal_behind_a_torque_step_and_the_torque_below_it():
    """``--ceiling``'s stop (bench/slip_abs_catalogue.py ceiling_stop) on made-up caliper
    torques.  A step far above every wheel's peak at 0.2 s: the car rolls at v0 until then
    (drag only) and from there is the tyre-limited ideal, so its MFDD is the ideal's and its
    distance the ideal's plus the roll.  A constant 300 N m a wheel, far below the peaks:
    v' = -(a0 + k v^2) with a0 = 4 T / (R m) and k the drag's, whose band distance is by
    hand se - sb = ln((a0 + k vb^2) / (a0 + k ve^2)) / (2 k)."""

    b = _bench()
    sc = _scenario(100, 1.0)
    pv = prepare(sc)["pv"]
    v0 = sc.v0
    t = np.arange(0.0, 12.0, 1e-3)
    ideal = tyre_limited_stop(pv, [1.0] * 4, v0)
    step = {f"T_brake_{c}_Nm": np.where(t >= 0.2, 1e6, 0.0) for c in ("FL", "FR", "RL", "RR")}
    tt, x, v = b.ceiling_stop(dict(step, t_s=t), pv, 1.0, v0)
    assert metrics.mfdd_r13(tt, x, v, v0) == pytest.approx(ideal["mfdd_mps2"], rel=2e-3)
    stop = metrics.stopping_distance(tt, x, v, 0.0)
    assert stop == pytest.approx(ideal["distance_m"] + 0.2 * v0, rel=2e-3)
    m, rw, k = pv[ch.P_M], pv[ch.P_RW], pv[ch.P_HALF_RHO_CDA] / pv[ch.P_M]
    assert pv[ch.P_SIN_GRADE] == 0.0
    t = np.arange(0.0, 40.0, 1e-3)
    low = {f"T_brake_{c}_Nm": np.full(t.size, 300.0) for c in ("FL", "FR", "RL", "RR")}
    tt, x, v = b.ceiling_stop(dict(low, t_s=t), pv, 1.0, v0)
    a0 = 4 * 300.0 / (rw * m)
    vb, ve = 0.8 * v0, 0.1 * v0
    band = np.log((a0 + k * vb**2) / (a0 + k * ve**2)) / (2 * k)
    assert metrics.mfdd_r13(tt, x, v, v0) == pytest.approx((vb**2 - ve**2) / (2 * band),
                                                           rel=1e-3)


def test_a_floor_asked_of_a_corner_still_holding_pressure_dumps_outright():
    # the first application on ice: the contact shock has taken the corner to 18 bar, the
    # wheel is at slip 0.2, past its command (0.092) but below release_factor x it (0.46).
    # By hand at 11 m/s: w_c = 20 /s (the authority asks only 6.9), u = 20 (0.092 - 0.2) =
    # -2.16 /s, T_b = 150 N x 0.336 m + 1.2 (0.8 x 0.5 + 11 x -2.16) / 0.336 = -33 N m: the
    # inversion asks less than the floor.  The reference is then 0 (the corner's fastest
    # dump, controllers/pid.py), not p_min; with the rule off or below the outright
    # release's 15 bar it is p_min; below its 15 km/h, or short of the command, not 0
    sp, r, iw, kb = _coded_wheel()
    assert sp[sa.SP_FLOOR_DUMP] == 1.0
    assert sp[sa.SP_OUTRIGHT_P] == pytest.approx(15e5)
    off = sp.copy()
    off[sa.SP_FLOOR_DUMP] = 0.0
    p_min = sp[sa.SP_P_MIN]
    for params, v, lam, p_f, expect in ((sp, 11.0, 0.2, 18e5, 0.0),
                                        (off, 11.0, 0.2, 18e5, p_min),
                                        (sp, 11.0, 0.2, 12e5, p_min),    # below 15 bar
                                        (sp, 3.0, 0.2, 18e5, None),      # below 15 km/h
                                        (sp, 11.0, 0.08, 18e5, None)):   # short of 0.092
        row = _regulated_row(params, 0.08, force=150.0, p_f=p_f)
        p = sa._regulate(row, lam, v, 0.5, 150e5, kb, r, iw, params, 0.005)
        if expect is None:
            assert p >= p_min
        else:
            assert p == pytest.approx(expect)
        assert row[sa.S_LAM_PAST] == sp[sa.SP_LAM_MAX]   # not a release: the floor stays free
