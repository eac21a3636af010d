"""Faults in the corner kernel (actuator/faults.py): each kind does what its physics says."""

from __future__ import annotations

import math

import numpy as np
import pytest

from actuator import corner as co
from actuator import faults as fl
from actuator.params import get_design, load_corner_params

DT = 1e-4


@pytest.fixture(scope="module")
def corner():
    params = load_corner_params()
    cp = co.pack_corner(get_design("optimised"), params)[None, :]
    return params, cp


def _run(cp, kind, volts, n, t_on=0.0, xc=None, bias=0.0, d_orifice=3e-4, rho=1060.0):
    """Step one corner (as row 0 of four, the others idle) with a fault from ``t_on``."""
    cp4 = np.repeat(cp, 4, axis=0)
    fp = fl.pack_faults(((0, kind, t_on, bias, d_orifice),) if kind else (), rho)
    cpf = fl.faulted_params(cp4, fp)
    fs = fl.fault_state()
    xc = co.rest_state(4) if xc is None else xc
    out = np.zeros((4, co.N_CO))
    V = np.zeros(4)
    rec = []
    for k in range(n):
        V[0] = volts(k * DT) if callable(volts) else volts
        fl.fault_onsets(fp, fs, xc, k * DT)
        fl.corner_step_faulted(xc, V, cp4, cpf, fp, fs, DT, out)
        rec.append((xc[0].copy(), out[0].copy()))
    return xc, fs, rec


def _pressurised(cp, p_target=80e5):
    """A healthy corner driven until its pressure reaches ``p_target``, then held."""
    xc = co.rest_state(4)
    cp4 = np.repeat(cp, 4, axis=0)
    out = np.zeros((4, co.N_CO))
    V = np.zeros(4)
    step = co.bldc_corner_step if cp[0, co.CP_MOTOR] == co.MOTOR_BLDC else co.corner_step
    for _ in range(40000):
        V[0] = 12.0 if xc[0, co.P] < p_target else 0.0
        step(xc, V, cp4, DT, out)
        if xc[0, co.P] >= p_target:
            break
    return xc


def test_motor_open_carries_no_current_and_no_force(corner):
    _, cp = corner
    xc, _, rec = _run(cp, "motor_open", 12.0, 2000)
    assert max(abs(r[0][co.I]) for r in rec) < 1e-4          # 12 V / 1 Mohm
    assert xc[0, co.X_MC] < 1e-7                               # 12 uA move it < 0.1 um


def test_motor_short_brakes_the_rotor_with_the_short_circuit_current(corner):
    _, cp = corner
    xc = _pressurised(cp)
    p0 = xc[0, co.P]
    xc, _, rec = _run(cp, "motor_short", 12.0, 3000, xc=xc)
    k_t, tau, R = cp[0, co.CP_K_T], cp[0, co.CP_TAU], cp[0, co.CP_R_M]
    # the load back-drives the MC; the winding carries -k_t omega / R (L dI/dt is small
    # once the release is under way) and its torque opposes the motion
    s, o = rec[-1]
    omega = s[co.V_MC] / tau
    assert omega < 0.0
    assert s[co.I] == pytest.approx(-k_t * omega / R, rel=0.02)
    # (after the inductive lag of the first few ms around the reversal)
    assert all(r[0][co.I] * r[0][co.V_MC] <= 0.0 for r in rec[300:])
    assert xc[0, co.P] < p0                                    # it releases, but slower
    opened = _run(cp, "motor_open", 12.0, 3000, xc=_pressurised(cp))[0]
    assert xc[0, co.P] > opened[0, co.P] + 1e5                 # than with no current at all


def _seized_under_full_voltage(cp):
    """An ``actuator_stuck`` corner driven at 12 V from 80 bar: its MC does not move and
    the trapped fluid keeps the pressure; returns the record for the current checks."""
    xc = _pressurised(cp)
    x0, p0 = xc[0, co.X_MC], xc[0, co.P]
    xc, _, rec = _run(cp, "actuator_stuck", 12.0, 2000, xc=xc)
    assert abs(xc[0, co.X_MC] - x0) < 1e-9
    assert xc[0, co.P] == pytest.approx(p0, rel=1e-3)
    return rec


def test_actuator_stuck_freezes_the_master_cylinder_under_full_voltage(corner):
    _, cp = corner
    rec = _seized_under_full_voltage(cp)
    # the motor is stalled: the current goes to V / R (no back-EMF)
    assert rec[-1][0][co.I] == pytest.approx(12.0 / cp[0, co.CP_R_M], rel=1e-3)


def test_leak_drains_the_orifice_flow_cd_a_sqrt_2p_over_rho(corner):
    params, cp = corner
    d = 3e-4
    xc, fs, rec = _run(cp, "hydraulic_leak", 0.0, 2000, xc=_pressurised(cp), d_orifice=d,
                       rho=params.rho_fluid)
    p = np.array([r[0][co.P] for r in rec])
    q = fl.CD_ORIFICE * math.pi * d**2 / 4 * np.sqrt(2 * p / params.rho_fluid)
    assert fs[0, fl.FS_V_LOST] == pytest.approx(np.sum(q) * DT, rel=0.01)
    assert p[-1] < 0.5 * p[0]


def test_pressure_and_wheel_speed_signals_lie_as_their_fault_says():
    fp = fl.pack_faults(((0, "pressure_sensor_stuck", 0.0, 0.0, 0.0),
                         (1, "pressure_sensor_bias", 0.0, 30e5, 0.0),
                         (2, "wheel_speed_lost", 0.0, 0.0, 0.0)), 1060.0)
    fs = fl.fault_state()
    xc = co.rest_state(4)
    xc[:, co.P] = 20e5
    fl.fault_onsets(fp, fs, xc, 0.0)
    xc[:, co.P] = 90e5
    mp = np.zeros(4)
    fl.sensed_pressures(fp, fs, xc, mp)
    assert list(mp) == [20e5, 120e5, 90e5, 90e5]
    omega = np.full(4, 80.0)
    fl.sensed_wheel_speeds(fp, fs, omega)
    assert list(omega) == [80.0, 80.0, 0.0, 80.0]


def test_no_fault_before_its_onset(corner):
    _, cp = corner
    healthy = _run(cp, None, 12.0, 500)[0]
    late = _run(cp, "motor_open", 12.0, 500, t_on=1.0)[0]
    assert np.array_equal(healthy, late)


@pytest.fixture(scope="module")
def bldc_corner():
    params = load_corner_params()
    return params, co.pack_corner(get_design("optimised-bldc"), params)[None, :]


def test_a_bldc_corner_with_its_motor_open_carries_no_phase_current(bldc_corner):
    _, cp = bldc_corner
    healthy, _, _ = _run(cp, None, 12.0, 2000)
    xc, _, rec = _run(cp, "motor_open", 12.0, 2000)
    assert healthy[0, co.X_MC] > 1e-3                  # the same command closes a healthy one
    assert max(abs(r[0][co.I]) + abs(r[0][co.I_D]) for r in rec) < 1e-4
    assert xc[0, co.X_MC] < 1e-7


def test_a_seized_bldc_corner_keeps_its_master_cylinder_and_its_pressure(bldc_corner):
    _, cp = bldc_corner
    rec = _seized_under_full_voltage(cp)
    assert rec[-1][0][co.I] > 1.0                      # its drive still pushes the stalled rotor


def test_a_bldc_corner_leaks_as_a_dc_one(bldc_corner):
    params, cp = bldc_corner
    xc, fs, rec = _run(cp, "hydraulic_leak", 0.0, 2000, xc=_pressurised(cp),
                       rho=params.rho_fluid)
    assert fs[0, fl.FS_V_LOST] > 0.0 and rec[-1][0][co.P] < 0.5 * rec[0][0][co.P]


def test_a_motor_short_on_a_bldc_corner_is_named_as_unmodelled():
    cp = np.repeat(co.pack_corner(get_design("optimised-bldc"), load_corner_params())[None, :],
                   4, axis=0)
    assert [i for i, _ in fl.unmodelled_on_bldc(((1, "motor_open", 0.0, 0.0, 0.0),
                                                 (2, "motor_short", 0.0, 0.0, 0.0)), cp)] == [1]
