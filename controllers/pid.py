"""Corner cascade (paper Section 4.2): a pressure PID over a master-cylinder position PID.

Which loop acts when
--------------------
Every cycle, for each corner:

1. **Reference position.**  The target ``x_t = x_gap + C_x p_ref`` for ``p_ref > 0``:
   the eq. (1) gap stroke plus the static phase-B stroke per pascal ``C_x`` (fluid and
   pad compliance, eq. 7's terms) -- the framework's feedforward.  ``p_ref <= 0`` means
   *release*: ``x_t = 0``, the MC returns to its stop and the pads retract.  A
   second-order reference generator moves ``x_r`` to ``x_t`` with the framework's
   closure limits (acceleration the torque ``T_c`` gives the phase-A inertia, speed
   ``v_peak``): the 3800 kg reflected inertia of the optimised design can not be
   stopped at contact under the current limit if the position loop sees the whole gap
   as an error at once.  ``x_ref = x_r + C_x dp``, and the voltage gets the generator's
   speed and acceleration feedforward (eq. 4a-b along the profile).  A *dump*
   (``p_ref <= 0``, the ECU's outright release) with the pads still on the disc lets the
   generator accelerate away from the disc at its share of the motor plus the fluid's
   push on the MC piston, ``eta_rev A_mc p / m*_A`` (``G_A_P`` times the measured
   pressure: 0.6 m/s^2 at 80 bar on the optimised corner, against the generator's 0.92);
   its braking curve keeps ``a_max``, which the motor alone can give.  80 -> 15 bar takes
   43 ms instead of 53 ms.
2. **Pressure loop (outer).**  Acts only with the pads on the disc (measured pressure
   above ``p_on``) and ``p_ref > 0``, on the error to the pressure the reference
   trajectory asks for now, ``p_traj = (x_r - x_gap) / C_x`` (= ``p_ref`` once the
   generator has arrived), so it does not wind up while the MC travels; its output
   ``dp`` is a pressure-equivalent correction (so its gains are dimensionless, ``Kp``
   [-], ``Ki`` [1/s], ``Kd`` [s]), limited to ``+-dp_max``.  In phase A (gap closure)
   it is frozen: the pressure sensor has nothing to say before contact.
3. **Position loop (inner).**  Always acts: PID on ``x_ref - x_mc`` [V/m] plus the
   static holding voltage of eq. (7-8) at ``p_ref`` (``V_ff = R_m I(p_ref)``).
4. **Limits.**  Voltage within the supply (``V_supply_V``, 12 V) and within the drive's
   current limit, ``|V - k_t omega| <= R_m I_lim`` (eq. 5d at the limit current, with the
   measured motor speed): the framework sizes the motor for ``I_max = T_c / k_t`` and the
   closure with that torque, so the drive enforces it.

Both PIDs are discrete at the controller cycle ``dt`` (1 kHz by default,
``controllers/params/pid.yaml``): ``u_n = Kp e_n + I_n + D_n``, ``I_n = I_{n-1} + Ki dt
e_n`` with back-calculation anti-windup ``+ (u_sat - u) dt / Tt``, and a first-order
filtered derivative on the measurement ``D_n = Tf/(Tf+dt) D_{n-1} - Kd/(Tf+dt) (y_n -
y_{n-1})``.  :mod:`controllers.tuning` uses exactly these transfer functions.  The
position integrator is held while the reference generator is more than 1 % of the gap
stroke from its target (conditional integration): on the ramp it would wind up on the
following error and push the 3800 kg reflected inertia past the contact point.

Gains ``gains[k, :]`` (``N_G`` columns)

==========  ===========================================================================
G_KP_P      pressure loop proportional gain [-]
G_KI_P      pressure loop integral gain [1/s]
G_KD_P      pressure loop derivative gain [s]
G_TF_P      pressure loop derivative filter time constant [s]
G_TT_P      pressure loop anti-windup tracking time [s]
G_DP_MAX    limit of the pressure loop's correction [Pa]
G_P_ON      pressure above which the pressure loop acts [Pa]
G_KP_X      position loop proportional gain [V/m]
G_KI_X      position loop integral gain [V/(m s)]
G_KD_X      position loop derivative gain [V s/m]
G_TF_X      position loop derivative filter time constant [s]
G_TT_X      position loop anti-windup tracking time [s]
G_X_GAP     MC stroke to contact, eq. (1) [m]
G_C_X       static MC stroke per pascal in phase B [m/Pa]
G_VFF_A     holding voltage per pascal, eq. (7-8) times R_m [V/Pa]
G_VFF_B     holding voltage at 0 Pa after contact [V]
G_V_MAX     supply voltage [V]
G_R_M       armature resistance [ohm]
G_KE        back-EMF per MC speed, k_t / tau [V s/m]
G_I_LIM     drive current limit [A]
G_A_GEN     reference generator: acceleration limit [m/s^2]
G_V_GEN     reference generator: speed limit [m/s]
G_W_GEN     reference generator: bandwidth of its linear zone near the target [rad/s]
G_MA_FF     acceleration feedforward R_m tau m*_A / (eta k_t) [V s^2/m]
G_A_P       a dump's extra acceleration per pascal, eta_rev A_mc / m*_A [m/s^2/Pa]
==========  ===========================================================================

Controller state ``cs[k, :]`` (``N_CC`` columns): ``CS_IP``, ``CS_DP`` (pressure
integrator and derivative), ``CS_PPREV`` (last pressure), ``CS_IX``, ``CS_DX``,
``CS_XPREV`` (same for position), ``CS_INIT`` (0 before the first cycle), ``CS_XR``,
``CS_VR`` (reference generator position and speed).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit

from actuator.corner import (
    CP_A_MC,
    CP_ETA_DIR,
    CP_ETA_REV,
    CP_K_T,
    CP_M_A,
    CP_R_M,
    CP_TAU,
    CP_V_MAX,
    CP_X_GAP,
    V_MC,
    X_MC,
    P,
    pack_corner,
)
from actuator.params import CornerParams, Design
from actuator.sizing import (
    closure_profile,
    max_axial_force,
    motor_torque_for_force,
    screw_efficiencies,
    size,
)
from dehb_io import InputError, check_keys, read_yaml, require_mapping, require_number, shown

(G_KP_P, G_KI_P, G_KD_P, G_TF_P, G_TT_P, G_DP_MAX, G_P_ON, G_KP_X, G_KI_X, G_KD_X, G_TF_X,
 G_TT_X, G_X_GAP, G_C_X, G_VFF_A, G_VFF_B, G_V_MAX, G_R_M, G_KE, G_I_LIM, G_A_GEN, G_V_GEN,
 G_W_GEN, G_MA_FF, G_A_P) = range(25)
N_G = 25
CS_IP, CS_DP, CS_PPREV, CS_IX, CS_DX, CS_XPREV, CS_INIT, CS_XR, CS_VR = range(9)
N_CC = 9

PID_FILE = Path(__file__).resolve().parent / "params" / "pid.yaml"


@njit(cache=True, error_model="numpy")
def _pid(e, y, y_prev, integ, deriv, kp, ki, kd, tf, tt, lo, hi, dt, active, integrate):
    """One discrete PID cycle; returns (u_sat, integ, deriv).  ``integrate`` False holds
    the integrator (conditional integration)."""
    a = tf / (tf + dt)
    deriv = a * deriv - kd / (tf + dt) * (y - y_prev)
    if not active:
        return 0.0, integ, deriv
    i_new = integ + ki * dt * e if integrate else integ
    u = kp * e + i_new + deriv
    u_sat = min(max(u, lo), hi)
    if tt > 0.0 and integrate:
        i_new += (u_sat - u) * dt / tt
    return u_sat, i_new, deriv


@njit(cache=True, error_model="numpy")
def _reference_step(s, x_t, a_max, v_max, w, dt, a_out=-1.0):
    """Second-order reference generator: ``x_r`` to ``x_t`` under ``|a| <= a_max``,
    ``|v| <= v_max`` (braking curve ``v = sqrt(2 a e)``, linear ``v = w e`` near the
    target); returns the acceleration used.  ``a_out`` (when > 0): a dump's acceleration
    toward a lower target (the braking curve keeps ``a_max``)."""
    e = x_t - s[CS_XR]
    a_lo = a_out if e < 0.0 and a_out > 0.0 else a_max
    v_des = min(v_max, np.sqrt(2.0 * a_max * abs(e)), w * abs(e))
    v_des = v_des if e >= 0.0 else -v_des
    a = min(max((v_des - s[CS_VR]) / dt, -a_lo), a_max)
    s[CS_VR] += a * dt
    s[CS_XR] += s[CS_VR] * dt
    return a


@njit(cache=True, error_model="numpy")
def controller_step(cs, p_ref, meas_p, meas_x, meas_v, gains, dt, V_out):
    """One controller cycle for every corner (row); writes ``V_out`` in place.

    Parameters
    ----------
    cs : (n, N_CC) float64
        Controller states, updated in place (zeros to start).
    p_ref, meas_p : (n,) float64
        Pressure reference and measured pressure [Pa].
    meas_x, meas_v : (n,) float64
        Measured MC position [m] and speed [m/s] (the motor encoder through ``tau``).
    gains : (n, N_G) float64
        From :func:`pack_gains`.
    dt : float
        Controller cycle [s] (the cycle the gains were tuned for).
    V_out : (n,) float64
        Armature voltage command [V].
    """
    for k in range(cs.shape[0]):
        g, s = gains[k], cs[k]
        if s[CS_INIT] == 0.0:
            s[CS_PPREV], s[CS_XPREV], s[CS_INIT] = meas_p[k], meas_x[k], 1.0
            s[CS_XR], s[CS_VR] = meas_x[k], 0.0
        pr = max(p_ref[k], 0.0)
        apply = pr > 0.0
        x_t = g[G_X_GAP] + g[G_C_X] * pr if apply else 0.0
        # a dump (the ECU's outright release) with the pads on the disc: the fluid pushes
        # the MC piston back too, so the generator may accelerate away from the disc at its
        # share of the motor plus that push, eta_rev A_mc p / m*_A (braking curve unchanged)
        a_out = (g[G_A_GEN] + g[G_A_P] * max(meas_p[k], 0.0)
                 if not apply and s[CS_XR] > g[G_X_GAP] else -1.0)
        a_r = _reference_step(s, x_t, g[G_A_GEN], g[G_V_GEN], g[G_W_GEN], dt, a_out)
        # the pressure the reference trajectory asks for now: the outer loop corrects the
        # deviation from it, not from the final p_ref (which would wind up during the ramp)
        p_traj = max((s[CS_XR] - g[G_X_GAP]) / g[G_C_X], 0.0)
        on = apply and meas_p[k] > g[G_P_ON]
        dp, s[CS_IP], s[CS_DP] = _pid(p_traj - meas_p[k], meas_p[k], s[CS_PPREV], s[CS_IP],
                                      s[CS_DP], g[G_KP_P], g[G_KI_P], g[G_KD_P], g[G_TF_P],
                                      g[G_TT_P], -g[G_DP_MAX], g[G_DP_MAX], dt, on, True)
        s[CS_PPREV] = meas_p[k]
        x_ref = s[CS_XR] + g[G_C_X] * dp
        v_ff = g[G_VFF_A] * pr + g[G_VFF_B] if apply else 0.0
        v_ff += g[G_KE] * s[CS_VR] + g[G_MA_FF] * a_r
        emf = g[G_KE] * meas_v[k]
        band = g[G_R_M] * g[G_I_LIM]
        hi = min(g[G_V_MAX], emf + band)
        lo = min(max(-g[G_V_MAX], emf - band), hi)
        u, s[CS_IX], s[CS_DX] = _pid(x_ref - meas_x[k], meas_x[k], s[CS_XPREV], s[CS_IX],
                                     s[CS_DX], g[G_KP_X], g[G_KI_X], g[G_KD_X], g[G_TF_X],
                                     g[G_TT_X], lo - v_ff, hi - v_ff, dt, True,
                                     abs(x_t - s[CS_XR]) < 0.01 * g[G_X_GAP])
        s[CS_XPREV] = meas_x[k]
        V_out[k] = u + v_ff


# ---- gains from YAML -------------------------------------------------------------------

# loop -> key -> (factor to SI, lowest, highest, why), bounds in the file's units.  The
# tuned gains of pid.yaml are in brackets.  A negative gain is positive feedback; the
# upper bounds sit 100-1000 times above the tuned values, where a gain means volts for
# a fraction of a micrometre (position) or the full correction for 1 Pa (pressure).
_LOOP_KEYS = {
    "position": {
        "Kp_V_per_m": (1.0, 0.0, 1e7, "12 V per 1.2 um of MC error at the top [1.4e4-5.6e4]"),
        "Ki_V_per_m_s": (1.0, 0.0, 1e9, "[3.8e5-2.6e6]"),
        "Kd_V_s_per_m": (1.0, 0.0, 1e5, "[63-149]"),
        "Tf_s": (1.0, 1e-5, 1.0, "derivative filter: at least ~one corner step [1e-3]"),
        "Tt_s": (1.0, 0.0, 10.0, "anti-windup tracking time, 0 = off [0.011-0.018]"),
    },
    "pressure": {
        "Kp": (1.0, 0.0, 100.0, "[0.81-0.83]"),
        "Ki_per_s": (1.0, 0.0, 1e4, "[7.5-13]"),
        "Kd_s": (1.0, 0.0, 10.0, "[0]"),
        "Tf_s": (1.0, 1e-5, 1.0, "derivative filter [1e-3]"),
        "Tt_s": (1.0, 0.0, 10.0, "anti-windup tracking time, 0 = off [0.03-0.055]"),
        "dp_max_bar": (1e5, 0.1, 300.0, "largest pressure correction: at most p_max [30]"),
        "p_on_bar": (1e5, 0.0, 20.0, "pressure loop off below this reference [1]"),
    },
}
# top-level key -> (lowest, highest, why)
_TOP_RANGES = {
    "cycle_s": (1e-4, 1e-2, "corner ECUs run their loops at 0.1-10 ms [1e-3]"),
    "current_limit_over_I_max": (0.5, 3.0, "the drive's current limit in the sized I_max: "
                                 "above ~3 the motor is driven far beyond its sizing [1.1]"),
    "generator_accel_fraction": (0.05, 1.0, "a share of the closure acceleration [0.8]"),
    "generator_bandwidth_rad_s": (1.0, 1000.0, "below the position loop's 110-190 rad/s "
                                  "crossover, above a sluggish 1 rad/s [30]"),
}


def _ranged(data, path, key, lo, hi, why):
    v = require_number(data[key], path, key)
    if not lo <= v <= hi:
        raise InputError(path, key, f"{shown(v)} is outside {lo:g} .. {hi:g}: {why}")
    return v


@dataclass(frozen=True)
class PIDGains:
    """Tuned gains of one design, the controller cycle and the current-limit and
    reference-generator rules.  Everything SI: the file's ``dp_max_bar`` and ``p_on_bar``
    are ``dp_max_Pa`` and ``p_on_Pa`` here."""

    position: dict
    pressure: dict
    cycle: float
    current_limit_over_I_max: float
    generator_accel_fraction: float
    generator_bandwidth: float


def load_pid_gains(design_name: str, path: str | Path = PID_FILE) -> PIDGains:
    """Gains of ``design_name`` from a gains file (``controllers/params/pid.yaml``)."""
    data = require_mapping(read_yaml(path), path)
    top = ("cycle_s", "current_limit_over_I_max", "generator_accel_fraction",
           "generator_bandwidth_rad_s", "designs")
    check_keys(data, top, path, required=top)
    gen_a, gen_w, cycle, ilim = (_ranged(data, path, k, *_TOP_RANGES[k]) for k in (
        "generator_accel_fraction", "generator_bandwidth_rad_s", "cycle_s",
        "current_limit_over_I_max"))
    designs = require_mapping(data["designs"], path, "designs")
    if design_name not in designs:
        raise InputError(path, "designs", f"no gains for design {shown(design_name)} "
                         f"(have: {', '.join(map(str, designs))}); run dehb tune --write")
    d = require_mapping(designs[design_name], path, f"designs.{design_name}")
    check_keys(d, {"position", "pressure", "tuning"}, path, f"designs.{design_name}.",
               required=("position", "pressure"))
    loops = {}
    for loop, keys in _LOOP_KEYS.items():
        pre = f"designs.{design_name}.{loop}."
        m = require_mapping(d[loop], path, pre.rstrip("."))
        check_keys(m, keys, path, pre, required=keys)
        loops[loop] = {}
        for k, (f, lo, hi, why) in keys.items():
            v = require_number(m[k], path, pre + k)
            if not lo <= v <= hi:
                raise InputError(path, pre + k, f"{shown(v)} is outside {lo:g} .. {hi:g}: {why}")
            loops[loop][k.replace("_bar", "_Pa")] = v * f
    return PIDGains(position=loops["position"], pressure=loops["pressure"], cycle=cycle,
                    current_limit_over_I_max=ilim, generator_accel_fraction=gen_a,
                    generator_bandwidth=gen_w)


def feedforward_terms(design: Design, params: CornerParams) -> dict:
    """The framework's static feedforward for the cascade (affine in the pressure):

    ``C_x`` -- MC stroke per pascal after contact (fluid ``V/beta`` and pads
    ``n_c A_c^2/k_pad``, the compliance terms of eq. 7, over ``A_mc``); ``V_ff(p) = a p +
    b`` -- the holding voltage ``R_m I`` with ``I`` from eq. (7-8) and (10b); ``I_max``.
    """
    cp = pack_corner(design, params)
    out = size(design, params)
    d = design.as_arrays()
    eta_sd, _ = screw_efficiencies(d["l_s"], params.d_screw, params.mu_screw)
    A_mc = cp[CP_A_MC]

    def v_hold(pr):
        F = max_axial_force(A_mc, params, p_max=pr)
        T = motor_torque_for_force(F, d["tau_g"], d["l_s"], params.eta_g, eta_sd)
        return float(cp[CP_R_M] * T / cp[CP_K_T])

    b = v_hold(0.0)
    a = (v_hold(params.p_max) - b) / params.p_max
    C_x = (params.V_fluid / params.beta + params.n_c * params.A_c**2 / params.k_pad) / A_mc
    return {"C_x": C_x, "V_ff_a": a, "V_ff_b": b, "I_max": float(out["I_max_A"]),
            "x_gap": float(cp[CP_X_GAP])}


def pack_gains(design: Design, params: CornerParams, gains: PIDGains) -> np.ndarray:
    """One corner's gains row (``N_G``): tuned gains plus the design's feedforward."""
    cp = pack_corner(design, params)
    ff = feedforward_terms(design, params)
    x, pr = gains.position, gains.pressure
    g = np.zeros(N_G)
    g[G_KP_P], g[G_KI_P], g[G_KD_P] = pr["Kp"], pr["Ki_per_s"], pr["Kd_s"]
    g[G_TF_P], g[G_TT_P] = pr["Tf_s"], pr["Tt_s"]
    g[G_DP_MAX], g[G_P_ON] = pr["dp_max_Pa"], pr["p_on_Pa"]
    g[G_KP_X], g[G_KI_X], g[G_KD_X] = x["Kp_V_per_m"], x["Ki_V_per_m_s"], x["Kd_V_s_per_m"]
    g[G_TF_X], g[G_TT_X] = x["Tf_s"], x["Tt_s"]
    g[G_X_GAP], g[G_C_X] = ff["x_gap"], ff["C_x"]
    g[G_VFF_A], g[G_VFF_B] = ff["V_ff_a"], ff["V_ff_b"]
    g[G_V_MAX], g[G_R_M] = cp[CP_V_MAX], cp[CP_R_M]
    g[G_KE] = cp[CP_K_T] / cp[CP_TAU]
    g[G_I_LIM] = gains.current_limit_over_I_max * ff["I_max"]
    prof = closure_profile(design, params, "supply-limited")  # what 12 V can drive
    g[G_A_GEN] = gains.generator_accel_fraction * float(min(prof.a_acc, prof.a_dec))
    g[G_V_GEN] = float(prof.v_peak)
    g[G_W_GEN] = gains.generator_bandwidth
    g[G_MA_FF] = cp[CP_R_M] * cp[CP_TAU] * cp[CP_M_A] / (cp[CP_ETA_DIR] * cp[CP_K_T])
    # the fluid's push on the MC piston, through the drive train backwards (eta_rev), per
    # pascal, on the phase-A reflected mass: a dump's extra acceleration (controller_step)
    g[G_A_P] = cp[CP_ETA_REV] * cp[CP_A_MC] / cp[CP_M_A]
    return g


def pack_gains4(designs4, params: CornerParams, gains4) -> np.ndarray:
    """Gains rows ``(4, N_G)`` for FL, FR, RL, RR (one design/gains or four of each)."""
    if isinstance(designs4, Design):
        designs4 = [designs4] * 4
    if isinstance(gains4, PIDGains):
        gains4 = [gains4] * 4
    return np.stack([pack_gains(d, params, g) for d, g in zip(designs4, gains4, strict=True)])


class CascadePID:
    """One corner's cascade as a ``drive`` for :func:`actuator.corner.simulate_corner`.

    ``p_ref`` is a callable ``p_ref(t) -> Pa``; the controller runs every ``period``
    (the gains' cycle) and reads pressure, MC position and speed from the corner state.
    """

    def __init__(self, design: Design, params: CornerParams, gains: PIDGains, p_ref):
        self.g = pack_gains(design, params, gains)[None, :]
        self.period = gains.cycle
        self.p_ref = p_ref
        self.cs = np.zeros((1, N_CC))
        self._V = np.zeros(1)

    def __call__(self, t, x):
        controller_step(self.cs, np.array([self.p_ref(t)]), x[P:P + 1], x[X_MC:X_MC + 1],
                        x[V_MC:V_MC + 1], self.g, self.period, self._V)
        return float(self._V[0])


__all__ = ["controller_step", "pack_gains", "pack_gains4", "load_pid_gains", "PIDGains",
           "CascadePID", "feedforward_terms"]
