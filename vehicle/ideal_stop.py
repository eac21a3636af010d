"""The tyre-limited ideal stop: every wheel at the peak of its own force curve.

The yardstick of an ABS, computed from the car and tyre parameters alone (no controller,
no simulation): at deceleration ``a`` a steady stop puts the wheel loads at

    ``Fz_i = m g cos(grade) l_i / (2 L) +- m a h / (2 L)``   (+ front, - rear)

(the 14-DoF car moves exactly ``m a h / L`` to the front axle in steady braking, see
``vehicle/chassis.py``), each wheel gives the largest braking force its Magic Formula (or
Dugoff) curve has at that load, that wheel's road friction and the speed (TNO LMUV makes
the peak fall with slip speed), and

    ``m a = sum_i Fx_peak,i(Fz_i(a), v) + F_drag(v) + m g sin(grade)``

is solved for ``a`` by fixed-point iteration (the load transfer moves ``a`` by a few per
cent, so it converges in a handful of steps).  Integrating ``dv / a(v)`` gives the ideal
stopping distance (from full braking, with no actuator delay) and the ideal MFDD over the
R13-H band ``0.8 v0 -> 0.1 v0`` (``scenarios/metrics.py``).

Friction utilisation of a stop is its MFDD over this ideal MFDD.

Example
-------
>>> from vehicle.chassis import pack_params
>>> from vehicle.parameters import default_tyre, load_vehicle
>>> pv = pack_params(load_vehicle("bev_midsize"), default_tyre("mf"))
>>> round(tyre_limited_deceleration(pv, [1.0] * 4, 20.0), 2)
10.46
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vehicle import chassis as ch
from vehicle.tyre import relaxation_lengths, tyre_forces

_GOLDEN = 0.6180339887498949


@njit(cache=True)
def _fx_brake(kappa_mag, fz, mu, tp, v):
    return -tyre_forces(-kappa_mag, 0.0, fz, mu, tp, False, 1.0, v)[0]


_N_SCAN = 200          # log-spaced slip samples 1e-3..1 of the coarse scan
_N_GOLDEN = 40         # golden-section steps: the 2-sample bracket (7 % of the slip) to 1e-9
_WINDOW = 4            # a warm start scans this many samples either side of the last peak


@njit(cache=True)
def _slip_sample(j):
    return 1e-3 * 1000.0 ** (j / (_N_SCAN - 1))


@njit(cache=True)
def _refine(jbest, best, kbest, fz, mu, tp, v):
    """Golden-section search of the bracket of scan samples ``jbest -+ 1`` (one new
    curve evaluation a step), the better of it and the scan's best."""
    lo = _slip_sample(max(jbest - 1, 0))
    hi = _slip_sample(min(jbest + 1, _N_SCAN - 1))
    a = hi - _GOLDEN * (hi - lo)
    b = lo + _GOLDEN * (hi - lo)
    fa = _fx_brake(a, fz, mu, tp, v)
    fb = _fx_brake(b, fz, mu, tp, v)
    for _ in range(_N_GOLDEN):
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - _GOLDEN * (hi - lo)
            fa = _fx_brake(a, fz, mu, tp, v)
        else:
            lo, a, fa = a, b, fb
            b = lo + _GOLDEN * (hi - lo)
            fb = _fx_brake(b, fz, mu, tp, v)
    k = 0.5 * (lo + hi)
    f = _fx_brake(k, fz, mu, tp, v)
    if f > best:
        best, kbest = f, k
    return best, kbest


@njit(cache=True)
def _scan(j0, j1, fz, mu, tp, v):
    best, kbest, jbest = -1.0, 0.0, j0
    for j in range(j0, j1):
        k = _slip_sample(j)
        f = _fx_brake(k, fz, mu, tp, v)
        if f > best:
            best, kbest, jbest = f, k, j
    return best, kbest, jbest


@njit(cache=True)
def _peak(fz, mu, tp, v, hint):
    """:func:`peak_braking_force` with the scan sample index of the peak; ``hint >= 0``
    scans only the ``_WINDOW`` samples either side of it first and falls back to the whole
    scan when the best of those lies on the window's edge (a pure-slip curve that rises to
    one peak and falls gives then the same sample as the whole scan)."""
    if fz <= 0.0:
        return 0.0, 0.0, hint
    if hint >= 0:
        j0 = max(hint - _WINDOW, 0)
        j1 = min(hint + _WINDOW + 1, _N_SCAN)
        best, kbest, jbest = _scan(j0, j1, fz, mu, tp, v)
        if (jbest > j0 or j0 == 0) and (jbest < j1 - 1 or j1 == _N_SCAN):
            best, kbest = _refine(jbest, best, kbest, fz, mu, tp, v)
            return best, kbest, jbest
    best, kbest, jbest = _scan(0, _N_SCAN, fz, mu, tp, v)
    best, kbest = _refine(jbest, best, kbest, fz, mu, tp, v)
    return best, kbest, jbest


@njit(cache=True)
def peak_braking_force(fz, mu, tp, v):
    """Largest braking force [N] (and the slip magnitude where it lies) of the pure-slip
    curve at load ``fz`` [N], road friction scale ``mu`` and wheel speed ``v`` [m/s]:
    a log-spaced scan of slip 1e-3..1, then a golden-section refinement."""
    best, kbest, _ = _peak(fz, mu, tp, v, -1)
    return best, kbest


@njit(cache=True)
def peak_braking_forces(fz, mu, tp, v):
    """:func:`peak_braking_force` of each sample of the arrays ``fz``, ``mu``, ``v`` (a
    trace: each sample's scan starts near the previous sample's peak)."""
    n = fz.shape[0]
    out = np.empty(n)
    hint = -1
    for i in range(n):
        out[i], _, j = _peak(fz[i], mu[i], tp, v[i], hint)
        if fz[i] > 0.0:
            hint = j
    return out


@njit(cache=True)
def _steady_wheel_load(pv, i, a):
    """Load [N] on wheel ``i`` (FL, FR, RL, RR) in a steady stop at deceleration ``a``
    [m/s^2]: its static share on the grade plus ``m a h / (2 L)`` moved to the front."""
    m = pv[ch.P_M]
    xf = pv[ch.P_XW]
    xr = -pv[ch.P_XW + 2]
    wb = xf + xr
    dfz = m * a * pv[ch.P_H] / wb / 2.0
    arm = xr if i < 2 else xf
    return m * pv[ch.P_G] * pv[ch.P_COS_GRADE] * arm / wb / 2.0 + (dfz if i < 2 else -dfz)


@njit(cache=True)
def _decel(pv, mu, v, fz_out, slip_out):
    m = pv[ch.P_M]
    g = pv[ch.P_G]
    tp = pv[ch.P_TYRE:]
    a = 0.8 * g
    for _ in range(50):
        total = 0.0
        for i in range(4):
            fz = _steady_wheel_load(pv, i, a)
            fz_out[i] = fz
            f, k = peak_braking_force(fz, mu[i], tp, v)
            slip_out[i] = k
            total += f
        a_new = (total + pv[ch.P_HALF_RHO_CDA] * v * v) / m + g * pv[ch.P_SIN_GRADE]
        if abs(a_new - a) < 1e-9:
            return a_new
        a = a_new
    return a


def tyre_limited_deceleration(pv, mu, v: float, detail: bool = False):
    """Ideal steady deceleration [m/s^2, positive] at speed ``v`` [m/s].

    Parameters
    ----------
    pv : ndarray
        Packed car and tyre (:func:`vehicle.chassis.pack_params`, with the scenario's
        tyre scaling applied).
    mu : sequence of 4 floats
        Road friction scale under each wheel (FL, FR, RL, RR).
    v : float
    detail : bool
        Also return the wheel loads [N] and peak slips.
    """
    fz = np.zeros(4)
    sl = np.zeros(4)
    a = float(_decel(np.asarray(pv, float), np.asarray(mu, float), float(v), fz, sl))
    return (a, fz, sl) if detail else a


def tyre_limited_stop(pv, mu, v0: float, n: int = 400) -> dict:
    """The ideal stop from ``v0`` [m/s]: ``distance_m`` from full braking to rest,
    ``mfdd_mps2`` over the R13-H band 0.8 v0 -> 0.1 v0, and the deceleration at
    ``v0`` and at 0.1 v0."""
    vs = np.linspace(0.0, v0, n + 1)
    a = np.array([tyre_limited_deceleration(pv, mu, float(v)) for v in vs])
    ds = vs / a                                      # dx/dv
    x = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]) * np.diff(vs))])
    vb, ve = 0.8 * v0, 0.1 * v0
    s_band = float(np.interp(vb, vs, x) - np.interp(ve, vs, x))
    return {"distance_m": float(x[-1]), "mfdd_mps2": (vb**2 - ve**2) / (2.0 * s_band),
            "decel_v0_mps2": float(a[-1]), "decel_low_mps2": float(np.interp(ve, vs, a))}


def tyre_peak_slip_per_friction(pv, v: float = 20.0, decel_g: float = 0.0) -> np.ndarray:
    """Per wheel (FL, FR, RL, RR): the slip of the tyre's force peak over the friction it
    uses there, ``kappa_peak / (Fx_peak / Fz)``, on a road of friction 1 at ``v`` [m/s] and
    at the wheel's load in a steady stop at ``decel_g`` g (0: static; the load transfer as
    in :func:`tyre_limited_deceleration`).

    What the slip-control ECU is coded with for the fitted tyre, as it is with the rolling
    radius (``controllers/slip_abs.py``, step 3b).  The slip stiffness does not scale with
    the road's friction while the peak force does, so the peak slip moves with the friction
    (the brush model's full-sliding slip ``3 mu Fz / C_kappa``: Pacejka, *Tyre and Vehicle
    Dynamics*, 3rd ed., sec. 3.2) and their ratio much less: on the Sedan file from mu 1.2
    to 0.1 the peak slip falls tenfold (0.15 -> 0.015), the ratio rises by a fifth (0.119
    -> 0.140 at 6.5 kN).  The car's deceleration over g times it estimates the peak slip of
    the road the car is on.  Sedan file (LMUV 0.15) at 0.8 g: 0.122 front, 0.123 rear."""
    tp = pv[ch.P_TYRE:]
    out = np.empty(4)
    for i in range(4):
        fz = _steady_wheel_load(pv, i, decel_g * pv[ch.P_G])
        f, k = peak_braking_force(fz, 1.0, tp, v)
        out[i] = k / (f / fz)
    return out


def tyre_relaxation_length(pv, decel_g: float = 0.0) -> np.ndarray:
    """Per wheel (FL, FR, RL, RR): the tyre's longitudinal relaxation length [m] at the
    wheel's load in a steady stop at ``decel_g`` g (0: static), as the car's tyre model has
    it (:func:`vehicle.tyre.relaxation_lengths`, the scenario's ``relaxation_scale``
    included).

    What the slip-control ECU is coded with to read the tyre's force against the slip the
    tyre has relaxed to (``controllers/slip_abs.py``, step 3): the force follows the
    wheel's slip through ``sigma / v`` of lag, 0.14 s at 30 km/h for the Sedan file's own
    1.16 m (front wheel at rest; 0.35 m and 0.04 s at the catalogue's relaxation 0.3)."""
    tp = pv[ch.P_TYRE:]
    out = np.empty(4)
    for i in range(4):
        fz = _steady_wheel_load(pv, i, decel_g * pv[ch.P_G])
        out[i] = relaxation_lengths(fz, tp, pv[ch.P_SIGMA_MIN])[0]
    return out
