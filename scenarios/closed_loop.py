"""``simulate(scenario) -> Result``: the one place where car, corners, controllers and ECU
meet (exported as :func:`scenarios.simulate`).

The closed loop is a single ``numba`` loop (:func:`_closed_loop`) over the corner step
``dt`` (1e-4 s by default):

- every ``ecu_every`` steps (the ABS cycle, 5 ms): driver demand, then the ECU turns the
  four wheel speeds (and an accelerometer) into a pressure reference per corner
  (:func:`controllers.abs.abs_step`);
- every ``ctrl_every`` steps (the PID cycle, 1 ms): the cascade turns the reference and
  the corner's own sensors (pressure, MC position and speed) into a motor voltage
  (:func:`controllers.pid.controller_step`);
- every step: the four DEHB corners advance (:func:`actuator.corner.corner_step`);
- every ``vehicle_substeps`` steps (1 ms): the 14-DoF car advances under the mean
  brake torque of those corner steps (:func:`vehicle.chassis.vehicle_step`); with
  ``thermal: {enabled: true}`` that torque is scaled by the pad fade and the discs and pads
  heat up (:func:`actuator.thermal.thermal_step`);
- every ``out_every`` steps: a trace row (columns :func:`scenarios.result.trace_columns`).

The loop stops once the car has been at rest for ``rest_hold`` seconds.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numba import njit

from actuator import corner as co
from actuator import faults as fl
from actuator import thermal as thm
from actuator.params import CORNER_FILE, get_design, load_corner_params
from controllers import abs as ab
from controllers import blending as bl
from controllers import driver as drv
from controllers import pid
from controllers import slip_abs as sa
from controllers import supervisor as sv
from dehb_io import InputError, referenced, referenced_by
from dehb_io.jit import borrow
from scenarios.result import (
    CORNER_COLUMNS,
    CORNERS,
    VEHICLE_COLUMNS,
    Result,
    RunMeta,
    trace_columns,
)
from scenarios.schema import Scenario, load_scenario, scenario_from_dict
from vehicle import chassis as ch
from vehicle import powertrain as pw
from vehicle.ideal_stop import tyre_peak_slip_per_friction, tyre_relaxation_length
from vehicle.parameters import check_vehicle_tyre, load_vehicle, tyre_file, vehicle_path
from vehicle.tir import load_tyre, with_scaling

N_VCOL = len(VEHICLE_COLUMNS)
N_CCOL = len(CORNER_COLUMNS)
N_COL = N_VCOL + 4 * N_CCOL
# vehicle columns
(C_T, C_X, C_VX, C_AX, C_VY, C_YAWRATE, C_YAW, C_PITCH, C_VREF, C_Y, C_STEER,
 C_PATH_ERR, C_T_REGEN, C_P_REGEN, C_E_REGEN) = range(N_VCOL)
# per-corner column offsets (add N_VCOL + corner * N_CCOL)
(K_OMEGA, K_VWHEEL, K_SLIP, K_FX, K_FZ, K_PREF, K_P, K_I, K_V, K_PEL, K_TB, K_E,
 K_PHASE, K_SLIP_TGT) = range(N_CCOL)


@njit(cache=True, nogil=True)
def _closed_loop(xv, pv, road, xc, cp, cs, gains, abst, ap, abs_on, abs_slip, t_start, p_dem,
                 ramp, dt, subs, ctrl_every, ecu_every, out_every, n_steps, v_rest,
                 rest_hold, rec, energy, dp, ds, cpf, fp, fs, sp, ss, th_on, ths, thp, fade,
                 bp, bs, pt, e_regen):
    """Run the loop; returns the number of trace rows written into ``rec``.

    Allocates the loop's scratch arrays here and hands everything to :func:`_loop`,
    which works on borrowed views (:func:`dehb_io.jit.borrow`): the arrays live in this
    frame and the caller's for the whole loop, and no step pays for reference counts.
    """
    work = np.zeros((ch.N_WORK_ROWS, ch.N_STATES))
    vout = np.zeros((4, ch.N_OUT))
    cout = np.zeros((4, co.N_CO))
    p_use = p_dem.copy()
    gain_tb = cp[:, co.CP_TB_GAIN].copy()
    ap_lost = ap.copy()
    if not abs_slip:
        ap_lost[ab.AP_REAR_SELECT_LOW] = 0.0
    scratch = (np.zeros((_N_VEC4, 4)), work, vout, cout, p_use, gain_tb, ap_lost)
    return _loop(xv, pv, road, xc, cp, cs, gains, abst, ap, abs_on, abs_slip, t_start, p_dem,
                 ramp, dt, subs, ctrl_every, ecu_every, out_every, n_steps, v_rest,
                 rest_hold, rec, energy, dp, ds, cpf, fp, fs, sp, ss, th_on, ths, thp, fade,
                 bp, bs, pt, e_regen, scratch)


# rows of the (_N_VEC4, 4) scratch block: one 4-vector (per corner) each
(_V, _P_REF, _P_DRV, _MU, _TB, _TB_ACC, _TD, _OMEGA, _MP, _MX, _MV, _MI, _P_FRIC, _T_REG,
 _ABS_ACT, _T_BK, _T_HOLD) = range(17)
_N_VEC4 = 17


@njit(cache=True, nogil=True)
def _loop(xv, pv, road, xc, cp, cs, gains, abst, ap, abs_on, abs_slip, t_start, p_dem, ramp,
          dt, subs, ctrl_every, ecu_every, out_every, n_steps, v_rest, rest_hold, rec,
          energy, dp, ds, cpf, fp, fs, sp, ss, th_on, ths, thp, fade, bp, bs, pt, e_regen,
          scratch):
    # every array below is borrowed from the caller: no reference counting in the loop
    xv = borrow(xv)
    pv = borrow(pv)
    road = borrow(road)
    xc = borrow(xc)
    cp = borrow(cp)
    cs = borrow(cs)
    gains = borrow(gains)
    abst = borrow(abst)
    ap = borrow(ap)
    p_dem = borrow(p_dem)
    rec = borrow(rec)
    energy = borrow(energy)
    dp = borrow(dp)
    ds = borrow(ds)
    cpf = borrow(cpf)
    fp = borrow(fp)
    fs = borrow(fs)
    sp = borrow(sp)
    ss = borrow(ss)
    ths = borrow(ths)
    thp = borrow(thp)
    fade = borrow(fade)
    bp = borrow(bp)
    bs = borrow(bs)
    pt = borrow(pt)
    e_regen = borrow(e_regen)
    vec4 = borrow(scratch[0])
    work = borrow(scratch[1])
    vout = borrow(scratch[2])
    cout = borrow(scratch[3])
    p_use = borrow(scratch[4])
    gain_tb = borrow(scratch[5])
    ap_lost = borrow(scratch[6])
    V = vec4[_V]
    p_ref = vec4[_P_REF]
    p_drv = vec4[_P_DRV]
    mu = vec4[_MU]
    tb = vec4[_TB]
    tb_acc = vec4[_TB_ACC]
    td = vec4[_TD]
    omega = vec4[_OMEGA]
    mp = vec4[_MP]
    mx = vec4[_MX]
    mv = vec4[_MV]
    mi = vec4[_MI]
    p_fric = vec4[_P_FRIC]
    t_reg = vec4[_T_REG]
    abs_act = vec4[_ABS_ACT]
    t_bk = vec4[_T_BK]
    t_hold = vec4[_T_HOLD]
    mu[:] = 1.0
    p_batt = 0.0
    dt_v = dt * subs
    dt_ecu = dt * ecu_every
    dt_ctrl = dt * ctrl_every
    ax = 0.0
    rest_since = -1.0
    n_rec = 0
    ch.road_mu(road, xv, pv, mu)
    ch.vehicle_step(xv, tb, td, mu, pv, 0.0, work, vout)   # outputs at t = 0, state kept
    # step counters of the four rates (k % every == 0 without an integer division per step)
    c_ecu = 0
    c_ctrl = 0
    c_sub = 0
    c_out = 0
    for k in range(n_steps):
        t = k * dt
        if c_ecu == 0:
            if t < t_start:
                f = 0.0
            elif ramp <= 0.0:
                f = 1.0
            else:
                f = min((t - t_start) / ramp, 1.0)
            for i in range(4):
                omega[i] = xv[ch.OMEGA + i]
            fl.sensed_wheel_speeds(fp, fs, omega)
            sv.check_wheels(ss, sp, t, omega, dt_ecu)
            # a lost corner's axle motor as its backup brake (what it can give), then the
            # allocation that counts it
            v_ref = abst[4, sa.E_V_REF if abs_slip else ab.E_V_REF]
            lost = sv.lost_corner(ss)
            bl.backup_available(bs, bp, pt, lost, omega, v_ref, dt_ecu, t_bk)
            sv.demand(ss, sp, cp, p_dem, t, xv[ch.YAW_RATE], dt_ecu, t_bk, t_reg, p_use)
            for i in range(4):
                p_drv[i] = f * p_use[i]
            # series blending: the motors first, the corners' friction demand the rest
            if not bl.backup_step(bs, bp, pt, gain_tb, p_drv, lost, t_bk, p_fric, t_reg):
                bl.blend_step(bs, bp, pt, gain_tb, p_drv, omega, v_ref, abs_act, dt_ecu,
                              p_fric, t_reg)
            if abs_slip:   # abst, ap: the slip-control ECU's state and parameters
                sa.slip_abs_step(abst, omega, p_fric, ax, xv[ch.YAW_RATE], mp, ap, dt_ecu,
                                 p_ref, abs_on)
            else:
                # with a corner lost the allocation is asymmetric and rear select-low would
                # hand one rear wheel the other's demand: the rear goes to individual control
                ab.abs_step(abst, omega, p_fric, ax, mp, ap_lost if sv.any_lost(ss) else ap,
                            dt_ecu, p_ref, abs_on, xv[ch.YAW_RATE])
            for i in range(4):     # the ABS took pressure away here (for the blending)
                abs_act[i] = 1.0 if p_ref[i] < p_fric[i] - 0.5e5 else 0.0
            sv.mask_lost(ss, p_ref)
            # the driver steers at the ECU cycle (5 ms, far inside his own 0.2 s delay)
            xv[ch.STEER_SW] = drv.driver_step(ds, xv[ch.POS_X], xv[ch.POS_Y], xv[ch.YAW],
                                              xv[ch.VX], xv[ch.VY], xv[ch.YAW_RATE], dp,
                                              dt_ecu)
            # the accelerator until the brake demand (driver.hold_speed), then released
            if dp[drv.DP_HOLD_ON] > 0.5:
                if t < t_start:
                    pw.drive_torques(pt, drv.speed_hold(ds, dp, xv[ch.VX], pv[ch.P_M], dt_ecu),
                                     pv[ch.P_RW], omega, t_hold)
                else:
                    t_hold[:] = 0.0
        c_ecu += 1
        if c_ecu == ecu_every:
            c_ecu = 0
        if c_ctrl == 0:
            fl.sensed_pressures(fp, fs, xc, mp)
            for i in range(4):
                mx[i] = xc[i, co.X_MC]
                mv[i] = xc[i, co.V_MC]
            fl.sensed_currents(fp, fs, xc, V, cp, mi)
            sv.check_corners(ss, sp, cp, gains, t, V, mi, mp, mx, mv)
            pid.controller_step(cs, p_ref, mp, mx, mv, gains, dt_ctrl, V)
        c_ctrl += 1
        if c_ctrl == ctrl_every:
            c_ctrl = 0
        fl.fault_onsets(fp, fs, xc, t)
        fl.corner_step_faulted(xc, V, cp, cpf, fp, fs, dt, cout)
        for i in range(4):
            energy[i] += max(cout[i, co.O_PEL], 0.0) * dt
            tb_acc[i] += cout[i, co.O_TB]
        c_sub += 1
        if c_sub == subs:
            c_sub = 0
            for i in range(4):
                tb[i] = tb_acc[i] / subs * fade[i]    # fade: 1 unless thermal is on
                tb_acc[i] = 0.0
            ch.road_mu(road, xv, pv, mu)
            vx0 = xv[ch.VX]
            # the motors' braking torque opposes the wheel's rotation; at the battery it is
            # the recovered power, eta sum T omega
            p_batt = 0.0
            for i in range(4):
                w = xv[ch.OMEGA + i]
                td[i] = (-t_reg[i] if w > 0.0 else 0.0) + t_hold[i]
                p_batt += t_reg[i] * max(w, 0.0)
            p_batt *= pt[pw.PT_ETA]
            e_regen[0] += p_batt * dt_v
            ch.vehicle_step(xv, tb, td, mu, pv, dt_v, work, vout)
            ax = (xv[ch.VX] - vx0) / dt_v          # the ECU's longitudinal accelerometer
            if th_on:
                thm.thermal_step(ths, thp, tb, xv[ch.OMEGA:ch.OMEGA + 4], dt_v, fade)
        if c_out == 0:
            r = rec[n_rec]
            r[C_T] = t
            r[C_X] = xv[ch.POS_X]
            r[C_VX] = xv[ch.VX]
            r[C_AX] = ax
            r[C_VY] = xv[ch.VY]
            r[C_YAWRATE] = xv[ch.YAW_RATE]
            r[C_YAW] = xv[ch.YAW]
            r[C_PITCH] = xv[ch.PITCH]
            r[C_VREF] = abst[4, sa.E_V_REF if abs_slip else ab.E_V_REF]
            r[C_Y] = xv[ch.POS_Y]
            r[C_STEER] = xv[ch.STEER_SW]
            r[C_PATH_ERR] = drv.path_error(xv[ch.POS_X], xv[ch.POS_Y], dp)
            r[C_T_REGEN] = t_reg.sum()
            r[C_P_REGEN] = p_batt
            r[C_E_REGEN] = e_regen[0]
            for i in range(4):
                b = N_VCOL + i * N_CCOL
                r[b + K_OMEGA] = xv[ch.OMEGA + i]
                r[b + K_VWHEEL] = xv[ch.OMEGA + i] * pv[ch.P_RW]
                r[b + K_SLIP] = vout[i, ch.OUT_KAPPA]
                r[b + K_FX] = vout[i, ch.OUT_FX]
                r[b + K_FZ] = vout[i, ch.OUT_FZ]
                r[b + K_PREF] = p_ref[i] * 1e-5
                r[b + K_P] = cout[i, co.O_P] * 1e-5
                r[b + K_I] = cout[i, co.O_I]
                r[b + K_V] = cout[i, co.O_V]
                r[b + K_PEL] = cout[i, co.O_PEL]
                r[b + K_TB] = cout[i, co.O_TB]
                r[b + K_E] = energy[i]
                r[b + K_PHASE] = 0.0 if abs_slip else abst[i, ab.S_PHASE]
                r[b + K_SLIP_TGT] = abst[i, sa.S_LAM_CMD] if abs_slip else 0.0
            n_rec += 1
            if n_rec >= rec.shape[0]:
                break
        c_out += 1
        if c_out == out_every:
            c_out = 0
        if t > t_start and abs(xv[ch.VX]) < v_rest:
            if rest_since < 0.0:
                rest_since = t
            elif t - rest_since >= rest_hold:
                break
        else:
            rest_since = -1.0
    return n_rec


def _tyre(sc: Scenario):
    """The scenario's tyre set (the schema has checked that it exists and that its model
    is ``sc.tyre_model``)."""
    return load_tyre(tyre_file(sc.tyre_file))


def _road(sc: Scenario) -> np.ndarray:
    rows = [[s.x_from, s.mu_left, s.mu_right, s.mu_left, s.mu_right] for s in sc.segments]
    road = np.array(rows, float)
    road[:, 1:] *= sc.mu_scale
    return road


# the slip-control ECU is coded with the fitted tyre's peak slip per unit friction at the
# wheel loads of a 0.8 g stop (controllers/slip_abs.py, step 3b): the front wheels carry
# more than their static load whenever the estimate matters; at static loads the Sedan
# tyre's high -> low lock at 120 km/h rose from 0.130 s to 0.162 s (R13-H: 0.15)
_CODED_DECEL_G = 0.8


def named_sets(sc: Scenario) -> tuple:
    """The parameter sets the scenario names and the schema cannot resolve alone (the
    corner file, the designs by name or file, the vehicle, the tyre file and that the two
    fit): ``(params, designs, vehicle, tyre)``, or the :class:`InputError` naming the key.
    A sweep calls it on every name-valued axis value before anything runs."""
    src = sc.source
    with referenced(src, "actuator.params"):
        params = load_corner_params(CORNER_FILE if sc.corner_params == "default"
                                    else sc.corner_params)
    designs = [get_design(d, src, "actuator.design") for d in sc.designs]
    with referenced(src, "vehicle"):
        vp = load_vehicle(sc.vehicle)
    with referenced(src, "tyre.file"):
        tp = _tyre(sc)
    with referenced(src, "vehicle"):
        check_vehicle_tyre(vp, tp, vehicle_path(sc.vehicle))
    return params, designs, vp, tp


def prepare(sc: Scenario) -> dict:
    """Load and pack every parameter set the scenario names (the Python side of the loop)."""
    src = sc.source
    params, designs, vp, tp = named_sets(sc)
    # TNO scaling factors as scenario choices: friction decay with slip speed (LMUV over
    # the reference speed LONGVL) and the relaxation lengths (LSGKP, LSGAL, relative to
    # the file's); the tyre kernels apply them, open and closed loop alike
    # (LMUV and LONGVL only where the scenario sets them: else the file's own stand)
    lmuv = {k: v for k, v in (("LMUV", sc.lmuv), ("LONGVL", sc.lmuv_v0)) if v is not None}
    tp = with_scaling(tp, **lmuv,
                      LSGKP=sc.relaxation_scale * tp.coeffs.get("LSGKP", 1.0),
                      LSGAL=sc.relaxation_scale * tp.coeffs.get("LSGAL", 1.0))
    pv = ch.pack_params(vp, tp, grade_rad=math.atan(sc.grade))
    cp = co.pack_corners(designs, params)
    gains_sets = []
    for d in designs:
        try:
            gains_sets.append(pid.load_pid_gains(d.name) if sc.pid_gains == "default"
                              else pid.load_pid_gains(d.name, sc.pid_gains))
        except InputError as exc:
            # a gains file without this design is the design's problem; any other (a
            # malformed or missing file, a gain out of range) is the file's, named with it
            if exc.key != "designs" or not exc.message.startswith("no gains for design"):
                raise referenced_by(exc, src, "actuator.gains") from None
            where = ("controllers/params/pid.yaml" if sc.pid_gains == "default"
                     else sc.pid_gains)
            raise InputError(sc.source, "actuator.design",
                             f"no PID gains for design {d.name!r} in {where}"
                             " (run dehb tune for it)") from None
    gains = pid.pack_gains4(designs, params, gains_sets)
    cycle = gains_sets[0].cycle
    with referenced(src, "abs.params"):
        if sc.abs_type == "slip":
            # the slip-control ECU is coded with the car's radius, wheel inertia and brake
            # gains, and with its tyre's peak slip per unit friction
            sp = (sa.load_slip_abs_params() if sc.abs_params == "default"
                  else sa.load_slip_abs_params(sc.abs_params))
            sigma0 = tyre_relaxation_length(pv)
            sigma_slope = ((tyre_relaxation_length(pv, decel_g=_CODED_DECEL_G) - sigma0)
                           / (_CODED_DECEL_G * float(pv[ch.P_G])))
            ap = sa.code_vehicle(sp, float(pv[ch.P_RW]), float(pv[ch.P_IW]),
                                 cp[:, co.CP_TB_GAIN],
                                 tyre_peak_slip_per_friction(pv, decel_g=_CODED_DECEL_G),
                                 pv[ch.P_YW:ch.P_YW + 4], sigma0, sigma_slope)
        else:
            abs_file = ab.ABS_FILE if sc.abs_params == "default" else sc.abs_params
            ap = ab.load_abs_params(abs_file, wheel_radius_m=float(pv[ch.P_RW]))
    if sc.regen_enabled and "powertrain" not in vp:
        raise InputError(src, "regen.enabled", f"the vehicle {vp['name']!r} has no "
                         "powertrain section (traction motors, vehicle/powertrain.py)")
    # the motors also back up a lost corner (controllers/blending.py) with regen off
    pt = (pw.pack_powertrain(vp["powertrain"], sc.regen_layout) if "powertrain" in vp
          else np.zeros(pw.N_PT))
    bp = bl.load_blending_params(float(pv[ch.P_RW]), enabled=sc.regen_enabled)
    # the driver's file (the scenario's steering overrides apply per run), the supervisor's
    # settings and the discs' thermal parameters: read here once, not per run of a sweep
    driver = drv.default_driver_params()
    supervisor = sv.load_supervisor_params()
    # read (and checked) whether or not thermal.enabled: a wrong reference is named either way
    with referenced(src, "thermal.params"):
        thp = thm.pack_thermal(thm.load_thermal_params(
            thm.THERMAL_FILE if sc.thermal_params == "default" else sc.thermal_params))
    return {"params": params, "designs": designs, "vehicle": vp, "tyre": tp, "pv": pv,
            "cp": cp, "gains": gains, "ctrl_cycle": cycle, "ap": ap, "pt": pt, "bp": bp,
            "driver": driver, "supervisor": supervisor, "thp": thp}


def _every(period: float, dt: float, what: str, sc: Scenario, key: str = "sim.dt_s") -> int:
    n = int(round(period / dt))
    if n < 1 or abs(n * dt - period) > 1e-9 * max(period, 1.0):
        raise InputError(sc.source, key,
                         f"{what} ({period:g} s) must be a whole number of steps of {dt:g} s")
    return n


def ss_alloc(ss, sp, cp, p_dem) -> np.ndarray:
    """The demand per corner at the full pedal once the yaw-moment budget is built up."""
    out = p_dem.copy()
    ss = ss.copy()
    ss[4, sv.SG_PSI] = 0.0          # the full budget, before any heading-hold cut
    sv.demand(ss, sp, cp, p_dem, np.inf, 0.0, 0.0, np.zeros(4), np.zeros(4), out)
    return out


def _fault_report(sc: Scenario, ss, fs, p_dem, p_alloc, pr, trace) -> list[dict]:
    """Per scenario fault: what was injected, what the supervisor detected and when, and
    the reconfiguration it made; then every detection on a corner where nothing was
    injected (``false_alarm``).  ``pads_on_after_s`` is when the corner's pressure first
    passed 1 bar after the onset: a leak or a pressure-sensor fault changes nothing a
    sensor could see before that (with the pads off the disc the true pressure is ~0)."""
    def reconfiguration(k, det):
        if not det:
            return "none (not detected)"
        if ss[k, sv.SS_LOST]:
            return (f"{CORNERS[k]} released; demand at full pedal re-allocated "
                    + ", ".join(f"{c} {p_dem[i] * 1e-5:.0f} -> {p_alloc[i] * 1e-5:.0f} bar"
                                for i, c in enumerate(CORNERS))
                    + bl.backup_note(pr["bp"], pr["pt"], k, CORNERS))
        if det == fl.K_WSS_LOST:
            return f"ABS reads {CORNERS[k ^ 1]}'s wheel speed for {CORNERS[k]}"
        return f"{CORNERS[k]} brakes on the P-V estimate of its pressure (sensor ignored)"

    out = []
    t = trace["t_s"]
    for k, kind, t_s, bias, d in sc.faults:
        det = int(ss[k, sv.SS_KIND])
        t_det = float(ss[k, sv.SS_T_DET])
        on = np.nonzero((t >= t_s) & (trace[f"p_{CORNERS[k]}_bar"] > 1.0))[0]
        entry = {"corner": CORNERS[k], "kind": kind, "t_s": t_s,
                 "detected": det != 0,
                 "detected_kind": fl.KINDS[det - 1] if det else None,
                 "detected_after_s": (t_det - t_s) if det else None,
                 "pads_on_after_s": float(t[on[0]] - t_s) if on.size else None}
        if kind == "pressure_sensor_bias":
            entry["bias_bar"] = bias * 1e-5
        if kind == "hydraulic_leak":
            entry["orifice_diameter_mm"] = d * 1e3
            entry["fluid_lost_cm3"] = float(fs[k, fl.FS_V_LOST]) * 1e6
        entry["reconfiguration"] = reconfiguration(k, det)
        out.append(entry)
    # a detection on a corner with nothing injected is a false alarm (kind "none", onset
    # at the detection): without it a healthy run that loses its brakes to the supervisor
    # would look like a weak actuator (issue 14's co-design counts these)
    injected = {f[0] for f in sc.faults}
    for k in range(4):
        det = int(ss[k, sv.SS_KIND])
        if det and k not in injected:
            out.append({"corner": CORNERS[k], "kind": "none", "t_s": float(ss[k, sv.SS_T_DET]),
                        "detected": True, "detected_kind": fl.KINDS[det - 1],
                        "detected_after_s": 0.0, "pads_on_after_s": None,
                        "false_alarm": True, "reconfiguration": reconfiguration(k, det)})
    return out


def simulate(sc: Scenario | Mapping | str | Path, rest_hold: float = 0.2,
             v_rest: float = 0.01, thermal_state: np.ndarray | None = None,
             prepared: dict | None = None) -> Result:
    """Run a scenario and return its :class:`~scenarios.result.Result`.

    ``sc`` is a validated :class:`~scenarios.schema.Scenario`
    (:func:`scenarios.load_scenario`, :func:`scenarios.scenario_from_dict`), or what those
    take: a dict of a scenario file's keys (validated as ``<dict>``), or a shipped
    scenario's name or a file's path, as ``dehb run`` takes them.  Anything else raises
    :class:`~dehb_io.InputError`.

    The loop stops ``rest_hold`` seconds after the car's speed falls below ``v_rest``
    [m/s] (or at ``sim.t_end_s``).  Same scenario, same numbers, bit for bit.

    With ``thermal: {enabled: true}`` the discs start from ``thermal_state``
    (:func:`actuator.thermal.initial_state`; ambient when None), and the result's
    ``prepared`` holds ``thermal_state_start`` and ``thermal_state`` (the end).
    ``prepared``: :func:`prepare` of a scenario naming the same parameter sets (a sweep
    prepares each set once per process); the loop reads its arrays and adds those two
    entries to the dict.
    """
    if isinstance(sc, Mapping):
        sc = scenario_from_dict(sc)
    elif isinstance(sc, (str, Path)):
        sc = load_scenario(sc)
    elif not isinstance(sc, Scenario):
        raise InputError(None, "scenario", "expected a Scenario, a dict of a scenario "
                         "file's keys, or a scenario name or path, got "
                         f"{type(sc).__name__}")
    pr = prepare(sc) if prepared is None else prepared
    pv, cp, gains, ap = pr["pv"], pr["cp"], pr["gains"], pr["ap"]
    dt = sc.dt
    subs = sc.vehicle_substeps
    ctrl_every = _every(pr["ctrl_cycle"], dt, "the PID cycle", sc)
    slip = sc.abs_type == "slip"
    ecu_every = _every(float(ap[sa.SP_CYCLE_TIME if slip else ab.AP_CYCLE_TIME]), dt,
                       "the ABS cycle", sc)
    out_every = _every(sc.output_dt, dt, "sim.output_dt_s", sc, "sim.output_dt_s")
    n_steps = int(round(sc.t_end / dt))
    xv = ch.initial_state(pv, sc.v0)
    L = float(pv[ch.P_L])
    if sc.path_radius != 0.0:
        # on the circle's tangent, turning at its rate with its kinematic steer; the driver
        # and the tyres settle the rest before the brake demand
        xv[ch.YAW_RATE] = sc.v0 / sc.path_radius
        xv[ch.STEER_SW] = float(pv[ch.P_STEER_RATIO]) * L / sc.path_radius
    dp = drv.pack_driver(drv.with_overrides(pr["driver"], dict(sc.steering_params)),
                         float(pv[ch.P_STEER_RATIO]), L, on=sc.steering != "none",
                         path_radius=sc.path_radius, path_y0=sc.path_offset,
                         understeer=(ch.understeer_gradient(pv) if sc.path_radius != 0.0
                                     else 0.0),
                         hold_speed=sc.v0 if sc.hold_speed else None)
    if sc.hold_speed and pr["pt"][pw.PT_N_MOTORS] == 0.0:
        raise InputError(sc.source, "driver.hold_speed", "the vehicle file has no powertrain "
                         "section: no motors to hold the speed with")
    ds = drv.driver_init(dp, float(ap[ab.AP_CYCLE_TIME]), float(xv[ch.STEER_SW]))
    xc = co.rest_state(4)
    cs = np.zeros((4, pid.N_CC))
    abst = sa.slip_abs_init(ap, 4) if slip else ab.abs_init(ap, 4)
    share = np.array([sc.front_share, sc.front_share, sc.rear_share, sc.rear_share])
    if sc.decel_demand is not None:
        # a pedal map, open loop: the front pressure whose four brake torques, split by
        # rear_share, decelerate the car's mass at the demand on its rolling radius
        gain = float(np.sum(share * cp[:, co.CP_TB_GAIN]))       # N m per Pa of front
        p_front = sc.decel_demand * float(pv[ch.P_M]) * float(pv[ch.P_RW]) / gain
        p_dem = min(p_front, pr["params"].p_max) * share
    else:
        p_dem = sc.p_demand * share
    rec = np.zeros((n_steps // out_every + 1, N_COL))
    energy = np.zeros(4)
    for i, why in fl.unmodelled_on_bldc(sc.faults, cp):
        raise InputError(sc.source, f"faults[{i}].kind", why)
    fp = fl.pack_faults(sc.faults, pr["params"].rho_fluid)
    cpf = fl.faulted_params(cp, fp)
    fs = fl.fault_state()
    car = {"mass": float(pv[ch.P_M]), "g": float(pv[ch.P_G]), "h": float(pv[ch.P_H]),
           "lf": float(pv[ch.P_XW]), "lr": -float(pv[ch.P_XW + 2]),
           "r_w": float(pv[ch.P_RW]), "y": pv[ch.P_YW:ch.P_YW + 4].copy()}
    sp = sv.pack_supervisor(pr["supervisor"], car, pr["params"].p_max,
                            dt * ctrl_every)
    ss = sv.supervisor_init()
    e_regen = np.zeros(1)
    thp = pr["thp"]
    ths = (thm.initial_state(thp) if thermal_state is None
           else np.array(thermal_state, dtype=float))
    fade = np.array([thm.friction_scale(T, thp[i, thm.TP_T_FADE], thp[i, thm.TP_W_FADE],
                                        thp[i, thm.TP_R_FADE]) if sc.thermal else 1.0
                     for i, T in enumerate(ths[:, thm.T_D])])
    pr["thermal_state_start"] = ths.copy()
    t0 = time.perf_counter()
    n = _closed_loop(xv, pv, _road(sc), xc, cp, cs, gains, abst, ap,
                     sc.abs_enabled, slip,
                     sc.t_brake_start, p_dem, sc.ramp, dt, subs, ctrl_every, ecu_every,
                     out_every, n_steps, v_rest, rest_hold, rec, energy, dp, ds,
                     cpf, fp, fs, sp, ss, sc.thermal, ths, thp, fade,
                     pr["bp"], bl.blend_init(), pr["pt"], e_regen)
    pr["thermal_state"] = ths
    wall = time.perf_counter() - t0
    rec = rec[:n]
    # one transposed copy: each column a contiguous row of it (76 strided copies cost
    # more than the copy)
    cols = np.ascontiguousarray(rec.T)
    trace = dict(zip(trace_columns(), cols, strict=True))
    meta = RunMeta(
        scenario=sc.name,
        description=sc.description,
        source=sc.source,
        t_brake_start_s=sc.t_brake_start,
        v_stop_mps=v_rest,
        abs_v_off_mps=(float(ap[sa.SP_V_OFF if slip else ab.AP_V_OFF])
                       if sc.abs_enabled else 0.0),
        abs_enabled=bool(sc.abs_enabled),
        designs=tuple(d.name for d in pr["designs"]),
        vehicle_mass_kg=float(pv[ch.P_M]),
        p_demand_front_bar=float(p_dem[0] * 1e-5),
        energy_J={c: float(energy[i]) for i, c in enumerate(CORNERS)},
        # the slip ECU regulates without cycles
        abs_cycles={c: 0 if slip else int(abst[i, ab.S_CYCLES]) for i, c in enumerate(CORNERS)},
        simulated_s=float(rec[-1, C_T]) if n else 0.0,
        wall_s=wall,
        abs_type=sc.abs_type,
        regen_enabled=bool(sc.regen_enabled),
        path_radius_m=sc.path_radius,
        path_offset_m=sc.path_offset,
        faults=tuple(_fault_report(sc, ss, fs, p_dem, ss_alloc(ss, sp, cp, p_dem), pr,
                                    trace)),
    )
    return Result(trace=trace, meta=meta, scenario=sc, prepared=pr)


def friction_utilisation(trace, pv, road, t0, every=10) -> dict:
    """Per corner, the mean of ``|Fx| / Fx_peak`` over the R13-H band (0.8 v0 -> 0.1 v0):
    the braking force the wheel made against the peak of its own curve at its load, its
    road friction and the speed at that instant (:func:`vehicle.ideal_stop.
    peak_braking_forces`); every ``every``-th trace sample.  ``None`` if the band is never
    crossed."""
    from scenarios.metrics import trace_speed
    from vehicle.ideal_stop import peak_braking_forces

    # the R13-H band on the speed over ground, as the summary's MFDD
    t, v = trace["t_s"], trace_speed(trace)
    v0 = float(np.interp(t0, t, v))
    sel = np.nonzero((t >= t0) & (v <= 0.8 * v0) & (v >= 0.1 * v0))[0][::every]
    out = {}
    tp = pv[ch.P_TYRE:]
    for i, c in enumerate(CORNERS):
        if sel.size == 0:
            out[c] = None
            continue
        # the wheel's position along the road picks its friction row, as ch.road_mu does
        s = (trace["x_m"][sel] + pv[ch.P_XW + i] * np.cos(trace["yaw_rad"][sel])
             - pv[ch.P_YW + i] * np.sin(trace["yaw_rad"][sel]))
        rows = np.maximum(np.searchsorted(road[:, 0], s, side="right") - 1, 0)
        mu = road[rows, 1 + i]
        fz, fx = trace[f"Fz_{c}_N"][sel], trace[f"Fx_{c}_N"][sel]
        peak = peak_braking_forces(np.ascontiguousarray(fz), np.ascontiguousarray(mu, float),
                                   tp, np.ascontiguousarray(v[sel]))
        ok = peak > 0.0
        out[c] = float(np.mean(np.abs(fx[ok]) / peak[ok])) if ok.any() else None
    return out
