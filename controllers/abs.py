"""ABS ECU: acceleration-threshold anti-lock logic (Bosch style), per wheel.

The ECU of the paper's Sec. 4.2 ("an acceleration threshold-based controller"): every
ECU cycle it reads the wheel angular speeds (and, optionally, a longitudinal
accelerometer), estimates the vehicle reference speed itself and returns a pressure
reference per corner for the corner's pressure controller (``controllers/pid.py``).
It never reads the true vehicle speed.

Logic
-----
Per wheel, with wheel peripheral speed ``v_w = omega * r_nom`` (``r_nom`` the car's
rolling radius, :func:`load_abs_params`), its filtered
derivative ``a_w`` and slip ``lambda = 1 - v_w / v_ref`` (docs/references.md, "ABS logic"):

=====  ==========================  ==================================================
phase  pressure reference          leaves when
=====  ==========================  ==================================================
0 OFF  driver demand (the fast     ``a_w < -a`` and ``v_ref >= v_off``: freeze the
       first application)          reference at the modelled pressure -> 1
1      hold                        ``lambda > lambda1`` -> 2 (cycle counted);
                                   ``a_w >= -a`` -> 0 in the first cycle, else 6
2      reduce (``reduce_rate``)    ``a_w >= -a`` -> 3
3      hold                        ``a_w > +A`` -> 4; after ``hold_time``:
                                   ``a_w > +a`` -> 5, ``lambda > lambda1`` -> 2
                                   (low friction: reduce again), else -> 6
4      build (``build_rate``,      ``a_w <= +A`` -> 5
       at most the first
       application's lead ahead
       of the measured pressure)
5      hold                        ``a_w <= +a`` -> 6
6      stepped re-apply            ``a_w < -a`` -> 2 at once, without waiting for
       (``reapply_step`` every     lambda1 (Bosch phase 8; a new cycle counted);
       ``reapply_period``)         reference reaches the driver demand -> 0
=====  ==========================  ==================================================

Phase numbers follow docs/references.md with its phases 5-6 merged into 5 and its phase 7
numbered 6; its phase 8 is phase 2 entered from 6.  Under control the first application
(phase 0) follows the driver's demand at a bounded gradient (``first_apply_rate``,
600 bar/s in ``controllers/params/abs.yaml``), so that the -a detection can stop it before
the slow-to-reverse actuator overshoots the lock pressure; later rises are the +A build and
the stepped re-apply, whose mean rate (``reapply_step / reapply_period``, 70 bar/s in
``abs.yaml``) is 5-10 times slower, as the Bosch description asks.

Always ``0 <= p_ref <= p_driver``: the ECU can only take pressure away from the driver.
Below ``v_off`` (reference speed) or when ``enabled`` is false every wheel is in phase 0
and ``p_ref = p_driver`` exactly.

ABS runs on each wheel independently; with ``rear_select_low`` (the Bosch standard, on in
``abs.yaml``) both rear wheels then get the lower of their two references, because the
rear axle carries the side force that keeps the car straight on a mu-split (wheel order
FL, FR, RL, RR).  On a uniform road it changes nothing.

On entering phase 1 the reference is frozen at the ECU's model of the pressure reached
(a first-order lag of ``pressure_model_lag`` on the reference it sent), not at the
driver's 150 bar demand which the actuator has not yet reached: production ECUs likewise
run a wheel-pressure model from their valve timings.

Friction-adaptive modulation (retuned on the whole ABS catalogue, issue 11)
----------------------------------------------------------------------------
With the keys of the "friction-adaptive" block of ``abs.yaml`` (all switched off in the
quarter-car rig of the tests, which checks the fixed-rate cycle above):

- the first application, and the +A build, run at most ``first_apply_lead`` ahead of the
  corner's measured pressure (the DEHB's own sensor, ``p_meas``), so a gap closure (at the
  start, or after a release that took the pads off) cannot let the reference run away and
  overshoot the lock pressure at contact;
- pressure memory: each lock stores the measured pressure ``p_lock``; reduce and re-apply
  rates are multiples of it per second (friction-scaled), the re-apply starts with a
  jump to ``reapply_jump_fraction`` of it and its rate doubles every
  ``reapply_escalation`` without a new lock (the road may have become grippier);
- a -a signal during the re-apply holds and lets the slip confirm (at low speed the
  slip's own growth trips -a); a slip of ``slip_trip_factor`` lambda1 starts a cycle
  without -a; lambda1 scales with the deceleration the car shows (the Magic Formula's
  peak slip falls with friction), never below ``slip_threshold_min``;
- -a scales with the friction the car has shown: ``decel_threshold_g`` times
  ``min(max(mu_held, floor) / full, 1)`` (``threshold_friction_floor_g``,
  ``threshold_friction_full_g``), where ``mu_held`` is the filtered deceleration in g (the
  one lambda1 reads, so with lambda1's adaptation off -a is fixed too), held at its peak
  and falling at most ``threshold_friction_decay_g_per_s``.  Every wheel acceleration is
  a tyre torque ``mu F_z r`` against the wheel's inertia, so on snow a wheel running past its peak
  decelerates by a fraction of what it does on dry, and a fixed 1.6 g ended each
  reduction while the wheel still ran deeper (the front wheels cycled to slip 0.16-0.19
  against a peak at ~0.04 on R13-H's low surface).  The hold keeps -a where it was while
  the car's deceleration dips in a release (followed at once, a rear wheel entering the
  low surface of the 40 km/h high -> low test missed its outright release and locked);
  with ``release_scales_with_friction`` the outright release's trigger
  (``release_decel_g``) and its end (``release_until_bar``) scale by the same factor, for
  the same reason: on ice no tyre dives a wheel at 20 g, and 15 bar is far above its lock
  pressure;
- the slip is computed from a low-passed wheel speed (``slip_filter_ms``: the 14-DoF wheel
  rings on its carcass at ~30 Hz at low speed);
- a wheel beyond ``deep_slip`` is dumped ``deep_reduce_factor`` times faster and kept in
  the reduction until it comes back; held there at ``p_min`` for 80 ms the floor gives way
  to ``p_min_deep_slip`` and the lock memory is halved (ice); the 80 ms count restarts only
  once the wheel is back below the trip slip or the reference leaves the floor;
- a wheel's first lock below ``first_release_outright_below_bar`` of measured pressure is
  released outright (reference 0) until the pressure is below ``release_until_fraction``
  of the lock pressure, and the lock pressure is remembered as ``first_release_fraction``
  of what was measured: no dry, wet or snow road locks a wheel that low, so the road is
  ice and the pads' contact shock (13 bar against a lock pressure of ~5 on the SUV file)
  overshot it; the reduce ramp, a multiple of that lock pressure, took ~0.2 s to empty the
  corner and the wheel stayed locked for 0.27 s;
- yaw-moment build-up delay on a split front axle (:func:`_yaw_moment_delay`), then rear
  select-low.

Vehicle reference speed
-----------------------
``ramp = v_ref_prev - slope * dt`` and
``v_ref = max(ramp, min(max_i v_w,i, base + rise * dt))``: during braking no wheel turns
faster than the car rolls, so the fastest wheel is a lower bound, and when all wheels slip
the reference falls along the ramp.  The rise is rate-limited (``ref_rise_limit_g``): a
wheel recovering from a deep slip overshoots the car's speed for a few tens of milliseconds
(tyre carcass wind-up), and a braked car cannot speed up.  ``base`` is the ramp when an
accelerometer gives it (the car's own deceleration), else the previous reference.
The ramp slope is ``-ax_meas + ref_ramp_margin`` when
an accelerometer reading is given (``ax_meas`` finite, m/s^2, negative when braking) and
``ref_ramp_decel`` otherwise (pass ``ax_meas = nan``).  The margin makes the ramp fall a
little faster than measured, so an accelerometer offset up to the margin cannot hold the
reference above the car (which the fastest-wheel rule could never correct downwards).

Known limits: under ABS no wheel returns to zero slip, so without an accelerometer (or
with a large margin) the reference sinks to the fastest wheel, i.e. below the car by the
working slip of the wheels (about 7-9 % on the quarter car of the tests; with the accelerometer
under 1.1 % above 10 m/s and under 3 % above 5 m/s).  An adaptive slope taken from the
reference's own fall rate was tried and dropped: with all wheels slipping it feeds on
itself and runs to the cap.  The max rule would follow a spinning driven wheel upwards;
traction control is outside this module.

State array
-----------
:func:`abs_init` returns ``state`` of shape ``(n_wheels + 1, N_ABS_STATE)``: one row per
wheel (in the caller's order, e.g. FL, FR, RL, RR) and a last row for the vehicle-level
estimator.

=================  ======  ==========================================================
constant           unit    meaning (wheel rows ``state[i]``)
=================  ======  ==========================================================
``S_PHASE``        --      control phase 0-6 (``PH_*`` constants)
``S_TIMER``        s       time spent in the current phase
``S_P_REF``        Pa      pressure reference sent last cycle
``S_P_EST``        Pa      ECU model of the corner pressure
``S_V_WHEEL``      m/s     wheel peripheral speed ``omega * r_nom`` last cycle
``S_ACC``          m/s^2   filtered wheel peripheral acceleration
``S_SLIP``         --      slip against the reference speed
``S_CYCLES``       --      ABS control cycles so far (entries into reduction from 1 or 6)
``S_STEP_TIMER``   s       time since the last re-apply step
=================  ======  ==========================================================

=================  ======  ==========================================================
constant           unit    meaning (estimator row ``state[-1]``)
=================  ======  ==========================================================
``E_V_REF``        m/s     vehicle reference speed estimate
``E_SLOPE``        m/s^2   ramp slope used last cycle (positive = falling)
``E_STARTED``      --      1 after the first call (speeds and filters initialised)
``E_ACTIVE_TIME``  s       time with at least one wheel under ABS control (phase > 0)
``E_AX_FILT``      m/s^2   the accelerometer reading, low-passed (``accelerometer_filter_ms``)
``E_MU_HOLD``      g       the friction the car has shown, peak-held (scales -a)
``E_GMA_TIME``     s       time since the front axle was found split (0: not split)
``E_YAW_CUT``      Pa      the split axle's lead taken back by the yaw toward the high side
``E_GMA_HI``       --      1 + the front wheel found on the high side (0: none)
=================  ======  ==========================================================

Parameters
----------
:func:`load_abs_params` reads ``controllers/params/abs.yaml`` (keys carry their units,
values and reasoning there) into a float64 array indexed by the ``AP_*`` constants, in SI
(Pa, Pa/s, s, m/s^2).  Deceleration thresholds are stored as positive magnitudes.

Example
-------
>>> import numpy as np
>>> from controllers.abs import load_abs_params, abs_init, abs_step, S_CYCLES
>>> ap = load_abs_params(wheel_radius_m=0.34)
>>> state = abs_init(ap, 4)
>>> p_ref = np.zeros(4)
>>> omega = np.full(4, 30.0 / 0.34)           # free rolling at 30 m/s
>>> p_drv = np.full(4, 50e5)
>>> for _ in range(100):
...     abs_step(state, omega, p_drv, np.nan, p_ref, ap, 0.005, p_ref, True)
>>> bool(np.all(p_ref == p_drv)), float(state[:4, S_CYCLES].sum())
(True, 0.0)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit

from dehb_io import InputError, check_keys, read_yaml, require_mapping, require_number, shown

G = 9.80665
PARAMS_DIR = Path(__file__).resolve().parent / "params"
ABS_FILE = PARAMS_DIR / "abs.yaml"

# ---- packed parameters (SI) ----------------------------------------------------------------
AP_CYCLE_TIME = 0        # s
AP_WHEEL_RADIUS = 1      # m
AP_ACC_FILTER_TAU = 2    # s
AP_DECEL_THRESHOLD = 3   # m/s^2, magnitude of -a
AP_ACCEL_THRESHOLD = 4   # m/s^2, +a
AP_ACCEL_HIGH = 5        # m/s^2, +A
AP_SLIP_THRESHOLD = 6    # lambda1
AP_REDUCE_RATE = 7       # Pa/s
AP_BUILD_RATE = 8        # Pa/s
AP_REAPPLY_STEP = 9      # Pa
AP_REAPPLY_PERIOD = 10   # s
AP_HOLD_TIME = 11        # s
AP_P_MODEL_TAU = 12      # s
AP_REF_RAMP_DECEL = 13   # m/s^2
AP_REF_RAMP_MARGIN = 14  # m/s^2
AP_V_OFF = 15            # m/s
AP_REF_RISE = 16         # m/s^2, fastest rise of the reference speed
AP_AX_FILTER_TAU = 17    # s, accelerometer low-pass
AP_P_MIN = 18            # Pa, lowest reference while a wheel is under control
AP_FIRST_RATE = 19       # Pa/s, fastest rise of the reference before the first cycle
AP_REAR_SELECT_LOW = 20  # 1: both rear wheels get the lower of their two references
AP_FIRST_LEAD = 21       # Pa, first application: reference at most this above the measured pressure
AP_REDUCE_REL = 22       # 1/s, reduce rate as a fraction of the lock pressure (0: fixed rate)
AP_DEEP_SLIP = 23        # slip beyond which the reduce runs DEEP_FACTOR times faster
AP_DEEP_FACTOR = 24
AP_JUMP_FRAC = 25        # re-apply starts at this fraction of the lock pressure (0: no jump)
AP_REAPPLY_REL = 26      # 1/s, re-apply rate as a fraction of the lock pressure (0: fixed steps)
AP_REAPPLY_ESC = 27      # s, the re-apply rate doubles after each such time without a lock
AP_SLIP_TRIP = 28        # slip threshold factor that starts a cycle without -a (0: off)
AP_SLIP_MIN = 29         # lowest friction-adapted lambda1
AP_GMA_OFFSET = 30       # Pa, yaw-moment build-up delay: high-side lead over the low side at first
AP_GMA_RATE = 31         # Pa/s, ... growing at this rate (0: no GMA)
AP_GMA_RATIO = 32        # lock-pressure ratio below which the front axle counts as split
AP_SLIP_FILTER_TAU = 33  # s, low-pass of the wheel speed the slip is computed from
AP_P_MIN_DEEP = 34       # Pa, the floor once a wheel has stayed deep in slip at p_min
AP_FIRST_LEAD_REL = 35   # first application: lead grows by this fraction of the measured pressure
AP_RELEASE_DECEL = 36    # m/s^2, a reducing wheel decelerating beyond this is released (0: off)
AP_RELEASE_UNTIL = 37    # Pa, ... the release (reference 0) lasts while p_meas is above this
AP_RELEASE_FRAC = 38     # ... and above this fraction of the wheel's lock pressure
AP_FIRST_DROP = 39       # first lock of a wheel: the reference drops to this fraction (1: off)
AP_FIRST_CONTACT = 40    # s, the corner's gap closure: from then on the first-application cap ramps
AP_DEEP_RELEASE = 41     # s deep in slip at p_min_deep before an outright release (0: never)
AP_FRIC_FLOOR = 42       # g: -a scales with the friction the car has shown down to this
AP_FRIC_FULL = 43        # g: ... and is the file's value from this friction up
AP_FRIC_DECAY = 44       # g/s: the held friction falls at most this fast
AP_REL_FRIC = 45         # 1: the outright release's trigger and end scale as -a does
AP_FIRST_OUTRIGHT = 46   # Pa: a first lock below this measured pressure is released outright
AP_YAW_GAIN = 47         # Pa/rad: split axle lead taken back per rad of yaw toward the high side
AP_YAW_DEAD = 48         # rad/s: ... counted beyond this yaw rate
N_ABS_PARAMS = 49

_DEEP_FLOOR_S = 0.08      # s deep in slip at p_min before the floor gives way to p_min_deep

# file key -> (index, factor to SI, lowest, highest) in file units
_ABS_SCHEMA: dict[str, tuple[int, float, float, float]] = {
    "cycle_time_ms": (AP_CYCLE_TIME, 1e-3, 0.5, 50.0),
    "wheel_radius_m": (AP_WHEEL_RADIUS, 1.0, 0.2, 0.6),
    "accel_filter_ms": (AP_ACC_FILTER_TAU, 1e-3, 0.0, 100.0),
    "decel_threshold_g": (AP_DECEL_THRESHOLD, G, 0.3, 10.0),
    "accel_threshold_g": (AP_ACCEL_THRESHOLD, G, 0.1, 20.0),
    "accel_high_threshold_g": (AP_ACCEL_HIGH, G, 0.5, 100.0),
    "slip_threshold": (AP_SLIP_THRESHOLD, 1.0, 0.02, 0.5),
    "reduce_rate_bar_per_s": (AP_REDUCE_RATE, 1e5, 10.0, 1e5),
    "build_rate_bar_per_s": (AP_BUILD_RATE, 1e5, 10.0, 1e5),
    "reapply_step_bar": (AP_REAPPLY_STEP, 1e5, 0.1, 100.0),
    "reapply_period_ms": (AP_REAPPLY_PERIOD, 1e-3, 0.5, 500.0),
    "hold_time_ms": (AP_HOLD_TIME, 1e-3, 0.0, 500.0),
    "pressure_model_lag_ms": (AP_P_MODEL_TAU, 1e-3, 0.0, 500.0),
    "ref_ramp_decel_g": (AP_REF_RAMP_DECEL, G, 0.1, 3.0),
    "ref_ramp_margin_g": (AP_REF_RAMP_MARGIN, G, 0.0, 1.0),
    "switch_off_speed_m_per_s": (AP_V_OFF, 1.0, 0.1, 20.0),
    "ref_rise_limit_g": (AP_REF_RISE, G, 0.01, 5.0),
    "accelerometer_filter_ms": (AP_AX_FILTER_TAU, 1e-3, 0.0, 500.0),
    "p_min_active_bar": (AP_P_MIN, 1e5, 0.0, 50.0),
    "first_apply_rate_bar_per_s": (AP_FIRST_RATE, 1e5, 10.0, 1e6),
    "rear_select_low": (AP_REAR_SELECT_LOW, 1.0, 0.0, 1.0),
    "first_apply_lead_bar": (AP_FIRST_LEAD, 1e5, 1.0, 1000.0),
    "reduce_rate_rel_per_s": (AP_REDUCE_REL, 1.0, 0.0, 100.0),
    "deep_slip": (AP_DEEP_SLIP, 1.0, 0.05, 1.0),
    "deep_reduce_factor": (AP_DEEP_FACTOR, 1.0, 1.0, 20.0),
    "reapply_jump_fraction": (AP_JUMP_FRAC, 1.0, 0.0, 1.0),
    "reapply_rate_rel_per_s": (AP_REAPPLY_REL, 1.0, 0.0, 20.0),
    "reapply_escalation_s": (AP_REAPPLY_ESC, 1.0, 0.01, 10.0),
    "slip_trip_factor": (AP_SLIP_TRIP, 1.0, 0.0, 10.0),
    "slip_threshold_min": (AP_SLIP_MIN, 1.0, 0.01, 0.5),
    "yaw_moment_delay_offset_bar": (AP_GMA_OFFSET, 1e5, 0.0, 200.0),
    "yaw_moment_delay_rate_bar_per_s": (AP_GMA_RATE, 1e5, 0.0, 5000.0),
    "split_ratio": (AP_GMA_RATIO, 1.0, 0.0, 1.0),
    "slip_filter_ms": (AP_SLIP_FILTER_TAU, 1e-3, 0.0, 100.0),
    "p_min_deep_slip_bar": (AP_P_MIN_DEEP, 1e5, 0.0, 50.0),
    "first_apply_lead_rel": (AP_FIRST_LEAD_REL, 1.0, 0.0, 10.0),
    "release_decel_g": (AP_RELEASE_DECEL, G, 0.0, 100.0),
    "release_scales_with_friction": (AP_REL_FRIC, 1.0, 0.0, 1.0),
    "release_until_bar": (AP_RELEASE_UNTIL, 1e5, 0.0, 50.0),
    "release_until_fraction": (AP_RELEASE_FRAC, 1.0, 0.0, 1.0),
    "first_release_fraction": (AP_FIRST_DROP, 1.0, 0.0, 1.0),
    "first_release_outright_below_bar": (AP_FIRST_OUTRIGHT, 1e5, 0.0, 500.0),
    "first_apply_contact_ms": (AP_FIRST_CONTACT, 1e-3, 0.0, 2000.0),
    "deep_slip_release_ms": (AP_DEEP_RELEASE, 1e-3, 0.0, 2000.0),
    "threshold_friction_floor_g": (AP_FRIC_FLOOR, 1.0, 0.02, 1.5),
    "threshold_friction_full_g": (AP_FRIC_FULL, 1.0, 0.02, 1.5),
    "threshold_friction_decay_g_per_s": (AP_FRIC_DECAY, 1.0, 0.0, 100.0),
    "yaw_moment_cut_bar_per_rad": (AP_YAW_GAIN, 1e5, 0.0, 1e6),
    "yaw_moment_cut_deadband_deg_per_s": (AP_YAW_DEAD, math.pi / 180.0, 0.0, 90.0),
}

# Why each range (abs.yaml's value and reasoning are beside it there): the range is what
# an ABS ECU could be set to, with margin, so that a typo is refused and a bold choice is not.
_ABS_WHY: dict[str, str] = {
    "cycle_time_ms": "ABS ECUs run at 5-10 ms",
    "wheel_radius_m": "the car's rolling radius, as vehicle rolling_radius_m",
    "accel_filter_ms": "0 = none; beyond 100 ms -a is seen after the wheel has locked",
    "decel_threshold_g": "-a: Bosch's 1.2-1.6 g band; below 0.3 g every normal stop trips it",
    "accel_threshold_g": "+a: ~1 g",
    "accel_high_threshold_g": "+A: 5-10 g",
    "slip_threshold": "lambda1 near the friction peak, 0.05-0.2",
    "reduce_rate_bar_per_s": "pressure dump 0.1-100 kbar/s",
    "build_rate_bar_per_s": "pressure build 0.1-100 kbar/s",
    "reapply_step_bar": "a re-apply step of 0.1-100 bar",
    "reapply_period_ms": "at least one ECU cycle, at most 0.5 s",
    "hold_time_ms": "phase-3 hold up to 0.5 s",
    "pressure_model_lag_ms": "the corner loop's lag, 20-30 ms here; 0 = none",
    "ref_ramp_decel_g": "the highest deceleration a car reaches, 1.1-1.2 g on dry road",
    "ref_ramp_margin_g": "a sensor-offset margin below 1 g",
    "switch_off_speed_m_per_s": "production systems hand over at ~2-3 m/s",
    "ref_rise_limit_g": "a braked car does not speed up: small",
    "accelerometer_filter_ms": "0 = none; beyond 0.5 s it misses the onset of a stop",
    "p_min_active_bar": "pads kept on the disc: a few bar",
    "first_apply_rate_bar_per_s": "first application 10 bar/s to 1 Mbar/s",
    "rear_select_low": "a switch: 0 or 1",
    "first_apply_lead_bar": "a lead of 1 bar to none at all (1000 bar)",
    "reduce_rate_rel_per_s": "0 = the fixed reduce rate; up to 100 lock pressures a second",
    "deep_slip": "a slip the wheel only reaches when locking, 0.05-1",
    "deep_reduce_factor": "1 = no faster dump; beyond 20 the DEHB cannot follow",
    "reapply_jump_fraction": "a fraction of the lock pressure: 0 (no memory) to 1",
    "reapply_rate_rel_per_s": "0 = the fixed staircase; up to 20 lock pressures a second",
    "reapply_escalation_s": "one ECU cycle to a whole stop",
    "slip_trip_factor": "0 = off; a multiple of lambda1",
    "slip_threshold_min": "a floor on the adapted lambda1, 0.01-0.5",
    "yaw_moment_delay_offset_bar": "0-200 bar of front pressure difference",
    "yaw_moment_delay_rate_bar_per_s": "0 = no yaw-moment delay; up to an instant build",
    "split_ratio": "a lock-pressure ratio, 0-1",
    "yaw_moment_cut_bar_per_rad": "0 = no cut; up to 10 bar per mrad of yaw",
    "yaw_moment_cut_deadband_deg_per_s": "a yaw rate of 0-90 deg/s",
    "slip_filter_ms": "0 = none; beyond 100 ms the slip lags the lock",
    "p_min_deep_slip_bar": "pads kept on the disc: a few bar or less",
    "first_apply_lead_rel": "0 = a fixed lead; up to 10 times the pressure already held",
    "release_decel_g": "0 = off; a wheel deceleration no car reaches, a few g or more",
    "release_scales_with_friction": "0 = fixed; 1 = scaled as -a is",
    "release_until_bar": "pads kept near the disc: a few bar",
    "release_until_fraction": "a fraction of the lock pressure, 0-1",
    "first_release_fraction": "a fraction of the first lock pressure; 1 = no step",
    "first_release_outright_below_bar": "a pressure, 0-500 bar; 0 = never",
    "first_apply_contact_ms": "a DEHB gap closure, 0-2 s",
    "deep_slip_release_ms": "0 = never; a few ECU cycles to a couple of seconds",
    "threshold_friction_floor_g": "a friction the car shows, 0.02-1.5 g",
    "threshold_friction_full_g": "a friction the car shows, 0.02-1.5 g (= the floor: fixed -a)",
    "threshold_friction_decay_g_per_s": "0 = never falls; up to 100 g/s (no hold)",
}
assert set(_ABS_WHY) == set(_ABS_SCHEMA)

# ---- state -----------------------------------------------------------------------------------
S_PHASE = 0
S_TIMER = 1
S_P_REF = 2
S_P_EST = 3
S_V_WHEEL = 4
S_ACC = 5
S_SLIP = 6
S_CYCLES = 7
S_STEP_TIMER = 8
S_P_LOCK = 9             # Pa, measured pressure at the last lock detection (0: none yet)
S_P_MEAS = 10            # Pa, measured corner pressure this cycle
S_V_FILT = 11            # m/s, low-passed wheel speed (the slip's)
S_RECOVERED = 12         # 1 once the wheel is back below lambda1 after a reduction
S_DEEP_T = 13            # s, time the wheel has been (nearly) locked
S_RELEASE = 14           # 1 while the wheel is being released (reference 0); 2: a first lock's
S_T_APPLY = 15           # s, time since the driver's demand rose from zero (first application)
E_V_REF = 0
E_SLOPE = 1
E_STARTED = 2
E_ACTIVE_TIME = 3
E_AX_FILT = 4            # low-passed accelerometer reading, m/s^2
E_GMA_TIME = 5           # s, time since the front axle was found split (-1: not split)
E_MU_HOLD = 6            # g, the friction the car has shown, peak-held (scales -a)
E_YAW_CUT = 7            # Pa, the split axle's lead taken back by the yaw toward the high side
E_GMA_HI = 8             # 1 + the front wheel found on the high side (0: none)
N_ABS_STATE = 16

PH_OFF = 0
PH_HOLD_DECEL = 1
PH_REDUCE = 2
PH_HOLD_RECOVER = 3
PH_BUILD = 4
PH_HOLD_STABLE = 5
PH_REAPPLY = 6

# Reference speeds below this are not divided by (slip at standstill is undefined).
_V_SLIP_FLOOR = 0.1


def load_abs_params(path: str | Path = ABS_FILE, wheel_radius_m: float | None = None
                    ) -> np.ndarray:
    """Read an ABS parameter file into a packed SI array.

    Parameters
    ----------
    path : str or Path
        YAML file with exactly the keys of ``controllers/params/abs.yaml``.
    wheel_radius_m : float, optional
        The rolling radius coded into the ECU, taken from the car's parameters (as an ECU
        gets it from its variant coding).  A file may carry ``wheel_radius_m`` only when
        no car gives one (a test rig); both at once is an error, so no second copy of the
        car's radius can drift from it.

    Returns
    -------
    numpy.ndarray
        float64 array of length ``N_ABS_PARAMS``, indexed by the ``AP_*`` constants.

    Raises
    ------
    dehb_io.InputError
        Unknown or missing key, non-number, NaN, out-of-range value, or
        ``accel_high_threshold_g`` not above ``accel_threshold_g`` (naming file and key).
    """
    data = require_mapping(read_yaml(path), path)
    required = [k for k in _ABS_SCHEMA if k != "wheel_radius_m"]
    check_keys(data, _ABS_SCHEMA, path, required=required)
    if wheel_radius_m is not None:
        if "wheel_radius_m" in data:
            raise InputError(path, "wheel_radius_m", "the ECU takes its wheel radius from the "
                             "vehicle's parameters; remove it here")
        data = {**data, "wheel_radius_m": float(wheel_radius_m)}
    elif "wheel_radius_m" not in data:
        raise InputError(path, "wheel_radius_m", "missing (no vehicle gives the ECU a radius)")
    ap = np.empty(N_ABS_PARAMS)
    for key, (idx, factor, lo, hi) in _ABS_SCHEMA.items():
        v = require_number(data[key], path, key, integer=(key == "rear_select_low"))
        if not lo <= v <= hi:
            raise InputError(path, key, f"{shown(v)} is outside {lo:g} .. {hi:g}: "
                             f"{_ABS_WHY[key]}")
        ap[idx] = v * factor
    if ap[AP_FRIC_FLOOR] > ap[AP_FRIC_FULL]:
        raise InputError(path, "threshold_friction_floor_g",
                         "must not be above threshold_friction_full_g (equal: a fixed -a)")
    if ap[AP_ACCEL_HIGH] <= ap[AP_ACCEL_THRESHOLD]:
        raise InputError(path, "accel_high_threshold_g",
                         "must be above accel_threshold_g (+A > +a)")
    return ap


@njit(cache=True)
def abs_reset(state):
    """Put every wheel in phase 0 with zero pressure and forget all history (in place).

    Parameters
    ----------
    state : ndarray, shape (n_wheels + 1, N_ABS_STATE)
    """
    state[:, :] = 0.0


@njit(cache=True)
def abs_init(ap, n_wheels):
    """A fresh ECU state for ``n_wheels`` wheels.

    Parameters
    ----------
    ap : ndarray
        Packed parameters from :func:`load_abs_params` (unused today; kept so that a
        parameter-dependent initial state does not change the signature).
    n_wheels : int

    Returns
    -------
    ndarray, shape (n_wheels + 1, N_ABS_STATE)
        Wheel rows then the estimator row (see the module docstring).
    """
    state = np.empty((n_wheels + 1, N_ABS_STATE))
    abs_reset(state)
    return state


@njit(cache=True)
def _enter(row, phase):
    row[S_PHASE] = phase
    row[S_TIMER] = 0.0


@njit(cache=True)
def _lead_cap(row, ap):
    """Highest reference a rise may ask now: the measured pressure plus ``first_apply_lead``
    and ``first_apply_lead_rel`` of it (the first application and the +A build)."""
    return row[S_P_MEAS] * (1.0 + ap[AP_FIRST_LEAD_REL]) + ap[AP_FIRST_LEAD]


@njit(cache=True)
def _lock_detected(row, p, ap):
    """A wheel starts to lock: remember the measured pressure (the friction this wheel
    has shown) and return the pressure to hold: the measured one, or without the
    friction-adaptive features the ECU's pressure model (the fixed-rate Bosch cycle)."""
    row[S_P_LOCK] = row[S_P_MEAS]
    row[S_RECOVERED] = 0.0
    return min(p, row[S_P_MEAS] if ap[AP_FIRST_LEAD] < 500e5 else row[S_P_EST])


@njit(cache=True)
def abs_step(state, omega, p_driver, ax_meas, p_meas, ap, dt_ecu, p_ref_out, enabled,
             yaw_rate=0.0):
    """One ECU cycle: wheel speeds in, pressure references out.

    Allocates nothing, so it can run inside the simulation's numba loop.

    Parameters
    ----------
    state : ndarray, shape (n_wheels + 1, N_ABS_STATE)
        ECU memory from :func:`abs_init`, updated in place.
    omega : ndarray, shape (n_wheels,)
        Wheel angular speeds [rad/s] (the wheel-speed sensors).
    p_driver : ndarray, shape (n_wheels,)
        Driver's (brake-blending) pressure demand per corner [Pa]; caps the output.
    ax_meas : float
        Longitudinal accelerometer [m/s^2], negative when braking; ``nan`` when the ECU
        has none (fixed-slope reference ramp).
    p_meas : ndarray, shape (n_wheels,)
        Corner pressures [Pa] from the DEHB's own pressure sensors.
    ap : ndarray
        Packed parameters (:func:`load_abs_params`).
    dt_ecu : float
        Time since the previous call [s]; normally ``ap[AP_CYCLE_TIME]``.
    p_ref_out : ndarray, shape (n_wheels,)
        Written with the pressure reference per corner [Pa], ``0 <= p_ref <= p_driver``.
    enabled : bool
        False: pass the driver demand through (the no-ABS car); the estimator still runs.
    yaw_rate : float
        Yaw-rate sensor [rad/s], positive turning left: on a split front axle a yaw toward
        the high side takes the yaw-moment delay's lead back (0: a car without one).
    """
    n = state.shape[0] - 1
    est = state[n]
    r_nom = ap[AP_WHEEL_RADIUS]
    dec_a = ap[AP_DECEL_THRESHOLD]
    acc_a = ap[AP_ACCEL_THRESHOLD]
    acc_A = ap[AP_ACCEL_HIGH]

    # -- wheel speeds and accelerations (differentiated sensor signal, low-passed) --
    started = est[E_STARTED] > 0.5
    v_max = 0.0
    k_f = dt_ecu / (ap[AP_ACC_FILTER_TAU] + dt_ecu)
    for i in range(n):
        v_w = omega[i] * r_nom
        if started:
            a_raw = (v_w - state[i, S_V_WHEEL]) / dt_ecu
            state[i, S_ACC] += k_f * (a_raw - state[i, S_ACC])
        state[i, S_V_WHEEL] = v_w
        # the slip's wheel speed is low-passed: at low speed the wheel rings on the tyre
        # carcass (~30 Hz, lightly damped) by +-30 % of slip without the tyre's own slip
        # moving much
        k_v = dt_ecu / (ap[AP_SLIP_FILTER_TAU] + dt_ecu) if started else 1.0
        state[i, S_V_FILT] += k_v * (v_w - state[i, S_V_FILT])
        state[i, S_P_MEAS] = p_meas[i]
        v_max = max(v_max, v_w)

    # -- vehicle reference speed: fastest wheel, falling no faster than a ramp --
    if ax_meas == ax_meas:  # finite accelerometer reading (nan != nan)
        # body pitch and wheel-hop shake the sensor: the ECU low-passes it
        k_ax = dt_ecu / (ap[AP_AX_FILTER_TAU] + dt_ecu)
        est[E_AX_FILT] += k_ax * (ax_meas - est[E_AX_FILT]) if started else 0.0
        # the ramp integrates the raw reading (integration is itself the filter): a
        # low-passed one lags the stop's onset and leaves the reference ~0.1 m/s above
        # the car for the rest of the stop, 2 % of slip at 18 km/h
        slope = -ax_meas + ap[AP_REF_RAMP_MARGIN]
    else:
        # not adaptive: see "Known limits" in the module docstring
        slope = ap[AP_REF_RAMP_DECEL]
    if started:
        # a braked car cannot speed up: a wheel spinning past the car as it recovers from
        # a deep slip (tyre carcass wind-up) may lift the reference only at a bounded rate
        ramp = est[E_V_REF] - slope * dt_ecu
        # with an accelerometer the ramp is the car's own deceleration, so a wheel above it
        # may lift the reference only slightly above the ramp; without one the ramp is a
        # fixed worst case and the fastest wheel must be able to pull the reference back up
        base = ramp if ax_meas == ax_meas else est[E_V_REF]
        est[E_V_REF] = max(ramp, min(v_max, base + ap[AP_REF_RISE] * dt_ecu))
    else:
        est[E_V_REF] = v_max
        est[E_STARTED] = 1.0
    est[E_SLOPE] = slope
    v_ref = est[E_V_REF]
    control = enabled and v_ref >= ap[AP_V_OFF]
    # lambda1 adapted to the friction the car shows (the Magic Formula's peak slip
    # shrinks with the road's friction): the filtered deceleration in g, when measured
    # (only once the ECU has been in control for a while: before, the filtered
    # deceleration still lags the stop's onset)
    mu_seen = 1.0
    if (ax_meas == ax_meas and ap[AP_SLIP_MIN] < ap[AP_SLIP_THRESHOLD]
            and est[E_ACTIVE_TIME] > 0.3):
        mu_seen = min(max(-est[E_AX_FILT] / G, 0.0), 1.0)
    lam1 = max(ap[AP_SLIP_THRESHOLD] * mu_seen, min(ap[AP_SLIP_MIN], ap[AP_SLIP_THRESHOLD]))
    # -a scaled to the friction the car has shown (module docstring): the deceleration in
    # g, held at its peak (1 until measured) and falling at most at the decay rate, never
    # below the floor (-a reads no lower); 0 in the state means not set yet, which a hold
    # that fell to 0 after a stop would otherwise be read as (the floor is above 0)
    mu_held = est[E_MU_HOLD] if est[E_MU_HOLD] > 0.0 else 1.0
    est[E_MU_HOLD] = max(mu_seen, mu_held - ap[AP_FRIC_DECAY] * dt_ecu, ap[AP_FRIC_FLOOR])
    f_mu = min(est[E_MU_HOLD] / ap[AP_FRIC_FULL], 1.0)
    dec_a *= f_mu
    f_rel = f_mu if ap[AP_REL_FRIC] > 0.0 else 1.0
    lam_trip = ap[AP_SLIP_TRIP] * lam1 if ap[AP_SLIP_TRIP] > 0.0 else 1e9

    k_p = dt_ecu / (ap[AP_P_MODEL_TAU] + dt_ecu)
    any_active = False
    for i in range(n):
        row = state[i]
        a_w = row[S_ACC]
        slip = 1.0 - row[S_V_FILT] / max(v_ref, _V_SLIP_FLOOR)
        row[S_SLIP] = slip
        row[S_TIMER] += dt_ecu
        p_drv = max(p_driver[i], 0.0)
        p = row[S_P_REF]
        ph = int(row[S_PHASE])
        p_lock = row[S_P_LOCK]

        if not control:
            ph = PH_OFF
            _enter(row, PH_OFF)

        if slip < lam1:
            row[S_RECOVERED] = 1.0
        if ph == PH_OFF:
            # the first application follows the driver at a bounded gradient, and never
            # runs further ahead of the pressure the corner has built than first_apply_lead
            # (the DEHB's gap closure would otherwise let the reference run away, and the
            # corner would jump to it at contact, far past a low-friction lock pressure)
            if control:
                # ... a cap that also ramps at first_apply_rate from the time the pads should
                # touch: a pressure sensor that does not respond must not hold the corner at
                # the lead (the supervisor tells a stuck sensor by a pressure it does not see)
                row[S_T_APPLY] = row[S_T_APPLY] + dt_ecu if p_drv > 0.0 else 0.0
                cap = max(_lead_cap(row, ap),
                          ap[AP_FIRST_RATE] * (row[S_T_APPLY] - ap[AP_FIRST_CONTACT]))
                p = min(p_drv, p + ap[AP_FIRST_RATE] * dt_ecu, cap)
            else:
                p = p_drv
            if control and (a_w < -dec_a or slip > lam_trip):
                # the actuator lags the driver's step: hold what it has actually reached
                # (with the lead limit the reference is close to it already: hold that)
                if ap[AP_FIRST_LEAD] >= 500e5:
                    p = min(p, row[S_P_EST])
                else:
                    # with the lead the reference may still be ahead of the corner: hold
                    # near what it has reached, not what it was asked
                    p = min(p, row[S_P_MEAS] + ap[AP_FIRST_LEAD])
                _enter(row, PH_HOLD_DECEL)
        elif ph == PH_HOLD_DECEL:
            if slip > lam1:
                row[S_CYCLES] += 1.0
                p = _lock_detected(row, p, ap)
                if row[S_CYCLES] == 1.0:
                    # the first lock: the first application may have overshot the road's
                    # lock pressure by any amount (ice: 2-3 times), drop at once
                    p *= ap[AP_FIRST_DROP]
                    if row[S_P_LOCK] < ap[AP_FIRST_OUTRIGHT]:
                        # a first lock at a pressure no dry, wet or snow road locks at: the
                        # pads' contact overshot ice, so dump outright, and remember the
                        # lock pressure as the drop's share of what was measured
                        row[S_RELEASE] = 2.0
                        row[S_P_LOCK] *= ap[AP_FIRST_DROP]
                _enter(row, PH_REDUCE)
            elif a_w >= -dec_a:
                # a -a transient without slip: the wheel was not locking
                _enter(row, PH_OFF if row[S_CYCLES] == 0.0 else PH_REAPPLY)
                row[S_STEP_TIMER] = 0.0
        elif ph == PH_REDUCE:
            # a wheel deep in slip keeps being released until it comes back, whatever its
            # acceleration says (on ice it re-accelerates slowly, never past -a)
            if a_w >= -dec_a and slip <= ap[AP_DEEP_SLIP]:
                _enter(row, PH_HOLD_RECOVER)
        elif ph == PH_HOLD_RECOVER:
            if a_w > acc_A:
                _enter(row, PH_BUILD)
            elif row[S_TIMER] >= ap[AP_HOLD_TIME]:
                if a_w > acc_a:
                    _enter(row, PH_HOLD_STABLE)
                elif slip > lam1:
                    # no re-acceleration within the hold time: low friction, reduce more
                    _enter(row, PH_REDUCE)
                else:
                    _enter(row, PH_REAPPLY)
                    row[S_STEP_TIMER] = ap[AP_REAPPLY_PERIOD]
        elif ph == PH_BUILD:
            if a_w <= acc_A:
                _enter(row, PH_HOLD_STABLE)
        elif ph == PH_HOLD_STABLE:
            if a_w <= acc_a:
                _enter(row, PH_REAPPLY)
                # the first step comes at once: the wheel is stable and under-braked
                row[S_STEP_TIMER] = ap[AP_REAPPLY_PERIOD]
                # pressure memory: straight back to a fraction of the lock pressure
                p = max(p, ap[AP_JUMP_FRAC] * p_lock)
        elif ph == PH_REAPPLY:
            if ((slip > lam_trip and row[S_RECOVERED] > 0.5)
                    or (a_w < -dec_a and ap[AP_REAPPLY_REL] <= 0.0)):
                # Bosch phase 8: reduce at once, without waiting for lambda1
                row[S_CYCLES] += 1.0
                p = _lock_detected(row, p, ap)
                _enter(row, PH_REDUCE)
            elif slip > lam_trip:
                # not yet back on the stable side since the last reduction: no new lock,
                # wait (and reduce more) as phase 3 does
                _enter(row, PH_HOLD_RECOVER)
            elif a_w < -dec_a:
                # with pressure memory the re-apply is near the lock pressure already: hold
                # and let the slip confirm (at low speed the slip's own growth trips -a)
                _enter(row, PH_HOLD_DECEL)
            elif p >= p_drv:
                _enter(row, PH_OFF)

        # -- pressure rates of the phase we are now in --
        ph = int(row[S_PHASE])
        if ph == PH_REDUCE:
            rate = ap[AP_REDUCE_RATE]
            if ap[AP_REDUCE_REL] > 0.0 and row[S_P_LOCK] > 0.0:
                rate = ap[AP_REDUCE_REL] * row[S_P_LOCK]
            if slip > ap[AP_DEEP_SLIP]:
                rate *= ap[AP_DEEP_FACTOR]
            p -= rate * dt_ecu
        elif ph == PH_BUILD:
            # ... never further ahead of the measured pressure than the first application's
            # lead: while the pads close the gap again after a release the wheel spins up
            # (+A) at no pressure, and the reference must not run blindly to what the
            # corner then meets at contact
            p += ap[AP_BUILD_RATE] * dt_ecu
            p = min(p, max(row[S_P_REF], _lead_cap(row, ap)))
        elif ph == PH_REAPPLY:
            if ap[AP_REAPPLY_REL] > 0.0 and row[S_P_LOCK] > 0.0:
                # a ramp scaled by the friction this wheel has shown, faster the longer the
                # wheel keeps rolling (the road may have become grippier)
                esc = 2.0 ** math.floor(row[S_TIMER] / ap[AP_REAPPLY_ESC])
                p += ap[AP_REAPPLY_REL] * row[S_P_LOCK] * esc * dt_ecu
            else:
                row[S_STEP_TIMER] += dt_ecu
                if row[S_STEP_TIMER] >= ap[AP_REAPPLY_PERIOD]:
                    p += ap[AP_REAPPLY_STEP]
                    row[S_STEP_TIMER] = 0.0
        if ph != PH_OFF:
            any_active = True

        # under control the reference never dumps below p_min: the pads stay on the disc,
        # so a re-apply does not have to close the pad-disc gap again (t_cont ~0.15 s)
        # ... unless the wheel is diving into lock: on ice p_min alone holds a locked wheel
        # (still deep in slip after 80 ms at p_min: the floor gives way)
        if slip > ap[AP_DEEP_SLIP] and p <= ap[AP_P_MIN] + 1.0:
            row[S_DEEP_T] += dt_ecu
            if row[S_DEEP_T] - dt_ecu < _DEEP_FLOOR_S <= row[S_DEEP_T]:
                # the wheel locked at well below the remembered lock pressure: the
                # friction is lower than the memory says (ice, or a high -> low change)
                row[S_P_LOCK] *= 0.5
        elif slip < lam_trip or p > ap[AP_P_MIN] + 1.0:
            # the clock restarts once the wheel has come back (below the trip slip) or the
            # reference has left the floor, not each time the slip dips under deep_slip: a
            # wheel hovering at slip 0.25-0.35 at p_min is not recovering (an SUV tyre on
            # ice sat at 3 bar for 8 s at slip 0.25-1.0 while the clock kept restarting)
            row[S_DEEP_T] = 0.0
        p_floor = 0.0
        if ph != PH_OFF:
            p_floor = ap[AP_P_MIN] if row[S_DEEP_T] < _DEEP_FLOOR_S else ap[AP_P_MIN_DEEP]
            if ap[AP_DEEP_RELEASE] > 0.0 and row[S_DEEP_T] >= _DEEP_FLOOR_S + ap[AP_DEEP_RELEASE]:
                # still deep in slip at the lower floor: on glare ice (mu 0.05, a lock
                # pressure of ~2.5 bar) 1 bar still holds the wheel near lock for seconds,
                # so it is released outright until it comes back below the trip slip
                p = 0.0
                p_floor = 0.0
        # a wheel diving into lock (a deceleration no car reaches: the road's grip has
        # dropped, or the first application overshot) is released outright: a reference of
        # 0 sends the DEHB's screw back at full speed instead of the slow approach to p_min,
        # until the measured pressure is down to release_until
        if ph == PH_REDUCE and ap[AP_RELEASE_DECEL] > 0.0 \
                and a_w < -ap[AP_RELEASE_DECEL] * f_rel:
            row[S_RELEASE] = max(row[S_RELEASE], 1.0)
        # the release ends with the reduction, or once the pressure is down to
        # release_until_fraction of the lock pressure and release_until_bar; the first
        # lock's outright release (first_release_outright_below_bar) to the fraction
        # alone: release_until_bar lies above the whole of its lock pressure
        until = ap[AP_RELEASE_FRAC] * row[S_P_LOCK]
        if row[S_RELEASE] < 1.5:
            until = max(ap[AP_RELEASE_UNTIL] * f_rel, until)
        if ph != PH_REDUCE or row[S_P_MEAS] <= until:
            row[S_RELEASE] = 0.0
        if row[S_RELEASE] > 0.5:
            p = 0.0
            p_floor = 0.0
        p = min(max(p, p_floor), p_drv)
        row[S_P_REF] = p
        row[S_P_EST] += k_p * (p - row[S_P_EST])
        p_ref_out[i] = p

    if any_active:
        est[E_ACTIVE_TIME] += dt_ecu
    if n == 4 and control:
        _yaw_moment_delay(state, est, ap, dt_ecu, p_ref_out, yaw_rate)
        # rear axle select-low (Bosch standard): the rear wheels carry the car's side
        # force, so on a mu-split both follow the wheel nearer to locking
        if ap[AP_REAR_SELECT_LOW] > 0.5:
            p_low = min(p_ref_out[2], p_ref_out[3])
            p_ref_out[2] = p_low
            p_ref_out[3] = p_low


@njit(cache=True)
def split_yaw_cut(cut, yaw_rate, hi, gain, deadband, lead, dt_ecu):
    """The part of a split front axle's yaw-moment lead [Pa] that the car's yaw has taken
    back, for both ECUs: ``cut`` grows by ``gain`` [Pa/rad] times the yaw rate [rad/s]
    toward the side found high ``hi`` (0 FL, 1 FR; a positive yaw rate turns left) beyond
    ``deadband`` [rad/s], over ``dt_ecu`` [s], and is at most the whole ``lead`` [Pa]."""
    r_hi = yaw_rate if hi == 0 else -yaw_rate
    if r_hi > deadband:
        cut += gain * (r_hi - deadband) * dt_ecu
    return min(cut, lead)


@njit(cache=True)
def _yaw_moment_delay(state, est, ap, dt_ecu, p_ref_out, yaw_rate):
    """Yaw-moment build-up delay on the front axle (wheel order FL, FR, RL, RR).

    The axle counts as split once one front wheel has locked at a pressure below
    ``split_ratio`` times what its partner carries, or both have and their lock pressures
    differ by that ratio.  From then on the high side's reference may exceed the low
    side's by ``yaw_moment_delay_offset`` plus ``yaw_moment_delay_rate`` times the time
    since: the yaw moment builds slowly enough for the driver to counter-steer (Bosch,
    "Giermomentaufbauverzoegerung"; Burckhardt, Fahrwerktechnik: Radschlupf-
    Regelsysteme, 1993), less ``yaw_moment_cut`` times the integral of the yaw rate toward
    the side found high beyond ``yaw_moment_cut_deadband`` (the yaw-rate sensor, as the
    slip ECU: without it the full split yaw moment spun the car from 100 km/h on a low side
    of 0.1 and from 120 km/h on 0.3, with the driver steering).
    """
    if ap[AP_GMA_RATE] <= 0.0:
        return
    if est[E_GMA_TIME] <= 0.0:
        l0, l1 = state[0, S_P_LOCK], state[1, S_P_LOCK]
        lo, hi = (0, 1) if (l0 > 0.0 and (l1 <= 0.0 or l0 <= l1)) else (1, 0)
        pl = state[lo, S_P_LOCK]
        if pl <= 0.0:
            return
        other = state[hi, S_P_LOCK] if state[hi, S_P_LOCK] > 0.0 else state[hi, S_P_MEAS]
        if pl > ap[AP_GMA_RATIO] * other and other > ap[AP_GMA_RATIO] * pl:
            return
        est[E_GMA_TIME] = dt_ecu
        est[E_GMA_HI] = 1.0 + hi
    else:
        est[E_GMA_TIME] += dt_ecu
    cap = ap[AP_GMA_OFFSET] + ap[AP_GMA_RATE] * est[E_GMA_TIME]
    # the car turning toward the side found high (its braking pulls that way) faster than
    # the deadband takes the lead back; the lead grows again at the GMA rate meanwhile
    hi = int(est[E_GMA_HI]) - 1
    est[E_YAW_CUT] = split_yaw_cut(est[E_YAW_CUT], yaw_rate, hi, ap[AP_YAW_GAIN],
                                   ap[AP_YAW_DEAD], cap, dt_ecu)
    if est[E_YAW_CUT] > 0.0:
        # the cap holds the side found high (with the cut at the whole lead, the two may tie)
        lo = 1 - hi
        if p_ref_out[hi] > p_ref_out[lo] + cap - est[E_YAW_CUT]:
            p_ref_out[hi] = p_ref_out[lo] + cap - est[E_YAW_CUT]
            state[hi, S_P_REF] = p_ref_out[hi]
        return
    if p_ref_out[0] > p_ref_out[1] + cap:
        p_ref_out[0] = p_ref_out[1] + cap
        state[0, S_P_REF] = p_ref_out[0]
    elif p_ref_out[1] > p_ref_out[0] + cap:
        p_ref_out[1] = p_ref_out[0] + cap
        state[1, S_P_REF] = p_ref_out[1]
