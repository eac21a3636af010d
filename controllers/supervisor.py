"""Fault supervisor of the DEHB ECU: detection from the signals an ECU has, and
reconfiguration of the remaining corners.

Detection (model-based residuals, the parity-equation / parallel-model family of
R. Isermann, *Fault-Diagnosis Systems*, Springer 2006, ch. 10-11): each corner module
measures its motor current ``I``, the MC position and speed (motor encoder through the
screw) and its pressure; the ECU knows its own actuator's nominal model.  Three residuals
per corner, checked every PID cycle, and one per wheel every ECU cycle:

==========================  ===============================================  ==============
residual                    healthy                                          raised by
==========================  ===============================================  ==============
current ``I - I_model``     ``L dI/dt = V - R I - k_t omega`` with the       motor_open
                            commanded ``V`` and measured ``omega``           (I = 0),
                            (exact zero-order-hold discretisation)           motor_short
                                                                             (I ignores V)
stall: motor force vs load  a still MC carries ``F_m`` in the static band    actuator_stuck
                            ``[load eta_rev, load / eta_dir]``, ``load =
                            A_mc p + k_mc x``, widened by what its
                            reflected mass takes while still, ``2 m_b
                            v_stall / T``, one way for all of ``T``
pressure vs MC position     ``p = (x - x_gap) / C_x`` (the P-V curve the     hydraulic_leak,
                            PID's feed-forward uses)                         pressure
                                                                             sensor faults
wheel speed plausibility    a rim cannot lose more speed in one ECU cycle    wheel_speed_
                            than ``wheel_decel_max`` allows                  lost
==========================  ===============================================  ==============

A P-V alarm is isolated with the motor-force residual ``p - p_F`` (the pressure the
motor's force, less inertia, damping and the MC spring, holds on the MC area): a leak
leaves the sensor agreeing with the motor force (fluid is missing, the pressure is
real), a sensor fault leaves the sensor alone against both models.  A signal frozen to
the last bit is called stuck, otherwise biased.

Detection is per corner and latches; ``ss[k, SS_KIND]`` holds the detected kind (the
:mod:`actuator.faults` codes) and ``ss[k, SS_T_DET]`` its time.

Reconfiguration
---------------
- **lost corner** (motor open or short, actuator stuck, leak): its pressure reference
  is 0 from detection on (a leaking corner stops pumping fluid out), the brake demand is
  re-allocated over the three others (:func:`allocate`), and the rear axle goes from
  select-low to individual ABS control (the allocation gives the two rear wheels
  different demands on purpose);
- **pressure sensor**: the corner keeps braking on the P-V estimate ``p(x_mc)`` in
  place of the sensor (position control through the same cascade);
- **wheel-speed sensor**: the ABS reads the same-axle partner's wheel speed for that
  wheel, so that corner follows its partner's modulation (select-by-axle) and the ABS
  keeps working on the other wheels;
- **backup motor**: an axle motor that drives the lost wheel brakes it (both wheels of
  its axle equally, no yaw moment; :mod:`controllers.blending`), and the allocation
  counts its force (:func:`allocate`).

The yaw-moment budget and its speed ceiling are :func:`demand`'s; the road friction the
allocation assumes, :func:`friction_seen`'s.

The allocation is a two-objective (longitudinal force, yaw moment) control allocation
with box constraints (the lost corner is an effector fault, the brake and tyre limits are
its saturations), solved explicitly by prioritised redistribution, the generalised-inverse
family with saturation handling surveyed by T. A. Johansen and T. I. Fossen, "Control
allocation -- A survey", Automatica 49 (2013) 1087-1103; for brake-based yaw moments on
cars, differential braking as in Bosch ESP (A. van Zanten, "Bosch ESP Systems: 5 Years of
Experience", SAE 2000-01-1633).  With one
corner lost:

1. a yaw-neutral split: the lost corner's side partner ``S`` and the opposite side pair,
   shared in their nominal front/rear proportion, balance their yaw moments; scaled up to
   the demand or the first corner that meets its limit (``min(k_b p_max / r,
   mu_hat F_z)``, the brake's and the tyre's);
2. the rest of the demand, within the yaw-moment budget (:func:`demand`) that the
   driver's counter-steering holds: first ``S`` (its moment points toward the lost side),
   then the opposite front corner, then the opposite rear corner.

Vertical loads come from the static axle loads and the load transfer ``m a h / L`` at the
demanded deceleration.  Parameters: ``controllers/params/supervisor.yaml``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit

from actuator import corner as co
from actuator.faults import (
    K_LEAK,
    K_MOTOR_OPEN,
    K_MOTOR_SHORT,
    K_NONE,
    K_P_BIAS,
    K_P_STUCK,
    K_STUCK,
    K_WSS_LOST,
)
from controllers import pid
from dehb_io import check_keys, read_yaml, require_mapping, require_number

SUPERVISOR_FILE = Path(__file__).resolve().parent / "params" / "supervisor.yaml"

# ---- packed parameters -------------------------------------------------------------------
(SP_I_ABS, SP_I_REL, SP_N_I, SP_I_OPEN, SP_V_STALL, SP_F_MARGIN, SP_N_STALL, SP_PV_ABS,
 SP_PV_REL, SP_N_PV, SP_TAU_F, SP_A_WMAX, SP_V_WMARGIN, SP_MU_HAT, SP_M_ALLOW,
 SP_M, SP_G, SP_H, SP_L, SP_LF, SP_LR, SP_RW, SP_P_MAX, SP_DT_CTRL, SP_T_BUILD, SP_K_R,
 SP_K_PSI) = range(27)
SP_YW = 27          # four wheel y positions (left +)
SP_M_V10 = 31       # yaw-moment budget at 10 m/s; it scales with (10 m/s / v)^2
SP_BK_SHARE = 32    # share of its tyre's limit a backup motor may ask of the lost wheel
SP_SLIP_ON = 33     # slip past which a braked wheel counts as over its friction peak
N_SP = 34

# ---- state: rows 0-3 the corners, row 4 the car ------------------------------------------
(SS_KIND, SS_T_DET, SS_N_I, SS_N_STALL, SS_N_PV, SS_I_HAT, SS_VMC_PREV, SS_R_PV, SS_R_F,
 SS_OMEGA_PREV, SS_LOST, SS_MP_PREV, SS_N_FROZEN, SS_INIT, SS_SLIP_PREV, SS_MU_EST,
 SS_P_PEAK) = range(17)
N_SS = 17
SG_PSI = 0          # heading change since a corner was lost [rad] (integrated yaw rate)
SG_V_PREV = 1       # the speed estimate one ECU cycle ago [m/s]
SG_DECEL = 2        # the car's deceleration from it, filtered [m/s^2]
DECEL_FILTER_S = 0.05   # low-pass of that deceleration (a few ECU cycles: wheel-speed noise)

# file key -> (index, factor to SI, lowest, highest)
_SCHEMA = {
    "current_residual_A": (SP_I_ABS, 1.0, 0.1, 100.0),
    "current_residual_rel": (SP_I_REL, 1.0, 0.0, 2.0),
    "current_persist_ms": (SP_N_I, 1e-3, 1.0, 1000.0),
    "open_current_A": (SP_I_OPEN, 1.0, 0.0, 50.0),
    "stall_speed_mm_per_s": (SP_V_STALL, 1e-3, 0.0, 100.0),
    "stall_force_margin_N": (SP_F_MARGIN, 1.0, 0.0, 1e4),
    "stall_persist_ms": (SP_N_STALL, 1e-3, 1.0, 1000.0),
    "pv_residual_bar": (SP_PV_ABS, 1e5, 0.1, 200.0),
    "pv_residual_rel": (SP_PV_REL, 1.0, 0.0, 2.0),
    "pv_persist_ms": (SP_N_PV, 1e-3, 1.0, 1000.0),
    "residual_filter_ms": (SP_TAU_F, 1e-3, 0.0, 1000.0),
    "wheel_decel_max_mps2": (SP_A_WMAX, 1.0, 10.0, 1e5),
    "wheel_speed_margin_mps": (SP_V_WMARGIN, 1.0, 0.0, 50.0),
    "friction_estimate": (SP_MU_HAT, 1.0, 0.05, 2.0),
    "yaw_moment_allow_Nm": (SP_M_ALLOW, 1.0, 0.0, 1e5),
    "yaw_moment_build_up_s": (SP_T_BUILD, 1.0, 0.0, 5.0),
    "yaw_moment_at_10_mps_Nm": (SP_M_V10, 1.0, 0.0, 1e5),
    "backup_motor_tyre_share": (SP_BK_SHARE, 1.0, 0.0, 1.0),
    "friction_slip_onset": (SP_SLIP_ON, 1.0, 0.02, 0.5),
    "heading_hold_rate_gain_Nm_s": (SP_K_R, 1.0, 0.0, 1e6),
    "heading_hold_angle_gain_Nm_per_rad": (SP_K_PSI, 1.0, 0.0, 1e7),
}

_PARTNER = np.array([1, 0, 3, 2])


def load_supervisor_params(path=SUPERVISOR_FILE) -> dict:
    """The supervisor's settings in file units (checked: keys and ranges)."""
    data = require_mapping(read_yaml(path), path)
    check_keys(data, _SCHEMA, path, required=_SCHEMA)
    for key, (_, _, lo, hi) in _SCHEMA.items():
        require_number(data[key], path, key, lo, hi)
    return dict(data)


def pack_supervisor(settings: dict, vehicle: dict, p_max: float, dt_ctrl: float) -> np.ndarray:
    """``sp`` (N_SP) from the settings and the car as the ECU knows it: ``vehicle`` gives
    ``mass``, ``g``, ``h`` (CoG height), ``lf``, ``lr`` (CoG to axles), ``r_w`` and ``y``
    (the four wheels' lateral positions)."""
    sp = np.zeros(N_SP)
    for key, (idx, f, _, _) in _SCHEMA.items():
        sp[idx] = float(settings[key]) * f
    for idx in (SP_N_I, SP_N_STALL, SP_N_PV):          # persistence as whole cycles
        sp[idx] = max(1.0, round(sp[idx] / dt_ctrl))
    sp[SP_M], sp[SP_G], sp[SP_H] = vehicle["mass"], vehicle["g"], vehicle["h"]
    sp[SP_LF], sp[SP_LR] = vehicle["lf"], vehicle["lr"]
    sp[SP_L] = vehicle["lf"] + vehicle["lr"]
    sp[SP_RW], sp[SP_P_MAX], sp[SP_DT_CTRL] = vehicle["r_w"], p_max, dt_ctrl
    sp[SP_YW:SP_YW + 4] = vehicle["y"]
    return sp


def supervisor_init() -> np.ndarray:
    ss = np.zeros((5, N_SS))
    ss[:4, SS_T_DET] = np.nan
    ss[:4, SS_MU_EST] = -1.0          # no friction seen yet
    return ss


@njit(cache=True, error_model="numpy")
def _detect(ss, k, kind, t):
    ss[k, SS_KIND] = kind
    ss[k, SS_T_DET] = t
    if kind in (K_MOTOR_OPEN, K_MOTOR_SHORT, K_STUCK, K_LEAK):
        ss[k, SS_LOST] = 1.0


@njit(cache=True, error_model="numpy")
def pv_pressure(gains, k, x_mc):
    """The P-V curve: the pressure the MC position gives with the pads on [Pa]."""
    return max(x_mc - gains[k, pid.G_X_GAP], 0.0) / gains[k, pid.G_C_X]


@njit(cache=True, error_model="numpy")
def check_corners(ss, sp, cp, gains, t, V_cmd, I_meas, mp, mx, mv):
    """One PID cycle of corner diagnosis; ``V_cmd`` is the voltage commanded over the
    cycle that just ended, ``I_meas``, ``mp``, ``mx``, ``mv`` the sensor readings now.
    A corner whose pressure sensor is known bad gets ``mp[k]`` replaced (in place) by
    the P-V estimate, which is what its pressure loop then closes on."""
    dt = sp[SP_DT_CTRL]
    af = dt / (sp[SP_TAU_F] + dt)
    for k in range(4):
        R, L = cp[k, co.CP_R_M], cp[k, co.CP_L_M]
        ke = cp[k, co.CP_K_T] / cp[k, co.CP_TAU]        # V s/m, = N/A on the MC
        a_mc, k_mc = cp[k, co.CP_A_MC], cp[k, co.CP_K_MC]
        p_pv = pv_pressure(gains, k, mx[k])
        if ss[k, SS_INIT] == 0.0:
            ss[k, SS_INIT] = 1.0
            ss[k, SS_I_HAT] = I_meas[k]
            ss[k, SS_VMC_PREV] = mv[k]
            ss[k, SS_MP_PREV] = mp[k]
        kind = ss[k, SS_KIND]
        if kind == K_P_STUCK or kind == K_P_BIAS:
            mp[k] = p_pv
        if kind != K_NONE:
            continue
        v_mean = 0.5 * (mv[k] + ss[k, SS_VMC_PREV])
        acc = (mv[k] - ss[k, SS_VMC_PREV]) / dt
        ss[k, SS_VMC_PREV] = mv[k]
        # 1. current against the armature model (zero-order hold over the cycle)
        V = min(max(V_cmd[k], -cp[k, co.CP_V_MAX]), cp[k, co.CP_V_MAX])
        a = math.exp(-dt * R / L)
        ss[k, SS_I_HAT] = a * ss[k, SS_I_HAT] + (1.0 - a) * (V - ke * v_mean) / R
        i_hat = ss[k, SS_I_HAT]
        if abs(I_meas[k] - i_hat) > sp[SP_I_ABS] + sp[SP_I_REL] * abs(i_hat):
            ss[k, SS_N_I] += 1.0
        else:
            ss[k, SS_N_I] = 0.0
        if ss[k, SS_N_I] >= sp[SP_N_I]:
            # an open circuit carries nothing; a short draws more than the winding could
            _detect(ss, k, K_MOTOR_OPEN if abs(I_meas[k]) < max(sp[SP_I_OPEN], abs(i_hat))
                    else K_MOTOR_SHORT, t)
            ss[k, SS_I_HAT] = I_meas[k]
            continue
        # 2. pressure against the MC position, and against the motor force
        f_m = ke * I_meas[k]
        if f_m * v_mean >= 0.0:
            f_load = cp[k, co.CP_ETA_DIR] * f_m
        else:
            f_load = f_m / cp[k, co.CP_ETA_REV]
        f_load -= cp[k, co.CP_M_B] * acc + cp[k, co.CP_C_B] * v_mean + k_mc * mx[k]
        p_f = f_load / a_mc
        ss[k, SS_R_PV] += af * ((mp[k] - p_pv) - ss[k, SS_R_PV])
        ss[k, SS_R_F] += af * ((mp[k] - p_f) - ss[k, SS_R_F])
        if mp[k] == ss[k, SS_MP_PREV]:
            ss[k, SS_N_FROZEN] += 1.0
        else:
            ss[k, SS_N_FROZEN] = 0.0
        ss[k, SS_MP_PREV] = mp[k]
        # below the gap stroke the curve says ~0 Pa: a sensor reading pressure there is
        # as inconsistent as one that misses it with the pads on
        if abs(mp[k] - p_pv) > sp[SP_PV_ABS] + sp[SP_PV_REL] * p_pv:
            ss[k, SS_N_PV] += 1.0
        else:
            ss[k, SS_N_PV] = 0.0
        if ss[k, SS_N_PV] >= sp[SP_N_PV]:
            if abs(ss[k, SS_R_F]) < 0.5 * abs(ss[k, SS_R_PV]):
                _detect(ss, k, K_LEAK, t)
            else:
                _detect(ss, k, K_P_STUCK if ss[k, SS_N_FROZEN] >= sp[SP_N_PV] else K_P_BIAS,
                        t)
                mp[k] = p_pv
            continue
        # 3. a still MC whose motor force is outside the static friction band by more
        # than a healthy one could carry while it stays "still": pushed by dF for the
        # persistence time T, an MC anywhere in |v| < v_stall leaves that band unless
        # dF < 2 m_b v_stall / T (its reflected mass m_b: tonnes on a large rotor)
        load = a_mc * mp[k] + k_mc * mx[k]
        still = abs(mv[k]) < sp[SP_V_STALL]
        margin = sp[SP_F_MARGIN] + 2.0 * cp[k, co.CP_M_B] * sp[SP_V_STALL] / (
            sp[SP_N_STALL] * dt)
        push = f_m * cp[k, co.CP_ETA_DIR] > load + margin
        pull = (f_m / cp[k, co.CP_ETA_REV] < load - margin
                and mx[k] > 0.1 * gains[k, pid.G_X_GAP])
        # ... pushed the same way all that time: the count is signed (+ push, - pull) and
        # starts again when the force turns round. A healthy heavy MC ringing about v = 0
        # under its position loop swings its force both ways (+-2.8 kN against a 1.2 kN
        # margin at 50 Hz on a 7-tonne reflected mass) and never carries one side for T
        n = ss[k, SS_N_STALL]
        if still and push:
            ss[k, SS_N_STALL] = n + 1.0 if n > 0.0 else 1.0
        elif still and pull:
            ss[k, SS_N_STALL] = n - 1.0 if n < 0.0 else -1.0
        else:
            ss[k, SS_N_STALL] = 0.0
        if abs(ss[k, SS_N_STALL]) >= sp[SP_N_STALL]:
            _detect(ss, k, K_STUCK, t)


@njit(cache=True, error_model="numpy")
def check_wheels(ss, sp, t, omega, dt_ecu):
    """One ECU cycle of wheel-speed plausibility; a lost signal is replaced in ``omega``
    (in place) by the same-axle partner's."""
    r = sp[SP_RW]
    for k in range(4):
        if ss[k, SS_KIND] == K_NONE and ss[k, SS_INIT] != 0.0:
            drop = (ss[k, SS_OMEGA_PREV] - omega[k]) * r
            if drop > sp[SP_A_WMAX] * dt_ecu + sp[SP_V_WMARGIN]:
                _detect(ss, k, K_WSS_LOST, t)
        ss[k, SS_OMEGA_PREV] = omega[k]
    for k in range(4):
        if ss[k, SS_KIND] == K_WSS_LOST:
            j = k ^ 1
            if ss[j, SS_KIND] != K_WSS_LOST:
                omega[k] = omega[j]


@njit(cache=True, error_model="numpy")
def allocate(sp, cp, p_nom, lost, m_allow, f_mot, mu, p_out):
    """Pressure demand per corner [Pa] at the full pedal once corner ``lost`` is gone
    (module docstring: yaw-neutral split, then the yaw-moment budget).  ``p_nom`` is the
    intact car's demand.  ``f_mot`` [N] is the braking force the axle motor of the lost
    corner's wheel can put on each wheel of that axle (0: none;
    :func:`controllers.blending.backup_available`): it takes the lost wheel's share up to
    that, equally on the partner wheel (no yaw moment), and the friction corners the rest,
    the partner within what its tyre has left.  The lost corner's entry of ``p_out`` is
    then the motor's share as a friction-equivalent pressure (what the blending hands the
    motor), the partner's its friction plus the motor's share.  ``mu`` is the road
    friction the ECU assumes (:func:`friction_seen`)."""
    m, g, rw, p_max = sp[SP_M], sp[SP_G], sp[SP_RW], sp[SP_P_MAX]
    f_nom = np.zeros(4)
    cap = np.zeros(4)
    f = np.zeros(4)
    for i in range(4):
        f_nom[i] = cp[i, co.CP_TB_GAIN] * p_nom[i] / rw
    fx_d = min(f_nom.sum(), mu * m * g)
    a_d = fx_d / m
    fm = 0.0
    for _ in range(3):   # the loads at the deceleration the allocation itself reaches
        # the lost wheel has no ABS: its motor force stays a share below its tyre's limit
        fm = min(max(f_mot, 0.0), f_nom[lost], sp[SP_BK_SHARE] * mu * _wheel_load(sp, lost, a_d))
        _split(sp, cp, f_nom, lost, max(fx_d - 2.0 * fm, 0.0), a_d, m_allow, fm, mu, cap,
               f)
        a_d = (f.sum() + 2.0 * fm) / m
    for i in range(4):
        p_out[i] = min(f[i] * rw / cp[i, co.CP_TB_GAIN], p_max) if i != lost else 0.0
    if fm > 0.0:
        p_out[lost] = fm * rw / cp[lost, co.CP_TB_GAIN]
        p_out[lost ^ 1] += fm * rw / cp[lost ^ 1, co.CP_TB_GAIN]


@njit(cache=True, error_model="numpy")
def _wheel_load(sp, k, a_d):
    """Static wheel load of corner ``k`` with the load transfer ``m a h / L`` [N]."""
    m, g, h, L = sp[SP_M], sp[SP_G], sp[SP_H], sp[SP_L]
    if k < 2:
        return 0.5 * m * (g * sp[SP_LR] + a_d * h) / L
    return max(0.5 * m * (g * sp[SP_LF] - a_d * h) / L, 0.0)


@njit(cache=True, error_model="numpy")
def _split(sp, cp, f_nom, lost, fx_d, a_d, m_allow, fm, mu, cap, f):
    """One pass of :func:`allocate` at deceleration ``a_d``: the friction corners' forces
    into ``f`` (``fm`` the backup motor's force on each wheel of the lost axle)."""
    rw, p_max = sp[SP_RW], sp[SP_P_MAX]
    for i in range(4):
        cap[i] = min(cp[i, co.CP_TB_GAIN] * p_max / rw, mu * _wheel_load(sp, i, a_d))
        f[i] = 0.0
    cap[lost] = 0.0
    cap[lost ^ 1] = max(cap[lost ^ 1] - fm, 0.0)      # the tyre carries the motor's share too
    s = lost ^ 2                      # same side, other axle
    of = lost ^ 1 if lost < 2 else (lost ^ 1) ^ 2   # opposite side, front
    orr = of ^ 2                      # opposite side, rear
    ys, yof, yor = (abs(sp[SP_YW + s]), abs(sp[SP_YW + of]), abs(sp[SP_YW + orr]))
    den = f_nom[of] + f_nom[orr]
    rho = f_nom[of] / den if den > 0.0 else 0.5
    kk = ys / (yof * rho + yor * (1.0 - rho))
    x = fx_d / (1.0 + kk)
    x = min(x, cap[s])
    if rho > 0.0:
        x = min(x, cap[of] / (rho * kk))
    if rho < 1.0:
        x = min(x, cap[orr] / ((1.0 - rho) * kk))
    f[s] = x
    f[of] = rho * kk * x
    f[orr] = (1.0 - rho) * kk * x
    rem = fx_d - f.sum()
    mz = yof * f[of] + yor * f[orr] - ys * f[s]     # toward the opposite side, >= 0 here
    if rem > 0.0:
        d = min(cap[s] - f[s], rem, max((mz + m_allow) / ys, 0.0))
        f[s] += d
        rem -= d
        mz -= ys * d
    for i, y in ((of, yof), (orr, yor)):
        if rem > 0.0:
            d = min(cap[i] - f[i], rem, max((m_allow - mz) / y, 0.0))
            f[i] += d
            rem -= d
            mz += y * d


@njit(cache=True, error_model="numpy")
def demand(ss, sp, cp, p_nom, t, yaw_rate, dt_ecu, t_bk, t_mot, p_use):
    """The pressure demand at the full pedal the ECU works with at time ``t``, per corner:
    the intact demand until a corner is lost, then the re-allocated one.

    The yaw-moment budget of the allocation is

    ``min(M_allow, M_10 (10 m/s / v)^2) * ramp(t) - K_r r - K_psi psi``

    - ``ramp`` grows linearly from 0 over ``yaw_moment_build_up_s`` from the detection:
      the yaw moment build-up delay (GMA) of production ABS on mu-split, which gives the
      driver time to counter-steer (Bosch, *Automotive Handbook*, "Antilock braking
      system": yaw-moment build-up delay);
    - the ``(10 m/s / v)^2`` ceiling is what a driver who steers on a previewed lateral
      error can hold in the lane: his counter-steer ``delta = M / K_mz`` needs a standing
      lateral error ``delta (v T_p)^2 / (2 L)`` (MacAdam's preview law,
      :mod:`controllers.driver`), so the moment a lane width allows falls as ``1 / v^2``;
      ``v`` is the fastest wheel (the lost corner's wheel rolls free);
    - the heading hold on the ECU's yaw-rate sensor (``r`` and the heading change
      ``psi`` since the detection, both counted toward the braked side) takes the moment
      back when the car turns anyway, as ESC yaw control does (van Zanten 2000).

    ``yaw_rate`` [rad/s], left positive; ``t_bk`` [N m per wheel] what a backup motor
    can brake the lost corner's axle with (:func:`allocate`), ``t_mot`` [N m per wheel]
    the motors' braking torque of the last cycle (:func:`friction_seen`)."""
    n_lost = 0
    lost = -1
    for k in range(4):
        if ss[k, SS_LOST] != 0.0:
            n_lost += 1
            lost = k
    if n_lost == 0:
        for k in range(4):
            p_use[k] = p_nom[k]
    elif n_lost == 1:
        tb = sp[SP_T_BUILD]
        ramp = min((t - ss[lost, SS_T_DET]) / tb, 1.0) if tb > 0.0 else 1.0
        # yaw toward the braked side (away from the lost corner) counts positive
        r_o = -yaw_rate if sp[SP_YW + lost] > 0.0 else yaw_rate
        ss[4, SG_PSI] += r_o * dt_ecu
        # the lateral force the driver counter-steers with scales with the road's friction
        mu = friction_seen(ss, sp, cp, t_mot, dt_ecu)
        cap = (min(sp[SP_M_ALLOW], sp[SP_M_V10] * 100.0 / max(_speed(ss, sp) ** 2, 1.0))
               * mu / sp[SP_MU_HAT])
        budget = ramp * cap - sp[SP_K_R] * r_o - sp[SP_K_PSI] * ss[4, SG_PSI]
        allocate(sp, cp, p_nom, lost, min(max(budget, 0.0), cap), t_bk[lost] / sp[SP_RW],
                 mu, p_use)
    else:
        for k in range(4):
            p_use[k] = 0.0 if ss[k, SS_LOST] != 0.0 else p_nom[k]


@njit(cache=True, error_model="numpy")
def _speed(ss, sp):
    """The ECU's speed estimate for the yaw budget [m/s]: the fastest wheel (a lost
    corner's wheel rolls free, so with one corner lost this is close to the car's speed);
    the wheel speeds :func:`check_wheels` last saw."""
    v = 0.0
    for k in range(4):
        v = max(v, ss[k, SS_OMEGA_PREV] * sp[SP_RW])
    return v


@njit(cache=True, error_model="numpy")
def friction_seen(ss, sp, cp, t_mot, dt_ecu):
    """The road friction the ECU assumes once a corner is lost: ``friction_estimate`` (a
    dry road) until a braked wheel goes past its friction peak, then what such wheels
    showed.  A wheel whose slip against the fastest wheel (the lost corner's rolls free)
    crosses ``friction_slip_onset`` upward has gone past its peak under the torque it had:
    ``mu_k = (k_b p_k + T_mot,k) / (r F_z,k)`` (``T_mot`` a traction motor's braking
    torque on that wheel, last cycle's) with ``p_k`` the highest pressure measured since the
    wheel was last stable (slip under half the onset; the ABS may already be releasing
    when the slip crosses), ``F_z`` the static load with the load transfer at the car's
    deceleration (from the same speed estimate): an upper bound of the friction (the
    wheel decelerated, so its tyre carried less than that brake torque).  The ECU takes
    the largest of the wheels' latest values (each wheel keeps its last), within
    ``[0.1, friction_estimate]``; the yaw budget and the tyre limits of the allocation
    scale with it (on mu 0.3 a lost front corner otherwise spins the car out of its lane).
    Called once an ECU cycle; it also advances the deceleration estimate."""
    v = _speed(ss, sp)
    a_raw = (ss[4, SG_V_PREV] - v) / dt_ecu if ss[4, SG_V_PREV] > 0.0 else 0.0
    ss[4, SG_V_PREV] = v
    ss[4, SG_DECEL] += dt_ecu / (DECEL_FILTER_S + dt_ecu) * (a_raw - ss[4, SG_DECEL])
    a_d = max(ss[4, SG_DECEL], 0.0)
    mu = -1.0
    for k in range(4):
        if ss[k, SS_LOST] != 0.0 or ss[k, SS_KIND] == K_WSS_LOST:
            continue
        slip = 1.0 - ss[k, SS_OMEGA_PREV] * sp[SP_RW] / v if v > 3.0 else 0.0
        p = max(ss[k, SS_MP_PREV], 0.0) + t_mot[k] / cp[k, co.CP_TB_GAIN]   # equivalent
        if slip < 0.5 * sp[SP_SLIP_ON]:     # stable: the build-up starts from here
            ss[k, SS_P_PEAK] = p
        else:
            ss[k, SS_P_PEAK] = max(ss[k, SS_P_PEAK], p)
        if ss[k, SS_SLIP_PREV] < sp[SP_SLIP_ON] <= slip:
            fz = _wheel_load(sp, k, a_d)
            if fz > 0.0:
                ss[k, SS_MU_EST] = cp[k, co.CP_TB_GAIN] * ss[k, SS_P_PEAK] / (sp[SP_RW] * fz)
        ss[k, SS_SLIP_PREV] = slip
        mu = max(mu, ss[k, SS_MU_EST])
    if mu < 0.0:
        return sp[SP_MU_HAT]
    return min(max(mu, 0.1), sp[SP_MU_HAT])


@njit(cache=True, error_model="numpy")
def lost_corner(ss):
    """The one lost corner's index; -1 with none, or with more than one lost."""
    lost = -1
    for k in range(4):
        if ss[k, SS_LOST] != 0.0:
            if lost >= 0:
                return -1
            lost = k
    return lost


@njit(cache=True, error_model="numpy")
def any_lost(ss):
    """True once a corner is lost."""
    for k in range(4):
        if ss[k, SS_LOST] != 0.0:
            return True
    return False


@njit(cache=True, error_model="numpy")
def mask_lost(ss, p_ref):
    """A lost corner gets no pressure reference."""
    for k in range(4):
        if ss[k, SS_LOST] != 0.0:
            p_ref[k] = 0.0
