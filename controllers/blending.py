"""Series brake blending: the driver's demand goes to the traction motors first, the DEHB
corners supply the rest, corner by corner.

Every ECU cycle, from the friction-equivalent demand per corner ``p_drv`` (what the
pedal asks each corner for, after the supervisor's allocation):

1. the demanded wheel torque ``T_i = k_b,i p_i`` (the corner's brake gain) and its sum;
2. each motor's generator envelope at its wheels' speed
   (:func:`vehicle.powertrain.generator_torque_at_wheel`, faded out at low speed), all
   together within the battery's charge power, and within the motor's *blending limit*:
   the limit ramps out at ``ramp_out`` while the ABS takes pressure away at any wheel the
   motor drives, or that wheel's slip against the ECU's reference speed exceeds
   ``slip_max`` (an axle motor cannot modulate one wheel, and on low friction a
   regenerative torque the tyres cannot carry would lock them); it ramps back in at
   ``ramp_in`` once the motor's wheels have been quiet for ``hold``;
3. the motors take the demand up to that: one motor takes the whole car's demand; two
   axle motors take their axles' demand and then the other axle's remainder (front first);
   in-wheel motors their own wheel's and then the others' remainder (front first);
4. the corners supply the rest: each corner's demand less the regenerative torque on its
   own wheel, scaled so that the four friction torques sum to the demand less the motors'.
   Every braking corner keeps at least ``pad_contact_pressure`` (or its whole demand, if
   smaller), so its pads stay on the disc and a motor that ramps out hands over to the
   corner without the ~0.15 s gap closure (the ABS keeps a floor for the same reason).

Regeneration is off unless the scenario switches it on (``regen: {enabled: true}``):
then every paper stop runs exactly as without this module.

**Motor backup of a lost corner** (``lost_corner_motor_backup: 1``, whether regeneration
is on or not): once the supervisor has lost a corner whose wheel an *axle* motor drives,
that motor takes the lost wheel's share of the demand (:func:`backup_available`,
:func:`backup_step`).  Through the open differential it brakes both wheels of the axle
with equal torque, so it adds no yaw moment; the partner corner's friction demand is cut
by the motor's torque on its wheel, and the supervisor's allocation counts the motor's
force on the lost wheel (:func:`controllers.supervisor.allocate`).  Its torque is the
generator envelope at the axle's speed, faded at low speed, within the battery's charge
power (a full or cold battery that takes no charge gives no backup), and it ramps out at
``ramp_out`` when the lost wheel (no ABS acts there) slips more than ``slip_max`` or the
partner more than ``BACKUP_PARTNER_SLIP_MAX``, back in at ``ramp_in``.  Regeneration on
the other motors stops while the backup runs.  In-wheel motors are not used as a backup
(the allocation of a one-sided motor force is not done).
Parameters: ``controllers/params/blending.yaml``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from dehb_io import InputError, check_keys, read_yaml, require_mapping, require_number
from vehicle import powertrain as pw

BLENDING_FILE = Path(__file__).resolve().parent / "params" / "blending.yaml"
BP_ON, BP_RATE_OUT, BP_RATE_IN, BP_SLIP_MAX, BP_HOLD, BP_RW, BP_P_FLOOR, BP_BACKUP = range(8)
N_BP = 8
BS_LIM, BS_QUIET, BS_APPLIED = range(3)   # per motor: blending limit [N m], quiet time
N_BS = 3                                  # [s], torque applied last cycle [N m]

_SCHEMA = {
    "regen_ramp_out_Nm_per_s": (BP_RATE_OUT, 1.0, 100.0, 1e7),
    "regen_ramp_in_Nm_per_s": (BP_RATE_IN, 1.0, 10.0, 1e7),
    "regen_slip_max": (BP_SLIP_MAX, 1.0, 0.005, 0.5),
    "regen_hold_after_abs_s": (BP_HOLD, 1.0, 0.0, 5.0),
    "pad_contact_pressure_bar": (BP_P_FLOOR, 1e5, 0.0, 20.0),
    "lost_corner_motor_backup": (BP_BACKUP, 1.0, 0.0, 1.0),
}
#: a wheel that slips this much is diving into lock: the backup motor, whose torque the
#: partner wheel of its axle carries too, ramps out when the partner (under its own ABS)
#: slips beyond it. The threshold ECU's deep_slip (controllers/params/abs.yaml), 0.3: its
#: cycles on packed snow take a wheel to 0.15-0.21, and at 0.2 the backup ramped out at
#: most of them and came back at 3 kN m/s (FL lost on mu 0.3: 67 % of the intact MFDD,
#: lane 0.35 m; at 0.3: 91 %, 0.20 m). The dry fault catalogue: MFDD unchanged
BACKUP_PARTNER_SLIP_MAX = 0.3


def load_blending_params(wheel_radius_m: float, enabled: bool = True,
                         path=BLENDING_FILE) -> np.ndarray:
    """``bp`` (N_BP) from the blending file and the car's rolling radius (the ECU's slip
    estimate); ``enabled`` False packs an idle blender."""
    data = require_mapping(read_yaml(path), path)
    check_keys(data, _SCHEMA, path, required=_SCHEMA)
    bp = np.zeros(N_BP)
    for key, (idx, f, lo, hi) in _SCHEMA.items():
        bp[idx] = require_number(data[key], path, key, lo, hi) * f
    bp[BP_ON] = 1.0 if enabled else 0.0
    bp[BP_RW] = wheel_radius_m
    if bp[BP_BACKUP] not in (0.0, 1.0):
        raise InputError(path, "lost_corner_motor_backup", "must be 0 or 1")
    return bp


def blend_init() -> np.ndarray:
    bs = np.zeros((4, N_BS))
    bs[:, BS_LIM] = np.inf            # no limit until an ABS or slip event sets one
    return bs


@njit(cache=True, error_model="numpy", inline="always")
def _ramp_limit(bs, bp, m, avail, trig, dt):
    """Motor ``m``'s torque limit ``bs[m, BS_LIM]``: ramped out at ``BP_RATE_OUT`` from the
    torque it gives now while ``trig`` (a wheel of its axle in ABS or slipping), back in
    at ``BP_RATE_IN`` after ``BP_HOLD`` quiet seconds, never above ``avail``."""
    lim = min(bs[m, BS_LIM], avail)
    if trig:       # from the torque the motor gives now, not from its envelope
        lim = min(lim, bs[m, BS_APPLIED])
        bs[m, BS_LIM] = max(lim - bp[BP_RATE_OUT] * dt, 0.0)
        bs[m, BS_QUIET] = 0.0
    else:
        bs[m, BS_QUIET] += dt
        if bs[m, BS_QUIET] >= bp[BP_HOLD] and np.isfinite(bs[m, BS_LIM]):
            bs[m, BS_LIM] = lim + bp[BP_RATE_IN] * dt


@njit(cache=True, error_model="numpy")
def blend_step(bs, bp, pt, gain, p_drv, omega, v_ref, abs_act, dt, p_fric, t_regen):
    """One ECU cycle of series blending.

    ``gain`` the corners' brake gains [N m/Pa], ``p_drv`` their friction-equivalent demand
    [Pa], ``omega`` the measured wheel speeds [rad/s], ``v_ref`` the ECU's reference speed
    [m/s], ``abs_act`` 1 where the ABS took pressure away last cycle.  Writes the corners'
    friction demand ``p_fric`` [Pa] and the regenerative braking torque per wheel
    ``t_regen`` [N m, >= 0; it opposes the wheel's rotation]."""
    for i in range(4):
        t_regen[i] = 0.0
        p_fric[i] = p_drv[i]
    if bp[BP_ON] == 0.0:
        return
    n_m = int(pt[pw.PT_N_MOTORS])
    t_dem = np.zeros(4)
    floor = np.zeros(4)
    for i in range(4):
        floor[i] = min(bp[BP_P_FLOOR], p_drv[i])   # the pads stay on the disc
        t_dem[i] = gain[i] * (p_drv[i] - floor[i])
    total = t_dem.sum()
    # envelope of each motor at its wheels, faded at low speed
    avail = np.zeros(4)
    speed = np.zeros(4)
    nw = np.zeros(4)
    for i in range(4):
        m = int(pt[pw.PT_MOTOR_OF + i])
        if m >= 0:
            speed[m] += abs(omega[i])
            nw[m] += 1.0
    f_v = pw.fade(pt, v_ref)
    p_mech = 0.0
    for m in range(n_m):
        speed[m] /= nw[m]
        avail[m] = pw.generator_torque_at_wheel(pt, speed[m]) * f_v
        p_mech += avail[m] * speed[m]
    p_batt = pt[pw.PT_ETA] * p_mech
    if p_batt > pt[pw.PT_P_BATT]:
        s = pt[pw.PT_P_BATT] / p_batt
        for m in range(n_m):
            avail[m] *= s
    # blending limit: ramps out on ABS action or slip at the motor's wheels
    for m in range(n_m):
        trig = False
        for i in range(4):
            if int(pt[pw.PT_MOTOR_OF + i]) == m:
                slip = 1.0 - abs(omega[i]) * bp[BP_RW] / v_ref if v_ref > 1.0 else 0.0
                trig = trig or abs_act[i] != 0.0 or slip > bp[BP_SLIP_MAX]
        _ramp_limit(bs, bp, m, avail[m], trig, dt)
        avail[m] = min(avail[m], bs[m, BS_LIM])
    # the motors take the demand first
    t_mot = np.zeros(4)
    if n_m == 1:
        t_mot[0] = min(avail[0], total)
    else:
        own = np.zeros(4)
        for i in range(4):
            own[int(pt[pw.PT_MOTOR_OF + i])] += t_dem[i]
        for m in range(n_m):
            t_mot[m] = min(avail[m], own[m])
        rest = total - t_mot.sum()
        for m in range(n_m):          # motors are numbered front first
            if rest <= 0.0:
                break
            d = min(avail[m] - t_mot[m], rest)
            t_mot[m] += d
            rest -= d
    for m in range(n_m):
        bs[m, BS_APPLIED] = t_mot[m]
    for i in range(4):
        m = int(pt[pw.PT_MOTOR_OF + i])
        if m >= 0:
            t_regen[i] = t_mot[m] / nw[m]     # an axle motor: equal torque on both wheels
    # the corners supply the rest, in proportion to what each still lacks
    need = max(total - t_regen.sum(), 0.0)
    lack = np.zeros(4)
    for i in range(4):
        lack[i] = max(t_dem[i] - t_regen[i], 0.0)
    s_lack = lack.sum()
    for i in range(4):
        p_fric[i] = floor[i] + ((lack[i] * need / s_lack) / gain[i] if s_lack > 0.0 else 0.0)


@njit(cache=True, error_model="numpy")
def backup_available(bs, bp, pt, lost, omega, v_ref, dt, t_bk):
    """The braking torque per wheel [N m] the axle motor of lost corner ``lost`` can give
    this ECU cycle (``t_bk``; 0 where there is none, or with ``lost`` < 0): its generator
    envelope at the axle's speed, faded, within the battery's charge power and its backup
    ramp (module docstring).  Advances the ramp's state in ``bs``."""
    for i in range(4):
        t_bk[i] = 0.0
    if bp[BP_BACKUP] == 0.0 or lost < 0:
        return
    m = int(pt[pw.PT_MOTOR_OF + lost])
    if m < 0:
        return
    n = 0
    speed = 0.0
    for i in range(4):
        if int(pt[pw.PT_MOTOR_OF + i]) == m:
            n += 1
            speed += abs(omega[i])
    if n != 2:                # axle motors only
        return
    speed /= n
    avail = pw.generator_torque_at_wheel(pt, speed) * pw.fade(pt, v_ref)
    p_batt = pt[pw.PT_ETA] * avail * speed
    if p_batt > pt[pw.PT_P_BATT]:
        avail *= pt[pw.PT_P_BATT] / p_batt
    trig = False
    for i in range(4):
        if int(pt[pw.PT_MOTOR_OF + i]) == m and v_ref > 1.0:
            slip = 1.0 - abs(omega[i]) * bp[BP_RW] / v_ref
            lim = bp[BP_SLIP_MAX] if i == lost else BACKUP_PARTNER_SLIP_MAX
            trig = trig or slip > lim
    _ramp_limit(bs, bp, m, avail, trig, dt)
    avail = min(avail, bs[m, BS_LIM])
    for i in range(4):
        if int(pt[pw.PT_MOTOR_OF + i]) == m:
            t_bk[i] = avail / n


@njit(cache=True, error_model="numpy")
def backup_step(bs, bp, pt, gain, p_drv, lost, t_bk, p_fric, t_regen):
    """In place of :func:`blend_step` while corner ``lost`` is backed by its axle motor
    (``t_bk`` from :func:`backup_available`; returns False, and writes nothing, without
    a backup): the motor brakes both wheels of that axle with the lost wheel's demand
    ``gain p_drv[lost]`` (the supervisor's allocation puts the motor's share there) up to
    ``t_bk``; the partner's friction demand is cut by it, the other motors give no
    regenerative torque."""
    if lost < 0 or t_bk[lost] <= 0.0:
        return False
    m = int(pt[pw.PT_MOTOR_OF + lost])
    t_m = min(gain[lost] * p_drv[lost], t_bk[lost])
    for i in range(4):
        if int(pt[pw.PT_MOTOR_OF + i]) == m:
            t_regen[i] = t_m
            if i != lost:
                floor = min(bp[BP_P_FLOOR], p_drv[i])
                p_fric[i] = max(p_drv[i] - t_m / gain[i], floor)
            else:
                p_fric[i] = 0.0
        else:
            t_regen[i] = 0.0
            p_fric[i] = p_drv[i]
    for k in range(bs.shape[0]):
        bs[k, BS_APPLIED] = 0.0
    bs[m, BS_APPLIED] = 2.0 * t_m
    return True


def backup_note(bp, pt, lost: int, names) -> str:
    """What the motor backup adds to a lost corner's reconfiguration, for a report
    (empty without one)."""
    m = int(pt[pw.PT_MOTOR_OF + lost])
    wheels = [names[i] for i in range(4) if int(pt[pw.PT_MOTOR_OF + i]) == m]
    if bp[BP_BACKUP] == 0.0 or m < 0 or len(wheels) != 2 or pt[pw.PT_T_PEAK] <= 0.0:
        return ""
    return f"; the axle motor brakes {' and '.join(wheels)} for {names[lost]} (backup)"
