"""14-DoF car: sprung body (6 DoF), four unsprung masses (vertical), four wheel spins.

Axes ISO 8855 (x forward, y left, z up); wheel order ``FL, FR, RL, RR = 0, 1, 2, 3``.
Positive pitch is nose down (so braking pitches positive), positive roll lifts the
left side.  Front-wheel steering (below), no camber.  Roll and pitch are small angles; the
horizontal plane carries the total mass (the unsprung masses ride along), the
vertical, roll and pitch equations the sprung mass, and tyre horizontal forces
reach the body at ground level, so the arm for pitch and roll is the CoG height
(no anti-dive, no roll centre): steady braking moves exactly ``m a h / L`` onto
the front axle through the springs.

State vector ``x`` (``N_STATES`` float64)
=================  ==========  ==============================================
constant           unit        meaning
=================  ==========  ==============================================
POS_X, POS_Y       m           CoG position on the road (earth frame)
YAW                rad         heading
VX, VY             m/s         CoG velocity in the body frame
YAW_RATE           rad/s
Z, VZ              m, m/s      sprung-mass heave from static equilibrium
ROLL, ROLL_RATE    rad, rad/s
PITCH, PITCH_RATE  rad, rad/s  positive nose down
ZU + i, VZU + i    m, m/s      unsprung mass i heave from static equilibrium
OMEGA + i          rad/s       wheel spin (OMEGA_FL ... OMEGA_RR)
KAPPA + i          1           relaxed longitudinal slip (TNO sign: < 0 braking)
ALPHA + i          1           relaxed lateral slip, tan(slip angle)
W_TYRE             J           work of tyre contact forces on body and wheels
W_BRAKE            J           work of the brake torques (<= 0)
W_ROLL             J           work of rolling resistance (<= 0)
W_DRAG             J           work of aerodynamic drag (<= 0)
W_DAMP             J           work of suspension and tyre dampers (<= 0)
W_DRIVE            J           work of the drive torques
W_GRADE            J           work of the along-slope gravity component
STEER_SW           rad         steering-wheel angle (positive left): an input,
                               held over the step (zero derivative), written
                               by the driver between steps
=================  ==========  ==============================================

The ``W_*`` entries are not degrees of freedom but power integrals carried by
the same integrator, so that ``mechanical_energy(x) - mechanical_energy(x0)``
equals their sum up to the integrator's truncation error: an energy check that
does not trust the equations it checks.

Steering
--------
The front wheels turn by ``delta = STEER_SW / steering_ratio`` (the mean of the two),
each by its own angle from partial Ackermann geometry (:func:`steer_angle`):
full Ackermann makes each front wheel's normal meet on the rear axle line,
``tan(delta_i) = tan(delta) / (1 - y_i tan(delta) / L)``, and the fraction ``A``
blends ``delta_i = delta + A (delta_ack_i - delta)`` (``A = 0``: parallel steer).
Slips are computed from the wheel-centre velocity turned into the wheel frame, and
the tyre forces are turned back into the body frame; with no steer the rotation is
the identity (bit-identical to an unsteered car).

Slip and standstill
-------------------
Slips are relaxed (first order, relaxation length from the tyre model):
``sigma dkappa/dt = -(V_cx - R omega) - V_r kappa`` and
``sigma dalpha/dt = V_cy - V_r alpha`` with ``V_r = max(|V_cx|, v_eps (1 - w))``,
so nothing divides by the speed; ``w`` is the low-speed weight (1 at rest), so at
rest the relaxed slip is a carcass deflection that does not leak away (a braked
car on a slope holds instead of creeping).  Below ``low_speed_blend_m_s`` a
carcass damper ``c sigma dkappa/dt`` (zero in steady slip) damps the tyre
carcass, as TNO MF-Tyre does below VXLOW; there too the Magic Formula's shifts
fade out (no force at zero slip on a parked car) and the relaxed slips are
bounded by the stick slip ``D/K`` (:func:`slip_limits`), so the carcass holds no
more deflection than friction can.  The damper sits in the carcass, in series
with the contact patch, so spring and damper together never push the road
harder than the patch's friction ellipse (:func:`_add_carcass_damping`): no
wheel force exceeds the tyre's peak friction at any speed, standstill included.
With ``carcass_damping_residual_long_s`` ``d`` in the vehicle file (0.002 s in
``bev_midsize.yaml``, MF-Swift's public value; 0 when left out) a second longitudinal
damper acts at every speed, proportional to the carcass
stiffness as MF-Swift's residual damping (``DAMP_RESIDUAL``) is: a Kelvin-Voigt carcass
whose deflection is the force it carries, ``Fx = F_MF(kappa) + d (dF_MF/dkappa)
dkappa/dt`` (the tangent stiffness, by a difference of ``_DKAPPA``).  In the adhesion
region that is ``d Kx dkappa/dt``; where the patch slides the force, and so the carcass's
deflection, no longer grows with the slip, and the damper adds nothing (it does not hold a
locking wheel at its peak force).  The slip itself damps the
wheel's spin on the carcass with a ratio ``V / (2 sigma_k w_n)``, ``w_n = sqrt(Kx R^2 /
(I_w sigma_k))``, which vanishes at low speed; the damper adds ``d w_n / 2``
(``tests/vehicle/test_chassis.py``).

Brake torque and rolling resistance are friction torques.  A wheel that cannot
stop within two steps gets them as ``-T sign(omega)`` inside the RK4 stages: its spin
``|omega|`` exceeds ``2 dt`` times its rate toward zero with them, ``T / I_w`` less the
spin-up the tyre and the drive give it.  (Until 2026-12-25 the test added that spin-up
to ``T / I_w``: a braked wheel turning below ~2 m/s then took its stages without the
brake, spun up by the tyre, and its relaxed slip followed a fifth of its slip speed;
``test_a_slowly_turning_braked_wheel_is_stepped_with_its_brake_torque``.)  A
wheel whose friction can hold it through the step (predicted from the first
stage) is set to ``omega = 0`` and held there through all stages.  Any other
wheel near lock is advanced without them and then projected: ``omega <- 0`` if
the friction impulse ``T dt`` exceeds what the step needs, else ``omega``
reduced by it.  That is the implicit (Moreau) treatment of Coulomb friction: a
locked wheel stays exactly locked, never spins backwards and does not chatter.

Integrator and step
-------------------
Explicit RK4 at ``dt <= 1 ms`` (:func:`vehicle_step`; the scenarios use 1 ms, ten
corner steps of 0.1 ms).  The fastest modes kept are the wheel-spin / carcass
oscillation (``sqrt(Kx R^2 / (I_w sigma)) ~ 110 rad/s`` with the Sedan tyre), slip
relaxation ``max|V|/sigma_min = 36/0.05 = 720 1/s``, carcass damping ``c R^2 / I_w ~
750 1/s`` and the wheel hop ``sqrt(kt/m_u) ~ 80 rad/s``; at 1 ms ``lambda dt <= 0.75``,
inside RK4's stability limit (2.79 on the negative real axis, 2.83 on the imaginary).
The Jacobian of :func:`chassis_rhs` along the 130 km/h stops agrees (fastest decaying
eigenvalue ~ -720 1/s, near standstill), and halving the step from 1 ms moves the
stop distance by ~1e-5 relative (both checked in ``tests/vehicle/test_chassis.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vehicle.tyre import (
    N_TYRE,
    lmuv_friction,
    pack_tyre,
    peak_forces,
    relaxation_lengths,
    stick_slips,
    tyre_forces,
)

FL, FR, RL, RR = 0, 1, 2, 3
DT_MAX = 1e-3    # s, the largest step the stability argument above covers
WHEELS = ("FL", "FR", "RL", "RR")

# --- state layout
POS_X = 0
POS_Y = 1
YAW = 2
VX = 3
VY = 4
YAW_RATE = 5
Z = 6
VZ = 7
ROLL = 8
ROLL_RATE = 9
PITCH = 10
PITCH_RATE = 11
ZU = 12          # + wheel index
VZU = 16         # + wheel index
OMEGA = 20       # + wheel index
OMEGA_FL, OMEGA_FR, OMEGA_RL, OMEGA_RR = 20, 21, 22, 23
KAPPA = 24       # + wheel index
ALPHA = 28       # + wheel index
W_TYRE = 32
W_BRAKE = 33
W_ROLL = 34
W_DRAG = 35
W_DAMP = 36
W_DRIVE = 37
W_GRADE = 38
STEER_SW = 39
N_STATES = 40
WORK_STATES = (W_TYRE, W_BRAKE, W_ROLL, W_DRAG, W_DAMP, W_DRIVE, W_GRADE)

# --- per-wheel output columns of ``out`` (shape (4, N_OUT))
OUT_FX = 0        # N, longitudinal tyre force, wheel frame (TNO sign)
OUT_FY = 1        # N, lateral tyre force
OUT_FZ = 2        # N, vertical tyre load (>= 0)
OUT_KAPPA = 3     # relaxed longitudinal slip
OUT_ALPHA = 4     # relaxed lateral slip (tan alpha)
OUT_OMEGA = 5     # rad/s, wheel spin at the end of the step
OUT_VCX = 6       # m/s, wheel-centre longitudinal speed
OUT_T_FRICTION = 7  # N m, brake + rolling-resistance torque actually transmitted (>= 0)
OUT_LOCKED = 8    # 1.0 if the wheel ended the step held at omega = 0 by friction
N_OUT = 9

# --- parameter vector layout: the packed tyre vector first (vehicle.tyre layout, so the
# tyre kernels index the one buffer ``p`` directly, without a view), then the car's
# parameters from _PC on (per-wheel blocks are 4 long, + wheel index)
P_TYRE = 0         # start of the packed tyre vector
_PC = N_TYRE       # start of the chassis parameters
P_M = _PC + 0           # total mass
P_MS = _PC + 1          # sprung mass
P_IXX = _PC + 2         # sprung roll inertia
P_IYY = _PC + 3         # sprung pitch inertia
P_IZZ = _PC + 4         # total yaw inertia about the total CoG
P_IW = _PC + 5          # wheel spin inertia
P_RW = _PC + 6          # rolling radius
P_H = _PC + 7           # CoG height: arm of tyre forces for pitch and roll
P_HALF_RHO_CDA = _PC + 8
P_FRR = _PC + 9         # rolling resistance coefficient
P_G = _PC + 10
P_GRADE = _PC + 11      # road grade angle, rad, positive uphill along earth x
P_KT = _PC + 12
P_CT = _PC + 13
P_KARB_F = _PC + 14
P_KARB_R = _PC + 15
P_V_EPS = _PC + 16
P_V_LOW = _PC + 17
P_C_LOW_X = _PC + 18
P_C_LOW_Y = _PC + 19
P_SIGMA_MIN = _PC + 20
P_XW = _PC + 21         # wheel x from total CoG
P_YW = _PC + 25         # wheel y from centre line
P_XS = _PC + 29         # corner x from sprung CoG
P_KS = _PC + 33         # suspension spring rate
P_CS = _PC + 37         # suspension damper rate
P_F0S = _PC + 41        # spring preload at static equilibrium (sprung corner load)
P_DT0 = _PC + 45        # static tyre deflection
P_MU = _PC + 49         # unsprung mass
P_COS_GRADE = _PC + 53  # cos(P_GRADE), sin(P_GRADE): constants, not worth a call per evaluation
P_SIN_GRADE = _PC + 54
P_STEER_RATIO = _PC + 55  # steering-wheel angle / mean front-wheel angle
P_ACKERMANN = _PC + 56  # Ackermann fraction, 0 parallel steer, 1 full Ackermann
P_L = _PC + 57          # wheelbase
P_D_RES_X = _PC + 58    # s, residual carcass damping (damper = this x the carcass stiffness)
N_PARAMS = _PC + 59
_DKAPPA = 1e-5          # slip step of the tangent stiffness dFx/dkappa (residual damper)

# --- scratch rows of ``work`` (shape (N_WORK_ROWS, N_STATES))
_K1, _K2, _K3, _K4, _XTMP, _FRIC = 0, 1, 2, 3, 4, 5
_OUT_ROW = 6       # rows 6..9 (first N_OUT columns used): stage outputs
N_WORK_ROWS = 10

VEHICLE_KEYS = (
    "name", "mass_kg", "wheelbase_m", "track_front_m", "track_rear_m",
    "front_axle_load_fraction", "cog_height_m", "unsprung_mass_per_wheel_kg",
    "body_roll_inertia_kg_m2", "body_pitch_inertia_kg_m2", "body_yaw_inertia_kg_m2",
    "wheel_spin_inertia_kg_m2", "rolling_radius_m", "drag_coefficient", "frontal_area_m2",
    "air_density_kg_m3", "rolling_resistance_coefficient", "gravity_m_s2",
    "spring_rate_front_N_per_m", "spring_rate_rear_N_per_m", "damper_front_N_s_per_m",
    "damper_rear_N_s_per_m", "antiroll_front_N_per_m", "antiroll_rear_N_per_m",
    "tyre_vertical_stiffness_N_per_m", "tyre_vertical_damping_N_s_per_m",
    "slip_speed_floor_m_s", "low_speed_blend_m_s", "carcass_damping_long_N_s_per_m",
    "carcass_damping_lat_N_s_per_m", "relaxation_length_min_m",
    "steering_ratio", "ackermann_fraction", "carcass_damping_residual_long_s",
)
#: keys a vehicle file may leave out: the rolling radius and vertical stiffness then come
#: from the tyre file (:func:`tyre_geometry`), the others from :data:`VEHICLE_DEFAULTS`
VEHICLE_OPTIONAL_KEYS = ("rolling_radius_m", "tyre_vertical_stiffness_N_per_m",
                         "carcass_damping_residual_long_s")
#: optional keys that do not come from the tyre file, and their value when left out
VEHICLE_DEFAULTS = {"carcass_damping_residual_long_s": 0.0}


def tyre_geometry(vehicle_params: dict, tyre_params) -> tuple[float, float]:
    """Rolling radius (m) and tyre vertical stiffness (N/m): the vehicle file's values
    where it gives them, else the tyre file's, at a quarter of the car's weight.

    The stiffness is the ``.tir``'s VERTICAL_STIFFNESS ``Cz``.  The radius is the
    effective rolling radius of MF-Tyre / PAC2002 (Pacejka, *Tire and Vehicle Dynamics*,
    3rd ed., sec. 4.3.2 / A3):
    ``Re = R0 - (Fz0 / Cz) (DREFF atan(BREFF rho) + FREFF rho)``, ``rho = Fz / Fz0``;
    a file without BREFF/DREFF/FREFF gets the radial-tyre rule ``Re = R0 - (Fz / Cz) / 3``
    (the same section: the effective radius lies about a third of the deflection below
    the free radius).
    """
    v, c = vehicle_params, tyre_params.coeffs
    src = getattr(tyre_params, "source", "tyre file")
    kt = v.get("tyre_vertical_stiffness_N_per_m")
    if kt is None:
        kt = c.get("VERTICAL_STIFFNESS")
        if kt is None:
            raise ValueError(f"{src}: no VERTICAL_STIFFNESS, and the vehicle file gives no "
                             "tyre_vertical_stiffness_N_per_m")
    rw = v.get("rolling_radius_m")
    if rw is None:
        fz = v["mass_kg"] * v["gravity_m_s2"] / 4.0
        if all(k in c for k in ("BREFF", "DREFF", "FREFF")):
            fz0 = c["FNOMIN"]
            rho = fz / fz0
            rw = c["UNLOADED_RADIUS"] - fz0 / kt * (c["DREFF"] * math.atan(c["BREFF"] * rho)
                                                     + c["FREFF"] * rho)
        else:
            rw = c["UNLOADED_RADIUS"] - fz / kt / 3.0
    return float(rw), float(kt)


def pack_params(vehicle_params: dict, tyre_params, grade_rad: float = 0.0) -> np.ndarray:
    """Pack a vehicle parameter mapping and a tyre set into the float64 vector ``p``.

    Parameters
    ----------
    vehicle_params : dict
        Keys :data:`VEHICLE_KEYS` (as read by :func:`vehicle.params.load_vehicle`).
    tyre_params : vehicle.tir.TyreParams
        Magic Formula (``.tir``) or Dugoff set; the same tyre on all four wheels.
    grade_rad : float
        Road grade angle, positive uphill in the earth x direction.

    Returns
    -------
    numpy.ndarray
        1-D float64 of length :data:`N_PARAMS`, laid out by the ``P_*`` constants.
    """
    v = vehicle_params
    p = np.zeros(N_PARAMS)
    m = v["mass_kg"]
    mu = v["unsprung_mass_per_wheel_kg"]
    ms = m - 4.0 * mu
    if ms <= 0:
        raise ValueError("unsprung masses exceed the total mass")
    L = v["wheelbase_m"]
    f = v["front_axle_load_fraction"]
    g = v["gravity_m_s2"]
    a = (1.0 - f) * L                      # total CoG behind the front axle
    b = f * L
    x_s = -2.0 * mu * (a - b) / ms          # sprung CoG, so that the total CoG sits at 0
    xw = np.array([a, a, -b, -b])
    yw = 0.5 * np.array([v["track_front_m"], -v["track_front_m"],
                         v["track_rear_m"], -v["track_rear_m"]])
    sprung_front = ms * g * (b + x_s) / L / 2.0
    sprung_rear = ms * g * (a - x_s) / L / 2.0
    f0s = np.array([sprung_front, sprung_front, sprung_rear, sprung_rear])
    rw, kt = tyre_geometry(v, tyre_params)
    p[P_M] = m
    p[P_MS] = ms
    p[P_IXX] = v["body_roll_inertia_kg_m2"]
    p[P_IYY] = v["body_pitch_inertia_kg_m2"]
    p[P_IZZ] = v["body_yaw_inertia_kg_m2"] + ms * x_s**2 + mu * float(np.sum(xw**2 + yw**2))
    p[P_IW] = v["wheel_spin_inertia_kg_m2"]
    p[P_RW] = rw
    p[P_H] = v["cog_height_m"]
    p[P_HALF_RHO_CDA] = 0.5 * v["air_density_kg_m3"] * v["drag_coefficient"] * v["frontal_area_m2"]
    p[P_FRR] = v["rolling_resistance_coefficient"]
    p[P_G] = g
    p[P_GRADE] = grade_rad
    p[P_COS_GRADE] = math.cos(grade_rad)
    p[P_SIN_GRADE] = math.sin(grade_rad)
    p[P_STEER_RATIO] = v["steering_ratio"]
    p[P_ACKERMANN] = v["ackermann_fraction"]
    p[P_L] = L
    p[P_KT] = kt
    p[P_CT] = v["tyre_vertical_damping_N_s_per_m"]
    p[P_KARB_F] = v["antiroll_front_N_per_m"]
    p[P_KARB_R] = v["antiroll_rear_N_per_m"]
    p[P_V_EPS] = v["slip_speed_floor_m_s"]
    p[P_V_LOW] = v["low_speed_blend_m_s"]
    p[P_C_LOW_X] = v["carcass_damping_long_N_s_per_m"]
    p[P_C_LOW_Y] = v["carcass_damping_lat_N_s_per_m"]
    p[P_SIGMA_MIN] = v["relaxation_length_min_m"]
    p[P_D_RES_X] = v.get("carcass_damping_residual_long_s",
                         VEHICLE_DEFAULTS["carcass_damping_residual_long_s"])
    p[P_XW:P_XW + 4] = xw
    p[P_YW:P_YW + 4] = yw
    p[P_XS:P_XS + 4] = xw - x_s
    p[P_KS:P_KS + 4] = [v["spring_rate_front_N_per_m"]] * 2 + [v["spring_rate_rear_N_per_m"]] * 2
    p[P_CS:P_CS + 4] = [v["damper_front_N_s_per_m"]] * 2 + [v["damper_rear_N_s_per_m"]] * 2
    p[P_F0S:P_F0S + 4] = f0s
    p[P_DT0:P_DT0 + 4] = (f0s + mu * g) / kt
    p[P_MU:P_MU + 4] = mu
    p[P_TYRE:P_TYRE + N_TYRE] = pack_tyre(tyre_params)
    return p


def understeer_gradient(p: np.ndarray) -> float:
    """The car's linear understeer gradient ``K`` (rad of mean front road-wheel angle per
    m/s^2 of lateral acceleration) at its static loads: the steady-state steer on a path of
    curvature ``kappa`` at speed ``v`` is ``(L + K v^2) kappa``.

    Bicycle model (Gillespie, *Fundamentals of Vehicle Dynamics*, sec. 6, eq. 6-20 with the
    axle loads written as ``m b / L`` and ``m a / L``): ``K = (m / L) (b / C_f - a / C_r)``,
    ``a``, ``b`` the CoG's distances from the front and rear axles, ``C_f``, ``C_r`` the axle
    cornering stiffnesses, here the slope at zero slip of the tyre kernel's own lateral force
    (the ``.tir`` or Dugoff set in ``p``, at each wheel's static load).  The driver takes it
    as his internal model of the car (MacAdam 1981; :mod:`controllers.driver`).
    """
    tp = p[P_TYRE:P_TYRE + N_TYRE]
    g = p[P_G]
    c = np.zeros(4)
    eps = 1e-4
    for i in range(4):
        fz = p[P_F0S + i] + p[P_MU + i] * g
        _fx, fy_p = tyre_forces(0.0, eps, fz, 1.0, tp, False)
        _fx, fy_m = tyre_forces(0.0, -eps, fz, 1.0, tp, False)
        c[i] = abs(fy_p - fy_m) / (2.0 * eps)
    a = p[P_XW]            # CoG to the front axle
    b = -p[P_XW + 2]       # CoG to the rear axle
    L = a + b
    return float(p[P_M] / L * (b / (c[0] + c[1]) - a / (c[2] + c[3])))


@njit(cache=True, error_model="numpy", inline="always")
def _cos_sin(a):
    """``(cos a, sin a)``; at ``a = 0`` (a straight stop: no yaw, no steer) exactly (1, 0)
    without the two libm calls."""
    if a == 0.0:
        return 1.0, 0.0
    return math.cos(a), math.sin(a)


@njit(cache=True, error_model="numpy", inline="always")
def _sgn(v):
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def low_speed_weight(vcx_abs, p):
    """Blend weight of the standstill tyre treatment: 1 at rest, 0 above ``P_V_LOW``."""
    if vcx_abs >= p[P_V_LOW]:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * vcx_abs / p[P_V_LOW]))


@njit(cache=True, error_model="numpy")
def slip_limits(vcx_abs, fz, mu_scale, p):
    """Bounds ``(kappa_max, alpha_max)`` on the relaxed slips: ``stick / weight``.

    At rest the bound is the stick slip of :func:`vehicle.tyre.stick_slips` (the
    carcass holds no more deflection than friction allows, so a car that stops
    with locked wheels does not spring back by the relaxation length); it opens
    smoothly to no bound at ``P_V_LOW``.
    """
    return _slip_limits_at(low_speed_weight(vcx_abs, p), fz, mu_scale, p)


@njit(cache=True, error_model="numpy", inline="always")
def _slip_limits_at(w, fz, mu_scale, p):
    """:func:`slip_limits` for a low-speed weight ``w`` already at hand."""
    if w <= 0.0:
        return np.inf, np.inf
    ks, as_ = stick_slips(fz, mu_scale, p)  # p holds the tyre vector at P_TYRE = 0
    return ks / w, as_ / w


@njit(cache=True, error_model="numpy", inline="always")
def _add_carcass_damping(fx, fy, dfx, dfy, kap, alp, vcx, fz, mu_scale, tp, shift_scale):
    """Tyre force plus the carcass dampers' force ``(dfx, dfy)``, within friction.

    The damper acts in the carcass, in series with the contact patch: what reaches the
    road is bounded by the friction ellipse of the patch (semi-axes
    :func:`vehicle.tyre.peak_forces` at the friction the Magic Formula uses).  The
    damper is added in full if the sum stays inside, else only the largest part
    ``s (dfx, dfy)``, ``0 <= s <= 1``, that does: the patch slides at its friction
    limit.  (Added without a bound, a locked wheel sliding at 0.4 m/s pushed
    8000 N s/m x 0.4 m/s = 3.2 kN, up to 5 mu Fz on a mu 0.1 road.)
    """
    mu = lmuv_friction(mu_scale, kap, alp, vcx, tp)
    bx, by = peak_forces(fz, mu, tp, shift_scale)
    if bx <= 0.0 or by <= 0.0:
        return 0.0, 0.0  # no load, no friction: no force
    ux = fx / bx
    uy = fy / by
    vx = dfx / bx
    vy = dfy / by
    a = vx * vx + vy * vy
    b = 2.0 * (ux * vx + uy * vy)
    c = ux * ux + uy * uy - 1.0
    if a + b + c <= 0.0 or a == 0.0:
        s = 1.0  # inside the ellipse with the whole damper force
    elif c < 0.0:
        s = (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)  # the boundary crossing
    else:
        s = min(max(-0.5 * b / a, 0.0), 1.0)  # already outside: the damper may only pull in
    return fx + s * dfx, fy + s * dfy


@njit(cache=True, error_model="numpy", inline="always")
def _spin_rate(om, fx, fz, t_brake, t_drive, fric_on, p):
    """Wheel spin acceleration and the brake and rolling-resistance powers (>= 0, lost).

    ``fric_on`` as in :func:`chassis_rhs`; the one place the spin equation is written.
    """
    rw = p[P_RW]
    t_rr = p[P_FRR] * fz * rw
    domega = t_drive - fx * rw
    pb = 0.0
    pr = 0.0
    if fric_on > 0.0:
        s = _sgn(om)
        domega -= (t_brake + t_rr) * s
        pb = t_brake * abs(om)
        pr = t_rr * abs(om)
    elif fric_on < 0.0:
        domega = 0.0  # held by static friction for the whole step
    return domega / p[P_IW], pb, pr


@njit(cache=True, error_model="numpy", inline="always")
def _spring_deflection(x, p, i):
    """Suspension compression at corner ``i`` (m): body corner heave minus unsprung heave."""
    return x[Z] + p[P_YW + i] * x[ROLL] - p[P_XS + i] * x[PITCH] - x[ZU + i]


@njit(cache=True, error_model="numpy", inline="always")
def steer_angle(steer_sw, i, p):
    """Road-wheel steer angle (rad, positive left) of wheel ``i`` for a steering-wheel
    angle ``steer_sw``: zero at the rear, partial Ackermann at the front (module
    docstring)."""
    if i >= 2 or steer_sw == 0.0:
        return 0.0
    d = steer_sw / p[P_STEER_RATIO]
    t = math.tan(d)
    d_ack = math.atan(t / (1.0 - p[P_YW + i] * t / p[P_L]))
    return d + p[P_ACKERMANN] * (d_ack - d)


@njit(cache=True, error_model="numpy")
def chassis_rhs(x, T_brake, T_drive, mu_scale, fric_on, p, dx, out):
    """Time derivative of the state, written into ``dx``; per-wheel signals into ``out``.

    Parameters
    ----------
    x : (N_STATES,) float64
    T_brake, T_drive, mu_scale : (4,) float64
        Brake torque (>= 0, against rotation), drive torque, road friction scale.
    fric_on : (4,) float64
        1.0: brake and rolling-resistance torque enter as ``-T sign(omega)``
        (the wheel is far from lock this step); -1.0: the wheel is held at rest
        by friction (``domega/dt = 0``); 0.0: left out here, applied by the
        projection in :func:`vehicle_step`.
    p : (N_PARAMS,) float64
    dx : (N_STATES,) float64, output
    out : (4, N_OUT) float64, output
    """
    tp = p  # the tyre vector sits at P_TYRE = 0: no view
    m = p[P_M]
    g = p[P_G]
    cg = p[P_COS_GRADE]
    sg = p[P_SIN_GRADE]
    h = p[P_H]
    rw = p[P_RW]
    vx = x[VX]
    vy = x[VY]
    r = x[YAW_RATE]
    pr = x[ROLL_RATE]
    q = x[PITCH_RATE]
    cpsi, spsi = _cos_sin(x[YAW])

    dx[POS_X] = vx * cpsi - vy * spsi
    dx[POS_Y] = vx * spsi + vy * cpsi
    dx[YAW] = r
    dx[Z] = x[VZ]
    dx[ROLL] = pr
    dx[PITCH] = q

    sum_fx = 0.0
    sum_fy = 0.0
    mz = 0.0
    sum_fs = 0.0
    mx_s = 0.0
    my_s = 0.0
    p_tyre = 0.0
    p_brake = 0.0
    p_roll = 0.0
    p_damp = 0.0
    p_drive = 0.0
    # suspension deflections, needed in pairs for the anti-roll bars
    d0 = _spring_deflection(x, p, 0)
    d1 = _spring_deflection(x, p, 1)
    d2 = _spring_deflection(x, p, 2)
    d3 = _spring_deflection(x, p, 3)
    for i in range(4):
        yi = p[P_YW + i]
        xi = p[P_XW + i]
        xsi = p[P_XS + i]
        # suspension force on the body at corner i (the unsprung mass gets minus it)
        zbd = x[VZ] + yi * pr - xsi * q
        dd = zbd - x[VZU + i]
        if i < 2:
            d = d0 if i == 0 else d1
            arb = -p[P_KARB_F] * (d0 - d1) * (1.0 if i == 0 else -1.0)
        else:
            d = d2 if i == 2 else d3
            arb = -p[P_KARB_R] * (d2 - d3) * (1.0 if i == 2 else -1.0)
        f_damp = -p[P_CS + i] * dd
        fs = p[P_F0S + i] - p[P_KS + i] * d + f_damp + arb
        # tyre vertical: a spring-damper that can push but never pull (lift-off)
        dt_def = p[P_DT0 + i] - x[ZU + i]
        vzu = x[VZU + i]
        fz = 0.0
        if dt_def > 0.0:
            fz = max(0.0, p[P_KT] * dt_def - p[P_CT] * vzu)
        p_damp += f_damp * dd + (fz - p[P_KT] * max(dt_def, 0.0)) * vzu

        # slips, relaxed, in the wheel frame; the floor v_eps keeps them finite at rest
        vbx = vx - r * yi
        vby = vy + r * xi
        cd, sd = _cos_sin(steer_angle(x[STEER_SW], i, p))
        vcx = cd * vbx + sd * vby
        vcy = cd * vby - sd * vbx
        om = x[OMEGA + i]
        w = low_speed_weight(abs(vcx), p)
        kmax, amax = _slip_limits_at(w, fz, mu_scale[i], p)
        kap = min(max(x[KAPPA + i], -kmax), kmax)
        alp = min(max(x[ALPHA + i], -amax), amax)
        sk, sa = relaxation_lengths(fz, tp, p[P_SIGMA_MIN])
        # the floor fades with the low-speed weight: at rest the carcass is a pure
        # spring (bounded by slip_limits) and a parked car does not creep
        vabs = max(abs(vcx), p[P_V_EPS] * (1.0 - w))
        vsx = vcx - rw * om
        dkap = (-vsx - vabs * kap) / sk
        dalp = (vcy - vabs * alp) / sa
        dx[KAPPA + i] = dkap
        dx[ALPHA + i] = dalp
        fx, fy = tyre_forces(kap, alp, fz, mu_scale[i], tp, yi < 0.0, 1.0 - w, vcx)
        # carcass damping: the low-speed damper (weight w) and, at every speed, the
        # residual damper, proportional to the carcass's tangent stiffness (MF-Swift's
        # DAMP_RESIDUAL): d (dFx/dkappa) dkappa/dt, a Kelvin-Voigt carcass whose
        # deflection is the force it carries (module docstring)
        dfx = w * p[P_C_LOW_X] * sk * dkap
        if p[P_D_RES_X] > 0.0:
            fxh, _ = tyre_forces(kap - _DKAPPA, alp, fz, mu_scale[i], tp, yi < 0.0, 1.0 - w,
                                 vcx)
            dfx += p[P_D_RES_X] * (fx - fxh) / _DKAPPA * dkap
        if w > 0.0 or dfx != 0.0:
            fx, fy = _add_carcass_damping(fx, fy, dfx, -w * p[P_C_LOW_Y] * sa * dalp, kap,
                                          alp, vcx, fz, mu_scale[i], tp, 1.0 - w)

        # wheel spin; friction torques here only when the wheel is far from lock
        dx[OMEGA + i], pb, prr = _spin_rate(om, fx, fz, T_brake[i], T_drive[i], fric_on[i], p)
        p_brake -= pb
        p_roll -= prr
        p_drive += T_drive[i] * om

        dx[ZU + i] = vzu
        dx[VZU + i] = (fz - fs - p[P_MU + i] * g * cg) / p[P_MU + i]

        fbx = cd * fx - sd * fy          # tyre force turned into the body frame
        fby = cd * fy + sd * fx
        sum_fx += fbx
        sum_fy += fby
        mz += xi * fby - yi * fbx
        sum_fs += fs
        mx_s += yi * fs
        my_s -= xsi * fs
        p_tyre += fbx * (vbx - h * q) + fby * (vby + h * pr) - fx * rw * om

        out[i, OUT_FX] = fx
        out[i, OUT_FY] = fy
        out[i, OUT_FZ] = fz
        out[i, OUT_KAPPA] = kap
        out[i, OUT_ALPHA] = alp
        out[i, OUT_OMEGA] = om
        out[i, OUT_VCX] = vcx

    f_drag = -p[P_HALF_RHO_CDA] * vx * abs(vx)
    # grade along earth x, resolved into the body frame
    fgx = -m * g * sg * cpsi
    fgy = m * g * sg * spsi
    dx[VX] = (sum_fx + f_drag + fgx) / m + r * vy
    dx[VY] = (sum_fy + fgy) / m - r * vx
    dx[YAW_RATE] = mz / p[P_IZZ]
    dx[VZ] = sum_fs / p[P_MS] - g * cg
    dx[ROLL_RATE] = (mx_s + h * sum_fy) / p[P_IXX]
    dx[PITCH_RATE] = (my_s - h * sum_fx) / p[P_IYY]
    dx[W_TYRE] = p_tyre
    dx[W_BRAKE] = p_brake
    dx[W_ROLL] = p_roll
    dx[W_DRAG] = f_drag * vx
    dx[W_DAMP] = p_damp
    dx[W_DRIVE] = p_drive
    dx[W_GRADE] = fgx * vx + fgy * vy


@njit(cache=True, error_model="numpy")
def _book_friction_loss(x, lost, t_brake, t_max):
    """Book wheel energy ``lost`` (J) to brake and rolling resistance by torque share."""
    if t_max > 0.0:
        x[W_BRAKE] -= lost * t_brake / t_max
        x[W_ROLL] -= lost * (t_max - t_brake) / t_max


@njit(cache=True, error_model="numpy")
def vehicle_step(x, T_brake, T_drive, mu_scale, p, dt, work, out):
    """Advance the state ``x`` in place by one RK4 step of ``dt``; allocates nothing.

    Parameters
    ----------
    x : (N_STATES,) float64, in/out
        State (layout in the module docstring).
    T_brake : (4,) float64
        Brake torque per wheel, N m, >= 0; a friction torque that opposes the
        wheel's rotation and can hold it locked but never spins it backwards.
    T_drive : (4,) float64
        Drive torque per wheel, N m, positive forward.
    mu_scale : (4,) float64
        Road friction scale per wheel (1 = the tyre set's own friction).
    p : (N_PARAMS,) float64
        From :func:`pack_params`.
    dt : float
        Step, s; the stability argument in the module docstring holds up to 1e-3.
    work : (N_WORK_ROWS, N_STATES) float64
        Scratch, ``np.zeros((N_WORK_ROWS, N_STATES))`` (allocate once, reuse every step).
    out : (4, N_OUT) float64, output
        Per-wheel signals; forces, loads, slips and ``OUT_VCX`` at the start of
        the step, ``OUT_OMEGA`` / ``OUT_T_FRICTION`` / ``OUT_LOCKED`` at its end.
    """
    k1 = work[_K1]
    k2 = work[_K2]
    k3 = work[_K3]
    k4 = work[_K4]
    xt = work[_XTMP]
    # whole rows keep the slices C-contiguous: one compiled chassis_rhs, not two
    fric = work[_FRIC]
    sout = work[_OUT_ROW:_OUT_ROW + 4]
    iw = p[P_IW]
    rw = p[P_RW]
    for i in range(4):
        fric[i] = 0.0
    chassis_rhs(x, T_brake, T_drive, mu_scale, fric, p, k1, out)
    # Three cases per wheel.  Far from lock (margin 2): friction torque inside
    # the stages, where it is smooth.  Friction can hold it for the whole step:
    # omega = 0 and held, so the slip states see a wheel that truly stands
    # still.  Otherwise: stages without friction, then the projection below.
    held = False
    for i in range(4):
        t_max = T_brake[i] + p[P_FRR] * out[i, OUT_FZ] * rw
        om = x[OMEGA + i]
        # far from lock: with the friction on, the spin cannot reach zero within twice
        # the step.  The rate toward zero is the friction's t_max / I_w less what the
        # tyre and the drive spin the wheel up by (k1, friction off), signed along omega
        toward = t_max / iw - _sgn(om) * k1[OMEGA + i]
        if abs(om) > 2.0 * dt * max(toward, 0.0):
            fric[i] = 1.0
        elif abs(om + dt * k1[OMEGA + i]) <= dt * t_max / iw:
            fric[i] = -1.0
            held = True
            _book_friction_loss(x, 0.5 * iw * om * om, T_brake[i], t_max)
            x[OMEGA + i] = 0.0
    if held:
        # a wheel set to rest changes its slip rates too: evaluate the stage again
        chassis_rhs(x, T_brake, T_drive, mu_scale, fric, p, k1, sout)
    else:
        # friction switched on only changes the spin rates and two power integrals:
        # the same arithmetic chassis_rhs would do with fric, on the forces it found
        p_brake = 0.0
        p_roll = 0.0
        for i in range(4):
            dom, pb, prr = _spin_rate(x[OMEGA + i], out[i, OUT_FX], out[i, OUT_FZ],
                                      T_brake[i], T_drive[i], fric[i], p)
            k1[OMEGA + i] = dom
            p_brake -= pb
            p_roll -= prr
        k1[W_BRAKE] = p_brake
        k1[W_ROLL] = p_roll
    n = x.size
    for j in range(n):
        xt[j] = x[j] + 0.5 * dt * k1[j]
    chassis_rhs(xt, T_brake, T_drive, mu_scale, fric, p, k2, sout)
    for j in range(n):
        xt[j] = x[j] + 0.5 * dt * k2[j]
    chassis_rhs(xt, T_brake, T_drive, mu_scale, fric, p, k3, sout)
    for j in range(n):
        xt[j] = x[j] + dt * k3[j]
    chassis_rhs(xt, T_brake, T_drive, mu_scale, fric, p, k4, sout)
    for j in range(n):
        x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])

    for i in range(4):
        kmax, amax = slip_limits(abs(out[i, OUT_VCX]), out[i, OUT_FZ], mu_scale[i], p)
        x[KAPPA + i] = min(max(x[KAPPA + i], -kmax), kmax)
        x[ALPHA + i] = min(max(x[ALPHA + i], -amax), amax)
        t_rr = p[P_FRR] * out[i, OUT_FZ] * rw
        t_max = T_brake[i] + t_rr
        out[i, OUT_LOCKED] = 0.0
        out[i, OUT_T_FRICTION] = t_max
        out[i, OUT_OMEGA] = x[OMEGA + i]
        if fric[i] > 0.0:
            continue
        if fric[i] < 0.0:
            out[i, OUT_LOCKED] = 1.0
            out[i, OUT_T_FRICTION] = abs(T_drive[i] - out[i, OUT_FX] * rw)
            continue
        # implicit Coulomb friction: stick if the impulse suffices, else slip by it
        om = x[OMEGA + i]
        impulse = dt * t_max / iw
        if abs(om) <= impulse:
            om_new = 0.0
            out[i, OUT_LOCKED] = 1.0
            out[i, OUT_T_FRICTION] = abs(om) * iw / dt
        else:
            om_new = om - _sgn(om) * impulse
        _book_friction_loss(x, 0.5 * iw * (om * om - om_new * om_new), T_brake[i], t_max)
        x[OMEGA + i] = om_new
        out[i, OUT_OMEGA] = om_new


@njit(cache=True, error_model="numpy")
def road_mu(road, x, p, mu_out):
    """Friction scale per wheel from a road table, written into ``mu_out``.

    ``road`` is ``(n, 5)``: rows ``[s_start, mu_FL, mu_FR, mu_RL, mu_RR]`` sorted by
    ``s_start`` (m along earth x); a wheel takes the last row whose start it has
    passed (a mu-jump is a step), the first row before that.
    """
    cpsi, spsi = _cos_sin(x[YAW])
    for i in range(4):
        s = x[POS_X] + p[P_XW + i] * cpsi - p[P_YW + i] * spsi
        row = 0
        for k in range(road.shape[0]):
            if s >= road[k, 0]:
                row = k
        mu_out[i] = road[row, 1 + i]


@njit(cache=True, error_model="numpy")
def mechanical_energy(x, p):
    """Kinetic plus potential energy (J) of the state: every store the model has.

    Body translation (total mass) and yaw, sprung heave, roll and pitch,
    unsprung heave, wheel spin; suspension springs (with preload), anti-roll
    bars, tyre vertical springs (only while in contact) and gravity
    (heave only; the along-slope part is the work ``W_GRADE``).
    """
    g = p[P_G] * math.cos(p[P_GRADE])
    e = 0.5 * p[P_M] * (x[VX] ** 2 + x[VY] ** 2) + 0.5 * p[P_IZZ] * x[YAW_RATE] ** 2
    e += 0.5 * p[P_MS] * x[VZ] ** 2 + 0.5 * p[P_IXX] * x[ROLL_RATE] ** 2
    e += 0.5 * p[P_IYY] * x[PITCH_RATE] ** 2 + p[P_MS] * g * x[Z]
    e += _corner_energy(x, p, 0, g) + _corner_energy(x, p, 1, g)
    e += _corner_energy(x, p, 2, g) + _corner_energy(x, p, 3, g)
    e += 0.5 * p[P_KARB_F] * (_spring_deflection(x, p, 0) - _spring_deflection(x, p, 1)) ** 2
    e += 0.5 * p[P_KARB_R] * (_spring_deflection(x, p, 2) - _spring_deflection(x, p, 3)) ** 2
    return e


@njit(cache=True, error_model="numpy", inline="always")
def _corner_energy(x, p, i, g):
    """Unsprung kinetic + potential, wheel spin, suspension spring and tyre spring energy."""
    d = _spring_deflection(x, p, i)
    e = 0.5 * p[P_MU + i] * x[VZU + i] ** 2 + p[P_MU + i] * g * x[ZU + i]
    e += 0.5 * p[P_IW] * x[OMEGA + i] ** 2
    e += 0.5 * p[P_KS + i] * d ** 2 - p[P_F0S + i] * d
    dt_def = max(p[P_DT0 + i] - x[ZU + i], 0.0)
    return e + 0.5 * p[P_KT] * dt_def**2


def initial_state(p: np.ndarray, v0: float) -> np.ndarray:
    """The car at static equilibrium rolling straight at ``v0`` (m/s), wheels free-rolling.

    Heave, roll, pitch and unsprung positions are zero (the spring preloads in
    ``p`` make that the static equilibrium); each wheel spins at the speed where
    its tyre force balances rolling resistance, ``Fx(kappa0) = -f_rr Fz``, with
    the relaxed slip already at ``kappa0``.
    """
    x = np.zeros(N_STATES)
    x[VX] = v0
    if v0 == 0.0:
        return x
    for i in range(4):
        kap = _free_rolling_slip(p, i, float(v0))
        x[KAPPA + i] = kap
        x[OMEGA + i] = (v0 + abs(v0) * kap) / p[P_RW]
    return x


@njit(cache=True, error_model="numpy")
def _free_rolling_slip(p, i, v0):
    """Slip of wheel ``i`` whose tyre force balances its rolling resistance at ``v0``
    (bisection: Fx is increasing in kappa near zero), for :func:`initial_state`."""
    tp = p[P_TYRE:P_TYRE + N_TYRE]
    fz = p[P_KT] * p[P_DT0 + i]
    target = -p[P_FRR] * fz * math.copysign(1.0, v0)
    lo, hi = -0.2, 0.2
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        fx, _fy = tyre_forces(mid, 0.0, fz, 1.0, tp, p[P_YW + i] < 0.0, 1.0, v0)
        if fx < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
