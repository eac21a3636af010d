"""Slip-control ABS: each wheel's slip held at an online estimate of its friction peak.

The ABS that brake-by-wire makes possible.  A hydraulic ABS can only dump, hold or step
pressure through valves, so it cycles around the lock limit (``controllers/abs.py``); the
DEHB corner holds any pressure it is given, so the ECU can regulate each wheel's slip
continuously (wheel-slip control on brake-by-wire actuators: Petersen, Johansen, Kalkkuhl
and Luedemann, *Wheel slip control in ABS brakes using gain scheduled constrained LQR*,
ECC 2001, on electromechanical brakes).  Same inputs and outputs as
:func:`controllers.abs.abs_step` plus the corner pressure sensors; it never reads the true
speed or the road friction.

Per ECU cycle and wheel
-----------------------
1. **Vehicle speed** ``v_ref``: the accelerometer's braking part, ``min(ax, 0)``,
   integrated from the free-rolling start (``ax`` is negative when braking), falling
   ``ref_ramp_margin`` faster than measured so that a sensor offset cannot hold it above
   the car, and never below the fastest wheel (no braked wheel turns faster than the car
   rolls).  Dropping the positive readings (the car pushed forward for a few ms by wheels
   spinning up past it) biases the estimate low when the car's acceleration swings through
   zero: on the Sedan file at LKX 1.8 on wet from 44 km/h the wheels cycle hard and the
   estimate was 3.6 % below the car after 1.5 s.  Integrating the raw reading lifts that
   stop from 0.47 to 0.63, but its estimate then ends 1.9 % above the car (recovering
   wheels lift it and nothing pulls it down), and the grid of
   ``bench/slip_abs_catalogue.py`` falls from 0.895 to 0.885 (README).  A wheel held at the
   lowest reference for ``free_rolling_time_ms`` while it moves with the car rolls free,
   and the estimate comes down to it (an estimate lifted above the car by a recovering
   wheel's overshoot would otherwise only fall with the accelerometer).  In a turn each
   wheel moves at the car's speed less the yaw rate times its lateral position (the
   yaw-rate sensor and the coded track): the lower bound takes the car speed each wheel
   implies, and each wheel's slip, its rate and the regulator's inversion (step 4) are
   taken against its own hub's speed.
2. **Tyre force from the wheel-spin equation** ``I_w domega/dt = F_x R - T_b`` with
   ``T_b = k_b p`` (the corner's pressure sensor and the brake gain the ECU is coded with):
   ``F = (k_b p + I_w domega/dt) / R`` (braking force, positive), both signals through the
   same low-pass so that they stay in phase.
3. **Friction-peak search** (extremum seeking by perturb and observe on the slip target;
   the slope of force against slip is the "extended braking stiffness" of Aguado-Rojas,
   Pasillas-Lepine and Loria, *A hybrid controller for ABS based on extended-braking-
   stiffness estimation*, IFAC-PapersOnLine 52(5), 2019; extremum seeking for ABS as in
   MathWorks' *Anti-Lock Braking Using Extremum Seeking Control* example).  The slip target
   alternates between ``lambda_c (1 + d)`` and ``lambda_c (1 - d)`` each half period; the
   mean ``ln F`` and ``ln lambda`` over the settled part of each half give the force's
   elasticity ``e = d ln F / d ln lambda`` (1 on the linear part of the curve, 0 at the
   peak, negative past it).  Each estimate averages the half just ended and the one of
   its sign before it against the half between them, so a force that drifts linearly over
   the three (the load and the speed's friction change through a stop) cancels; the first
   after a restart takes the last two halves alone.  The tyre's force follows the slip
   through its relaxation length (``sigma dkappa/dt = v (lambda - kappa)``, the car's own
   model), a lag of ``sigma / v`` that at low speed is as long as a half period: the
   ``ln lambda`` the search averages is the slip relaxed through the coded length
   (``search_relaxation_factor`` times it; the fitted tyre's, at the load the car's
   deceleration puts on the wheel), so the pair it reads lies on the steady curve.  The
   centre moves in log space, ``ln lambda_c += gain (e - e_target)``.  The elasticity is
   scale-free: it needs neither the wheel load nor the road friction, and on every
   Magic-Formula curve tried (two tyre files, mu 0.1-1.0, 3-7 kN) ``e = 0.2``
   (``elasticity_target``) sits at 95-97 % of the peak force, while the peak slip itself
   moves from 0.015 (ice) to 0.18 (dry); the distance from the peak is the loop's margin
   against the wheel's instability past it.
3b. **Friction bounds** on the centre (:func:`_friction_bounds`): the peak slip moves with
   the road's friction, the peak slip per unit of friction used much less (the brush
   model's full-sliding slip ``3 mu F_z / C_kappa``; Pacejka, *Tyre and Vehicle Dynamics*,
   3rd ed., sec. 3.2).  With that ratio of the fitted tyre coded
   (:func:`vehicle.ideal_stop.tyre_peak_slip_per_friction`) and the car's deceleration
   ``a``, a wheel that runs past twice its target caps the centre at
   ``friction_cap_factor`` times ``ratio a / g``, and on a uniform road the centre is at
   least ``friction_floor_factor`` times it: the search alone needs many dither periods
   to travel from its start to the peak of ice or of dry asphalt, which a short stop does
   not have.
4. **Slip regulation** by inverting the wheel-spin equation (feedback linearisation): with
   ``lambda = 1 - v_w / v_ref`` the wheel obeys
   ``v dlambda/dt = R (T_b - F R) / I_w - (1 - lambda) a`` (``a`` the car's deceleration),
   so the torque that makes ``dlambda/dt = u`` is
   ``T_b = F R + I_w ((1 - lambda) a + v u) / R`` with
   ``u = w_c (lambda_cmd - lambda) + w_i int(lambda_cmd - lambda) dt``, the integral
   running only while the error is within ``slip_integral_band`` of the target.  The ``F R`` term
   (the measured force of step 2) holds the pressure that balances the tyre; the feedback
   moves the slip at the same closed-loop bandwidth at every speed and on every part of
   the curve, before, at and past the peak (where a loop on the pressure alone sees the
   wheel's open-loop pole turn unstable).  The tyre's force follows the slip through its
   relaxation length (step 3), at the rate ``v / sigma``: 3.8 /s at 16 km/h on the Sedan
   file's own 1.16 m.  Where that is slower than ``relaxed_slip_lead_fraction`` of the
   loop's bandwidth, the command leads the relaxed slip to the target (a cascade, the
   outer loop at half the inner one's bandwidth):
   ``lambda_cmd + (k w_c sigma / v - 1)(lambda_cmd - kappa)``, ``kappa`` the relaxed slip,
   at most ``relaxed_slip_lead_max`` times the target.  A wheel past its command with its
   slip still rising is regulated on the slip ``slip_rate_lead_ms`` ahead (derivative
   action on the measurement, one-sided): the pressure turns round before the loop's lag
   lets it run past the peak; only once the slip one lead ahead is beyond
   ``friction_cap_slip_ratio`` times the command and the slow slip is past it, so the
   dither's steps and the carcass's ringing do not set it off.
5. **First application**: the driver's demand passes at the actuator's full rate until the
   predicted slip ``lambda + t_pred dlambda/dt`` reaches the target; then the regulator
   takes over from the pressure reached (no step). Once the pads touch, the reference leads
   the corner's measured pressure by at most ``first_apply_lead_bar`` times
   ``1 - lambda_pred / lambda_target`` (and at least one ramp step): far below the target the
   corner rises at its own pace; near it the lead, and with it the corner's speed, falls to
   one ramp step, so the corner can turn round at the hand-over. At low speed that
   hand-over comes at the pads' contact, when the wheel's deceleration spikes, with the slip
   still far below the target; until the slip (through a slower low-pass that ignores the
   tyre carcass's ringing) first reaches ``climb_until_fraction`` of the target the
   reference then climbs as ``d ln p / dt = k ln(lambda_lo / lambda)`` (scale-free on the
   linear part of the curve: :func:`_climb`), and the step-4 regulator takes over wherever
   it asks for more.
   Before any peak has been found the climb reads the slip the corner is about to give,
   ``lambda p_ref / p`` (a Smith predictor on the corner's lag), at a faster rate.
   A wheel whose slow slip stays below ``reclimb_below_fraction`` of the centre for
   ``reclimb_after_ms`` climbs again (a road that gained grip, where the inversion would
   climb the linear part as slowly as at the first application).
   A slip beyond ``release_factor`` times the target, or above
   ``release_slip_max_above_kmh`` beyond ``release_slip_max`` whatever the target, releases
   the wheel.  Below ``release_slow_slip_below_m_per_s`` a wheel that has run past its peak
   before is released on the slow slip instead (the climb's low-pass): there the carcass's
   ringing swings the kinematic slip by more than the whole target on ice, and releases on
   its crests kept the ringing going.  A release is outright (reference 0, the corner's
   fastest dump) while the corner holds more than ``release_outright_above_bar``, and so,
   with ``release_outright_on_floor``, is the regulator's own floor for a wheel past its
   command: at the first application on ice the contact shock takes the corner to ~20 bar
   before the slip reaches ``release_factor`` times the start.
   Below ``switch_off_speed`` the driver demand passes (slip is
   ill-defined near standstill).

Always ``0 <= p_ref <= p_driver``: the ECU only takes pressure away from the driver.

State array
-----------
:func:`slip_abs_init` returns ``state`` of shape ``(n_wheels + 1, N_SLIP_STATE)``: a row
per wheel (FL, FR, RL, RR) and a last row for the speed estimator.

==============  ======  =========================================================
constant        unit    meaning (wheel rows)
==============  ======  =========================================================
``S_MODE``      --      0 first application / off, 1 slip regulated
``S_LAM_C``     --      centre of the slip target (the friction-peak estimate)
``S_LAM_CMD``   --      slip target sent to the regulator (centre with dither)
``S_SLIP``      --      slip against ``v_ref``
``S_V_WHEEL``   m/s     wheel peripheral speed last cycle
``S_ACC``       m/s^2   filtered wheel peripheral acceleration
``S_P_F``       Pa      filtered corner pressure (same filter as ``S_ACC``)
``S_FORCE``     N       braking force estimate (wheel-spin equation)
``S_INT``       1/s     integral part of the commanded slip rate ``u``
``S_P_REF``     Pa      pressure reference sent last cycle
``S_DSIGN``     --      +1 / -1: half of the dither period we are in
``S_DTIME``     s       time in this half period
``S_SUM_F``     --      sum of ln F over the settled part of this half
``S_SUM_L``     --      sum of ln lambda over the same samples
``S_SUM_N``     --      number of those samples
``S_LNF_HI``,   --      means of ln F and ln lambda of the last upper and lower half
``S_LNL_HI``,           (``S_HAVE`` counts how many halves are stored, up to 3)
``S_LNF_LO``,
``S_LNL_LO``
``S_LNF_HI2``,  --      the same of the upper and lower half before those
``S_LNL_HI2``,
``S_LNF_LO2``,
``S_LNL_LO2``
``S_ELAST``     --      last elasticity estimate
``S_REACHED``   --      1 once the slip has first reached the climb's end (step 5)
``S_LAM_SLOW``  --      slip through ``climb_end_filter_ms``: what ends the climb
``S_P_OWN``     Pa      the wheel's own reference, before the rear select-low cap
``S_FREE_T``    s       time at the lowest reference moving with the car (step 1)
``S_LAM_PAST``  --      lowest centre found past the peak: the floor stays below it
``S_CAP_T``     s       time since the friction cap was set off (-1: none pending)
``S_CAP_A``     m/s^2   largest car deceleration since then
``S_LOW_T``     s       time the slow slip has been below ``reclimb_below_fraction``
``S_REL_T``     s       time the wheel has been past the release threshold
``S_LAM_RELAX`` --      slip relaxed through the coded relaxation length (step 3)
==============  ======  =========================================================

Estimator row: ``E_V_REF`` (m/s), ``E_AX_F`` (filtered accelerometer, m/s^2),
``E_STARTED``, ``E_GMA_T`` (s since the front axle was found split), ``E_TURN``,
``E_YAW_CUT`` (Pa of the split axle's lead taken back by the yaw), ``E_HI`` (1 + the
front wheel found on the high side; 0: none).

Split adhesion
--------------
Once one front wheel is regulated at a reference below ``split_ratio`` of its partner's,
the partner's reference may exceed it by ``yaw_moment_delay_offset`` plus
``yaw_moment_delay_rate`` times the time since (the yaw-moment build-up delay of the
threshold ECU, Bosch "GMA") less ``yaw_moment_cut`` times the integral of the yaw rate
toward the high side beyond ``yaw_moment_cut_deadband`` (the yaw-rate sensor: the split
was found going straight, so any yaw toward the braked side is the split's), and the rear
wheels go select-low (each capped by the
reference its partner's own slip asked last cycle, ``S_P_OWN``; the capped wheel's slip
integral waits).  The yaw-moment bound enters the regulation as the driver's demand does,
so the slip integral does not wind up against it; on a uniform road the axle is never found
split and nothing changes.  An asymmetry found with the low side on the inside of a yaw of
more than ``split_ignore_lateral_g`` (the yaw-rate sensor times the speed) is a turn's load
transfer: no yaw-moment delay there, the rear still select-low.

Parameters
----------
:func:`load_slip_abs_params` reads ``controllers/params/slip_abs.yaml`` into a float64
array (``SP_*``); :func:`code_vehicle` writes the car's data the ECU is coded with
(wheel radius and spin inertia, brake gain per corner, the fitted tyre's peak slip per
unit of friction used) into it.

Example
-------
>>> import numpy as np
>>> from controllers.slip_abs import load_slip_abs_params, code_vehicle, slip_abs_init
>>> from controllers.slip_abs import slip_abs_step
>>> sp = code_vehicle(load_slip_abs_params(), 0.336, 1.2, np.full(4, 2e-4))
>>> st = slip_abs_init(sp, 4)
>>> p_ref = np.zeros(4)
>>> omega = np.full(4, 30.0 / 0.336)
>>> for _ in range(50):        # free-rolling wheels on an ideal corner (pressure = reference)
...     slip_abs_step(st, omega, np.full(4, 50e5), 0.0, 0.0, p_ref.copy(), sp, 0.005, p_ref,
...                   True)
>>> bool(np.all(p_ref == 50e5))  # no slip: the driver's demand passes
True
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit

from controllers.abs import split_yaw_cut
from dehb_io import InputError, check_keys, read_yaml, require_mapping, require_number

G = 9.80665
PARAMS_DIR = Path(__file__).resolve().parent / "params"
SLIP_ABS_FILE = PARAMS_DIR / "slip_abs.yaml"

# ---- packed parameters (SI) ----------------------------------------------------------------
SP_CYCLE_TIME = 0        # s
SP_ACC_FILTER_TAU = 1    # s, wheel acceleration and pressure low-pass
SP_AX_FILTER_TAU = 2     # s, accelerometer low-pass (for the feed-forward only)
SP_RAMP_MARGIN = 3       # m/s^2
SP_V_OFF = 4             # m/s
SP_LAM_INIT = 5          # --
SP_LAM_MIN = 6
SP_LAM_MAX = 7
SP_DITHER = 8            # relative amplitude d
SP_HALF_MIN = 9          # s, shortest dither half period
SP_SETTLE_LEN = 10       # m: half period >= SETTLE_LEN / v
SP_SETTLE_FRAC = 11      # fraction of each half skipped before averaging
SP_E_TARGET = 12
SP_ES_GAIN = 13
SP_ES_STEP_MAX = 14      # largest |d ln lambda_c| per update
SP_W_C = 15              # 1/s, slip loop bandwidth
SP_W_I = 16              # 1/s^2, integral gain on the slip error
SP_T_PRED = 17           # s, slip prediction horizon of the first application
SP_P_MIN = 18            # Pa
SP_CLIMB_RATE = 19       # 1/s, first climb: d ln p / dt per unit ln-slip shortfall
SP_FIRST_RATE = 20       # Pa/s, fastest rise of the reference in the first application
SP_SLIP_FILTER_TAU = 21  # s, low-pass of the slip the regulator sees
SP_RELEASE = 22          # slip beyond release_factor x target: dump to p_min
SP_REF_RISE = 23         # m/s^2, fastest rise of the speed estimate above its ramp
SP_P_CONTACT = 24        # Pa, reference during the gap closure of the first application
# coded vehicle data (code_vehicle)
SP_R_W = 25              # m
SP_I_W = 26              # kg m^2
SP_KB = 27               # N m / Pa, + wheel index (4)
SP_GMA_OFFSET = 31       # Pa, yaw-moment build-up delay: high-side lead over the low side at first
SP_GMA_RATE = 32         # Pa/s, ... growing at this rate (0: no GMA)
SP_GMA_RATIO = 33        # reference ratio below which the front axle counts as split
SP_SELECT_LOW = 34       # 1: on a split axle each rear reference is capped by its partner's own
SP_OUTRIGHT_P = 35       # Pa: a release above this measured pressure is outright (reference 0)
SP_OUTRIGHT_V = 36       # m/s: ... and only above this estimated speed
SP_CLIMB_UNTIL = 37      # the climb ends when the slip first reaches this fraction of the target
SP_TURN_AY = 38          # m/s^2, lateral acceleration above which a low inner wheel is a turn
SP_CLIMB_END_TAU = 39    # s, low-pass of the slip that ends the first climb (0: the regulator's)
SP_STIFF_E = 40          # elasticity read when the slip did not follow the dither (force rose)
SP_CAP_FACTOR = 41       # friction cap: centre <= this x coded peak slip per friction x a / g
SP_CAP_TRIGGER = 42      # ... set off by a slip beyond this x the target
SP_FLOOR_FACTOR = 43     # friction floor: centre >= this x coded peak slip per friction x a / g
SP_RELEASE_MAX = 44      # a slip beyond this releases whatever the target
SP_FREE_T = 45           # s at p_min moving with the car: the wheel rolls free (speed estimate)
SP_KMU = 46              # coded: the tyre's peak slip per unit friction used, + wheel index (4)
SP_CAP_WINDOW = 54       # s: the cap reads the largest deceleration over this after its trigger
SP_RECLIMB_FRAC = 55     # slow slip below this x the centre for RECLIMB_T: the climb again
SP_RECLIMB_T = 56        # s
SP_RELMAX_V = 57         # m/s: RELEASE_MAX acts above this speed (and releases outright)
SP_YW = 58               # m, coded: wheel's lateral position (left +), + wheel index (4)
SP_REL_DEEP_T = 62       # s released and still past the threshold: the release goes outright
SP_INT_BAND = 63         # the slip integral runs only while |error| < this x the target (0: always)
SP_AUTH = 64             # the loop's least authority per unit slip, x the held pressure (0: off)
SP_W_C_MAX = 65          # 1/s, the bandwidth rises up to this to give it
SP_REL_SLOW_V = 66       # m/s, below: a wheel past its peak before releases on the slow slip
SP_INIT_PEAK = 67        # the start is at most this x the coded peak slip per friction (0: off)
SP_SIGMA = 68            # m, coded: the tyre's relaxation length at static load, + wheel (4)
SP_SIGMA_SLOPE = 72      # m per m/s^2 of deceleration, coded: its change with the load, + wheel
SP_SEARCH_RELAX = 76     # the search reads the slip relaxed through this x the coded length
SP_LEAD = 77             # the relaxed slip is led to the target at this x the slip loop's bandwidth
SP_LEAD_MAX = 78         # ... with a command at most this x the target
SP_RELEASE_DECEL = 79    # m/s^2: a wheel past its target decelerating beyond this releases (0: off)
SP_RATE_LEAD = 80        # s: a wheel diving past its command is regulated this far ahead
SP_FLOOR_DUMP = 81       # 1: the floor asked of a corner that holds more dumps outright
SP_CLIMB_PRED = 82       # 1/s: climb before any peak, on the slip x reference / pressure
SP_FIRST_LEAD = 83       # Pa: first application, the reference's lead over the corner in contact
SP_YAW_GAIN = 84         # Pa/rad: split axle lead taken back per rad of yaw toward the high side
SP_YAW_DEAD = 85         # rad/s: ... counted beyond this yaw rate
N_SLIP_PARAMS = 86

_SCHEMA: dict[str, tuple[int, float, float, float]] = {
    "cycle_time_ms": (SP_CYCLE_TIME, 1e-3, 0.5, 50.0),
    "wheel_filter_ms": (SP_ACC_FILTER_TAU, 1e-3, 0.0, 100.0),
    "accelerometer_filter_ms": (SP_AX_FILTER_TAU, 1e-3, 0.0, 500.0),
    "ref_ramp_margin_g": (SP_RAMP_MARGIN, G, 0.0, 0.1),
    "switch_off_speed_m_per_s": (SP_V_OFF, 1.0, 0.1, 20.0),
    "slip_target_initial": (SP_LAM_INIT, 1.0, 0.005, 0.5),
    "slip_target_min": (SP_LAM_MIN, 1.0, 0.001, 0.5),
    "slip_target_max": (SP_LAM_MAX, 1.0, 0.01, 0.8),
    "dither_relative": (SP_DITHER, 1.0, 0.01, 0.5),
    "dither_half_period_min_ms": (SP_HALF_MIN, 1e-3, 5.0, 1000.0),
    "dither_settle_length_m": (SP_SETTLE_LEN, 1.0, 0.0, 10.0),
    "dither_settle_fraction": (SP_SETTLE_FRAC, 1.0, 0.0, 0.9),
    "elasticity_target": (SP_E_TARGET, 1.0, -0.5, 0.9),
    "search_gain": (SP_ES_GAIN, 1.0, 0.0, 5.0),
    "search_step_max": (SP_ES_STEP_MAX, 1.0, 0.0, 1.0),
    "slip_bandwidth_rad_per_s": (SP_W_C, 1.0, 0.1, 200.0),
    "slip_integral_rate_per_s": (SP_W_I, 1.0, 0.0, 1e3),
    "slip_prediction_ms": (SP_T_PRED, 1e-3, 0.0, 200.0),
    "p_min_active_bar": (SP_P_MIN, 1e5, 0.0, 50.0),
    "slip_filter_ms": (SP_SLIP_FILTER_TAU, 1e-3, 0.0, 100.0),
    "first_apply_start_bar": (SP_P_CONTACT, 1e5, 0.0, 200.0),
    "first_apply_rate_bar_per_s": (SP_FIRST_RATE, 1e5, 10.0, 1e6),
    "ref_rise_limit_g": (SP_REF_RISE, G, 0.0, 5.0),
    "release_factor": (SP_RELEASE, 1.0, 1.2, 20.0),
    "yaw_moment_delay_offset_bar": (SP_GMA_OFFSET, 1e5, 0.0, 200.0),
    "yaw_moment_delay_rate_bar_per_s": (SP_GMA_RATE, 1e5, 0.0, 5000.0),
    "split_ratio": (SP_GMA_RATIO, 1.0, 0.0, 1.0),
    "rear_select_low": (SP_SELECT_LOW, 1.0, 0.0, 1.0),
    "release_outright_above_bar": (SP_OUTRIGHT_P, 1e5, 0.0, 200.0),
    "release_outright_above_kmh": (SP_OUTRIGHT_V, 1.0 / 3.6, 0.0, 100.0),
    "climb_rate_per_s": (SP_CLIMB_RATE, 1.0, 0.0, 200.0),
    "climb_until_fraction": (SP_CLIMB_UNTIL, 1.0, 0.1, 1.0),
    "split_ignore_lateral_g": (SP_TURN_AY, G, 0.0, 2.0),
    "climb_end_filter_ms": (SP_CLIMB_END_TAU, 1e-3, 0.0, 500.0),
    "stiff_elasticity": (SP_STIFF_E, 1.0, 0.0, 1.0),
    "friction_cap_factor": (SP_CAP_FACTOR, 1.0, 0.0, 10.0),
    "friction_cap_slip_ratio": (SP_CAP_TRIGGER, 1.0, 1.0, 20.0),
    "friction_floor_factor": (SP_FLOOR_FACTOR, 1.0, 0.0, 10.0),
    "release_slip_max": (SP_RELEASE_MAX, 1.0, 0.05, 1.0),
    "free_rolling_time_ms": (SP_FREE_T, 1e-3, 0.0, 1000.0),
    "friction_cap_window_ms": (SP_CAP_WINDOW, 1e-3, 0.0, 1000.0),
    "reclimb_below_fraction": (SP_RECLIMB_FRAC, 1.0, 0.0, 1.0),
    "reclimb_after_ms": (SP_RECLIMB_T, 1e-3, 0.0, 5000.0),
    "release_slip_max_above_kmh": (SP_RELMAX_V, 1.0 / 3.6, 0.0, 400.0),
    "release_outright_after_ms": (SP_REL_DEEP_T, 1e-3, 0.0, 5000.0),
    "slip_integral_band": (SP_INT_BAND, 1.0, 0.0, 10.0),
    "slip_authority_per_pressure": (SP_AUTH, 1.0, 0.0, 10.0),
    "slip_bandwidth_max_rad_per_s": (SP_W_C_MAX, 1.0, 0.1, 200.0),
    "release_slow_slip_below_m_per_s": (SP_REL_SLOW_V, 1.0, 0.0, 50.0),
    "slip_target_initial_peak_fraction": (SP_INIT_PEAK, 1.0, 0.0, 2.0),
    "search_relaxation_factor": (SP_SEARCH_RELAX, 1.0, 0.0, 5.0),
    "relaxed_slip_lead_fraction": (SP_LEAD, 1.0, 0.0, 1.0),
    "relaxed_slip_lead_max": (SP_LEAD_MAX, 1.0, 1.0, 5.0),
    "release_decel_g": (SP_RELEASE_DECEL, G, 0.0, 100.0),
    "slip_rate_lead_ms": (SP_RATE_LEAD, 1e-3, 0.0, 200.0),
    "release_outright_on_floor": (SP_FLOOR_DUMP, 1.0, 0.0, 1.0),
    "climb_predicted_rate_per_s": (SP_CLIMB_PRED, 1.0, 0.0, 200.0),
    "first_apply_lead_bar": (SP_FIRST_LEAD, 1e5, 0.0, 1000.0),
    "yaw_moment_cut_bar_per_rad": (SP_YAW_GAIN, 1e5, 0.0, 1e6),
    "yaw_moment_cut_deadband_deg_per_s": (SP_YAW_DEAD, math.pi / 180.0, 0.0, 90.0),
}

# ---- state ---------------------------------------------------------------------------------
S_MODE = 0
S_LAM_C = 1
S_LAM_CMD = 2
S_SLIP = 3
S_V_WHEEL = 4
S_ACC = 5
S_P_F = 6
S_FORCE = 7
S_INT = 8
S_P_REF = 9
S_DSIGN = 10
S_DTIME = 11
S_SUM_F = 12
S_SUM_L = 13
S_SUM_N = 14
S_LNF_HI = 15
S_LNL_HI = 16
S_LNF_LO = 17
S_LNL_LO = 18
S_HAVE = 19
S_ELAST = 20
S_REACHED = 21           # 1 once the slip has reached climb_until_fraction of the target
S_P_OWN = 22             # Pa, the wheel's own reference before the rear select-low
S_LNF_HI2 = 23           # the upper and lower half before those (drift-cancelling estimate)
S_LNL_HI2 = 24
S_LNF_LO2 = 25
S_LNL_LO2 = 26
S_LAM_SLOW = 27          # slip through climb_end_filter_ms (ends the first climb)
S_FREE_T = 28            # s the reference has been at p_min with the wheel moving with the car
S_LAM_PAST = 29          # lowest centre found past the peak (falling force, or a release)
S_CAP_T = 30             # s since the friction cap was set off (-1: none pending)
S_CAP_A = 31             # m/s^2, largest deceleration since then
S_LOW_T = 32             # s the slow slip has been below reclimb_below_fraction of the centre
S_REL_T = 33             # s the wheel has been past the release threshold
S_LAM_RELAX = 34         # slip relaxed through the coded relaxation length (the search reads it)
N_SLIP_STATE = 35
E_V_REF = 0
E_AX_F = 1
E_STARTED = 2
E_GMA_T = 3              # s since the front axle was found split (0: not split)
E_TURN = 4               # 1: the asymmetry was found in a turn (no yaw-moment delay)
E_YAW_CUT = 5            # Pa, the split axle lead taken back by the yaw toward the high side
E_HI = 6                 # 1 + the front wheel found on the high side (0: none)

_V_SLIP_FLOOR = 0.1      # m/s, reference speeds below this are not divided by
_CLIMB_FLOOR = 0.1      # the climb's ln-slip shortfall is capped at ln 10 (slip near or below 0)
_F_FLOOR = 1.0           # N, forces below this carry no slope information
_P_RATIO_FLOOR = 1e4     # Pa: the predicted climb's reference / pressure ratio reads both
#                          above 0.1 bar (a corner still closing its pad gap reads ~0)
_FREE_ACC = 0.5          # m/s^2: a wheel this close to the car's acceleration moves with it
_FREE_SLIP = 0.05        # ... and this close to the estimate: further below it is a wheel
#                          locked (at standstill on glare ice its acceleration is the car's
#                          0.2 m/s^2 too), not an estimate off by an overshoot's 1-2 %


def load_slip_abs_params(path: str | Path = SLIP_ABS_FILE) -> np.ndarray:
    """Read a slip-ABS parameter file into a packed SI array (vehicle data still zero:
    see :func:`code_vehicle`).

    Raises
    ------
    dehb_io.InputError
        Unknown, missing, non-number or out-of-range key; ``slip_target_min`` not below
        ``slip_target_initial`` and ``slip_target_max`` (naming file and key).
    """
    data = require_mapping(read_yaml(path), path)
    check_keys(data, _SCHEMA, path, required=_SCHEMA)
    sp = np.zeros(N_SLIP_PARAMS)
    for key, (idx, factor, lo, hi) in _SCHEMA.items():
        sp[idx] = require_number(data[key], path, key, lo, hi) * factor
    if not sp[SP_LAM_MIN] <= sp[SP_LAM_INIT] <= sp[SP_LAM_MAX]:
        raise InputError(path, "slip_target_initial",
                         "must lie between slip_target_min and slip_target_max")
    return sp


def code_vehicle(sp: np.ndarray, wheel_radius: float, wheel_inertia: float,
                 brake_gain, peak_slip_per_friction=0.0, wheel_y=0.0,
                 relaxation_length=0.0, relaxation_length_per_decel=0.0) -> np.ndarray:
    """A copy of ``sp`` with the car's data an ECU is coded with: rolling radius [m],
    wheel spin inertia [kg m^2], the brake gain of each corner [N m / Pa] and, per wheel,
    the fitted tyre's peak slip per unit of friction used (0: not coded, the friction cap
    and floor are off), the wheel's lateral position from the centre line [m, left +] and
    the tyre's relaxation length at the wheel's static load [m] with its change per m/s^2
    of the car's deceleration (the load transfer) [m s^2 / m] (0: not coded, the search
    reads the slip itself)."""
    out = np.array(sp, float)
    out[SP_R_W] = wheel_radius
    out[SP_I_W] = wheel_inertia
    out[SP_KB:SP_KB + 4] = np.asarray(brake_gain, float)
    out[SP_KMU:SP_KMU + 4] = np.broadcast_to(np.asarray(peak_slip_per_friction, float), 4)
    out[SP_YW:SP_YW + 4] = np.broadcast_to(np.asarray(wheel_y, float), 4)
    out[SP_SIGMA:SP_SIGMA + 4] = np.broadcast_to(np.asarray(relaxation_length, float), 4)
    out[SP_SIGMA_SLOPE:SP_SIGMA_SLOPE + 4] = np.broadcast_to(
        np.asarray(relaxation_length_per_decel, float), 4)
    return out


@njit(cache=True)
def slip_abs_init(sp, n_wheels):
    """A fresh ECU state (every wheel in the first application, targets at the start).

    The search starts at ``slip_target_initial``, or lower on a tyre whose coded peak slip
    per friction is low: at most ``slip_target_initial_peak_fraction`` times it, the share
    of its own dry peak the start is on the fitted Sedan file (0.08 of 0.122).  A start
    above a stiff tyre's peak (0.075 on dry for the Sedan file at LKX 1.8) sent the first
    climb past it, and below 60 km/h the stop never recovered from the dives."""
    st = np.zeros((n_wheels + 1, N_SLIP_STATE))
    for i in range(n_wheels):
        lam0 = sp[SP_LAM_INIT]
        if sp[SP_INIT_PEAK] > 0.0 and sp[SP_KMU + i] > 0.0:
            lam0 = max(min(lam0, sp[SP_INIT_PEAK] * sp[SP_KMU + i]), sp[SP_LAM_MIN])
        st[i, S_LAM_C] = lam0
        st[i, S_LAM_CMD] = lam0
        st[i, S_DSIGN] = 1.0
        st[i, S_ELAST] = 1.0     # the linear part of the curve until measured
        st[i, S_LAM_PAST] = sp[SP_LAM_MAX]
        st[i, S_CAP_T] = -1.0
    return st


@njit(cache=True)
def _search_update(row, sp, upper, three):
    """Elasticity of the force from the last three halves; move the centre.

    The half just ended (``upper``: an upper one) and the one of its sign before it are
    averaged against the lower (upper) half between them: a force drifting linearly over
    the three (the load, the speed's friction, the car's deceleration) cancels.  When the
    slip moved less than half the dither but the force still rose with it, the wheel is on
    a stiff stable side the regulator cannot move the slip along (``stiff_elasticity``)."""
    if not three:
        lnf_hi, lnl_hi = row[S_LNF_HI], row[S_LNL_HI]
        lnf_lo, lnl_lo = row[S_LNF_LO], row[S_LNL_LO]
    elif upper:
        lnf_hi = 0.5 * (row[S_LNF_HI] + row[S_LNF_HI2])
        lnl_hi = 0.5 * (row[S_LNL_HI] + row[S_LNL_HI2])
        lnf_lo, lnl_lo = row[S_LNF_LO], row[S_LNL_LO]
    else:
        lnf_lo = 0.5 * (row[S_LNF_LO] + row[S_LNF_LO2])
        lnl_lo = 0.5 * (row[S_LNL_LO] + row[S_LNL_LO2])
        lnf_hi, lnl_hi = row[S_LNF_HI], row[S_LNL_HI]
    dl = lnl_hi - lnl_lo
    # the regulator must have moved the slip by a good part of the dither for the
    # difference to be a slope and not noise
    if dl < 0.5 * sp[SP_DITHER]:
        if sp[SP_STIFF_E] <= 0.0 or dl <= 0.0 or (lnf_hi - lnf_lo) <= 0.0:
            return
        # the slip did not follow the dither but the force rose with it: the stiff stable
        # side of a stiff tyre, where the slip the regulator moves (I_w v w_c / R of brake
        # torque per unit slip error) is small against the tyre's R dF/dlambda, so the
        # slope cannot be read; the search moves up as on an elasticity of stiff_elasticity
        e = sp[SP_STIFF_E]
    else:
        e = (lnf_hi - lnf_lo) / dl
    row[S_ELAST] = e
    if e < 0.0:
        row[S_LAM_PAST] = min(row[S_LAM_PAST], row[S_LAM_C])
    step = sp[SP_ES_GAIN] * (e - sp[SP_E_TARGET])
    step = min(max(step, -sp[SP_ES_STEP_MAX]), sp[SP_ES_STEP_MAX])
    lam = row[S_LAM_C] * math.exp(step)
    row[S_LAM_C] = min(max(lam, sp[SP_LAM_MIN]), sp[SP_LAM_MAX])


@njit(cache=True)
def _friction_bounds(row, k_mu, lam, decel, split_found, sp, dt_ecu):
    """Bound the friction-peak estimate by the friction the car shows (step 3b).

    ``k_mu`` is the fitted tyre's peak slip per unit of friction used (coded,
    :func:`code_vehicle`): on a Magic-Formula curve the peak slip moves with the road's
    friction (0.015 on ice, 0.13 on dry for the Sedan file) while their ratio moves by a
    fifth, so ``k_mu a / g`` (``a`` the car's deceleration, the friction the four wheels
    use) estimates the slip of the road's peak.

    - **Cap**: a slip beyond ``friction_cap_slip_ratio`` times the target shows the centre
      above the road's peak (the first lock on ice, a road that lost its grip).  Once the
      car's deceleration has settled (the largest over ``friction_cap_window_ms``), the
      centre is capped at ``friction_cap_factor k_mu a / g``, and the search's stored halves
      are dropped (they belong to the old centre).
    - **Floor**: on a uniform road and with the wheel not running away, the centre is at
      least ``friction_floor_factor k_mu a / g``: at low speed the search has only a few
      dither periods in the whole stop (from 30 km/h on dry the centre stayed at its start,
      0.08, against a peak at 0.13).  The floor stays below the lowest centre at which the
      wheel was found past its peak (``S_LAM_PAST``: the search read a falling force, or
      the wheel ran to a release), so on a tyre whose peak lies lower than the coded ratio
      says, the floor gives way to the search."""
    if k_mu <= 0.0:
        return
    if sp[SP_CAP_FACTOR] > 0.0 and row[S_CAP_T] < 0.0 \
            and lam > sp[SP_CAP_TRIGGER] * row[S_LAM_CMD]:
        row[S_CAP_T] = 0.0
        row[S_CAP_A] = decel
    if row[S_CAP_T] >= 0.0:
        row[S_CAP_A] = max(row[S_CAP_A], decel)
        if row[S_CAP_T] < sp[SP_CAP_WINDOW]:
            row[S_CAP_T] += dt_ecu
            return
        cap = max(sp[SP_CAP_FACTOR] * k_mu * row[S_CAP_A] / G, sp[SP_LAM_MIN])
        if cap < row[S_LAM_C]:
            row[S_LAM_C] = cap
            row[S_HAVE] = 0.0
        row[S_CAP_T] = -1.0
        return
    if sp[SP_FLOOR_FACTOR] > 0.0 and not split_found \
            and lam <= sp[SP_CAP_TRIGGER] * row[S_LAM_CMD]:
        floor = min(sp[SP_FLOOR_FACTOR] * k_mu * decel / G,
                    row[S_LAM_PAST] / (1.0 + sp[SP_DITHER]))
        row[S_LAM_C] = min(max(row[S_LAM_C], floor), sp[SP_LAM_MAX])


@njit(cache=True)
def _climb(row, lam, sp, dt_ecu):
    """Reference of the first climb up the curve (step 5), or 0 once it is over.

    Until the wheel's slip first reaches ``climb_until_fraction`` of the target, the
    reference rises from its own last value as ``d ln p / dt = k ln(lambda_lo / lambda)``.
    On the linear part of the curve the force, so the pressure, is proportional to the slip
    at a given load and friction, so in log terms the slip follows the pressure one for one
    and this loop converges at the rate ``k`` whatever the road, the load and the speed.  It
    integrates the ECU's own reference, not the measured pressure, so the corner's lag only
    delays it.  The inversion of step 4 cannot climb there: it leads the measured pressure by
    ``I_w v u / (R k_b)``, about 1 bar at 30 km/h, which the corner's ~25 ms lag turns into a
    ~40 bar/s rise with the slip at a third of the target.  Past the first arrival the
    inversion alone regulates (a climb after each release made ice and snow cycle).

    The end is judged on the slip through a slower low-pass (``climb_end_filter_ms``,
    ``S_LAM_SLOW``) than the regulator's: below ~30 km/h the wheel rings on the tyre
    carcass at ~28 Hz right after the pads touch, by +-0.15 of kinematic slip at 15 km/h
    while the tyre's own slip is 0.02, and a crest of that ringing ended the climb at
    contact.  While the regulator's slip is past the end the climb gives way (returns 0)
    without ending, so it never holds the reference up over a wheel that is locking.

    The first climb, before the wheel has been found past any peak, reads the slip the
    corner is about to give (``climb_predicted_rate_per_s``, 0: off): the slip scaled by the
    ECU's last reference over the measured pressure, ``lambda p_ref / p`` (both through the
    same 10 ms low-pass as the slip, so in phase).  On the linear part the slip is
    proportional to the pressure, so this is the slip the corner will give once it holds its
    reference, and the loop's largest lag, the corner's own (~25 ms), drops out of it: a
    Smith predictor (O. J. M. Smith, *Closer control of loops with dead time*, Chem. Eng.
    Progress 53(5), 1957) with the model "slip proportional to pressure".  Without the lag
    the climb may run faster (``d ln p / dt = k' ln(lambda_lo / lambda_pred)``; a
    prediction past ``lambda_lo`` brings the reference down).  Near the peak the slip grows
    faster than the pressure and the prediction reads low, so the rate stays bounded; after
    a wheel's first run past its peak the reclimbs keep the plain climb at
    ``climb_rate_per_s``, on a road whose peak the wheel has shown to lie lower."""
    lam_lo = row[S_LAM_C] * sp[SP_CLIMB_UNTIL]
    if (row[S_LAM_SLOW] if sp[SP_CLIMB_END_TAU] > 0.0 else lam) >= lam_lo:
        row[S_REACHED] = 1.0
    if row[S_REACHED] > 0.5 or sp[SP_CLIMB_RATE] <= 0.0 or lam >= lam_lo:
        return 0.0
    lam_c = lam
    k = sp[SP_CLIMB_RATE]
    if sp[SP_CLIMB_PRED] > 0.0 and row[S_LAM_PAST] >= sp[SP_LAM_MAX]:
        p_floor = max(sp[SP_P_MIN], _P_RATIO_FLOOR)
        lam_c = lam * max(row[S_P_REF], p_floor) / max(row[S_P_F], p_floor)
        k = sp[SP_CLIMB_PRED]
    g = min(math.log(lam_lo / max(lam_c, _CLIMB_FLOOR * lam_lo)), -math.log(_CLIMB_FLOOR))
    g = max(g, math.log(_CLIMB_FLOOR))
    return max(row[S_P_REF], sp[SP_P_MIN]) * math.exp(k * g * dt_ecu)


@njit(cache=True)
def _regulate(row, lam, v, decel, p_drv, kb, r, iw, sp, dt_ecu, sigma=0.0, lam_dot=0.0):
    """Pressure reference that makes the wheel slip follow ``S_LAM_CMD`` (step 4).

    ``T_b = F R + I_w ((1 - lambda) a + v u) / R`` with the measured tyre force ``F`` and
    ``u = w_c e + w_i int(e) dt``, ``e = lambda_cmd - lambda``: then ``dlambda/dt = u``
    whatever the tyre curve's slope, before, at and past its peak, so the loop keeps one
    bandwidth on ice and on dry asphalt.  The integral takes out what the coded brake
    gain, the radius and the filters get wrong; it stops (anti-windup) while the output
    is at a bound, and while the error is beyond ``slip_integral_band`` times the target
    (conditional integration): a wheel running past its peak is the loop's transient, not
    a bias, and the integral it wound up took ~0.5 s to unwind with the slip held below
    the target.

    The loop's authority, the pressure it asks beyond the measured one per unit slip error,
    is ``I_w v w_c / (R k_b)``: it falls with the speed, and at 5 m/s on the front corner it
    is ~11 bar per unit slip against 55 bar held.  The bandwidth ``w_c`` rises (up to
    ``slip_bandwidth_max_rad_per_s``) so that the authority is at least
    ``slip_authority_per_pressure`` times the held pressure: on the linear part of the curve
    the pressure that moves the slip by a share of itself is that share of the held
    pressure, and a load change (the rear's in the pitch transient) asks a change in
    proportion to it too, so the loop answers both alike at every pressure and speed.

    With the tyre's coded relaxation length ``sigma`` [m] (0: none) the command leads the
    relaxed slip ``S_LAM_RELAX``, which the tyre's force follows at ``v / sigma``, to the
    target at ``relaxed_slip_lead_fraction`` of ``w_c`` (an outer loop at half the inner
    one's bandwidth is damped at ~0.7):
    ``lambda_cmd + (k w_c sigma / v - 1)(lambda_cmd - kappa)``, where that factor is
    positive, between the target and ``relaxed_slip_lead_max`` times it.

    A wheel diving past its command (``lam_dot`` > 0, the slip rate from the filtered wheel
    acceleration; the slow slip ``S_LAM_SLOW`` past the command; ``lambda + t_lead
    dlambda/dt`` beyond ``friction_cap_slip_ratio`` times it) is regulated on
    ``lambda + t_lead dlambda/dt``
    (``slip_rate_lead_ms``): ``u = w_c (e - t_lead dlambda/dt) + int``.  The inversion
    cancels the tyre force with the corner's ~25 ms and the filters' ~20 ms of lag, and
    past the peak of a steep curve the wheel's open-loop pole ``-dF/dlambda R^2 / (I_w v)``
    (~24 /s for the SUV file on snow at 8 m/s) outruns it: the slip ran from the target to
    0.3-0.4 in 60-80 ms, a release, and 0.3-0.5 s to rebuild.  Acting on every rising
    slip past the command, it slowed the dither's steps (the search's centre climbed past
    the peak) and the carcass's ringing set it off at 15 km/h.  0: off."""
    w_c = sp[SP_W_C]
    if sp[SP_AUTH] > 0.0:
        w_c = min(max(w_c, sp[SP_AUTH] * row[S_P_F] * kb * r / (iw * v)),
                  max(sp[SP_W_C_MAX], w_c))
    cmd = row[S_LAM_CMD]
    lead = sp[SP_LEAD] * w_c * sigma / v - 1.0
    if sigma > 0.0 and lead > 0.0:
        cmd = min(max(cmd + lead * (cmd - row[S_LAM_RELAX]), cmd), sp[SP_LEAD_MAX] * cmd)
    err = cmd - lam
    # a wheel diving past its command (its slow slip past it, its slip rising and one lead
    # ahead beyond friction_cap_slip_ratio x the command) is regulated on the slip one lead
    # ahead, lambda + t_lead dlambda/dt, so the pressure turns round before the corner's lag
    # lets it run past its peak (derivative action on the measurement).  Not on the
    # dither's steps (the search reads them), the carcass's ringing (the slow slip) or a
    # wheel coming back
    t_lead = sp[SP_RATE_LEAD]
    dive = 0.0
    if t_lead > 0.0 and lam_dot > 0.0 and row[S_LAM_SLOW] > cmd \
            and lam + t_lead * lam_dot > sp[SP_CAP_TRIGGER] * cmd:
        dive = lam_dot
    u = w_c * (err - t_lead * dive) + row[S_INT]
    t_b = row[S_FORCE] * r + iw * ((1.0 - lam) * decel + v * u) / r
    p_raw = t_b / kb
    past_max = lam > sp[SP_RELEASE_MAX] and v > sp[SP_RELMAX_V]
    # a wheel past its target diving faster than any tyre on the road it had could make
    # it: that road has lost its grip (high -> low), release now, not when the slip
    # reaches release_slip_max (the threshold ECU's release_decel_g, the same reasoning)
    if sp[SP_RELEASE_DECEL] > 0.0 and v > sp[SP_RELMAX_V] and lam > row[S_LAM_CMD] \
            and -row[S_ACC] > sp[SP_RELEASE_DECEL]:
        past_max = True
    # at low speed the release reads the slow slip (climb_end_filter_ms): below ~15 km/h
    # the wheel rings on its tyre carcass at ~30 Hz by +-0.1 of kinematic slip (SUV tyre on
    # ice at 3 m/s, the targets ~0.006), every crest passed release_factor x target, and each
    # release to p_min excited the ringing again, a limit cycle that braked at 0.2-0.6 m/s^2
    # for 3.7 s.  Not at a wheel's first lock (no peak found yet): a stop that starts slow
    # still releases at once
    lam_rel = lam
    if v < sp[SP_REL_SLOW_V] and row[S_LAM_PAST] < sp[SP_LAM_MAX]:
        lam_rel = row[S_LAM_SLOW]
    # a dump is outright (a reference of 0, which the corner dumps at its fastest:
    # controllers/pid.py) while the corner holds a high pressure and the car is fast
    outright = v > sp[SP_OUTRIGHT_V] and row[S_P_F] > sp[SP_OUTRIGHT_P]
    if lam_rel > sp[SP_RELEASE] * row[S_LAM_CMD] or past_max:
        # far past the target the wheel is locking: dump to the floor, outright where it
        # can (slip_abs.yaml).  The wheel ran past its peak at this centre: the friction
        # floor stays below it from now on
        row[S_LAM_PAST] = min(row[S_LAM_PAST], row[S_LAM_C])
        row[S_REL_T] += dt_ecu
        if outright:
            return 0.0
        # still past the threshold after release_outright_after at p_min and not spinning
        # up: the pads' drag at p_min is most of what the tyre gives to spin the wheel up
        # (glare ice), so off
        if sp[SP_REL_DEEP_T] > 0.0 and row[S_REL_T] > sp[SP_REL_DEEP_T] \
                and row[S_ACC] + decel < _FREE_ACC:
            return 0.0
        p_raw = sp[SP_P_MIN]
    else:
        row[S_REL_T] = 0.0
        # the inversion asks the floor of a corner that still holds more than the outright
        # release's pressure, for a wheel past its command: the same intent as the release,
        # so the same dump (at the first application on ice the contact shock takes the
        # corner to ~20 bar, and release_factor x the start is reached only once it fell)
        if outright and sp[SP_FLOOR_DUMP] > 0.5 and p_raw <= sp[SP_P_MIN] \
                and lam > row[S_LAM_CMD]:
            return 0.0
    p = min(max(p_raw, sp[SP_P_MIN]), p_drv)
    p_climb = _climb(row, lam, sp, dt_ecu)
    if p_climb > p:
        # the integral waits while the climb leads (it would wind up against the lag)
        return min(p_climb, p_drv)
    if (p_raw < p_drv or err < 0.0) and (p_raw > sp[SP_P_MIN] or err > 0.0) and (
            sp[SP_INT_BAND] <= 0.0 or abs(err) < sp[SP_INT_BAND] * row[S_LAM_CMD]):
        row[S_INT] += sp[SP_W_I] * err * dt_ecu
    return p


@njit(cache=True)
def slip_abs_step(state, omega, p_driver, ax_meas, yaw_rate, p_meas, sp, dt_ecu, p_ref_out,
                  enabled):
    """One ECU cycle: wheel speeds, accelerometer, yaw-rate sensor and corner pressures in,
    references out.

    Allocates nothing (runs inside the simulation's numba loop).

    Parameters
    ----------
    state : ndarray, shape (n_wheels + 1, N_SLIP_STATE)
        From :func:`slip_abs_init`, updated in place.
    omega : ndarray, shape (n_wheels,)
        Wheel angular speeds [rad/s].
    p_driver : ndarray, shape (n_wheels,)
        Driver's pressure demand per corner [Pa]; caps the output.
    ax_meas : float
        Longitudinal accelerometer [m/s^2], negative when braking (required).
    yaw_rate : float
        Yaw-rate sensor [rad/s], positive turning left: tells a turn from a split road.
    p_meas : ndarray, shape (n_wheels,)
        Corner pressure sensors [Pa].
    sp : ndarray
        :func:`load_slip_abs_params` then :func:`code_vehicle`.
    dt_ecu : float
        Time since the previous call [s].
    p_ref_out : ndarray, shape (n_wheels,)
        Written with the pressure reference per corner [Pa].
    enabled : bool
        False: pass the driver demand through; the estimators still run.
    """
    n = state.shape[0] - 1
    est = state[n]
    r = sp[SP_R_W]
    iw = sp[SP_I_W]
    started = est[E_STARTED] > 0.5
    k_w = dt_ecu / (sp[SP_ACC_FILTER_TAU] + dt_ecu)
    v_max = 0.0
    v_free = np.inf
    for i in range(n):
        row = state[i]
        v_w = omega[i] * r
        if started:
            a_raw = (v_w - row[S_V_WHEEL]) / dt_ecu
            row[S_ACC] += k_w * (a_raw - row[S_ACC])
            row[S_P_F] += k_w * (p_meas[i] - row[S_P_F])
        else:
            row[S_P_F] = p_meas[i]
        row[S_V_WHEEL] = v_w
        # the car's speed this wheel implies: in a turn a wheel rolls at the car's speed
        # less the yaw rate times its lateral position (the yaw-rate sensor, the coded
        # track)
        v_car = v_w + yaw_rate * sp[SP_YW + i]
        v_max = max(v_max, v_car)
        if sp[SP_FREE_T] > 0.0 and row[S_FREE_T] >= sp[SP_FREE_T]:
            v_free = min(v_free, v_car)
        # wheel-spin equation: braking force = (T_b + I_w domega/dt) / R
        row[S_FORCE] = (sp[SP_KB + i] * row[S_P_F] + iw * row[S_ACC] / r) / r

    # -- vehicle speed: integrated accelerometer, never below the fastest wheel --
    if started:
        k_ax = dt_ecu / (sp[SP_AX_FILTER_TAU] + dt_ecu)
        est[E_AX_F] += k_ax * (ax_meas - est[E_AX_F])
        # the braking part only (module docstring, step 1: a known low bias where the car's
        # acceleration swings through zero)
        ramp = est[E_V_REF] + (min(ax_meas, 0.0) - sp[SP_RAMP_MARGIN]) * dt_ecu
        # a wheel spinning up after a deep slip overshoots the car for tens of ms (carcass
        # wind-up): it may lift the estimate above the ramp only at a bounded rate
        est[E_V_REF] = max(ramp, min(v_max, ramp + sp[SP_REF_RISE] * dt_ecu))
        # a wheel held at the lowest reference for free_rolling_time, its acceleration the
        # car's and its slip under 5 % all along (not spinning up from a slip, not locked),
        # rolls free with the car: the estimate comes down to the car speed it implies.  An
        # estimate left above the car (a recovering wheel's overshoot lifts it, and it then
        # falls only with the accelerometer) makes every slip look too large; on ice, where
        # the targets are ~0.01, 1.5 % too high held the wheels released for seconds
        est[E_V_REF] = min(est[E_V_REF], v_free)
    else:
        est[E_V_REF] = v_max
        est[E_AX_F] = ax_meas
        est[E_STARTED] = 1.0
    v = est[E_V_REF]
    v_div = max(v, _V_SLIP_FLOOR)
    decel = max(-est[E_AX_F], 0.0)
    control = enabled and v >= sp[SP_V_OFF]
    half = max(sp[SP_HALF_MIN], sp[SP_SETTLE_LEN] / v_div)
    k_s = dt_ecu / (sp[SP_SLIP_FILTER_TAU] + dt_ecu)
    k_end = dt_ecu / (sp[SP_CLIMB_END_TAU] + dt_ecu)

    # -- yaw-moment build-up delay on a split front axle (FL, FR): once one front wheel is
    # regulated at a reference below split_ratio of its partner's, the partner's reference
    # may exceed it by the offset plus the rate times the time since (Bosch GMA, as the
    # threshold ECU): the high side's pressure, and the yaw moment, build up slowly
    # enough for the driver to counter-steer.  The bound enters the regulation as the
    # driver's demand does, so its integral does not wind up against it.
    gma_cap = np.inf
    gma_side = -1
    split_found = False
    if n == 4 and control and sp[SP_GMA_RATE] > 0.0:
        p0, p1 = state[0, S_P_REF], state[1, S_P_REF]
        lo = 0 if p0 <= p1 else 1
        p_lo, p_hi = min(p0, p1), max(p0, p1)
        # in a turn the inner front wheel carries less load, so its reference is the lower
        # one without any split road: a low side on the inside of a yaw whose lateral
        # acceleration v r exceeds split_ignore_lateral_g is a turn (on a split road the car
        # yaws toward the high side, so the low side is the outer one).  A turn gets no
        # yaw-moment delay; the rear still goes select-low
        inner = 0 if yaw_rate > 0.0 else 1
        turning = lo == inner and abs(v * yaw_rate) > sp[SP_TURN_AY]
        if est[E_GMA_T] <= 0.0 and state[lo, S_MODE] > 0.5 and p_lo < sp[SP_GMA_RATIO] * p_hi:
            est[E_GMA_T] = dt_ecu
            est[E_TURN] = 1.0 if turning else 0.0
            est[E_HI] = 2.0 - lo
        elif est[E_GMA_T] > 0.0:
            est[E_GMA_T] += dt_ecu
        if est[E_GMA_T] > 0.0:
            split_found = True
        if est[E_GMA_T] > 0.0 and est[E_TURN] < 0.5:
            gma_side = 1 - lo
            # the car turning toward the side found high faster than the deadband, on a
            # road the ECU found split while going straight, takes the lead back: the
            # integral of that yaw rate times yaw_moment_cut (an integral action on the yaw
            # rate; the lead grows again at the GMA rate once the yaw is within the band).
            # While a cut holds, the cap stays on the side found high: with the cut at the
            # whole lead the two references may tie
            hi = int(est[E_HI]) - 1
            est[E_YAW_CUT] = split_yaw_cut(est[E_YAW_CUT], yaw_rate, hi, sp[SP_YAW_GAIN],
                                           sp[SP_YAW_DEAD],
                                           sp[SP_GMA_OFFSET] + sp[SP_GMA_RATE] * est[E_GMA_T],
                                           dt_ecu)
            if est[E_YAW_CUT] > 0.0:
                gma_side = hi
                p_lo = state[1 - hi, S_P_REF]
            gma_cap = p_lo + sp[SP_GMA_OFFSET] + sp[SP_GMA_RATE] * est[E_GMA_T] \
                - est[E_YAW_CUT]
            # on a split axle the pressures build under the yaw-moment delay, not the
            # first climb (step 5), whose fast rise on the high side the driver must catch
            for j in range(n):
                state[j, S_REACHED] = 1.0

    for i in range(n):
        row = state[i]
        # slip against the speed this wheel's hub moves at (less the yaw rate times its
        # lateral position: in a turn the inner wheels roll slower than the car)
        v_hub = max(v_div - yaw_rate * sp[SP_YW + i], _V_SLIP_FLOOR)
        lam_raw = 1.0 - row[S_V_WHEEL] / v_hub
        lam_dot = -(row[S_ACC] + (1.0 - lam_raw) * decel) / v_hub
        # the regulator sees the slip through a low-pass: the wheel speed rings with the
        # tyre carcass (wheel inertia on the carcass spring) faster than the loop can act
        row[S_SLIP] += k_s * (lam_raw - row[S_SLIP])
        row[S_LAM_SLOW] += k_end * (lam_raw - row[S_LAM_SLOW])
        lam = row[S_SLIP]
        # the slip the tyre has relaxed to: its force follows the wheel's slip through
        # sigma / v (the carcass's relaxation length, coded at the load this deceleration
        # puts on the wheel), so the search reads the force against it (step 3)
        sigma = sp[SP_SEARCH_RELAX] * (sp[SP_SIGMA + i] + sp[SP_SIGMA_SLOPE + i] * decel)
        if sigma > 0.0:
            row[S_LAM_RELAX] += (1.0 - math.exp(-v_hub * dt_ecu / sigma)) \
                * (lam - row[S_LAM_RELAX])
        else:
            row[S_LAM_RELAX] = lam
        p_drv = max(p_driver[i], 0.0)
        if i == gma_side:
            p_drv = min(p_drv, gma_cap)
        cap = np.inf
        if n == 4 and i >= 2 and split_found and sp[SP_SELECT_LOW] > 0.5 \
                and state[5 - i, S_MODE] > 0.5:
            # rear select-low once the front axle is found split: no rear reference above
            # the one its partner's own slip asked for (the rear wheels hold the car's side
            # force).  The partner's own reference, not the one it was sent: capping each
            # by the other's capped value would ratchet both down to p_min
            cap = state[5 - i, S_P_OWN]
        int_before = row[S_INT]
        kb = sp[SP_KB + i]
        if not control:
            row[S_MODE] = 0.0
            row[S_INT] = 0.0
            row[S_REACHED] = 0.0
            p = p_drv
        elif row[S_MODE] < 0.5:
            # the first application follows the driver at a bounded gradient: the DEHB's
            # screw-side inertia needs tens of ms to turn a fast rise round
            # (from the pressure the corner has reached: during the gap closure the
            # reference waits at the contact level instead of running ahead).  Once the
            # pads touch, the reference may lead the corner by first_apply_lead_bar times
            # what is left of the way to the target slip (at least one ramp step): the
            # corner rises at its own pace on the linear part of the curve and slows as
            # the predicted slip nears the target, so it can turn round at the hand-over
            lam_pred = lam + sp[SP_T_PRED] * lam_dot
            step = sp[SP_FIRST_RATE] * dt_ecu
            lead = step
            if sp[SP_FIRST_LEAD] > 0.0 and row[S_P_F] >= sp[SP_P_CONTACT]:
                lead = max(step, sp[SP_FIRST_LEAD] * (1.0 - lam_pred / row[S_LAM_CMD]))
            p = min(p_drv, max(row[S_P_F], sp[SP_P_CONTACT]) + lead, row[S_P_REF] + step)
            if lam_pred >= row[S_LAM_CMD]:
                # take over from the pressure reached, with no step
                row[S_MODE] = 1.0
                row[S_DTIME] = 0.0
                row[S_SUM_N] = 0.0
                p = min(p_drv, max(row[S_P_F], sp[SP_P_MIN]))
                row[S_INT] = 0.0
        else:
            # -- friction-peak search: square dither on the slip target --
            row[S_DTIME] += dt_ecu
            regulated = abs(lam - row[S_LAM_CMD]) < 0.5 * row[S_LAM_CMD]
            if row[S_DTIME] >= sp[SP_SETTLE_FRAC] * half and row[S_LAM_RELAX] > 0.0 \
                    and row[S_FORCE] > _F_FLOOR and regulated:
                row[S_SUM_F] += math.log(row[S_FORCE])
                row[S_SUM_L] += math.log(row[S_LAM_RELAX])
                row[S_SUM_N] += 1.0
            if row[S_DTIME] >= half:
                if row[S_SUM_N] >= 2.0:
                    lnf = row[S_SUM_F] / row[S_SUM_N]
                    lnl = row[S_SUM_L] / row[S_SUM_N]
                    if row[S_DSIGN] > 0.0:
                        row[S_LNF_HI2] = row[S_LNF_HI]
                        row[S_LNL_HI2] = row[S_LNL_HI]
                        row[S_LNF_HI] = lnf
                        row[S_LNL_HI] = lnl
                    else:
                        row[S_LNF_LO2] = row[S_LNF_LO]
                        row[S_LNL_LO2] = row[S_LNL_LO]
                        row[S_LNF_LO] = lnf
                        row[S_LNL_LO] = lnl
                    row[S_HAVE] = min(row[S_HAVE] + 1.0, 3.0)
                    if row[S_HAVE] >= 2.0:
                        _search_update(row, sp, row[S_DSIGN] > 0.0, row[S_HAVE] >= 3.0)
                else:
                    row[S_HAVE] = 0.0
                row[S_DSIGN] = -row[S_DSIGN]
                row[S_DTIME] = 0.0
                row[S_SUM_F] = 0.0
                row[S_SUM_L] = 0.0
                row[S_SUM_N] = 0.0
            # -- the friction level bounds the peak estimate (step 3b) --
            _friction_bounds(row, sp[SP_KMU + i], lam, decel, split_found, sp, dt_ecu)
            # -- a wheel far below its target for long climbs again (step 5) --
            if sp[SP_RECLIMB_FRAC] > 0.0 \
                    and row[S_LAM_SLOW] < sp[SP_RECLIMB_FRAC] * row[S_LAM_C]:
                row[S_LOW_T] += dt_ecu
                if row[S_LOW_T] >= sp[SP_RECLIMB_T] and not split_found:
                    row[S_REACHED] = 0.0
            else:
                row[S_LOW_T] = 0.0
            row[S_LAM_CMD] = row[S_LAM_C] * (1.0 + sp[SP_DITHER] * row[S_DSIGN])
            # -- slip regulation: the wheel-spin equation inverted (see step 4), at the
            # speed of this wheel's hub, the one its slip is taken against --
            p = _regulate(row, lam, v_hub, decel, p_drv, kb, r, iw, sp, dt_ecu, sigma, lam_dot)
        row[S_P_OWN] = p
        if p > cap:
            # held below its own reference: its slip integral waits (no wind-up)
            p = cap
            row[S_INT] = int_before
        row[S_P_REF] = p
        p_ref_out[i] = p
        if control and p <= sp[SP_P_MIN] * 1.001 and abs(row[S_ACC] + decel) < _FREE_ACC \
                and row[S_SLIP] < _FREE_SLIP:
            row[S_FREE_T] += dt_ecu
        else:
            row[S_FREE_T] = 0.0
