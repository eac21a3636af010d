"""Braking metrics computed from a trace: MFDD (UN R13-H), stopping distance, wheel lock.

All functions take the trace's arrays (time [s], travelled distance [m], speed [m/s]) so
that the same code checks a simulation's ``summary.json`` against its ``trace.csv``.

The speed is the vehicle's speed over ground, :func:`ground_speed` (the magnitude of the
CoG velocity), and the distance the length of the path it runs, :func:`path_length`; not
the body-frame forward speed ``vx`` and the earth-frame ``x``.  On a straight stop they are
the same numbers; a car that yaws through 90 degrees has ``vx = 0`` while it still slides
sideways at speed, and one that spins travels backwards with ``vx < 0``: a standstill, an
MFDD or a stopping distance read off ``vx`` would be taken mid-slide.
:func:`trace_speed` is the speed of a trace, :func:`spin_check` says whether a car spun.
"""

from __future__ import annotations

import numpy as np


def _first_crossing(t, y, level):
    """Time of the first downward crossing of ``level`` by ``y(t)``, linearly
    interpolated; NaN if never crossed."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    below = np.nonzero(y <= level)[0]
    if below.size == 0:
        return float("nan")
    i = int(below[0])
    if i == 0:
        return float(t[0])
    y0, y1 = y[i - 1], y[i]
    f = (y0 - level) / (y0 - y1) if y0 != y1 else 1.0
    return float(t[i - 1] + f * (t[i] - t[i - 1]))


def mfdd_r13(t, x, v, v0=None):
    """Mean fully developed deceleration per UN R13-H [m/s^2].

    ``v`` is the speed over ground (:func:`ground_speed`) and ``x`` the distance along the
    path (:func:`path_length`), not ``vx`` and earth ``x`` (module docstring).
    ``dm = (vb^2 - ve^2) / (25.92 (se - sb))`` with ``vb = 0.8 v0`` and ``ve = 0.1 v0`` in
    km/h and ``sb``, ``se`` the distances [m] travelled from ``v0`` to ``vb`` and to ``ve``
    (R13-H Annex 3; 25.92 = 2 * 3.6^2 turns km/h into m/s).  ``v0`` defaults to the
    speed at the first sample.  Distances are read off the trace by linear interpolation
    at the speed crossings.
    """
    t, x, v = (np.asarray(a, float) for a in (t, x, v))
    v0 = float(v[0]) if v0 is None else float(v0)
    v0_kmh = v0 * 3.6
    vb, ve = 0.8 * v0_kmh, 0.1 * v0_kmh
    tb, te = _first_crossing(t, v, vb / 3.6), _first_crossing(t, v, ve / 3.6)
    if not (np.isfinite(tb) and np.isfinite(te)):
        return float("nan")
    sb, se = np.interp(tb, t, x), np.interp(te, t, x)
    return float((vb**2 - ve**2) / (25.92 * (se - sb)))


def ground_speed(vx, vy):
    """Speed over ground [m/s]: the magnitude ``hypot(vx, vy)`` of the CoG velocity.  The
    trace's ``vx``, ``vy`` are body-frame components; the magnitude is the same in every
    frame.  Where ``vy`` is exactly 0 it is ``|vx|`` bit for bit (IEEE ``hypot``), so a
    straight stop's figures do not move."""
    return np.hypot(np.asarray(vx, float), np.asarray(vy, float))


def trace_speed(trace) -> np.ndarray:
    """:func:`ground_speed` of a trace's ``vx_mps`` and ``vy_mps`` columns (every dehb
    trace has both; a trace without ``vy_mps`` is a ``KeyError``, not silently ``vx``)."""
    return ground_speed(trace["vx_mps"], trace["vy_mps"])


#: a heading change beyond this from the brake demand to standstill is a spin [deg]
SPIN_YAW_DEG = 90.0
#: travelling backwards (``vx < 0``) faster than this over ground is a spin [m/s]; below
#: it the body's rock on its suspension at standstill (tenths of a m/s) is not one
SPIN_REVERSE_MPS = 1.0


def spin_check(t, vx, vy, yaw, t_start, t_end, yaw_limit_deg=SPIN_YAW_DEG,
               v_reverse=SPIN_REVERSE_MPS) -> dict:
    """Whether the car spun between ``t_start`` (the brake demand) and ``t_end`` (the
    standstill, or the run's end): its heading turned more than ``yaw_limit_deg`` from
    the heading at ``t_start``, or it travelled backwards (body-frame ``vx < 0``, a
    side-slip angle beyond 90 degrees) while faster than ``v_reverse`` over ground.

    Returns ``{"spun": bool, "max_yaw_change_deg": float, "max_sideslip_deg": float}``,
    the side-slip ``|atan2(vy, vx)|`` taken where the speed exceeds ``v_reverse`` (at a
    crawl its direction means nothing)."""
    t, vx, vy, yaw = (np.asarray(a, float) for a in (t, vx, vy, yaw))
    win = (t >= t_start) & (t <= t_end)
    yaw_u = np.unwrap(yaw)
    dyaw = np.abs(yaw_u[win] - np.interp(t_start, t, yaw_u))
    max_yaw = float(np.degrees(dyaw.max())) if dyaw.size else 0.0
    fast = win & (ground_speed(vx, vy) > v_reverse)
    beta = np.abs(np.arctan2(vy[fast], vx[fast]))
    max_beta = float(np.degrees(beta.max())) if beta.size else 0.0
    backwards = bool(np.any(vx[fast] < 0.0))
    return {"spun": bool(max_yaw > yaw_limit_deg or backwards),
            "max_yaw_change_deg": max_yaw, "max_sideslip_deg": max_beta}


def path_length(x, y):
    """Distance travelled along the trajectory [m] at each sample, from 0: the sum of the
    chords between successive earth-frame CoG positions ``(x, y)``.  On a straight stop
    with no lateral motion it is ``x - x[0]`` (to rounding); in a turn (ISO 7975) it is the
    arc the car runs, where ``x`` alone would count the distance along one earth axis."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    s = np.empty_like(x)
    if x.size:
        s[0] = 0.0
        np.cumsum(np.hypot(np.diff(x), np.diff(y)), out=s[1:])
    return s


def stop_time(t, v, v_stop=0.01):
    """First time the speed ``v`` (over ground, :func:`ground_speed`) falls to ``v_stop``
    [m/s] (interpolated), NaN if it never does."""
    return _first_crossing(t, v, v_stop)


def stopping_distance(t, x, v, t_start, v_stop=0.01):
    """R13 stopping distance [m]: from the start of the brake demand ``t_start`` (the
    driver begins to actuate the control) until the vehicle stops (speed over ground
    ``v`` down to ``v_stop``), measured along the path ``x`` (:func:`path_length`)."""
    t, x, v = (np.asarray(a, float) for a in (t, x, v))
    ts = stop_time(t, v, v_stop)
    if not np.isfinite(ts):
        return float("nan")
    return float(np.interp(ts, t, x) - np.interp(t_start, t, x))


def wheel_lock_intervals(t, slip, v, v_min, slip_lock=0.5):
    """Longest continuous time [s] any slip magnitude stays above ``slip_lock`` while the
    vehicle is faster than ``v_min`` over ground (an ABS is judged above its switch-off
    speed)."""
    t = np.asarray(t, float)
    s = np.abs(np.asarray(slip, float)) > slip_lock
    s &= np.asarray(v, float) > v_min
    # a lock runs from the sample where the flag rises to the one where it falls (or the
    # last sample); vectorised, a sweep pays it four times a run
    edge = np.diff(s.astype(np.int8), prepend=np.int8(0), append=np.int8(0))
    starts = np.flatnonzero(edge == 1)
    if starts.size == 0:
        return 0.0
    ends = np.minimum(np.flatnonzero(edge == -1), t.size - 1)
    return float(max(0.0, np.max(t[ends] - t[starts])))



def heading_error(x, y, yaw, path_radius=0.0, path_offset=0.0):
    """Heading of the car against the lane's direction at its position [rad], wrapped to
    (-pi, pi]: the lane is straight along earth x (``path_radius`` 0) or the circle of
    signed radius ``path_radius`` tangent to x at the origin, centre ``(0, path_offset +
    path_radius)`` (the path of :mod:`controllers.driver`)."""
    x, y, yaw = (np.asarray(a, float) for a in (x, y, yaw))
    if path_radius == 0.0:
        lane = np.zeros_like(yaw)
    else:
        cy = path_offset + path_radius
        # the tangent of a left-hand circle points 90 degrees ahead of the radius vector
        lane = np.arctan2(y - cy, x) + np.sign(path_radius) * np.pi / 2
    return np.angle(np.exp(1j * (yaw - lane)))
