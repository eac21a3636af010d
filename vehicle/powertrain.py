"""Traction motors as generators: layout, torque-speed envelope, efficiency, battery limit.

The car's electric motors brake the wheels they drive when the ECU asks them to
(regenerative braking, :mod:`controllers.blending`).  A vehicle file may carry a
``powertrain`` section (SI unless the key says otherwise)::

    powertrain:
      layout: front | rear | both | in_wheel   one motor on the front axle, on the rear,
                                               one on each axle, or one in each wheel
      motor_peak_torque_Nm: float              per motor, at the motor shaft
      motor_peak_power_kW: float               per motor
      gear_ratio: float                        motor speed / wheel speed (1 for in-wheel)
      motor_inverter_efficiency: float         mechanical at the wheel -> DC at the battery
      battery_charge_power_kW: float           what the battery takes, all motors together
      regen_fade_start_kmh: float              regeneration fades linearly to 0 ...
      regen_fade_end_kmh: float                ... between these speeds (friction takes over)

Envelope of each motor as a generator (the usual PMSM curve): constant torque up to the
base speed ``omega_b = P_peak / T_peak``, constant power above it,
``T(omega) = min(T_peak, P_peak / omega)``; at the wheel ``T_w = i T(i omega_w)``.  An
axle motor drives its two wheels through an open differential, so it puts equal torque on
both (it cannot modulate one wheel); an in-wheel motor brakes its own wheel.  All motors
together never charge the battery with more than ``battery_charge_power``:
``eta sum T_w omega_w <= P_batt``.

Packed parameters ``pt`` (``N_PT`` float64): ``PT_*`` scalars, and per wheel the index of
the motor that drives it (``PT_MOTOR_OF + wheel``; -1 none); motors are numbered
``0 .. n_motors - 1``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from dehb_io import InputError, check_keys, require_mapping, require_number

LAYOUTS = ("front", "rear", "both", "in_wheel")
(PT_N_MOTORS, PT_T_PEAK, PT_P_PEAK, PT_RATIO, PT_ETA, PT_P_BATT, PT_V_FADE_HI,
 PT_V_FADE_LO) = range(8)
PT_MOTOR_OF = 8     # four entries: the motor of wheel FL, FR, RL, RR (-1: none)
N_PT = 12

# key -> (factor to SI, lowest, highest)
_KEYS = {
    "motor_peak_torque_Nm": (1.0, 10.0, 5000.0),
    "motor_peak_power_kW": (1e3, 1.0, 1000.0),
    "gear_ratio": (1.0, 1.0, 20.0),
    "motor_inverter_efficiency": (1.0, 0.5, 1.0),
    "battery_charge_power_kW": (1e3, 1.0, 1000.0),
    "regen_fade_start_kmh": (1 / 3.6, 0.5, 50.0),
    "regen_fade_end_kmh": (1 / 3.6, 0.0, 49.0),
}


def load_powertrain(data, src) -> dict:
    """The ``powertrain`` section of a vehicle file, checked, in SI (``layout`` a name)."""
    data = require_mapping(data, src, "powertrain")
    check_keys(data, {"layout", *_KEYS}, src, "powertrain.", required=("layout", *_KEYS))
    layout = data["layout"]
    if layout not in LAYOUTS:
        raise InputError(src, "powertrain.layout",
                         f"unknown layout {layout!r} ({', '.join(LAYOUTS)})")
    out = {"layout": layout}
    for k, (f, lo, hi) in _KEYS.items():
        out[k] = require_number(data[k], src, f"powertrain.{k}", lo, hi) * f
    if out["regen_fade_end_kmh"] >= out["regen_fade_start_kmh"]:
        raise InputError(src, "powertrain.regen_fade_end_kmh",
                         "must be below regen_fade_start_kmh")
    return out


def pack_powertrain(pt: dict, layout: str | None = None) -> np.ndarray:
    """``pt`` (N_PT) from :func:`load_powertrain`'s dict; ``layout`` overrides the file's."""
    layout = layout or pt["layout"]
    motor_of = {"front": (0, 0, -1, -1), "rear": (-1, -1, 0, 0), "both": (0, 0, 1, 1),
                "in_wheel": (0, 1, 2, 3)}[layout]
    p = np.zeros(N_PT)
    p[PT_N_MOTORS] = max(motor_of) + 1
    p[PT_T_PEAK] = pt["motor_peak_torque_Nm"]
    p[PT_P_PEAK] = pt["motor_peak_power_kW"]
    p[PT_RATIO] = pt["gear_ratio"]
    p[PT_ETA] = pt["motor_inverter_efficiency"]
    p[PT_P_BATT] = pt["battery_charge_power_kW"]
    p[PT_V_FADE_HI] = pt["regen_fade_start_kmh"]
    p[PT_V_FADE_LO] = pt["regen_fade_end_kmh"]
    p[PT_MOTOR_OF:PT_MOTOR_OF + 4] = motor_of
    return p


@njit(cache=True, error_model="numpy")
def generator_torque_at_wheel(pt, omega_wheel):
    """The largest braking torque one motor gives at its wheel (or axle) [N m] at wheel
    speed ``omega_wheel`` [rad/s]: ``i min(T_peak, P_peak / (i omega))``."""
    i = pt[PT_RATIO]
    w_m = abs(omega_wheel) * i
    t_m = pt[PT_T_PEAK]
    if w_m * t_m > pt[PT_P_PEAK]:
        t_m = pt[PT_P_PEAK] / w_m
    return i * t_m


@njit(cache=True, error_model="numpy")
def drive_torques(pt, force, r_w, omega, out):
    """Tractive torques [N m] per wheel into ``out`` for a tractive force ``force`` [N]
    at the contacts: shared equally by the driven wheels, each motor capped by its
    envelope (:func:`generator_torque_at_wheel`, the same curve driving as braking) and an
    axle motor's torque split equally by its open differential.  No motors: all 0."""
    n_driven = 0
    for i in range(4):
        out[i] = 0.0
        if pt[PT_N_MOTORS] > 0.0 and pt[PT_MOTOR_OF + i] >= 0.0:
            n_driven += 1
    if n_driven == 0:
        return
    for i in range(4):
        m = pt[PT_MOTOR_OF + i]
        if m >= 0.0:
            shared = 0
            for j in range(4):
                if pt[PT_MOTOR_OF + j] == m:
                    shared += 1
            lim = generator_torque_at_wheel(pt, omega[i]) / shared
            out[i] = min(max(force * r_w / n_driven, -lim), lim)


@njit(cache=True, error_model="numpy")
def fade(pt, v):
    """Share of the regenerative torque kept at vehicle speed ``v`` [m/s]: 1 above the
    fade start, 0 below its end, linear between (friction takes the stop to standstill)."""
    hi, lo = pt[PT_V_FADE_HI], pt[PT_V_FADE_LO]
    if v >= hi:
        return 1.0
    if v <= lo:
        return 0.0
    return (v - lo) / (hi - lo)
